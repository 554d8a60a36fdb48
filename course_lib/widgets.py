"""Interactive explorers for the notebooks: sliders over the maths and the drawers.

Each builder returns an :class:`Explorer`, an ``ipywidgets.VBox`` holding the controls, a
status line and an ``Output`` with the figure. Show one by making it the last expression of
a cell (or ``display(w)``)::

    from course_lib import widgets
    widgets.descent_explorer()

Every explorer builds its figure once; a change of a control recomputes what depends on it,
updates the existing artists (``set_data``, image ``set_data``, or removing and redrawing
just the changed layer) and renders that same figure to a PNG in the ``Output``. The figure
is not a pyplot figure, so the notebook never shows it a second time as a still image, and
the explorer works the same in a kernel and headless (tests, benchmarks).

Sliders show degrees and workspace units; angles are converted to radians here, at the
edge. Controls that trigger heavy work (a C-space, a field, a descent) update on release
(``continuous_update=False``). A combination with no answer (an unreachable target, a start
in collision, a zero link length, a goal the wave never reaches) is reported in one sentence
on the status line and the next good value recovers.

For tests and scripts: ``w.controls`` maps names to the control widgets (setting a
``value`` runs the update), ``w.update()`` recomputes and redraws, ``w.message`` is the
status text, ``w.ok`` says whether the current values have an answer, and ``w.fig`` is the
(one) figure.
"""

from __future__ import annotations

import base64
import html
import io
from collections.abc import Sequence

import ipywidgets as W
import numpy as np
import PIL.Image
from matplotlib import colors
from matplotlib.artist import Artist
from matplotlib.axes import Axes
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.cm import ScalarMappable
from matplotlib.figure import Figure
from matplotlib.layout_engine import PlaceHolderLayoutEngine
from matplotlib.patches import Circle as CirclePatch

from . import plotting as P
from . import scenarios
from .cspace import CSpace, build_cspace, collides
from .descent import gradient_descent
from .geometry import Circle, Workspace
from .kinematics import Arm, UnreachableError
from .wavefront import check_path, wavefront, wavefront_path

__all__ = [
    "Explorer",
    "arm_explorer",
    "cspace_explorer",
    "field_explorer",
    "descent_explorer",
    "wavefront_explorer",
]

#: Figure resolution of the explorers (dots per inch); lower renders faster.
DPI = 80

_PROBLEM_STYLE = "color:#b00020"
_LABEL_WIDTH = "9em"
_CONTROL_WIDTH = "25em"


class Problem(ValueError):
    """A combination of control values that has no answer; its message is one sentence."""


def _deg(x: float) -> float:
    return float(np.degrees(x) % 360.0)


def _slider(
    description: str,
    value: float,
    lo: float,
    hi: float,
    step: float,
    *,
    continuous: bool = False,
    fmt: str = ".0f",
) -> W.FloatSlider:
    return W.FloatSlider(
        value=float(np.clip(value, lo, hi)),
        min=lo,
        max=hi,
        step=step,
        description=description,
        continuous_update=continuous,
        readout_format=fmt,
        style={"description_width": _LABEL_WIDTH},
        layout=W.Layout(width=_CONTROL_WIDTH),
    )


def _toggle(description: str, options: list[str], value: str) -> W.ToggleButtons:
    return W.ToggleButtons(
        options=options,
        value=value,
        description=description,
        style={"description_width": _LABEL_WIDTH, "button_width": "5em"},
    )


def _checkbox(description: str, value: bool) -> W.Checkbox:
    return W.Checkbox(value=bool(value), description=description, indent=False)


def _new_figure(width: float, height: float) -> Figure:
    fig = Figure(figsize=(width, height), dpi=DPI, layout="constrained")
    FigureCanvasAgg(fig)
    return fig


def _sentence(exc: BaseException) -> str:
    """The first sentence of an exception message, ending in a full stop."""
    text = str(exc).strip() or type(exc).__name__
    text = text[0].upper() + text[1:]
    return text if text.endswith((".", "!", "?")) else text + "."


