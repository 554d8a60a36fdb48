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
from every obstacle point), not an interpolation of :meth:`PotentialField.grid`. The step
and each stop rule are written once (``_step``, ``_reached``, ``_moving``, ``_stop``), in
operations that :func:`descent_outcomes` applies to arrays over many starts and
:func:`gradient_descent` to the Python floats of its one start, so their results agree to
the bit; their five parameters (``step``, ``max_iters``, ``tol``, ``window``,
``min_progress``) are one :class:`DescentOptions`. Timings are in
``benchmarks/bench_field_descent.py``.

Memory: the buffers (the progress window over every start, the swept-cell test, the
recorded path) are checked against the memory budget before they are allocated
(``course_lib.set_memory_budget``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ._budget import check_memory
from ._constants import TWO_PI
from ._validate import configuration, configurations, instance, integer, number
from .cspace import CSpace
from .potential import _ARRAYS, _FLOATS, PotentialField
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
    occupied = _occupied_at(_ARRAYS, cs, pieces[..., 0], pieces[..., 1])
    hit = occupied.any(axis=1)
    first_piece = np.argmax(occupied, axis=1)
    return hit, pieces[np.arange(len(p)), first_piece]


# -- the rules of one step, each written once ---------------------------------------------------
# Each is a function of the operations of course_lib.potential._ARRAYS (the batch of
# descent_outcomes, one value per running start) or _FLOATS (the one descent of
# gradient_descent, in Python floats: arrays of one row would cost most of its time), so
# both give the same bits. The codes index STATUSES; _GOING is a descent still running.
_REACHED, _LOCAL_MINIMUM, _COLLISION, _MAX_ITERATIONS = range(len(STATUSES))
_GOING = -1


def _distance(xp: Any, da: Any, db: Any) -> Any:
    return xp.sqrt(da * da + db * db)


def _reached(xp: Any, a: Any, b: Any, goal: tuple[float, float], tol: float) -> Any:
    """The ``"reached"`` rule: within ``tol`` of the goal."""
    return _distance(xp, a - goal[0], b - goal[1]) <= tol


def _moving(norm: Any) -> Any:
    """Whether the force can be followed (``"local_minimum"`` without a step when not)."""
    return (norm > 0) & (norm < math.inf)


def _occupied_at(xp: Any, cs: CSpace, a: Any, b: Any) -> Any:
    """``~cs.is_free`` for the descent's own (finite) configurations, unchecked."""
    h, n = cs.step, cs.n
    return cs.occupied[xp.index((a % TWO_PI) / h) % n, xp.index((b % TWO_PI) / h) % n]


def _step(
    xp: Any, cs: CSpace, a: Any, b: Any, fa: Any, fb: Any, norm: Any, step: float
) -> tuple[Any, Any, Any]:
    """One step of length ``step`` along the force ``(fa, fb)`` from ``(a, b)``, and the
    ``"collision"`` rule: returns the new configuration (moved back to the first point in
    an occupied cell the step crossed, when its end is free) and whether it collides.

    A step between two cells that are the same or share an edge lies in their union; one
    between diagonal neighbours lies in their 2 x 2 block, so it can only cross the block's
    two other cells. Only longer steps, or diagonal ones with an occupied cell in the block,
    take the swept-cells test (:func:`_swept_hits`).
    """
    scale = step / norm
    na, nb = a + scale * fa, b + scale * fb
    hit = _occupied_at(xp, cs, na, nb)
    h, n, occ = cs.step, cs.n, cs.occupied
    ia, ib, ja, jb = xp.index(a / h), xp.index(b / h), xp.index(na / h), xp.index(nb / h)
    d0, d1 = abs(ja - ia), abs(jb - ib)
    corner = occ[ja % n, ib % n] | occ[ia % n, jb % n]
    risky = (d0 > 1) | (d1 > 1) | ((d0 == 1) & (d1 == 1) & corner)
    crossed, inside_a, inside_b = _swept(xp, cs, a, b, na, nb, risky)
    jumped = crossed & xp.not_(hit)  # the step's end is free but it passed an occupied cell
    return xp.where(jumped, inside_a, na), xp.where(jumped, inside_b, nb), hit | crossed


def _swept(
    xp: Any, cs: CSpace, a: Any, b: Any, na: Any, nb: Any, risky: Any
) -> tuple[Any, Any, Any]:
    """:func:`_swept_hits` of the ``risky`` steps: ``(crossed, first point inside)``."""
    if xp.scalar:
        if not risky:
            return False, na, nb
        crossed, inside = _swept_hits(cs, np.array([[a, b]]), np.array([[na, nb]]))
        return bool(crossed[0]), float(inside[0, 0]), float(inside[0, 1])
    rows = np.flatnonzero(risky)
    crossed = np.zeros(len(a), dtype=bool)
    inside_a, inside_b = na.copy(), nb.copy()
    if rows.size:
        p = np.stack([a[rows], b[rows]], axis=-1)
        hits, inside = _swept_hits(cs, p, np.stack([na[rows], nb[rows]], axis=-1))
        crossed[rows] = hits
        inside_a[rows], inside_b[rows] = inside[:, 0], inside[:, 1]
    return crossed, inside_a, inside_b


def _stop(
    xp: Any,
    hit: Any,
    a: Any,
    b: Any,
    goal: tuple[float, float],
    tol: float,
    back: tuple[Any, Any] | None,
    threshold: float,
) -> Any:
    """The stop rules after a step, in the module docstring's order: ``"collision"``, then
    ``"reached"``, then ``"local_minimum"`` when ``back`` (the position ``window`` steps
    ago) is given and the net displacement since is below ``threshold``; else :data:`_GOING`.
    """
    reached = _reached(xp, a, b, goal, tol)
    slow = False if back is None else _distance(xp, a - back[0], b - back[1]) < threshold
    if xp.scalar:
        return _COLLISION if hit else _REACHED if reached else _LOCAL_MINIMUM if slow else _GOING
    code = np.where(slow, _LOCAL_MINIMUM, _GOING)
    return np.where(hit, _COLLISION, np.where(reached, _REACHED, code))


def _check_buffers(field: PotentialField, k: int, opts: DescentOptions, progress: bool) -> None:
    # in floats: a step of 1e300 rad crosses more cells than any integer says shortly
    pieces = 2.0 * (math.floor(opts.step * (1 + 1e-9) / field.cspace.step) + 2) + 1
    positions = opts.window + 1 if progress else 0
    swept = f"{pieces:,.0f}" if pieces < 1e9 else f"{pieces:.3g}"
    check_memory(
        f"the descent's buffers ({k:,} starts, {positions:,} positions each, {swept} swept "
        f"pieces per step of {opts.step:g} rad)",
        8.0 * k * (2 * positions + 8 * pieces + 12),
        hint="use a shorter step, fewer starts or a smaller window",
    )


def _descend(
    field: PotentialField, starts: NDArray[np.float64], opts: DescentOptions
) -> tuple[NDArray, NDArray, NDArray]:
    """The descent from every row of ``starts`` at once, by the rules above on arrays over
    the starts still running. Returns ``(status, final, iterations)``."""
    cs = field.cspace
    goal = (float(field.goal[0]), float(field.goal[1]))
    step, tol, window = opts.step, opts.tol, opts.window
    k = len(starts)
    # The progress rule needs the last `window` positions of every start; it can only fire
    # after `window` steps, so a window longer than max_iters needs no buffer at all.
    progress = window <= opts.max_iters
    _check_buffers(field, k, opts, progress)
    a, b = starts[:, 0].copy(), starts[:, 1].copy()
    code = np.full(k, _GOING, dtype=np.intp)
    iterations = np.zeros(k, dtype=np.intp)
    code[_reached(_ARRAYS, a, b, goal, tol)] = _REACHED
    active = np.flatnonzero(code == _GOING)
    history = np.empty((window + 1, 2, k)) if progress else np.empty((0, 2, k))
    if progress:
        history[0] = a, b
    threshold = opts.min_progress * window * step
    for t in range(1, opts.max_iters + 1):
        if active.size == 0:
            break
        aa, ba = a[active], b[active]
        f = field.force(np.stack([aa, ba], axis=-1))
        fa, fb = f[:, 0], f[:, 1]
        norm = _distance(_ARRAYS, fa, fb)
        moving = _moving(norm)
        if not np.all(moving):
            code[active[~moving]] = _LOCAL_MINIMUM
            active, aa, ba, fa, fb, norm = (x[moving] for x in (active, aa, ba, fa, fb, norm))
            if active.size == 0:
                break
        na, nb, hit = _step(_ARRAYS, cs, aa, ba, fa, fb, norm, step)
        a[active], b[active] = na, nb
        iterations[active] = t
        back = None
        if progress:
            history[t % (window + 1), 0, active] = na
            history[t % (window + 1), 1, active] = nb
            if t >= window:
                old = history[(t - window) % (window + 1)]
                back = old[0, active], old[1, active]
        stop = _stop(_ARRAYS, hit, na, nb, goal, tol, back, threshold)
        done = stop != _GOING
        code[active[done]] = stop[done]
        active = active[~done]
    code[active] = _MAX_ITERATIONS
    return np.array(STATUSES, dtype="<U14")[code], np.stack([a, b], axis=-1), iterations


def _descend_one(
    field: PotentialField, start: NDArray[np.float64], opts: DescentOptions
) -> tuple[str, NDArray, int]:
    """One descent from ``start``, recorded, by the same rules on Python floats (the same
    bits as :func:`_descend`). Returns ``(status, path, iterations)``."""
    cs = field.cspace
    goal = (float(field.goal[0]), float(field.goal[1]))
    step, tol, window = opts.step, opts.tol, opts.window
    progress = window <= opts.max_iters
    _check_buffers(field, 1, opts, progress)
    threshold = opts.min_progress * window * step
    if field.aggregate == "max":
        one = field._evaluate_one

        def force(a: float, b: float) -> tuple[float, float]:
            _, fa, fb = one(a, b)
            return fa, fb
    else:

        def force(a: float, b: float) -> tuple[float, float]:
            f = field.force(np.array([[a, b]]))
            return float(f[0, 0]), float(f[0, 1])

    a, b = float(start[0]), float(start[1])
    trail = _Trail(start)
    history = [(a, b)] * (window + 1) if progress else []
    code = _REACHED if _reached(_FLOATS, a, b, goal, tol) else _GOING
    t = 0
    while code == _GOING and t < opts.max_iters:
        t += 1
        fa, fb = force(a, b)
        norm = _distance(_FLOATS, fa, fb)
        if not _moving(norm):
            code = _LOCAL_MINIMUM
            t -= 1
            break
        a, b, hit = _step(_FLOATS, cs, a, b, fa, fb, norm, step)
        trail.append((a, b))
        back = None
        if progress:
            history[t % (window + 1)] = (a, b)
            if t >= window:
                back = history[(t - window) % (window + 1)]
        code = _stop(_FLOATS, hit, a, b, goal, tol, back, threshold)
    if code == _GOING:
        code = _MAX_ITERATIONS
    return STATUSES[code], trail.array(), t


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
    status, path, iterations = _descend_one(field, q0[0], opts)
    return PlanResult(status, path, iterations)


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
    status, final, _ = _descend(field, q0, opts)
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
