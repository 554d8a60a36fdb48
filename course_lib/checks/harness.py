"""The check harness: run a student's function safely and turn what happens into a verdict.

A *check* grades one exercise: it calls the student's function on chosen inputs and returns
a :class:`CheckResult` (``"passed"``, ``"failed"`` with a hint, or ``"todo"`` while the
function is still the stub). Everything here is public so that an instructor can write a
graded check for a new exercise, or for a variant of one, with the same verdicts, hints,
time budget and strict behaviour as the course's own.

Writing a check
---------------
Decorate a *body* with :func:`check`. The body takes the student's function, calls it only
through :func:`call` (which stops it when the check's time budget is spent, turns its
exceptions, ``sys.exit()`` and a stub's ``NotImplementedError`` into verdicts, and keeps its
prints and warnings out of the cell's error stream), raises :class:`Fail` with one sentence
when an answer is wrong, and returns the sentence shown when everything is right:

>>> import numpy as np
>>> from course_lib.checks.harness import Fail, as_number, call, check, close, need_function, vec
>>> @check("joint_distance")
... def check_joint_distance(joint_distance):
...     '''Check ``joint_distance(q1, q2)``: the Euclidean distance of two configurations.'''
...     need_function(joint_distance, "joint_distance")
...     cases = [(np.array([0.0, 0.0]), np.array([3.0, 4.0]))]
...     for q1, q2 in cases:
...         where = f"for q1 = {vec(q1)}, q2 = {vec(q2)}"
...         got = as_number(call(joint_distance, "joint_distance", where, q1, q2),
...                         "joint_distance", where)
...         expected = float(np.hypot(*(q2 - q1)))
...         if not close(got, expected):
...             hint = " Take the square root." if close(got, expected**2) else ""
...             raise Fail(f"{where} your joint_distance returned {got:g}; "
...                        f"expected {expected:g}." + hint)
...     return f"your joint_distance is right for all {len(cases)} cases."
>>> def joint_distance(q1, q2):
...     raise NotImplementedError()
>>> check_joint_distance(joint_distance).state
'todo'
>>> def joint_distance(q1, q2):
...     return float(((q2 - q1) ** 2).sum())
>>> r = check_joint_distance(joint_distance)
>>> r.state
'failed'
>>> print(r.message)
For q1 = (0, 0), q2 = (3, 4) your joint_distance returned 25; expected 5. Take the square root.
>>> def joint_distance(q1, q2):
...     print("working...")
...     return float(np.linalg.norm(q2 - q1))
>>> r = check_joint_distance(joint_distance)
>>> r.passed, r.message
(True, 'Your joint_distance is right for all 1 cases.')
>>> print(r.output)
Your code printed (shown here, not in the cell's error stream):
working...

The result shows in a notebook as a coloured box (as ``display_data``, so nbgrader never
tries to read it as a score) and as text elsewhere; ``result.passed``, ``.state`` and
``.message`` are for code and tests.

Strict mode: exact marks under a grader
---------------------------------------
Outside a grader a check never raises, so a student version runs top to bottom. Under a
grader every check that does not pass raises :class:`CheckFailed`, so its cell fails and earns
no points. A check is strict when the process *started* with any of

- ``NBGRADER_EXECUTION=autograde`` or ``=validate`` (nbgrader sets it, and
  ``NBGRADER_VALIDATING=1`` for validate, in the kernel's environment), or
- ``COURSE_CHECKS_STRICT=1`` (for other graders: otter-grader, ``pytest --nbval``, a
  JupyterHub service); ``COURSE_CHECKS_STRICT=0`` turns strictness off, even under nbgrader.

The decision is read once, from the environment the process started with (on Linux
``/proc/self/environ``; elsewhere ``os.environ`` when this module is first imported), so a
student's ``os.environ[...] = ...`` cannot switch it. :func:`strict` says which mode is on.

Time budget
-----------
All calls of one check together may take :data:`TIME_LIMIT` seconds (or the check's own
``time_limit``). When the budget is spent the student's code is stopped and cannot carry on:
in the main thread (a notebook cell) ``SIGALRM`` raises the stop and from then on every line
of the student's frames raises it again, so bare ``except:`` clauses, nested or not, cannot
swallow it; Kernel > Interrupt during a student's call stops it the same way and fails the
check. Outside the main thread a watchdog thread raises the stop in the student's thread and
repeats it (a loop with one bare ``except:`` is stopped; handlers nested several deep may
outlast it there). A single long numpy call is stopped when it returns.

Grading one exercise on its own, and forbidden calls
----------------------------------------------------
``call(fn, ..., helpers={"is_local_minimum": reference})`` runs the student's function with
the course's reference standing in for an earlier exercise it calls, so a stub or a slip
there does not cost this exercise; ``call(fn, ..., forbidden=[(Arm, "forward")])`` fails the
check, with a sentence saying so, when the student's own code calls a library function the
exercise asks them to write (the library may still use it internally).
"""

