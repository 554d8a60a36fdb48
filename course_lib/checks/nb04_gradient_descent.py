"""Checks of notebook 04, gradient descent: descent_step, is_local_minimum, descend."""

from __future__ import annotations

import functools
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .._constants import TWO_PI
from ..cspace import CSpace
from ..potential import PotentialField
from .common import (
    DESCENT,
    _frozen,
    _graded_alone,
    _inputs_kept,
    check,
    collect,
    matching_slip,
    run,
)
from .harness import (
    Fail,
    as_bool,
    need_function,
    num,
    returned_none,
    show,
    vec,
)


def _step_cases() -> list[tuple[str, NDArray, NDArray, float]]:
    rng = np.random.default_rng(401)
    cases = [("one configuration", np.array([1.0, 1.0]), np.array([3.0, 4.0]), 0.1)]
    for _ in range(6):
        q = rng.uniform(0, TWO_PI, size=2).round(4)
        force = rng.normal(size=2) * 10 ** rng.uniform(-3, 3)
        cases.append(("one configuration", q, force, round(float(rng.uniform(0.005, 0.2)), 4)))
    for m in (3, 5, 8):
        q = rng.uniform(0, TWO_PI, size=(m, 2)).round(4)
        force = rng.normal(size=(m, 2)) * 10 ** rng.uniform(-3, 3, size=(m, 1))
        cases.append(
            (f"{m} configurations at once", q, force, round(float(rng.uniform(0.005, 0.2)), 4))
        )
    cases.append(
        ("one configuration where the force is zero", np.array([2.0, 1.0]), np.zeros(2), 0.1)
    )
    q = rng.uniform(0, TWO_PI, size=(6, 2)).round(4)
    force = rng.normal(size=(6, 2))
    force[[1, 4]] = 0.0
    cases.append(("6 configurations, two of them where the force is zero", q, force, 0.05))
    return cases


def _unit_step(q: NDArray, force: NDArray, step: float) -> NDArray:
    norm = np.linalg.norm(force, axis=-1, keepdims=True)
    return q + step * np.divide(force, norm, out=np.zeros_like(force), where=norm > 0)


_STEP_SLIPS: list[tuple[Callable[[Any], Any], str]] = [
    (
        lambda c: c[1] + c[3] * c[2] / np.linalg.norm(c[2]),
        "You divided by the length of the whole force array; each configuration's force "
        "needs its own length, one per row.",
    ),
    (
        lambda c: c[1] + c[3] * c[2],
        "Divide each force by its length |F| first: only its direction counts.",
    ),
    (
        lambda c: c[1] - c[3] * c[2] / np.linalg.norm(c[2], axis=-1, keepdims=True),
        "You stepped against the force; go along it.",
    ),
    (
        lambda c: c[3] * c[2] / np.linalg.norm(c[2], axis=-1, keepdims=True),
        "You returned the step itself; return q plus the step.",
    ),
]


