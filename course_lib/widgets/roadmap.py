"""The roadmap explorer of notebook 08: samples, neighbours, radius and seed of a PRM.

Built on :class:`Explorer` (controls, a status line, one figure redrawn
in place). Left: the C-space of the chosen set-up with the roadmap's nodes and edges and
the path it finds, shortened or not; right: the room with the tip's trace and the arm at
both ends. Every reported path is re-checked densely and the status line says so.
"""

from __future__ import annotations

from functools import partial

import numpy as np

from .. import plotting as P
from .. import scenarios
from .._validate import choice, integer, number
from ..paths import collision_test, joint_length, shortcut, tip_travel
from ..plotting.three_link import draw_roadmap
from ..roadmap import Roadmap, build_roadmap
from ..wavefront import first_collision
from ._base import Explorer, _checkbox, _degrees, _dropdown, _new_figure, _pose, _slider
from ._memo import memo

__all__ = ["roadmap_explorer"]

SETUPS = ("PATH_1", "PATH_2", "PATH_3", "LOCAL_MINIMUM")


class _RoadmapExplorer(Explorer):
    def __init__(self, setup: str, samples: int, k: int, radius_deg: int, seed: int):
        # whole numbers; the roadmap is rebuilt when a slider is let go, not while it moves
        count = partial(_slider, continuous=False, fmt="d", whole=True)
        controls = {
            "setup": _dropdown("set-up", list(SETUPS), setup, width=None),
            "samples": count("samples", samples, 10, 600, 10),
            "k": count("neighbours k", k, 1, 20, 1),
            "radius_deg": count("radius (deg)", radius_deg, 5, 180, 5),
            "seed": count("seed", seed, 0, 19, 1),
            "shorten": _checkbox("shorten the path", True),
        }
        fig = _new_figure(10.5, 4.8)
        self.ax_cs, self.ax_ws = fig.subplots(1, 2)
        self._cache: dict[tuple, Roadmap] = {}
        # per set-up and seed: the last roadmap built, reused by the next build
        self._bases: dict[tuple, Roadmap] = {}
        self._tests: dict[str, object] = {}
        self._art: tuple | None = None  # the roadmap's artists, made once per set-up
        self._arms: list = []
        self._drawn: list = []  # draw_roadmap's artists of the roadmap shown
        self._setup_name = ""
        self.roadmap: Roadmap | None = None
        self.result = None
        super().__init__(
            controls, fig, columns=[["setup", "samples", "k"], ["radius_deg", "seed", "shorten"]]
        )
        self.update()

    def _frame_for(self, s: scenarios.Scenario) -> None:
        """Draw the C-space image and the room (the parts that change with the set-up)."""
        self.forget(*self.compositor.layers)  # every layer is on these axes
        self._art, self._arms, self._drawn = None, [], []
        for ax in (self.ax_cs, self.ax_ws):
            ax.clear()
        P.draw_cspace(s.cspace(), ax=self.ax_cs, legend=False)
        self.ax_cs.set_title("C-space and roadmap")
        P.draw_workspace(
            s.workspace, ax=self.ax_ws, arm=s.arm, start=s.start, goal=s.goal, legend=False
        )
        self.ax_ws.set_title("workspace")
        self.invalidate(frame=True)

    def _build(
        self, name: str, s: scenarios.Scenario, samples: int, k: int, radius_deg: int, seed: int
    ) -> Roadmap:
        """The roadmap of these settings, reusing the last one of the set-up and seed: its
        nodes (same samples) and every edge verdict so far between the nodes both share
        (any samples), so a change of ``k``, the radius or ``samples`` tests only edges
        never tested (the same roadmap as a fresh build)."""
        test = self._tests.get(name)
        if test is None:
            test = self._tests[name] = collision_test(s.arm, s.workspace)
        nodes_key = (name, seed)
        base = self._bases.pop(nodes_key, None)
        rm = build_roadmap(
            test, 2, samples=samples, k=k, radius_deg=radius_deg, seed=seed, reuse=base
        )
        if len(self._bases) >= 8:  # those of the set-ups and seeds seen last are kept
            del self._bases[next(iter(self._bases))]
        self._bases[nodes_key] = rm  # it carries its base's verdicts too
        return rm

    def _compute(self) -> str:
        name = self.value("setup")
        s = scenarios.ALL[name]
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
        rm = memo(self._cache, key, lambda: self._build(name, s, *key[1:]), 16)
        self.roadmap = rm
        r = rm.query(s.start_q(), s.goal_q())
        self.result = r
        path = r.path
        if r.reached and self.value("shorten"):
            path = shortcut(path, partial(first_collision, s.arm, s.workspace))
        self._draw(s, rm, path if r.reached else None)
        edges = f"{len(rm.nodes)} nodes, {len(rm.edges)} of {rm.edges_tested} candidate edges free"
        ends = f"the start {_pose(s.start_q())} and the goal {_pose(s.goal_q())}"
        if not r.reached:
            raise ValueError(
                f"Roadmap of {edges}: it does not join {ends}; "
                "try more samples, a larger radius or more neighbours."
            )
        clear = first_collision(s.arm, s.workspace, path) is None
        check = (
            "the dense re-check finds no collision"
            if clear
            else "but the dense re-check finds a COLLISION"
        )
        return (
            f"Roadmap of {edges}; a path of {len(path) - 1} segments joins {ends}: "
            f"{np.degrees(joint_length(path)):.0f} deg in the joints, tip "
            f"{tip_travel(s.arm, path):.0f} units; {check}."
        )

    def _draw(self, s: scenarios.Scenario, rm: Roadmap, path: np.ndarray | None) -> None:
        """Show ``rm`` and ``path`` (None: no path): :func:`draw_roadmap`'s edges (one
        line), nodes and path drawn anew in place of the last ones, over the set-up's frame;
        the start and goal markers and the tip's trace are made once per set-up."""
        if self._art is None:
            ends = _degrees(np.stack([s.start_q(), s.goal_q()]))
            (start,) = self.ax_cs.plot(*ends[0], "o", color=P.START_COLOR, markersize=8)
            (goal,) = self.ax_cs.plot(*ends[1], "*", color=P.GOAL_COLOR, markersize=13)
            (trace,) = self.ax_ws.plot([], [], color=P.PATH_COLOR, lw=2)
            self._art = (start, goal, trace)
        self.forget(*self._drawn, *self._arms, *self._art)
        for a in [*self._drawn, *self._arms]:
            a.remove()
        p = rm.nodes[:0] if path is None else path
        self._drawn = draw_roadmap(rm, ax=self.ax_cs, path=p)
        start, goal, trace = self._art
        self._arms = []
        if path is None:
            trace.set_data([], [])
        else:
            tips = s.arm.forward(path[:, 0], path[:, 1])[1]
            trace.set_data(tips[:, 0], tips[:, 1])
            self._arms = P.draw_arm(s.arm, np.stack([path[0], path[-1]]), ax=self.ax_ws)
        # layers are drawn in this order: edges, nodes, path, then the ends over them
        self.layer(*self._drawn, start, goal, trace, *self._arms)
        self.invalidate()


