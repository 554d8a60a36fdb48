"""One vocabulary for checking the arguments of every public function (private to course_lib).

The rule everywhere: a value of the wrong *type* raises ``TypeError``, a value of the right
type but outside what is allowed raises ``ValueError``, and every message names the argument
and says what it must be. Each helper returns the value in its canonical form (a float, an
int, a bool, a fresh float array), so callers use what it returns.

The memory budget (:func:`check_memory`, :class:`MemoryBudgetError`, :func:`set_memory_budget`,
:func:`memory_budget`) is a setting, not validation: it lives in :mod:`course_lib._budget`,
and these names are importable from here as well.
"""

from __future__ import annotations

import math
import numbers
import operator
from collections.abc import Callable, Iterable
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ._constants import MAX_COORDINATE, MAX_DENSE_CHECKS

__all__ = [
    "number",
    "integer",
    "flag",
    "choice",
    "instance",
    "pair",
    "length",
    "position",
    "configuration",
    "configurations",
    "path",
    "finite_array",
    "finite_or_inf_array",
    "check_memory",
    "MemoryBudgetError",
    "set_memory_budget",
    "memory_budget",
    "readonly",
    "function",
    "cell",
    "step_counts",
]


def _show(value: Any) -> str:
    """A short ``repr`` for a message (arrays and long values are cut)."""
    if isinstance(value, np.ndarray):
        return f"an array of shape {value.shape} and dtype {value.dtype}"
    text = repr(value)
    return text if len(text) <= 80 else text[:77] + "..."


def _type_name(value: Any) -> str:
    return type(value).__name__


def _is_bool(value: Any) -> bool:
    return isinstance(value, (bool, np.bool_))


def _real(name: str, value: Any, rule: str) -> float:
    """``value`` as a float, or ``TypeError`` when it is not a real number (bools are not)."""
    if _is_bool(value) or isinstance(value, (str, bytes)):
        raise TypeError(f"{name} must be {rule}, got {_type_name(value)} {_show(value)}")
    if isinstance(value, np.ndarray):
        if value.ndim != 0 or value.dtype.kind not in "iuf":
            raise TypeError(f"{name} must be {rule}, got {_show(value)}")
        return float(value)
    if not isinstance(value, numbers.Real):
        raise TypeError(f"{name} must be {rule}, got {_type_name(value)} {_show(value)}")
    try:
        return float(value)
    except (OverflowError, ValueError):  # a huge int or Fraction
        return math.inf if value > 0 else -math.inf


def _range_words(low: float | None, high: float | None, strict: bool, fmt: str) -> str:
    """ " in [low, high]", " > low", " <= high" or "" (``strict`` excludes ``low``)."""
    if low is not None and high is not None:
        return f" in {'(' if strict else '['}{low:{fmt}}, {high:{fmt}}]"
    if low is not None:
        return f" {'>' if strict else '>='} {low:{fmt}}"
    if high is not None:
        return f" <= {high:{fmt}}"
    return ""


def number(
    name: str,
    value: Any,
    *,
    low: float | None = None,
    strict: bool = False,
    high: float | None = None,
    unit: str = "",
) -> float:
    """``value`` as a finite float, checked against an optional range.

    Parameters
    ----------
    name : str
        The argument's name, said in the message.
    value : object
        A real number: ``int``, ``float``, a numpy scalar or 0-d array (not a bool, not a
        string).
    low, high : float, optional
        Bounds; ``low`` is excluded when ``strict``, ``high`` is included.
    strict : bool
        Whether ``low`` itself is refused.
    unit : str
        Said in the message ("radians", "degrees", ...).

    Returns
    -------
    float

    Raises
    ------
    TypeError
        For a non-number (a bool, a string, None, a list, ...).
    ValueError
        For NaN, an infinity, or a number outside the range.

    Examples
    --------
    >>> number("step", 0.5, low=0, strict=True)
    0.5
    >>> number("step", 0, low=0, strict=True, unit="radians")
    Traceback (most recent call last):
    ...
    ValueError: step must be a finite number > 0 (radians), got 0
    >>> number("step", "0.5")
    Traceback (most recent call last):
    ...
    TypeError: step must be a finite number, got str '0.5'
    """
    rule = "a finite number" + _range_words(low, high, strict, "g")
    if unit:
        rule += f" ({unit})"
    v = _real(name, value, rule)
    bad = (
        not math.isfinite(v)
        or (low is not None and (v <= low if strict else v < low))
        or (high is not None and v > high)
    )
    if bad:
        raise ValueError(f"{name} must be {rule}, got {_show(value)}")
    return v


