"""The result every planner returns."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from ._validate import choice, integer, path, readonly

__all__ = ["PlanResult", "PLAN_STATUSES"]

#: Every stop reason a planner reports.
PLAN_STATUSES = ("reached", "local_minimum", "collision", "max_iterations", "unreachable")


@dataclass(frozen=True, eq=False)
class PlanResult:
    """What a planner did: where it went and why it stopped.

    Attributes
    ----------
    status : str
        Why it stopped: ``"reached"``, ``"local_minimum"``, ``"collision"``,
        ``"max_iterations"`` (gradient descent) or ``"reached"``, ``"unreachable"``
        (wave-front).
    path : ndarray, shape (M, k)
        Configurations visited, radians, start first (``M >= 1``; ``k = 2`` joints for the
        two-link arm, 3 for the three-link arm of notebook 08); a read-only copy.
    iterations : int
        Steps taken, ``>= 0``.

    Raises
    ------
    TypeError, ValueError
        For an unknown status, a path that is not a finite ``(M, k)`` array with ``M >= 1``, a
        negative or non-integer ``iterations``.

    Examples
    --------
    >>> r = PlanResult("reached", np.zeros((3, 2)), 2)
    >>> r.reached, r.path.shape
    (True, (3, 2))
    """

    status: str
    path: NDArray[np.float64]
    iterations: int

    def __post_init__(self) -> None:
        object.__setattr__(self, "status", choice("status", self.status, PLAN_STATUSES))
        object.__setattr__(self, "path", readonly(path("path", self.path, joints=None)))
        object.__setattr__(self, "iterations", integer("iterations", self.iterations, low=0))

    @property
    def reached(self) -> bool:
        """True when the planner got to the goal."""
        return self.status == "reached"

    def __repr__(self) -> str:
        steps = len(self.path) - 1
        return f"PlanResult(status={self.status!r}, steps={steps}, iterations={self.iterations})"
