"""The check harness: run a student's function safely and turn what happens into a verdict."""

from __future__ import annotations

import functools
import html
import math
import os
import re
import signal
import threading
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..kinematics import Arm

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


def strict() -> bool:
    return os.environ.get(STRICT_ENV, "").strip().lower() in ("1", "true", "yes", "on")


# ---------------------------------------------------------------------------------------
# Calling the student's code
# ---------------------------------------------------------------------------------------


class Todo(Exception):
    pass


class Fail(Exception):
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


def clean(text: str, limit: int = 160) -> str:
    text = _ADDRESS.sub("", " ".join(str(text).split()))
    return text if len(text) <= limit else text[: limit - 3] + "..."


def call(fn: Callable[..., Any], fname: str, where: str, *args: Any) -> Any:
    """Call the student's ``fn(*args)``; turn every way it can go wrong into a message."""
    try:
        with _time_limit(TIME_LIMIT):
            return fn(*args)
    except NotImplementedError:
        raise Todo(fname) from None
    except _OutOfTime:
        raise Fail(
            f"your {fname} did not finish within {TIME_LIMIT:g} s {where}; look for a loop "
            "that never ends."
        ) from None
    except Exception as exc:  # the student's bug, reported without a traceback
        detail = clean(str(exc))
        raise Fail(
            f"your {fname} raised {type(exc).__name__}{': ' + detail if detail else ''} {where}."
        ) from None


def show(value: Any) -> str:
    """A short, address-free description of what a student's function returned."""
    if value is None:
        return "None"
    if isinstance(value, (bool, np.bool_)):
        return str(bool(value))
    if isinstance(value, (int, float, np.integer, np.floating)):
        return num(float(value))
    if isinstance(value, np.ndarray):
        if value.size <= 4 and value.dtype.kind in "biuf":
            return "array([" + ", ".join(num(float(v)) for v in value.ravel()) + "])"
        return f"an array of shape {value.shape}"
    if isinstance(value, (tuple, list)) and len(value) <= 4:
        try:
            parts = [show(v) for v in value]
        except Exception:  # pragma: no cover - exotic contents
            parts = ["..."]
        o, c = ("(", ")") if isinstance(value, tuple) else ("[", "]")
        return o + ", ".join(parts) + (", " if len(parts) == 1 and o == "(" else "") + c
    if isinstance(value, str):
        return repr(clean(value, 40))
    return f"a {type(value).__name__}"


def num(x: float) -> str:
    if not math.isfinite(x):
        return str(x)
    return f"{round(x, 9) + 0.0:.4g}"


def vec(v: Any) -> str:
    return "(" + ", ".join(num(float(c)) for c in np.ravel(v)) + ")"


def deg(a: float) -> str:
    return f"{round(math.degrees(a), 6) + 0.0:.4g}°"


def config(q: Any) -> str:
    a, b = (float(c) for c in np.ravel(q))
    return f"(alpha, beta) = ({num(a)}, {num(b)}) rad = ({deg(a)}, {deg(b)})"


def arm_text(arm: Arm) -> str:
    return f"Arm({arm.l1:g}, {arm.l2:g}, base=({arm.base[0]:g}, {arm.base[1]:g}))"


def returned_none(value: Any) -> str:
    return " Did you forget `return`?" if value is None else ""


def need_function(answer: Any, fname: str) -> None:
    if not callable(answer):
        raise Fail(
            f"pass your function itself, `check_{fname}({fname})`, not its result; "
            f"got {show(answer)}."
        )


def as_point(value: Any, fname: str, where: str, what: str = "a pair (x, y)") -> NDArray:
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        arr = None
    if arr is None or arr.shape != (2,):
        raise Fail(
            f"your {fname} returned {show(value)} {where}; expected {what}." + returned_none(value)
        )
    if not np.all(np.isfinite(arr)):
        raise Fail(f"your {fname} returned {show(value)} {where}; expected finite numbers.")
    return arr


def as_number(value: Any, fname: str, where: str, what: str = "a number") -> float:
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        arr = None
    if arr is None or arr.size != 1 or isinstance(value, (bool, np.bool_, str)):
        raise Fail(
            f"your {fname} returned {show(value)} {where}; expected {what}." + returned_none(value)
        )
    x = float(arr.reshape(()))
    if not math.isfinite(x):
        raise Fail(f"your {fname} returned {show(value)} {where}; expected a finite number.")
    return x


def as_bool(value: Any, fname: str, where: str) -> bool:
    if isinstance(value, (bool, np.bool_)):
        return bool(value)
    if isinstance(value, np.ndarray) and value.size == 1 and value.dtype == bool:
        return bool(value.reshape(()))
    raise Fail(
        f"your {fname} returned {show(value)} {where}; expected True or False."
        + returned_none(value)
    )


def check(name: str) -> Callable[[Callable[..., str]], Callable[..., CheckResult]]:
    """Make ``body(answer) -> pass message`` (raising Todo / Fail) a check."""

    def decorate(body: Callable[..., str]) -> Callable[..., CheckResult]:
        @functools.wraps(body)
        def check(answer: Any) -> CheckResult:
            try:
                text = body(answer)
                result = CheckResult(name, "passed", text[:1].upper() + text[1:])
            except Todo:
                result = CheckResult(
                    name,
                    "todo",
                    f"`{name}` still raises NotImplementedError (itself or in a function it "
                    "calls); replace that line with your code, then run its cell and this "
                    "one again.",
                )
            except Fail as exc:
                text = str(exc)
                result = CheckResult(name, "failed", text[:1].upper() + text[1:])
            except Exception as exc:  # a bug in the check: say so, still no traceback
                result = CheckResult(
                    name,
                    "failed",
                    f"The check itself failed ({type(exc).__name__}: {clean(str(exc))}). "
                    "This is a bug in course_lib, not in your answer; please tell your "
                    "instructor.",
                )
            if strict() and not result.passed:
                raise CheckFailed(result)
            return result

        return check

    return decorate


def close(got: NDArray | float, expected: NDArray | float, scale: float = 1.0) -> bool:
    return bool(np.allclose(got, expected, rtol=1e-7, atol=1e-9 * max(scale, 1.0)))
