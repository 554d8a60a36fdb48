"""What several notebooks' checks share: forbidden library calls, the course's reference
helpers in place of the student's own, slip matching, and small shared cases.

Three mechanisms keep a grade honest:

* :func:`run` (:func:`harness.call` under the name the course's checks use; the spies are
  :func:`harness.forbidding`, re-exported here with :func:`reference`) calls the student's
  function while the library entry points the exercise forbids (``Arm.forward``,
  ``collides``, ``build_cspace``, ...) are replaced by spies; an answer that calls one is
  refused with a sentence saying the exercise asks the student to write it. The check
  computes its own reference values outside that window (or inside :func:`reference`,
  which the spies ignore).
* :func:`run` also puts the course's reference for each earlier exercise's function
  (``descent_step``, ``is_local_minimum``, ``path_length_workspace``, ...) in place of the
  student's own during the call, so an exercise is graded on its own; :func:`helper_note`
  then says whether the student's own helper is right.
* :func:`matching_slip` names the slip that explains *every* answer the student gave, so
  a hint is never a guess from one case.

Examples
--------
>>> from course_lib.kinematics import Arm
>>> def tip(arm, a, b):
...     return arm.forward(a, b)[1]
>>> try:
...     run(tip, "tip", "for a test arm", Arm(1, 1), 0.0, 0.0, forbidden=FORWARD_INVERSE)
... except Fail as exc:
...     print(exc)
your tip calls `Arm.forward` for a test arm; the exercise asks you to write that part yourself.
"""

from __future__ import annotations

import functools
from collections.abc import Callable, Mapping, Sequence
from typing import Any

import numpy as np
from numpy.typing import NDArray

from .._validate import integer, number, pair
from ._running import _globals
from .harness import (
    Fail,
    Target,
    Todo,
    as_number,
    call,
    check,
    forbidding,
    num,
    reference,
    returned_none,
    show,
)

__all__ = [
    "check",
    "run",
    "forbidding",
    "reference",
    "Target",
    "helper_note",
    "with_note",
    "matching_slip",
    "collect",
    "as_number",
    "line",
    "scenarios",
    "wave_labels",
    "MOORE",
    "FORWARD_INVERSE",
    "COLLISION_TESTS",
    "DESCENT",
    "WAVE",
]

# ---------------------------------------------------------------------------------------
# Forbidden library calls
# ---------------------------------------------------------------------------------------

FORWARD_INVERSE = ("Arm.forward", "Arm.inverse")
COLLISION_TESTS = (
    "course_lib.cspace:collides",
    "Circle.segment_hits",
    "course_lib.geometry:segment_point_distance",
    "course_lib.cspace:build_cspace",
)
DESCENT = ("course_lib.descent:gradient_descent", "Scenario.descend")
WAVE = (
    "course_lib.wavefront:wavefront",
    "course_lib.wavefront:wavefront_path",
    "course_lib.wavefront:wave_labels",
    "course_lib.wavefront:wave_path",
)


# ---------------------------------------------------------------------------------------
# The course's helpers in place of the student's
# ---------------------------------------------------------------------------------------


def run(
    fn: Callable[..., Any],
    fname: str,
    where: str,
    *args: Any,
    forbidden: Sequence[str] = (),
    helpers: Mapping[str, Callable[..., Any]] | None = None,
) -> Any:
    """:func:`harness.call`, under the name the course's checks use (a thin alias: ``call``
    takes the same ``forbidden`` spellings and lends the same ``helpers``)."""
    return call(fn, fname, where, *args, forbidden=forbidden, helpers=helpers)


def _names_used(fn: Any) -> set[str]:
    while isinstance(fn, functools.partial):
        fn = fn.func
    code = getattr(fn, "__code__", None)
    names: set[str] = set()
    todo = [code] if code is not None else []
    while todo:
        c = todo.pop()
        names.update(c.co_names)
        todo.extend(k for k in c.co_consts if hasattr(k, "co_names"))
    return names


