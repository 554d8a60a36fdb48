"""Exercise checks: tell a student at once whether an answer is right and, if not, what is wrong.

Every exercise of notebooks 01-07 is a code cell in which the student writes one function,
followed by a check cell that hands that function (not its result) to the matching check::

    from course_lib import checks

    checks.check_forward(forward)

A check calls the student's function on fixed and seeded random inputs and judges the
answers by properties where it can (the tip agrees with :meth:`Arm.forward`, the inverse
kinematics round-trips, every labelled wave-front cell has a neighbour exactly one lower, a
descent step is a unit step along the force). It returns a :class:`CheckResult`, shown in a
notebook as a coloured box and as plain text elsewhere, in one of three states:

``"passed"``
    "Correct: ..." in one short line.
``"failed"``
    One or two sentences: the input that failed, what was expected and what came back,
    with a hint when the answer matches a known slip (``alpha + beta`` for ``alpha - beta``,
    the stray 1/2 of the notes' repulsive force, four neighbours instead of eight, ...).
``"todo"``
    The function still raises ``NotImplementedError`` (the stub of a student version):
    "not attempted yet".

A check never shows a traceback from inside ``course_lib``: an exception raised by the
student's code becomes a one-sentence message naming its type and the input that caused it,
and a call that runs longer than :data:`TIME_LIMIT` seconds is stopped and reported (on
platforms with ``SIGALRM``, when called from the main thread, as a notebook cell is).
Everything is deterministic (fixed seeds, no timings, no memory addresses), so a check's
output can be compared by nbval.

Autograding
-----------
By default (interactive use) a check never raises, so a student version runs top to bottom
with every check saying "not attempted yet". To make a check *fail its cell*, as nbgrader's
autograder needs, set the environment variable ``COURSE_CHECKS_STRICT=1`` before the kernel
starts (``COURSE_CHECKS_STRICT=1 nbgrader autograde ps1``): every check that does not pass
then raises :class:`CheckFailed`, an ``AssertionError`` whose IPython traceback is just the
message. ``result.assert_passed()`` does the same for one result in any mode.

The exercises, per notebook and from easy to hard, are listed in :data:`EXERCISES`; the
check of exercise ``name`` is ``check_<name>``.

Examples
--------
>>> def forward(arm, alpha, beta):
...     raise NotImplementedError()
>>> result = check_forward(forward)
>>> result.state, result.label
('todo', 'Not attempted yet')
>>> def forward(arm, alpha, beta):
...     return arm.forward(alpha, beta)[1]
>>> check_forward(forward).passed
True
"""

from __future__ import annotations

import functools
import html
import math
import os
import re
import signal
import threading
from collections import deque
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from .cspace import CSpace, build_cspace, collides
from .descent import gradient_descent
from .geometry import Circle, Rectangle, Workspace, segment_in_box, segment_point_distance
from .kinematics import Arm
from .potential import PotentialField
from .wavefront import wavefront_path

__all__ = [
    "CheckResult",
    "CheckFailed",
    "EXERCISES",
    "TIME_LIMIT",
    "STRICT_ENV",
    "HAND_WAVE_OCCUPIED",
    "HAND_WAVE_GOAL",
    "check_forward",
    "check_reachable",
    "check_ik_up",
    "check_segment_hits_circle",
    "check_arm_collides",
    "check_coarse_cspace",
    "check_attractive_force",
    "check_repulsive_potential",
    "check_repulsive_force",
    "check_descent_step",
    "check_is_local_minimum",
    "check_descend",
    "check_grid_local_minima",
    "check_find_trap",
    "check_hand_wave",
    "check_label_wavefront",
    "check_descend_wave",
    "check_path_length_joint",
    "check_path_length_workspace",
    "check_better_planner",
]

#: The exercises of each notebook, easy to hard; ``check_<name>`` checks exercise ``name``.
EXERCISES: dict[str, tuple[str, ...]] = {
    "01_kinematics": ("forward", "reachable", "ik_up"),
    "02_configuration_space": ("segment_hits_circle", "arm_collides", "coarse_cspace"),
    "03_potential_fields": ("attractive_force", "repulsive_potential", "repulsive_force"),
    "04_gradient_descent": ("descent_step", "is_local_minimum", "descend"),
    "05_local_minima": ("grid_local_minima", "find_trap"),
    "06_wavefront": ("hand_wave", "label_wavefront", "descend_wave"),
    "07_comparing_planners": ("path_length_joint", "path_length_workspace", "better_planner"),
}

#: Seconds one call of a student's function may take before the check stops it.
TIME_LIMIT = 10.0

#: Environment variable that makes a check raise :class:`CheckFailed` unless it passes.
STRICT_ENV = "COURSE_CHECKS_STRICT"

TWO_PI = 2.0 * np.pi

# ---------------------------------------------------------------------------------------
# The result
# ---------------------------------------------------------------------------------------

_LABELS = {"passed": "Correct", "failed": "Not right yet", "todo": "Not attempted yet"}
_STYLE = {  # border, background, symbol
    "passed": ("#2e7d32", "#e8f5e9", "&#10004;"),
    "failed": ("#c62828", "#ffebee", "&#10008;"),
    "todo": ("#6d6d6d", "#f3f3f3", "&#9998;"),
}


class CheckFailed(AssertionError):
    """Raised by a check that did not pass, in strict mode or by ``assert_passed``.

    IPython shows only the message (no traceback into ``course_lib``).
    """

    def __init__(self, result: CheckResult) -> None:
        super().__init__(str(result))
        self.result = result

    def _render_traceback_(self) -> list[str]:  # IPython's hook for a custom traceback
        return [f"CheckFailed: {self.result}"]


@dataclass(frozen=True)
class CheckResult:
    """The verdict of one check.

    Attributes
    ----------
    name : str
        The exercise, e.g. ``"forward"``.
    state : {"passed", "failed", "todo"}
        ``"todo"``: the student's function still raises ``NotImplementedError``.
    message : str
        The explanation, one or two sentences.

    Examples
    --------
    >>> r = CheckResult("forward", "failed", "for alpha = 30° ... expected (1, 2).")
    >>> r.passed, r.state
    (False, 'failed')
    >>> print(r)
    [forward] Not right yet: for alpha = 30° ... expected (1, 2).
    """

    name: str
    state: str
    message: str

    def __post_init__(self) -> None:
        if self.state not in _LABELS:
            raise ValueError(f"state must be one of {sorted(_LABELS)}, got {self.state!r}")

    @property
    def passed(self) -> bool:
        """True when the answer is right."""
        return self.state == "passed"

    @property
    def label(self) -> str:
        """``"Correct"``, ``"Not right yet"`` or ``"Not attempted yet"``."""
        return _LABELS[self.state]

    def __str__(self) -> str:
        return f"[{self.name}] {self.label}: {self.message}"

    __repr__ = __str__

    def _repr_html_(self) -> str:
        border, background, symbol = _STYLE[self.state]
        text = html.escape(self.message, quote=False)
        text = re.sub(r"`([^`]+)`", r"<code>\1</code>", text)
        return (
            f'<div class="course-check course-check-{self.state}" style="border-left: 4px solid '
            f'{border}; background: {background}; padding: 0.4em 0.8em; margin: 0.3em 0;">'
            f"<strong>{symbol} {self.label}</strong> (<code>{html.escape(self.name)}</code>): "
            f"{text}</div>"
        )

    def assert_passed(self) -> CheckResult:
        """Raise :class:`CheckFailed` unless the check passed; return ``self`` otherwise.

        Examples
        --------
        >>> CheckResult("forward", "passed", "Correct.").assert_passed().passed
        True
        """
        if not self.passed:
            raise CheckFailed(self)
        return self


def _strict() -> bool:
    return os.environ.get(STRICT_ENV, "").strip().lower() in ("1", "true", "yes", "on")


# ---------------------------------------------------------------------------------------
# Calling the student's code
# ---------------------------------------------------------------------------------------


class _Todo(Exception):
    pass


class _Fail(Exception):
    pass


class _OutOfTime(BaseException):  # BaseException: a student's `except Exception` can't eat it
    pass


@contextmanager
def _time_limit(seconds: float | None) -> Iterator[None]:
    usable = (
        seconds is not None
        and seconds > 0
        and hasattr(signal, "setitimer")
        and threading.current_thread() is threading.main_thread()
        and signal.getitimer(signal.ITIMER_REAL)[0] == 0  # someone else's timer: leave it
    )
    if not usable:
        yield
        return

    def _alarm(signum: int, frame: object) -> None:
        raise _OutOfTime

    previous = signal.signal(signal.SIGALRM, _alarm)
    signal.setitimer(signal.ITIMER_REAL, seconds)
    try:
        yield
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, previous)


_ADDRESS = re.compile(r" at 0x[0-9a-fA-F]+")


def _clean(text: str, limit: int = 160) -> str:
    text = _ADDRESS.sub("", " ".join(str(text).split()))
    return text if len(text) <= limit else text[: limit - 3] + "..."


def _call(fn: Callable[..., Any], fname: str, where: str, *args: Any) -> Any:
    """Call the student's ``fn(*args)``; turn every way it can go wrong into a message."""
    try:
        with _time_limit(TIME_LIMIT):
            return fn(*args)
    except NotImplementedError:
        raise _Todo(fname) from None
    except _OutOfTime:
        raise _Fail(
            f"your {fname} did not finish within {TIME_LIMIT:g} s {where}; look for a loop "
            "that never ends."
        ) from None
    except Exception as exc:  # the student's bug, reported without a traceback
        detail = _clean(str(exc))
        raise _Fail(
            f"your {fname} raised {type(exc).__name__}{': ' + detail if detail else ''} {where}."
        ) from None


def _show(value: Any) -> str:
    """A short, address-free description of what a student's function returned."""
    if value is None:
        return "None"
    if isinstance(value, (bool, np.bool_)):
        return str(bool(value))
    if isinstance(value, (int, float, np.integer, np.floating)):
        return _num(float(value))
    if isinstance(value, np.ndarray):
        if value.size <= 4 and value.dtype.kind in "biuf":
            return "array([" + ", ".join(_num(float(v)) for v in value.ravel()) + "])"
        return f"an array of shape {value.shape}"
    if isinstance(value, (tuple, list)) and len(value) <= 4:
        try:
            parts = [_show(v) for v in value]
        except Exception:  # pragma: no cover - exotic contents
            parts = ["..."]
        o, c = ("(", ")") if isinstance(value, tuple) else ("[", "]")
        return o + ", ".join(parts) + (", " if len(parts) == 1 and o == "(" else "") + c
    if isinstance(value, str):
        return repr(_clean(value, 40))
    return f"a {type(value).__name__}"


