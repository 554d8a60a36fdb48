"""The configuration space: every ``(alpha, beta)`` on a grid, marked free or occupied.

``occupied[i, j]`` describes ``(alphas[i], betas[j])`` with ``alphas[i] = i * d``,
``betas[j] = j * d`` and ``d = 2*pi / N``. Both joints are periodic, so the grid is a torus:
row ``N - 1`` neighbours row ``0``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ._validate import number
from .geometry import Workspace
from .kinematics import Arm

__all__ = ["CSpace", "build_cspace", "MAX_CELLS", "grid_size"]

TWO_PI = 2.0 * np.pi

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
    n = int(round(360.0 / r))
    if n < 3:
        raise ValueError(f"resolution_deg={r:g} gives {n} samples per joint; use at most 120")
    if n * n > MAX_CELLS:
        cells = n * n
        raise ValueError(
            f"resolution_deg={r:g} needs a {n} x {n} grid ({cells:,} cells, "
            f"{cells / 2**20:,.0f} MiB for the occupancy alone and about "
            f"{cells * 8 * 4 / 2**30:,.1f} GiB for a potential field over it); "
            f"the limit is {MAX_CELLS:,} cells, i.e. resolution_deg >= {360 / 8192:.3f}"
        )
    return n


@dataclass(frozen=True, eq=False)
class CSpace:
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
    """

    occupied: NDArray[np.bool_]
    alphas: NDArray[np.float64]
    betas: NDArray[np.float64]
    resolution_deg: float
    arm: Arm
    workspace: Workspace

    def __post_init__(self) -> None:
        occ = np.asarray(self.occupied)
        if occ.ndim != 2 or occ.shape[0] != occ.shape[1] or occ.dtype != bool:
            raise ValueError(f"occupied must be a square bool array, got {occ.dtype} {occ.shape}")
        occ = occ.copy() if occ.flags.writeable else occ
        occ.flags.writeable = False  # planners read the grid; none may write into it
        object.__setattr__(self, "occupied", occ)

    @classmethod
    def from_occupancy(
        cls,
        occupied: ArrayLike,
        arm: Arm | None = None,
        workspace: Workspace | None = None,
    ) -> CSpace:
        """A C-space from a given ``(N, N)`` bool grid (for hand-made and test grids).

        Examples
        --------
        >>> cs = CSpace.from_occupancy(np.eye(4, dtype=bool))
        >>> cs.n, cs.resolution_deg
        (4, 90.0)
        """
        occ = np.array(occupied, dtype=bool)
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

    @property
    def n(self) -> int:
        """Samples per joint."""
        return self.occupied.shape[0]

    @property
    def step(self) -> float:
        """Grid spacing in radians."""
        return TWO_PI / self.n

    def cell_of(self, q: ArrayLike) -> tuple[NDArray[np.intp], NDArray[np.intp]]:
        """Indices ``(i, j)`` of the nearest sample to ``q = (alpha, beta)``, modulo 2*pi.

        Examples
        --------
        >>> cs = build_cspace(Arm(35, 35, base=(50, 10)), Workspace(), resolution_deg=10)
        >>> [int(k) for k in cs.cell_of([np.radians(359), np.radians(14)])]
        [0, 1]
        """
        q = np.asarray(q, dtype=float)
        if q.shape[-1:] != (2,):
            raise ValueError(f"a configuration needs a last axis of 2, got shape {q.shape}")
        k = np.rint(np.mod(q, TWO_PI) / self.step).astype(np.intp) % self.n
        return k[..., 0], k[..., 1]

    def q_of(self, i: ArrayLike, j: ArrayLike) -> NDArray[np.float64]:
        """The configuration ``(alphas[i], betas[j])`` of cell ``(i, j)``, shape ``(..., 2)``."""
        i, j = np.broadcast_arrays(np.asarray(i), np.asarray(j))
        return np.stack([self.alphas[i % self.n], self.betas[j % self.n]], axis=-1)

    def is_free(self, q: ArrayLike) -> NDArray[np.bool_] | bool:
        """True where the nearest sample to ``q`` is free."""
        i, j = self.cell_of(q)
        free = ~self.occupied[i, j]
        return bool(free) if np.ndim(free) == 0 else free

    @property
    def extent_deg(self) -> tuple[float, float, float, float]:
        """``imshow`` extent in degrees with each sample at the centre of its pixel."""
        h = self.resolution_deg / 2
        return (-h, 360 - h, -h, 360 - h)


def collides(arm: Arm, workspace: Workspace, alpha: ArrayLike, beta: ArrayLike) -> NDArray:
    """The exact collision test at any configurations (broadcasting), no grid.

    Examples
    --------
    >>> from course_lib.geometry import Circle
    >>> ws = Workspace(obstacles=[Circle((50, 60), 5)])
    >>> collides(Arm(35, 35, base=(50, 10)), ws, np.pi / 2, [0.0, np.pi / 2]).tolist()
    [True, False]
    """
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
    ValueError
        Before allocating anything large, when the grid would exceed :data:`MAX_CELLS`.

    Examples
    --------
    >>> cs = build_cspace(Arm(35, 35, base=(50, 10)), Workspace(), resolution_deg=10)
    >>> cs.occupied.shape
    (36, 36)
    >>> bool(cs.is_free([np.pi / 2, 0.0])), bool(cs.is_free([-np.pi / 2, 0.0]))
    (True, False)
    """
    if not isinstance(arm, Arm):
        raise ValueError(f"arm must be an Arm, got {arm!r}")
    if not isinstance(workspace, Workspace):
        raise ValueError(f"workspace must be a Workspace, got {workspace!r}")
    n = grid_size(resolution_deg)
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
    xmin, xmax, ymin, ymax = workspace.bounds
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