@check("descent_step")
def check_descent_step(descent_step: Callable[..., Any]) -> str:
    """Check ``descent_step(q, force, step) -> new q`` for one or many configurations.

    ``q`` and ``force`` have shape ``(2,)`` or ``(M, 2)`` (one row per configuration); each
    configuration moves by exactly ``step`` along its own force, ``q + step * F / |F|``,
    and one whose force is exactly zero stays where it is (no direction to go; the worked
    loop of the notebook would divide by zero). ``q`` and ``force`` must not be changed.

    Parameters
    ----------
    descent_step : callable
        The student's function.

    Returns
    -------
    CheckResult

    Examples
    --------
    >>> import numpy as np
    >>> def descent_step(q, force, step):
    ...     return q + step * force / np.linalg.norm(force)  # the worked loop's step
    >>> r = check_descent_step(descent_step)
    >>> r.state, "own length" in r.message
    ('failed', True)
    """
    need_function(descent_step, "descent_step")
    cases = _step_cases()
    for text, q, force, step in cases:
        where = f"for {text}, q = {vec(q)}, force = {vec(force)}, step = {step:g}"
        if q.ndim == 2:
            where = f"for {text} (q and force of shape {q.shape}), step = {step:g}"
        given_q, given_f = q.copy(), force.copy()
        value = run(descent_step, "descent_step", where, given_q, given_f, step, forbidden=DESCENT)
        if not (np.array_equal(given_q, q) and np.array_equal(given_f, force)):
            raise Fail(
                f"your descent_step changed the q or force it was given {where}; return a new "
                "array instead (q + ..., not q += ...)."
            )
        try:
            got = np.asarray(value, dtype=float)
        except (TypeError, ValueError):
            got = np.asarray(None)
        if got.shape != q.shape:
            raise Fail(
                f"your descent_step returned {show(value)} {where}; expected the new "
                f"configurations, an array of shape {q.shape}." + returned_none(value)
            )
        expected = _unit_step(q, force, step)
        rows = np.atleast_2d(
            np.isfinite(got).all(axis=-1)
            & np.isclose(got, expected, rtol=1e-7, atol=1e-9).all(axis=-1)
        )
        if rows.all():
            continue
        k = int(np.argmin(rows.ravel()))
        zero = not np.any(np.atleast_2d(force)[k])
        hint = matching_slip(
            [((text, q, force, step), got)], _STEP_SLIPS, lambda x, y: bool(np.allclose(x, y))
        )
        if zero:
            hint = (
                " Where the force is exactly zero there is no direction to step in: leave that "
                "configuration where it is (dividing by |F| = 0 gives nan)."
            )
        g, e, q0 = (np.atleast_2d(v)[k] for v in (got, expected, q))
        which = f"configuration {k}" if q.ndim == 2 else "q"
        raise Fail(
            f"{where} your descent_step moves {which} by {vec(g - q0)}; expected "
            + (
                "no move, the force there is zero."
                if zero
                else f"a step of length {step:g} along its force, to {vec(e)}."
            )
            + hint
        )
    return (
        f"your descent_step makes a step of length step along each force, stays put where "
        f"the force is zero, and works on one or many configurations ({len(cases)} cases)."
    )


#: The stop rule of the descent exercises (notebook 04): "local_minimum" when the net
#: displacement over the last WINDOW steps is below MIN_PROGRESS * WINDOW * step, whatever
#: the library's defaults.
WINDOW = 10
MIN_PROGRESS = 0.3


def _line(
    start: tuple[float, float], direction: tuple[float, float], steps: int, step: float
) -> NDArray:
    d = np.asarray(direction, dtype=float)
    d = d / np.hypot(*d)
    return np.asarray(start, dtype=float) + step * np.arange(steps + 1)[:, None] * d


def _zigzag(start: NDArray, steps: int, step: float) -> NDArray:
    k = np.arange(1, steps + 1) % 2
    return np.asarray(start, dtype=float) + step * np.stack([k, np.zeros(steps)], axis=-1)


def _local_minimum_cases() -> list[tuple[str, NDArray, float, int, float, bool]]:
    s, w, m = 0.1, WINDOW, MIN_PROGRESS
    straight = _line((1.0, 1.0), (3, 4), 15, s)
    jiggle = np.concatenate([[[2.0, 2.0]], _zigzag(np.array([2.0, 2.0]), 15, s)])
    short = np.concatenate([[[2.0, 2.0]], _zigzag(np.array([2.0, 2.0]), 5, s)])
    run = _line((1.0, 1.0), (1, 0), 20, s)
    run_then_stuck = np.concatenate([run, _zigzag(run[-1], 12, s)])
    stuck = np.concatenate([[[2.0, 2.0]], _zigzag(np.array([2.0, 2.0]), 20, s)])
    stuck_then_run = np.concatenate([stuck, _line(stuck[-1], (0, 1), 12, s)[1:]])
    # net displacement 0.35 over the last 10 steps (moving) but 0.25 over the last 9
    slow = np.linspace([0.1, 0.0], [0.35, 0.0], 10)
    edge_moving = np.concatenate([_line((-1.0, 0.0), (1, 0), 10, s), slow])
    # net 0.25 over the last 10 steps (stuck) but 0.65 over the last 11
    edge_stuck = np.concatenate(
        [_line((-1.3, 0.0), (1, 0), 10, s)[:-1], [[-0.3, 0.0], [0.1, 0.0]]]
        + [np.linspace([0.12, 0.0], [0.35, 0.0], 10)]
    )
    tiny = 0.02
    jiggle5 = np.concatenate(
        [_line((1.0, 1.0), (0, 1), 20, tiny), _zigzag(np.array([1.0, 1.4]), 6, tiny)]
    )
    creep = np.concatenate([_line((0.0, 0.0), (1, 0), 10, s), np.linspace([1.0, 0], [1.4, 0], 11)])
    cases = [
        ("that goes straight for 15 steps", straight, s, w, m),
        ("that steps back and forth for 15 steps", jiggle, s, w, m),
        ("of only 5 steps, back and forth", short, s, w, m),
        ("that goes straight for 20 steps, then back and forth for 12", run_then_stuck, s, w, m),
        ("that steps back and forth for 20 steps, then straight for 12", stuck_then_run, s, w, m),
        ("whose last 10 steps move 0.35 net (the last 9 only 0.25)", edge_moving, s, w, m),
        ("whose last 10 steps move 0.25 net (the last 11 move 0.65)", edge_stuck, s, w, m),
        ("that goes straight for 20 steps, then back and forth for 6", jiggle5, tiny, 5, m),
        ("whose last 10 steps move 0.4 net", creep, s, w, m),
        ("whose last 10 steps move 0.4 net", creep, s, w, 0.5),
    ]
    cases = [c + (True,) for c in cases + _random_walks()]
    return cases + _edge_cases()