def _num(x: float) -> str:
    if not math.isfinite(x):
        return str(x)
    return f"{round(x, 9) + 0.0:.4g}"


def _vec(v: Any) -> str:
    return "(" + ", ".join(_num(float(c)) for c in np.ravel(v)) + ")"


def _deg(a: float) -> str:
    return f"{round(math.degrees(a), 6) + 0.0:.4g}°"


def _config(q: Any) -> str:
    a, b = (float(c) for c in np.ravel(q))
    return f"(alpha, beta) = ({_num(a)}, {_num(b)}) rad = ({_deg(a)}, {_deg(b)})"


def _arm(arm: Arm) -> str:
    return f"Arm({arm.l1:g}, {arm.l2:g}, base=({arm.base[0]:g}, {arm.base[1]:g}))"


def _returned_none(value: Any) -> str:
    return " Did you forget `return`?" if value is None else ""


def _need_function(answer: Any, fname: str) -> None:
    if not callable(answer):
        raise _Fail(
            f"pass your function itself, `check_{fname}({fname})`, not its result; "
            f"got {_show(answer)}."
        )


def _as_point(value: Any, fname: str, where: str, what: str = "a pair (x, y)") -> NDArray:
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        arr = None
    if arr is None or arr.shape != (2,):
        raise _Fail(
            f"your {fname} returned {_show(value)} {where}; expected {what}."
            + _returned_none(value)
        )
    if not np.all(np.isfinite(arr)):
        raise _Fail(f"your {fname} returned {_show(value)} {where}; expected finite numbers.")
    return arr


def _as_number(value: Any, fname: str, where: str, what: str = "a number") -> float:
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        arr = None
    if arr is None or arr.size != 1 or isinstance(value, (bool, np.bool_, str)):
        raise _Fail(
            f"your {fname} returned {_show(value)} {where}; expected {what}."
            + _returned_none(value)
        )
    x = float(arr.reshape(()))
    if not math.isfinite(x):
        raise _Fail(f"your {fname} returned {_show(value)} {where}; expected a finite number.")
    return x


def _as_bool(value: Any, fname: str, where: str) -> bool:
    if isinstance(value, (bool, np.bool_)):
        return bool(value)
    if isinstance(value, np.ndarray) and value.size == 1 and value.dtype == bool:
        return bool(value.reshape(()))
    raise _Fail(
        f"your {fname} returned {_show(value)} {where}; expected True or False."
        + _returned_none(value)
    )


def _check(name: str) -> Callable[[Callable[..., str]], Callable[..., CheckResult]]:
    """Make ``body(answer) -> pass message`` (raising _Todo / _Fail) a check."""

    def decorate(body: Callable[..., str]) -> Callable[..., CheckResult]:
        @functools.wraps(body)
        def check(answer: Any) -> CheckResult:
            try:
                text = body(answer)
                result = CheckResult(name, "passed", text[:1].upper() + text[1:])
            except _Todo:
                result = CheckResult(
                    name,
                    "todo",
                    f"`{name}` still raises NotImplementedError (itself or in a function it "
                    "calls); replace that line with your code, then run its cell and this "
                    "one again.",
                )
            except _Fail as exc:
                text = str(exc)
                result = CheckResult(name, "failed", text[:1].upper() + text[1:])
            except Exception as exc:  # a bug in the check: say so, still no traceback
                result = CheckResult(
                    name,
                    "failed",
                    f"The check itself failed ({type(exc).__name__}: {_clean(str(exc))}). "
                    "This is a bug in course_lib, not in your answer; please tell your "
                    "instructor.",
                )
            if _strict() and not result.passed:
                raise CheckFailed(result)
            return result

        return check

    return decorate


def _close(got: NDArray | float, expected: NDArray | float, scale: float = 1.0) -> bool:
    return bool(np.allclose(got, expected, rtol=1e-7, atol=1e-9 * max(scale, 1.0)))


# ---------------------------------------------------------------------------------------
# 01 kinematics
# ---------------------------------------------------------------------------------------


def _tip(arm: Arm, alpha: float, beta: float) -> NDArray:
    return arm.forward(alpha, beta)[1]


def _forward_cases() -> list[tuple[Arm, float, float]]:
    cases = [
        (Arm(1, 1), 0.0, 0.0),
        (Arm(35, 35, base=(50, 10)), 90.0, 0.0),
        (Arm(35, 35, base=(50, 10)), 30.0, 60.0),
        (Arm(40, 25, base=(50, 10)), 120.0, 45.0),
    ]
    rng = np.random.default_rng(101)
    for _ in range(5):
        l1, l2 = (float(v) for v in rng.integers(10, 51, size=2))
        base = tuple(float(v) for v in rng.integers(0, 101, size=2))
        arm = Arm(l1, l2, base=base)
        for a, b in rng.integers(0, 360, size=(8, 2)):
            cases.append((arm, float(a), float(b)))
    return cases


def _forward_hint(arm: Arm, a: float, b: float, got: NDArray) -> str:
    base = np.asarray(arm.base)
    elbow, tip = arm.forward(a, b)
    sc = arm.l1 + arm.l2 + float(np.abs(base).max())
    swapped = Arm(arm.l2, arm.l1, base=arm.base)
    candidates = [
        (
            _tip(arm, a, -b),
            "Link 2 points along alpha - beta in this course (beta turns it clockwise from "
            "link 1), not alpha + beta.",
        ),
        (
            elbow + arm.l2 * np.array([math.cos(b), math.sin(b)]),
            "beta is measured from link 1, so link 2 points along alpha - beta, not beta.",
        ),
        (elbow, "That is the elbow; add link 2, l2 * (cos(alpha - beta), sin(alpha - beta))."),
        (tip - base, "You left out the base position: add (xb, yb)."),
        (
            _tip(arm, math.radians(a), math.radians(b)),
            "The angles are already radians: do not convert them.",
        ),
        (_tip(swapped, a, b), "l1 is the link at the base (turned by alpha), l2 the outer one."),
        (tip[::-1], "You returned (y, x); return (x, y)."),
    ]
    for point, hint in candidates:
        if _close(got, point, sc):
            return " " + hint
    return ""


@_check("forward")
def check_forward(forward: Callable[[Arm, float, float], Any]) -> str:
    """Check ``forward(arm, alpha, beta) -> (x, y)``, the tip position.

    Compares with :meth:`Arm.forward` on chosen and random arms and angles (radians).

    Parameters
    ----------
    forward : callable
        The student's function; ``alpha``, ``beta`` are floats in radians.

    Returns
    -------
    CheckResult

    Examples
    --------
    >>> import math
    >>> def forward(arm, alpha, beta):
    ...     x = arm.base[0] + arm.l1 * math.cos(alpha) + arm.l2 * math.cos(alpha + beta)
    ...     y = arm.base[1] + arm.l1 * math.sin(alpha) + arm.l2 * math.sin(alpha + beta)
    ...     return x, y
    >>> r = check_forward(forward)
    >>> r.state, "alpha - beta" in r.message
    ('failed', True)
    """
    _need_function(forward, "forward")
    cases = _forward_cases()
    for arm, a_deg, b_deg in cases:
        a, b = math.radians(a_deg), math.radians(b_deg)
        where = f"for {_arm(arm)} at alpha = {_deg(a)}, beta = {_deg(b)} ({_num(a)}, {_num(b)} rad)"
        value = _call(forward, "forward", where, arm, a, b)
        arr = np.asarray(value, dtype=object)
        if (
            arr.shape[:1] == (2,)
            and arr.ndim == 2
            or (isinstance(value, tuple) and len(value) == 2 and np.ndim(value[0]) == 1)
        ):
            raise _Fail(
                f"your forward returned two points {where}; return only the tip (x, y), "
                "not (elbow, tip)."
            )
        got = _as_point(value, "forward", where, "the tip as a pair (x, y)")
        expected = _tip(arm, a, b)
        scale = arm.l1 + arm.l2 + max(abs(arm.base[0]), abs(arm.base[1]))
        if not _close(got, expected, scale):
            raise _Fail(
                f"{where} your forward returned {_vec(got)}; the tip is at {_vec(expected)}."
                + _forward_hint(arm, a, b, got)
            )
    arms = len({arm for arm, _, _ in cases})
    return (
        f"your forward agrees with Arm.forward at all {len(cases)} test configurations "
        f"of {arms} arms."
    )


def _reachable_cases() -> list[tuple[Arm, float, float]]:
    a = Arm(40, 25, base=(50, 10))  # reaches 15 to 65
    b = Arm(35, 35, base=(50, 10))  # reaches 0 to 70
    offsets = [(30, 0), (0, 65), (39, 52), (0, 66), (10, 0), (0, 15), (9, 12), (0, 0), (-60, -30)]
    cases = [(a, 50.0 + dx, 10.0 + dy) for dx, dy in offsets]
    cases += [(b, 50.0, 10.0), (b, 50.0 - 70.0, 10.0), (b, 50.0, 81.0)]
    rng = np.random.default_rng(102)
    for arm in (a, b, Arm(20, 45, base=(30, 60))):
        inner, outer = arm.reach
        for x, y in rng.uniform(-90, 90, size=(20, 2)):
            d = math.hypot(x, y)
            if min(abs(d - inner), abs(d - outer)) > 1e-6:
                cases.append(
                    (arm, arm.base[0] + round(float(x), 3), arm.base[1] + round(float(y), 3))
                )
    return cases


def _reach(arm: Arm, x: float, y: float) -> tuple[float, bool]:
    d = math.hypot(x - arm.base[0], y - arm.base[1])
    inner, outer = arm.reach
    return d, inner <= d <= outer


