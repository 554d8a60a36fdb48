"""Gradient descent on a potential field: follow the force in steps of fixed length.

From the start, ``q <- q + step * F(q) / |F(q)|`` until one of the stop rules fires. After
every step, in this order:

1. ``"collision"``: the new ``q`` lies in an occupied cell (its nearest sample, angles
   taken modulo ``2*pi`` as :meth:`CSpace.is_free` does, is occupied). The descent stops
   there and the colliding configuration **is** the last point of the path, so a plot
   shows where it went in.
2. ``"reached"``: the new ``q`` is within ``tol`` (default ``step``) of the goal.
3. ``"local_minimum"``: the descent is not making progress. The rule: after at least
   ``window`` steps, the net displacement over the last ``window`` steps is less than
   ``min_progress * window * step`` (defaults 20 steps and 0.1: less than two steps'
   worth of net travel in twenty). Stepping back and forth around a minimum of the
   potential, which is what a fixed step does there, moves about one step net at most;
   sliding slowly along an obstacle at more than a tenth of a step per step is still
   progress. (In a candidate workspace, disc at ``(40, 55)``, a window of 10 with 0.3
   stopped ``PATH_1`` 0.8 rad short while it was still sliding along the obstacle; with
   20 and 0.1 it reached the goal.) Also ``"local_minimum"``, without stepping, when the
   force is exactly zero.

If none fires within ``max_iters`` steps the status is ``"max_iterations"``. So the
descent never hangs and never says ``"reached"`` farther than ``tol`` from the goal. A start
already within ``tol`` of the goal is ``"reached"`` after 0 steps.

Angles: ``q`` moves on the plain ``(alpha, beta)`` plane, as the field does (not wrapped;
see :mod:`course_lib.potential`). Only the collision test takes angles modulo ``2*pi``,
since it asks the arm.

The force is the field's exact :meth:`PotentialField.force` (a KD-tree look-up of the
obstacle points within ``rho0``, skipped for configurations provably farther than ``rho0``
from every obstacle point), not an interpolation of :meth:`PotentialField.grid`. Both
:func:`gradient_descent` and :func:`descent_outcomes` use one stepping routine, so their
results agree exactly. Exact evaluation is fast enough: every free cell of a 2 deg C-space
(about 11,000 starts) descends in about 0.35 s with ``"max"`` and 1.5 s with ``"sum"``
(``benchmarks/bench_field_descent.py``).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ._validate import number
from .potential import PotentialField
from .result import PlanResult

__all__ = ["gradient_descent", "descent_outcomes", "basin_map", "STATUSES"]

#: The stop reasons, as in :class:`PlanResult`.
STATUSES = ("reached", "local_minimum", "collision", "max_iterations")

DEFAULT_MAX_ITERS = 10_000
DEFAULT_WINDOW = 20
DEFAULT_MIN_PROGRESS = 0.1


def _check_args(
    field: PotentialField,
    step: float,
    max_iters: int,
    tol: float | None,
    window: int,
    min_progress: float,
) -> tuple[float, int, float, int, float]:
    if not isinstance(field, PotentialField):
        raise ValueError(f"field must be a PotentialField, got {type(field).__name__}")
    step = number("step", step, low=0, strict=True, unit="radians")
    if isinstance(max_iters, bool) or not isinstance(max_iters, (int, np.integer)):
        raise ValueError(f"max_iters must be an integer >= 0, got {max_iters!r}")
    if max_iters < 0:
        raise ValueError(f"max_iters must be >= 0, got {max_iters!r}")
    tol = step if tol is None else number("tol", tol, low=0, unit="radians")
    if isinstance(window, bool) or not isinstance(window, (int, np.integer)) or window < 1:
        raise ValueError(f"window must be an integer >= 1, got {window!r}")
    min_progress = number("min_progress", min_progress, low=0, high=1)
    return step, int(max_iters), tol, int(window), min_progress


def _check_starts(field: PotentialField, starts: ArrayLike) -> NDArray[np.float64]:
    q = np.array(starts, dtype=float)
    if q.ndim != 2 or q.shape[1] != 2:
        raise ValueError(f"starts must have shape (K, 2), got {q.shape}")
    if not np.all(np.isfinite(q)):
        raise ValueError("starts must be finite")
    free = np.atleast_1d(field.cspace.is_free(q))
    if not np.all(free):
        k = int(np.flatnonzero(~free)[0])
        i, j = (int(c) for c in field.cspace.cell_of(q[k]))
        raise ValueError(
            f"start {tuple(q[k].tolist())} rad (index {k}) lies in the occupied cell "
            f"({i}, {j}); descent must start from a free configuration"
        )
    return q


def _descend(
    field: PotentialField,
    starts: NDArray[np.float64],
    step: float,
    max_iters: int,
    tol: float,
    window: int,
    min_progress: float,
    record: bool,
) -> tuple[NDArray, NDArray, NDArray, list[NDArray]]:
    """The descent from every row of ``starts`` at once.

    Returns ``(status, final, iterations, trail)``; ``trail`` is the list of ``(K, 2)``
    positions after each step when ``record`` (used with ``K == 1``), else empty.
    """
    cs = field.cspace
    goal = field.goal
    k = len(starts)
    q = starts.copy()
    status = np.full(k, "", dtype="<U14")
    iterations = np.zeros(k, dtype=np.intp)
    d = q - goal
    done = np.sqrt(d[:, 0] * d[:, 0] + d[:, 1] * d[:, 1]) <= tol
    status[done] = "reached"
    active = np.flatnonzero(~done)
    # Ring buffer of the last `window` + 1 positions, for the progress rule.
    history = np.empty((window + 1, k, 2))
    history[0] = q
    trail: list[NDArray] = []
    threshold = min_progress * window * step
    for t in range(1, max_iters + 1):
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
        qa = qa + (step / norm)[:, None] * f
        q[active] = qa
        iterations[active] = t
        history[t % (window + 1), active] = qa
        if record:
            trail.append(qa.copy())
        hit = ~np.atleast_1d(cs.is_free(qa))
        d = qa - goal
        arrived = ~hit & (np.sqrt(d[:, 0] * d[:, 0] + d[:, 1] * d[:, 1]) <= tol)
        if t >= window:
            back = history[(t - window) % (window + 1), active]
            m = qa - back
            slow = np.sqrt(m[:, 0] * m[:, 0] + m[:, 1] * m[:, 1]) < threshold
            slow &= ~hit & ~arrived
        else:
            slow = np.zeros(active.size, dtype=bool)
        status[active[hit]] = "collision"
        status[active[arrived]] = "reached"
        status[active[slow]] = "local_minimum"
        active = active[~(hit | arrived | slow)]
    status[active] = "max_iterations"
    return status, q, iterations, trail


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
        ``"collision"`` the last point is the colliding one).

    Raises
    ------
    ValueError
        For a start in an occupied cell, a non-positive step, a negative ``max_iters``.

    Examples
    --------
    >>> from course_lib.cspace import CSpace
    >>> cs = CSpace.from_occupancy(np.zeros((36, 36), dtype=bool))
    >>> field = PotentialField(cs, goal=(1.0, 1.0), zeta=1.0, eta=0.0, rho0=0.5)
    >>> r = gradient_descent(field, (3.0, 1.0), step=0.1)
    >>> r.status, r.iterations, r.path[-1].round(6).tolist()
    ('reached', 19, [1.1, 1.0])
    """
    step, max_iters, tol, window, min_progress = _check_args(
        field, step, max_iters, tol, window, min_progress
    )
    q0 = np.array(start, dtype=float)
    if q0.shape != (2,):
        raise ValueError(f"start must have shape (2,), got {q0.shape} from {start!r}")
    q0 = _check_starts(field, q0[None, :])
    status, _, iterations, trail = _descend(
        field, q0, step, max_iters, tol, window, min_progress, record=True
    )
    path = np.concatenate([q0] + trail, axis=0)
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
    step, max_iters, tol, window, min_progress = _check_args(
        field, step, max_iters, tol, window, min_progress
    )
    q0 = _check_starts(field, starts)
    status, final, _, _ = _descend(
        field, q0, step, max_iters, tol, window, min_progress, record=False
    )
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
    cspace = field.cspace
    i, j = np.nonzero(~cspace.occupied)
    status, _ = descent_outcomes(
        field, cspace.q_of(i, j), step, max_iters, tol, window=window, min_progress=min_progress
    )
    outcomes = np.full(cspace.occupied.shape, "occupied", dtype=f"<U{len('max_iterations')}")
    outcomes[i, j] = status
    return outcomes
