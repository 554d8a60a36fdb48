"""The C-space explorer (notebook 02): the workspace and its C-space side by side; every
obstacle editable by sliders or by the mouse, the pose set by sliders or by a click in the
C-space, and the set-up read back as a :class:`~course_lib.scenarios.Scenario`."""

from __future__ import annotations

import contextlib
import math
from collections.abc import Iterator

import ipywidgets as W
import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure

from .. import plotting as P
from .. import scenarios
from ..cspace import CSpace, build_cspace
from ..geometry import Circle, Rectangle, Workspace
from ..kinematics import Arm, UnreachableError
from ._base import (
    Explorer,
    Problem,
    _deg,
    _dropdown,
    _new_figure,
    _scenario,
    _slider,
)
from ._memo import memo

__all__ = ["cspace_explorer"]

#: A press this close to an obstacle's edge (a share of the room's span) resizes it.
EDGE = 0.025

_OBSTACLE_CONTROLS = ("obstacle_x", "obstacle_y", "radius", "width", "height")


def _resolutions(default: float) -> list[float]:
    return sorted({4.0, 2.0, 1.0, float(default)}, reverse=True)


def _centre(ob) -> tuple[float, float]:
    if isinstance(ob, Circle):
        return float(ob.center[0]), float(ob.center[1])
    return (ob.xmin + ob.xmax) / 2, (ob.ymin + ob.ymax) / 2


def _label(k: int, ob) -> str:
    return f"{k + 1}: {'circle' if isinstance(ob, Circle) else 'rectangle'}"


def _grab(ob, x: float, y: float, tol: float) -> str | None:
    """How a press at ``(x, y)`` takes hold of ``ob``: ``"move"`` inside, ``"edge"`` (a
    circle) or a string of the rectangle edges it is near (``"l"``, ``"rt"``, ...), or None."""
    if isinstance(ob, Circle):
        d = math.hypot(x - ob.center[0], y - ob.center[1])
        if abs(d - ob.radius) <= tol:
            return "edge"
        return "move" if d < ob.radius else None
    if not (ob.xmin - tol <= x <= ob.xmax + tol and ob.ymin - tol <= y <= ob.ymax + tol):
        return None
    edges = "".join(
        e
        for e, near in (
            ("l", abs(x - ob.xmin) <= tol),
            ("r", abs(x - ob.xmax) <= tol),
            ("b", abs(y - ob.ymin) <= tol),
            ("t", abs(y - ob.ymax) <= tol),
        )
        if near
    )
    return edges or "move"