@_check("reachable")
def check_reachable(reachable: Callable[[Arm, float, float], Any]) -> str:
    """Check ``reachable(arm, x, y) -> bool``: can the tip get to ``(x, y)``?

    True exactly when the distance ``d`` from the base is in ``|l1 - l2| <= d <= l1 + l2``
    (both circles included: arm fully stretched or fully folded).

    Parameters
    ----------
    reachable : callable
        The student's function.

    Returns
    -------
    CheckResult

    Examples
    --------
    >>> import math
    >>> def reachable(arm, x, y):
    ...     return math.hypot(x - arm.base[0], y - arm.base[1]) <= arm.l1 + arm.l2
    >>> r = check_reachable(reachable)
    >>> r.state, "|l1 - l2|" in r.message
    ('failed', True)
    """
    _need_function(reachable, "reachable")
    cases = _reachable_cases()
    for arm, x, y in cases:
        d, expected = _reach(arm, x, y)
        where = f"for {_arm(arm)} and the point ({x:g}, {y:g}), {_num(d)} from the base"
        got = _as_bool(_call(reachable, "reachable", where, arm, x, y), "reachable", where)
        if got != expected:
            inner, outer = arm.reach
            hint = ""
            if math.isclose(d, inner) or math.isclose(d, outer):
                hint = (
                    " Points on the two circles are reachable (arm stretched out or folded "
                    "back): use <=, not <."
                )
            elif expected is False and d < inner:
                hint = (
                    f" Points closer to the base than |l1 - l2| = {inner:g} are out of reach "
                    "too: the arm cannot fold tighter than that."
                )
            elif (abs(arm.l1 - arm.l2) <= math.hypot(x, y) <= arm.l1 + arm.l2) == got:
                hint = " Measure the distance from the base (xb, yb), not from the origin."
            raise _Fail(
                f"{where}, your reachable returned {got}; expected {expected} (this arm reaches "
                f"distances from {inner:g} to {outer:g})." + hint
            )
    return (
        f"your reachable gives the right answer for all {len(cases)} points, boundaries included."
    )


def _ik_cases() -> list[tuple[Arm, float, float]]:
    cases = [
        (Arm(35, 35, base=(50, 10)), 60.0, 40.0),
        (Arm(35, 35, base=(50, 10)), 20.0, 70.0),
        (Arm(40, 40, base=(50, 10)), 30.0, 80.0),
        (Arm(40, 25, base=(50, 50)), 20.0, 30.0),
    ]
    rng = np.random.default_rng(103)
    for _ in range(4):
        l1, l2 = (float(v) for v in rng.integers(10, 51, size=2))
        arm = Arm(l1, l2, base=tuple(float(v) for v in rng.integers(20, 81, size=2)))
        inner, outer = arm.reach
        margin = 0.05 * (outer - inner)
        for _ in range(6):
            d = rng.uniform(inner + margin, outer - margin)
            t = rng.uniform(0, TWO_PI)
            x = round(arm.base[0] + d * math.cos(t), 3)
            y = round(arm.base[1] + d * math.sin(t), 3)
            cases.append((arm, x, y))
    return cases


@_check("ik_up")
def check_ik_up(ik_up: Callable[[Arm, float, float], Any]) -> str:
    """Check ``ik_up(arm, x, y) -> (alpha, beta)``, the elbow-up inverse kinematics.

    The answer must put the tip on the target (by :meth:`Arm.forward`) with
    ``sin(beta) >= 0``; any angle equal modulo ``2*pi`` is accepted. Targets lie inside the
    reachable annulus.

    Parameters
    ----------
    ik_up : callable
        The student's function, returning radians.

    Returns
    -------
    CheckResult

    Examples
    --------
    >>> def ik_up(arm, x, y):
    ...     return arm.inverse(x, y, elbow="down")
    >>> r = check_ik_up(ik_up)
    >>> r.state, "elbow-down" in r.message
    ('failed', True)
    """
    _need_function(ik_up, "ik_up")
    cases = _ik_cases()
    for arm, x, y in cases:
        where = f"for {_arm(arm)} and the target ({x:g}, {y:g})"
        value = _call(ik_up, "ik_up", where, arm, x, y)
        alpha, beta = _as_point(value, "ik_up", where, "a pair (alpha, beta) in radians")
        tip = _tip(arm, alpha, beta)
        target = np.array([x, y])
        tol = 1e-6 * (arm.l1 + arm.l2)
        on_target = float(np.hypot(*(tip - target))) <= tol
        if on_target and math.sin(beta) >= -1e-9:
            continue
        said = f"{where} your ik_up returned {_config((alpha, beta))}"
        if on_target:
            raise _Fail(
                f"{said}, which reaches the target on the elbow-down branch (sin(beta) = "
                f"{_num(math.sin(beta))} < 0). Elbow up means sin(beta) >= 0: the elbow on the "
                "counter-clockwise side of the line from the base to the target."
            )
        hint = ""
        if float(np.hypot(*(_tip(arm, alpha, -beta) - target))) <= tol:
            hint = (
                " Those angles would be right if link 2 pointed along alpha + beta; in this "
                "course it points along alpha - beta."
            )
        elif float(np.hypot(*(_tip(arm, math.radians(alpha), math.radians(beta)) - target))) <= tol:
            hint = " Return radians, not degrees."
        elif float(np.hypot(*(Arm(arm.l1, arm.l2).forward(alpha, beta)[1] - target))) <= tol:
            hint = " Subtract the base position from the target first."
        raise _Fail(f"{said}, which puts the tip at {_vec(tip)}, not on the target." + hint)
    return f"your ik_up reaches all {len(cases)} targets with the elbow up (sin(beta) >= 0)."


# ---------------------------------------------------------------------------------------
# 02 configuration space
# ---------------------------------------------------------------------------------------


def _line_distance(p: NDArray, q: NDArray, c: NDArray) -> float:
    d = q - p
    return float(abs(d[0] * (c - p)[1] - d[1] * (c - p)[0]) / math.hypot(*d))


def _segment_cases() -> list[tuple[tuple[float, ...], ...]]:
    cases = [
        ((0, 0), (10, 0), (5, 3), 4),  # crosses the middle
        ((0, 0), (10, 0), (5, 3), 2),  # passes by
        ((0, 0), (10, 0), (15, 1), 3),  # the line crosses the disc, the segment stops short
        ((0, 0), (10, 0), (5, 5), 5),  # tangent: touching counts
        ((1, 1), (30, 30), (0, 0), 2),  # one end inside
        ((2, 2), (3, 3), (0, 0), 10),  # wholly inside
        ((0, 0), (10, 0), (-3, 4), 5),  # the end point touches the circle
    ]
    rng = np.random.default_rng(201)
    while len(cases) < 120:
        p, q, c = (tuple(float(v) for v in rng.integers(0, 101, size=2)) for _ in range(3))
        r = float(rng.integers(1, 31))
        if p == q:
            continue
        dist = float(segment_point_distance(p, q, c))
        if abs(dist - r) > 1e-6:
            cases.append((p, q, c, r))
    return cases


@_check("segment_hits_circle")
def check_segment_hits_circle(segment_hits_circle: Callable[..., Any]) -> str:
    """Check ``segment_hits_circle(p, q, center, radius) -> bool``.

    True when the closed segment ``p``-``q`` touches the closed disc: its closest point to
    the centre is at most ``radius`` away. ``p``, ``q``, ``center`` are arrays of shape (2,).

    Parameters
    ----------
    segment_hits_circle : callable
        The student's function.

    Returns
    -------
    CheckResult

    Examples
    --------
    >>> import numpy as np
    >>> def segment_hits_circle(p, q, center, radius):
    ...     d = q - p
    ...     t = np.clip(np.dot(center - p, d) / np.dot(d, d), 0, 1)
    ...     return bool(np.linalg.norm(p + t * d - center) <= radius)
    >>> check_segment_hits_circle(segment_hits_circle).passed
    True
    """
    _need_function(segment_hits_circle, "segment_hits_circle")
    cases = _segment_cases()
    for p, q, c, r in cases:
        pa, qa, ca = (np.array(v, dtype=float) for v in (p, q, c))
        dist = float(segment_point_distance(pa, qa, ca))
        expected = dist <= r
        where = f"for p = {_vec(pa)}, q = {_vec(qa)}, center = {_vec(ca)}, radius = {r:g}"
        value = _call(
            segment_hits_circle, "segment_hits_circle", where, pa.copy(), qa.copy(), ca.copy(), r
        )
        got = _as_bool(value, "segment_hits_circle", where)
        if got == expected:
            continue
        ends_out = min(math.dist(p, c), math.dist(q, c)) > r
        if expected and math.isclose(dist, r):
            hint = " Touching counts as a hit (the disc is closed): use <=, not <."
        elif expected and math.dist(p, c) <= r and math.dist(q, c) <= r:
            hint = " A segment lying wholly inside the disc hits it too."
        elif expected and ends_out:
            hint = " Both ends are outside the circle, but the middle of the segment crosses it."
        elif not expected and _line_distance(pa, qa, ca) <= r:
            hint = (
                " The line through p and q passes within the radius, but the segment stops "
                "short: clamp the closest point to the segment (t in [0, 1])."
            )
        else:
            hint = ""
        raise _Fail(
            f"{where} your segment_hits_circle returned {got}; expected {expected}: the "
            f"segment's closest point is {_num(dist)} from the centre." + hint
        )
    return f"your segment_hits_circle is right on all {len(cases)} segments, touching included."


#: The arm and workspace the C-space checks use (no configuration on the 15 deg grid comes
#: within 1e-6 of touching, so any correct implementation agrees cell for cell).
_CS_ARM = Arm(37, 29, base=(50, 12))
_CS_WORKSPACE = Workspace(obstacles=(Circle((38, 40), 6), Rectangle(64, 80, 44, 54)))


def _describe_obstacle(ob: Circle | Rectangle) -> str:
    if isinstance(ob, Circle):
        return f"the circle at {_vec(ob.center)} of radius {ob.radius:g}"
    return f"the rectangle x {ob.xmin:g}..{ob.xmax:g}, y {ob.ymin:g}..{ob.ymax:g}"


def _collision_reason(arm: Arm, ws: Workspace, alpha: float, beta: float) -> str:
    elbow, tip = arm.forward(alpha, beta)
    base = np.asarray(arm.base)
    for link, (p, q) in (("link 1 (base to elbow)", (base, elbow)), ("link 2", (elbow, tip))):
        if not bool(segment_in_box(p, q, ws.bounds)):
            box = ", ".join(f"{b:g}" for b in ws.bounds)
            return f"{link} leaves the workspace box ({box})"
        for ob in ws.obstacles:
            if bool(ob.segment_hits(p, q)):
                return f"{link} touches {_describe_obstacle(ob)}"
    return "both links stay inside the box and clear of the obstacles"


def _describe_workspace(ws: Workspace) -> str:
    obs = " and ".join(_describe_obstacle(ob) for ob in ws.obstacles)
    return f"the box {tuple(round(b) for b in ws.bounds)} with {obs}"


def _collide_configs() -> NDArray:
    return np.random.default_rng(202).uniform(0, TWO_PI, size=(150, 2))