class Explorer(W.VBox):
    """An explorer: controls, a status line and the figure in an ``Output``.

    Attributes
    ----------
    controls : dict of str to widget
        The controls by name (``sliders`` is the same dict); setting a control's ``value``
        recomputes and redraws.
    status : ipywidgets.HTML
        One line: what the current values give, or why they give nothing.
    out : ipywidgets.Output
        Holds the rendered figure.
    fig : matplotlib.figure.Figure
        The explorer's one figure; updated in place, never replaced.
    message : str
        The status line as plain text.
    ok : bool
        False when the current values have no answer (the message says why).
    """

    def __init__(
        self,
        controls: dict[str, W.Widget],
        fig: Figure,
        columns: Sequence[Sequence[str]] | None = None,
        dynamic: Sequence[Artist] = (),
    ) -> None:
        self.controls = dict(controls)
        self.sliders = self.controls
        self.fig = fig
        self.status = W.HTML(layout=W.Layout(min_height="1.6em"))
        self.out = W.Output()
        self.message = ""
        self.ok = True
        self._dynamic: list[Artist] = []
        self._layers: list[Artist] = []
        self._frame = None
        self._layer_cache = None
        self.animate(*dynamic)
        widgets = list(self.controls.values())
        if columns is None:
            columns = [list(self.controls)]
        placed = [name for col in columns for name in col]
        if sorted(placed) != sorted(self.controls):
            raise ValueError(f"columns {columns!r} must place each control once")
        boxes = [W.VBox([self.controls[name] for name in col]) for col in columns]
        super().__init__([W.HBox(boxes), self.status, self.out])
        for w in widgets:
            w.observe(self._changed, names="value")

    def _changed(self, change: dict) -> None:
        self.update()

    def value(self, name: str):
        """The current value of control ``name``."""
        return self.controls[name].value

    def animate(self, *artists: Artist) -> None:
        """Mark artists that change on (almost) every update (lines, markers): they are
        drawn over a cached picture of the rest, so a change that moves only them is cheap."""
        for a in artists:
            a.set_animated(True)
            self._dynamic.append(a)

    def layer(self, *artists: Artist) -> None:
        """Mark artists that change now and then (an image, contours, a whole 3-D axes, a
        colour bar's axes): after :meth:`invalidate` they are drawn again over the cached
        frame (axes, ticks, labels), the slow part of a full draw."""
        for a in artists:
            a.set_animated(True)
            self._layers.append(a)

    def forget(self, *artists: Artist) -> None:
        """Stop tracking artists given to :meth:`animate` or :meth:`layer` (before removing
        them from the figure)."""
        for a in artists:
            for group in (self._dynamic, self._layers):
                if a in group:
                    group.remove(a)

    def invalidate(self, *, frame: bool = False) -> None:
        """Say that a layer changed (or, with ``frame=True``, anything else: axis limits,
        ticks, titles): the next render draws the layers (or everything) again."""
        self._layer_cache = None
        if frame:
            self._frame = None

    def draw(self) -> None:
        """Redraw the figure on its Agg canvas, from the caches where they are still valid:
        frame (everything not animated), then layers, then the animated artists."""
        canvas = self.fig.canvas
        if self._frame is None:
            canvas.draw()  # everything but the layers and the animated artists
            engine = self.fig.get_layout_engine()
            if engine is not None and not isinstance(engine, PlaceHolderLayoutEngine):
                # lay out once, then keep the positions: a layout pass per change is slow
                self.fig.set_layout_engine("none")
            self._frame = canvas.copy_from_bbox(self.fig.bbox)
            self._layer_cache = None
        if self._layer_cache is None:
            canvas.restore_region(self._frame)
            if self._layers:
                axes = []
                for a in self._layers:
                    self.fig.draw_artist(a)
                    if not isinstance(a, Axes) and a.axes is not None and a.axes not in axes:
                        axes.append(a.axes)
                for ax in axes:  # the frame's spines go over an image that reaches them
                    for spine in ax.spines.values():
                        self.fig.draw_artist(spine)
            self._layer_cache = canvas.copy_from_bbox(self.fig.bbox)
        else:
            canvas.restore_region(self._layer_cache)
        for a in self._dynamic:
            self.fig.draw_artist(a)

    def lay_out(self) -> None:
        """Lay the figure out now (constrained layout), then fix the positions.

        Called before the first update by explorers whose tick labels change later: they
        first set their widest plausible values (a colour bar's range, say), so the layout
        leaves room for them, and no later change runs a layout pass."""
        engine = self.fig.get_layout_engine()
        if engine is not None and not isinstance(engine, PlaceHolderLayoutEngine):
            self.fig.canvas.draw()
            self.fig.set_layout_engine("none")
        self.invalidate(frame=True)

    def png(self) -> bytes:
        """The figure as it is now, as PNG bytes (after :meth:`draw`)."""
        canvas = self.fig.canvas
        img = PIL.Image.frombuffer(
            "RGBA", canvas.get_width_height(), canvas.buffer_rgba(), "raw", "RGBA", 0, 1
        ).convert("RGB")  # opaque figure: a smaller PNG, faster to encode and to send
        buf = io.BytesIO()
        img.save(buf, format="png", compress_level=1)
        return buf.getvalue()

    def render(self) -> None:
        """Draw the figure and show it (as a PNG) in the ``Output``, replacing the last one."""
        self.draw()
        png = base64.b64encode(self.png()).decode("ascii")
        self.out.outputs = (
            {
                "output_type": "display_data",
                "data": {"image/png": png, "text/plain": f"<figure: {self.message}>"},
                "metadata": {},
            },
        )

    def _compute(self) -> str:  # pragma: no cover - every explorer overrides it
        raise NotImplementedError

    def update(self) -> None:
        """Recompute from the current control values, update the artists and redraw."""
        try:
            text = self._compute()
            ok = True
        except Problem as exc:
            text, ok = str(exc), False
        except ValueError as exc:
            text, ok = _sentence(exc), False
        except Exception as exc:  # a bug: say so on the status line, keep the widget alive
            text, ok = f"Unexpected error ({type(exc).__name__}: {exc}).", False
        self.ok = ok
        self.message = text
        body = html.escape(text)
        self.status.value = body if ok else f'<span style="{_PROBLEM_STYLE}">{body}</span>'
        self.render()


