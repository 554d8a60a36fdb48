"""The roadmap explorer of notebook 08: samples, neighbours, radius and seed of a PRM.

Built on :class:`Explorer` (controls, a status line, one figure redrawn
in place). Left: the C-space of the chosen set-up with the roadmap's nodes and edges and
the path it finds, shortened or not; right: the room with the tip's trace and the arm at
both ends. Every reported path is re-checked densely and the status line says so.
"""

from __future__ import annotations

from functools import partial

import ipywidgets as W
import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from .. import plotting as P
from .. import scenarios
from ..paths import collision_test, joint_length, shortcut, tip_travel
from ..plotting.three_link import draw_roadmap
from ..roadmap import Roadmap, build_roadmap
from ..wavefront import first_collision
from ._base import Explorer

__all__ = ["roadmap_explorer"]

_STYLE = {"description_width": "9em"}
_WIDTH = W.Layout(width="25em")
SETUPS = ("PATH_1", "PATH_2", "PATH_3", "LOCAL_MINIMUM")


def _int_slider(description: str, value: int, lo: int, hi: int, step: int = 1) -> W.IntSlider:
    return W.IntSlider(
        value=value,
        min=lo,
        max=hi,
        step=step,
        description=description,
        continuous_update=False,
        style=_STYLE,
        layout=_WIDTH,
    )


class _RoadmapExplorer(Explorer):
    def __init__(self, setup: str, samples: int, k: int, radius_deg: int, seed: int):
        controls = {
            "setup": W.Dropdown(
                options=list(SETUPS), value=setup, description="set-up", style=_STYLE
            ),
            "samples": _int_slider("samples", samples, 10, 600, 10),
            "k": _int_slider("neighbours k", k, 1, 20),
            "radius_deg": _int_slider("radius (deg)", radius_deg, 5, 180, 5),
            "seed": _int_slider("seed", seed, 0, 19),
            "shorten": W.Checkbox(value=True, description="shorten the path", indent=False),
        }
        fig = Figure(figsize=(10.5, 4.8), dpi=80, layout="constrained")
        FigureCanvasAgg(fig)
        self.ax_cs, self.ax_ws = fig.subplots(1, 2)
        self._cache: dict[tuple, Roadmap] = {}
        self._drawn: list = []
        self._setup_name = ""
        self.roadmap: Roadmap | None = None
        self.result = None
        super().__init__(
            controls, fig, columns=[["setup", "samples", "k"], ["radius_deg", "seed", "shorten"]]
        )
        self.update()

    def _frame_for(self, s: scenarios.Scenario) -> None:
        """Draw the C-space image and the room (the parts that change with the set-up)."""
        for ax in (self.ax_cs, self.ax_ws):
            ax.clear()
        P.draw_cspace(s.cspace(), ax=self.ax_cs, legend=False)
        self.ax_cs.set_title("C-space and roadmap")
        P.draw_workspace(
            s.workspace, ax=self.ax_ws, arm=s.arm, start=s.start, goal=s.goal, legend=False
        )
        self.ax_ws.set_title("workspace")
        self.invalidate(frame=True)

    def _compute(self) -> str:
        name = self.value("setup")
        s = scenarios.ALL[name]
        for a in self._drawn:
            self.forget(a)
            a.remove()
        self._drawn = []
        if name != self._setup_name:
            self._setup_name = name
            self._frame_for(s)
        key = (
            name,
            self.value("samples"),
            self.value("k"),
            self.value("radius_deg"),
            self.value("seed"),
        )
        rm = self._cache.get(key)
        if rm is None:
            test = collision_test(s.arm, s.workspace)
            rm = build_roadmap(test, 2, samples=key[1], k=key[2], radius_deg=key[3], seed=key[4])
            if len(self._cache) > 16:
                self._cache.clear()
            self._cache[key] = rm
        self.roadmap = rm
        r = rm.query(s.start_q(), s.goal_q())
        self.result = r
        path = r.path
        if r.reached and self.value("shorten"):
            path = shortcut(path, partial(first_collision, s.arm, s.workspace))
        drawn = draw_roadmap(rm, ax=self.ax_cs, path=path if r.reached else None)
        ends = np.degrees(np.mod(np.stack([s.start_q(), s.goal_q()]), 2 * np.pi))
        drawn += self.ax_cs.plot(*ends[0], "o", color=P.START_COLOR, markersize=8)
        drawn += self.ax_cs.plot(*ends[1], "*", color=P.GOAL_COLOR, markersize=13)
        edges = f"{len(rm.nodes)} nodes, {len(rm.edges)} of {rm.edges_tested} candidate edges free"
        if not r.reached:
            self._drawn = drawn
            self.layer(*drawn)
            self.invalidate()
            raise ValueError(
                f"Roadmap of {edges}: it does not join start and goal; "
                "try more samples, a larger radius or more neighbours."
            )
        tips = s.arm.forward(path[:, 0], path[:, 1])[1]
        drawn += self.ax_ws.plot(tips[:, 0], tips[:, 1], color=P.PATH_COLOR, lw=2)
        drawn += P.draw_arm(s.arm, np.stack([path[0], path[-1]]), ax=self.ax_ws)
        self._drawn = drawn
        self.layer(*drawn)
        self.invalidate()
        clear = first_collision(s.arm, s.workspace, path) is None
        return (
            f"Roadmap of {edges}; path of {len(path) - 1} segments, "
            f"{np.degrees(joint_length(path)):.0f} deg in the joints, tip "
            f"{tip_travel(s.arm, path):.0f} units; dense re-check: "
            f"{'no collision' if clear else 'COLLISION'}."
        )


def roadmap_explorer(
    setup: str = "PATH_1", *, samples: int = 200, k: int = 10, radius_deg: int = 60, seed: int = 0
) -> Explorer:
    """A probabilistic roadmap on a two-link set-up, with sliders for how it is built.

    Controls: ``setup`` (one of the course's four), ``samples`` (free nodes), ``k``
    (neighbours tried per node), ``radius_deg`` (longest edge), ``seed`` and ``shorten``
    (apply the shortcut to the path found).

    Returns
    -------
    Explorer
        ``w.roadmap`` is the current :class:`~course_lib.roadmap.Roadmap` and ``w.result``
        its last query's :class:`~course_lib.result.PlanResult`.

    Examples
    --------
    >>> w = roadmap_explorer(samples=100)
    >>> w.ok, "dense re-check: no collision" in w.message
    (True, True)
    >>> w.controls["radius_deg"].value = 5  # too short: no path, and the status line says why
    >>> w.ok, "does not join" in w.message
    (False, True)
    """
    if setup not in SETUPS:
        raise ValueError(f"setup must be one of {SETUPS}, got {setup!r}")
    return _RoadmapExplorer(setup, samples, k, radius_deg, seed)
