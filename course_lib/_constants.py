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
    "CONTACT_RTOL",
    "MAX_COORDINATE",
    "MAX_DENSE_CHECKS",
    "MAX_GRID_NDIM",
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

#: Exact contact rule. Every shape is closed (touching collides) and the workspace box is
#: closed (lying on a wall is inside); a contact that is exact in real numbers must not be
#: decided by round-off, which differs between the grid builder and the pointwise test. So
#: every shape is widened by ``CONTACT_RTOL`` times its scale (``max(1, |coordinates|)``),
#: 1e-10 units in the course's 100-unit workspace: a thousand times the round-off of the
#: link positions (about 1e-13) and far below anything drawn, planned or typed.
CONTACT_RTOL: float = 1e-12

#: The largest coordinate, length or radius (workspace units) the geometry accepts: squares
#: of larger values lose every digit of a unit-sized distance, and overflow past 1e154.
MAX_COORDINATE: float = 1e9

#: The most configurations one dense segment check (``first_collision``, ``segments_clear``)
#: agrees to test. Memory is bounded by testing in blocks, but a tiny ``max_step_deg`` would
#: otherwise run for hours; such a request is refused, never cut short.
MAX_DENSE_CHECKS: int = 50_000_000

#: The most axes a grid planner's grid may have: its ``3**ndim - 1`` Moore steps are listed
#: one by one (59,048 at 10 axes; 25 axes would be 8.5e11 and never finish).
MAX_GRID_NDIM: int = 10