def _edge_cases() -> list[tuple[str, NDArray, float, int, float, bool]]:
    """The edges of the rule: exactly ``window`` steps, a net move exactly at the threshold
    (numbers exact in binary, so every order of the product agrees), and the exercise's
    defaults (10, 0.3) left out of the call, where the library's (20, 0.1) differ."""
    s = 0.1
    exact = np.concatenate(
        [_zigzag(np.array([0.0, 0.0]), 3, 0.25), np.linspace([0.0, 0.0], [1.0, 0.0], 9)]
    )
    just = np.linspace([0.0, 0.0], [0.5, 0.0], 9)
    ten = np.concatenate([[[2.0, 2.0]], _zigzag(np.array([2.0, 2.0]), 10, s)])
    steady = _line((0.0, 0.0), (1, 0), 12, 0.4 * s)
    # net 0.24 over the last 10 steps (stuck) but 0.29 over the last 9 (moving at 0.27)
    turn = np.concatenate(
        [_line((-0.5, 0.0), (1, 0), 5, s), [[0.05, 0.0], [0.0, 0.0]]]
        + [np.linspace([0.0, 0.0], [0.29, 0.0], 10)[1:]]
    )
    return [
        ("whose last 8 steps move exactly 1 net", exact, 0.25, 8, 0.5, True),
        ("of exactly 8 steps, moving 0.5 net", just, 0.25, 8, 0.5, True),
        ("of exactly 10 steps, back and forth", ten, s, WINDOW, MIN_PROGRESS, False),
        ("that moves 0.04 a step for 12 steps", steady, s, WINDOW, MIN_PROGRESS, False),
        (
            "whose last 10 steps move 0.24 net (the last 9 move 0.29)",
            turn,
            s,
            WINDOW,
            MIN_PROGRESS,
            False,
        ),
    ]


def _random_walks() -> list[tuple[str, NDArray, float, int, float]]:
    """Seeded walks of steps of length ``step`` turning at random, with drawn ``window`` and
    ``min_progress`` (none within 1e-3 of its threshold), so no answer is tuned to the paths."""
    rng = np.random.default_rng(402)
    out: list[tuple[str, NDArray, float, int, float]] = []
    while len(out) < 6:
        step = round(float(rng.uniform(0.01, 0.1)), 3)
        window = int(rng.integers(3, 16))
        progress = round(float(rng.uniform(0.1, 0.6)), 2)
        turns = np.cumsum(
            rng.normal(scale=float(rng.uniform(0.2, 2.5)), size=int(rng.integers(5, 30)))
        )
        path = np.concatenate(
            [[[1.0, 1.0]], 1.0 + step * np.cumsum(np.stack([np.cos(turns), np.sin(turns)], -1), 0)]
        )
        _, net = _is_local_minimum(path, step, window, progress)
        if net is not None and abs(net - progress * window * step) < 1e-3:
            continue
        out.append(
            (
                f"of {len(path) - 1} steps of length step turning at random",
                path,
                step,
                window,
                progress,
            )
        )
    return out


def _is_local_minimum(
    path: NDArray, step: float, window: int, min_progress: float
) -> tuple[bool, float | None]:
    if len(path) - 1 < window:
        return False, None
    net = float(np.hypot(*(path[-1] - path[-1 - window])))
    return net < min_progress * window * step, net


