"""Gradient descent on a potential field: follow the force in steps of fixed length.

From the start, ``q <- q + step * F(q) / |F(q)|`` until one of the stop rules fires. After
every step, in this order:

1. ``"collision"``: the step entered an occupied cell. Every cell the straight step from
   the old ``q`` to the new one passes through is checked (cells are the squares of side
   ``2*pi/N`` around the samples, angles taken modulo ``2*pi`` as :meth:`CSpace.is_free`
   does), so a step longer than an obstacle is thick cannot jump over it. The descent
   stops there and the colliding configuration **is** the last point of the path, so a
   plot shows where it went in: the new ``q`` when it lies in an occupied cell, otherwise
   the first point of the step inside the occupied cell it crossed (that last step is
   then shorter than ``step``).
2. ``"reached"``: the new ``q`` is within ``tol`` (default ``step``) of the goal.
3. ``"local_minimum"``: the descent is not making progress. The rule: after at least
   ``window`` steps, the net displacement over the last ``window`` steps is less than
   ``min_progress * window * step`` (defaults 20 steps and 0.1: less than two steps'
   worth of net travel in twenty). Stepping back and forth around a minimum of the
   potential, which is what a fixed step does there, moves about one step net at most;
   sliding slowly along an obstacle at more than a tenth of a step per step is still
   progress. A ``window`` longer than ``max_iters`` never fires. Also
   ``"local_minimum"``, without stepping, when the force is exactly zero.

If none fires within ``max_iters`` steps the status is ``"max_iterations"``. So the
descent never hangs, never says ``"reached"`` farther than ``tol`` from the goal, and
never says ``"reached"`` for a path that crossed an occupied cell. A start already within
``tol`` of the goal is ``"reached"`` after 0 steps.

Angles: ``q`` moves on the plain ``(alpha, beta)`` plane, as the field does (not wrapped;
see :mod:`course_lib.potential`). Only the collision test takes angles modulo ``2*pi``,
since it asks the arm.

The force is the field's exact :meth:`PotentialField.force` (a KD-tree look-up of the
obstacle points within ``rho0``, skipped for configurations provably farther than ``rho0``
from every obstacle point), not an interpolation of :meth:`PotentialField.grid`. Both
:func:`gradient_descent` and :func:`descent_outcomes` use one stepping routine, so their
results agree exactly; their five parameters (``step``, ``max_iters``, ``tol``,
``window``, ``min_progress``) are one :class:`DescentOptions`. Timings are in
``benchmarks/bench_field_descent.py``.

Memory: the buffers (the progress window over every start, the swept-cell test, the
recorded path) are checked against the memory budget before they are allocated
(``course_lib.set_memory_budget``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ._budget import check_memory
from ._constants import TWO_PI
from ._validate import configuration, configurations, instance, integer, number
from .cspace import CSpace
from .potential import PotentialField
from .result import PlanResult

__all__ = ["gradient_descent", "descent_outcomes", "basin_map", "DescentOptions", "STATUSES"]

#: The stop reasons, as in :class:`PlanResult`.
STATUSES = ("reached", "local_minimum", "collision", "max_iterations")

DEFAULT_MAX_ITERS = 10_000
DEFAULT_WINDOW = 20
DEFAULT_MIN_PROGRESS = 0.1


@dataclass(frozen=True)
class DescentOptions:
    """The parameters of a descent, validated once: the one home of the descent signature.

    :func:`gradient_descent`, :func:`descent_outcomes` and :func:`basin_map` take these as
    their own arguments (same names, same defaults) and build one of these from them.

    Parameters
    ----------
    step : float
        Step length in radians, ``> 0``.
    max_iters : int
        At most this many steps, ``>= 0``.
    tol : float, optional
        ``"reached"`` within this distance of the goal, radians, ``>= 0``; ``None`` (the
        default) means ``step``, and is stored as that number.
    window : int
        Steps over which progress is measured, ``>= 1``.
    min_progress : float
        ``"local_minimum"`` when the net displacement over ``window`` steps is below
        ``min_progress * window * step``; in ``[0, 1]``.

    Examples
    --------
    >>> DescentOptions(0.1).tol
    0.1
    >>> DescentOptions(0.1, window=0)
    Traceback (most recent call last):
    ...
    ValueError: window must be an integer >= 1, got 0
    """

    step: float
    max_iters: int = DEFAULT_MAX_ITERS
    tol: float | None = None
    window: int = DEFAULT_WINDOW
    min_progress: float = DEFAULT_MIN_PROGRESS

    def __post_init__(self) -> None:
        step = number("step", self.step, low=0, strict=True, unit="radians")
        object.__setattr__(self, "step", step)
        object.__setattr__(self, "max_iters", integer("max_iters", self.max_iters, low=0))
        tol = step if self.tol is None else number("tol", self.tol, low=0, unit="radians")
        object.__setattr__(self, "tol", tol)
        object.__setattr__(self, "window", integer("window", self.window, low=1))
        min_progress = number("min_progress", self.min_progress, low=0, high=1)
        object.__setattr__(self, "min_progress", min_progress)


def _check_starts(field: PotentialField, starts: ArrayLike) -> NDArray[np.float64]:
    q = configurations("starts", starts)
    if q.ndim != 2:
        raise ValueError(f"starts must have shape (K, 2), got {q.shape}")
    free = field.cspace.is_free(q)
    if not np.all(free):
        k = int(np.flatnonzero(~free)[0])
        i, j = (int(c) for c in field.cspace.cell_of(q[k]))
        raise ValueError(
            f"start {tuple(q[k].tolist())} rad (index {k}) lies in the occupied cell "
            f"({i}, {j}); descent must start from a free configuration"
        )
    return q


def _crossings(step: float, h: float) -> int:
    """Most grid lines of one axis a step of length ``step`` can cross (cells of side h)."""
    return int(math.floor(step / h)) + 2


def _swept_hits(cs: CSpace, p: NDArray, q: NDArray) -> tuple[NDArray, NDArray]:
    """Which steps ``p -> q`` (rows) pass through an occupied cell, and where first.

    The step is cut where it crosses a cell boundary (the lines halfway between samples,
    ``(k + 1/2) h``); the midpoint of every piece lies in one cell the step passes through,
    and every such cell holds a piece. Returns ``(hit, point)``: ``point[k]`` is the
    midpoint of the first occupied piece of step ``k`` (meaningful where ``hit``).
    """
    h = cs.step
    d = q - p
    length = float(np.max(np.hypot(d[:, 0], d[:, 1]))) if len(d) else 0.0
    m = _crossings(length, h)
    ts = [np.zeros((len(p), 1)), np.ones((len(p), 1))]
    for axis in (0, 1):
        lo = np.minimum(p[:, axis], q[:, axis])
        first = np.ceil(lo / h - 0.5)
        lines = (first[:, None] + np.arange(m)[None, :] + 0.5) * h
        moving = d[:, axis] != 0
        with np.errstate(divide="ignore", invalid="ignore"):
            t = (lines - p[:, axis, None]) / np.where(moving, d[:, axis], 1.0)[:, None]
        t = np.where(moving[:, None] & (t > 0) & (t < 1), t, 1.0)
        ts.append(t)
    t = np.sort(np.concatenate(ts, axis=1), axis=1)
    mid = 0.5 * (t[:, :-1] + t[:, 1:])
    pieces = p[:, None, :] + mid[..., None] * d[:, None, :]
    occupied = _occupied_at(cs, pieces)
    hit = occupied.any(axis=1)
    first_piece = np.argmax(occupied, axis=1)
    return hit, pieces[np.arange(len(p)), first_piece]


def _occupied_at(cs: CSpace, q: NDArray) -> NDArray[np.bool_]:
    """``~cs.is_free(q)`` for the descent's own (finite) configurations, unchecked."""
    k = np.rint(np.mod(q, TWO_PI) / cs.step).astype(np.intp) % cs.n
    return cs.occupied[k[..., 0], k[..., 1]]