from __future__ import annotations

import functools
import html
import inspect
import math
import os
import re
import sys
import time
from collections.abc import Callable, Iterable, Iterator, Mapping
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from typing import Any, ParamSpec

import numpy as np
from numpy.typing import NDArray

from .._validate import function, instance
from ..kinematics import Arm
from . import _worker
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

__all__ = [
    "TIME_LIMIT",
    "STRICT_ENV",
    "strict",
    "strict_reason",
    "CheckResult",
    "CheckFailed",
    "Todo",
    "Fail",
    "check",
    "call",
    "forbidding",
    "reference",
    "Target",
    "plain",
    "as_number",
    "as_point",
    "as_bool",
    "need_function",
    "close",
    "clean",
    "show",
    "num",
    "vec",
    "deg",
    "config",
    "arm_text",
    "returned_none",
]

#: Seconds all the calls of one check together may take before the check stops the student's
#: code (below nbgrader's 30-s cell timeout).
TIME_LIMIT = 20.0

#: Environment variable that forces strict mode on (``1``) or off (``0``) for any grader.
STRICT_ENV = "COURSE_CHECKS_STRICT"


_P = ParamSpec("_P")


# ---------------------------------------------------------------------------------------
# Strict mode, decided from the environment the process started with
# ---------------------------------------------------------------------------------------

_TRUE = ("1", "true", "yes", "on")
_FALSE = ("0", "false", "no", "off")


def _starting_environment() -> dict[str, str]:
    try:
        raw = Path("/proc/self/environ").read_bytes()
    except OSError:
        return dict(os.environ)  # this module's first import: before any student cell ran
    env = {}
    for entry in raw.split(b"\0"):
        key, sep, value = entry.partition(b"=")
        if sep:
            env[key.decode(errors="replace")] = value.decode(errors="replace")
    return env


def _decide(env: Mapping[str, str]) -> str | None:
    forced = env.get(STRICT_ENV, "").strip().lower()
    if forced in _TRUE:
        return f"{STRICT_ENV}={env[STRICT_ENV].strip()}"
    if forced in _FALSE:
        return None
    execution = env.get("NBGRADER_EXECUTION", "").strip().lower()
    if execution in ("autograde", "validate"):
        return f"nbgrader {execution}"
    if env.get("NBGRADER_VALIDATING", "").strip().lower() in _TRUE:
        return "nbgrader validate"
    return None


_STRICT_REASON = _decide(_starting_environment())


def _frozen_mode() -> Callable[[], tuple[str | None, float, bool]]:
    """The mode as this module found it when first imported, before any answer cell ran:
    ``(strict reason, TIME_LIMIT, inside the grading worker)``, held in a closure that
    rebinding ``_STRICT_REASON``, ``strict`` or ``TIME_LIMIT`` does not reach."""
    reason, budget = _STRICT_REASON, TIME_LIMIT
    worker = _starting_environment().get(_worker.WORKER_ENV) == "1"

    def mode() -> tuple[str | None, float, bool]:
        return reason, budget, worker

    return mode


