"""The weighted wave-front: every grid step costs its true length, on grids of any dimension.

The plain wave (:mod:`course_lib.wavefront`) counts steps, so a diagonal step costs as much as
a side step and its equal-value contours are squares: many grid paths have the fewest steps
and some are far longer than others. Here a step along the Moore offset ``o`` (every
``o`` in ``{-1, 0, 1}^d`` but zero) costs ``|o|``, the Euclidean length in units of the grid
spacing: 1 for a side step, ``sqrt(2)`` for a diagonal of a square, ``sqrt(3)`` for one of a
cube. The cost-to-goal of every free cell is then a shortest-path problem on a graph with
positive weights, solved by Dijkstra's algorithm (``scipy.sparse.csgraph.dijkstra``), and
its contours are close to circles.

Cells are the grid's index tuples; ``occupied`` is any-shape boolean, each axis at least 3
long. ``wrap=True`` joins opposite edges (the torus of joint angles);
``corner_cutting=False`` forbids a diagonal step when every other corner of the box it
spans is occupied (in 2-D: both orthogonal neighbours, the rule of
:func:`course_lib.wavefront.wavefront`).
"""

from __future__ import annotations

import itertools
from functools import lru_cache

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.sparse import csr_matrix
from scipy.sparse.csgraph import dijkstra

from ._constants import MAX_GRID_NDIM
from ._validate import cell as grid_cell
from ._validate import check_memory, configuration, flag, instance, integer, readonly
from .cspace import CSpace
from .result import PlanResult

__all__ = [
    "moore_offsets",
    "grid_graph",
    "weighted_costs",
    "weighted_path",
    "weighted_wavefront_path",
    "MAX_CELLS",
]

#: The largest grid the weighted wave accepts: its graph holds up to ``(3**d - 1) / 2``
#: edges per cell at 20 bytes each (4M cells in 2-D is about 320 MiB).
MAX_CELLS = 1 << 22


def moore_offsets(ndim: int) -> NDArray[np.intp]:
    """All ``3**ndim - 1`` Moore offsets in ``{-1, 0, 1}^ndim``, lexicographic order.

    Examples
    --------
    >>> moore_offsets(2).tolist()
    [[-1, -1], [-1, 0], [-1, 1], [0, -1], [0, 1], [1, -1], [1, 0], [1, 1]]
    >>> len(moore_offsets(3))
    26

    ``ndim`` is an integer from 1 to 10 (a bool is not a count); the array is read-only for
    good (it is shared by every caller).
    """
    return _offsets(integer("ndim", ndim, low=1, high=MAX_GRID_NDIM))


@lru_cache(maxsize=8)
def _offsets(ndim: int) -> NDArray[np.intp]:
    offs = [o for o in itertools.product((-1, 0, 1), repeat=ndim) if any(o)]
    return readonly(np.array(offs, dtype=np.intp))


def _occupancy(occupied: ArrayLike) -> NDArray[np.bool_]:
    if occupied is None or isinstance(occupied, (str, bytes)):
        raise TypeError(f"occupied must be a boolean array, got {type(occupied).__name__}")
    occ = np.asarray(occupied)
    if occ.dtype != bool:
        raise TypeError(f"occupied must be a boolean array, got dtype {occ.dtype}")
    if occ.ndim > MAX_GRID_NDIM:
        raise ValueError(f"occupied must have at most {MAX_GRID_NDIM} axes, got shape {occ.shape}")
    if occ.ndim < 1 or min(occ.shape) < 3:
        raise ValueError(f"occupied needs every axis at least 3 long, got shape {occ.shape}")
    if occ.size > MAX_CELLS:
        raise ValueError(
            f"occupied has {occ.size:,} cells; the weighted wave takes at most {MAX_CELLS:,}"
        )
    half = (3**occ.ndim - 1) // 2
    check_memory(
        f"the weighted wave's graph ({occ.size:,} cells, up to {half * occ.size:,} edges)",
        # edges (two int64 ends, a float weight) twice over while the sparse matrix is built
        2 * 24 * half * occ.size,
    )
    return occ


def _cell(name: str, cell: ArrayLike, occ: NDArray[np.bool_]) -> int:
    c = grid_cell(name, cell, occ.shape)
    if occ[c]:
        raise ValueError(f"{name} cell {c} is occupied; it must be free")
    return int(np.ravel_multi_index(c, occ.shape))