class _CSpaceExplorer(Explorer):
    def __init__(self, scenario: scenarios.Scenario):
        self._scenario = scenario
        arm, ws = scenario.arm, scenario.workspace
        xmin, xmax, ymin, ymax = ws.bounds
        self.bounds = ws.bounds
        self.span = max(xmax - xmin, ymax - ymin)
        self.obstacles = list(ws.obstacles)
        top = float(np.ceil(self.span))
        try:
            q0 = scenario.start_q()
        except UnreachableError:  # the C-space needs no start: any pose will do
            q0 = np.array([np.pi / 2, np.pi / 2])
        controls = {
            "l1": _slider("l1", arm.l1, 0, top, 1, fmt=".1f"),
            "l2": _slider("l2", arm.l2, 0, top, 1, fmt=".1f"),
            "obstacle": _dropdown("obstacle"),  # filled by _choices
            "obstacle_x": _slider("obstacle x", (xmin + xmax) / 2, xmin, xmax, 1, fmt=".1f"),
            "obstacle_y": _slider("obstacle y", (ymin + ymax) / 2, ymin, ymax, 1, fmt=".1f"),
            "radius": _slider("radius", 0.0, 0, top / 2, 0.5, fmt=".1f"),
            "width": _slider("width", 0.0, 0, top, 0.5, fmt=".1f"),
            "height": _slider("height", 0.0, 0, top, 0.5, fmt=".1f"),
            "resolution_deg": _dropdown(
                "resolution (deg)",
                [(f"{r:g}", r) for r in _resolutions(scenario.resolution_deg)],
                float(scenario.resolution_deg),
            ),
            "alpha_deg": _slider("pose alpha (deg)", _deg(q0[0]), 0, 360, 1),
            "beta_deg": _slider("pose beta (deg)", _deg(q0[1]), 0, 360, 1),
        }
        self.buttons = {
            "add_circle": W.Button(description="add circle", layout=W.Layout(width="9em")),
            "add_rectangle": W.Button(description="add rectangle", layout=W.Layout(width="9em")),
            "remove": W.Button(description="remove obstacle", layout=W.Layout(width="11em")),
        }
        self.buttons["add_circle"].on_click(lambda _: self.add("circle"))
        self.buttons["add_rectangle"].on_click(lambda _: self.add("rectangle"))
        self.buttons["remove"].on_click(lambda _: self.remove())
        fig = _new_figure(10.5, 4.6)
        self.ax_ws, self.ax_cs = fig.subplots(1, 2)
        drawn = P.draw_workspace(ws, ax=self.ax_ws, arm=arm, legend=False)
        self.obstacle_artists = drawn[1 : 1 + len(ws.obstacles)]
        self._patch_obstacles = list(ws.obstacles)
        # the outline of an unselected obstacle, as draw_obstacles draws it (off the figure)
        (plain,) = P.draw_obstacles(
            Workspace(obstacles=(Circle((0, 0), 1),)), ax=Figure().add_subplot()
        )
        self._obstacle_style = (plain.get_edgecolor(), plain.get_linewidth())
        (self.arm_line,) = P.draw_arm(arm, q0, ax=self.ax_ws, label="pose")
        self.ax_ws.set_title("workspace: drag an obstacle or its edge")
        self.cs = scenario.cspace()
        self.image = P.draw_cspace(self.cs, ax=self.ax_cs)[0]
        # shown as RGBA of the map's two colours: no colour mapping per redraw (half its cost)
        im = self.image
        self.colours = (np.asarray(im.cmap(im.norm([0, 1]))) * 255).round().astype(np.uint8)
        im.set_data(self.rgba(self.cs))
        (self.marker,) = self.ax_cs.plot(
            [], [], "o", color="C3", markeredgecolor="w", markersize=9, label="pose"
        )
        self.ax_cs.set_title("C-space: click to put the arm there")
        self._cache: dict[tuple, CSpace] = {}
        dynamic = [*self.obstacle_artists, self.arm_line, self.marker]
        columns = [
            ["l1", "l2", "obstacle", *_OBSTACLE_CONTROLS],
            ["resolution_deg", "alpha_deg", "beta_deg"],
        ]
        header = [W.HBox(list(self.buttons.values()))]
        self._selected: int | None = None
        self._hold_obstacle: tuple | None = None
        super().__init__(controls, fig, columns=columns, dynamic=dynamic, header=header)
        self.layer(self.image)
        with self._quiet():
            self._choices(0 if self.obstacles else None)
        self.update()

    # ------------------------------------------------------------ obstacles
    @contextlib.contextmanager
    def _quiet(self) -> Iterator[None]:
        """Set controls without an update (the caller updates)."""
        self._hold += 1
        try:
            yield
        finally:
            self._hold -= 1
            self._pending = False

    def _choices(self, select: int | None) -> None:
        """Refill the obstacle menu, select ``select`` and load its values into the sliders."""
        menu = self.controls["obstacle"]
        if self.obstacles:
            menu.options = [(_label(k, ob), k) for k, ob in enumerate(self.obstacles)]
            menu.value = select
        else:
            menu.options = [("none", -1)]
            menu.value = -1
        self._load(None if select is None or not self.obstacles else select)

    def _load(self, k: int | None) -> None:
        """Show obstacle ``k`` in the sliders (the sliders of its kind only)."""
        self._selected = k
        ob = None if k is None else self.obstacles[k]
        circle = isinstance(ob, Circle)
        visible = {
            "obstacle_x": ob is not None,
            "obstacle_y": ob is not None,
            "radius": circle,
            "width": ob is not None and not circle,
            "height": ob is not None and not circle,
        }
        for name, shown in visible.items():
            self.controls[name].layout.display = None if shown else "none"
        self.buttons["remove"].disabled = ob is None
        if ob is None:
            return
        cx, cy = _centre(ob)
        c = self.controls
        c["obstacle_x"].value, c["obstacle_y"].value = cx, cy
        if circle:
            c["radius"].value = float(ob.radius)
        else:
            c["width"].value = float(ob.xmax - ob.xmin)
            c["height"].value = float(ob.ymax - ob.ymin)

    def _from_sliders(self, k: int):
        x, y = self.value("obstacle_x"), self.value("obstacle_y")
        if isinstance(self.obstacles[k], Circle):
            return Circle((x, y), self.value("radius"))
        w, h = self.value("width") / 2, self.value("height") / 2
        return Rectangle(x - w, x + w, y - h, y + h)

    def add(self, kind: str) -> None:
        """Add a ``"circle"`` or a ``"rectangle"`` in the middle of the room and select it."""
        xmin, xmax, ymin, ymax = self.bounds
        x, y, s = (xmin + xmax) / 2, (ymin + ymax) * 0.6, 0.06 * self.span
        if kind == "circle":
            ob = Circle((x, y), s)
        elif kind == "rectangle":
            ob = Rectangle(x - s, x + s, y - s / 2, y + s / 2)
        else:
            raise ValueError(f'kind must be "circle" or "rectangle", got {kind!r}')
        self.obstacles.append(ob)
        with self._quiet():
            self._choices(len(self.obstacles) - 1)
        self.update()

    def remove(self) -> None:
        """Remove the selected obstacle."""
        k = self._selected
        if k is None:
            return
        del self.obstacles[k]
        with self._quiet():
            self._choices(min(k, len(self.obstacles) - 1) if self.obstacles else None)
        self.update()

    def _workspace(self) -> Workspace:
        return Workspace(bounds=self.bounds, obstacles=tuple(self.obstacles))

    @property
    def scenario(self) -> scenarios.Scenario:
        """The set-up as it is now (arm, every obstacle, resolution), as a Scenario.

        Start, goal and gains are those of the scenario the explorer was made with."""
        arm = Arm(self.value("l1"), self.value("l2"), base=self._scenario.arm.base)
        return self._scenario.with_(
            arm=arm,
            workspace=self._workspace(),
            resolution_deg=float(self.value("resolution_deg")),
        )

    def rgba(self, cs: CSpace) -> np.ndarray:
        """The C-space image: ``colours[1]`` (occupied) or ``colours[0]`` per cell,
        shape ``(n, n, 4)``, beta up the rows as ``imshow`` wants it."""
        # one 4-byte word a cell: a tenth of the time of gathering rows of four bytes
        free, occupied = np.ascontiguousarray(self.colours).view(np.uint32).ravel()
        words = np.ascontiguousarray(np.where(cs.occupied.T, occupied, free))
        return words.view(np.uint8).reshape(words.shape + (4,))

    # ------------------------------------------------------------ update
    def _show_obstacles(self, ws: Workspace, selected: int | None) -> None:
        """Bring the obstacle patches to ``ws`` (the selected one outlined): moved and
        resized in place while the obstacles are of the same kinds (adding a patch to the
        axes again costs 4-5 ms a change), drawn anew after an add or a remove. The arm
        and the pose are drawn over them."""
        kinds = [type(ob) for ob in ws.obstacles]
        if kinds != [type(p) for p in self._patch_obstacles]:
            self.forget(*self.obstacle_artists)
            for a in self.obstacle_artists:
                a.remove()
            self.obstacle_artists = P.draw_obstacles(ws, ax=self.ax_ws)
            self.animate(*self.obstacle_artists, under=True)
        else:
            for patch, ob in zip(self.obstacle_artists, ws.obstacles):
                if isinstance(ob, Circle):
                    patch.set_center(ob.center)
                    patch.set_radius(ob.radius)
                else:
                    patch.set_xy((ob.xmin, ob.ymin))
                    patch.set_width(ob.xmax - ob.xmin)
                    patch.set_height(ob.ymax - ob.ymin)
        self._patch_obstacles = list(ws.obstacles)
        edge, width = self._obstacle_style
        for j, patch in enumerate(self.obstacle_artists):
            patch.set_edgecolor("C3" if j == selected else edge)
            patch.set_linewidth(2.0 if j == selected else width)

    def _compute(self) -> str:
        k = self.value("obstacle")
        k = None if k is None or k < 0 else int(k)
        if k != self._selected:  # a new choice in the menu: show its values
            with self._quiet():
                self._load(k)
        elif k is not None:
            self.obstacles[k] = self._from_sliders(k)
        ws = self._workspace()
        self._show_obstacles(ws, k)
        a_deg, b_deg = self.value("alpha_deg"), self.value("beta_deg")
        self.marker.set_data([a_deg % 360], [b_deg % 360])
        l1, l2 = self.value("l1"), self.value("l2")
        if l1 <= 0 or l2 <= 0:
            self.arm_line.set_visible(False)
            name = "l1" if l1 <= 0 else "l2"
            raise Problem(f"A link of length 0 is no link: make {name} positive.")
        arm = Arm(l1, l2, base=self._scenario.arm.base)
        res = float(self.value("resolution_deg"))
        key = (l1, l2, ws, res)
        cs = memo(self._cache, key, lambda: build_cspace(arm, ws, resolution_deg=res), 16)
        if cs is not self.cs:
            resized = cs.n != self.cs.n
            self.invalidate(frame=resized)
            self.cs = cs
            self.image.set_data(self.rgba(cs))
            if resized:  # a new resolution moves the axis limits (half a cell each side)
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
        where = (
            "free (purple): no collision"
            if free
            else "occupied (yellow): the arm collides with an obstacle or a wall"
        )
        n_ob = len(self.obstacles)
        return (
            f"C-space {cs.n} x {cs.n} at {cs.resolution_deg:g} deg, {share:.1f}% occupied "
            f"({n_ob} obstacle{'' if n_ob == 1 else 's'}); "
            f"the pose ({a_deg % 360:.0f}, {b_deg % 360:.0f}) deg puts the tip at "
            f"({xy[2, 0]:.1f}, {xy[2, 1]:.1f}) and is {where}."
        )

    # ------------------------------------------------------------ the mouse
    def on_pointer(self, kind: str, ax: Axes | None, x: float, y: float) -> None:
        """In the C-space: the pose goes where the pointer is (click or drag). In the
        workspace: press on an obstacle and drag to move it, on its edge to resize it."""
        if kind == "down":
            self._hold_obstacle = None
            if ax is self.ax_ws:
                self._take(x, y)
        if ax is self.ax_cs and self._hold_obstacle is None:
            self.set_values(alpha_deg=x % 360.0, beta_deg=y % 360.0)
        elif ax is self.ax_ws and self._hold_obstacle is not None and kind != "down":
            self._reshape(x, y)
        if kind == "up":
            self._hold_obstacle = None

    def _take(self, x: float, y: float) -> None:
        tol = EDGE * self.span
        for k in reversed(range(len(self.obstacles))):
            how = _grab(self.obstacles[k], x, y, tol)
            if how is not None:
                self._hold_obstacle = (k, how, x, y, self.obstacles[k])
                if k != self._selected:
                    with self._quiet():
                        self.controls["obstacle"].value = k
                        self._load(k)
                    self.update()
                return

    def _reshape(self, x: float, y: float) -> None:
        k, how, x0, y0, ob = self._hold_obstacle
        xmin, xmax, ymin, ymax = self.bounds
        if how == "move":
            cx, cy = _centre(ob)
            self.set_values(obstacle_x=cx + x - x0, obstacle_y=cy + y - y0)
        elif how == "edge":
            self.set_values(radius=math.hypot(x - ob.center[0], y - ob.center[1]))
        else:
            lo_x, hi_x, lo_y, hi_y = ob.xmin, ob.xmax, ob.ymin, ob.ymax
            x = float(np.clip(x, xmin, xmax))
            y = float(np.clip(y, ymin, ymax))
            if "l" in how:
                lo_x = x
            elif "r" in how:
                hi_x = x
            if "b" in how:
                lo_y = y
            elif "t" in how:
                hi_y = y
            lo_x, hi_x = sorted((lo_x, hi_x))
            lo_y, hi_y = sorted((lo_y, hi_y))
            self.set_values(
                obstacle_x=(lo_x + hi_x) / 2,
                obstacle_y=(lo_y + hi_y) / 2,
                width=hi_x - lo_x,
                height=hi_y - lo_y,
            )