_mode = _frozen_mode()


def strict() -> bool:
    """True when a check that does not pass raises :class:`CheckFailed` (under a grader).

    Decided once, from the environment the process started with; see the module notes.

    Examples
    --------
    >>> isinstance(strict(), bool)
    True
    """
    return _STRICT_REASON is not None


def strict_reason() -> str | None:
    """Why checks are strict (``"nbgrader autograde"``, ``"COURSE_CHECKS_STRICT=1"``), or None.

    Examples
    --------
    >>> strict_reason() is None or strict()
    True
    """
    return _STRICT_REASON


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


def _text(name: str, value: Any, *, empty: bool = False) -> str:
    """``value`` if it is a ``str`` (non-empty unless ``empty``), else an error naming
    ``name``: the check author's words (a name, a message, an input), never a student's."""
    instance(name, value, str, "a str")
    if not value and not empty:
        raise ValueError(f"{name} must be a non-empty str, got ''")
    return value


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
    output : str
        What the student's code printed or warned during the check ("" if nothing).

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
    output: str = ""

    def __post_init__(self) -> None:
        _text("name", self.name)
        _text("message", self.message)
        _text("output", self.output, empty=True)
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
        text = f"[{self.name}] {self.label}: {self.message}"
        return text + ("\n" + self.output if self.output else "")

    __repr__ = __str__

    def _repr_html_(self) -> str:
        border, background, symbol = _STYLE[self.state]
        text = html.escape(self.message, quote=False)
        text = re.sub(r"`([^`]+)`", r"<code>\1</code>", text)
        output = ""
        if self.output:
            output = (
                '<pre class="course-check-output" style="margin: 0.3em 0 0 0; '
                f'white-space: pre-wrap;">{html.escape(self.output, quote=False)}</pre>'
            )
        return (
            f'<div class="course-check course-check-{self.state}" style="border-left: 4px solid '
            f'{border}; background: {background}; padding: 0.4em 0.8em; margin: 0.3em 0;">'
            f"<strong>{symbol} {self.label}</strong> (<code>{html.escape(self.name)}</code>): "
            f"{text}{output}</div>"
        )

    def _ipython_display_(self) -> None:
        # Shown as display_data: a check cell then has no execute_result, which nbgrader
        # would try to read as a score ("cannot be converted to a float").
        from IPython.display import display

        display({"text/plain": str(self), "text/html": self._repr_html_()}, raw=True)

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


# ---------------------------------------------------------------------------------------
# Calling the student's code
# ---------------------------------------------------------------------------------------


class Todo(Exception):
    """Raised (by :func:`call`) when the student's function is still the stub."""


class Fail(Exception):
    """Raise with one sentence, the hint included, when the student's answer is wrong."""


#: A forbidden entry point: ``(owner, attribute, how the message names it, whether the
#: library may still call it)``; the owner is a class, a module path (``"course_lib.cspace"``)
#: or None (a function of the student's notebook).
Target = tuple[Any, str, str, bool]

_EXEMPT = [0]  # > 0 while a reference of the course runs: spies let it through


def _module(path: str) -> Any:
    __import__(path)
    return sys.modules[path]


def _targets(names: Iterable[str | tuple[Any, str]]) -> tuple[Target, ...]:
    """``"Arm.forward"``, ``"course_lib.cspace:collides"``, a notebook's function name
    ``"wave_by_hand"`` (owner None), or an ``(object, attribute)`` pair -> owner, attribute,
    label, and whether the library may still call it (for a pair, as ``call`` documents)."""
    from ..geometry import Circle, Rectangle, Workspace
    from ..kinematics import Arm
    from ..scenarios import Scenario

    classes = {
        "Arm": Arm,
        "Circle": Circle,
        "Rectangle": Rectangle,
        "Workspace": Workspace,
        "Scenario": Scenario,
    }
    out: list[Target] = []
    for name in names:
        if not isinstance(name, str):
            owner, attr = name
            label = f"{getattr(owner, '__name__', type(owner).__name__)}.{attr}"
            if isinstance(owner, type):
                out.append((owner, attr, label, True))
            else:  # a module: wherever it is held
                out.append((owner.__name__, attr, label, True))
        elif "." not in name and ":" not in name:  # a function of the student's notebook
            out.append((None, name, name, False))
        elif ":" in name:
            path, attr = name.split(":")
            out.append((path, attr, attr, False))
        else:
            cls, attr = name.split(".")
            out.append((classes[cls], attr, name, False))
    return tuple(out)


