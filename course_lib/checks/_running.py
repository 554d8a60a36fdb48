"""Running the student's code and a check's body in this process (the private half of
:mod:`course_lib.checks.harness`): one guarded call of the student's function and the verdict
of what went wrong in it, and a check's body run to its :class:`CheckResult` (in a notebook,
or in the grading worker's child, :mod:`course_lib.checks._worker`).
"""

from __future__ import annotations

import functools
import sys
import time
from collections.abc import Callable, Mapping
from typing import Any

from . import _worker
from ._result import CheckResult, Fail, Todo
from ._sandbox import (
    _Capture,
    _Forbidden,
    _Interrupted,
    _local,
    _OutOfTime,
    _State,
    _state,
    _student_value,
    _Swap,
    _Watchdog,
)
from ._wording import clean, returned_none, show


def _globals(fn: Any) -> dict | None:
    """The student's namespace ``fn`` reads its globals from (through partials), or None."""
    while isinstance(fn, functools.partial):
        fn = fn.func
    g = getattr(fn, "__globals__", None)
    return g if isinstance(g, dict) else None


def _call(
    fn: Callable[..., Any],
    fname: str,
    where: str,
    args: tuple[Any, ...],
    helpers: Mapping,
    budget: float,
) -> Any:
    """One guarded call of the student's ``fn(*args)`` (see :func:`harness.call`); ``budget``
    is the time limit of a call made outside a check (inside one, the check's own counts)."""
    state = _state(budget)
    own_state = getattr(_local, "state", None) is None
    if own_state:
        _local.state = state
    remaining = state.deadline - time.monotonic()
    if remaining <= 0:
        raise Fail(_out_of_time(fname, where, state))
    capture = _Capture()
    swap = _Swap()
    watchdog = _Watchdog(state, remaining)
    error: BaseException | None = None
    value: Any = None
    watch = getattr(_local, "watch", None)  # in the grading worker: namespaces compared
    before: Any = None
    try:
        try:
            capture.start()
            if helpers:
                namespace = getattr(fn, "__globals__", None)
                if isinstance(namespace, dict):
                    for name, helper in helpers.items():
                        swap.set(namespace, name, helper, mapping=True)
            if watch is not None:
                before = watch.snapshot()
            watchdog.arm(sys._getframe())
            try:
                value = fn(*args)
            finally:
                watchdog.disarm()
        except BaseException as exc:  # everything the student's code can do, even a stop
            watchdog.disarm()
            error = exc
        finally:
            if before is not None and watch is not None:
                changed = watch.changed(before, watch.snapshot())
                if changed is not None:
                    error = _Tampered(changed)
            swap.restore()
            output = capture.stop()
    finally:
        if own_state:
            _local.state = None
    if output:
        state_output = getattr(_local, "output", None)
        if state_output is not None and output not in state_output:
            state_output.append(output)
    if isinstance(error, _Tampered):
        raise Fail(
            f"your {fname} changed {error.what} {where}; an answer may not change numpy, the "
            "builtins or course_lib, which the check judges with."
        )
    if error is None and state.forbidden_used is not None:
        error = _Forbidden()  # the call was recorded; the verdict says which
    if error is None:
        if not isinstance(value, (type(None), bool, int, float, str)):
            if not any(value is a for a in args):
                state.returned.append((fname, where, value))
        elif value is None:
            state.returned.append((fname, where, None))
        return value
    return _verdict_of(error, fn, fname, where, state)


class _Tampered(Exception):
    """The student's call changed a namespace the check relies on (grading worker only)."""

    def __init__(self, what: str) -> None:
        super().__init__(what)
        self.what = what


