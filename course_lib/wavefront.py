"""The wave-front planner of the course notes (section 4.2) and a dense path re-check.

The C-space grid is labelled from the goal outwards: obstacle cells ``1``, the goal cell
``2``, and every free cell the wave reaches ``2 +`` its number of Moore (8-neighbour) steps
to the goal; free cells the wave never reaches keep ``0``. A path then runs from the start
cell down the labels, one Moore step and exactly one value at a time, so no grid path has
fewer steps.

The labelling is a breadth-first search done one wave ring at a time: the whole ring is
expanded with a few array operations over a prebuilt ``(N*N, 8)`` neighbour table of the
flattened grid, so there is one Python iteration per ring, never one per cell.

Both joints are periodic, so the grid is really a torus; ``wrap=True`` joins its opposite
edges (a step from ``359`` deg to ``0`` deg is one step). ``corner_cutting=False`` forbids a
diagonal step between two occupied orthogonal neighbours, in the labelling and in the path.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ._validate import number
from .cspace import CSpace, collides
from .geometry import Workspace
from .kinematics import Arm
from .result import PlanResult

__all__ = ["wavefront", "wavefront_path", "check_path", "MOORE_STEPS"]

TWO_PI = 2.0 * np.pi

#: The eight Moore steps ``(di, dj)`` in ``(alpha, beta)`` index space, in compass order
#: (each 45 deg clockwise from the one before when ``alpha`` is drawn along x), so the turn
#: between steps ``k`` and ``m`` is ``min(|k - m|, 8 - |k - m|) * 45`` deg. The diagonal
#: steps are the odd ``k``; their orthogonal parts are steps ``k - 1`` and ``k + 1`` (mod 8).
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

# check_path refuses to test more configurations than this (memory is bounded by chunking,
# but a tiny max_step_deg on a long path would otherwise just run for a very long time).
_MAX_CHECKS = 50_000_000
_CHUNK_POINTS = 1 << 16
# neighbour tables of grids up to this size are cached (33 MiB each at the limit)
_CACHE_MAX_N = 720


def _neighbour_table(n: int, wrap: bool) -> NDArray[np.intp]:
    """``table[p, k]``: flat index of cell ``p``'s neighbour along ``MOORE_STEPS[k]``.

    Off-grid neighbours (only when ``wrap`` is False) are the sentinel ``n * n``, one past
    the last cell; callers pad their per-cell arrays with one blocked entry for it. The
    table depends only on ``(n, wrap)``; grids up to 720 x 720 (0.5 deg) keep theirs in a
    small cache (8 bytes per entry: 8 MiB at 1 deg), larger ones rebuild it per call.
    """
    if n <= _CACHE_MAX_N:
        return _cached_table(n, wrap)
    return _build_table(n, wrap)


@lru_cache(maxsize=4)
def _cached_table(n: int, wrap: bool) -> NDArray[np.intp]:
    return _build_table(n, wrap)


def _build_table(n: int, wrap: bool) -> NDArray[np.intp]:
    # Interior cells: one broadcast add of the flat offsets. Then only the cells on the
    # grid's border are recomputed, wrapped round the torus or pointed at the sentinel.
    offsets = np.array([di * n + dj for di, dj in MOORE_STEPS], dtype=np.intp)
    table = np.arange(n * n, dtype=np.intp)[:, None] + offsets
    edge = np.arange(n, dtype=np.intp)
    bi = np.concatenate([np.zeros(n, np.intp), np.full(n, n - 1), edge, edge])
    bj = np.concatenate([edge, edge, np.zeros(n, np.intp), np.full(n, n - 1)])
    for k, (di, dj) in enumerate(MOORE_STEPS):
        ii = bi + di
        jj = bj + dj
        if wrap:
            table[bi * n + bj, k] = (ii % n) * n + jj % n
        else:
            inside = (ii >= 0) & (ii < n) & (jj >= 0) & (jj < n)
            table[bi * n + bj, k] = np.where(inside, ii * n + jj, n * n)
    table.flags.writeable = False
    return table


def _graph(cspace: CSpace, wrap: bool, corner_cutting: bool) -> NDArray[np.intp]:
    """The neighbour table of the allowed moves (a blocked diagonal becomes the sentinel).

    Without corner cutting, diagonal ``k`` from a cell is removed when both orthogonal
    neighbours ``k - 1`` and ``k + 1`` are occupied. The rule is symmetric (the reverse
    diagonal has the same two orthogonal cells), so the graph stays undirected. Only the
    rows of free cells are ever read (the wave and the walk stand on free cells only), so
    only those are masked.
    """
    n = cspace.n
    table = _neighbour_table(n, bool(wrap))
    if corner_cutting:
        return table
    occ_pad = np.append(cspace.occupied.ravel(), True)
    free = np.flatnonzero(~occ_pad[:-1])
    blocked = occ_pad[table[free]]  # (F, 8): which neighbours of each free cell are occupied
    table = table.copy()
    for k in (1, 3, 5, 7):
        cut = free[blocked[:, k - 1] & blocked[:, (k + 1) % 8]]
        table[cut, k] = n * n
    return table


def _config(name: str, q: ArrayLike) -> NDArray[np.float64]:
    try:
        q = np.asarray(q, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a configuration (alpha, beta), got {q!r}") from None
    if q.shape != (2,) or not np.all(np.isfinite(q)):
        raise ValueError(
            f"{name} must be one finite configuration (alpha, beta) in radians, "
            f"shape (2,); got {q!r}"
        )
    return q


def _free_cell(cspace: CSpace, name: str, q: NDArray[np.float64]) -> int:
    """Flat index of the cell of ``q``; ``ValueError`` naming the angles if it is occupied."""
    i, j = (int(k) for k in cspace.cell_of(q))
    if cspace.occupied[i, j]:
        a_deg, b_deg = np.degrees(q)
        raise ValueError(
            f"{name} (alpha, beta) = ({a_deg:.4g} deg, {b_deg:.4g} deg) is in collision: its "
            f"nearest sample, cell ({i}, {j}) at ({np.degrees(cspace.alphas[i]):.4g} deg, "
            f"{np.degrees(cspace.betas[j]):.4g} deg), is occupied; the wave-front needs a "
            f"free {name}"
        )
    return i * cspace.n + j


def _check_cspace(cspace: CSpace) -> None:
    if not isinstance(cspace, CSpace):
        raise ValueError(f"cspace must be a CSpace, got {type(cspace).__name__}")


def _labels(cspace: CSpace, goal_cell: int, table: NDArray[np.intp]) -> NDArray[np.int_]:
    """Wave labels over the flattened grid plus one trailing blocked sentinel entry.

    One iteration per wave ring. ``seen`` is 0 for a free cell not yet reached and non-zero
    otherwise; a ring's candidate cells (the neighbours of the previous ring) that are
    still 0 each write their own position into ``seen`` and a cell keeps exactly the copy
    whose write survived, which removes duplicates without sorting.
    """
    nn = cspace.n * cspace.n
    occ = cspace.occupied.ravel()
    dtype = np.int32 if 8 * nn < np.iinfo(np.int32).max else np.int64
    seen = np.zeros(nn + 1, dtype=dtype)
    seen[:nn][occ] = -1
    seen[nn] = -1  # the off-grid sentinel is never entered
    seen[goal_cell] = -1
    stamps = np.arange(1, 1025, dtype=dtype)
    frontier = np.array([goal_cell], dtype=np.intp)
    rings = []
    for _ in range(nn):  # at most N*N rings: each one reaches at least one new cell
        cand = table.take(frontier, axis=0).ravel()
        cand = cand[seen.take(cand) == 0]
        k = cand.size
        if k == 0:
            break
        if k > stamps.size:
            stamps = np.arange(1, 2 * k + 1, dtype=dtype)
        stamp = stamps[:k]
        seen[cand] = stamp
        frontier = cand[seen.take(cand) == stamp]
        rings.append(frontier)

    lab = np.zeros(nn + 1, dtype=np.int_)
    lab[:nn][occ] = 1
    lab[nn] = 1
    lab[goal_cell] = 2
    if rings:
        sizes = [r.size for r in rings]
        lab[np.concatenate(rings)] = np.repeat(np.arange(3, 3 + len(rings)), sizes)
    return lab


def wavefront(
    cspace: CSpace, goal: ArrayLike, wrap: bool = False, *, corner_cutting: bool = True
) -> NDArray[np.int_]:
    """Label every C-space cell with its wave-front value (course notes, section 4.2).

    Parameters
    ----------
    cspace : CSpace
        The sampled C-space; read, never written.
    goal : array_like, shape (2,)
        Goal configuration ``(alpha, beta)`` in radians; the wave starts at its nearest
        sample (:meth:`CSpace.cell_of`, angles taken modulo 2*pi).
    wrap : bool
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
    _check_cspace(cspace)
    goal_cell = _free_cell(cspace, "goal", _config("goal", goal))
    table = _graph(cspace, wrap, corner_cutting)
    return _labels(cspace, goal_cell, table)[:-1].reshape(cspace.n, cspace.n)


