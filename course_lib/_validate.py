"""One check for the numbers every public function takes (private to course_lib)."""

from __future__ import annotations

import math
from typing import Any


def number(
    name: str,
    value: Any,
    *,
    low: float | None = None,
    strict: bool = False,
    high: float | None = None,
    unit: str = "",
) -> float:
    """``value`` as a finite float, or a ``ValueError`` that names it and the allowed range.

    ``low`` is a lower bound (excluded when ``strict``), ``high`` an upper bound (included);
    ``unit`` is said in the message ("radians", "degrees", ...).

    Examples
    --------
    >>> number("step", "0.5", low=0, strict=True)
    0.5
    >>> number("step", 0, low=0, strict=True, unit="radians")
    Traceback (most recent call last):
    ...
    ValueError: step must be a finite number > 0 (radians), got 0
    """
    rule = "a finite number"
    if low is not None and high is not None:
        rule += f" in {'(' if strict else '['}{low:g}, {high:g}]"
    elif low is not None:
        rule += f" {'>' if strict else '>='} {low:g}"
    if unit:
        rule += f" ({unit})"
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be {rule}, got {value!r}") from None
    bad = (
        not math.isfinite(v)
        or (low is not None and (v <= low if strict else v < low))
        or (high is not None and v > high)
    )
    if bad:
        raise ValueError(f"{name} must be {rule}, got {value!r}")
    return v
