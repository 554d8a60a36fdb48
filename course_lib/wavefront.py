"""The wave-front planner of the course notes (section 4.2) and a dense path re-check.

The planner works on any boolean occupancy grid, of any number of dimensions: the two-link
arm's C-space is a 2-D grid, a three-joint arm's a 3-D one. The grid is labelled from the
goal outwards: obstacle cells ``1``, the goal cell ``2``, and every free cell the wave
reaches ``2 +`` its number of Moore steps to the goal (all ``3**ndim - 1`` neighbours: 8 in
2-D, 26 in 3-D); free cells the wave never reaches keep ``0``. A path then runs from the
start cell down the labels, one Moore step and exactly one value at a time, so no grid path
has fewer steps.

The labelling is a breadth-first search done one wave ring at a time: the whole ring is
expanded with a few array operations over a prebuilt ``(cells, 3**ndim - 1)`` neighbour
table of the flattened grid, so there is one Python iteration per ring, never one per cell.

``wrap=True`` joins the grid's opposite edges along every axis (joint angles are periodic,
so the C-space is a torus: a step from ``359`` deg to ``0`` deg is one step).
``corner_cutting=False`` forbids a diagonal step when every other corner of the unit box it
crosses is occupied (in 2-D: the two orthogonal neighbours it squeezes between), in the
labelling and in the path. The rule is the same seen from either end of the step, so the
moves stay undirected.

:func:`wave_labels` and :func:`wave_path` are the grid-level functions (cells as index
tuples); :func:`wavefront` and :func:`wavefront_path` are thin wrappers that take a
:class:`~course_lib.cspace.CSpace` and configurations in radians.
"""

from __future__ import annotations

import itertools
import math
from functools import lru_cache

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ._constants import MAX_GRID_NDIM, TWO_PI
from ._validate import cell as grid_cell
from ._validate import (
    check_memory,
    configuration,
    flag,
    instance,
    integer,
    number,
    readonly,
    step_counts,
)
from ._validate import path as path_of
from .cspace import CSpace, collides
from .geometry import Workspace
from .kinematics import Arm
from .result import PlanResult

__all__ = [
    "wave_labels",
    "wave_path",
    "wavefront",
    "wavefront_path",
    "first_collision",
    "MOORE_STEPS",
    "moore_steps",
]

#: The eight Moore steps ``(di, dj)`` in ``(alpha, beta)`` index space, in compass order
#: (each 45 deg clockwise from the one before when ``alpha`` is drawn along x). In 2-D the
#: wave and the path use the steps in this order (it breaks the last ties of the path).
MOORE_STEPS: tuple[tuple[int, int], ...] = (
    (0, 1),
    (1, 1),
    (1, 0),
    (1, -1),
    (0, -1),
    (-1, -1),
    (-1, 0),
    (-1, 1),
)

_CHUNK_POINTS = 1 << 16
# neighbour tables up to this size are cached (0.5 deg in 2-D: 33 MiB)
_CACHE_MAX_BYTES = 40 * 2**20


def moore_steps(ndim: int) -> tuple[tuple[int, ...], ...]:
    """The ``3**ndim - 1`` Moore steps of an ``ndim``-dimensional grid, in the planner's order.

    In 2-D they are :data:`MOORE_STEPS` (compass order); otherwise every offset in
    ``{-1, 0, 1}**ndim`` except zero, in lexicographic order.

    Parameters
    ----------
    ndim : int
        Axes of the grid, 1 to 10 (a bool is not a count).

    Raises
    ------
    TypeError
        For an ``ndim`` that is not an integer.
    ValueError
        For ``ndim`` below 1 or above 10 (25 axes would list 8.5e11 steps).

    Examples
    --------
    >>> moore_steps(1)
    ((-1,), (1,))
    >>> len(moore_steps(3))
    26
    """
    ndim = integer("ndim", ndim, low=1, high=MAX_GRID_NDIM)
    if ndim == 2:
        return MOORE_STEPS
    return tuple(d for d in itertools.product((-1, 0, 1), repeat=ndim) if any(d))