@contextmanager
def forbidding(
    names: Iterable[str | tuple[Any, str]], globals_: dict | None
) -> Iterator[list[str]]:
    """Replace the named entry points by spies; yield the list of those called.

    The one way a check forbids a library call (:func:`call` uses it). ``names`` are
    ``"Arm.forward"``, ``"course_lib.cspace:collides"``, a notebook's function name, or
    ``(object, attribute)`` pairs (which the library itself may still call). Module functions
    are replaced wherever ``course_lib`` (or the student's namespace ``globals_``) holds
    them, so ``from course_lib.cspace import collides`` is caught too. A spy records the call
    and then does the real work, so a student's ``try``/``except`` cannot hide it; calls made
    inside a course :func:`reference` are not counted. Everything is restored on exit.

    Examples
    --------
    >>> with forbidding(["Arm.forward"], None) as used:
    ...     _ = Arm(1, 1).forward(0.0, 0.0)
    >>> used
    ['Arm.forward']
    """
    used: list[str] = []
    undo: list[tuple[Any, str, Any, bool]] = []  # (namespace, name, old value, is a dict)

    def spy(original: Callable[..., Any], label: str, library: bool) -> Callable[..., Any]:
        @functools.wraps(original)
        def spying(*args: Any, **kwargs: Any) -> Any:
            if not _EXEMPT[0] and label not in used:
                caller = sys._getframe(1).f_globals.get("__name__", "") if library else ""
                if not (caller == "course_lib" or caller.startswith("course_lib.")):
                    used.append(label)
            return original(*args, **kwargs)

        return spying

    try:
        for owner, attr, label, library in _targets(names):
            if owner is None:
                if globals_ is not None and callable(globals_.get(attr)):
                    undo.append((globals_, attr, globals_[attr], True))
                    globals_[attr] = spy(globals_[attr], label, library)
            elif isinstance(owner, str):
                try:
                    module = _module(owner)
                except ImportError:  # pragma: no cover - an optional module
                    continue
                original = getattr(module, attr, None)
                if original is None:
                    continue
                fake = spy(original, label, library)
                homes = [
                    vars(m) for n, m in list(sys.modules.items()) if n.startswith("course_lib")
                ]
                if globals_ is not None:
                    homes.append(globals_)
                for home in homes:
                    for key, value in list(home.items()):
                        if value is original:
                            undo.append((home, key, value, True))
                            home[key] = fake
            else:
                original = vars(owner)[attr]
                undo.append((owner, attr, original, False))
                setattr(owner, attr, spy(original, label, library))
        yield used
    finally:
        for home, key, value, is_dict in reversed(undo):
            if is_dict:
                home[key] = value
            else:
                setattr(home, key, value)


def reference(fn: Callable[..., Any]) -> Callable[..., Any]:
    """Wrap a course reference so that the forbidden-call spies ignore what it calls.

    Examples
    --------
    >>> with forbidding(["Arm.forward"], None) as used:
    ...     _ = reference(lambda: Arm(1, 1).forward(0.0, 0.0))()
    >>> used
    []
    """
    function("fn", fn, "a function (the course's reference)")

    @functools.wraps(fn)
    def exempt(*args: Any, **kwargs: Any) -> Any:
        _EXEMPT[0] += 1
        try:
            return fn(*args, **kwargs)
        finally:
            _EXEMPT[0] -= 1

    exempt.course_reference = True  # type: ignore[attr-defined]
    return exempt


