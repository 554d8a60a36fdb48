"""The planner explorers (notebooks 04-07): gradient descent and the wave-front planner
from a start to a goal, set by sliders or by clicks in either view (the workspace: a tip
position, solved by inverse kinematics; the C-space: a configuration)."""

from __future__ import annotations

import ipywidgets as W
import numpy as np
from matplotlib import colors
from matplotlib.artist import Artist
from matplotlib.axes import Axes
from matplotlib.figure import Figure

from .. import plotting as P
from .. import scenarios
from .._constants import TWO_PI
from ..descent import gradient_descent
from ..kinematics import UnreachableError
from ..paths import joint_length
from ..wavefront import first_collision, wavefront, wavefront_path
from ._base import (
    Explorer,
    Problem,
    _checkbox,
    _degrees,
    _new_figure,
    _pose,
    _scenario,
    _slider,
    _toggle,
)
from ._gains import gain_controls, gain_slider, gains
from ._memo import memo

__all__ = ["descent_explorer", "wavefront_explorer"]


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
            "click": _toggle("a click sets", ["start", "goal"], "start"),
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
        self.ax_ws.set_title("workspace: click to set the start or goal")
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
        return [ends, [*extra, "click"]]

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
        d = _degrees(q)
        marker.set_data([d[0]], [d[1]])  # also when it collides: see where it lies
        if not self.cs.is_free(q):
            raise Problem(
                f"The {name} pose (elbow {elbow}) at ({p[0]:.1f}, {p[1]:.1f}) collides with "
                f"an obstacle or a wall: move it or try the other elbow."
            )
        return q

    # ------------------------------------------------------------ the mouse
    def on_pointer(self, kind: str, ax: Axes | None, x: float, y: float) -> None:
        """A click (or drag) in either view sets the end the ``click`` toggle names: in the
        workspace the tip position (same elbow), in the C-space the configuration."""
        end = self.value("click")
        if ax is self.ax_ws:
            self.set_values(**{f"{end}_x": x, f"{end}_y": y})
        elif ax is self.ax_cs:
            self.set_configuration(end, np.radians([x, y]))

    def set_configuration(self, end: str, q) -> None:
        """Set the ``"start"`` or ``"goal"`` to configuration ``q`` (radians): its tip
        position and the elbow whose inverse kinematics gives ``q`` back."""
        q = np.mod(np.asarray(q, dtype=float), TWO_PI)
        _, tip = self.arm.forward(q[0], q[1])
        elbow = "up"
        for branch in ("up", "down"):
            try:
                qb = np.asarray(self.arm.inverse(*tip, elbow=branch), dtype=float)
            except UnreachableError:  # pragma: no cover - a forward tip is reachable
                continue
            gap = np.abs(np.angle(np.exp(1j * (qb - q))))
            if gap.max() < 1e-6:
                elbow = branch
                break
        self.set_values(
            **{f"{end}_x": float(tip[0]), f"{end}_y": float(tip[1]), f"{end}_elbow": elbow}
        )

    def _route(self, path: np.ndarray, goal: np.ndarray) -> str:
        """The path in words, a sentence without its full stop: the poses it joins
        (degrees), its length in the joints and where the tip ends."""
        _, tip = self.arm.forward(path[-1, 0], path[-1, 1])
        return (
            f"From the start {_pose(path[0])} the arm moves "
            f"{np.degrees(joint_length(path)):.0f} deg in the joints to {_pose(path[-1])}, "
            f"tip at ({tip[0]:.1f}, {tip[1]:.1f}); the goal is {_pose(goal)}"
        )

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
            **gain_controls(scenario),
            "step_deg": gain_slider("step (deg)", float(np.degrees(scenario.step)), fmt=".2f"),
        }
        controls, fig = self._setup(scenario, extra)
        super().__init__(controls, fig, columns=self._columns(extra), dynamic=self._path_artists())
        self.update()

    def _draw_map(self) -> None:
        P.draw_cspace(self.cs, ax=self.ax_cs, legend=False)
        self.ax_cs.set_title("C-space: gradient descent")

    def _compute(self) -> str:
        self._place_markers()
        goal = self._end("goal")  # checked first: its marker shows even if the start fails
        start = self._end("start")
        step = np.radians(self.value("step_deg"))
        if step <= 0:
            raise Problem("A step of 0 goes nowhere: make the step positive.")
        task = self.scenario.with_(
            goal=(self.value("goal_x"), self.value("goal_y")),
            goal_elbow=self.value("goal_elbow"),
            **gains(self),
        )
        field = task.field(self.cs)  # cached by the scenarios module
        result = gradient_descent(field, start, step)
        self.result = result
        self._show_path(result.path)
        outcome = _describe_descent(result.status, len(result.path) - 1)
        return f"{outcome} {self._route(result.path, goal)}."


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
        The arm, the room and the C-space grid, and where the controls start: the start
        and goal with their elbows, the gains, ``rho0`` and the step (its ``aggregate``
        stays). Default :data:`course_lib.scenarios.DEFAULT`.

    Returns
    -------
    Explorer
        ``w.result`` is the last descent's :class:`~course_lib.result.PlanResult`, its
        ``status`` the outcome the status line gives.

    Examples
    --------
    >>> w = descent_explorer()
    >>> w.result.status
    'reached'
    >>> w.set_values(step_deg=0.0)  # no step, no descent: the status line says why
    >>> w.ok, w.message
    (False, 'A step of 0 goes nowhere: make the step positive.')
    """
    return _DescentExplorer(_scenario(scenario))


def _round_up(top: int) -> int:
    """``top`` rounded up to 1, 1.5, 2, 2.5, 3, 4, 5, 6 or 8 times a power of ten: the
    colour range of the waves changes (and its colour bar is redrawn) only now and then.

    >>> [_round_up(v) for v in (3, 9, 11, 137, 152, 2000)]
    [3, 10, 15, 150, 200, 2000]
    """
    e = 10 ** int(np.floor(np.log10(top)))
    for k in (1, 1.5, 2, 2.5, 3, 4, 5, 6, 8, 10):
        if k * e >= top:
            return int(np.ceil(k * e))
    return int(10 * e)  # pragma: no cover - the loop ends at 10 * e >= top


def _wave_rgba(grid: np.ndarray, top: int, cmap: colors.Colormap) -> np.ndarray:
    """The wave-front map as one RGBA image, ``(n, n, 4)`` uint8, transposed for ``imshow``:
    obstacles and unreached cells in their solid colours, waves ``2..top`` through ``cmap``
    as matplotlib colours them with ``vmin=2, vmax=top``.

    >>> import matplotlib
    >>> rgba = _wave_rgba(np.array([[2, 1], [0, 5]]), 5, matplotlib.colormaps["viridis"])
    >>> rgba.shape, rgba.dtype.name
    ((2, 2, 4), 'uint8')
    >>> bool((rgba[0, 0] == matplotlib.colormaps["viridis"](0.0, bytes=True)).all())
    True
    """
    # each colour one 4-byte word: a gather of words is ten times one of rows of bytes
    lut = np.ascontiguousarray(cmap(np.arange(cmap.N), bytes=True)).view(np.uint32).ravel()
    g = np.asarray(grid).T
    # as matplotlib: x = (v - vmin) / (vmax - vmin), entry floor(x * N), v = vmax the last
    index = np.clip(((g - 2) * (cmap.N / (top - 2))).astype(np.intp), 0, cmap.N - 1)
    out = lut[np.ascontiguousarray(index)]  # C order, so the words can be seen as bytes
    out[g == 1] = _OBSTACLE_RGBA.view(np.uint32)[0]
    out[g == 0] = _UNREACHED_RGBA.view(np.uint32)[0]
    return out.view(np.uint8).reshape(g.shape + (4,))


# as matplotlib turns a colour into bytes (x 255, truncated)
_OBSTACLE_RGBA = (255 * np.array(colors.to_rgba(P.WAVE_OBSTACLE_COLOR))).astype(np.uint8)
_UNREACHED_RGBA = (255 * np.array(colors.to_rgba(P.WAVE_UNREACHED_COLOR))).astype(np.uint8)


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
        self.layer(self.bg_image, self.wave_image)  # the colour bar stays in the frame
        self.update()

    def _draw_map(self) -> None:
        grid = np.where(self.cs.occupied, 1, 0)
        drawn = P.draw_wavefront(grid, self.cs, ax=self.ax_cs)
        self.bg_image, self.wave_image, self.cbar_ax = drawn[:3]
        self.bg_image.set_visible(False)  # the wave image colours every cell (_show_grid)
        self.ax_cs.set_title("C-space: wave-front", pad=24)

    def _show_grid(self, grid: np.ndarray) -> None:
        if self._shown is not None and np.array_equal(grid, self._shown):
            return
        self._shown = grid
        self.invalidate()
        top = _round_up(max(int(grid.max()), 3))
        if self.wave_image.get_clim() != (2, top):  # rare: the colour bar is redrawn
            self.wave_image.set_clim(2, top)
            self.invalidate(frame=True)
        # one image of colours made here, the colour map's table looked up per cell: faster
        # to draw than the two layers of values that matplotlib would colour per pixel
        self.wave_image.set_data(_wave_rgba(grid, top, self.wave_image.get_cmap()))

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
        grid = memo(
            self._waves, key, lambda: wavefront(self.cs, goal, wrap=wrap, corner_cutting=cc), 8
        )
        self._show_grid(grid)
        start = self._end("start")
        # the labels just shown: the walk needs no second wave
        result = wavefront_path(self.cs, start, goal, wrap=wrap, corner_cutting=cc, labels=grid)
        self.result = result
        if not result.reached:
            hint = "" if wrap else " (try wrap: the joint angles are periodic)"
            raise Problem(
                "The wave never reaches the start: no path joins start and goal on this "
                f"grid{hint}."
            )
        self._show_path(result.path)
        steps = len(result.path) - 1
        bad = first_collision(self.arm, self.scenario.workspace, result.path)
        check = (
            "the dense re-check finds no collision"
            if bad is None
            else f"but the dense re-check finds a collision in step {bad}"
        )
        return (
            f"wave-front: reached the goal in {steps} grid steps; {check}. "
            f"{self._route(result.path, goal)}."
        )


def wavefront_explorer(scenario: scenarios.Scenario | None = None) -> Explorer:
    """The wave-front planner: the wave map over the C-space and the path down it.

    Controls: ``start_x``, ``start_y``, ``goal_x``, ``goal_y`` (workspace units) with
    ``start_elbow`` / ``goal_elbow``, ``wrap`` (join the 0/360 deg edges: the C-space is a
    torus) and ``corner_cutting`` (allow diagonal steps between two occupied cells).

    Parameters
    ----------
    scenario : Scenario, optional
        The arm, the room and the C-space grid the waves spread over, and the start and
        goal with their elbows the controls start from. Default
        :data:`course_lib.scenarios.DEFAULT`.

    Returns
    -------
    Explorer
        ``w.result`` is the last walk down the waves, a
        :class:`~course_lib.result.PlanResult` (``reached`` False when the wave never
        reaches the start).

    Examples
    --------
    >>> w = wavefront_explorer()
    >>> w.message.startswith("wave-front: reached"), w.result.reached
    (True, True)
    """
    return _WavefrontExplorer(_scenario(scenario))