@check("is_local_minimum")
@_inputs_kept
def check_is_local_minimum(is_local_minimum: Callable[..., Any]) -> str:
    """Check ``is_local_minimum(path, step, window, min_progress) -> bool``, a stop rule.

    True when the path has at least ``window`` steps and its net displacement over the last
    ``window`` steps, ``|path[-1] - path[-1 - window]|``, is less than
    ``min_progress * window * step`` (the rule of :func:`gradient_descent`). Judged on
    synthetic paths (arrays of shape (M, 2)), at the rule's edges too; some calls leave out
    the defaults, which are the exercise's (10, 0.3), not the library's.

    Parameters
    ----------
    is_local_minimum : callable
        The student's function.

    Returns
    -------
    CheckResult

    Examples
    --------
    >>> import numpy as np
    >>> def is_local_minimum(path, step, window=10, min_progress=0.3):
    ...     if len(path) - 1 < window:
    ...         return False
    ...     net = np.linalg.norm(path[-1] - path[-1 - window])
    ...     return bool(net < min_progress * window * step)
    >>> check_is_local_minimum(is_local_minimum).passed
    True
    """
    need_function(is_local_minimum, "is_local_minimum")
    cases = _local_minimum_cases()

    def where(case: tuple[str, NDArray, float, int, float, bool]) -> str:
        text, path, step, window, progress, passed = case
        if not passed:
            return (
                f"for a path {text} ({len(path)} points) with step = {step:g} and the "
                "defaults (window and min_progress not passed)"
            )
        return (
            f"for a path {text} ({len(path)} points) with step = {step:g}, window = {window}, "
            f"min_progress = {progress:g}"
        )

    answers = collect(
        is_local_minimum,
        "is_local_minimum",
        cases,
        where,
        lambda c: (_frozen(c[1]), c[2], c[3], c[4]) if c[5] else (_frozen(c[1]), c[2]),
        lambda value, w: as_bool(value, "is_local_minimum", w),
        forbidden=DESCENT,
    )
    for case, got in answers:
        _, path, step, window, progress, _ = case
        expected, net = _is_local_minimum(path, step, window, progress)
        if got == expected:
            continue
        threshold = progress * window * step
        if net is None:
            why = f"it has fewer than window = {window} steps, too few to judge."
        else:
            why = (
                f"its net displacement over the last {window} steps, |path[-1] - "
                f"path[-1 - window]|, is {num(net)}, {'below' if expected else 'not below'} "
                f"min_progress * window * step = {num(threshold)}."
            )
        raise Fail(
            f"{where(case)} your is_local_minimum returned {got}; expected {expected}: {why}"
            + matching_slip(answers, _MINIMUM_SLIPS)
        )
    return f"your is_local_minimum gives the right verdict on all {len(cases)} test paths."


def _slip_rule(
    case: tuple[str, NDArray, float, int, float, bool],
    back: Callable[[NDArray, int], NDArray] = lambda p, w: p[-1 - w],
    threshold: Callable[[float, int, float], float] = lambda s, w, m: m * w * s,
    measure: str = "net",
    window: int | None = None,
    progress: float | None = None,
    enough: Callable[[int, int], bool] = lambda m, w: m - 1 >= w,
) -> bool:
    _, path, step, w, m, _ = case
    w = w if window is None else window
    m = m if progress is None else progress
    if not enough(len(path), w):
        return False
    if measure == "net":
        size = float(np.hypot(*(path[-1] - back(path, w))))
    else:
        tail = np.diff(path[-1 - w :], axis=0)
        size = float(np.hypot(tail[:, 0], tail[:, 1]).sum())
    return size < threshold(step, w, m)


