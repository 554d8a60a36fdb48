"""The result every planner returns."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

__all__ = ["PlanResult"]


@dataclass(frozen=True, eq=False)
class PlanResult:
    """What a planner did: where it went and why it stopped.

    Attributes
    ----------
    status : str
        Why it stopped: ``"reached"``, ``"local_minimum"``, ``"collision"``,
        ``"max_iterations"`` (gradient descent) or ``"reached"``, ``"unreachable"``
        (wave-front).
    path : ndarray, shape (M, 2)
        Configurations visited, radians, start first (``M >= 1``).
    iterations : int
        Steps taken.

    Examples
    --------
    >>> r = PlanResult("reached", np.zeros((3, 2)), 2)
    >>> r.reached, r.path.shape
    (True, (3, 2))
    """

    status: str
    path: NDArray[np.float64]
    iterations: int

    @property
    def reached(self) -> bool:
        """True when the planner got to the goal."""
        return self.status == "reached"

    def __repr__(self) -> str:
        steps = len(self.path) - 1
        return f"PlanResult(status={self.status!r}, steps={steps}, iterations={self.iterations})"