def call(
    fn: Callable[..., Any],
    fname: str,
    where: str,
    *args: Any,
    helpers: Mapping[str, Any] | None = None,
    forbidden: Iterable[str | tuple[Any, str]] = (),
) -> Any:
    """Call the student's ``fn(*args)`` and turn every way it can go wrong into a verdict.

    Parameters
    ----------
    fn : callable
        The student's function.
    fname : str
        Its name, as the messages say it (``"forward"``).
    where : str
        The inputs, as the messages say them (``"for q = (0, 0)"``).
    *args
        Passed to ``fn``.
    helpers : mapping, optional
        Names in the student's globals to stand in for during the call, e.g.
        ``{"is_local_minimum": reference}``, so that an exercise built on an earlier one is
        graded on its own.
    forbidden : iterable of str or (object, attribute name), optional
        Library calls the exercise asks the student not to use: ``"Arm.forward"``,
        ``"course_lib.cspace:collides"`` (caught wherever ``course_lib`` or the student's
        globals hold it), a notebook's function name, or ``(Arm, "forward")`` (which the
        library itself may still call); using one fails the check with a sentence saying so,
        before any other verdict (see :func:`forbidding`).

    Returns
    -------
    object
        What ``fn`` returned.

    Raises
    ------
    Todo
        ``fn`` (or a function it calls) raised ``NotImplementedError``.
    Fail
        ``fn`` raised, exited, ran out of the check's time budget, was interrupted or made a
        forbidden call.

    Examples
    --------
    >>> call(lambda x: 2 * x, "double", "for x = 3", 3)
    6
    >>> import sys
    >>> try:
    ...     call(lambda: sys.exit(1), "f", "when called")
    ... except Fail as exc:
    ...     print(exc)
    your f raised SystemExit: 1 when called; return a value instead of ending the program.
    """
    _text("fname", fname)
    _text("where", where)
    lent = {
        name: reference(ref) if callable(ref) and not hasattr(ref, "course_reference") else ref
        for name, ref in (helpers or {}).items()
    }
    forbidden = tuple(forbidden)
    if not forbidden:
        return _call(fn, fname, where, args, lent)
    outcome: BaseException | None = None
    value = None
    with forbidding(forbidden, _globals(fn)) as used:
        try:
            value = _call(fn, fname, where, args, lent)
        except (Fail, Todo) as exc:
            outcome = exc
    if used:
        names = " and ".join(f"`{u}`" for u in used)
        raise Fail(
            f"your {fname} calls {names} {where}; the exercise asks you to write that part "
            "yourself."
        )
    if outcome is not None:
        raise outcome
    return value


def _globals(fn: Any) -> dict | None:
    while isinstance(fn, functools.partial):
        fn = fn.func
    g = getattr(fn, "__globals__", None)
    return g if isinstance(g, dict) else None


def _call(
    fn: Callable[..., Any], fname: str, where: str, args: tuple[Any, ...], helpers: Mapping
) -> Any:
    """One guarded call of the student's ``fn(*args)`` (see :func:`call`)."""
    state = _state(TIME_LIMIT)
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


_ADDRESS = re.compile(r" at 0x[0-9a-fA-F]+")


def clean(text: str, limit: int = 160) -> str:
    """One line, no memory addresses, at most ``limit`` characters.

    Examples
    --------
    >>> clean("<function f at 0x7f3a>  returned\\n  None")
    '<function f> returned None'
    """
    text = _ADDRESS.sub("", " ".join(str(text).split()))
    return text if len(text) <= limit else text[: limit - 3] + "..."


def show(value: Any) -> str:
    """A short, address-free description of what a student's function returned.

    Examples
    --------
    >>> show(None), show(np.array([1.5, 2.0])), show(np.zeros((3, 3))), show((1, "a"))
    ('None', 'array([1.5, 2])', 'an array of shape (3, 3)', "(1, 'a')")
    """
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
    """A number in at most four significant digits, ``-0`` and rounding noise removed.

    Examples
    --------
    >>> num(0.1 + 0.2), num(-1e-12), num(123456.0), num(float("inf"))
    ('0.3', '0', '1.235e+05', 'inf')
    """
    if not math.isfinite(x):
        return str(x)
    return f"{round(x, 9) + 0.0:.4g}"