def grid_graph(
    occupied: ArrayLike, *, wrap: bool = False, corner_cutting: bool = True
) -> csr_matrix:
    """The graph of allowed moves between free cells, weighted by step length.

    Entry ``[a, b]`` (flat indices, C order) is ``|o|`` for each free pair ``b = a + o``
    with ``o`` one of the "positive" half of :func:`moore_offsets` (first non-zero component
    +1); each undirected edge is stored once.

    Examples
    --------
    >>> g = grid_graph(np.zeros((3, 3), dtype=bool))
    >>> g.nnz, round(float(g.sum()), 6)  # 6 + 6 side steps, 4 + 4 diagonals
    (20, 23.313708)
    """
    occ = _occupancy(occupied)
    wrap, corner_cutting = flag("wrap", wrap), flag("corner_cutting", corner_cutting)
    s, d, w = _edges(occ, wrap, corner_cutting)
    return csr_matrix((w, (s, d)), shape=(occ.size, occ.size))


def _edges(
    occ: NDArray[np.bool_], wrap: bool, corner_cutting: bool
) -> tuple[NDArray[np.intp], NDArray[np.intp], NDArray[np.float64]]:
    """Flat-index ends and lengths of every allowed move, each undirected edge once."""
    shape = occ.shape
    idx = np.arange(occ.size).reshape(shape)
    free = ~occ
    axes = tuple(range(occ.ndim))
    src, dst, wts = [], [], []
    for o in moore_offsets(occ.ndim):
        if o[np.flatnonzero(o)[0]] < 0:
            continue  # the reverse of a kept offset
        shift = tuple(int(-k) for k in o)
        keep = free & np.roll(free, shift, axis=axes)
        if not wrap:
            for ax, k in enumerate(o):
                if k:
                    edge = [slice(None)] * occ.ndim
                    edge[ax] = slice(-1, None) if k > 0 else slice(0, 1)
                    keep[tuple(edge)] = False
        nz = np.flatnonzero(o)
        if not corner_cutting and len(nz) > 1:
            blocked = np.ones(shape, dtype=bool)
            for mask in itertools.product((0, 1), repeat=len(nz)):
                if 0 < sum(mask) < len(nz):
                    sub = np.zeros(occ.ndim, dtype=np.intp)
                    sub[nz] = np.array(mask) * o[nz]
                    blocked &= np.roll(occ, tuple(int(-k) for k in sub), axis=axes)
            keep &= ~blocked
        src.append(idx[keep])
        dst.append(np.roll(idx, shift, axis=axes)[keep])
        wts.append(np.full(src[-1].size, float(np.sqrt((o * o).sum()))))
    return tuple(np.concatenate(x) for x in (src, dst, wts))  # type: ignore[return-value]


def _free_dijkstra(
    occ: NDArray[np.bool_], goal: int, wrap: bool, corner_cutting: bool
) -> tuple[NDArray[np.float64], NDArray[np.intp]]:
    """Dijkstra from flat cell ``goal`` on the graph of the free cells only.

    The same graph as :func:`grid_graph`, with the occupied cells (most of a C-space grid)
    left out of the node set, so the compiled search never carries them. Returns per-cell
    costs (``inf`` where not reached or occupied) and predecessors (flat indices, -1 for
    none).
    """
    s, d, w = _edges(occ, wrap, corner_cutting)
    free = np.flatnonzero(~occ.ravel())
    compact = np.full(occ.size, -1, dtype=np.intp)
    compact[free] = np.arange(free.size)
    graph = csr_matrix((w, (compact[s], compact[d])), shape=(free.size, free.size))
    c, p = dijkstra(graph, directed=False, indices=compact[goal], return_predecessors=True)
    cost = np.full(occ.size, np.inf)
    cost[free] = c
    pred = np.full(occ.size, -1, dtype=np.intp)
    reached = p >= 0
    pred[free[reached]] = free[p[reached]]
    return cost, pred