def _step_crosses(cs: CSpace, p: NDArray, q: NDArray) -> tuple[NDArray, NDArray]:
    """:func:`_swept_hits`, sparing the steps that provably cross no other cell.

    A step between two cells that are the same or share an edge lies in their union, a
    rectangle; one between diagonal neighbours lies in their 2 x 2 block, so it can only
    cross the two other cells of the block. Only steps longer than that, or diagonal ones
    with an occupied cell in the block, take the full test.
    """
    n = cs.n
    a = np.rint(p / cs.step).astype(np.intp)
    b = np.rint(q / cs.step).astype(np.intp)
    d = np.abs(b - a)
    far = (d[:, 0] > 1) | (d[:, 1] > 1)
    diagonal = (d[:, 0] == 1) & (d[:, 1] == 1)
    occ = cs.occupied
    corner = occ[b[:, 0] % n, a[:, 1] % n] | occ[a[:, 0] % n, b[:, 1] % n]
    risky = np.flatnonzero(far | (diagonal & corner))
    crossed = np.zeros(len(p), dtype=bool)
    inside = q.copy()
    if risky.size:
        crossed[risky], inside[risky] = _swept_hits(cs, p[risky], q[risky])
    return crossed, inside


def _descend(
    field: PotentialField, starts: NDArray[np.float64], opts: DescentOptions, record: bool
) -> tuple[NDArray, NDArray, NDArray, NDArray | None]:
    """The descent from every row of ``starts`` at once.

    Returns ``(status, final, iterations, trail)``; ``trail`` is the ``(steps + 1, 2)`` path
    of the first start when ``record`` (used with ``K == 1``), else None.
    """
    cs = field.cspace
    goal = field.goal
    step, tol, window = opts.step, opts.tol, opts.window
    k = len(starts)
    # The progress rule needs the last `window` positions of every start; it can only fire
    # after `window` steps, so a window longer than max_iters needs no buffer at all.
    progress = window <= opts.max_iters
    pieces = 2 * _crossings(step * (1 + 1e-9), cs.step) + 1
    check_memory(
        f"the descent's buffers ({k:,} starts, a progress window of "
        f"{window + 1 if progress else 0:,} positions, {pieces} swept pieces per step)",
        8 * k * (2 * (window + 1) * progress + 8 * pieces + 12),
    )
    if k == 1 and record:  # one descent, as gradient_descent: the same steps in floats
        return _descend_one(field, starts, opts, progress)
    q = starts.copy()
    status = np.full(k, "", dtype="<U14")
    iterations = np.zeros(k, dtype=np.intp)
    d = q - goal
    done = np.sqrt(d[:, 0] * d[:, 0] + d[:, 1] * d[:, 1]) <= tol
    status[done] = "reached"
    active = np.flatnonzero(~done)
    history = np.empty((window + 1, k, 2)) if progress else np.empty((0, k, 2))
    if progress:
        history[0] = q
    trail = _Trail(q[0]) if record and k else None
    threshold = opts.min_progress * window * step
    for t in range(1, opts.max_iters + 1):
        if active.size == 0:
            break
        qa = q[active]
        f = field.force(qa)
        norm = np.sqrt(f[:, 0] * f[:, 0] + f[:, 1] * f[:, 1])
        stuck = ~(norm > 0) | ~np.isfinite(norm)
        if np.any(stuck):
            status[active[stuck]] = "local_minimum"
            keep = ~stuck
            active, qa, f, norm = active[keep], qa[keep], f[keep], norm[keep]
            if active.size == 0:
                break
        new = qa + (step / norm)[:, None] * f
        hit = _occupied_at(cs, new)
        crossed, inside = _step_crosses(cs, qa, new)
        jumped = crossed & ~hit  # the step's end is free but it passed an occupied cell
        new[jumped] = inside[jumped]
        hit |= crossed
        q[active] = new
        iterations[active] = t
        if progress:
            history[t % (window + 1), active] = new
        if trail is not None:
            trail.append(new[0])
        d = new - goal
        arrived = ~hit & (np.sqrt(d[:, 0] * d[:, 0] + d[:, 1] * d[:, 1]) <= tol)
        if progress and t >= window:
            back = history[(t - window) % (window + 1), active]
            m = new - back
            slow = np.sqrt(m[:, 0] * m[:, 0] + m[:, 1] * m[:, 1]) < threshold
            slow &= ~hit & ~arrived
        else:
            slow = np.zeros(active.size, dtype=bool)
        status[active[hit]] = "collision"
        status[active[arrived]] = "reached"
        status[active[slow]] = "local_minimum"
        active = active[~(hit | arrived | slow)]
    status[active] = "max_iterations"
    return status, q, iterations, None if trail is None else trail.array()