@_check("arm_collides")
def check_arm_collides(arm_collides: Callable[..., Any]) -> str:
    """Check ``arm_collides(arm, workspace, alpha, beta) -> bool`` for one configuration.

    True when either link (base to elbow, elbow to tip) leaves the workspace box or touches
    an obstacle; compared with the library's exact test on random configurations.

    Parameters
    ----------
    arm_collides : callable
        The student's function.

    Returns
    -------
    CheckResult

    Examples
    --------
    >>> def arm_collides(arm, workspace, alpha, beta):
    ...     elbow, tip = arm.forward(alpha, beta)
    ...     return bool(workspace.segment_collides(elbow, tip))  # forgets link 1
    >>> r = check_arm_collides(arm_collides)
    >>> r.state, "link 1" in r.message
    ('failed', True)
    """
    _need_function(arm_collides, "arm_collides")
    arm, ws = _CS_ARM, _CS_WORKSPACE
    configs = _collide_configs()
    for alpha, beta in configs:
        a, b = float(alpha), float(beta)
        expected = bool(collides(arm, ws, a, b))
        where = f"for {_arm(arm)} at {_config((a, b))} in {_describe_workspace(ws)}"
        got = _as_bool(
            _call(arm_collides, "arm_collides", where, arm, ws, a, b), "arm_collides", where
        )
        if got != expected:
            raise _Fail(
                f"{where}, your arm_collides returned {got}; expected {expected}: "
                f"{_collision_reason(arm, ws, a, b)}."
            )
    return f"your arm_collides agrees with the exact test at {len(configs)} random configurations."


@_check("coarse_cspace")
def check_coarse_cspace(coarse_cspace: Callable[..., Any]) -> str:
    """Check ``coarse_cspace(arm, workspace, resolution_deg) -> bool array (N, N)``.

    Compared cell for cell with :func:`build_cspace` at 30 and 15 degrees: ``occupied[i, j]``
    is ``(alpha, beta) = (i, j) * resolution_deg`` degrees, ``N = round(360 / resolution_deg)``.

    Parameters
    ----------
    coarse_cspace : callable
        The student's function.

    Returns
    -------
    CheckResult

    Examples
    --------
    >>> def coarse_cspace(arm, workspace, resolution_deg):
    ...     return build_cspace(arm, workspace, resolution_deg).occupied.T
    >>> r = check_coarse_cspace(coarse_cspace)
    >>> r.state, "transposed" in r.message
    ('failed', True)
    """
    _need_function(coarse_cspace, "coarse_cspace")
    arm, ws = _CS_ARM, _CS_WORKSPACE
    for res in (30.0, 15.0):
        expected = build_cspace(arm, ws, res).occupied
        n = expected.shape[0]
        where = f"for {_arm(arm)} in {_describe_workspace(ws)} at resolution_deg = {res:g}"
        value = _call(coarse_cspace, "coarse_cspace", where, arm, ws, res)
        try:
            got = np.asarray(value)
        except Exception:  # pragma: no cover - exotic return values
            got = np.asarray(None)
        if got.dtype != bool and got.dtype.kind in "iuf" and np.isin(got, (0, 1)).all():
            got = got.astype(bool)
        if got.shape != expected.shape:
            hint = ""
            if got.ndim == 2 and got.shape[0] == n + 1:
                hint = (
                    f" Use alpha = i * {res:g} deg for i = 0..{n - 1}: 360 deg is the same "
                    "configuration as 0 deg."
                )
            raise _Fail(
                f"{where} your coarse_cspace returned {_show(value)}; expected a {n} x {n} "
                f"array, N = round(360 / resolution_deg)." + hint + _returned_none(value)
            )
        if got.dtype != bool:
            raise _Fail(
                f"{where} your coarse_cspace's grid holds {got.dtype} values; expected True/False."
            )
        wrong = np.argwhere(got != expected)
        if len(wrong) == 0:
            continue
        i, j = (int(k) for k in wrong[0])
        a, b = math.radians(i * res), math.radians(j * res)
        marked = "occupied" if got[i, j] else "free"
        truth = _collision_reason(arm, ws, a, b)
        hint = ""
        if np.array_equal(got, expected.T):
            hint = " Your grid is transposed: occupied[i, j] must be (alphas[i], betas[j])."
        raise _Fail(
            f"{where}, cell [{i}, {j}], i.e. alpha = {i * res:g}°, beta = {j * res:g}°, is "
            f"{marked} in your grid, but {truth} ({len(wrong)} of {n * n} cells differ)." + hint
        )
    return "your grids match build_cspace cell for cell at 30° and at 15°."


# ---------------------------------------------------------------------------------------
# 03 potential fields
# ---------------------------------------------------------------------------------------


def _u_rep(q: NDArray, qk: NDArray, eta: float, rho0: float) -> float:
    rho = float(np.hypot(*(q - qk)))
    return 0.5 * eta * (1.0 / rho - 1.0 / rho0) ** 2 if rho < rho0 else 0.0


def _f_rep(q: NDArray, qk: NDArray, eta: float, rho0: float) -> NDArray:
    d = q - qk
    rho = float(np.hypot(*d))
    if rho >= rho0:
        return np.zeros(2)
    return eta * (1.0 / rho - 1.0 / rho0) / rho**2 * d / rho


def _repulsive_where(q: NDArray, qk: NDArray, rho: float, eta: float, rho0: float) -> str:
    return f"for q = {_vec(q)}, qk = {_vec(qk)} (rho = {_num(rho)}), eta = {eta:g}, rho0 = {rho0:g}"


def _minus_numeric_gradient(u: Callable[[NDArray], float], q: NDArray, h: float) -> NDArray:
    e = np.eye(2) * h
    return -np.array([(u(q + e[k]) - u(q - e[k])) / (2 * h) for k in range(2)])


def _attractive_cases() -> list[tuple[NDArray, NDArray, float]]:
    cases = [(np.array([1.0, 1.0]), np.array([0.0, 0.0]), 1.0)]
    rng = np.random.default_rng(301)
    for _ in range(20):
        q, goal = rng.uniform(0, TWO_PI, size=(2, 2)).round(4)
        cases.append((q, goal, round(float(rng.uniform(0.1, 5)), 3)))
    return cases


@_check("attractive_force")
def check_attractive_force(attractive_force: Callable[..., Any]) -> str:
    """Check ``attractive_force(q, goal, zeta) -> array (2,)``: ``-zeta * (q - goal)``.

    That is minus the gradient of ``0.5 * zeta * |q - goal|^2``; ``q``, ``goal`` are arrays
    of shape (2,), radians.

    Parameters
    ----------
    attractive_force : callable
        The student's function.

    Returns
    -------
    CheckResult

    Examples
    --------
    >>> def attractive_force(q, goal, zeta):
    ...     return zeta * (q - goal)
    >>> r = check_attractive_force(attractive_force)
    >>> r.state, "away from the goal" in r.message
    ('failed', True)
    """
    _need_function(attractive_force, "attractive_force")
    cases = _attractive_cases()
    for q, goal, zeta in cases:
        where = f"for q = {_vec(q)}, goal = {_vec(goal)}, zeta = {zeta:g}"
        value = _call(attractive_force, "attractive_force", where, q.copy(), goal.copy(), zeta)
        got = _as_point(value, "attractive_force", where, "a force vector of shape (2,)")
        expected = -zeta * (q - goal)
        if _close(got, expected):
            continue
        hint = ""
        if _close(got, -expected):
            hint = " Your force points away from the goal: the force is minus the gradient."
        elif _close(got, 0.5 * expected):
            hint = " Drop the 1/2: the gradient of 0.5 * zeta * |q - goal|^2 is zeta * (q - goal)."
        elif _close(got, expected / zeta):
            hint = " Multiply by zeta."
        raise _Fail(
            f"{where} your attractive_force returned {_vec(got)}; expected -zeta * (q - goal) "
            f"= {_vec(expected)}." + hint
        )
    return f"your attractive_force is -zeta * (q - goal) at all {len(cases)} test points."


def _repulsive_cases() -> list[tuple[NDArray, NDArray, float, float]]:
    cases = [
        (np.array([1.0, 1.0]), np.array([1.0, 1.25]), 1.0, 1.0),  # rho = 0.25: inside
        (np.array([1.0, 1.0]), np.array([1.0, 3.0]), 1.0, 1.0),  # rho = 2: beyond rho0
    ]
    rng = np.random.default_rng(302)
    for k in range(24):
        rho0 = round(float(rng.uniform(0.2, 1.0)), 3)
        eta = round(float(rng.uniform(0.01, 2.0)), 3)
        rho = rho0 * (rng.uniform(0.1, 0.9) if k % 3 else rng.uniform(1.1, 3.0))
        t = rng.uniform(0, TWO_PI)
        qk = rng.uniform(0, TWO_PI, size=2).round(4)
        q = qk + rho * np.array([math.cos(t), math.sin(t)])
        cases.append((q, qk, eta, rho0))
    return cases


@_check("repulsive_potential")
def check_repulsive_potential(repulsive_potential: Callable[..., Any]) -> str:
    """Check ``repulsive_potential(q, qk, eta, rho0) -> float`` of one obstacle point.

    ``0.5 * eta * (1/rho - 1/rho0)^2`` for ``rho = |q - qk| < rho0``, else 0.

    Parameters
    ----------
    repulsive_potential : callable
        The student's function; ``q``, ``qk`` are arrays of shape (2,).

    Returns
    -------
    CheckResult

    Examples
    --------
    >>> import numpy as np
    >>> def repulsive_potential(q, qk, eta, rho0):
    ...     rho = np.linalg.norm(q - qk)
    ...     return 0.5 * eta * (1 / rho - 1 / rho0) ** 2  # no cut-off
    >>> r = check_repulsive_potential(repulsive_potential)
    >>> r.state, "Beyond rho0" in r.message
    ('failed', True)
    """
    _need_function(repulsive_potential, "repulsive_potential")
    cases = _repulsive_cases()
    for q, qk, eta, rho0 in cases:
        rho = float(np.hypot(*(q - qk)))
        where = _repulsive_where(q, qk, rho, eta, rho0)
        value = _call(
            repulsive_potential, "repulsive_potential", where, q.copy(), qk.copy(), eta, rho0
        )
        got = _as_number(value, "repulsive_potential", where)
        expected = _u_rep(q, qk, eta, rho0)
        if _close(got, expected):
            continue
        hint = ""
        inner = 0.5 * eta * (1 / rho - 1 / rho0) ** 2
        if rho >= rho0:
            hint = " Beyond rho0 the point does not repel: the potential is 0 there."
        elif _close(got, 2 * expected):
            hint = " You left out the factor 1/2."
        elif _close(got, 0.5 * eta * (1 / rho - 1 / rho0)):
            hint = " Square the bracket (1/rho - 1/rho0)."
        elif _close(got, 0.5 * eta * (1 / rho**2 - 1 / rho0**2) ** 2):
            hint = " rho is the distance |q - qk| itself, not its square."
        raise _Fail(
            f"{where} your repulsive_potential returned {_num(got)}; expected {_num(expected)}"
            + (" (rho < rho0, so 0.5 * eta * (1/rho - 1/rho0)^2)." if inner and rho < rho0 else ".")
            + hint
        )
    return (
        f"your repulsive_potential is right at all {len(cases)} test points, inside and "
        "beyond rho0."
    )