# --------------------------------------------------------------------------- arm


class _ArmExplorer(Explorer):
    def __init__(self, arm: Arm, workspace: Workspace, pose: tuple[float, float], target):
        self.base = arm.base
        self.workspace = workspace
        xmin, xmax, ymin, ymax = workspace.bounds
        span = max(xmax - xmin, ymax - ymin)
        top = float(np.ceil(max(span, arm.l1, arm.l2)))
        controls = {
            "alpha_deg": _slider("alpha (deg)", _deg(pose[0]), 0, 360, 1, continuous=True),
            "beta_deg": _slider("beta (deg)", _deg(pose[1]), 0, 360, 1, continuous=True),
            "l1": _slider("l1", arm.l1, 0, top, 0.5, continuous=True, fmt=".1f"),
            "l2": _slider("l2", arm.l2, 0, top, 0.5, continuous=True, fmt=".1f"),
            "x": _slider("target x", target[0], xmin, xmax, 0.5, continuous=True, fmt=".1f"),
            "y": _slider("target y", target[1], ymin, ymax, 0.5, continuous=True, fmt=".1f"),
        }
        fig = _new_figure(5.6, 5.2)
        ax = fig.add_subplot()
        P.draw_workspace(workspace, ax=ax, arm=arm, legend=False)
        self.reach = [
            CirclePatch(arm.base, r, fill=False, linestyle=":", edgecolor="0.55", zorder=1)
            for r in arm.reach
        ]
        for c in self.reach:
            ax.add_patch(c)
        self.reach[1].set_label("reach")
        (self.pose_line,) = P.draw_arm(arm, [0.0, 0.0], ax=ax, label="pose (alpha, beta)")
        (self.up_line,) = P.draw_arm(arm, [0.0, 0.0], ax=ax, color="C1", label="IK elbow up")
        (self.down_line,) = P.draw_arm(
            arm, [0.0, 0.0], ax=ax, color="C1", linestyle="--", label="IK elbow down"
        )
        (self.target,) = ax.plot([], [], "x", color="C3", markersize=10, mew=2, label="target")
        ax.legend(loc="upper right", fontsize="x-small", framealpha=0.85)
        dynamic = [*self.reach, self.pose_line, self.up_line, self.down_line, self.target]
        columns = [["alpha_deg", "beta_deg", "l1", "l2"], ["x", "y"]]
        super().__init__(controls, fig, columns=columns, dynamic=dynamic)
        self.update()

    def _compute(self) -> str:
        x, y = self.value("x"), self.value("y")
        self.target.set_data([x], [y])
        for line in (self.pose_line, self.up_line, self.down_line):
            line.set_visible(False)
        l1, l2 = self.value("l1"), self.value("l2")
        if l1 <= 0 or l2 <= 0:
            name = "l1" if l1 <= 0 else "l2"
            raise Problem(f"A link of length 0 is no link: make {name} positive.")
        arm = Arm(l1, l2, base=self.base)
        for c, r in zip(self.reach, arm.reach, strict=True):
            c.set_radius(r)
        a = np.radians(self.value("alpha_deg"))
        b = np.radians(self.value("beta_deg"))
        xy = P.arm_xy(arm, [a, b])
        self.pose_line.set_data(xy[:, 0], xy[:, 1])
        self.pose_line.set_visible(True)
        hit = bool(collides(arm, self.workspace, a, b))
        tip = f"Tip at ({xy[2, 0]:.1f}, {xy[2, 1]:.1f})" + (" (collides)" if hit else "")
        try:
            qu = np.array(arm.inverse(x, y, elbow="up"), dtype=float)
            qd = np.array(arm.inverse(x, y, elbow="down"), dtype=float)
        except UnreachableError:
            d = float(np.hypot(x - self.base[0], y - self.base[1]))
            lo, hi = arm.reach
            raise Problem(
                f"{tip}; target ({x:.1f}, {y:.1f}) is unreachable: it is {d:.1f} from the base "
                f"and this arm reaches only {lo:.1f} to {hi:.1f}."
            ) from None
        for line, q in ((self.up_line, qu), (self.down_line, qd)):
            xy = P.arm_xy(arm, q)
            line.set_data(xy[:, 0], xy[:, 1])
            line.set_visible(True)
        return (
            f"{tip}; target ({x:.1f}, {y:.1f}): elbow up (alpha, beta) = "
            f"({_deg(qu[0]):.1f}, {_deg(qu[1]):.1f}) deg, elbow down "
            f"({_deg(qd[0]):.1f}, {_deg(qd[1]):.1f}) deg."
        )