def _neighbour_table(shape: tuple[int, ...], wrap: bool) -> NDArray[np.intp]:
    """``table[p, k]``: flat index of cell ``p``'s neighbour along ``moore_steps(ndim)[k]``.

    Off-grid neighbours (only when ``wrap`` is False) are the sentinel ``size``, one past
    the last cell; callers pad their per-cell arrays with one blocked entry for it. Small
    tables (up to 40 MiB) are cached, read-only for good; larger ones are built per call.
    """
    shape = tuple(int(s) for s in shape)
    nbytes = math.prod(shape) * (3 ** len(shape) - 1) * np.dtype(np.intp).itemsize
    if nbytes <= _CACHE_MAX_BYTES:
        return _cached_table(shape, bool(wrap))
    return _build_table(shape, bool(wrap))


@lru_cache(maxsize=4)
def _cached_table(shape: tuple[int, ...], wrap: bool) -> NDArray[np.intp]:
    return readonly(_build_table(shape, wrap))


def _build_table(shape: tuple[int, ...], wrap: bool) -> NDArray[np.intp]:
    # One column per step: the neighbour's flat index is a broadcast sum over the axes of
    # (shifted coordinate) * stride, with one 1-D array per axis.
    size = math.prod(shape)
    strides = [math.prod(shape[a + 1 :]) for a in range(len(shape))]
    steps = moore_steps(len(shape))
    table = np.empty((size, len(steps)), dtype=np.intp)
    for k, step in enumerate(steps):
        flat: NDArray[np.intp] | int = 0
        inside: NDArray[np.bool_] | bool = True
        for a, (s, d) in enumerate(zip(shape, step)):
            view = [1] * len(shape)
            view[a] = s
            c = np.arange(s, dtype=np.intp) + d
            if wrap:
                c %= s
            else:
                inside = inside & ((c >= 0) & (c < s)).reshape(view)
            flat = flat + (c * strides[a]).reshape(view)
        col = np.broadcast_to(flat, shape)
        if not wrap:
            col = np.where(inside, col, size)
        table[:, k] = col.ravel()
    return table


@lru_cache(maxsize=8)
def _corner_masks(ndim: int) -> list[tuple[int, list[int]]]:
    """For each diagonal step ``k``: the step indices of the other corners of its unit box."""
    steps = moore_steps(ndim)
    index = {s: k for k, s in enumerate(steps)}
    masks = []
    for k, step in enumerate(steps):
        axes = [a for a, d in enumerate(step) if d]
        if len(axes) < 2:
            continue
        corners = []
        for r in range(1, len(axes)):
            for sub in itertools.combinations(axes, r):
                corners.append(index[tuple(step[a] if a in sub else 0 for a in range(ndim))])
        masks.append((k, corners))
    return masks


def _graph(occupied: NDArray[np.bool_], wrap: bool, corner_cutting: bool) -> NDArray[np.intp]:
    """The neighbour table of the allowed moves (a blocked diagonal becomes the sentinel).

    Only the rows of free cells are ever read (the wave and the walk stand on free cells
    only), so only those are masked.
    """
    table = _neighbour_table(occupied.shape, wrap)
    if corner_cutting or occupied.ndim < 2:
        return table
    size = occupied.size
    occ_pad = np.append(occupied.ravel(), True)
    free = np.flatnonzero(~occ_pad[:-1])
    rows = table[free]  # (F, M): a private copy of the free cells' rows
    blocked = occ_pad[rows]
    for k, corners in _corner_masks(occupied.ndim):
        cut = np.logical_and.reduce(blocked[:, corners], axis=1)
        rows[cut, k] = size
    table = table.copy()
    table[free] = rows
    return table


def _grid_axes(name: str, grid: NDArray) -> NDArray:
    """``grid`` if it is a non-empty grid of 1 to ``MAX_GRID_NDIM`` axes, else a ``ValueError``."""
    if grid.ndim < 1 or grid.size == 0:
        raise ValueError(f"{name} must be a non-empty grid, got shape {grid.shape}")
    if grid.ndim > MAX_GRID_NDIM:
        raise ValueError(f"{name} must have at most {MAX_GRID_NDIM} axes, got shape {grid.shape}")
    return grid