def integer(
    name: str,
    value: Any,
    *,
    low: int | None = None,
    high: int | None = None,
) -> int:
    """``value`` as an ``int`` in ``[low, high]`` (either bound optional).

    Python and numpy integers are accepted; floats (even ``3.0``), bools and strings are a
    ``TypeError``; an integer out of range is a ``ValueError``.

    Examples
    --------
    >>> integer("max_iters", np.int64(7), low=0)
    7
    >>> integer("window", 0, low=1)
    Traceback (most recent call last):
    ...
    ValueError: window must be an integer >= 1, got 0
    >>> integer("window", 2.0, low=1)
    Traceback (most recent call last):
    ...
    TypeError: window must be an integer >= 1, got float 2.0
    """
    rule = "an integer" + _range_words(low, high, False, "")
    if _is_bool(value) or not isinstance(value, (numbers.Integral, np.integer)):
        raise TypeError(f"{name} must be {rule}, got {_type_name(value)} {_show(value)}")
    v = int(value)
    if (low is not None and v < low) or (high is not None and v > high):
        raise ValueError(f"{name} must be {rule}, got {_show(value)}")
    return v


def flag(name: str, value: Any) -> bool:
    """``value`` as a bool; only ``True``, ``False`` and numpy bools are flags.

    A string (``"no"`` is truthy) or a number is a ``TypeError``, not a silent guess.

    Examples
    --------
    >>> flag("wrap", np.bool_(False))
    False
    >>> flag("wrap", "no")
    Traceback (most recent call last):
    ...
    TypeError: wrap must be True or False, got str 'no'
    """
    if not _is_bool(value):
        raise TypeError(f"{name} must be True or False, got {_type_name(value)} {_show(value)}")
    return bool(value)


def choice(name: str, value: Any, options: Iterable[Any]) -> Any:
    """``value`` if it is one of ``options``.

    A value of another type than the options (all strings, say) is a ``TypeError``; a
    value of the right type that is not an option is a ``ValueError``.

    Examples
    --------
    >>> choice("elbow", "up", ("up", "down"))
    'up'
    >>> choice("aggregate", "mean", ("max", "sum"))
    Traceback (most recent call last):
    ...
    ValueError: aggregate must be one of "max", "sum", got 'mean'
    >>> choice("elbow", 1, ("up", "down"))
    Traceback (most recent call last):
    ...
    TypeError: elbow must be one of "up", "down", got int 1
    """
    opts = tuple(options)
    said = ", ".join(f'"{o}"' if isinstance(o, str) else repr(o) for o in opts)
    types = {type(o) for o in opts}
    if not any(isinstance(value, t) for t in types) or _is_bool(value) != any(map(_is_bool, opts)):
        raise TypeError(f"{name} must be one of {said}, got {_type_name(value)} {_show(value)}")
    if value not in opts:
        raise ValueError(f"{name} must be one of {said}, got {_show(value)}")
    return value


def instance(name: str, value: Any, types: type | tuple[type, ...], what: str = "") -> Any:
    """``value`` if it is an instance of ``types``, else a ``TypeError`` naming ``name``.

    ``what`` says the expected kind in words (default: the class names, "a CSpace").

    Examples
    --------
    >>> instance("limit", 3, int)
    3
    >>> instance("arm", None, (int, float), "an Arm")
    Traceback (most recent call last):
    ...
    TypeError: arm must be an Arm, got NoneType None
    """
    if not isinstance(value, types):
        if not what:
            names = [t.__name__ for t in (types if isinstance(types, tuple) else (types,))]
            what = " or ".join(f"a{'n' if n[0] in 'AEIOU' else ''} {n}" for n in names)
        raise TypeError(f"{name} must be {what}, got {_type_name(value)} {_show(value)}")
    return value


def _float_array(name: str, value: Any, rule: str) -> NDArray[np.float64]:
    """A fresh float array from ``value``; ``TypeError`` for what is not numbers."""
    if value is None or isinstance(value, (str, bytes, dict, set)):
        raise TypeError(f"{name} must be {rule}, got {_type_name(value)} {_show(value)}")
    try:
        arr = np.array(value)
    except (TypeError, ValueError):  # ragged nesting
        raise TypeError(f"{name} must be {rule}, got {_show(value)}") from None
    if arr.dtype.kind not in "iuf" and not (arr.dtype == object and arr.size == 0):
        raise TypeError(f"{name} must be {rule}, got {_show(value)}")
    try:
        return arr.astype(float)
    except (TypeError, ValueError, OverflowError):
        raise TypeError(f"{name} must be {rule}, got {_show(value)}") from None


