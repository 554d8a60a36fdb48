"""Forward and inverse kinematics of the two-link planar arm.

Convention (the course's, kept everywhere): ``alpha`` is link 1 measured from the +x axis,
``beta`` is link 2 turned *clockwise* from link 1, so link 2 points along ``alpha - beta``::

    elbow = base + l1 * (cos(alpha), sin(alpha))
    tip   = elbow + l2 * (cos(alpha - beta), sin(alpha - beta))

Angles are radians. Every function broadcasts over leading array axes.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ._constants import ELBOWS, TWO_PI
from ._validate import choice, finite_array, length, position

__all__ = ["Arm", "UnreachableError"]

# Targets this close (relative to l1 + l2) to the edge of the reachable annulus count as on it:
# the arm is stretched or folded and both elbow branches coincide.
_BOUNDARY_RTOL = 1e-9

# Below this total length (workspace units) the inverse is solved on the arm scaled to a unit
# total length: the squares of its lengths and distances would lose every digit.
_TINY_LENGTH = 1e-100


def _broadcast_finite(
    first: tuple[str, ArrayLike], second: tuple[str, ArrayLike], what: str
) -> tuple[NDArray, NDArray]:
    """Two named arguments as finite float arrays broadcast together (errors name them)."""
    (na, va), (nb, vb) = first, second
    a, b = finite_array(na, va, what), finite_array(nb, vb, what)
    try:
        a, b = np.broadcast_arrays(a, b)
    except ValueError:
        raise ValueError(
            f"{na} and {nb} must broadcast together, got shapes {a.shape} and {b.shape}"
        ) from None
    return a, b


class UnreachableError(ValueError):
    """A target point lies outside the annulus the arm can reach."""


@dataclass(frozen=True)
class Arm:
    """A two-link planar arm.

    Parameters
    ----------
    l1, l2 : float
        Link lengths in workspace units; positive, at most 1e9 (a bool is not a length).
    base : (float, float)
        Position of the shoulder joint in workspace units, finite.

    Raises
    ------
    TypeError
        For a length or base that is not numbers.
    ValueError
        For a length that is not positive, not finite or over 1e9, a base that is not two
        finite numbers.

    Examples
    --------
    >>> arm = Arm(35, 35, base=(50, 10))
    >>> elbow, tip = arm.forward(np.pi / 2, 0.0)
    >>> tip.round(6).tolist()
    [50.0, 80.0]
    """

    l1: float
    l2: float
    base: tuple[float, float] = field(default=(0.0, 0.0))

    def __post_init__(self) -> None:
        for name in ("l1", "l2"):
            object.__setattr__(self, name, length(name, getattr(self, name)))
        object.__setattr__(self, "base", position("base", self.base))

    @property
    def reach(self) -> tuple[float, float]:
        """The reachable distances from the base, ``(|l1 - l2|, l1 + l2)``."""
        return abs(self.l1 - self.l2), self.l1 + self.l2

    def forward(self, alpha: ArrayLike, beta: ArrayLike) -> tuple[NDArray, NDArray]:
        """Elbow and tip positions for joint angles ``alpha``, ``beta`` (radians).

        Parameters
        ----------
        alpha, beta : array_like
            Joint angles in radians, finite; broadcast against each other.

        Returns
        -------
        elbow, tip : ndarray
            Shape ``broadcast(alpha, beta).shape + (2,)``, workspace units.

        Raises
        ------
        TypeError
            For angles that are not numbers (``None``, strings).
        ValueError
            For a NaN or infinite angle, or shapes that do not broadcast.

        Examples
        --------
        >>> arm = Arm(1, 1)
        >>> _, tip = arm.forward([0.0, np.pi / 2], [0.0, np.pi / 2])
        >>> tip.round(6).tolist()
        [[2.0, 0.0], [1.0, 1.0]]
        """
        a, b = _broadcast_finite(("alpha", alpha), ("beta", beta), "finite angles in radians")
        base = np.asarray(self.base)
        elbow = base + self.l1 * np.stack([np.cos(a), np.sin(a)], axis=-1)
        ab = a - b
        tip = elbow + self.l2 * np.stack([np.cos(ab), np.sin(ab)], axis=-1)
        return elbow, tip

    def inverse(
        self, x: ArrayLike, y: ArrayLike, elbow: Literal["up", "down"] = "up"
    ) -> tuple[NDArray, NDArray]:
        """Joint angles that put the tip at ``(x, y)``, algebraically.

        With the base moved to the origin, ``d^2 = x^2 + y^2 = l1^2 + l2^2 + 2 l1 l2 cos(beta)``
        gives ``cos(beta)``; the branch fixes the sign of ``sin(beta)``; then
        ``alpha = atan2(y, x) + atan2(l2 sin(beta), l1 + l2 cos(beta))``.

        Parameters
        ----------
        x, y : array_like
            Target tip position(s) in workspace units; broadcast together.
        elbow : {"up", "down"}
            ``"up"`` gives ``sin(beta) >= 0`` (the elbow on the counter-clockwise side of the
            line from the base to the target), ``"down"`` gives ``sin(beta) <= 0``.

        Returns
        -------
        alpha, beta : ndarray
            Radians in ``[0, 2*pi)``, shaped like the broadcast inputs (0-d for scalars).

        Raises
        ------
        UnreachableError
            If any target's distance ``d`` from the base is outside ``|l1 - l2| <= d <= l1 + l2``.
            A target on either circle (arm stretched or folded) gives the single solution.

        Examples
        --------
        >>> arm = Arm(35, 35, base=(50, 10))
        >>> a, b = arm.inverse(60, 40, elbow="up")
        >>> arm.forward(a, b)[1].round(6).tolist()
        [60.0, 40.0]
        >>> bool(np.sin(b) >= 0)
        True
        """
        choice("elbow", elbow, ELBOWS)
        px, py = _broadcast_finite(("x", x), ("y", y), "finite target coordinates")
        dx = px - self.base[0]
        dy = py - self.base[1]
        scale = self.l1 + self.l2
        if scale < _TINY_LENGTH:
            # squares of such lengths underflow (l1 * l2 is 0 below 1e-162): solve the same
            # problem scaled to l1 + l2 = 1 (the angles do not depend on the scale)
            unit = Arm(self.l1 / scale, self.l2 / scale)
            try:
                with np.errstate(over="ignore"):  # a far target: unreachable either way
                    return unit.inverse(dx / scale, dy / scale, elbow=elbow)
            except UnreachableError:
                pass  # raised below, in this arm's own units
        d2 = dx * dx + dy * dy
        d = np.sqrt(d2)
        inner, outer = self.reach
        tol = _BOUNDARY_RTOL * (self.l1 + self.l2)
        bad = (d > outer + tol) | (d < inner - tol)
        if np.any(bad):
            k = np.flatnonzero(bad.ravel())[0]
            raise UnreachableError(
                f"target ({px.ravel()[k]:g}, {py.ravel()[k]:g}) is {d.ravel()[k]:.4g} from the "
                f"base {self.base}; this arm reaches distances from {inner:g} to {outer:g} "
                f"(|l1 - l2| to l1 + l2)"
            )
        cos_b = np.clip((d2 - self.l1**2 - self.l2**2) / (2.0 * self.l1 * self.l2), -1.0, 1.0)
        sin_b = np.sqrt(1.0 - cos_b * cos_b)
        if elbow == "down":
            sin_b = -sin_b
        beta = np.arctan2(sin_b, cos_b)
        alpha = np.arctan2(dy, dx) + np.arctan2(self.l2 * sin_b, self.l1 + self.l2 * cos_b)
        return np.mod(alpha, TWO_PI) % TWO_PI, np.mod(beta, TWO_PI) % TWO_PI