def helper_note(fn: Callable[..., Any], checks: Mapping[str, Callable[[Any], str]]) -> str:
    """A sentence on the student's own helpers that ``fn`` uses: the course's were lent.

    ``checks`` maps a helper's name to its undecorated check body; an empty string when
    ``fn`` uses none of them or the student's own are right.
    """
    g = _globals(fn) or {}
    used = sorted(name for name in checks if name in _names_used(fn))
    if not used:
        return ""
    wrong = []
    for name in used:
        own = g.get(name)
        if own is None or getattr(own, "course_reference", False):
            wrong.append(f"your {name} is not defined yet")
            continue
        try:
            checks[name](own)
        except Todo:
            wrong.append(f"your {name} is not written yet")
        except Fail:
            wrong.append(f"your own {name} is not right yet (see its check)")
        except Exception:  # pragma: no cover - a bug in a helper check: say nothing
            pass
    lent = " and ".join(used)
    text = (
        f" (Graded with the course's {lent} in place of yours, so this exercise counts on its own"
    )
    return text + ("; but " + "; ".join(wrong) + ".)" if wrong else ".)")


def with_note(body: Callable[[], str], note: Callable[[], str]) -> str:
    """Run ``body``; add ``note()`` to its pass message or to its Fail."""
    try:
        text = body()
    except Fail as exc:
        raise Fail(str(exc) + note()) from None
    return text + note()


def _graded_alone(
    answer: Callable[..., Any], body: Callable[[], str], checks: Mapping[str, Callable[..., Any]]
) -> str:
    """Run ``body`` (the check of ``answer``, graded with the course's helpers lent); add the
    :func:`helper_note` on the student's own helpers that ``answer`` uses to its pass message
    or to its Fail.

    ``checks`` maps a helper's name to its check, as :func:`check` makes it (its body is the
    ``__wrapped__`` function :func:`helper_note` runs).

    Examples
    --------
    >>> check_square = check("square")(lambda square: "your square is right.")
    >>> def square(x):
    ...     return x * x
    >>> def area(side):
    ...     return square(side)
    >>> print(_graded_alone(area, lambda: "ok.", {"square": check_square}))
    ok. (Graded with the course's square in place of yours, so this exercise counts on its own.)
    """
    bodies = {name: c.__wrapped__ for name, c in checks.items()}
    return with_note(body, lambda: helper_note(answer, bodies))


# ---------------------------------------------------------------------------------------
# Hints that explain every answer
# ---------------------------------------------------------------------------------------


def matching_slip(
    answers: Sequence[tuple[Any, Any]],
    slips: Sequence[tuple[Callable[[Any], Any], str]],
    same: Callable[[Any, Any], bool] = lambda a, b: bool(a == b),
) -> str:
    """The hint of the first slip whose predictions equal all the student's answers.

    ``answers`` holds ``(case, the student's answer)`` pairs; ``slips`` pairs a function
    ``case -> the answer that slip gives`` with its hint. ``""`` when none explains them all.
    """
    for predict, hint in slips:
        try:
            with np.errstate(all="ignore"):
                fits = all(same(got, predict(case)) for case, got in answers)
            if fits:
                return " " + hint
        except Exception:  # a slip that cannot even be evaluated there explains nothing
            continue
    return ""


def collect(
    fn: Callable[..., Any],
    fname: str,
    cases: Sequence[Any],
    where: Callable[[Any], str],
    args: Callable[[Any], tuple],
    convert: Callable[[Any, str], Any],
    **run_kwargs: Any,
) -> list[tuple[Any, Any]]:
    """Run every case; stop at the first one that raises (its Fail propagates)."""
    out = []
    for case in cases:
        w = where(case)
        out.append((case, convert(run(fn, fname, w, *args(case), **run_kwargs), w)))
    return out


def _as_cells(value: Any, fname: str, where: str, what: str) -> list[tuple[int, int]]:
    """What the student returned as a list of grid cells ``(i, j)``, or :class:`Fail`.

    Examples
    --------
    >>> _as_cells([(1, 2), np.array([3, 4])], "descend_wave", "for the grid", "a list of cells")
    [(1, 2), (3, 4)]
    >>> try:
    ...     _as_cells(None, "descend_wave", "for the grid", "a list of cells")
    ... except Fail as exc:
    ...     print(exc)
    your descend_wave returned None for the grid; expected a list of cells. Did you forget `return`?
    """
    try:
        return [(int(i), int(j)) for i, j in value]
    except Exception:
        raise Fail(
            f"your {fname} returned {show(value)} {where}; expected {what}." + returned_none(value)
        ) from None


