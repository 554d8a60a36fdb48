"""Drawing the arm, its workspace, the C-space, potential fields, wave-fronts and paths.

matplotlib only. Every ``draw_*`` function takes ``ax=None`` (a new figure is made only
then), never calls ``plt.show()``, and returns the artists it drew. Positions come from
:meth:`Arm.forward` and obstacle shapes from the :mod:`course_lib.geometry` objects, so what is
drawn is exactly what the collision test checks. A wrong kind of argument (``None`` for a
C-space, say) is a ``TypeError`` that names the argument.

Angles are radians in the library; the C-space plots show degrees (converted here, at the
edge), with ``alpha`` on the horizontal axis and ``beta`` on the vertical one.

The drawers live in four modules, all re-exported here (``plotting.draw_x`` works for each):

* :mod:`.workspace`: the room and the arm (``draw_workspace``, ``draw_obstacles``,
  ``draw_arm``, ``arm_xy``);
* :mod:`.cspace`: over the C-space (``draw_cspace``, ``draw_occupied``, ``mark_configs``,
  ``draw_wavefront``, ``wavefront_layers``, ``draw_basin_map``);
* :mod:`.field`: potential fields (``draw_field``, ``clip_potential``);
* :mod:`.paths`: paths and their lengths (``draw_path``, ``path_deg_for_plot``,
  ``draw_path_workspace``, ``animate_path``, ``draw_length_bars``).

The figures of notebook 08 (the three-link arm, its C-space slices, roadmaps, wave
contours) are in :mod:`.three_link` (``plotting.three_link.draw_x``), not re-exported here.
"""

from __future__ import annotations

from ._style import (
    ALPHA_LABEL,
    ARM_COLOR,
    BASIN_COLORS,
    BETA_LABEL,
    CSPACE_CMAP,
    FREE_COLOR,
    GOAL_COLOR,
    OCCUPIED_COLOR,
    PATH_COLOR,
    START_COLOR,
    WAVE_OBSTACLE_COLOR,
    WAVE_UNREACHED_COLOR,
    X_LABEL,
    Y_LABEL,
)
from .cspace import (
    draw_basin_map,
    draw_cspace,
    draw_occupied,
    draw_wavefront,
    mark_configs,
    wavefront_layers,
    zoom_cspace,
)
from .field import clip_potential, draw_field
from .paths import (
    animate_path,
    draw_length_bars,
    draw_path,
    draw_path_workspace,
    path_deg_for_plot,
)
from .workspace import arm_xy, draw_arm, draw_obstacles, draw_workspace

__all__ = [
    "FREE_COLOR",
    "OCCUPIED_COLOR",
    "CSPACE_CMAP",
    "START_COLOR",
    "GOAL_COLOR",
    "WAVE_OBSTACLE_COLOR",
    "WAVE_UNREACHED_COLOR",
    "ARM_COLOR",
    "PATH_COLOR",
    "ALPHA_LABEL",
    "BETA_LABEL",
    "X_LABEL",
    "Y_LABEL",
    "draw_workspace",
    "draw_obstacles",
    "draw_arm",
    "arm_xy",
    "draw_cspace",
    "draw_occupied",
    "mark_configs",
    "draw_field",
    "clip_potential",
    "draw_basin_map",
    "BASIN_COLORS",
    "draw_wavefront",
    "zoom_cspace",
    "wavefront_layers",
    "draw_path",
    "path_deg_for_plot",
    "draw_path_workspace",
    "animate_path",
    "draw_length_bars",
]