def _no_bool_items(name: str, value: Any, rule: str) -> None:
    """``TypeError`` when a short sequence holds a bool (``np.array((True, 0))`` is ints)."""
    if isinstance(value, (list, tuple)) and any(map(_is_bool, value)):
        raise TypeError(f"{name} must be {rule}, not bools, got {_show(value)}")


def _finite(name: str, arr: NDArray, rule: str, value: Any) -> None:
    if not np.all(np.isfinite(arr)):
        k = int(np.flatnonzero(~np.isfinite(arr).reshape(-1))[0])
        raise ValueError(
            f"{name} must be {rule}; it holds {float(arr.reshape(-1)[k])} (NaN or an infinity), "
            f"got {_show(value)}"
        )


def finite_array(name: str, value: Any, what: str = "finite numbers") -> NDArray[np.float64]:
    """``value`` as a fresh float array of any shape, every entry finite.

    Examples
    --------
    >>> finite_array("alpha", [0, 1]).tolist()
    [0.0, 1.0]
    >>> finite_array("alpha", None)
    Traceback (most recent call last):
    ...
    TypeError: alpha must be finite numbers, got NoneType None
    """
    arr = _float_array(name, value, what)
    _finite(name, arr, what, value)
    return arr


def finite_or_inf_array(name: str, value: Any, what: str) -> NDArray[np.float64]:
    """``value`` as a fresh float array of any shape: finite numbers or ``+inf``.

    ``+inf`` marks cells that carry no value (an obstacle's potential, a cell the wave never
    reached); NaN and ``-inf`` are refused like any other non-finite entry.

    Examples
    --------
    >>> finite_or_inf_array("potential", [1, float("inf")], "numbers or +inf").tolist()
    [1.0, inf]
    >>> finite_or_inf_array("potential", [float("nan")], "numbers or +inf")
    Traceback (most recent call last):
    ...
    ValueError: potential must be numbers or +inf; it holds nan (NaN or an infinity), got [nan]
    """
    arr = _float_array(name, value, what)
    _finite(name, np.where(arr == np.inf, 0.0, arr), what, value)
    return arr


def pair(
    name: str, value: Any, what: str = "a pair of finite numbers (x, y)"
) -> tuple[float, float]:
    """``value`` as a tuple of two finite floats (a point, a position, a base).

    Examples
    --------
    >>> pair("base", [50, 10])
    (50.0, 10.0)
    >>> pair("base", (1, float("nan")))  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    ValueError: base must be a pair of finite numbers (x, y); it holds nan (NaN or an inf...
    """
    _no_bool_items(name, value, what)
    arr = _float_array(name, value, what)
    if arr.shape != (2,):
        raise ValueError(f"{name} must be {what}, got shape {arr.shape} from {_show(value)}")
    _finite(name, arr, what, value)
    return float(arr[0]), float(arr[1])


def length(name: str, value: Any) -> float:
    """``value`` as a length: a finite number in ``(0, MAX_COORDINATE]`` (a link of an arm).

    The one rule for the links of every arm: positive, at most 1e9 workspace units, and a
    bool is not a length.

    Examples
    --------
    >>> length("l1", 35)
    35.0
    >>> length("l2", 0)
    Traceback (most recent call last):
    ...
    ValueError: l2 must be a finite number in (0, 1e+09] (a length), got 0
    """
    return number(name, value, low=0, strict=True, high=MAX_COORDINATE, unit="a length")


def position(name: str, value: Any) -> tuple[float, float]:
    """``value`` as a point of the plane: :func:`pair`, each coordinate at most 1e9 in size.

    A coordinate out of range is named ``"<name> x"`` or ``"<name> y"`` (an arm's base).

    Examples
    --------
    >>> position("base", [50, np.int64(10)])
    (50.0, 10.0)
    >>> position("base", (0, -1e10))
    Traceback (most recent call last):
    ...
    ValueError: base y must be a finite number in [-1e+09, 1e+09], got -10000000000.0
    """
    x, y = pair(name, value)
    for axis, c in (("x", x), ("y", y)):
        number(f"{name} {axis}", c, low=-MAX_COORDINATE, high=MAX_COORDINATE)
    return x, y