def _descend_one(
    field: PotentialField, starts: NDArray[np.float64], opts: DescentOptions, progress: bool
) -> tuple[NDArray, NDArray, NDArray, NDArray]:
    """:func:`_descend` for one recorded start, in Python floats: the same operations in the
    same order, so the same bits, without the per-step overhead of arrays of one row (the
    descent explorer redraws a whole descent for every change of a slider)."""
    cs = field.cspace
    occ, n, h = cs.occupied, cs.n, cs.step
    ga, gb = float(field.goal[0]), float(field.goal[1])
    step, tol, window = opts.step, opts.tol, opts.window
    threshold = opts.min_progress * window * step
    if field.aggregate == "max":
        one = field._evaluate_one_max

        def force(a: float, b: float) -> tuple[float, float]:
            _, fa, fb = one(a, b)
            return fa, fb
    else:

        def force(a: float, b: float) -> tuple[float, float]:
            f = field.force(np.array([[a, b]]))
            return float(f[0, 0]), float(f[0, 1])

    a, b = float(starts[0, 0]), float(starts[0, 1])
    trail = _Trail(starts[0])
    history = [(a, b)] * (window + 1) if progress else []
    status, iterations = "max_iterations", 0
    da, db = a - ga, b - gb
    if math.sqrt(da * da + db * db) <= tol:
        status = "reached"
    else:
        for t in range(1, opts.max_iters + 1):
            fa, fb = force(a, b)
            norm = math.sqrt(fa * fa + fb * fb)
            if not norm > 0 or not math.isfinite(norm):
                status = "local_minimum"
                break
            scale = step / norm
            na, nb = a + scale * fa, b + scale * fb
            # _occupied_at and _step_crosses of the batch, one row
            hit = bool(occ[round((na % TWO_PI) / h) % n, round((nb % TWO_PI) / h) % n])
            ia, ib, ja, jb = round(a / h), round(b / h), round(na / h), round(nb / h)
            d0, d1 = abs(ja - ia), abs(jb - ib)
            if (
                d0 > 1
                or d1 > 1
                or (d0 == 1 and d1 == 1 and (occ[ja % n, ib % n] or occ[ia % n, jb % n]))
            ):
                crossed, inside = _swept_hits(cs, np.array([[a, b]]), np.array([[na, nb]]))
                if crossed[0]:
                    if not hit:  # the step's end is free but it passed an occupied cell
                        na, nb = float(inside[0, 0]), float(inside[0, 1])
                    hit = True
            a, b = na, nb
            iterations = t
            if progress:
                history[t % (window + 1)] = (a, b)
            trail.append((a, b))
            da, db = a - ga, b - gb
            if hit:
                status = "collision"
                break
            if math.sqrt(da * da + db * db) <= tol:
                status = "reached"
                break
            if progress and t >= window:
                ba, bb = history[(t - window) % (window + 1)]
                ma, mb = a - ba, b - bb
                if math.sqrt(ma * ma + mb * mb) < threshold:
                    status = "local_minimum"
                    break
    return (
        np.array([status], dtype="<U14"),
        np.array([[a, b]]),
        np.array([iterations], dtype=np.intp),
        trail.array(),
    )