def _occupancy(occupied: ArrayLike) -> NDArray[np.bool_]:
    occ = np.asarray(occupied)
    if occ.dtype != bool:
        raise TypeError(f"occupied must be a boolean array, got dtype {occ.dtype}")
    return _grid_axes("occupied", occ)


def _check_wave_memory(shape: tuple[int, ...], corner_cutting: bool, *, walk: bool = False) -> None:
    """Refuse, before allocating, a wave whose arrays exceed the memory budget.

    Counted at the peak: the neighbour table (8 bytes per cell and step, twice while a
    cached one is frozen; without corner cutting two more masked copies and a mask), and
    per cell the labels, the visit marks, the stamps and the rings with their ring numbers
    (40 bytes), or for a walk only the flattened labels (8 bytes).
    """
    size = math.prod(shape)
    m = 3 ** len(shape) - 1
    table = 8.0 * m * size
    need = table * (2 if table <= _CACHE_MAX_BYTES else 1)
    if not corner_cutting:
        need += 2 * table + m * size
    need += (8 if walk else 40) * size
    check_memory(
        f"the wave-front over a {' x '.join(map(str, shape))} grid ({size:,} cells, "
        f"{m} neighbours each)",
        need,
    )


def _ring_labels(occ: NDArray[np.bool_], goal: int, table: NDArray[np.intp]) -> NDArray[np.int_]:
    """Wave labels over the flattened grid.

    One iteration per wave ring. ``unseen`` marks the free cells not reached yet (the
    off-grid sentinel, one past the last cell, is never unseen). A ring's candidates (the
    unseen neighbours of the previous ring, with repeats) each write their own position into
    ``stamp_of`` and a cell keeps exactly the copy whose write survived, which removes the
    repeats without sorting.
    """
    size = occ.size
    flat_occ = occ.ravel()
    unseen = np.append(~flat_occ, False)
    unseen[goal] = False
    dtype = np.int32 if table.shape[1] * size < np.iinfo(np.int32).max else np.int64
    stamp_of = np.zeros(size + 1, dtype=dtype)
    stamps = np.arange(1, 1025, dtype=dtype)
    frontier = np.array([goal], dtype=np.intp)
    rings = []
    rows, is_new, stamped = table.take, unseen.take, stamp_of.take
    for _ in range(size):  # at most one ring per cell: each one reaches a new cell
        cand = rows(frontier, axis=0)  # (k, steps); the boolean index flattens it
        cand = cand[is_new(cand)]
        k = cand.size
        if k == 0:
            break
        if k > stamps.size:
            stamps = np.arange(1, 2 * k + 1, dtype=dtype)
        stamp = stamps[:k]
        stamp_of[cand] = stamp
        frontier = cand[stamped(cand) == stamp]
        unseen[frontier] = False
        rings.append(frontier)

    lab = flat_occ.astype(np.int_)
    lab[goal] = 2
    if rings:
        sizes = [r.size for r in rings]
        lab[np.concatenate(rings)] = np.repeat(np.arange(3, 3 + len(rings)), sizes)
    return lab