def _shaped(
    name: str, value: Any, rule: str, fits: Callable[[tuple[int, ...]], bool]
) -> NDArray[np.float64]:
    """A fresh finite float array whose shape ``fits``, or the error naming ``name``."""
    arr = _float_array(name, value, rule)
    if not fits(arr.shape):
        raise ValueError(f"{name} must be {rule}, got shape {arr.shape}")
    _finite(name, arr, rule, value)
    return arr


def configuration(name: str, value: Any) -> NDArray[np.float64]:
    """``value`` as a fresh finite float array of shape ``(2,)``: ``(alpha, beta)`` radians.

    Examples
    --------
    >>> configuration("start", (0, 1.5)).tolist()
    [0.0, 1.5]
    >>> configuration("q", [np.inf, 0])  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    ValueError: q must be a finite configuration (alpha, beta) in radians, shape (2,); it ...
    """
    rule = "a finite configuration (alpha, beta) in radians, shape (2,)"
    _no_bool_items(name, value, rule)
    return _shaped(name, value, rule, lambda shape: shape == (2,))


def configurations(name: str, value: Any, *, joints: int = 2) -> NDArray[np.float64]:
    """``value`` as a fresh finite float array of shape ``(..., joints)`` (any leading shape).

    ``joints=3`` takes the three-link arm's configurations ``(q1, q2, q3)``.

    Examples
    --------
    >>> configurations("q", [[0, 1], [2, 3]]).shape
    (2, 2)
    >>> configurations("q", [1, 2, 3])  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    ValueError: q must be finite configurations (alpha, beta) in radians, shape (..., 2), got ...
    >>> configurations("q", [float("nan"), 0, 0], joints=3)  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    ValueError: q must be finite configurations (q1, q2, q3) in radians, shape (..., 3); it ...
    """
    names = (
        "(alpha, beta)"
        if joints == 2
        else "(" + ", ".join(f"q{k + 1}" for k in range(joints)) + ")"
    )
    rule = f"finite configurations {names} in radians, shape (..., {joints})"
    return _shaped(name, value, rule, lambda shape: shape[-1:] == (joints,))


def path(name: str, value: Any, *, joints: int | None = 2) -> NDArray[np.float64]:
    """``value`` as a fresh finite float array of shape ``(M, joints)`` with ``M >= 1``.

    ``joints=None`` takes a path of any number of joints, ``(M, k)`` with ``k >= 1`` (the
    three-link arm's paths, for instance).

    Examples
    --------
    >>> path("path", [[0, 0], [0.1, 0]]).shape
    (2, 2)
    >>> path("path", np.zeros((4, 3)), joints=None).shape
    (4, 3)
    >>> path("path", np.zeros((0, 2)))  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    ValueError: path must be a path of finite configurations, shape (M, 2) with M >= 1, got ...
    """
    k = "k" if joints is None else str(joints)
    rule = f"a path of finite configurations, shape (M, {k}) with M >= 1"

    def fits(shape: tuple[int, ...]) -> bool:
        return (
            len(shape) == 2
            and shape[0] >= 1
            and (shape[1] >= 1 if joints is None else shape[1] == joints)
        )

    return _shaped(name, value, rule, fits)


def readonly(array: Any) -> NDArray[Any]:
    """A read-only copy of ``array`` that cannot be made writeable again.

    The copy's memory is an immutable ``bytes`` object, so an in-place write (``a *= 2``)
    raises ``ValueError`` and so does ``a.flags.writeable = True``: an array a shared object
    hands out stays what it was for every later caller.

    Examples
    --------
    >>> a = readonly(np.arange(3.0))
    >>> a *= 2
    Traceback (most recent call last):
    ...
    ValueError: output array is read-only
    >>> a.flags.writeable = True
    Traceback (most recent call last):
    ...
    ValueError: cannot set WRITEABLE flag to True of this array
    """
    arr = np.asarray(array)
    out = np.frombuffer(np.ascontiguousarray(arr).tobytes(), dtype=arr.dtype)
    return out.reshape(arr.shape)