class _Trail:
    """A growing ``(M, 2)`` path whose every growth is checked against the memory budget."""

    def __init__(self, start: NDArray) -> None:
        self._data = np.empty((64, 2))
        self._data[0] = start
        self._size = 1

    def append(self, q: NDArray) -> None:
        if self._size == len(self._data):
            rows = 2 * len(self._data)
            check_memory(f"the descent's path ({rows:,} configurations)", rows * 16 * 2)
            grown = np.empty((rows, 2))
            grown[: self._size] = self._data
            self._data = grown
        self._data[self._size] = q
        self._size += 1

    def array(self) -> NDArray:
        return self._data[: self._size].copy()


def gradient_descent(
    field: PotentialField,
    start: ArrayLike,
    step: float,
    max_iters: int = DEFAULT_MAX_ITERS,
    tol: float | None = None,
    *,
    window: int = DEFAULT_WINDOW,
    min_progress: float = DEFAULT_MIN_PROGRESS,
) -> PlanResult:
    """Follow the force of ``field`` from ``start`` in steps of length ``step``.

    Parameters
    ----------
    field : PotentialField
        The field; its goal is the target and its C-space the collision test.
    start : array_like, shape (2,)
        Start configuration ``(alpha, beta)``, radians; must be free.
    step : float
        Step length in radians, ``> 0``.
    max_iters : int
        At most this many steps.
    tol : float, optional
        ``"reached"`` within this distance of the goal, radians; default ``step``.
    window : int, keyword-only
        Steps over which progress is measured (see the module docstring).
    min_progress : float, keyword-only
        ``"local_minimum"`` when the net displacement over ``window`` steps is below
        ``min_progress * window * step``.

    Returns
    -------
    PlanResult
        ``status`` one of ``"reached"``, ``"local_minimum"``, ``"collision"``,
        ``"max_iterations"``; ``path`` of shape ``(iterations + 1, 2)``, start first (on
        ``"collision"`` the last point is the colliding one, in an occupied cell).

    Raises
    ------
    TypeError
        For a ``field`` that is not a :class:`PotentialField`, a start or parameter that is
        not numbers (``max_iters`` and ``window`` must be integers).
    ValueError
        For a start in an occupied cell or not finite, a non-positive step, a negative
        ``max_iters``, a ``window`` below 1, a ``min_progress`` outside ``[0, 1]``.
    MemoryBudgetError
        Before allocating, when the descent's buffers would exceed the memory budget.

    Examples
    --------
    >>> from course_lib.cspace import CSpace
    >>> cs = CSpace.from_occupancy(np.zeros((36, 36), dtype=bool))
    >>> field = PotentialField(cs, goal=(1.0, 1.0), zeta=1.0, eta=0.0, rho0=0.5)
    >>> r = gradient_descent(field, (3.0, 1.0), step=0.1)
    >>> r.status, r.iterations, r.path[-1].round(6).tolist()
    ('reached', 19, [1.1, 1.0])
    """
    instance("field", field, PotentialField)
    opts = DescentOptions(step, max_iters, tol, window=window, min_progress=min_progress)
    q0 = _check_starts(field, configuration("start", start)[None, :])
    status, _, iterations, path = _descend(field, q0, opts, record=True)
    assert path is not None
    return PlanResult(str(status[0]), path, int(iterations[0]))