def wave_labels(
    occupied: ArrayLike,
    goal: tuple[int, ...],
    *,
    wrap: bool = False,
    corner_cutting: bool = True,
) -> NDArray[np.int_]:
    """Label every cell of a boolean grid with its wave-front value from ``goal``.

    Parameters
    ----------
    occupied : array_like of bool, any shape
        True for obstacle cells; read, never written.
    goal : tuple of int
        The goal cell, one index per axis of ``occupied``.
    wrap : bool, keyword-only
        Join the grid's opposite edges along every axis (a torus). Default False.
    corner_cutting : bool, keyword-only
        When False, no diagonal step whose unit box has every other corner occupied (in 2-D:
        no squeezing between two occupied orthogonal neighbours). Default True.

    Returns
    -------
    ndarray of int, the shape of ``occupied``
        ``1`` for obstacle cells, ``0`` for free cells the wave never reached, ``2`` for the
        goal cell and ``2 + k`` for a free cell ``k`` Moore steps from the goal.

    Raises
    ------
    TypeError
        If ``occupied`` is not boolean, ``goal`` not a tuple of integers, or a flag not a
        bool.
    ValueError
        If ``goal`` is outside the grid or occupied.
    MemoryBudgetError
        Before allocating, if the labels and the neighbour table would exceed the memory
        budget (:func:`course_lib._validate.set_memory_budget`; 512 MiB by default, a 0.125
        deg C-space needs about 820 MiB).

    Examples
    --------
    >>> occ = np.zeros((3, 4), dtype=bool)
    >>> occ[:2, 1] = True
    >>> wave_labels(occ, (0, 0))
    array([[2, 1, 6, 6],
           [3, 1, 5, 6],
           [4, 4, 5, 6]])
    >>> wave_labels(occ, (0, 0), wrap=True)[0]
    array([2, 1, 4, 3])
    >>> wave_labels(np.zeros((3, 3, 3), dtype=bool), (0, 0, 0))[2]
    array([[4, 4, 4],
           [4, 4, 4],
           [4, 4, 4]])
    """
    occ = _occupancy(occupied)
    wrap = flag("wrap", wrap)
    corner_cutting = flag("corner_cutting", corner_cutting)
    g = grid_cell("goal", goal, occ.shape)
    if occ[g]:
        raise ValueError(f"goal cell {g} is occupied; the wave-front needs a free goal")
    _check_wave_memory(occ.shape, corner_cutting)
    table = _graph(occ, wrap, corner_cutting)
    flat_goal = sum(k * math.prod(occ.shape[a + 1 :]) for a, k in enumerate(g))
    return _ring_labels(occ, flat_goal, table).reshape(occ.shape)


def _labels_grid(labels: ArrayLike) -> NDArray[np.integer]:
    lab = np.asarray(labels)
    if not np.issubdtype(lab.dtype, np.integer) or lab.dtype == bool:
        raise TypeError(f"labels must be an integer wave grid, got dtype {lab.dtype}")
    return _grid_axes("labels", lab)


