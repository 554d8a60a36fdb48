"""Exercise checks: tell a student at once whether an answer is right and, if not, what is wrong.

Every exercise of notebooks 01-08 is a code cell in which the student writes one function,
followed by a check cell that hands that function (not its result) to the matching check::

    from course_lib import checks

    checks.check_forward(forward)

A check calls the student's function on fixed and seeded random inputs and judges the
answers by properties where it can (the tip agrees with :meth:`Arm.forward`, the inverse
kinematics round-trips, every labelled wave-front cell has a neighbour exactly one lower, a
descent step is a unit step along the force). It returns a :class:`CheckResult`, shown in a
notebook as a coloured box and as plain text elsewhere, in one of three states:

``"passed"``
    "Correct: ..." in one short line.
``"failed"``
    One or two sentences: the input that failed, what was expected and what came back,
    with a hint when the answer matches a known slip (``alpha + beta`` for ``alpha - beta``,
    the stray 1/2 of the notes' repulsive force, four neighbours instead of eight, ...).
``"todo"``
    The function still raises ``NotImplementedError`` (the stub of a student version):
    "not attempted yet".

A check never shows a traceback from inside ``course_lib``: an exception raised by the
student's code (``sys.exit()`` included) becomes a one-sentence message naming its type and
the input that caused it; the calls of one check together may take :data:`TIME_LIMIT`
seconds, after which the student's code is stopped in a way a bare ``except:`` cannot
swallow (Kernel > Interrupt stops it the same way); what it prints or warns is shown inside
the verdict, never on the cell's error stream. In a notebook the verdict is *displayed*
(``display_data``), so a check cell has no value that nbgrader would try to read as a score.
Everything is deterministic (fixed seeds, no timings, no memory addresses), so a check's
output can be compared by nbval.

Autograding
-----------
Outside a grader a check never raises, so a student version runs top to bottom with every
check saying "not attempted yet". Under ``nbgrader autograde`` and ``nbgrader validate``
the checks are strict by themselves: every check that does not pass raises
:class:`CheckFailed` (an ``AssertionError`` whose IPython traceback is just the message), so
its cell earns no points. For other graders set ``COURSE_CHECKS_STRICT=1`` in the grader's
environment (``0`` turns strictness off). The mode is read from the environment the kernel
*started* with, so student code cannot switch it; see :mod:`course_lib.checks.harness`, which
also shows how to write a new check. ``result.assert_passed()`` raises for one result in any
mode. Under a grader each check runs in a clean worker process
(:mod:`course_lib.checks._worker`), out of reach of the answer cells before it, and
:mod:`course_lib.audit` (``course-audit``, an nbgrader preprocessor) reads the answer cells
for what only the kernel sees.

The exercises, per notebook and from easy to hard, are listed in :data:`EXERCISES`; the
check of exercise ``name`` is ``check_<name>``.

Examples
--------
>>> def forward(arm, alpha, beta):
...     raise NotImplementedError()
>>> result = check_forward(forward)
>>> result.state, result.label
('todo', 'Not attempted yet')
>>> import numpy as np
>>> def forward(arm, alpha, beta):
...     elbow = np.asarray(arm.base) + arm.l1 * np.stack([np.cos(alpha), np.sin(alpha)], -1)
...     turn = np.stack([np.cos(alpha - beta), np.sin(alpha - beta)], -1)
...     return elbow, elbow + arm.l2 * turn
>>> check_forward(forward).passed
True
"""

from __future__ import annotations

from .harness import STRICT_ENV, TIME_LIMIT, CheckFailed, CheckResult
from .nb01_kinematics import (
    check_forward,
    check_ik_up,
    check_reachable,
)
from .nb02_configuration_space import (
    check_arm_collides,
    check_coarse_cspace,
    check_segment_hits_circle,
)
from .nb03_potential_fields import (
    check_attractive_force,
    check_repulsive_force,
    check_repulsive_potential,
)
from .nb04_gradient_descent import (
    check_descend,
    check_descent_step,
    check_is_local_minimum,
)
from .nb05_local_minima import check_find_trap, check_grid_local_minima
from .nb06_wavefront import (
    HAND_WAVE_GOAL,
    HAND_WAVE_OCCUPIED,
    check_descend_wave,
    check_hand_wave,
    check_label_wavefront,
)
from .nb07_comparing_planners import (
    check_better_planner,
    check_path_length_joint,
    check_path_length_workspace,
)
from .nb08_beyond import check_edge_free, check_relax, check_shortcut_step

__all__ = [
    "CheckResult",
    "CheckFailed",
    "EXERCISES",
    "TIME_LIMIT",
    "STRICT_ENV",
    "HAND_WAVE_OCCUPIED",
    "HAND_WAVE_GOAL",
    "check_forward",
    "check_reachable",
    "check_ik_up",
    "check_segment_hits_circle",
    "check_arm_collides",
    "check_coarse_cspace",
    "check_attractive_force",
    "check_repulsive_potential",
    "check_repulsive_force",
    "check_descent_step",
    "check_is_local_minimum",
    "check_descend",
    "check_grid_local_minima",
    "check_find_trap",
    "check_hand_wave",
    "check_label_wavefront",
    "check_descend_wave",
    "check_path_length_joint",
    "check_path_length_workspace",
    "check_better_planner",
    "check_shortcut_step",
    "check_edge_free",
    "check_relax",
]

#: The exercises of each notebook, easy to hard; ``check_<name>`` checks exercise ``name``.
EXERCISES: dict[str, tuple[str, ...]] = {
    "01_kinematics": ("forward", "reachable", "ik_up"),
    "02_configuration_space": ("segment_hits_circle", "arm_collides", "coarse_cspace"),
    "03_potential_fields": ("attractive_force", "repulsive_potential", "repulsive_force"),
    "04_gradient_descent": ("descent_step", "is_local_minimum", "descend"),
    "05_local_minima": ("grid_local_minima", "find_trap"),
    "06_wavefront": ("hand_wave", "label_wavefront", "descend_wave"),
    "07_comparing_planners": ("path_length_joint", "path_length_workspace", "better_planner"),
    "08_beyond_the_grid": ("shortcut_step", "edge_free", "relax"),
}
