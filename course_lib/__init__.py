"""course_lib: the helper library of the two-link arm motion-planning course.

Angles are radians everywhere; ``alpha`` is link 1 from the +x axis and ``beta`` is link 2
turned clockwise from link 1 (see the README). Every public name, with its signature and
summary, is listed in ``docs/api.md``, generated from the docstrings by
``python -m course_lib._apidoc``.
"""

from . import _backend
from ._budget import (
    MemoryBudgetError,
    cache_budget,
    memory_budget,
    set_cache_budget,
    set_memory_budget,
)
from .cspace import CSpace, build_cspace
from .descent import DescentOptions, basin_map, descent_outcomes, gradient_descent
from .geometry import Circle, Rectangle, Workspace
from .kinematics import Arm, UnreachableError
from .potential import PotentialField
from .result import PlanResult
from .wavefront import first_collision, wave_labels, wave_path, wavefront, wavefront_path

__all__ = [
    "Arm",
    "UnreachableError",
    "Circle",
    "Rectangle",
    "Workspace",
    "CSpace",
    "build_cspace",
    "PlanResult",
    # planners
    "PotentialField",
    "gradient_descent",
    "DescentOptions",
    "descent_outcomes",
    "basin_map",
    "wavefront",
    "wavefront_path",
    "wave_labels",
    "wave_path",
    "first_collision",
    # memory: every grid-sized computation is refused beyond this budget, and the caches of
    # C-spaces and fields are kept within theirs
    "MemoryBudgetError",
    "memory_budget",
    "set_memory_budget",
    "cache_budget",
    "set_cache_budget",
]

__version__ = "0.1.0"

# In a Jupyter kernel that MPLBACKEND=Agg (or another non-interactive backend) put on a backend
# that shows nothing, show the figures inline (see course_lib/_backend.py).
_backend.use_inline_in_kernel()