def _step_choice(cands: list[int], prev: int | None, to_goal: tuple[int, int]) -> int:
    """The straightest of the allowed steps ``cands`` (indices into ``MOORE_STEPS``).

    ``to_goal`` is the offset ``(di, dj)`` from the current cell to the goal cell. Order:
    steps that move away from the goal in neither joint (``|di|`` and ``|dj|`` do not grow)
    first; then the smallest turn from the previous step (no turn first); then the step
    pointing most nearly at the goal cell; then the lowest index.
    """
    gi, gj = to_goal

    def key(k: int) -> tuple[bool, int, float, int]:
        di, dj = MOORE_STEPS[k]
        away = abs(gi - di) > abs(gi) or abs(gj - dj) > abs(gj)
        turn = 0 if prev is None else min((k - prev) % 8, (prev - k) % 8)
        # cosine of the angle between the step and the direction to the goal, times |to_goal|
        cos = (di * gi + dj * gj) / np.hypot(di, dj)
        return away, turn, -cos, k

    return min(cands, key=key)


def _given_labels(cspace: CSpace, goal_cell: int, labels: ArrayLike) -> NDArray[np.int_]:
    """Flattened ``labels`` plus the blocked sentinel, after checking they fit the grid."""
    lab = np.asarray(labels)
    n = cspace.n
    if lab.shape != (n, n) or not np.issubdtype(lab.dtype, np.integer):
        raise ValueError(
            f"labels must be an integer ({n}, {n}) wave grid, got {lab.dtype} {lab.shape}"
        )
    flat = lab.ravel()
    if flat[goal_cell] != 2 or np.count_nonzero(flat == 2) != 1:
        raise ValueError("labels were computed for another goal: the goal's cell is not the only 2")
    if not np.array_equal(flat == 1, cspace.occupied.ravel()):
        raise ValueError("labels were computed for another C-space: their 1s are not its obstacles")
    return np.concatenate([flat, [1]])