def arm_explorer(arm: Arm | None = None, workspace: Workspace | None = None) -> Explorer:
    """Joint sliders (forward kinematics) and a target point (both inverse solutions).

    Controls: ``alpha_deg``, ``beta_deg`` (degrees), ``l1``, ``l2``, target ``x``, ``y``
    (workspace units). The arm at ``(alpha, beta)`` is drawn in blue; the two solutions of
    ``arm.inverse`` for the target in orange, elbow up solid and elbow down dashed. A target
    outside the reachable annulus (dotted circles) or a zero link length is reported on the
    status line.

    Parameters
    ----------
    arm, workspace : optional
        Default: those of :data:`course_lib.scenarios.DEFAULT`.

    Returns
    -------
    Explorer

    Examples
    --------
    >>> w = arm_explorer()
    >>> w.controls["x"].value = 99.0
    >>> w.controls["y"].value = 99.0
    >>> w.ok, "unreachable" in w.message
    (False, True)
    """
    sc = scenarios.DEFAULT
    arm = sc.arm if arm is None else arm
    workspace = sc.workspace if workspace is None else workspace
    if arm == sc.arm:
        pose = tuple(float(v) for v in sc.start_q())
        target = sc.goal
    else:
        pose = (np.pi / 2, np.pi / 2)
        xmin, xmax, ymin, ymax = workspace.bounds
        target = ((xmin + xmax) / 2, (ymin + ymax) / 2)
    return _ArmExplorer(arm, workspace, pose, target)


# --------------------------------------------------------------------------- C-space


def _first_circle(workspace: Workspace) -> int | None:
    for k, ob in enumerate(workspace.obstacles):
        if isinstance(ob, Circle):
            return k
    return None


def _resolutions(default: float) -> list[float]:
    return sorted({4.0, 2.0, 1.0, float(default)}, reverse=True)


class _CSpaceExplorer(Explorer):
    def __init__(self, scenario: scenarios.Scenario):
        self.scenario = scenario
        arm, ws = scenario.arm, scenario.workspace
        xmin, xmax, ymin, ymax = ws.bounds
        k = _first_circle(ws)
        self.circle_index = k
        disc = ws.obstacles[k] if k is not None else Circle(((xmin + xmax) / 2, ymax / 2), 0.0)
        top = float(np.ceil(max(xmax - xmin, ymax - ymin)))
        q0 = scenario.start_q()
        controls = {
            "l1": _slider("l1", arm.l1, 0, top, 1, fmt=".1f"),
            "l2": _slider("l2", arm.l2, 0, top, 1, fmt=".1f"),
            "obstacle_x": _slider("obstacle x", disc.center[0], xmin, xmax, 1, fmt=".1f"),
            "obstacle_y": _slider("obstacle y", disc.center[1], ymin, ymax, 1, fmt=".1f"),
            "radius": _slider("radius", disc.radius, 0, top / 2, 0.5, fmt=".1f"),
            "resolution_deg": W.Dropdown(
                options=[(f"{r:g}", r) for r in _resolutions(scenario.resolution_deg)],
                value=float(scenario.resolution_deg),
                description="resolution (deg)",
                style={"description_width": _LABEL_WIDTH},
                layout=W.Layout(width=_CONTROL_WIDTH),
            ),
            "alpha_deg": _slider("pose alpha (deg)", _deg(q0[0]), 0, 360, 1, continuous=True),
            "beta_deg": _slider("pose beta (deg)", _deg(q0[1]), 0, 360, 1, continuous=True),
        }
        fig = _new_figure(10.5, 4.6)
        self.ax_ws, self.ax_cs = fig.subplots(1, 2)
        drawn = P.draw_workspace(ws, ax=self.ax_ws, arm=arm, legend=False)
        self.obstacle_artists = drawn[1 : 1 + len(ws.obstacles)]
        (self.arm_line,) = P.draw_arm(arm, q0, ax=self.ax_ws, label="pose")
        self.ax_ws.set_title("workspace")
        self.cs = scenario.cspace()
        self.image = P.draw_cspace(self.cs, ax=self.ax_cs)[0]
        (self.marker,) = self.ax_cs.plot(
            [], [], "o", color="C3", markeredgecolor="w", markersize=9, label="pose"
        )
        self.ax_cs.set_title("C-space")
        self._cache: dict[tuple, CSpace] = {}
        dynamic = [*self.obstacle_artists, self.arm_line, self.marker]
        columns = [
            ["l1", "l2", "obstacle_x", "obstacle_y", "radius"],
            ["resolution_deg", "alpha_deg", "beta_deg"],
        ]
        super().__init__(controls, fig, columns=columns, dynamic=dynamic)
        self.layer(self.image)
        self.update()

    def _workspace(self) -> Workspace:
        ws = self.scenario.workspace
        disc = Circle((self.value("obstacle_x"), self.value("obstacle_y")), self.value("radius"))
        obstacles = list(ws.obstacles)
        if self.circle_index is None:
            if disc.radius > 0:  # a scenario without a disc gets one once it has a size
                obstacles.append(disc)
        else:
            obstacles[self.circle_index] = disc
        return Workspace(bounds=ws.bounds, obstacles=tuple(obstacles))

    def _compute(self) -> str:
        ws = self._workspace()
        self.forget(*self.obstacle_artists)
        for a in self.obstacle_artists:
            a.remove()
        self.obstacle_artists = P.draw_obstacles(ws, ax=self.ax_ws)
        self.animate(*self.obstacle_artists)
        a_deg, b_deg = self.value("alpha_deg"), self.value("beta_deg")
        self.marker.set_data([a_deg % 360], [b_deg % 360])
        l1, l2 = self.value("l1"), self.value("l2")
        if l1 <= 0 or l2 <= 0:
            self.arm_line.set_visible(False)
            name = "l1" if l1 <= 0 else "l2"
            raise Problem(f"A link of length 0 is no link: make {name} positive.")
        arm = Arm(l1, l2, base=self.scenario.arm.base)
        res = float(self.value("resolution_deg"))
        key = (l1, l2, ws, res)
        cs = self._cache.get(key)
        if cs is None:
            cs = build_cspace(arm, ws, resolution_deg=res)
            if len(self._cache) > 16:
                self._cache.clear()
            self._cache[key] = cs
        if cs is not self.cs:
            # a new resolution moves the axis limits (half a cell each side): a full redraw
            self.invalidate(frame=cs.n != self.cs.n)
            self.cs = cs
            self.image.set_data(cs.occupied.T)
            self.image.set_extent(cs.extent_deg)
            lo, hi = cs.extent_deg[:2]
            self.ax_cs.set_xlim(lo, hi)
            self.ax_cs.set_ylim(lo, hi)
        q = np.radians([a_deg, b_deg])
        xy = P.arm_xy(arm, q)
        self.arm_line.set_data(xy[:, 0], xy[:, 1])
        self.arm_line.set_visible(True)
        free = bool(cs.is_free(q))
        share = 100.0 * cs.occupied.mean()
        where = "free (purple)" if free else "occupied (yellow): the arm collides"
        return (
            f"C-space {cs.n} x {cs.n} at {cs.resolution_deg:g} deg, {share:.1f}% occupied; "
            f"the pose ({a_deg % 360:.0f}, {b_deg % 360:.0f}) deg is {where}."
        )