_MINIMUM_SLIPS: list[tuple[Callable[[Any], Any], str]] = [
    (
        lambda c: _slip_rule(c, window=None if c[5] else 20, progress=None if c[5] else 0.1),
        f"This exercise's defaults are window={WINDOW}, min_progress={MIN_PROGRESS}; the "
        "library's (20, 0.1) are another rule.",
    ),
    (
        lambda c: _slip_rule(c, enough=lambda m, w: m - 1 > w),
        "A path of exactly window steps is long enough to judge: path[-1 - window] is its "
        "first point.",
    ),
    (
        lambda c: _slip_rule(c, threshold=lambda s, w, m: m * s),
        "The threshold is min_progress * window * step: you left window out of it.",
    ),
    (
        lambda c: _slip_rule(c, threshold=lambda s, w, m: m * w),
        "The threshold is min_progress * window * step: you left step out of it.",
    ),
    (
        lambda c: _slip_rule(c, back=lambda p, w: p[0]),
        "Compare with the point window steps back, path[-1 - window], not with the start.",
    ),
    (
        lambda c: _slip_rule(c, back=lambda p, w: p[-w], enough=lambda m, w: m >= w),
        "path[-window] is only window - 1 steps back; the point window steps back is "
        "path[-1 - window].",
    ),
    (
        lambda c: _slip_rule(c, measure="travelled"),
        "Measure the net displacement, not the distance travelled along the path.",
    ),
    (
        lambda c: _slip_rule(c, window=10),
        "Use the window you are given, not a fixed 10.",
    ),
    (
        lambda c: _slip_rule(c, progress=0.3),
        "Use the min_progress you are given, not a fixed 0.3.",
    ),
    (
        lambda c: _slip_rule(c, enough=lambda m, w: True),
        "A path of fewer than window steps is too short to judge: return False for it.",
    ),
]


def _descend_fields() -> list[tuple[str, PotentialField, tuple[float, float], float, int]]:
    occ = np.zeros((36, 36), dtype=bool)
    occ[20, 5:31] = True  # a wall at alpha = 200 deg, beta 50..300 deg
    cs = CSpace.from_occupancy(occ)
    field = PotentialField(cs, goal=(4.0, 3.0), zeta=1.0, eta=0.05, rho0=0.5)
    weak = PotentialField(cs, goal=(4.0, 3.0), zeta=1.0, eta=0.0, rho0=0.5)
    return [
        ("a field with a wall at alpha = 200° and goal (4, 3)", field, (4.0, 1.0), 0.05, 2000),
        ("a field with a wall at alpha = 200° and goal (4, 3)", field, (1.0, 3.0), 0.05, 2000),
        ("the same wall with no repulsion (eta = 0)", weak, (1.0, 3.0), 0.05, 2000),
        ("a field with a wall at alpha = 200° and goal (4, 3)", field, (4.0, 1.0), 0.05, 5),
        ("a field with a wall at alpha = 200° and goal (4, 3)", field, (4.0, 3.03), 0.05, 2000),
        (
            "a thin wall at alpha = 200° just in front of the goal (3.518, 3)",
            _thin_wall_field(),
            (2.0, 3.0),
            0.05,
            2000,
        ),
    ]


def _descend_edges() -> list[tuple[str, PotentialField, tuple[float, float], float, int]]:
    """Where the stop rules' edges decide: a start exactly ``step`` from the goal, a step
    that lands exactly ``step`` from it (exact in binary: pure attraction along an axis),
    and a field whose force is exactly zero everywhere (stop without stepping)."""
    cs = CSpace.from_occupancy(np.zeros((36, 36), dtype=bool))
    pull = PotentialField(cs, goal=(4.0, 3.0), zeta=1.0, eta=0.0, rho0=0.5)
    flat = PotentialField(cs, goal=(4.0, 3.0), zeta=0.0, eta=0.0, rho0=0.5)
    return [
        (
            "a field that zigzags to the goal, met when the last 10 steps also made little "
            "progress",
            _zigzag_field(0.05),
            (1.0, 1.0),
            0.05,
            50,
        ),
        ("pure attraction to the goal (4, 3)", pull, (4.25, 3.0), 0.25, 50),
        ("pure attraction to the goal (4, 3)", pull, (4.0, 4.0), 0.25, 50),
        ("a flat field (zeta = eta = 0: the force is exactly zero)", flat, (1.0, 2.0), 0.1, 50),
    ]


def _zigzag_field(step: float) -> PotentialField:
    """A field whose force zigzags in alpha while creeping in beta, from (1, 1), with its goal
    just within ``step`` of the 10th step: there "reached" and the no-progress rule (net 1.96
    steps over the last 10) hold at once, so only the rules' order decides."""

    def direction(q: NDArray) -> NDArray:
        return np.array([1.0 if q[0] <= 1.0 + 0.5 * step else -1.0, 0.2])

    q = np.array([1.0, 1.0])
    for _ in range(10):
        q = _unit_step(q, direction(q), step)
    goal = (float(q[0]), float(q[1] + 0.9 * step))

    class _Zigzag(PotentialField):
        def force(self, q: ArrayLike) -> NDArray:  # type: ignore[override]
            return direction(np.asarray(q, dtype=float))

    free = CSpace.from_occupancy(np.zeros((36, 36), dtype=bool))
    return _Zigzag(free, goal=goal, zeta=1.0, eta=0.0, rho0=0.5)


