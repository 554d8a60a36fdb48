"""Interactive explorers for the notebooks: sliders and the mouse over the maths and the
drawers.

Each builder returns an :class:`Explorer`, an ``ipywidgets.VBox`` holding the controls, a
status line and the figure as an image. Show one by making it the last expression of a
cell (or ``display(w)``)::

    from course_lib import widgets
    widgets.descent_explorer()

Every explorer builds its figure once; a change of a control recomputes what depends on it,
updates the existing artists (``set_data``, image ``set_data``, or removing and redrawing
just the changed layer) and renders that same figure to a JPEG sent to an
``ipywidgets.Image`` (binary, no base64). The drawing is the explorer's compositor's
(``course_lib/widgets/_compositor.py``): it caches the axes and the slowly changing layers
and redraws only what changed. The figure is not a pyplot figure, so the notebook never
shows it a second time as a still image, and the explorer works the same in a kernel and
headless (tests, benchmarks).

Sliders show degrees and workspace units; angles are converted to radians here, at the
edge. Sliders follow a drag (``continuous_update``): the front end sends the next value
only when the kernel has answered the last, so the latest value wins and nothing queues.
With ipyevents installed, the figure answers the mouse too (pointer positions are mapped
to data by the figure's own transforms, :func:`pixel_to_data`): the arm's tip, the
obstacles, the pose in the C-space, the planners' start and goal. A combination with no
answer (an unreachable target, a start in collision, a zero link length, a goal the wave
never reaches, a value that is not a number) is reported in one sentence on the status
line and the next good value recovers; nothing raises into the notebook.

Everything the mouse does has a control that does the same, so the keyboard alone (Tab to a
control, the arrow keys on a slider, Enter on a button) drives every explorer: the pose
sliders for a click in the C-space, the obstacle sliders for a drag of an obstacle or its
edge, the start and goal sliders and elbows for a click in either view, and the arm
explorer's "move the tip to the target" button for a drag of the tip. Every control has a
visible label. The status line says in words what the figure shows: the pose in degrees,
the tip's position and whether the arm collides; for the planners the outcome, the path's
length and the poses it joins. It holds no timings, so it is the same on every run.

For tests and scripts: ``w.controls`` maps names to the control widgets (setting a
``value`` runs the update; ``w.set_values(...)`` sets several with one update; being a call
from code, it raises a ``TypeError`` or ``ValueError`` naming the control for an unknown
name or a value of the wrong kind, before changing anything, while a value of the right
kind with no answer goes to the status line as from a widget),
``w.update()`` recomputes and redraws, ``w.click(ax, x, y)`` and ``w.drag(ax, points)``
act as the mouse would, ``w.message`` is the status text, ``w.ok`` says whether the current
values have an answer, and ``w.fig`` is the (one) figure.

New explorers subclass :class:`Explorer`: build the controls and the figure, call
``super().__init__(controls, fig, columns=..., dynamic=...)`` and ``self.update()``, and
implement ``_compute() -> str`` (raise :class:`Problem` with a sentence when the values
have no answer) and, for the mouse, ``on_pointer(kind, ax, x, y)``.
"""

from ._base import DPI, Explorer, Problem, data_to_pixel, pixel_to_data
from .arm import arm_explorer
from .cspace import cspace_explorer
from .field import field_explorer
from .planners import descent_explorer, wavefront_explorer
from .roadmap import roadmap_explorer

__all__ = [
    "DPI",
    "Explorer",
    "Problem",
    "arm_explorer",
    "cspace_explorer",
    "data_to_pixel",
    "descent_explorer",
    "field_explorer",
    "pixel_to_data",
    "roadmap_explorer",
    "wavefront_explorer",
]