def vec(v: Any) -> str:
    """A vector as ``(x, y, ...)`` with :func:`num` entries.

    >>> vec([0.5, 2])
    '(0.5, 2)'
    """
    return "(" + ", ".join(num(float(c)) for c in np.ravel(v)) + ")"


def deg(a: float) -> str:
    """An angle given in radians, shown in degrees.

    >>> deg(math.pi / 6)
    '30°'
    """
    return f"{round(math.degrees(a), 6) + 0.0:.4g}°"


def config(q: Any) -> str:
    """A configuration in radians and degrees.

    >>> config([0, math.pi / 2])
    '(alpha, beta) = (0, 1.571) rad = (0°, 90°)'
    """
    a, b = (float(c) for c in np.ravel(q))
    return f"(alpha, beta) = ({num(a)}, {num(b)}) rad = ({deg(a)}, {deg(b)})"


def arm_text(arm: Arm) -> str:
    """An arm as a message names it.

    >>> arm_text(Arm(35, 35, base=(50, 10)))
    'Arm(35, 35, base=(50, 10))'
    """
    return f"Arm({arm.l1:g}, {arm.l2:g}, base=({arm.base[0]:g}, {arm.base[1]:g}))"


def returned_none(value: Any) -> str:
    """The hint for a function that returned None (nothing otherwise).

    >>> returned_none(None), returned_none(0)
    (' Did you forget `return`?', '')
    """
    return " Did you forget `return`?" if value is None else ""


def need_function(answer: Any, fname: str) -> None:
    """Raise :class:`Fail` unless the student passed a function (not its result).

    >>> need_function(3.5, "forward")  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    course_lib.checks.harness.Fail: pass your function itself, ... not its result; got 3.5.
    """
    _text("fname", fname)
    if not callable(answer):
        raise Fail(
            f"pass your function itself, `check_{fname}({fname})`, not its result; "
            f"got {show(answer)}."
        )


_PLAIN = (type(None), bool, int, float, complex, str, bytes)
_NUMBERS_BY_VALUE = ("fractions.Fraction", "decimal.Decimal")