def _short_way(d: int, n: int) -> int:
    return (d + n // 2) % n - n // 2


def _unravel(index: int, shape: tuple[int, ...]) -> list[int]:
    """``np.unravel_index`` of one flat index, in Python ints (a walk does it every step).

    >>> _unravel(23, (4, 5, 6)), [int(i) for i in np.unravel_index(23, (4, 5, 6))]
    ([0, 3, 5], [0, 3, 5])
    """
    out = []
    for n in reversed(shape):
        index, i = divmod(index, n)
        out.append(i)
    return out[::-1]


def _walk(
    lab: NDArray[np.integer],
    start: int,
    goal: int,
    table: NDArray[np.intp],
    wrap: bool,
) -> list[int]:
    """Flat cells from ``start`` down the labels to ``goal``, the straightest way.

    Among the neighbours exactly one label lower the walk prefers, in turn: a step that
    takes no coordinate further from the goal cell (no overshoot), the smallest turn from
    the previous step (none first), the step pointing most nearly at the goal cell, and the
    first in :func:`moore_steps`.
    """
    shape = lab.shape
    steps = moore_steps(lab.ndim)
    norm2 = [sum(d * d for d in s) for s in steps]
    flat = np.append(lab.ravel(), 1)
    goal_idx = np.unravel_index(goal, shape)
    cells = [start]
    cur = start
    prev: int | None = None
    value = int(flat[start])
    for v in range(value - 1, 1, -1):  # the label drops by one per step: value - 2 steps
        row = table[cur].tolist()
        ok = [k for k, x in enumerate(flat[row].tolist()) if x == v]
        if not ok:
            raise ValueError(
                f"labels are not a wave-front for these settings: cell "
                f"{tuple(int(c) for c in np.unravel_index(cur, shape))} is labelled {v + 1} "
                f"but no neighbour it may step to is labelled {v} (were they computed with "
                f"other wrap or corner_cutting settings, or edited?)"
            )
        here = _unravel(cur, shape)
        to_goal = [int(g) - int(c) for g, c in zip(goal_idx, here)]
        if wrap:  # the goal's direction the short way round the torus
            to_goal = [_short_way(d, n) for d, n in zip(to_goal, shape)]

        def key(k: int, to_goal: list[int] = to_goal, prev: int | None = prev) -> tuple:
            s = steps[k]
            away = any(abs(g - d) > abs(g) for g, d in zip(to_goal, s))
            if prev is None:
                turn = 0.0
            else:  # minus the signed squared cosine of the turn: smaller is straighter
                dot = sum(a * b for a, b in zip(s, steps[prev]))
                turn = -dot * abs(dot) / (norm2[k] * norm2[prev])
            cos = sum(a * b for a, b in zip(s, to_goal)) / math.sqrt(norm2[k])
            return away, turn, -cos, k

        if prev in ok and not any(abs(g - d) > abs(g) for g, d in zip(to_goal, steps[prev])):
            pass  # straight on: no other step has its key (False, -1, ...), the least
        else:
            prev = min(ok, key=key)
        cur = row[prev]
        cells.append(cur)
    if cur != goal:  # a start labelled 2 that is not the goal cell
        raise ValueError("labels are not a wave-front: more than one cell is labelled 2")
    return cells


def wave_path(
    labels: ArrayLike,
    start: tuple[int, ...],
    *,
    wrap: bool = False,
    corner_cutting: bool = True,
) -> NDArray[np.intp] | None:
    """The straightest fewest-step path down a wave-front grid from ``start`` to its goal.

    Each step goes to a Moore neighbour labelled exactly one lower; among several, the walk
    keeps the path straight, preferring in turn a step that takes no coordinate further from
    the goal cell, the smallest turn from the previous step, the step pointing most nearly
    at the goal cell, and the first in :func:`moore_steps` (in 2-D exactly the rule of
    :func:`wavefront_path`). The obstacles are the cells labelled 1, the goal the cell
    labelled 2.

    Parameters
    ----------
    labels : array_like of int, any shape
        A grid from :func:`wave_labels`.
    start : tuple of int
        The start cell, one index per axis.
    wrap, corner_cutting : bool, keyword-only
        The settings the labels were computed with.

    Returns
    -------
    ndarray of int, shape (K, ndim), or None
        The cells from ``start`` (first) to the goal (last), ``K - 1 == labels[start] - 2``
        steps; ``None`` when the wave never reached ``start`` (its label is 0).

    Raises
    ------
    TypeError
        For non-integer labels, a start that is not a tuple of integers, or non-bool flags.
    ValueError
        If ``start`` is outside the grid or on an obstacle, or the labels are not a wave
        (no cell labelled 2, or a cell with no neighbour one lower).

    Examples
    --------
    >>> occ = np.zeros((3, 4), dtype=bool)
    >>> occ[:2, 1] = True
    >>> wave_path(wave_labels(occ, (0, 0)), (0, 3)).tolist()
    [[0, 3], [1, 2], [2, 1], [1, 0], [0, 0]]
    >>> wave_path(wave_labels(occ, (0, 0), wrap=True), (0, 3), wrap=True).tolist()
    [[0, 3], [0, 0]]
    """
    lab = _labels_grid(labels)
    wrap = flag("wrap", wrap)
    corner_cutting = flag("corner_cutting", corner_cutting)
    s = grid_cell("start", start, lab.shape)
    value = int(lab[s])
    if value == 1:
        raise ValueError(f"start cell {s} is an obstacle (labelled 1)")
    if value < 0:
        raise ValueError(f"labels are not a wave-front: start cell {s} is labelled {value}")
    if value == 0:
        return None
    _check_wave_memory(lab.shape, corner_cutting, walk=True)
    goals = np.flatnonzero(lab.ravel() == 2)
    if goals.size != 1:
        raise ValueError(f"labels are not a wave-front: {goals.size} cells are labelled 2, not one")
    table = _graph(lab == 1, wrap, corner_cutting)
    cells = _walk(lab, int(np.ravel_multi_index(s, lab.shape)), int(goals[0]), table, wrap)
    return np.stack(np.unravel_index(np.asarray(cells, dtype=np.intp), lab.shape), axis=1)


def _free_cell(cspace: CSpace, name: str, q: NDArray[np.float64]) -> tuple[int, int]:
    """The cell of ``q``; ``ValueError`` naming the angles if it is occupied."""
    i, j = (int(k) for k in cspace.cell_of(q))
    if cspace.occupied[i, j]:
        a_deg, b_deg = np.degrees(q)
        raise ValueError(
            f"{name} (alpha, beta) = ({a_deg:.4g} deg, {b_deg:.4g} deg) is in collision: its "
            f"nearest sample, cell ({i}, {j}) at ({np.degrees(cspace.alphas[i]):.4g} deg, "
            f"{np.degrees(cspace.betas[j]):.4g} deg), is occupied; the wave-front needs a "
            f"free {name}"
        )
    return i, j


def wavefront(
    cspace: CSpace, goal: ArrayLike, *, wrap: bool = False, corner_cutting: bool = True
) -> NDArray[np.int_]:
    """Label every C-space cell with its wave-front value (course notes, section 4.2).

    :func:`wave_labels` on ``cspace.occupied`` from the goal configuration's cell.

    Parameters
    ----------
    cspace : CSpace
        The sampled C-space; read, never written.
    goal : array_like, shape (2,)
        Goal configuration ``(alpha, beta)`` in radians; the wave starts at its nearest
        sample (:meth:`CSpace.cell_of`, angles taken modulo 2*pi).
    wrap : bool, keyword-only
        Join the grid's opposite edges (joint angles are periodic: the C-space is a torus).
        Default False: the grid's edges at 0 and 360 deg are walls.
    corner_cutting : bool, keyword-only
        When False, the wave does not take a diagonal step between two occupied orthogonal
        neighbours (the same rule :func:`wavefront_path` follows). Default True.

    Returns
    -------
    ndarray of int, shape (N, N)
        ``1`` for obstacle cells, ``0`` for free cells the wave never reached, ``2`` for the
        goal cell and ``2 + k`` for a free cell ``k`` Moore steps from the goal. Indexed like
        ``cspace.occupied``: ``[i, j]`` is ``(alphas[i], betas[j])``.

    Raises
    ------
    TypeError
        If ``cspace`` is not a CSpace or a flag is not a bool.
    ValueError
        If the goal's cell is occupied (the message gives the angles in degrees).

    Examples
    --------
    >>> occ = np.zeros((5, 5), dtype=bool)
    >>> occ[1:4, 2] = True
    >>> cs = CSpace.from_occupancy(occ)
    >>> wavefront(cs, cs.q_of(2, 0))
    array([[4, 4, 4, 5, 6],
           [3, 3, 1, 5, 6],
           [2, 3, 1, 6, 6],
           [3, 3, 1, 5, 6],
           [4, 4, 4, 5, 6]])
    >>> wavefront(cs, cs.q_of(2, 0), wrap=True)[2]
    array([2, 3, 1, 4, 3])
    """
    instance("cspace", cspace, CSpace)
    goal_cell = _free_cell(cspace, "goal", configuration("goal", goal))
    return wave_labels(cspace.occupied, goal_cell, wrap=wrap, corner_cutting=corner_cutting)


def _given_labels(cspace: CSpace, goal: tuple[int, int], labels: ArrayLike) -> NDArray[np.int_]:
    """``labels`` as an array, after checking they fit the grid and the goal."""
    lab = _labels_grid(labels)
    n = cspace.n
    if lab.shape != (n, n):
        raise ValueError(f"labels must be a ({n}, {n}) wave grid, got shape {lab.shape}")
    if lab[goal] != 2 or np.count_nonzero(lab == 2) != 1:
        raise ValueError("labels were computed for another goal: the goal's cell is not the only 2")
    if not np.array_equal(lab == 1, cspace.occupied):
        raise ValueError("labels were computed for another C-space: their 1s are not its obstacles")
    return lab


def wavefront_path(
    cspace: CSpace,
    start: ArrayLike,
    goal: ArrayLike,
    *,
    wrap: bool = False,
    corner_cutting: bool = True,
    labels: ArrayLike | None = None,
) -> PlanResult:
    """Plan from ``start`` to ``goal`` by walking down the wave-front labels.

    :func:`wave_path` between the two configurations' cells. Each step goes to a Moore
    neighbour whose label is exactly one lower, so the path has the fewest possible grid
    steps. Among several such neighbours the walk keeps the joint-space path straight,
    preferring in turn: a step that takes neither joint further from the goal cell (no
    overshoot), the same direction as the previous step or else the smallest turn, the step
    pointing most nearly at the goal cell, and the first in :data:`MOORE_STEPS`. The result
    is deterministic; in free space the path is one straight run and one diagonal run.

    Parameters
    ----------
    cspace : CSpace
        The sampled C-space; read, never written.
    start, goal : array_like, shape (2,)
        Configurations ``(alpha, beta)`` in radians, each mapped to its nearest sample.
    wrap : bool, keyword-only
        Join the grid's opposite edges (the torus), for both the labels and the path.
    corner_cutting : bool, keyword-only
        When False, no diagonal step between two occupied orthogonal neighbours, in the
        labelling (:func:`wavefront` with the same setting) as in the walk.
    labels : array_like of int, shape (N, N), keyword-only
        The grid ``wavefront(cspace, goal, wrap=..., corner_cutting=...)`` already computed
        for this goal with the same settings, to plan from many starts without labelling
        again. Checked against the goal cell and the obstacles, and along the walk.

    Returns
    -------
    PlanResult
        ``status`` is ``"reached"``, or ``"unreachable"`` when the wave never reached the
        start (no grid path joins the two cells; the path is then the start sample alone).
        ``path`` holds the cell samples ``(alphas[i], betas[j])`` from the start's cell to the
        goal's cell, shape ``(M, 2)``, radians in ``[0, 2*pi)``: the exact ``start`` and
        ``goal`` may each be up to half a grid step away in each joint. With ``wrap=True`` a
        step across 0/360 deg jumps from near ``2*pi`` to near 0 in the stored angles (it is
        still one grid step; split the drawn line there). ``iterations`` is the number of
        steps, ``M - 1``.

    Raises
    ------
    ValueError
        If the start's or the goal's cell is occupied, or ``labels`` are not a wave of this
        C-space and goal with these settings.

    Examples
    --------
    >>> occ = np.zeros((6, 6), dtype=bool)
    >>> occ[1:5, 3] = True
    >>> cs = CSpace.from_occupancy(occ)
    >>> res = wavefront_path(cs, cs.q_of(3, 1), cs.q_of(3, 5))
    >>> res.status, res.iterations
    ('reached', 4)
    >>> [tuple(int(k) for k in cs.cell_of(q)) for q in res.path]
    [(3, 1), (4, 2), (5, 3), (4, 4), (3, 5)]
    >>> wavefront_path(cs, cs.q_of(3, 1), cs.q_of(3, 5), wrap=True).iterations
    2
    >>> wave = wavefront(cs, cs.q_of(3, 5))
    >>> wavefront_path(cs, cs.q_of(0, 0), cs.q_of(3, 5), labels=wave).iterations  # via (0, 3)
    6
    """
    instance("cspace", cspace, CSpace)
    start_q = configuration("start", start)
    goal_q = configuration("goal", goal)
    wrap = flag("wrap", wrap)
    corner_cutting = flag("corner_cutting", corner_cutting)
    start_cell = _free_cell(cspace, "start", start_q)
    goal_cell = _free_cell(cspace, "goal", goal_q)
    if labels is None:
        lab = wave_labels(cspace.occupied, goal_cell, wrap=wrap, corner_cutting=corner_cutting)
    else:
        lab = _given_labels(cspace, goal_cell, labels)
    cells = wave_path(lab, start_cell, wrap=wrap, corner_cutting=corner_cutting)
    if cells is None:
        cells = np.array([start_cell], dtype=np.intp)
        status = "unreachable"
    else:
        status = "reached"
    path = cspace.q_of(cells[:, 0], cells[:, 1]).astype(float)
    return PlanResult(status, path, len(cells) - 1)


def first_collision(
    arm: Arm, workspace: Workspace, path: ArrayLike, *, max_step_deg: float = 0.25
) -> int | None:
    """The first segment of a path that collides, re-checked densely with the exact test.

    Each segment ``path[k] -> path[k + 1]`` is interpolated linearly in joint space, in
    enough equal sub-steps that no joint moves more than ``max_step_deg`` between two checks;
    both endpoints are checked. A joint whose change exceeds pi (in either joint) goes the
    short way round, so a segment that wraps across 0/360 deg is checked where the arm really
    moves. All configurations are tested with :func:`course_lib.cspace.collides`, in chunks
    of vectorised calls.

    Parameters
    ----------
    arm : Arm
    workspace : Workspace
    path : array_like, shape (M, 2)
        Configurations ``(alpha, beta)`` in radians, ``M >= 1``. A one-point path is the
        zero-length segment from ``path[0]`` to itself.
    max_step_deg : float, keyword-only
        The largest joint motion between two checks, degrees; positive. Default 0.25.

    Returns
    -------
    int or None
        The index ``k`` of the first segment ``path[k] -> path[k + 1]`` that collides
        (endpoints included), or ``None`` if the whole path is free.

    Raises
    ------
    ValueError
        For a path that is not a finite ``(M, 2)`` array with ``M >= 1``, a non-positive
        ``max_step_deg``, or a check so dense it would test more than 50 million
        configurations (it is refused, never cut short: the answer is always sound).

    Examples
    --------
    >>> from course_lib.geometry import Circle
    >>> arm = Arm(35, 35, base=(50, 10))
    >>> ws = Workspace(obstacles=[Circle((40, 55), 8)])
    >>> path = np.radians([[60, 0], [90, 0], [120, 0]])  # the stretched arm sweeps left
    >>> bool(collides(arm, ws, path[:, 0], path[:, 1]).any())  # every sample is free
    False
    >>> first_collision(arm, ws, path[:2]) is None
    True
    >>> first_collision(arm, ws, path)  # but between 90 and 120 deg link 2 crosses the disc
    1
    """
    instance("arm", arm, Arm)
    instance("workspace", workspace, Workspace)
    step = number("max_step_deg", max_step_deg, low=0, strict=True, unit="degrees")
    p = path_of("path", path)

    if len(p) == 1:
        p = np.concatenate([p, p])
    start = p[:-1]
    delta = np.diff(p, axis=0)
    # the short way round for any joint that changes by more than half a turn
    long_way = np.abs(delta) > np.pi
    delta = np.where(long_way, (delta + np.pi) % TWO_PI - np.pi, delta)
    # counted in floats by the shared rule: a tiny step is refused, never wrapped round
    steps = step_counts("max_step_deg", np.max(np.abs(delta), axis=1), step)
    counts = steps + 1  # both endpoints of every segment
    ends = np.cumsum(counts)
    seg_lo = 0
    while seg_lo < len(steps):
        # a block of whole segments holding about _CHUNK_POINTS configurations (at least one)
        base = ends[seg_lo - 1] if seg_lo else 0
        seg_hi = int(np.searchsorted(ends, base + _CHUNK_POINTS, side="right"))
        seg_hi = max(seg_hi, seg_lo + 1)
        c = counts[seg_lo:seg_hi]
        seg = np.repeat(np.arange(seg_lo, seg_hi), c)
        # position of each point within its segment, 0..steps
        first = np.cumsum(c) - c
        local = np.arange(int(c.sum())) - np.repeat(first, c)
        t = local / steps[seg]
        q = start[seg] + t[:, None] * delta[seg]
        hit = collides(arm, workspace, q[:, 0], q[:, 1])
        if hit.any():
            return int(seg[np.argmax(hit)])
        seg_lo = seg_hi
    return None
