"""A planar arm with three links, its exact collision test and its 3-D configuration space.

The conventions are the two-link arm's (:mod:`course_lib.kinematics`), one joint longer:
link 1 is at ``q1`` from the +x axis and each further joint angle is measured *clockwise*
from the previous link, so link ``k`` points along ``q1 - q2 - ... - qk``::

    p1 = base + l1 * (cos(q1), sin(q1))
    p2 = p1 + l2 * (cos(q1 - q2), sin(q1 - q2))
    tip = p2 + l3 * (cos(q1 - q2 - q3), sin(q1 - q2 - q3))

Angles are radians and every function broadcasts over leading axes; a configuration has a
last axis of 3. The C-space grid ``occupied[i, j, k]`` describes
``(angles[i], angles[j], angles[k])`` with ``angles[m] = m * 2*pi/N``, like the two-link
grid one axis longer. The two-link API is untouched.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ._constants import TWO_PI
from ._validate import (
    check_memory,
    configurations,
    finite_array,
    instance,
    length,
    number,
    position,
    readonly,
)
from .cspace import _SampleGrid
from .geometry import Workspace
from .kinematics import Arm

__all__ = [
    "Arm3",
    "CSpace3",
    "build_cspace3",
    "collides3",
    "MAX_CELLS3",
    "ARM3",
    "START3",
    "GOAL3",
]

#: The largest 3-D grid :func:`build_cspace3` agrees to make: 180**3 cells (2 deg). Its
#: occupancy is only 5.6 MiB, but the work grows with the cells: a finer grid is refused
#: before it starts, with the cells and MiB it would need.
MAX_CELLS3 = 180**3

# Configurations tested per vectorised block (keeps temporaries to a few MiB).
_CHUNK = 1 << 17


@dataclass(frozen=True)
class Arm3:
    """A three-link planar arm.

    Parameters
    ----------
    l1, l2, l3 : float
        Link lengths in workspace units; positive, at most 1e9 (a bool is not a length).
    base : (float, float)
        Position of the first joint, workspace units; two finite numbers (not bools).

    Raises
    ------
    TypeError
        For a length or base that is not numbers.
    ValueError
        For a length that is not positive, not finite or over 1e9, a base that is not two
        finite numbers of at most 1e9 in size.

    Examples
    --------
    >>> arm = Arm3(30, 25, 20, base=(50, 10))
    >>> arm.forward([np.pi / 2, 0.0, 0.0])[-1].round(6).tolist()
    [50.0, 85.0]
    """

    l1: float
    l2: float
    l3: float
    base: tuple[float, float] = field(default=(0.0, 0.0))

    def __post_init__(self) -> None:
        for name in ("l1", "l2", "l3"):
            object.__setattr__(self, name, length(name, getattr(self, name)))
        object.__setattr__(self, "base", position("base", self.base))

    @property
    def lengths(self) -> tuple[float, float, float]:
        """``(l1, l2, l3)``."""
        return self.l1, self.l2, self.l3

    def forward(self, q: ArrayLike) -> tuple[NDArray, NDArray, NDArray]:
        """Joint 2, joint 3 and tip positions for configurations ``q`` (radians).

        Parameters
        ----------
        q : array_like, shape (..., 3)
            ``(q1, q2, q3)``: link 1 from +x, then each joint clockwise from the link before.

        Returns
        -------
        p1, p2, tip : ndarray, shape (..., 2)
            Workspace units.

        Examples
        --------
        >>> arm = Arm3(1, 1, 1)
        >>> [p.round(6).tolist() for p in arm.forward([0.0, np.pi / 2, np.pi / 2])]
        [[1.0, 0.0], [1.0, -1.0], [0.0, -1.0]]
        """
        q = _configs("q", q)
        base = np.asarray(self.base)
        a1 = q[..., 0]
        a2 = a1 - q[..., 1]
        a3 = a2 - q[..., 2]
        p1 = base + self.l1 * np.stack([np.cos(a1), np.sin(a1)], axis=-1)
        p2 = p1 + self.l2 * np.stack([np.cos(a2), np.sin(a2)], axis=-1)
        tip = p2 + self.l3 * np.stack([np.cos(a3), np.sin(a3)], axis=-1)
        return p1, p2, tip

    def inverse(
        self, x: float, y: float, phi: float, elbow: Literal["up", "down"] = "up"
    ) -> NDArray[np.float64]:
        """A configuration putting the tip at ``(x, y)`` with link 3 pointing along ``phi``.

        Three joints for a two-dimensional target leave one degree of freedom; fixing the
        direction ``phi`` of the last link (radians from +x) removes it: joint 3 must sit at
        ``(x, y) - l3 (cos phi, sin phi)``, which is a two-link problem for links 1 and 2.

        Returns
        -------
        ndarray, shape (3,)
            Radians in ``[0, 2*pi)``.

        Raises
        ------
        UnreachableError
            When links 1 and 2 cannot reach that joint-3 position.

        Examples
        --------
        >>> arm = Arm3(30, 25, 20, base=(50, 10))
        >>> q = arm.inverse(30, 70, np.pi / 2)
        >>> arm.forward(q)[-1].round(6).tolist()
        [30.0, 70.0]
        """
        phi = number("phi", phi, unit="radians")
        wx = number("x", x) - self.l3 * math.cos(phi)
        wy = number("y", y) - self.l3 * math.sin(phi)
        q1, q2 = Arm(self.l1, self.l2, base=self.base).inverse(wx, wy, elbow=elbow)
        q3 = (float(q1) - float(q2) - phi) % TWO_PI
        return np.array([float(q1), float(q2), q3]) % TWO_PI


def _configs(name: str, q: ArrayLike) -> NDArray[np.float64]:
    """Finite configurations ``(..., 3)`` as a fresh float array (the shared vocabulary)."""
    return configurations(name, q, joints=3)


def collides3(arm: Arm3, workspace: Workspace, q: ArrayLike) -> NDArray[np.bool_]:
    """The exact collision test of the three-link arm at any configurations, no grid.

    True where any link leaves the workspace box or touches an obstacle (closed sets).

    Examples
    --------
    >>> from course_lib.geometry import Circle
    >>> ws = Workspace(obstacles=[Circle((50, 60), 5)])
    >>> q = [[np.pi / 2, 0, 0], [np.pi / 2, np.pi / 2, 0]]  # straight up; bent right
    >>> collides3(Arm3(30, 25, 20, base=(50, 10)), ws, q).tolist()
    [True, False]
    """
    instance("arm", arm, Arm3)
    instance("workspace", workspace, Workspace)
    p1, p2, tip = arm.forward(q)
    base = np.broadcast_to(np.asarray(arm.base), p1.shape)
    hit = workspace.segment_collides(base, p1)
    hit = hit | workspace.segment_collides(p1, p2)
    return hit | workspace.segment_collides(p2, tip)


@dataclass(frozen=True, eq=False)
class CSpace3(_SampleGrid):
    """The sampled C-space of a three-link arm.

    Attributes
    ----------
    occupied : ndarray of bool, shape (N, N, N), read-only
        ``occupied[i, j, k]`` is True when ``(angles[i], angles[j], angles[k])`` collides.
        A copy over immutable memory: it cannot be made writeable again.
    angles : ndarray, shape (N,), read-only
        Sample angles of every joint, radians, ``m * 2*pi/N``; read-only for good too.
    resolution_deg : float
        ``360 / N``.
    arm : Arm3
    workspace : Workspace
    """

    occupied: NDArray[np.bool_]
    angles: NDArray[np.float64]
    resolution_deg: float
    arm: Arm3
    workspace: Workspace

    def __post_init__(self) -> None:
        if not isinstance(self.occupied, np.ndarray):
            raise TypeError(
                f"occupied must be a cubic bool array, got {type(self.occupied).__name__}"
            )
        occ = self.occupied
        if occ.dtype != bool:
            raise TypeError(f"occupied must be a cubic bool array, got dtype {occ.dtype}")
        if occ.ndim != 3 or len(set(occ.shape)) != 1 or occ.shape[0] < 1:
            raise ValueError(f"occupied must be a cubic bool array, got shape {occ.shape}")
        object.__setattr__(self, "occupied", readonly(occ))
        n = occ.shape[0]
        angles = finite_array("angles", self.angles, "finite sample angles in radians")
        if angles.shape != (n,):
            raise ValueError(f"angles must have shape ({n},), one per sample, got {angles.shape}")
        object.__setattr__(self, "angles", readonly(angles))
        object.__setattr__(
            self,
            "resolution_deg",
            number("resolution_deg", self.resolution_deg, low=0, strict=True),
        )
        instance("arm", self.arm, Arm3)
        instance("workspace", self.workspace, Workspace)

    def cell_of(self, q: ArrayLike) -> tuple[int, int, int]:
        """Indices of the nearest sample to one configuration (angles modulo 2*pi).

        Examples
        --------
        >>> cs = build_cspace3(Arm3(30, 25, 20, base=(50, 10)), Workspace(), 30)
        >>> cs.cell_of(np.radians([359, 31, 90]))
        (0, 1, 3)
        """
        q = _configs("q", q)
        if q.shape != (3,):
            raise ValueError(f"q must be one configuration, shape (3,), got {q.shape}")
        k = self._nearest(q)
        return int(k[0]), int(k[1]), int(k[2])

    def q_of(self, cells: ArrayLike) -> NDArray[np.float64]:
        """Configurations of cells given as an integer array of shape ``(..., 3)``.

        Indices are taken modulo ``N``; floats and bools are a ``TypeError`` (never
        truncated), another last axis a ``ValueError``.

        Examples
        --------
        >>> cs = build_cspace3(Arm3(30, 25, 20, base=(50, 10)), Workspace(), 30)
        >>> np.degrees(cs.q_of([0, 1, 12])).round(6).tolist()
        [0.0, 30.0, 0.0]
        """
        if cells is None or isinstance(cells, (str, bytes)):
            raise TypeError(f"cells must be integer cell indices, shape (..., 3), got {cells!r}")
        idx = np.asarray(cells)
        if idx.dtype.kind not in "iu":
            raise TypeError(f"cells must be integer cell indices, shape (..., 3), got {idx.dtype}")
        if idx.shape[-1:] != (3,):
            raise ValueError(f"cells must have a last axis of 3, got shape {idx.shape}")
        return self.angles[idx.astype(np.intp) % self.n]

    @property
    def nbytes(self) -> int:
        """Bytes held by the occupancy grid."""
        return int(self.occupied.nbytes)


def build_cspace3(arm: Arm3, workspace: Workspace, resolution_deg: float = 10.0) -> CSpace3:
    """Sample every ``(q1, q2, q3)`` on a regular 3-D grid and mark the colliding ones.

    Links 1 and 2 depend on ``(q1, q2)`` only, so they are tested once on the ``N**2``
    poses; link 3 is tested, in blocks of ``(q1, q2)`` rows, only where links 1 and 2 are
    free. Every cell agrees with :func:`collides3` at its configuration.

    Parameters
    ----------
    arm : Arm3
    workspace : Workspace
    resolution_deg : float
        Grid spacing in degrees; ``N = round(360 / resolution_deg)`` samples per joint, at
        least 3, at most ``MAX_CELLS3`` cells in all (2 deg).

    Returns
    -------
    CSpace3

    Raises
    ------
    ValueError
        For a bad resolution, or one whose grid exceeds :data:`MAX_CELLS3` (before any
        allocation; the message gives cells and MiB).

    Examples
    --------
    >>> cs = build_cspace3(Arm3(30, 25, 20, base=(50, 10)), Workspace(), 10)
    >>> cs.occupied.shape, bool(cs.occupied[9, 0, 0]), bool(cs.occupied[27, 0, 0])
    ((36, 36, 36), False, True)
    """
    instance("arm", arm, Arm3)
    instance("workspace", workspace, Workspace)
    r = number("resolution_deg", resolution_deg, low=0, strict=True, unit="degrees")
    n = int(round(360.0 / r))
    if n < 3:
        raise ValueError(f"resolution_deg={r:g} gives {n} samples per joint; use at most 120")
    if n**3 > MAX_CELLS3:
        raise ValueError(
            f"resolution_deg={r:g} needs a {n}^3 grid ({n**3:,} cells, {n**3 / 2**20:,.1f} MiB "
            f"of occupancy); the limit is {MAX_CELLS3:,} cells, i.e. resolution_deg >= 2"
        )
    # the occupancy, link 2's (n, n) poses and one block of link-3 float temporaries
    check_memory(
        f"a 3-link C-space ({n}^3 cells)", n**3 + 40 * n * n + 48 * _CHUNK, budget_mib=None
    )
    angles = np.arange(n) * (TWO_PI / n)
    # links 1 and 2 of every (q1, q2), by the same arithmetic as Arm3.forward (so a link
    # that only touches a wall is judged exactly as collides3 judges it)
    q12 = np.zeros((n, n, 3))
    q12[..., 0] = angles[:, None]
    q12[..., 1] = angles[None, :]
    p1, p2, _ = arm.forward(q12)
    base = np.broadcast_to(np.asarray(arm.base), p1.shape)
    link12 = workspace.segment_collides(base, p1) | workspace.segment_collides(p1, p2)
    occupied = np.ones((n, n, n), dtype=bool)
    rows = np.argwhere(~link12)  # (R, 2): the (i, j) whose first two links are free
    block = max(1, _CHUNK // n)
    for lo in range(0, len(rows), block):
        ij = rows[lo : lo + block]
        q = np.empty((len(ij), n, 3))
        q[..., 0] = angles[ij[:, 0]][:, None]
        q[..., 1] = angles[ij[:, 1]][:, None]
        q[..., 2] = angles[None, :]
        _, start, tip = arm.forward(q)
        occupied[ij[:, 0], ij[:, 1]] = workspace.segment_collides(start, tip)
    return CSpace3(occupied, angles, 360.0 / n, arm, workspace)


#: The course's three-link arm: links 30, 25 and 20 on the two-link arm's base ``(50, 10)``,
#: in the same room (:data:`course_lib.scenarios.WORKSPACE`).
ARM3 = Arm3(30.0, 25.0, 20.0, base=(50.0, 10.0))

#: Its task, like ``PATH_1``'s: the tip from ``(20, 70)``, last link pointing at 120 deg
#: from +x, elbows up (:data:`START3`) to ``(60, 40)``, last link at -30 deg (:data:`GOAL3`).
#: The straight joint-space line between them hits the disc.
#: Both are read-only for good (over immutable memory): ``START3[:] = 9`` raises.
START3 = readonly(ARM3.inverse(20, 70, math.radians(120)))
GOAL3 = readonly(ARM3.inverse(60, 40, math.radians(-30)))
