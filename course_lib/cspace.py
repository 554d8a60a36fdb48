"""The configuration space: every ``(alpha, beta)`` on a grid, marked free or occupied.

``occupied[i, j]`` describes ``(alphas[i], betas[j])`` with ``alphas[i] = i * d``,
``betas[j] = j * d`` and ``d = 2*pi / N``. Both joints are periodic, so the grid is a torus:
row ``N - 1`` neighbours row ``0``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ._budget import allocating
from ._constants import TWO_PI
from ._validate import configurations, instance, number, readonly
from .geometry import Workspace, contact_tolerance
from .kinematics import Arm

__all__ = ["CSpace", "build_cspace", "collides", "MAX_CELLS", "grid_size"]

#: The largest grid ``build_cspace`` agrees to make: 8192 x 8192 cells (0.044 deg). The
#: occupancy alone is then 64 MiB, and a potential field over it several times that.
MAX_CELLS = 8192 * 8192

# Work on blocks of about this many configurations at a time, so temporaries stay small.
_CHUNK_CELLS = 1 << 16


def grid_size(resolution_deg: float) -> int:
    """Samples per joint for a resolution in degrees: ``round(360 / resolution_deg)``.

    Raises ``ValueError`` for a non-positive or non-finite resolution, one coarser than
    120 deg (fewer than 3 samples), or one whose grid would exceed :data:`MAX_CELLS`.

    Examples
    --------
    >>> grid_size(1.0), grid_size(0.25), grid_size(0.7)
    (360, 1440, 514)
    """
    r = number("resolution_deg", resolution_deg, low=0, strict=True, unit="degrees")
    side = 360.0 / r  # may be inf for a subnormal resolution
    limit = math.isqrt(MAX_CELLS)
    if not side < 1e12:  # far past the limit: say it in floats (no int overflow, no inf)
        raise ValueError(
            f"resolution_deg={r:.3g} needs about {side:.3g} samples per joint "
            f"({side * side:.3g} cells); the limit is {MAX_CELLS:,} cells, i.e. "
            f"resolution_deg >= {360 / limit:.3f}"
        )
    n = int(round(side))
    if n < 3:
        raise ValueError(f"resolution_deg={r:g} gives {n} samples per joint; use at most 120")
    if n * n > MAX_CELLS:
        cells = n * n
        raise ValueError(
            f"resolution_deg={r:g} needs a {n} x {n} grid ({cells:,} cells, "
            f"{cells / 2**20:,.0f} MiB for the occupancy alone and about "
            f"{cells * 8 * 4 / 2**30:,.1f} GiB for a potential field over it); "
            f"the limit is {MAX_CELLS:,} cells, i.e. resolution_deg >= {360 / limit:.3f}"
        )
    return n


class _SampleGrid:
    """What every sampled C-space shares: ``N`` samples per joint at ``m * 2*pi/N``, a torus.

    The base of :class:`CSpace` and of the three-link :class:`~course_lib.arm3.CSpace3`, so
    that the grid's spacing and its nearest-sample rule are written once. A subclass has an
    ``occupied`` array with ``N`` samples along every axis.
    """

    occupied: NDArray[np.bool_]

    @property
    def n(self) -> int:
        """Samples per joint."""
        return self.occupied.shape[0]

    @property
    def step(self) -> float:
        """Grid spacing in radians."""
        return TWO_PI / self.n

    def _nearest(self, q: NDArray[np.float64]) -> NDArray[np.intp]:
        """The index of the nearest sample to every angle of ``q`` (radians, modulo 2*pi)."""
        return np.rint(np.mod(q, TWO_PI) / self.step).astype(np.intp) % self.n


@dataclass(frozen=True, eq=False)
class CSpace(_SampleGrid):
    """A sampled configuration space.

    Attributes
    ----------
    occupied : ndarray of bool, shape (N, N)
        ``occupied[i, j]`` is True when ``(alphas[i], betas[j])`` collides.
    alphas, betas : ndarray, shape (N,)
        Sample angles in radians, ``k * 2*pi/N``.
    resolution_deg : float
        The grid spacing actually used, ``360 / N`` degrees.
    arm : Arm
    workspace : Workspace

    Notes
    -----
    A C-space is shared (``Scenario.cspace()`` caches one for everyone), so its arrays are
    read-only copies whose memory the caller does not own: an in-place write such as
    ``cs.alphas *= 180 / np.pi`` raises ``ValueError`` and so does switching the flag back
    (``cs.alphas.flags.writeable = True``). Convert a copy instead: ``np.degrees(cs.alphas)``.

    Examples
    --------
    >>> cs = CSpace.from_occupancy(np.eye(3, dtype=bool))
    >>> cs.alphas *= 2
    Traceback (most recent call last):
    ...
    ValueError: output array is read-only
    """

    occupied: NDArray[np.bool_]
    alphas: NDArray[np.float64]
    betas: NDArray[np.float64]
    resolution_deg: float
    arm: Arm
    workspace: Workspace

    def __post_init__(self) -> None:
        occ = self.occupied
        if not isinstance(occ, np.ndarray) or occ.dtype != bool:
            raise TypeError(
                "occupied must be a bool ndarray (CSpace.from_occupancy converts other grids), "
                f"got {type(occ).__name__}"
                + (f" of {occ.dtype}" if isinstance(occ, np.ndarray) else "")
            )
        if occ.ndim != 2 or occ.shape[0] != occ.shape[1] or occ.shape[0] < 1:
            raise ValueError(f"occupied must be a square (N, N) bool array, got shape {occ.shape}")
        n = occ.shape[0]
        # planners read the grid and everyone shares it: nobody may write into it
        object.__setattr__(self, "occupied", readonly(occ))
        for name in ("alphas", "betas"):
            angles = np.asarray(getattr(self, name))
            if angles.shape != (n,) or angles.dtype.kind not in "iuf":
                raise ValueError(f"{name} must be {n} sample angles (radians), got {angles.shape}")
            if not np.all(np.isfinite(angles)):
                raise ValueError(f"{name} must be finite")
            object.__setattr__(self, name, readonly(angles.astype(float)))
        r = number("resolution_deg", self.resolution_deg, low=0, strict=True, unit="degrees")
        if not math.isclose(r, 360.0 / n, rel_tol=1e-9):
            raise ValueError(
                f"resolution_deg must be the spacing of the {n} x {n} grid, 360 / {n} = "
                f"{360.0 / n:g} degrees, got {r:g}"
            )
        instance("arm", self.arm, Arm)
        instance("workspace", self.workspace, Workspace)

    @classmethod
    def from_occupancy(
        cls,
        occupied: ArrayLike,
        arm: Arm | None = None,
        workspace: Workspace | None = None,
    ) -> CSpace:
        """A C-space from a given ``(N, N)`` bool grid (for hand-made and test grids).

        Raises ``TypeError`` for a grid that is not bools or integers, ``ValueError`` for
        integers other than 0 and 1 or a grid that is not square.

        Examples
        --------
        >>> cs = CSpace.from_occupancy(np.eye(4, dtype=bool))
        >>> cs.n, cs.resolution_deg
        (4, 90.0)
        >>> CSpace.from_occupancy(np.full((4, 4), 2))
        Traceback (most recent call last):
        ...
        ValueError: occupied must be a grid of bools (or 0/1), it holds 2
        """
        occ = np.asarray(occupied)
        if occ.dtype.kind not in "biu":
            raise TypeError(f"occupied must be a grid of bools (or 0/1), got dtype {occ.dtype}")
        if occ.dtype.kind != "b" and occ.size and not np.all((occ == 0) | (occ == 1)):
            bad = occ.reshape(-1)[np.flatnonzero((occ != 0) & (occ != 1))[0]]
            raise ValueError(f"occupied must be a grid of bools (or 0/1), it holds {bad}")
        occ = occ.astype(bool)
        n = occ.shape[0] if occ.ndim == 2 else 0
        angles = np.arange(n) * (TWO_PI / max(n, 1))
        return cls(
            occupied=occ,
            alphas=angles,
            betas=angles.copy(),
            resolution_deg=360.0 / max(n, 1),
            arm=arm if arm is not None else Arm(1.0, 1.0),
            workspace=workspace if workspace is not None else Workspace(),
        )

    def cell_of(self, q: ArrayLike) -> tuple[NDArray[np.intp], NDArray[np.intp]]:
        """Indices ``(i, j)`` of the nearest sample to ``q = (alpha, beta)``, modulo 2*pi.

        Raises ``TypeError`` for what is not numbers and ``ValueError`` for a NaN, an
        infinity or a last axis other than 2 (there is no nearest sample to those).

        Examples
        --------
        >>> cs = build_cspace(Arm(35, 35, base=(50, 10)), Workspace(), resolution_deg=10)
        >>> [int(k) for k in cs.cell_of([np.radians(359), np.radians(14)])]
        [0, 1]
        """
        k = self._nearest(configurations("q", q))
        return k[..., 0], k[..., 1]

    def q_of(self, i: ArrayLike, j: ArrayLike) -> NDArray[np.float64]:
        """The configuration ``(alphas[i], betas[j])`` of cell ``(i, j)``, shape ``(..., 2)``.

        Indices are integers, taken modulo ``N``.

        Examples
        --------
        >>> CSpace.from_occupancy(np.zeros((4, 4), dtype=bool)).q_of(1, 6).round(4).tolist()
        [1.5708, 3.1416]
        """
        for name, k in (("i", i), ("j", j)):
            if np.asarray(k).dtype.kind not in "iu":
                raise TypeError(
                    f"{name} must be an integer cell index (or array of them), got {k!r}"
                )
        try:
            i, j = np.broadcast_arrays(np.asarray(i), np.asarray(j))
        except ValueError:
            raise ValueError(
                f"i and j must broadcast together, got shapes {np.shape(i)} and {np.shape(j)}"
            ) from None
        return np.stack([self.alphas[i % self.n], self.betas[j % self.n]], axis=-1)

    def is_free(self, q: ArrayLike) -> NDArray[np.bool_]:
        """True where the nearest sample to ``q`` is free.

        Always a bool ndarray of shape ``q.shape[:-1]`` (0-d for one configuration; use
        ``bool(cs.is_free(q))`` or ``if cs.is_free(q):`` for one).

        Examples
        --------
        >>> cs = CSpace.from_occupancy(np.eye(4, dtype=bool))
        >>> cs.is_free([0.0, 0.0]), cs.is_free([[0.0, 0.0], [0.0, np.pi]]).tolist()
        (array(False), [False, True])
        """
        i, j = self.cell_of(q)
        return np.asarray(~self.occupied[i, j])

    @property
    def extent_deg(self) -> tuple[float, float, float, float]:
        """``imshow`` extent in degrees with each sample at the centre of its pixel."""
        h = self.resolution_deg / 2
        return (-h, 360 - h, -h, 360 - h)


def collides(arm: Arm, workspace: Workspace, alpha: ArrayLike, beta: ArrayLike) -> NDArray:
    """The exact collision test at any configurations (broadcasting), no grid.

    The same contact rule as :func:`build_cspace` (see :mod:`course_lib.geometry`): at every
    sample of a C-space the two agree.

    Examples
    --------
    >>> from course_lib.geometry import Circle
    >>> ws = Workspace(obstacles=[Circle((50, 60), 5)])
    >>> collides(Arm(35, 35, base=(50, 10)), ws, np.pi / 2, [0.0, np.pi / 2]).tolist()
    [True, False]
    """
    instance("arm", arm, Arm)
    instance("workspace", workspace, Workspace)
    elbow, tip = arm.forward(alpha, beta)
    base = np.broadcast_to(np.asarray(arm.base), elbow.shape)
    return workspace.segment_collides(base, elbow) | workspace.segment_collides(elbow, tip)


def build_cspace(arm: Arm, workspace: Workspace, resolution_deg: float = 1.0) -> CSpace:
    """Sample every ``(alpha, beta)`` on a regular grid and mark the colliding ones.

    A configuration is occupied when either link segment (base to elbow, elbow to tip) leaves
    the workspace box or touches an obstacle. Link 1 depends on ``alpha`` only, so it is
    tested once per row and rows where it already collides are filled without testing link 2;
    the rest is done in blocks of rows, each block one vectorised test.

    Parameters
    ----------
    arm : Arm
        Link lengths and base position, in workspace units.
    workspace : Workspace
        Walls and obstacles; a link touching either is a collision.
    resolution_deg : float
        Grid spacing in degrees; ``N = round(360 / resolution_deg)`` samples per joint. The
        spacing used is ``360 / N`` (equal to the request whenever it divides 360).

    Returns
    -------
    CSpace
        ``occupied[i, j]`` is True when ``(alphas[i], betas[j])`` collides.

    Raises
    ------
    TypeError
        For an ``arm`` that is not an :class:`Arm` or a ``workspace`` that is not a
        :class:`Workspace`, or a resolution that is not a number.
    ValueError
        Before allocating anything large, when the grid would exceed :data:`MAX_CELLS`
        (a :class:`~course_lib.MemoryBudgetError` when over the memory budget).

    Examples
    --------
    >>> cs = build_cspace(Arm(35, 35, base=(50, 10)), Workspace(), resolution_deg=10)
    >>> cs.occupied.shape
    (36, 36)
    >>> bool(cs.is_free([np.pi / 2, 0.0])), bool(cs.is_free([-np.pi / 2, 0.0]))
    (True, False)
    """
    instance("arm", arm, Arm)
    instance("workspace", workspace, Workspace)
    n = grid_size(resolution_deg)
    with allocating(f"build_cspace at {resolution_deg:g} deg ({n} x {n} cells)", 3 * n * n):
        angles = np.arange(n) * (TWO_PI / n)
        base = np.asarray(arm.base)
        elbows = base + arm.l1 * np.stack([np.cos(angles), np.sin(angles)], axis=-1)
        link1 = workspace.segment_collides(base, elbows)

        occupied = np.ones((n, n), dtype=bool)
        rows = np.flatnonzero(~link1)
        # Link 2 of row i can only reach an obstacle whose bounding circle is within l2 of the
        # elbow; other (row, obstacle) pairs are skipped.
        near = [
            np.hypot(*(elbows - np.asarray(c)).T) <= arm.l2 + r
            for c, r in (ob.bounding_circle for ob in workspace.obstacles)
        ]
        # the box with the same contact tolerance as Workspace.segment_collides
        tol = contact_tolerance(*workspace.bounds)
        xmin, xmax, ymin, ymax = np.add(workspace.bounds, (-tol, tol, -tol, tol))
        # alpha_i - beta_j = (i - j) d, so link 2's direction is a table look-up, not trig: row
        # n - 1 - i of these windows over the reversed, doubled table holds (i - j) mod n, j = 0..
        l2_cos, l2_sin = (
            np.lib.stride_tricks.sliding_window_view(np.tile(arm.l2 * f(angles), 2)[::-1], n)
            for f in (np.cos, np.sin)
        )
        block = max(1, _CHUNK_CELLS // n)
        for start in range(0, rows.size, block):
            r = rows[start : start + block]
            e = elbows[r][:, None, :]
            tx = e[..., 0] + l2_cos[n - 1 - r]
            ty = e[..., 1] + l2_sin[n - 1 - r]
            # the elbow is inside the (convex) box, so link 2 is inside exactly when the tip is
            occ = (tx < xmin) | (tx > xmax) | (ty < ymin) | (ty > ymax)
            for ob, near_ob in zip(workspace.obstacles, near):
                sub = np.flatnonzero(near_ob[r])
                if sub.size == 0:
                    continue
                occ[sub] |= ob.segment_hits(e[sub], np.stack([tx[sub], ty[sub]], axis=-1))
            occupied[r] = occ
        return CSpace(
            occupied=occupied,
            alphas=angles,
            betas=angles.copy(),
            resolution_deg=360.0 / n,
            arm=arm,
            workspace=workspace,
        )