def weighted_costs(
    occupied: ArrayLike, goal: ArrayLike, *, wrap: bool = False, corner_cutting: bool = True
) -> NDArray[np.float64]:
    """Cost to the goal of every cell, in grid spacings (side step 1, diagonal sqrt(2), ...).

    Parameters
    ----------
    occupied : array_like of bool, any shape
    goal : tuple of int
        The goal cell; must be free.
    wrap, corner_cutting : bool, keyword-only
        As for :func:`grid_graph`.

    Returns
    -------
    ndarray of float, shaped like ``occupied``
        0 at the goal, the length of the shortest allowed grid path for every free cell
        the wave reaches, ``inf`` for occupied and unreached cells.

    Examples
    --------
    >>> occ = np.zeros((3, 4), dtype=bool)
    >>> weighted_costs(occ, (0, 0)).round(3)
    array([[0.   , 1.   , 2.   , 3.   ],
           [1.   , 1.414, 2.414, 3.414],
           [2.   , 2.414, 2.828, 3.828]])
    """
    occ = _occupancy(occupied)
    wrap, corner_cutting = flag("wrap", wrap), flag("corner_cutting", corner_cutting)
    g = _cell("goal", goal, occ)
    cost, _ = _free_dijkstra(occ, g, wrap, corner_cutting)
    return cost.reshape(occ.shape)


def weighted_path(
    occupied: ArrayLike,
    start: ArrayLike,
    goal: ArrayLike,
    *,
    wrap: bool = False,
    corner_cutting: bool = True,
) -> NDArray[np.intp] | None:
    """The cells of a shortest weighted grid path from ``start`` to ``goal``, or None.

    Dijkstra from the goal records, for every cell it reaches, its predecessor: the next
    cell towards the goal on a shortest path. The path follows them from the start.

    Returns
    -------
    ndarray of int, shape (K, ndim), or None
        Start first, goal last, each step one allowed Moore move; ``None`` when no allowed
        grid path joins the two cells. Its summed step lengths equal
        ``weighted_costs(...)[start]``.

    Examples
    --------
    >>> occ = np.zeros((5, 5), dtype=bool)
    >>> occ[1:4, 2] = True
    >>> p = weighted_path(occ, (2, 0), (2, 4))  # round the wall, either side (a tie)
    >>> p[0].tolist(), p[-1].tolist(), len(p), sorted({int(abs(r - 2)) for r in p[:, 0]})
    ([2, 0], [2, 4], 5, [0, 1, 2])
    """
    occ = _occupancy(occupied)
    wrap, corner_cutting = flag("wrap", wrap), flag("corner_cutting", corner_cutting)
    s = _cell("start", start, occ)
    g = _cell("goal", goal, occ)
    _, pred = _free_dijkstra(occ, g, wrap, corner_cutting)
    if s != g and pred[s] < 0:
        return None
    cells = [s]
    while cells[-1] != g:  # each predecessor is one edge nearer the goal: at most N steps
        cells.append(int(pred[cells[-1]]))
    return np.stack(np.unravel_index(np.array(cells), occ.shape), axis=-1).astype(np.intp)


def weighted_wavefront_path(
    cspace: CSpace,
    start: ArrayLike,
    goal: ArrayLike,
    *,
    wrap: bool = False,
    corner_cutting: bool = True,
) -> PlanResult:
    """The weighted wave's path on a two-link C-space, as a :class:`PlanResult`.

    Like :func:`course_lib.wavefront.wavefront_path`, but shortest in grid length rather
    than in number of steps. ``path`` holds the cell samples (radians) from the start's
    cell to the goal's; ``status`` is ``"reached"`` or ``"unreachable"``.

    Examples
    --------
    >>> from course_lib.scenarios import PATH_1
    >>> r = weighted_wavefront_path(PATH_1.cspace(), PATH_1.start_q(), PATH_1.goal_q())
    >>> r.status, r.path.shape[1]
    ('reached', 2)
    """
    instance("cspace", cspace, CSpace)
    cells = []
    for name, q in (("start", start), ("goal", goal)):
        q = configuration(name, q)
        cells.append(tuple(int(k) for k in cspace.cell_of(q)))
    wrap, corner_cutting = flag("wrap", wrap), flag("corner_cutting", corner_cutting)
    path = weighted_path(
        cspace.occupied, cells[0], cells[1], wrap=wrap, corner_cutting=corner_cutting
    )
    if path is None:
        return PlanResult("unreachable", cspace.q_of(*cells[0])[None, :], 0)
    return PlanResult("reached", cspace.q_of(path[:, 0], path[:, 1]), len(path) - 1)
