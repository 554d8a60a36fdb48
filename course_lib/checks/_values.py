"""What the student passed and returned, read before it is judged: made plain (no class of
the student's own), as a number, a point or a bool, and compared to rounding (the private half
of :mod:`course_lib.checks.harness`, which exports them).
"""

from __future__ import annotations

import math
import sys
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ._result import Fail, _text
from ._wording import returned_none, show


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

    >>> import numpy as np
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

    >>> import numpy as np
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


def close(got: NDArray | float, expected: NDArray | float, scale: float = 1.0) -> bool:
    """True when ``got`` equals ``expected`` to rounding (relative 1e-7, absolute 1e-9 * scale).

    Examples
    --------
    >>> close(0.1 + 0.2, 0.3), close(1.0, 1.001)
    (True, False)
    """
    return bool(np.allclose(got, expected, rtol=1e-7, atol=1e-9 * max(scale, 1.0)))