@functools.lru_cache(maxsize=1)
def _thin_wall_field() -> PotentialField:
    """A one-cell wall 0.01 rad before the goal: a step lands in it within step of the goal."""
    occ = np.zeros((180, 180), dtype=bool)
    occ[100, 25:155] = True
    return PotentialField(
        CSpace.from_occupancy(occ), goal=(3.518, 3.0), zeta=1.0, eta=0.0, rho0=0.5
    )


_DESCEND_HINTS = {
    "collision": ' After every step, stop with "collision" when not field.cspace.is_free(q).',
    "reached": ' After every step, stop with "reached" when |q - goal| <= step.',
    "local_minimum": (
        ' After every step, stop with "local_minimum" when is_local_minimum(path, step, '
        f"{WINDOW}, {MIN_PROGRESS})."
    ),
    "max_iterations": (
        ' After max_iters steps without any other stop, the status is "max_iterations".'
    ),
}


def _edge_hint(field: PotentialField, ref: _Run) -> str:
    """The rule whose edge decided the reference run's last stop ("" if none did)."""
    q = ref.path[-1]
    if ref.status == "local_minimum" and not np.any(np.asarray(field.force(q))):
        return (
            ' The force there is exactly zero: stop with "local_minimum" before stepping '
            "(a zero force has no direction)."
        )
    gap = float(np.hypot(*(q - np.asarray(field.goal, dtype=float))))
    if ref.status == "reached" and len(ref.path) > 1 and gap == ref.path_step:
        return ' That point is exactly step from the goal: "reached" means |q - goal| <= step.'
    if ref.status == "reached" and gap == ref.path_step:
        return ' The start is exactly step from the goal: "reached" means |q - goal| <= step.'
    return ""


def _reference_step(q: NDArray, force: NDArray, step: float) -> NDArray:
    return _unit_step(np.asarray(q, dtype=float), np.asarray(force, dtype=float), step)


def _reference_minimum(
    path: NDArray, step: float, window: int = WINDOW, min_progress: float = MIN_PROGRESS
) -> bool:
    return _is_local_minimum(np.asarray(path, dtype=float), step, window, min_progress)[0]


_DESCEND_HELPERS = {"descent_step": _reference_step, "is_local_minimum": _reference_minimum}


@dataclass(frozen=True)
class _Run:
    status: str
    path: NDArray
    iterations: int
    path_step: float = 0.0


def _reference_descend(
    field: PotentialField, start: tuple[float, float], step: float, max_iters: int
) -> _Run:
    """The exercise's loop, rule by rule as its text states them (the collision test at the
    new configuration, ``field.cspace.is_free``), so that the check does not follow the
    library's own, finer rules (:func:`gradient_descent` also tests the cells a step
    crosses)."""
    q = np.array(start, dtype=float)
    path = [q]
    goal = np.asarray(field.goal, dtype=float)

    def done(status: str) -> _Run:
        return _Run(status, np.array(path), len(path) - 1, step)

    if np.hypot(*(q - goal)) <= step:
        return done("reached")
    for _ in range(max_iters):
        force = np.asarray(field.force(q), dtype=float)
        if not np.any(force):
            return done("local_minimum")
        q = _unit_step(q, force, step)
        path.append(q)
        if not bool(field.cspace.is_free(q)):
            return done("collision")
        if np.hypot(*(q - goal)) <= step:
            return done("reached")
        if _is_local_minimum(np.array(path), step, WINDOW, MIN_PROGRESS)[0]:
            return done("local_minimum")
    return done("max_iterations")


