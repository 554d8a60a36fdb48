"""Constants shared by several modules of course_lib (private; import from here, never redefine).

Examples
--------
>>> from course_lib._constants import TWO_PI, ELBOWS, AGGREGATES
>>> round(TWO_PI, 6), ELBOWS, AGGREGATES
(6.283185, ('up', 'down'), ('max', 'sum'))
"""

from __future__ import annotations

import math

__all__ = [
    "TWO_PI",
    "ELBOWS",
    "AGGREGATES",
    "DEFAULT_MEMORY_BUDGET_MIB",
    "MIB",
]

#: One full turn of a joint, radians.
TWO_PI: float = 2.0 * math.pi

#: The two inverse-kinematics branches, as ``elbow=`` takes them.
ELBOWS: tuple[str, str] = ("up", "down")

#: How a potential field combines its repulsive terms.
AGGREGATES: tuple[str, str] = ("max", "sum")

#: Bytes in a mebibyte.
MIB: int = 2**20

#: The default memory budget of one grid-sized computation, MiB. A Binder kernel has about
#: 2 GB; one computation at 512 MiB leaves room for the notebook, its figures and a second
#: object alive at the same time.
DEFAULT_MEMORY_BUDGET_MIB: float = 512.0