def plain(value: Any, fname: str, where: str, what: str = "a value", *, _depth: int = 0) -> Any:
    """What the student returned, made of exact built-in and numpy values, or :class:`Fail`.

    A check compares, formats and converts what the student's function returned; an object of
    a class of the student's own could lie to all of that (an ``__eq__`` that is always true,
    an ``__array__`` that shows another array). So before it is judged a value becomes plain:
    ``str``, ``int`` and ``float`` subclasses become the exact type (through the built-in's
    own conversion, never the subclass's), array subclasses become ``np.ndarray`` (a copy),
    tuples, lists and dicts are rebuilt element by element, exact numpy scalars, arrays and
    the course's own classes stay as they are, ``Fraction`` and ``Decimal`` become floats;
    anything else, a subclass of a course class included, is refused with a sentence.

    Parameters
    ----------
    value : object
        What the student's function returned.
    fname, where : str
        The function's name and the inputs, as the messages say them.
    what : str, optional
        What the exercise expects, for the message (``"a number"``).

    Returns
    -------
    object
        ``value`` made plain.

    Raises
    ------
    Fail
        ``value`` is (or holds) an object of another class.

    Examples
    --------
    >>> class Yes(str):
    ...     def __eq__(self, other):
    ...         return True
    ...     __hash__ = str.__hash__
    >>> got = plain(Yes("wavefront"), "better_planner", "for the three paths")
    >>> type(got).__name__, got == "potential"
    ('str', False)
    >>> plain([1.5, (2, "a")], "f", "for x = 1")
    [1.5, (2, 'a')]
    >>> class Liar:
    ...     def __bool__(self):
    ...         return True
    >>> try:
    ...     plain(Liar(), "reachable", "for (1, 2)", "True or False")
    ... except Fail as exc:
    ...     print(str(exc)[:72])
    your reachable returned a Liar for (1, 2), an object of a class of its o
    """
    if _depth == 0:
        _text("fname", fname)
        _text("where", where)
        _text("what", what)
    kind = type(value)  # type() cannot be lied to, unlike isinstance and __class__
    if kind in _PLAIN:
        return value
    if _depth > 20:
        raise Fail(f"your {fname} returned a value nested too deep {where}; expected {what}.")
    if issubclass(kind, np.ndarray):
        arr = value if kind is np.ndarray else np.array(value, subok=False, copy=True)
        if arr.dtype.kind == "O":
            items = [plain(v, fname, where, what, _depth=_depth + 1) for v in arr.ravel()]
            out = np.empty(arr.shape, dtype=object)
            out.ravel()[:] = items
            return out
        return arr
    if issubclass(kind, np.generic):
        if kind.__module__ == "numpy":
            return value
        return np.array(value, subok=False).reshape(()).item()
    for base, convert in ((bool, bool), (int, int.__int__), (float, float.__float__)):
        if issubclass(kind, base):
            return convert(value)
    if issubclass(kind, str):
        return str.__str__(value)
    if issubclass(kind, (tuple, list)):
        base = tuple if issubclass(kind, tuple) else list
        items = [plain(v, fname, where, what, _depth=_depth + 1) for v in base.__iter__(value)]
        return base(items)
    if issubclass(kind, dict):
        return {
            plain(k, fname, where, what, _depth=_depth + 1): plain(
                v, fname, where, what, _depth=_depth + 1
            )
            for k, v in dict.items(value)
        }
    if f"{kind.__module__}.{kind.__qualname__}" in _NUMBERS_BY_VALUE:
        return float(value)
    if _course_class(kind):
        return value  # the course's own class, not a subclass of it
    built_on = [c.__name__ for c in kind.__mro__[1:] if _course_class(c)]
    extra = f" built on the course's {built_on[0]}" if built_on else ""
    article = "an" if kind.__name__[:1].lower() in "aeiou" else "a"
    raise Fail(
        f"your {fname} returned {article} {kind.__name__} {where}, an object of a class of its "
        f"own{extra}; expected {what}, made of plain values (numbers, strings, tuples, lists, "
        "arrays)."
    )


def _course_class(kind: type) -> bool:
    """A class defined in ``course_lib`` and found there under its name (a class can claim
    any ``__module__``; it cannot put itself in the course's module)."""
    module = kind.__module__ if isinstance(kind.__module__, str) else ""
    if not (module == "course_lib" or module.startswith("course_lib.")):
        return False
    found: Any = sys.modules.get(module)
    for part in kind.__qualname__.split("."):
        found = getattr(found, part, None)
    return found is kind


def as_point(value: Any, fname: str, where: str, what: str = "a pair (x, y)") -> NDArray:
    """What the student returned as a finite pair, or :class:`Fail` saying what it was.

    >>> as_point((1, 2), "forward", "for alpha = 0")
    array([1., 2.])
    """
    value = plain(value, fname, where, what)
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
    """What the student returned as a finite number, or :class:`Fail` saying what it was.

    >>> as_number(np.float32(0.5), "length", "for the path")
    0.5
    >>> try:
    ...     as_number(None, "length", "for the path")
    ... except Fail as exc:
    ...     print(exc)
    your length returned None for the path; expected a number. Did you forget `return`?
    """
    _text("fname", fname)
    _text("where", where)
    _text("what", what)
    if value is None:  # np.asarray(None, dtype=float) is nan: say what happened instead
        raise Fail(f"your {fname} returned None {where}; expected {what}." + returned_none(None))
    value = plain(value, fname, where, what)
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
    """What the student returned as a bool (a real one, not 0 or 1), or :class:`Fail`.

    >>> as_bool(np.True_, "reachable", "for (1, 2)")
    True
    """
    value = plain(value, fname, where, "True or False")
    if isinstance(value, (bool, np.bool_)):
        return bool(value)
    if isinstance(value, np.ndarray) and value.size == 1 and value.dtype == bool:
        return bool(value.reshape(()))
    raise Fail(
        f"your {fname} returned {show(value)} {where}; expected True or False."
        + returned_none(value)
    )