# ---------------------------------------------------------------------------------------
# Inputs the answer may not change, numbers told apart
# ---------------------------------------------------------------------------------------


def _frozen(a: Any) -> NDArray:
    """A read-only copy of ``a``: an answer that changes its input in place raises there.

    >>> _frozen([1.0, 2.0]).flags.writeable
    False
    """
    out = np.array(a, copy=True)
    out.flags.writeable = False
    return out


def _inputs_kept(body: Callable[..., str]) -> Callable[..., str]:
    """Wrap a check's body: a verdict caused by writing into a read-only input says so.

    >>> def body(fn):
    ...     raise Fail("your f raised ValueError: assignment destination is read-only.")
    >>> try:
    ...     _inputs_kept(body)(None)
    ... except Fail as exc:
    ...     print("work on a copy" in str(exc))
    True
    """

    @functools.wraps(body)
    def keeping(*args: Any, **kwargs: Any) -> str:
        try:
            return body(*args, **kwargs)
        except Fail as exc:
            if "read-only" not in str(exc) or "wrote into" in str(exc):
                raise
            raise Fail(
                str(exc).rstrip(".") + ". The check hands your function read-only arrays, and "
                "it wrote into one of its inputs: work on a copy (np.array(x)), never change "
                "what you were given."
            ) from None

    return keeping


def _apart(got: float, expected: float) -> tuple[str, str]:
    """Both numbers with enough digits to tell them apart (as :func:`num` when it can).

    >>> _apart(109.94, 109.9), _apart(2.0, 3.0)
    (('109.94', '109.9'), ('2', '3'))
    """
    a, b = num(got), num(expected)
    digits = 4
    while a == b and digits < 17:
        digits += 2
        a, b = f"{got:.{digits}g}", f"{expected:.{digits}g}"
    return a, b


# ---------------------------------------------------------------------------------------
# Small shared cases
# ---------------------------------------------------------------------------------------

#: The eight Moore moves ``(di, dj)``.
MOORE: tuple[tuple[int, int], ...] = tuple(
    (di, dj) for di in (-1, 0, 1) for dj in (-1, 0, 1) if (di, dj) != (0, 0)
)


def line(
    start: tuple[float, float], direction: tuple[float, float], steps: int, step: float
) -> NDArray:
    """``steps + 1`` points from ``start``, ``step`` apart along ``direction``.

    Parameters
    ----------
    start : pair of float
        The first point, finite.
    direction : pair of float
        Which way the points go: finite and not ``(0, 0)`` (only its direction counts).
    steps : int
        How many steps, at least 0.
    step : float
        The distance between two points, finite and positive.

    Returns
    -------
    ndarray, shape (steps + 1, 2)

    Raises
    ------
    TypeError, ValueError
        A sentence naming the argument that is not as above.

    Examples
    --------
    >>> line((1.0, 2.0), (0, 3), 2, 0.5)
    array([[1. , 2. ],
           [1. , 2.5],
           [1. , 3. ]])
    """
    x0 = pair("start", start)
    dx, dy = pair("direction", direction, "a pair of finite numbers (dx, dy), not (0, 0)")
    n = integer("steps", steps, low=0)
    s = number("step", step, low=0.0, strict=True)
    length = np.hypot(dx, dy)
    if length == 0:
        raise ValueError(f"direction must not be (0, 0), got {direction!r}")
    d = np.array([dx, dy]) / length
    return np.asarray(x0, dtype=float) + s * np.arange(n + 1)[:, None] * d


def scenarios() -> Any:
    """The scenarios module (imported late: it builds C-spaces on use)."""
    from .. import scenarios as module

    return module


def wave_labels(
    occupied: NDArray, goal: tuple[int, ...], *, wrap: bool = False, corner_cutting: bool = True
) -> NDArray:
    """The library's grid-level wave (:func:`course_lib.wavefront.wave_labels`)."""
    from ..wavefront import wave_labels as library_wave

    # goal as given: the library's refusal of a bad goal names it (tuple(None) would not)
    return library_wave(
        np.asarray(occupied, dtype=bool), goal, wrap=wrap, corner_cutting=corner_cutting
    )