def roadmap_explorer(
    setup: str = "PATH_1", *, samples: int = 200, k: int = 10, radius_deg: int = 60, seed: int = 0
) -> Explorer:
    """A probabilistic roadmap on a two-link set-up, with sliders for how it is built.

    Controls: ``setup`` (one of the course's four), ``samples`` (free nodes), ``k``
    (neighbours tried per node), ``radius_deg`` (longest edge), ``seed`` and ``shorten``
    (apply the shortcut to the path found).

    Parameters
    ----------
    setup : str
        One of ``"PATH_1"``, ``"PATH_2"``, ``"PATH_3"``, ``"LOCAL_MINIMUM"``.
    samples, k, seed : int
        Within the sliders' ranges: 10 to 600, 1 to 20, 0 to 19.
    radius_deg : float
        5 to 180 degrees, rounded to a whole degree (the slider's unit).

    Returns
    -------
    Explorer
        ``w.roadmap`` is the current :class:`~course_lib.roadmap.Roadmap` and ``w.result``
        its last query's :class:`~course_lib.result.PlanResult`.

    Raises
    ------
    TypeError
        For an argument of the wrong type (a float ``samples``, a number for ``setup``).
    ValueError
        For a value outside its range, NaN included.

    Examples
    --------
    >>> w = roadmap_explorer(samples=100)
    >>> w.ok, "the dense re-check finds no collision" in w.message
    (True, True)
    >>> w.controls["radius_deg"].value = 5  # too short: no path, and the status line says why
    >>> w.ok, "does not join" in w.message
    (False, True)
    """
    choice("setup", setup, SETUPS)
    samples = integer("samples", samples, low=10, high=600)
    k = integer("k", k, low=1, high=20)
    radius = number("radius_deg", radius_deg, low=5, high=180, unit="degrees")
    seed = integer("seed", seed, low=0, high=19)
    return _RoadmapExplorer(setup, samples, k, round(radius), seed)