def function(name: str, value: Any, what: str = "a function") -> Callable[..., Any]:
    """``value`` if it can be called, else a ``TypeError`` naming ``name``.

    Examples
    --------
    >>> function("test", len) is len
    True
    >>> function("test", None, "a collision test q -> bools")
    Traceback (most recent call last):
    ...
    TypeError: test must be a collision test q -> bools, got NoneType None
    """
    if not callable(value):
        raise TypeError(f"{name} must be {what}, got {_type_name(value)} {_show(value)}")
    return value


def cell(name: str, value: Any, shape: tuple[int, ...]) -> tuple[int, ...]:
    """``value`` as a tuple of in-range integer indices into a grid of ``shape``.

    Python and numpy integers (0-d integer arrays too) are indices; a float (even ``0.0``),
    a bool or a string is a ``TypeError``, never truncated or taken as 0 and 1.

    Examples
    --------
    >>> cell("goal", (1, np.int64(2)), (3, 4))
    (1, 2)
    >>> cell("goal", (0.9, 0), (3, 4))
    Traceback (most recent call last):
    ...
    TypeError: goal must hold integer cell indices, got (0.9, 0)
    >>> cell("goal", (3, 0), (3, 4))
    Traceback (most recent call last):
    ...
    ValueError: goal (3, 0) is outside the grid of shape (3, 4)
    """
    if isinstance(value, (str, bytes, dict, set)):
        raise TypeError(f"{name} must be a tuple of {len(shape)} cell indices, got {value!r}")
    try:
        items = tuple(value)
    except TypeError:
        raise TypeError(
            f"{name} must be a tuple of {len(shape)} cell indices, got {value!r}"
        ) from None
    if len(items) != len(shape):
        raise ValueError(
            f"{name} must have {len(shape)} indices for a grid of shape {shape}, got {value!r}"
        )
    out = []
    for k in items:
        whole = isinstance(k, (int, np.integer)) or (
            isinstance(k, np.ndarray) and k.ndim == 0 and k.dtype.kind in "iu"
        )
        if _is_bool(k) or not whole:
            raise TypeError(f"{name} must hold integer cell indices, got {value!r}")
        out.append(operator.index(k))
    if any(not 0 <= k < s for k, s in zip(out, shape)):
        raise ValueError(f"{name} {tuple(out)} is outside the grid of shape {shape}")
    return tuple(out)


def step_counts(
    name: str, spans: NDArray[np.float64], max_step_deg: float, *, limit: int = MAX_DENSE_CHECKS
) -> NDArray[np.int64]:
    """Sub-steps of each segment of a dense check; a check past ``limit`` tests is refused.

    The one home of the step-count rule of every dense segment check: a segment whose
    largest joint change is ``span`` radians is cut into ``ceil(span / step)`` equal
    sub-steps (at least 1), ``step = radians(max_step_deg)``, and tested at its
    ``steps + 1`` points. The count is made in floats, so a tiny step can never wrap an
    integer round to a small count (which passed colliding segments); a request for more
    than ``limit`` points in all is a ``ValueError`` naming ``name``, never cut short.

    Parameters
    ----------
    name : str
        The step argument's name, said in the message (``"max_step_deg"``).
    spans : ndarray, shape (E,)
        Each segment's largest joint change, radians, finite and ``>= 0``.
    max_step_deg : float
        The validated step, degrees, ``> 0``.
    limit : int
        The most points one check may test.

    Returns
    -------
    ndarray of int64, shape (E,)

    Examples
    --------
    >>> step_counts("max_step_deg", np.radians([1.0, 0.0, 0.1]), 0.25).tolist()
    [4, 1, 1]
    >>> step_counts("max_step_deg", np.radians([90.0]), 1e-20)  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    ValueError: max_step_deg=1e-20 would test 9e+21 configurations (the limit is 50,000,000); ...
    """
    with np.errstate(over="ignore", divide="ignore", invalid="ignore"):
        counts_f = np.ceil(np.asarray(spans, dtype=float) / np.radians(max_step_deg))
    counts_f = np.where(np.isnan(counts_f), 0.0, counts_f)  # a zero-length segment
    total_f = float(np.sum(np.maximum(counts_f, 1.0) + 1.0))
    if not total_f <= limit:
        raise ValueError(
            f"{name}={max_step_deg:g} would test {total_f:,.3g} configurations (the limit is "
            f"{limit:,}); use a larger {name}"
        )
    return np.maximum(counts_f.astype(np.int64), 1)


# -- the memory budget: a setting, in course_lib._budget; its names stay importable here ---------

from ._budget import MemoryBudgetError, check_memory, memory_budget, set_memory_budget  # noqa: E402
