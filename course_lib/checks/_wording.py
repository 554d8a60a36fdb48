"""How a check's messages say things: numbers, vectors, angles, configurations, arms, and
what a student's function returned (the private half of :mod:`course_lib.checks.harness`,
which exports them).
"""

from __future__ import annotations

import math
import re
from typing import Any

import numpy as np

from ..kinematics import Arm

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
    >>> import numpy as np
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

    >>> import math
    >>> deg(math.pi / 6)
    '30°'
    """
    return f"{round(math.degrees(a), 6) + 0.0:.4g}°"


def config(q: Any) -> str:
    """A configuration in radians and degrees.

    >>> import math
    >>> config([0, math.pi / 2])
    '(alpha, beta) = (0, 1.571) rad = (0°, 90°)'
    """
    a, b = (float(c) for c in np.ravel(q))
    return f"(alpha, beta) = ({num(a)}, {num(b)}) rad = ({deg(a)}, {deg(b)})"


def arm_text(arm: Arm) -> str:
    """An arm as a message names it.

    >>> from course_lib.kinematics import Arm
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