@_check("repulsive_force")
def check_repulsive_force(repulsive_force: Callable[..., Any]) -> str:
    """Check ``repulsive_force(q, qk, eta, rho0) -> array (2,)``, minus the gradient.

    The force must equal minus the central-difference gradient of
    ``0.5 * eta * (1/rho - 1/rho0)^2`` and the exact formula
    ``eta * (1/rho - 1/rho0) * (1/rho^2) * (q - qk) / rho`` for ``rho < rho0`` (0 beyond),
    which has no factor 1/2 (the notes' force formula does, by mistake).

    Parameters
    ----------
    repulsive_force : callable
        The student's function; ``q``, ``qk`` are arrays of shape (2,).

    Returns
    -------
    CheckResult

    Examples
    --------
    >>> import numpy as np
    >>> def repulsive_force(q, qk, eta, rho0):
    ...     rho = np.linalg.norm(q - qk)
    ...     if rho >= rho0:
    ...         return np.zeros(2)
    ...     return 0.5 * eta * (1 / rho - 1 / rho0) / rho**2 * (q - qk) / rho  # as in the notes
    >>> r = check_repulsive_force(repulsive_force)
    >>> r.state, "1/2" in r.message
    ('failed', True)
    """
    _need_function(repulsive_force, "repulsive_force")
    cases = _repulsive_cases()
    for q, qk, eta, rho0 in cases:
        d = q - qk
        rho = float(np.hypot(*d))
        where = _repulsive_where(q, qk, rho, eta, rho0)
        value = _call(repulsive_force, "repulsive_force", where, q.copy(), qk.copy(), eta, rho0)
        got = _as_point(value, "repulsive_force", where, "a force vector of shape (2,)")
        expected = _f_rep(q, qk, eta, rho0)
        numeric = _minus_numeric_gradient(
            functools.partial(_u_rep, qk=qk, eta=eta, rho0=rho0), q, 1e-6 * rho
        )
        scale = float(np.hypot(*expected))
        by_fd = bool(np.allclose(got, numeric, rtol=1e-4, atol=1e-6 * max(scale, 1e-3)))
        if _close(got, expected) and by_fd:
            continue
        hint = ""
        if rho >= rho0:
            hint = " Beyond rho0 the point does not repel: the force is 0 there."
        elif _close(got, 0.5 * expected):
            hint = (
                " Yours is exactly half: that is the stray factor 1/2 in the notes' force "
                "formula. The 2 from differentiating the square cancels the 1/2 of the "
                "potential, so F = eta * (1/rho - 1/rho0) * (1/rho^2) * (q - qk) / rho."
            )
        elif _close(got, -expected):
            hint = " Yours points towards the obstacle point; it must push away, along q - qk."
        elif _close(got, expected * rho):
            hint = " grad rho = (q - qk) / rho is a unit vector: divide q - qk by rho."
        raise _Fail(
            f"{where} your repulsive_force returned {_vec(got)}; minus the gradient of the "
            f"potential is {_vec(expected)}." + hint
        )
    return (
        f"your repulsive_force equals minus the gradient of the potential (formula and finite "
        f"differences) at all {len(cases)} test points."
    )


# ---------------------------------------------------------------------------------------
# 04 gradient descent
# ---------------------------------------------------------------------------------------


def _step_cases() -> list[tuple[NDArray, NDArray, float]]:
    cases = [(np.array([1.0, 1.0]), np.array([3.0, 4.0]), 0.1)]
    rng = np.random.default_rng(401)
    for _ in range(20):
        q = rng.uniform(0, TWO_PI, size=2).round(4)
        force = rng.normal(size=2) * 10 ** rng.uniform(-3, 3)
        cases.append((q, force, round(float(rng.uniform(0.005, 0.2)), 4)))
    return cases


@_check("descent_step")
def check_descent_step(descent_step: Callable[..., Any]) -> str:
    """Check ``descent_step(q, force, step) -> new q``: ``q + step * F / |F|``.

    A step of length exactly ``step`` along the force, whatever its size (``F != 0``).

    Parameters
    ----------
    descent_step : callable
        The student's function; ``q``, ``force`` are arrays of shape (2,).

    Returns
    -------
    CheckResult

    Examples
    --------
    >>> def descent_step(q, force, step):
    ...     return q + step * force  # not normalised
    >>> r = check_descent_step(descent_step)
    >>> r.state, "length" in r.message
    ('failed', True)
    """
    _need_function(descent_step, "descent_step")
    cases = _step_cases()
    for q, force, step in cases:
        where = f"for q = {_vec(q)}, force = {_vec(force)}, step = {step:g}"
        value = _call(descent_step, "descent_step", where, q.copy(), force.copy(), step)
        got = _as_point(value, "descent_step", where, "the new configuration, shape (2,)")
        norm = float(np.hypot(*force))
        expected = q + step * force / norm
        if _close(got, expected):
            continue
        moved = float(np.hypot(*(got - q)))
        hint = ""
        if _close(got, q + step * force):
            hint = (
                f" Divide the force by its length |F| = {_num(norm)} first: only its "
                "direction counts."
            )
        elif _close(got, q - step * force / norm):
            hint = " You stepped against the force; go along it."
        elif _close(got, step * force / norm):
            hint = " You returned the step itself; return q plus the step."
        raise _Fail(
            f"{where} your descent_step moved by {_vec(got - q)} (length {_num(moved)}); "
            f"expected a step of length {step:g} along the force, to {_vec(expected)}." + hint
        )
    return f"your descent_step is a unit step along the force times step in all {len(cases)} cases."


#: The stop rule of the descent exercises (notebook 04): "local_minimum" when the net
#: displacement over the last WINDOW steps is below MIN_PROGRESS * WINDOW * step. The
#: checks compare with ``gradient_descent(..., window=WINDOW, min_progress=MIN_PROGRESS)``,
#: whatever the library's defaults.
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


