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

Where the parts live
--------------------
This module holds what a check *is*: the mode (strict or not, the time budget),
:func:`check` and :func:`call`. Every name in ``__all__`` is imported from here; the
machinery behind them sits in private modules beside it, one topic each:

- ``_result.py``: :class:`CheckResult`, :class:`CheckFailed`, :class:`Fail`, :class:`Todo`;
- ``_values.py``: reading what the student returned (:func:`plain`, :func:`as_number`,
  :func:`as_point`, :func:`as_bool`, :func:`need_function`, :func:`close`);
- ``_wording.py``: how messages say values (:func:`show`, :func:`num`, :func:`vec`, ...);
- ``_forbid.py``: the spies of :func:`forbidding` and :func:`reference`;
- ``_running.py``: one guarded call of the student's function and its verdict, and a check's
  body run to its result;
- ``_sandbox.py``: the watchdog, the output capture and the swapped names under a call;
- ``_worker.py``: the grading worker that runs strict checks in a clean process.
"""

from __future__ import annotations

import functools
import inspect
import os
from collections.abc import Callable, Iterable, Mapping
from pathlib import Path
from typing import Any, ParamSpec

from . import _worker
from ._forbid import Target, forbidding, reference
from ._result import CheckFailed, CheckResult, Fail, Todo, _text
from ._running import _call, _globals, _judge_here
from ._values import as_bool, as_number, as_point, close, need_function, plain
from ._wording import arm_text, clean, config, deg, num, returned_none, show, vec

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
# Writing a check: call the student's code, make the check
# ---------------------------------------------------------------------------------------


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
        return _call(fn, fname, where, args, lent, TIME_LIMIT)
    outcome: BaseException | None = None
    value = None
    with forbidding(forbidden, _globals(fn)) as used:
        try:
            value = _call(fn, fname, where, args, lent, TIME_LIMIT)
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


# The public names defined beside this module (``_result``, ``_forbid``, ``_values``,
# ``_wording``) are this module's: they say so in tracebacks, ``help()`` and the API page.
for _name in __all__:
    _obj = globals()[_name]
    if getattr(_obj, "__module__", "").startswith("course_lib.checks._"):
        _obj.__module__ = __name__
del _name, _obj

if _STRICT_REASON is not None and not _mode()[2] and _worker.available():
    _worker.start(_starting_environment())  # now: before any answer cell can have run