def cspace_explorer(scenario: scenarios.Scenario | None = None) -> Explorer:
    """The workspace and its C-space side by side, as the arm and the obstacles change.

    Controls: ``l1``, ``l2``; ``obstacle`` (which obstacle the sliders edit) with
    ``obstacle_x``, ``obstacle_y`` (its centre) and ``radius`` (a circle) or ``width``,
    ``height`` (a rectangle), workspace units; buttons to add a circle or a rectangle and to
    remove the chosen obstacle; ``resolution_deg`` (a dropdown); and a pose ``alpha_deg``,
    ``beta_deg`` drawn in the workspace and marked in the C-space. With the mouse: press on
    an obstacle and drag to move it, on its edge to resize it; click or drag in the C-space
    to put the arm there. ``w.scenario`` is the set-up as it is now, a Scenario.

    Parameters
    ----------
    scenario : Scenario, optional
        Where the controls start: the links (the base stays), the obstacles, the
        resolution, and the pose of the scenario's start, or (90, 90) deg when the start is
        out of reach. Default :data:`course_lib.scenarios.DEFAULT`.

    Returns
    -------
    Explorer
        ``w.scenario`` is that scenario with the arm, the obstacles and the resolution as
        they are set now; ``w.cs`` is the C-space shown.

    Examples
    --------
    >>> w = cspace_explorer()
    >>> w.controls["resolution_deg"].value = 4.0
    >>> w.message.startswith("C-space 90 x 90 at 4 deg")
    True
    >>> w.add("rectangle")
    >>> [type(ob).__name__ for ob in w.scenario.workspace.obstacles]
    ['Circle', 'Rectangle']
    """
    return _CSpaceExplorer(_scenario(scenario))