def descent_outcomes(
    field: PotentialField,
    starts: ArrayLike,
    step: float,
    max_iters: int = DEFAULT_MAX_ITERS,
    tol: float | None = None,
    *,
    window: int = DEFAULT_WINDOW,
    min_progress: float = DEFAULT_MIN_PROGRESS,
) -> tuple[NDArray[np.str_], NDArray[np.float64]]:
    """Run :func:`gradient_descent` from many starts at once; keep only how each ended.

    Every iteration is one set of array operations over the starts still running (one
    force look-up for all of them), so a basin-of-success map over every free cell is
    quick. The result for each start is exactly that of :func:`gradient_descent`.

    Parameters
    ----------
    field, step, max_iters, tol, window, min_progress
        As for :func:`gradient_descent`.
    starts : array_like, shape (K, 2)
        Start configurations, radians; all must be free.

    Returns
    -------
    status : ndarray of str, shape (K,)
        The stop reason of each start.
    final : ndarray, shape (K, 2)
        Where each descent ended (the last point of its path).

    Examples
    --------
    >>> from course_lib.cspace import CSpace
    >>> occ = np.zeros((36, 36), dtype=bool)
    >>> occ[20, 5:31] = True
    >>> cs = CSpace.from_occupancy(occ)
    >>> field = PotentialField(cs, goal=(4.0, 3.0), zeta=1.0, eta=0.05, rho0=0.5)
    >>> status, final = descent_outcomes(field, [[1.0, 3.0], [4.0, 1.0]], step=0.05)
    >>> status.tolist()
    ['local_minimum', 'reached']
    """
    instance("field", field, PotentialField)
    opts = DescentOptions(step, max_iters, tol, window=window, min_progress=min_progress)
    q0 = _check_starts(field, starts)
    status, final, _, _ = _descend(field, q0, opts, record=False)
    return status, final