def cspace_explorer(scenario: scenarios.Scenario | None = None) -> Explorer:
    """The workspace and its C-space side by side, as the arm and the obstacle change.

    Controls: ``l1``, ``l2``, ``obstacle_x``, ``obstacle_y``, ``radius`` (workspace units;
    they move the scenario's first circular obstacle), ``resolution_deg`` (a dropdown), and a
    pose ``alpha_deg``, ``beta_deg`` drawn in the workspace and marked in the C-space.

    Parameters
    ----------
    scenario : Scenario, optional
        Default :data:`course_lib.scenarios.DEFAULT`.

    Returns
    -------
    Explorer

    Examples
    --------
    >>> w = cspace_explorer()
    >>> w.controls["resolution_deg"].value = 4.0
    >>> w.message.startswith("C-space 90 x 90 at 4 deg")
    True
    """
    return _CSpaceExplorer(scenarios.DEFAULT if scenario is None else scenario)


# --------------------------------------------------------------------------- field


def _gain_slider(name: str, value: float, *, fmt: str = ".3g") -> W.FloatSlider:
    top = 4.0 * value if value > 0 else 1.0
    return _slider(name, value, 0.0, top, top / 200, fmt=fmt)


def _rho0(rho0_deg: float) -> float:
    if rho0_deg <= 0:
        raise Problem("rho0 must be positive: it is the distance within which obstacles repel.")
    return float(np.radians(rho0_deg))