@check("descend")
@_inputs_kept
def check_descend(descend: Callable[..., Any]) -> str:
    """Check ``descend(field, start, step, max_iters) -> (status, path)``.

    The whole descent loop with the stop rules of the exercise (checked before
    the first step: ``"reached"`` within ``step`` of the goal; after every step, in order:
    ``"collision"`` (``not field.cspace.is_free(q)``), ``"reached"``, ``"local_minimum"``
    (``is_local_minimum(path, step, WINDOW, MIN_PROGRESS)``, i.e. 10 steps and 0.3); after
    ``max_iters`` steps ``"max_iterations"``; also ``"local_minimum"``, without stepping,
    where the force is exactly zero). Compared with the exercise's rules on small synthetic
    fields (on which they agree with ``gradient_descent(..., window=WINDOW,
    min_progress=MIN_PROGRESS)``, which the answer may not call): the status must match and
    the path (start first, one point per step) agree within 1e-6.

    Parameters
    ----------
    descend : callable
        The student's function.

    Returns
    -------
    CheckResult

    Examples
    --------
    >>> from course_lib.descent import gradient_descent
    >>> def descend(field, start, step, max_iters):
    ...     r = gradient_descent(field, start, step, max_iters, window=10, min_progress=0.3)
    ...     return r.status, r.path
    >>> r = check_descend(descend)
    >>> r.state, "gradient_descent" in r.message
    ('failed', True)
    """
    need_function(descend, "descend")
    return _graded_alone(
        descend,
        lambda: _descend(descend),
        {"descent_step": check_descent_step, "is_local_minimum": check_is_local_minimum},
    )


def _descend(descend: Callable[..., Any]) -> str:
    cases = _descend_fields() + _descend_edges()
    for text, field, start, step, max_iters in cases:
        where = f"on {text} from start {vec(start)} with step = {step:g}, max_iters = {max_iters}"
        value = run(
            descend,
            "descend",
            where,
            field,
            _frozen(start),
            step,
            max_iters,
            forbidden=DESCENT,
            helpers=_DESCEND_HELPERS,
        )
        if not (isinstance(value, (tuple, list)) and len(value) == 2):
            raise Fail(
                f"your descend returned {show(value)} {where}; expected a pair (status, path)."
                + returned_none(value)
            )
        status, path = value
        ref = _reference_descend(field, start, step, max_iters)
        if not isinstance(status, str):
            raise Fail(
                f"the status your descend returned {where} is {show(status)}; expected a "
                f"string such as {ref.status!r}."
            )
        try:
            path_arr = np.asarray(path, dtype=float)
        except (TypeError, ValueError):
            path_arr = np.zeros((0,))
        if path_arr.ndim != 2 or path_arr.shape[1:] != (2,) or len(path_arr) == 0:
            raise Fail(
                f"the path your descend returned {where} is {show(path)}; expected an "
                "array of shape (M, 2), start first."
            )
        lengths = np.hypot(*np.diff(path_arr, axis=0).T)
        off = np.flatnonzero(np.abs(lengths - step) > 1e-9 * max(step, 1.0))
        if off.size:
            k = int(off[0]) + 1
            raise Fail(
                f"{where} step {k} of your path has length {num(float(lengths[k - 1]))}; "
                f"every step must have length step = {step:g} (a unit step along the force, "
                "times step)."
            )
        if status == "reached" and ref.status == "collision" and len(path_arr) == len(ref.path):
            raise Fail(
                f"{where} your descend stopped with 'reached' after {len(path_arr) - 1} steps, "
                f"but that last step lands in an obstacle: expected 'collision'. Test "
                '"collision" before "reached": a configuration in an obstacle is a collision '
                "even within step of the goal."
            )
        edge = _edge_hint(field, ref)
        if status == "local_minimum" and ref.status == "reached" and len(path_arr) == len(ref.path):
            edge = (
                " That step is within step of the goal and makes little progress too: test "
                '"reached" before "local_minimum".'
            )
        if status != ref.status:
            raise Fail(
                f"{where} your descend stopped with {status!r} after {len(path_arr) - 1} "
                f"steps; expected {ref.status!r} after {ref.iterations} steps."
                + (edge or _DESCEND_HINTS.get(ref.status, ""))
            )
        if path_arr.shape != ref.path.shape:
            raise Fail(
                f"{where} your path has {len(path_arr)} points; expected {len(ref.path)}: the "
                f"start and one point per step ({ref.iterations} steps, ending {ref.status!r})."
                + edge
            )
        bad = np.flatnonzero(np.hypot(*(path_arr - ref.path).T) > 1e-6)
        if bad.size:
            k = int(bad[0])
            raise Fail(
                f"{where} point {k} of your path is {vec(path_arr[k])}; expected "
                f"{vec(ref.path[k])}"
                + (" (the start)." if k == 0 else ", one step of length step along the force.")
            )
    return (
        f"your descend stops as the exercise's rules say, with the right path, in all "
        f"{len(cases)} runs."
    )