def check(
    name: str, *, time_limit: float | None = None
) -> Callable[[Callable[_P, str]], Callable[_P, CheckResult]]:
    """Make a check of a *body* that takes the student's function and returns a sentence.

    The body calls the student's function through :func:`call`, raises :class:`Fail` with
    one sentence when the answer is wrong and returns the pass message; the decorated check
    returns a :class:`CheckResult` instead (``"todo"`` when :func:`call` met the stub). In
    strict mode (under a grader, see :func:`strict`) a check that does not pass raises
    :class:`CheckFailed`. What the student's code printed or warned is in ``result.output``.

    Parameters
    ----------
    name : str
        The exercise's name, shown in the verdict.
    time_limit : float, optional
        Seconds all calls of the student's code in one run of the check may take together;
        :data:`TIME_LIMIT` (read when the check runs) by default.

    Returns
    -------
    callable
        The decorator: ``body(answer) -> str`` becomes ``check(answer) -> CheckResult``.

    Examples
    --------
    >>> @check("double")
    ... def check_double(double):
    ...     if call(double, "double", "for x = 2", 2) != 4:
    ...         raise Fail("for x = 2 your double did not return 4.")
    ...     return "your double doubles."
    >>> check_double(lambda x: x + x)
    [double] Correct: Your double doubles.
    >>> check_double(lambda x: x * x + 1).message
    'For x = 2 your double did not return 4.'
    >>> import inspect
    >>> inspect.signature(check_double).return_annotation.__name__
    'CheckResult'
    """

    _text("name", name)

    def decorate(body: Callable[_P, str]) -> Callable[_P, CheckResult]:
        mode = _mode  # taken when the check is made (on import), not when it runs

        @functools.wraps(body)
        def run_check(*args: _P.args, **kwargs: _P.kwargs) -> CheckResult:
            reason, default_budget, in_worker = mode()
            strict_now = reason is not None or _STRICT_REASON is not None  # on, never off
            if strict_now and not in_worker and _worker.available():
                budget = time_limit
                if budget is None:  # a lower TIME_LIMIT is honoured, a higher one is not
                    budget = default_budget
                    if isinstance(TIME_LIMIT, (int, float)) and 0 < TIME_LIMIT < budget:
                        budget = float(TIME_LIMIT)
                result = CheckResult(
                    name, *_worker.judge(run_check, name, budget, args, kwargs, body)
                )
            else:
                budget = TIME_LIMIT if time_limit is None else time_limit
                result = _judge_here(name, body, args, kwargs, budget)
            if strict_now and not result.passed:
                raise CheckFailed(result)
            return result

        run_check._course_check = (name, body, time_limit)  # type: ignore[attr-defined]

        signature = inspect.signature(body)
        run_check.__signature__ = signature.replace(  # type: ignore[attr-defined]
            return_annotation=CheckResult
        )
        run_check.__annotations__ = {**body.__annotations__, "return": "CheckResult"}
        return run_check

    return decorate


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


def close(got: NDArray | float, expected: NDArray | float, scale: float = 1.0) -> bool:
    """True when ``got`` equals ``expected`` to rounding (relative 1e-7, absolute 1e-9 * scale).

    Examples
    --------
    >>> close(0.1 + 0.2, 0.3), close(1.0, 1.001)
    (True, False)
    """
    return bool(np.allclose(got, expected, rtol=1e-7, atol=1e-9 * max(scale, 1.0)))


if _STRICT_REASON is not None and not _mode()[2] and _worker.available():
    _worker.start(_starting_environment())  # now: before any answer cell can have run