class _FieldExplorer(Explorer):
    def __init__(self, scenario: scenarios.Scenario):
        self.scenario = scenario
        self.cs = scenario.cspace()
        self.goal = np.asarray(scenario.goal_q(), dtype=float)
        controls = {
            "zeta": _gain_slider("zeta", scenario.zeta),
            "eta": _gain_slider("eta", scenario.eta),
            "rho0_deg": _gain_slider("rho0 (deg)", float(np.degrees(scenario.rho0)), fmt=".1f"),
            "aggregate": _toggle("aggregate", ["max", "sum"], scenario.aggregate),
        }
        fig = _new_figure(11.0, 4.6)
        self.ax3 = fig.add_subplot(1, 2, 1, projection="3d")
        self.ax_c = fig.add_subplot(1, 2, 2)
        self.cmap = "viridis"
        self.mappable = ScalarMappable(norm=colors.Normalize(0, 1), cmap=self.cmap)
        self.cbar = fig.colorbar(self.mappable, ax=self.ax_c, label="potential", shrink=0.9)
        self.ax_c.set_title("contours")
        self.ax3.set_title("surface")
        lo, hi = self.cs.extent_deg[:2]
        self.ax_c.set(xlim=(lo, hi), ylim=(lo, hi), aspect="equal")
        self.ax_c.set(xlabel=P.ALPHA_LABEL, ylabel=P.BETA_LABEL)
        self.ax_c.set(xticks=[0, 90, 180, 270, 360], yticks=[0, 90, 180, 270, 360])
        self.contours: list[Artist] = []
        g = np.degrees(np.mod(self.goal, 2 * np.pi))
        (self.goal_marker,) = self.ax_c.plot(
            *g, "*", color=P.GOAL_COLOR, markeredgecolor="w", markersize=14, zorder=5
        )
        # drawn at most about 45 x 45 (surface) and 180 x 180 (contours): fast, and enough
        n = self.cs.n
        self.strides = (max(1, round(n / 45)), max(1, n // 180))
        columns = [["zeta", "eta", "rho0_deg"], ["aggregate"]]
        super().__init__(controls, fig, columns=columns, dynamic=[self.goal_marker])
        # lay out with wide tick labels (6 characters), so later ones fit
        self.mappable.set_clim(0, 0.0125)
        self.ax3.set_zlim(0, 0.0125)
        self.ax3.set(xlabel=P.ALPHA_LABEL, ylabel=P.BETA_LABEL, zlabel="potential")
        self.lay_out()
        self.layer(self.ax3, self.cbar.ax)
        self.update()

    def _compute(self) -> str:
        self.forget(*self.contours)
        for a in [*self.contours, *self.ax3.collections]:
            a.remove()
        self.contours = []
        self.invalidate()
        task = self.scenario.with_(
            zeta=self.value("zeta"),
            eta=self.value("eta"),
            rho0=_rho0(self.value("rho0_deg")),
            aggregate=self.value("aggregate"),
        )
        field = task.field(self.cs)  # cached by the scenarios module, with its grid
        u, _ = field.grid()
        z, top = P.clip_potential(u)
        lo = float(z.min())
        surface_stride, contour_stride = self.strides
        P.draw_field(u, self.cs, kind="surface", ax=self.ax3, clip=top, stride=surface_stride)
        self.contours = P.draw_field(
            u, self.cs, ax=self.ax_c, clip=top, colorbar=False, stride=contour_stride
        )
        self.layer(*self.contours)
        self.mappable.set_clim(lo, top)
        free = np.isfinite(u)
        i, j = self.cs.cell_of(self.goal)
        return (
            f"Potential ({field.aggregate} of the repulsive terms) is {u[i, j]:.3g} at the goal "
            f"and up to {u[free].max():.3g} on free cells; plots are cut at {top:.3g}."
        )


def field_explorer(scenario: scenarios.Scenario | None = None) -> Explorer:
    """The potential field over the C-space as a surface and as contours.

    Controls: ``zeta`` (attraction), ``eta`` (repulsion), ``rho0_deg`` (the obstacles' range
    of influence, degrees) and ``aggregate`` (``"max"``: nearest obstacle point only,
    ``"sum"``: all of them, the notes' formula). The goal is the scenario's.

    Parameters
    ----------
    scenario : Scenario, optional
        Default :data:`course_lib.scenarios.DEFAULT`.

    Returns
    -------
    Explorer

    Examples
    --------
    >>> w = field_explorer()
    >>> w.controls["rho0_deg"].value = 0.0
    >>> w.ok
    False
    >>> w.controls["rho0_deg"].value = 20.0
    >>> w.ok
    True
    """
    return _FieldExplorer(scenarios.DEFAULT if scenario is None else scenario)


# --------------------------------------------------------------------------- planners


def _describe_descent(status: str, steps: int) -> str:
    return {
        "reached": f"descent: reached the goal in {steps} steps.",
        "local_minimum": f"descent: stuck in a local minimum after {steps} steps.",
        "collision": f"descent: ran into an obstacle after {steps} steps.",
        "max_iterations": f"descent: gave up after {steps} steps without reaching the goal.",
    }.get(status, f"descent: {status} after {steps} steps.")


class _PlannerExplorer(Explorer):
    """Start and goal in the workspace, a path in the C-space and in the workspace."""

    def _setup(
        self, scenario: scenarios.Scenario, extra: dict[str, W.Widget]
    ) -> tuple[dict[str, W.Widget], Figure]:
        self.scenario = scenario
        self.arm = scenario.arm
        self.cs = scenario.cspace()
        xmin, xmax, ymin, ymax = scenario.workspace.bounds
        controls = {
            "start_x": _slider("start x", scenario.start[0], xmin, xmax, 1, fmt=".1f"),
            "start_y": _slider("start y", scenario.start[1], ymin, ymax, 1, fmt=".1f"),
            "goal_x": _slider("goal x", scenario.goal[0], xmin, xmax, 1, fmt=".1f"),
            "goal_y": _slider("goal y", scenario.goal[1], ymin, ymax, 1, fmt=".1f"),
            "start_elbow": _toggle("start elbow", ["up", "down"], scenario.start_elbow),
            "goal_elbow": _toggle("goal elbow", ["up", "down"], scenario.goal_elbow),
        }
        controls.update(extra)
        fig = _new_figure(10.5, 4.6)
        self.ax_ws, self.ax_cs = fig.subplots(1, 2)
        ws_art = P.draw_workspace(
            scenario.workspace,
            ax=self.ax_ws,
            arm=self.arm,
            start=scenario.start,
            goal=scenario.goal,
            legend=False,
        )
        self.ws_start, self.ws_goal = ws_art[-2:]
        (self.trace,) = self.ax_ws.plot([], [], color=P.PATH_COLOR, lw=2, label="tip path")
        (self.arm_start,) = P.draw_arm(self.arm, [0, 0], ax=self.ax_ws, min_alpha=1.0)
        self.arm_start.set_alpha(0.35)
        (self.arm_end,) = P.draw_arm(self.arm, [0, 0], ax=self.ax_ws, label="arm (end)")
        self.ax_ws.legend(loc="upper right", fontsize="x-small", framealpha=0.85)
        self.ax_ws.set_title("workspace")
        self._draw_map()
        self.path_line, self.cs_start, self.cs_end = P.draw_path(
            np.zeros((1, 2)), ax=self.ax_cs, label=None
        )
        (self.cs_goal,) = self.ax_cs.plot(
            [], [], "*", color=P.GOAL_COLOR, markeredgecolor="w", markersize=15, zorder=5
        )
        return controls, fig

    @staticmethod
    def _columns(extra: dict[str, W.Widget]) -> list[list[str]]:
        ends = ["start_x", "start_y", "start_elbow", "goal_x", "goal_y", "goal_elbow"]
        return [ends, list(extra)]

    def _draw_map(self) -> None:  # the C-space picture under the path
        raise NotImplementedError

    def _path_artists(self) -> list[Artist]:
        return [
            self.ws_start,
            self.ws_goal,
            self.trace,
            self.arm_start,
            self.arm_end,
            self.path_line,
            self.cs_goal,
            self.cs_start,
            self.cs_end,
        ]

    def _clear_path(self) -> None:
        for line in (self.path_line, self.trace, self.cs_start, self.cs_end, self.cs_goal):
            line.set_data([], [])
        self.arm_start.set_visible(False)
        self.arm_end.set_visible(False)

    def _place_markers(self) -> None:
        """Move the start/goal markers to the controls' points and clear the old path."""
        self.ws_start.set_data([self.value("start_x")], [self.value("start_y")])
        self.ws_goal.set_data([self.value("goal_x")], [self.value("goal_y")])
        self._clear_path()

    def _end(self, name: str) -> np.ndarray:
        """The ``"start"`` or ``"goal"`` configuration from the controls (a Problem if none)."""
        p = (self.value(f"{name}_x"), self.value(f"{name}_y"))
        elbow = self.value(f"{name}_elbow")
        try:
            q = np.array(self.arm.inverse(*p, elbow=elbow), dtype=float)
        except UnreachableError:
            lo, hi = self.arm.reach
            raise Problem(
                f"The {name} ({p[0]:.1f}, {p[1]:.1f}) is out of the arm's reach "
                f"({lo:g} to {hi:g} from the base)."
            ) from None
        marker = self.cs_start if name == "start" else self.cs_goal
        d = np.degrees(np.mod(q, 2 * np.pi))
        marker.set_data([d[0]], [d[1]])  # also when it collides: see where it lies
        if not self.cs.is_free(q):
            raise Problem(
                f"The {name} pose (elbow {elbow}) at ({p[0]:.1f}, {p[1]:.1f}) collides with "
                f"an obstacle or a wall: move it or try the other elbow."
            )
        return q

    def _show_path(self, path: np.ndarray) -> None:
        d = P.path_deg_for_plot(path)
        self.path_line.set_data(d[:, 0], d[:, 1])
        self.cs_end.set_data([d[-1, 0]], [d[-1, 1]])
        _, tips = self.arm.forward(path[:, 0], path[:, 1])
        self.trace.set_data(tips[:, 0], tips[:, 1])
        for line, q in ((self.arm_start, path[0]), (self.arm_end, path[-1])):
            xy = P.arm_xy(self.arm, q)
            line.set_data(xy[:, 0], xy[:, 1])
            line.set_visible(True)


class _DescentExplorer(_PlannerExplorer):
    def __init__(self, scenario: scenarios.Scenario):
        extra = {
            "zeta": _gain_slider("zeta", scenario.zeta),
            "eta": _gain_slider("eta", scenario.eta),
            "rho0_deg": _gain_slider("rho0 (deg)", float(np.degrees(scenario.rho0)), fmt=".1f"),
            "step_deg": _gain_slider("step (deg)", float(np.degrees(scenario.step)), fmt=".2f"),
        }
        controls, fig = self._setup(scenario, extra)
        super().__init__(controls, fig, columns=self._columns(extra), dynamic=self._path_artists())
        self.update()

    def _draw_map(self) -> None:
        P.draw_cspace(self.cs, ax=self.ax_cs, legend=False)
        self.ax_cs.set_title("C-space: gradient descent")

    def _compute(self) -> str:
        self._place_markers()
        self._end("goal")  # checked first: its marker shows even if the start fails
        start = self._end("start")
        step = np.radians(self.value("step_deg"))
        if step <= 0:
            raise Problem("A step of 0 goes nowhere: make the step positive.")
        task = self.scenario.with_(
            goal=(self.value("goal_x"), self.value("goal_y")),
            goal_elbow=self.value("goal_elbow"),
            zeta=self.value("zeta"),
            eta=self.value("eta"),
            rho0=_rho0(self.value("rho0_deg")),
        )
        field = task.field(self.cs)  # cached by the scenarios module
        result = gradient_descent(field, start, step)
        self.result = result
        self._show_path(result.path)
        return _describe_descent(result.status, len(result.path) - 1)


def descent_explorer(scenario: scenarios.Scenario | None = None) -> Explorer:
    """Gradient descent on the potential field from a start to a goal chosen in the workspace.

    Controls: ``start_x``, ``start_y``, ``goal_x``, ``goal_y`` (workspace units, solved by
    inverse kinematics with the chosen ``start_elbow`` / ``goal_elbow``), ``zeta``, ``eta``,
    ``rho0_deg`` and ``step_deg``. Left: the tip's path in the workspace, with the arm at the
    start (light) and where the descent stopped; right: the path over the C-space. The
    status line says how the descent ended (reached, local minimum, collision, gave up).

    Parameters
    ----------
    scenario : Scenario, optional
        Default :data:`course_lib.scenarios.DEFAULT`.

    Returns
    -------
    Explorer
        ``w.result`` is the last :class:`~course_lib.result.PlanResult`.

    Examples
    --------
    >>> w = descent_explorer()
    >>> w.message.startswith("descent:")
    True
    """
    return _DescentExplorer(scenarios.DEFAULT if scenario is None else scenario)


class _WavefrontExplorer(_PlannerExplorer):
    def __init__(self, scenario: scenarios.Scenario):
        extra = {
            "wrap": _checkbox("wrap (torus)", False),
            "corner_cutting": _checkbox("corner cutting", True),
        }
        controls, fig = self._setup(scenario, extra)
        self._waves: dict[tuple, np.ndarray] = {}
        self._shown: np.ndarray | None = None
        super().__init__(controls, fig, columns=self._columns(extra), dynamic=self._path_artists())
        self.wave_image.set_clim(2, 10000)  # lay out with wide tick labels, so later ones fit
        self.lay_out()
        self.layer(self.bg_image, self.wave_image, self.cbar_ax)
        self.update()

    def _draw_map(self) -> None:
        grid = np.where(self.cs.occupied, 1, 0)
        drawn = P.draw_wavefront(grid, self.cs, ax=self.ax_cs)
        self.bg_image, self.wave_image, self.cbar_ax = drawn[:3]
        self.ax_cs.set_title("C-space: wave-front", pad=24)

    def _show_grid(self, grid: np.ndarray) -> None:
        if self._shown is not None and np.array_equal(grid, self._shown):
            return
        self._shown = grid
        self.invalidate()
        background, waves = P.wavefront_layers(grid)
        self.bg_image.set_data(background)
        self.wave_image.set_data(waves)
        top = int(grid.max())
        self.wave_image.set_clim(2, max(top, 3))

    def _compute(self) -> str:
        wrap = bool(self.value("wrap"))
        cc = bool(self.value("corner_cutting"))
        self._place_markers()
        try:
            goal = self._end("goal")
        except Problem:
            self._show_grid(np.where(self.cs.occupied, 1, 0))  # no goal, no wave
            raise
        key = (tuple(int(k) for k in self.cs.cell_of(goal)), wrap, cc)
        grid = self._waves.get(key)
        if grid is None:
            grid = wavefront(self.cs, goal, wrap, corner_cutting=cc)
            if len(self._waves) > 8:
                self._waves.clear()
            self._waves[key] = grid
        self._show_grid(grid)
        start = self._end("start")
        result = wavefront_path(self.cs, start, goal, wrap, corner_cutting=cc)
        self.result = result
        if not result.reached:
            hint = "" if wrap else " (try wrap: the joint angles are periodic)"
            raise Problem(
                "The wave never reaches the start: no path joins start and goal on this "
                f"grid{hint}."
            )
        self._show_path(result.path)
        steps = len(result.path) - 1
        bad = check_path(self.arm, self.scenario.workspace, result.path)
        check = (
            "the dense re-check finds no collision"
            if bad is None
            else f"but the dense re-check finds a collision in step {bad}"
        )
        return f"wave-front: reached the goal in {steps} grid steps; {check}."


def wavefront_explorer(scenario: scenarios.Scenario | None = None) -> Explorer:
    """The wave-front planner: the wave map over the C-space and the path down it.

    Controls: ``start_x``, ``start_y``, ``goal_x``, ``goal_y`` (workspace units) with
    ``start_elbow`` / ``goal_elbow``, ``wrap`` (join the 0/360 deg edges: the C-space is a
    torus) and ``corner_cutting`` (allow diagonal steps between two occupied cells).

    Parameters
    ----------
    scenario : Scenario, optional
        Default :data:`course_lib.scenarios.DEFAULT`.

    Returns
    -------
    Explorer
        ``w.result`` is the last :class:`~course_lib.result.PlanResult`.

    Examples
    --------
    >>> w = wavefront_explorer()
    >>> w.message.startswith("wave-front: reached")
    True
    """
    return _WavefrontExplorer(scenarios.DEFAULT if scenario is None else scenario)