def wavefront_path(
    cspace: CSpace,
    start: ArrayLike,
    goal: ArrayLike,
    wrap: bool = False,
    corner_cutting: bool = True,
    *,
    labels: ArrayLike | None = None,
) -> PlanResult:
    """Plan from ``start`` to ``goal`` by walking down the wave-front labels.

    Each step goes to a Moore neighbour whose label is exactly one lower, so the path has the
    fewest possible grid steps. Among several such neighbours the walk keeps the joint-space
    path straight, preferring in turn: a step that takes neither joint further from the
    goal cell (no overshoot), the same direction as the previous step or else the smallest
    turn, the step pointing most nearly at the goal cell, and the first in
    :data:`MOORE_STEPS`. The result is deterministic; in free space the path is one straight
    run and one diagonal run.

    Parameters
    ----------
    cspace : CSpace
        The sampled C-space; read, never written.
    start, goal : array_like, shape (2,)
        Configurations ``(alpha, beta)`` in radians, each mapped to its nearest sample.
    wrap : bool
        Join the grid's opposite edges (the torus), for both the labels and the path.
    corner_cutting : bool
        When False, no diagonal step between two occupied orthogonal neighbours, in the
        labelling (:func:`wavefront` with the same setting) as in the walk.
    labels : array_like of int, shape (N, N), keyword-only
        The grid ``wavefront(cspace, goal, wrap, corner_cutting=corner_cutting)`` already
        computed for this goal, to plan from many starts without labelling again (an
        addition to the course's API). Checked against the goal cell and the obstacles.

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
        If the start's or the goal's cell is occupied, or ``labels`` do not belong to this
        C-space and goal.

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
    _check_cspace(cspace)
    start_q = _config("start", start)
    goal_q = _config("goal", goal)
    n = cspace.n
    start_cell = _free_cell(cspace, "start", start_q)
    goal_cell = _free_cell(cspace, "goal", goal_q)
    table = _graph(cspace, wrap, corner_cutting)
    if labels is None:
        lab = _labels(cspace, goal_cell, table)
    else:
        lab = _given_labels(cspace, goal_cell, labels)

    value = int(lab[start_cell])
    if value == 0:
        cells = [start_cell]
        status = "unreachable"
    else:
        gi, gj = divmod(goal_cell, n)
        cells = [start_cell]
        cur = start_cell
        prev: int | None = None
        # the label drops by exactly one per step, so this runs value - 2 <= N*N times
        for v in range(value - 1, 1, -1):
            row = table[cur]
            ok = np.flatnonzero(lab[row] == v).tolist()
            ci, cj = divmod(cur, n)
            di, dj = gi - ci, gj - cj
            if wrap:  # the goal's direction the short way round the torus
                di = (di + n // 2) % n - n // 2
                dj = (dj + n // 2) % n - n // 2
            prev = _step_choice(ok, prev, (di, dj))
            cur = int(row[prev])
            cells.append(cur)
        status = "reached"

    i, j = np.divmod(np.asarray(cells, dtype=np.intp), n)
    path = cspace.q_of(i, j).astype(float)
    return PlanResult(status, path, len(cells) - 1)


def check_path(
    arm: Arm, workspace: Workspace, path: ArrayLike, max_step_deg: float = 0.25
) -> int | None:
    """Re-check a path densely between its samples with the exact collision test.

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
    max_step_deg : float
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
        ``max_step_deg``, or a check so dense it would test more than 50 million points.

    Examples
    --------
    >>> from course_lib.geometry import Circle
    >>> arm = Arm(35, 35, base=(50, 10))
    >>> ws = Workspace(obstacles=[Circle((40, 55), 8)])
    >>> path = np.radians([[60, 0], [90, 0], [120, 0]])  # the stretched arm sweeps left
    >>> bool(collides(arm, ws, path[:, 0], path[:, 1]).any())  # every sample is free
    False
    >>> check_path(arm, ws, path[:2]) is None
    True
    >>> check_path(arm, ws, path)  # but between 90 and 120 deg link 2 crosses the disc
    1
    """
    if not isinstance(arm, Arm):
        raise ValueError(f"arm must be an Arm, got {arm!r}")
    if not isinstance(workspace, Workspace):
        raise ValueError(f"workspace must be a Workspace, got {workspace!r}")
    step = number("max_step_deg", max_step_deg, low=0, strict=True, unit="degrees")
    try:
        p = np.array(path, dtype=float)
    except (TypeError, ValueError):
        raise ValueError("path must be an array of configurations, shape (M, 2)") from None
    if p.ndim != 2 or p.shape[1] != 2 or p.shape[0] < 1:
        raise ValueError(f"path must have shape (M, 2) with M >= 1, got {p.shape}")
    if not np.all(np.isfinite(p)):
        raise ValueError("path must hold finite angles (radians)")

    if len(p) == 1:
        p = np.concatenate([p, p])
    start = p[:-1]
    delta = np.diff(p, axis=0)
    # the short way round for any joint that changes by more than half a turn
    long_way = np.abs(delta) > np.pi
    delta = np.where(long_way, (delta + np.pi) % TWO_PI - np.pi, delta)
    steps = np.ceil(np.max(np.abs(delta), axis=1) / np.radians(step)).astype(np.int64)
    steps = np.maximum(steps, 1)
    counts = steps + 1  # both endpoints of every segment
    total = int(counts.sum())
    if total > _MAX_CHECKS:
        raise ValueError(
            f"max_step_deg={step:g} would test {total:,} configurations on this path "
            f"(the limit is {_MAX_CHECKS:,}); use a larger max_step_deg"
        )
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