def _local_minimum_cases() -> list[tuple[str, NDArray, float, int, float]]:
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
    return [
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


def _is_local_minimum(
    path: NDArray, step: float, window: int, min_progress: float
) -> tuple[bool, float | None]:
    if len(path) - 1 < window:
        return False, None
    net = float(np.hypot(*(path[-1] - path[-1 - window])))
    return net < min_progress * window * step, net


@_check("is_local_minimum")
def check_is_local_minimum(is_local_minimum: Callable[..., Any]) -> str:
    """Check ``is_local_minimum(path, step, window, min_progress) -> bool``, a stop rule.

    True when the path has at least ``window`` steps and its net displacement over the last
    ``window`` steps, ``|path[-1] - path[-1 - window]|``, is less than
    ``min_progress * window * step`` (the rule of :func:`gradient_descent`). Judged on
    synthetic paths (arrays of shape (M, 2)); the check passes all four arguments.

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
    _need_function(is_local_minimum, "is_local_minimum")
    cases = _local_minimum_cases()
    for text, path, step, window, progress in cases:
        where = (
            f"for a path {text} ({len(path)} points) with step = {step:g}, window = {window}, "
            f"min_progress = {progress:g}"
        )
        value = _call(
            is_local_minimum, "is_local_minimum", where, path.copy(), step, window, progress
        )
        got = _as_bool(value, "is_local_minimum", where)
        expected, net = _is_local_minimum(path, step, window, progress)
        if got == expected:
            continue
        threshold = progress * window * step
        if net is None:
            why = f"it has fewer than window = {window} steps, too few to judge."
        else:
            why = (
                f"its net displacement over the last {window} steps, |path[-1] - "
                f"path[-1 - window]|, is {_num(net)}, {'below' if expected else 'not below'} "
                f"min_progress * window * step = {_num(threshold)}."
            )
        hint = ""
        if net is not None:
            from_start = float(np.hypot(*(path[-1] - path[0]))) < threshold
            tail = np.diff(path[-1 - window :], axis=0)
            travelled = float(np.hypot(tail[:, 0], tail[:, 1]).sum()) < threshold
            if got == from_start != expected and len(path) - 1 > window:
                hint = (
                    " Compare with the point window steps back, path[-1 - window], not with "
                    "the start."
                )
            elif got == travelled:
                hint = " Measure the net displacement, not the distance travelled along the path."
        raise _Fail(
            f"{where} your is_local_minimum returned {got}; expected {expected}: {why}" + hint
        )
    return f"your is_local_minimum gives the right verdict on all {len(cases)} test paths."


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
    ]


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


@_check("descend")
def check_descend(descend: Callable[..., Any]) -> str:
    """Check ``descend(field, start, step, max_iters) -> (status, path)``.

    The whole descent loop with the stop rules of :func:`gradient_descent` (checked before
    the first step: ``"reached"`` within ``step`` of the goal; after every step, in order:
    ``"collision"`` (``not field.cspace.is_free(q)``), ``"reached"``, ``"local_minimum"``
    (``is_local_minimum(path, step, WINDOW, MIN_PROGRESS)``, i.e. 10 steps and 0.3); after
    ``max_iters`` steps ``"max_iterations"``; also ``"local_minimum"``, without stepping,
    where the force is exactly zero). Compared with
    ``gradient_descent(..., window=WINDOW, min_progress=MIN_PROGRESS)`` on small synthetic
    fields: the status must match and the path (start first, one point per step) agree
    within 1e-6.

    Parameters
    ----------
    descend : callable
        The student's function.

    Returns
    -------
    CheckResult

    Examples
    --------
    >>> def descend(field, start, step, max_iters):
    ...     r = gradient_descent(field, start, step, max_iters, window=10, min_progress=0.3)
    ...     return r.status, r.path
    >>> check_descend(descend).passed
    True
    """
    _need_function(descend, "descend")
    cases = _descend_fields()
    for text, field, start, step, max_iters in cases:
        where = f"on {text} from start {_vec(start)} with step = {step:g}, max_iters = {max_iters}"
        value = _call(descend, "descend", where, field, np.array(start), step, max_iters)
        if not (isinstance(value, (tuple, list)) and len(value) == 2):
            raise _Fail(
                f"your descend returned {_show(value)} {where}; expected a pair (status, path)."
                + _returned_none(value)
            )
        status, path = value
        ref = gradient_descent(
            field, start, step, max_iters, window=WINDOW, min_progress=MIN_PROGRESS
        )
        if not isinstance(status, str):
            raise _Fail(
                f"the status your descend returned {where} is {_show(status)}; expected a "
                f"string such as {ref.status!r}."
            )
        try:
            path_arr = np.asarray(path, dtype=float)
        except (TypeError, ValueError):
            path_arr = np.zeros((0,))
        if path_arr.ndim != 2 or path_arr.shape[1:] != (2,) or len(path_arr) == 0:
            raise _Fail(
                f"the path your descend returned {where} is {_show(path)}; expected an "
                "array of shape (M, 2), start first."
            )
        lengths = np.hypot(*np.diff(path_arr, axis=0).T)
        off = np.flatnonzero(np.abs(lengths - step) > 1e-9 * max(step, 1.0))
        if off.size:
            k = int(off[0]) + 1
            raise _Fail(
                f"{where} step {k} of your path has length {_num(float(lengths[k - 1]))}; "
                f"every step must have length step = {step:g} (a unit step along the force, "
                "times step)."
            )
        if status != ref.status:
            raise _Fail(
                f"{where} your descend stopped with {status!r} after {len(path_arr) - 1} "
                f"steps; expected {ref.status!r} after {ref.iterations} steps."
                + _DESCEND_HINTS.get(ref.status, "")
            )
        if path_arr.shape != ref.path.shape:
            raise _Fail(
                f"{where} your path has {len(path_arr)} points; expected {len(ref.path)}: the "
                f"start and one point per step ({ref.iterations} steps, ending {ref.status!r})."
            )
        bad = np.flatnonzero(np.hypot(*(path_arr - ref.path).T) > 1e-6)
        if bad.size:
            k = int(bad[0])
            raise _Fail(
                f"{where} point {k} of your path is {_vec(path_arr[k])}; expected "
                f"{_vec(ref.path[k])}"
                + (" (the start)." if k == 0 else ", one step of length step along the force.")
            )
    return f"your descend matches gradient_descent (status and path) in all {len(cases)} runs."


# ---------------------------------------------------------------------------------------
# 05 local minima
# ---------------------------------------------------------------------------------------

_MOORE = [(di, dj) for di in (-1, 0, 1) for dj in (-1, 0, 1) if (di, dj) != (0, 0)]


def _grid_minima(pot: NDArray) -> list[tuple[int, int]]:
    from scipy import ndimage

    low = ndimage.minimum_filter(pot, size=3, mode="constant", cval=np.inf)
    return [(int(i), int(j)) for i, j in np.argwhere(np.isfinite(pot) & (pot <= low))]


def _minima_grids() -> list[tuple[str, NDArray]]:
    n = 24
    x, y = np.meshgrid(np.arange(n), np.arange(n), indexing="ij")
    rng = np.random.default_rng(501)
    bumps = np.zeros((n, n))
    for cx, cy, w, h in zip(
        *rng.uniform(0, n, size=(2, 7)), rng.uniform(2, 5, 7), rng.uniform(-1, 1, 7)
    ):
        bumps += h * np.exp(-((x - cx) ** 2 + (y - cy) ** 2) / (2 * w * w))
    bumps += 0.002 * ((x - 3.3) ** 2 + (y - 17.1) ** 2)
    field = _descend_fields()[0][1]
    pot = field.grid()[0]
    i, j = np.meshgrid(np.arange(6), np.arange(6), indexing="ij")
    crafted = 9.0 + 0.01 * (i + j)
    crafted[1, 1], crafted[2, 2] = 2.0, 3.0  # [2, 2] is lower than its 4 neighbours only
    crafted[1, 2] = crafted[2, 1] = 5.0
    crafted[3:, 3:] = np.inf  # an occupied block
    return [
        ("a 6 x 6 test potential with a block of occupied (inf) cells", crafted),
        ("a smooth 24 x 24 test potential", bumps),
        ("the 36 x 36 field of a wall at alpha = 200° (occupied cells are inf)", pot),
    ]


def _lowest_neighbour(pot: NDArray, i: int, j: int) -> tuple[tuple[int, int], float]:
    best, where = np.inf, (i, j)
    for di, dj in _MOORE:
        a, b = i + di, j + dj
        if 0 <= a < pot.shape[0] and 0 <= b < pot.shape[1] and pot[a, b] < best:
            best, where = float(pot[a, b]), (a, b)
    return where, best


@_check("grid_local_minima")
def check_grid_local_minima(grid_local_minima: Callable[..., Any]) -> str:
    """Check ``grid_local_minima(potential) -> list of (i, j)``.

    The cells of a sampled potential (shape ``(N, M)``, ``inf`` in occupied cells) whose value
    is finite and no lower than any of their Moore neighbours inside the grid (the grid does
    not wrap). Any order; compared as a set.

    Parameters
    ----------
    grid_local_minima : callable
        The student's function.

    Returns
    -------
    CheckResult

    Examples
    --------
    >>> from scipy import ndimage
    >>> def grid_local_minima(potential):
    ...     low = ndimage.minimum_filter(potential, size=3, mode="constant", cval=np.inf)
    ...     return [tuple(c) for c in np.argwhere(np.isfinite(potential) & (potential <= low))]
    >>> check_grid_local_minima(grid_local_minima).passed
    True
    """
    _need_function(grid_local_minima, "grid_local_minima")
    grids = _minima_grids()
    for text, pot in grids:
        where = f"for {text}"
        value = _call(grid_local_minima, "grid_local_minima", where, pot.copy())
        try:
            got = {(int(i), int(j)) for i, j in value}
        except Exception:
            raise _Fail(
                f"your grid_local_minima returned {_show(value)} {where}; expected a list of "
                "cells (i, j)." + _returned_none(value)
            ) from None
        expected = set(_grid_minima(pot))
        extra = sorted(got - expected)
        missing = sorted(expected - got)
        if not extra and not missing:
            continue
        if extra:
            i, j = extra[0]
            if not (0 <= i < pot.shape[0] and 0 <= j < pot.shape[1]):
                why = "it is not a cell of the grid"
            elif not np.isfinite(pot[i, j]):
                why = "it is occupied (potential inf), so it is no minimum"
            else:
                (a, b), low = _lowest_neighbour(pot, i, j)
                kind = "diagonal " if a != i and b != j else ""
                why = (
                    f"its {kind}neighbour [{a}, {b}] is lower "
                    f"({_num(low)} < {_num(float(pot[i, j]))})"
                    + (": all 8 Moore neighbours count" if kind else "")
                )
            lead = f"cell [{i}, {j}] is in your list, but {why}"
        else:
            i, j = missing[0]
            (a, b), low = _lowest_neighbour(pot, i, j)
            edge = i in (0, pot.shape[0] - 1) or j in (0, pot.shape[1] - 1)
            lead = (
                f"cell [{i}, {j}] (value {_num(float(pot[i, j]))}) is a local minimum, no "
                f"neighbour is lower (the lowest is {_num(low)}), but it is not in your list"
                + ("; the grid does not wrap, so an edge cell has fewer neighbours" if edge else "")
            )
        raise _Fail(f"{where}, {lead} ({len(got)} cells listed, {len(expected)} expected).")
    return f"your grid_local_minima finds exactly the local minima of all {len(grids)} test grids."


def _scenarios() -> Any:
    from . import scenarios

    return scenarios


@_check("find_trap")
def check_find_trap(find_trap: Callable[[], Any]) -> str:
    """Check ``find_trap() -> Scenario``: a set-up in the course workspace that traps descent.

    The scenario must keep the course workspace (``scenarios.DEFAULT.workspace``), differ
    from ``scenarios.LOCAL_MINIMUM``, have a free start and goal, and gradient descent from
    its start must end ``"local_minimum"`` while the wave-front still finds a path.

    Parameters
    ----------
    find_trap : callable
        The student's function, called with no arguments.

    Returns
    -------
    CheckResult

    Examples
    --------
    >>> def find_trap():
    ...     raise NotImplementedError()
    >>> check_find_trap(find_trap).state
    'todo'
    """
    _need_function(find_trap, "find_trap")
    sc = _call(find_trap, "find_trap", "when called")
    sc_mod = _scenarios()
    if not isinstance(sc, sc_mod.Scenario):
        raise _Fail(
            f"your find_trap returned {_show(sc)}; expected a Scenario, e.g. "
            "scenarios.DEFAULT.with_(start=..., goal=...)." + _returned_none(sc)
        )
    if sc.workspace != sc_mod.DEFAULT.workspace:
        raise _Fail(
            "your scenario changes the workspace; keep the course's (scenarios.DEFAULT."
            "workspace) and change the arm, the start, the goal or the gains."
        )
    if sc == sc_mod.LOCAL_MINIMUM:
        raise _Fail("that is scenarios.LOCAL_MINIMUM itself; find a trap of your own.")
    if sc.resolution_deg < 0.5:
        raise _Fail(
            f"your scenario's resolution_deg = {sc.resolution_deg:g} makes a very large grid; "
            "use 0.5 or coarser so the check runs quickly."
        )
    try:
        start, goal = sc.start_q(), sc.goal_q()
    except ValueError as exc:
        raise _Fail(
            f"your scenario's start or goal cannot be reached by its arm: {_clean(str(exc))}."
        ) from None
    cs = sc.cspace()
    for name, q, p in (("start", start, sc.start), ("goal", goal, sc.goal)):
        if not cs.is_free(q):
            raise _Fail(
                f"your scenario's {name} {_vec(p)} puts the arm in collision at {_config(q)}; "
                "pick a free configuration."
            )
    result = sc.descend(cs)
    if result.status != "local_minimum":
        raise _Fail(
            f"gradient descent from your start {_vec(sc.start)} to your goal {_vec(sc.goal)} "
            f"ends {result.status!r} after {result.iterations} steps; a trap ends "
            "'local_minimum'."
        )
    wave = wavefront_path(cs, start, goal)
    if not wave.reached:
        raise _Fail(
            "descent gets stuck, but no path joins your start and goal at all (the wave-front "
            "finds none); a trap is a set-up where a path exists and descent still misses it."
        )
    return (
        f"gradient descent stops in a local minimum at {_config(result.path[-1])} after "
        f"{result.iterations} steps, although the wave-front finds a path of "
        f"{wave.iterations} steps."
    )


# ---------------------------------------------------------------------------------------
# 06 wave-front
# ---------------------------------------------------------------------------------------

#: The small grid of the by-hand exercise of notebook 06 (True = obstacle).
HAND_WAVE_OCCUPIED: NDArray[np.bool_] = np.array(
    [
        [0, 0, 0, 0, 0, 0],
        [0, 1, 1, 1, 0, 0],
        [0, 0, 0, 1, 0, 0],
        [1, 1, 0, 1, 0, 0],
        [0, 1, 0, 0, 1, 1],
        [1, 0, 0, 0, 1, 0],
    ],
    dtype=bool,
)
HAND_WAVE_OCCUPIED.flags.writeable = False

#: The goal cell ``(row, column)`` of :data:`HAND_WAVE_OCCUPIED`.
HAND_WAVE_GOAL: tuple[int, int] = (2, 2)


def _wave_labels(
    occupied: NDArray, goal: tuple[int, int], moves: list[tuple[int, int]] = _MOORE
) -> NDArray:
    """Breadth-first wave labels on a small grid (no wrap): a slow, obvious reference."""
    occ = np.asarray(occupied, dtype=bool)
    lab = np.where(occ, 1, 0)
    lab[goal] = 2
    todo = deque([goal])
    while todo:
        i, j = todo.popleft()
        for di, dj in moves:
            a, b = i + di, j + dj
            if 0 <= a < occ.shape[0] and 0 <= b < occ.shape[1] and lab[a, b] == 0:
                lab[a, b] = lab[i, j] + 1
                todo.append((a, b))
    return lab


def _wave_grids() -> list[tuple[str, NDArray, tuple[int, int]]]:
    g1 = np.zeros((7, 7), dtype=bool)
    g1[1, 1:6] = True
    g1[2:6, 5] = True
    g1[3, 1:4] = True
    g1[4, 3] = True
    g1[5, 0:2] = True
    g1[6, 2] = True  # with g1[5, 1]: a diagonal gap only Moore moves pass
    rng = np.random.default_rng(601)
    g2 = rng.random((8, 10)) < 0.3
    g2[0, 0] = False
    g2[5:8, 7:10] = True
    g2[6, 8] = False  # a sealed pocket: stays 0
    return [
        ("the 6 x 6 grid of the by-hand exercise", np.array(HAND_WAVE_OCCUPIED), HAND_WAVE_GOAL),
        ("a 7 x 7 test grid", g1, (0, 0)),
        ("an 8 x 10 test grid", g2, (0, 0)),
    ]


def _as_grid(value: Any, shape: tuple[int, int], fname: str, where: str) -> NDArray:
    try:
        got = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        got = None
    if got is None or got.shape != shape:
        raise _Fail(
            f"your {fname} returned {_show(value)} {where}; expected a grid of {shape[0]} rows "
            f"and {shape[1]} columns." + _returned_none(value)
        )
    if not np.all(np.isfinite(got)) or np.any(got != np.round(got)):
        raise _Fail(
            f"the grid your {fname} returned {where} holds non-integer values; expected "
            "whole numbers."
        )
    return got.astype(int)


def _first_wrong_wave_cell(
    got: NDArray, expected: NDArray, occupied: NDArray, goal: tuple[int, int]
) -> str | None:
    wrong = np.argwhere(got != expected)
    if len(wrong) == 0:
        return None

    # the most telling cell first: the goal, then obstacles, then reached cells nearest the goal
    def rank(cell: NDArray) -> tuple[int, int]:
        v = int(expected[tuple(cell)])
        return (0 if v == 2 else 1 if v == 1 else 3 if v == 0 else 2, v)

    i, j = (int(k) for k in min(wrong, key=rank))
    v, w = int(expected[i, j]), int(got[i, j])
    cell = f"cell [{i}, {j}] (row {i}, column {j}) is {w}; expected {v}"
    if v == 2:
        return f"{cell}: the goal cell is labelled 2."
    if v == 1:
        return f"{cell}: it is an obstacle, and obstacles are labelled 1."
    if v == 0:
        return f"{cell}: the wave never reaches it (it is walled in), so it stays 0."
    best = None
    for di, dj in _MOORE:
        a, b = i + di, j + dj
        if 0 <= a < expected.shape[0] and 0 <= b < expected.shape[1] and expected[a, b] == v - 1:
            best = (a, b)
            if a != i and b != j:
                break
    a, b = best if best else (i, j)
    four = _wave_labels(occupied, goal, [(-1, 0), (1, 0), (0, -1), (0, 1)])
    if np.array_equal(got, four):
        return (
            f"{cell}, one more than its diagonal neighbour [{a}, {b}]: diagonal moves count too "
            "(Moore neighbourhood, 8 cells around each cell)."
        )
    return f"{cell}, one more than its lowest labelled Moore neighbour [{a}, {b}] = {v - 1}."


def _hand_wave_text() -> str:
    return "for the grid checks.HAND_WAVE_OCCUPIED with the goal at checks.HAND_WAVE_GOAL"


@_check("hand_wave")
def check_hand_wave(hand_wave: Callable[[], Any]) -> str:
    """Check ``hand_wave() -> grid``: the wave-front labels of :data:`HAND_WAVE_OCCUPIED`.

    Written by hand as a nested list (rows of whole numbers): obstacles 1, the goal
    :data:`HAND_WAVE_GOAL` 2, every other reachable cell one more than its lowest Moore
    neighbour, unreachable free cells 0. The grid does not wrap.

    Parameters
    ----------
    hand_wave : callable
        The student's function, called with no arguments.

    Returns
    -------
    CheckResult

    Examples
    --------
    >>> def hand_wave():
    ...     return [[0] * 6 for _ in range(6)]
    >>> r = check_hand_wave(hand_wave)
    >>> r.state, "labelled 2" in r.message
    ('failed', True)
    """
    _need_function(hand_wave, "hand_wave")
    occ = np.array(HAND_WAVE_OCCUPIED)
    expected = _wave_labels(occ, HAND_WAVE_GOAL)
    where = _hand_wave_text()
    value = _call(hand_wave, "hand_wave", where)
    got = _as_grid(value, occ.shape, "hand_wave", where)
    wrong = _first_wrong_wave_cell(got, expected, occ, HAND_WAVE_GOAL)
    if wrong:
        n = int(np.count_nonzero(got != expected))
        raise _Fail(f"in your grid {wrong[:-1]} ({n} of {occ.size} cells differ).")
    return "your hand-made wave-front grid is right in every cell."


@_check("label_wavefront")
def check_label_wavefront(label_wavefront: Callable[..., Any]) -> str:
    """Check ``label_wavefront(occupied, goal_cell) -> int grid``, the wave-front labels.

    ``occupied`` is a bool array (rows, columns), ``goal_cell`` a pair ``(row, column)``.
    The labels must equal the breadth-first labels of the notes: obstacles 1, goal 2, every
    reached cell 2 + its number of Moore (8-neighbour) steps to the goal, unreached free
    cells 0; no wrap. The input must not be changed.

    Parameters
    ----------
    label_wavefront : callable
        The student's function.

    Returns
    -------
    CheckResult

    Examples
    --------
    >>> from course_lib.wavefront import wavefront
    >>> def label_wavefront(occupied, goal_cell):
    ...     cs = CSpace.from_occupancy(occupied)  # square grids only
    ...     return wavefront(cs, cs.q_of(*goal_cell))
    >>> r = check_label_wavefront(label_wavefront)
    >>> r.state, "8 x 10" in r.message
    ('failed', True)
    """
    _need_function(label_wavefront, "label_wavefront")
    grids = _wave_grids()
    for text, occ, goal in grids:
        where = f"for {text} with the goal at {goal}"
        given = occ.copy()
        value = _call(label_wavefront, "label_wavefront", where, given, goal)
        got = _as_grid(value, occ.shape, "label_wavefront", where)
        if not np.array_equal(given, occ):
            raise _Fail(
                f"your label_wavefront changed the occupied grid it was given {where}; build a "
                "new grid for the labels instead."
            )
        expected = _wave_labels(occ, goal)
        wrong = _first_wrong_wave_cell(got, expected, occ, goal)
        if wrong:
            n = int(np.count_nonzero(got != expected))
            raise _Fail(f"{where}, {wrong[:-1]} ({n} of {occ.size} cells differ).")
    return f"your label_wavefront labels all {len(grids)} test grids exactly as the notes do."


def _descend_wave_cases() -> list[tuple[str, NDArray, tuple[int, int], tuple[int, int]]]:
    grids = _wave_grids()
    out = []
    for (text, occ, goal), starts in zip(
        grids,
        (
            [(0, 5), (4, 0), (5, 3), (4, 5)],
            [(2, 0), (6, 0), (6, 6), (4, 4), (0, 0), (1, 1)],
            [(7, 0), (6, 8), (3, 4), (2, 9)],
        ),
    ):
        lab = _wave_labels(occ, goal)
        for start in starts:
            out.append((text, lab, goal, start))
    return out


@_check("descend_wave")
def check_descend_wave(descend_wave: Callable[..., Any]) -> str:
    """Check ``descend_wave(grid, start_cell) -> list of cells``, a path down the wave.

    ``grid`` is a labelled wave-front grid (int array); the path must start at
    ``start_cell``, move one Moore step at a time to a neighbour exactly one lower, and end
    on the goal (value 2). A start on an obstacle (1) or never reached (0) has no path:
    return ``[]``.

    Parameters
    ----------
    descend_wave : callable
        The student's function.

    Returns
    -------
    CheckResult

    Examples
    --------
    >>> def descend_wave(grid, start_cell):
    ...     return [start_cell]
    >>> check_descend_wave(descend_wave).state
    'failed'
    """
    _need_function(descend_wave, "descend_wave")
    cases = _descend_wave_cases()
    for text, lab, goal, start in cases:
        v0 = int(lab[start])
        where = f"for {text} (goal {goal}) from the start cell {start}, labelled {v0}"
        value = _call(descend_wave, "descend_wave", where, lab.copy(), start)
        try:
            cells = [(int(i), int(j)) for i, j in value]
        except Exception:
            raise _Fail(
                f"your descend_wave returned {_show(value)} {where}; expected a list of cells "
                "(row, column)." + _returned_none(value)
            ) from None
        if v0 < 2:
            if cells:
                why = "an obstacle" if v0 == 1 else "never reached by the wave"
                raise _Fail(
                    f"{where}, your descend_wave returned {_show(value)}; the start is "
                    f"{why}, so there is no path: expected []."
                )
            continue
        if not cells or cells[0] != tuple(start):
            raise _Fail(
                f"{where}, your path starts at {cells[0] if cells else 'nothing (empty list)'}; "
                "it must start at the start cell."
            )
        for k in range(len(cells) - 1):
            (i, j), (a, b) = cells[k], cells[k + 1]
            inside = 0 <= a < lab.shape[0] and 0 <= b < lab.shape[1]
            if not inside or max(abs(a - i), abs(b - j)) != 1 or lab[a, b] != lab[i, j] - 1:
                got = f"{int(lab[a, b])}" if inside else "off the grid"
                raise _Fail(
                    f"{where}, step {k + 1} of your path goes from [{i}, {j}] ({int(lab[i, j])}) "
                    f"to [{a}, {b}] ({got}); each step must go to a Moore neighbour exactly "
                    "one lower."
                )
        last = cells[-1]
        if lab[last] != 2:
            raise _Fail(
                f"{where}, your path stops at {last}, labelled {int(lab[last])}; it must go on "
                "down to the goal (2)."
                + (" Diagonal steps are allowed (Moore neighbours)." if lab[last] > 2 else "")
            )
    return f"your descend_wave walks down the wave correctly from all {len(cases)} test starts."


# ---------------------------------------------------------------------------------------
# 07 comparing planners
# ---------------------------------------------------------------------------------------


def _joint_length(path: NDArray) -> float:
    d = np.diff(np.asarray(path, dtype=float), axis=0)
    d = (d + np.pi) % TWO_PI - np.pi
    return float(np.hypot(d[:, 0], d[:, 1]).sum())


def _joint_paths() -> list[tuple[str, NDArray]]:
    rng = np.random.default_rng(701)
    walk = np.cumsum(rng.normal(scale=0.05, size=(60, 2)), axis=0) + [6.1, 0.2]
    return [
        ("[(0, 0), (0.3, 0.4)]", np.array([[0.0, 0.0], [0.3, 0.4]])),
        ("of 10 steps of 0.1 along alpha", _line((1.0, 2.0), (1, 0), 10, 0.1)),
        ("of a single point", np.array([[1.0, 2.0]])),
        ("crossing alpha = 0 (from 6.2 to 0.05 rad)", np.array([[6.2, 1.0], [0.05, 1.0]])),
        (
            "crossing beta = 0 twice",
            np.array([[1.0, 0.1], [1.05, 6.25], [1.1, 6.2], [1.12, 0.02]]),
        ),
        ("of a 60-step random walk, angles taken modulo 2*pi", np.mod(walk, TWO_PI)),
    ]


@_check("path_length_joint")
def check_path_length_joint(path_length_joint: Callable[..., Any]) -> str:
    """Check ``path_length_joint(path) -> float``, a path's length in joint space.

    The sum of the Euclidean lengths of its steps in ``(alpha, beta)`` radians, each step
    taken the short way round: angles are periodic, so each difference is wrapped into
    ``[-pi, pi)`` first (a wave-front path with ``wrap=True`` jumps from near ``2*pi`` to
    near 0). ``path`` is an array of shape (M, 2); one point has length 0.

    Parameters
    ----------
    path_length_joint : callable
        The student's function.

    Returns
    -------
    CheckResult

    Examples
    --------
    >>> def path_length_joint(path):
    ...     return float(np.linalg.norm(np.diff(path, axis=0), axis=1).sum())  # no wrap
    >>> r = check_path_length_joint(path_length_joint)
    >>> r.state, "[-pi, pi)" in r.message
    ('failed', True)
    """
    _need_function(path_length_joint, "path_length_joint")
    cases = _joint_paths()
    for text, path in cases:
        where = f"for the path {text}"
        value = _call(path_length_joint, "path_length_joint", where, path.copy())
        got = _as_number(value, "path_length_joint", where, "a length (a number)")
        expected = _joint_length(path)
        if _close(got, expected):
            continue
        d = np.diff(path, axis=0)
        hint = ""
        if _close(got, float(np.hypot(d[:, 0], d[:, 1]).sum())):
            hint = (
                " You counted a jump across 0/360° as a long step: wrap each difference into "
                "[-pi, pi) first, e.g. (d + pi) % (2 * pi) - pi."
            )
        elif _close(got, float(np.abs((d + np.pi) % TWO_PI - np.pi).sum())):
            hint = " Use each step's Euclidean length, sqrt(dalpha^2 + dbeta^2)."
        elif _close(got, math.degrees(expected)):
            hint = " Stay in radians."
        raise _Fail(
            f"{where} your path_length_joint returned {_num(got)}; expected {_num(expected)} rad."
            + hint
        )
    return f"your path_length_joint is right for all {len(cases)} test paths, across 0/360° too."


def _tip_length(arm: Arm, path: NDArray) -> float:
    path = np.asarray(path, dtype=float)
    tips = arm.forward(path[:, 0], path[:, 1])[1]
    d = np.diff(tips, axis=0)
    return float(np.hypot(d[:, 0], d[:, 1]).sum())


@_check("path_length_workspace")
def check_path_length_workspace(path_length_workspace: Callable[..., Any]) -> str:
    """Check ``path_length_workspace(arm, path) -> float``, the length the tip travels.

    The sum of the distances between the tip positions (by :meth:`Arm.forward`) of
    consecutive configurations of ``path`` (shape (M, 2), radians), in workspace units.

    Parameters
    ----------
    path_length_workspace : callable
        The student's function.

    Returns
    -------
    CheckResult

    Examples
    --------
    >>> def path_length_workspace(arm, path):
    ...     tips = arm.forward(path[:, 0], path[:, 1])[1]
    ...     return float(np.linalg.norm(np.diff(tips, axis=0), axis=1).sum())
    >>> check_path_length_workspace(path_length_workspace).passed
    True
    """
    _need_function(path_length_workspace, "path_length_workspace")
    arm = Arm(35, 35, base=(50, 10))
    cases = [(text, arm, path) for text, path in _joint_paths()]
    cases.insert(
        1,
        (
            "turning alpha by 90° in 9 steps with beta = 0",
            arm,
            _line((0.0, 0.0), (1, 0), 9, np.pi / 18),
        ),
    )
    for text, arm_, path in cases:
        where = f"for {_arm(arm_)} and the path {text}"
        value = _call(path_length_workspace, "path_length_workspace", where, arm_, path.copy())
        got = _as_number(value, "path_length_workspace", where, "a length (a number)")
        expected = _tip_length(arm_, path)
        if _close(got, expected, 100):
            continue
        hint = ""
        elbows = arm_.forward(path[:, 0], path[:, 1])[0]
        if _close(got, float(np.hypot(*np.diff(elbows, axis=0).T).sum()), 100):
            hint = " That is the elbow's path; measure the tip's."
        elif _close(got, _joint_length(path), 100) or _close(
            got, float(np.hypot(*np.diff(path, axis=0).T).sum()), 100
        ):
            hint = " That is the joint-space length; measure the tip's path in the workspace."
        elif _close(got, _tip_length(arm_, path * [1, -1]), 100):
            hint = " Link 2 points along alpha - beta, not alpha + beta."
        raise _Fail(
            f"{where} your path_length_workspace returned {_num(got)}; the tip travels "
            f"{_num(expected)} units." + hint
        )
    return f"your path_length_workspace is right for all {len(cases)} test paths."


def _planner_verdict(sc: Any) -> tuple[str, str]:
    """The better planner for a scenario and a sentence saying why."""
    cs = sc.cspace()
    start, goal = sc.start_q(), sc.goal_q()
    descent = sc.descend(cs)
    wave = wavefront_path(cs, start, goal)
    lengths = {}
    if descent.reached:
        lengths["descent"] = _tip_length(sc.arm, descent.path)
    if wave.reached:
        lengths["wavefront"] = _tip_length(sc.arm, wave.path)
    said = [f"gradient descent ends {descent.status!r}"]
    if "descent" in lengths:
        said[0] += f" with a tip path of {_num(lengths['descent'])} units"
    said.append(f"the wave-front ends {wave.status!r}")
    if "wavefront" in lengths:
        said[1] += f" with a tip path of {_num(lengths['wavefront'])} units"
    why = ", ".join(said)
    if not lengths:
        return "neither", why
    return min(lengths, key=lengths.__getitem__), why


@_check("better_planner")
def check_better_planner(better_planner: Callable[[Any], Any]) -> str:
    """Check ``better_planner(scenario) -> "descent" | "wavefront" | "neither"``.

    Run ``scenario.descend(cs)`` (gradient descent with the library's defaults) and
    ``wavefront_path(cs, scenario.start_q(), scenario.goal_q())`` (no wrap, corner cutting
    allowed) on ``cs = scenario.cspace()``; of those that reach the goal, the better is the
    one whose tip travels less (the length of :func:`check_path_length_workspace`);
    ``"neither"`` if none does.
    Judged on ``scenarios.PATH_1`` and ``scenarios.LOCAL_MINIMUM``.

    Parameters
    ----------
    better_planner : callable
        The student's function.

    Returns
    -------
    CheckResult

    Examples
    --------
    >>> def better_planner(scenario):
    ...     raise NotImplementedError()
    >>> check_better_planner(better_planner).state
    'todo'
    """
    _need_function(better_planner, "better_planner")
    sc_mod = _scenarios()
    names = ("PATH_1", "LOCAL_MINIMUM")
    for name in names:
        sc = getattr(sc_mod, name)
        where = f"for scenarios.{name}"
        value = _call(better_planner, "better_planner", where, sc)
        expected, why = _planner_verdict(sc)
        if value == expected:
            continue
        if value not in ("descent", "wavefront", "neither"):
            raise _Fail(
                f"your better_planner returned {_show(value)} {where}; expected one of "
                "'descent', 'wavefront', 'neither'." + _returned_none(value)
            )
        raise _Fail(
            f"{where} your better_planner returned {value!r}; expected {expected!r}: {why}."
        )
    return f"your better_planner picks the right planner for {' and '.join(names)}."