def _verdict_of(error: BaseException, fn: Any, fname: str, where: str, state: _State) -> Any:
    if state.forbidden_used is not None:
        used, state.forbidden_used = state.forbidden_used, None
        raise Fail(
            f"your {fname} calls `{used}` {where}; the exercise asks you to write that part "
            "yourself, not to call the library."
        ) from None
    stopped, state.stopped = state.stopped, None
    if isinstance(error, _OutOfTime) or stopped is _OutOfTime:
        raise Fail(_out_of_time(fname, where, state)) from None
    if isinstance(error, _Interrupted) or stopped is _Interrupted:
        raise Fail(
            f"the check was stopped (Kernel > Interrupt) while your {fname} was running {where}; "
            "if it was stuck, look for a loop that never ends."
        ) from None
    if isinstance(error, NotImplementedError):
        raise Todo(fname) from None
    detail = clean(str(error))
    said = f"your {fname} raised {type(error).__name__}{': ' + detail if detail else ''} {where}"
    if isinstance(error, SystemExit):
        raise Fail(said + "; return a value instead of ending the program.") from None
    if isinstance(error, (KeyboardInterrupt, GeneratorExit)) or not isinstance(error, Exception):
        raise Fail(said + "; return a value instead.") from None
    raise Fail(said + ".") from None


def _out_of_time(fname: str, where: str, state: _State) -> str:
    return (
        f"your {fname} did not finish within {state.budget:g} s (the time all of this "
        f"check's calls may take together) {where}; look for a loop that never ends, or "
        "one that does far more work than needed."
    )


def _judge_here(
    name: str,
    body: Callable[..., str],
    args: Any,
    kwargs: Any,
    budget: float,
    watch: _worker.Watch | None = None,
) -> CheckResult:
    """Run a check's body in this process: its verdict, with what the student's code printed.

    ``watch`` (in the grading worker) compares the namespaces the check relies on around
    every call of the student's code and over the whole check.
    """
    outer = [getattr(_local, key, None) for key in ("state", "output", "watch")]
    state = _State(budget)
    _local.state, _local.output, _local.watch = state, [], watch
    capture = _Capture()  # the check's own code must not write to stderr either
    capture.start()
    try:
        baseline = watch.snapshot() if watch is not None else None
        result = _run(name, body, args, kwargs, state)
        if watch is not None:
            changed = watch.changed(baseline, watch.snapshot())
            if changed is not None and result.state != "failed":
                result = CheckResult(
                    name,
                    "failed",
                    f"While the check ran, {changed} was changed (by your code or by what it "
                    "returned); an answer may not change numpy, the builtins or course_lib, "
                    "which the check judges with.",
                )
    finally:
        capture.stop()
        student_output = "\n".join(_local.output)
        _local.state, _local.output, _local.watch = outer
    if student_output:
        result = CheckResult(result.name, result.state, result.message, student_output)
    return result


def _run(name: str, body: Callable[..., str], args: Any, kwargs: Any, state: _State) -> CheckResult:
    try:
        text = body(*args, **kwargs)
        if not isinstance(text, str):
            raise TypeError(f"the check's body returned {type(text).__name__}, not a sentence")
        return CheckResult(name, "passed", text[:1].upper() + text[1:])
    except Todo:
        return CheckResult(
            name,
            "todo",
            f"`{name}` still raises NotImplementedError (itself or in a function it "
            "calls); replace that line with your code, then run its cell and this "
            "one again.",
        )
    except Fail as exc:
        text = str(exc) or (  # a Fail() without a sentence: still a verdict, never an error
            "the check failed without saying why. This is a bug in course_lib, not "
            "necessarily in your answer; please tell your instructor."
        )
        return CheckResult(name, "failed", text[:1].upper() + text[1:])
    except Exception as exc:
        slip = _student_value(exc, state)
        if slip is not None:  # the check could not use what the student returned
            fname, where, value = slip
            return CheckResult(
                name,
                "failed",
                f"Your {fname} returned {show(value)} {where}, which is not what the exercise "
                f"asks for: the check could not use it ({type(exc).__name__}: "
                f"{clean(str(exc), 100)}). Check what your function should return."
                + returned_none(value),
            )
        return CheckResult(  # a bug in the check: say so, still no traceback
            name,
            "failed",
            f"The check itself failed ({type(exc).__name__}: {clean(str(exc))}). "
            "This is a bug in course_lib, not in your answer; please tell your "
            "instructor.",
        )