def basin_map(
    field: PotentialField,
    step: float,
    max_iters: int = DEFAULT_MAX_ITERS,
    tol: float | None = None,
    *,
    window: int = DEFAULT_WINDOW,
    min_progress: float = DEFAULT_MIN_PROGRESS,
) -> NDArray[np.str_]:
    """How descent to ``field``'s goal ends from every free sample: a basin-of-success map.

    :func:`descent_outcomes` from each free cell's sample ``(alphas[i], betas[j])`` at once,
    laid out on the C-space grid. One picture of the local-minimum problem: the cells
    marked ``"reached"`` are the goal's basin of success.

    Parameters
    ----------
    field : PotentialField
        The field, its C-space and its goal.
    step, max_iters, tol, window, min_progress
        As for :func:`gradient_descent` (``step`` and ``tol`` in radians).

    Returns
    -------
    ndarray of str, shape (N, N)
        ``outcomes[i, j]`` is one of :data:`STATUSES` for a free cell, ``"occupied"`` for
        an occupied one.

    Examples
    --------
    >>> from course_lib import scenarios
    >>> s = scenarios.PATH_1.with_(resolution_deg=12)
    >>> outcomes = basin_map(s.field(), s.step)
    >>> outcomes.shape, str(outcomes[s.cspace().cell_of(s.goal_q())])
    ((30, 30), 'reached')
    """
    instance("field", field, PotentialField)
    opts = DescentOptions(step, max_iters, tol, window=window, min_progress=min_progress)
    cspace = field.cspace
    n = cspace.n
    check_memory(f"basin_map's {n} x {n} outcome grid", n * n * (4 * 14 + 16 + 16))
    i, j = np.nonzero(~cspace.occupied)
    status, _ = descent_outcomes(
        field,
        cspace.q_of(i, j),
        opts.step,
        opts.max_iters,
        opts.tol,
        window=opts.window,
        min_progress=opts.min_progress,
    )
    outcomes = np.full(cspace.occupied.shape, "occupied", dtype=f"<U{len('max_iterations')}")
    outcomes[i, j] = status
    return outcomes
