"""The field explorer (notebook 03): the potential over the C-space as a surface and as
contours, as the gains, the range of influence and the aggregation change.

Both plots show the potential divided by the plot's cut (the 90th percentile of the free
cells' values, as :func:`course_lib.plotting.clip_potential`), so the 3-D frame, its ticks
and the colour bar stay fixed and are drawn once; the status line gives the cut. The
surface is one quad mesh in the 3-D axes' projected coordinates, its quads in painter's
order under an orthographic view (see :class:`_Mesh`), refilled on each change, and the
contours another, one path per level, traced by contourpy (as ``Axes.contour`` traces them,
without building a new contour set on every change)."""

from __future__ import annotations

import contourpy
import matplotlib
import numpy as np
from matplotlib import colors
from matplotlib.cm import ScalarMappable
from matplotlib.collections import PathCollection, QuadMesh
from matplotlib.path import Path
from mpl_toolkits.mplot3d import Axes3D, proj3d

from .. import plotting as P
from .. import scenarios
from ..kinematics import UnreachableError
from ._base import Explorer, Problem, _degrees, _new_figure, _scenario, _toggle
from ._gains import gain_controls, gains
from ._memo import memo

__all__ = ["field_explorer"]

#: Contour levels of the relative potential (0 to 1, the cut).
LEVELS = np.linspace(0.0, 1.0, 13)[1:]

#: Samples per side drawn: the surface and the contours (fast to draw, and enough to see).
SURFACE_SAMPLES, CONTOUR_SAMPLES = 25, 60


def _contour_paths(x: np.ndarray, y: np.ndarray, z: np.ndarray, levels: np.ndarray) -> list[Path]:
    """One path per level of the contours of ``z`` (shape ``(len(y), len(x))``), the paths
    :meth:`~matplotlib.axes.Axes.contour` draws: the same tracer (matplotlib's default
    algorithm and corner mask), every line of a level in one path."""
    gen = contourpy.contour_generator(
        x, y, z,
        name=matplotlib.rcParams["contour.algorithm"],
        corner_mask=matplotlib.rcParams["contour.corner_mask"],
        line_type=contourpy.LineType.SeparateCode,
    )  # fmt: skip
    paths = []
    for level in levels:
        points, codes = gen.lines(level)
        if points:
            paths.append(Path(np.concatenate(points), np.concatenate(codes)))
        else:
            paths.append(Path(np.empty((0, 2))))
    return paths


def _spread(n: int, k: int) -> np.ndarray:
    """``k`` indices into ``n`` samples, evenly spread from the first to the last (all
    ``n`` when ``k >= n``), so that what is drawn spans the whole C-space.

    >>> _spread(180, 5).tolist(), _spread(4, 10).tolist()
    ([0, 45, 90, 134, 179], [0, 1, 2, 3])
    """
    return np.unique(np.linspace(0, n - 1, min(k, n)).round().astype(np.intp))


class _Mesh(QuadMesh):
    """The surface ``z(alpha, beta)`` as one quad mesh in the 3-D axes' projected (2-D)
    coordinates, its quads ordered back to front: drawn by Agg in one call, 7 times faster
    than the surface's polygons one at a time.

    Under an orthographic view a point's screen x does not depend on its height, and two
    quads diagonal "the other way" (one index larger, the other smaller) share at most a
    corner on screen. Quads that can overlap share a row or a column, or have both indices
    larger or smaller; so with both grid directions run from far to near, row after row is
    a correct painter's order."""

    _view: tuple | None = None

    def _projection(self, ax: Axes3D, x: np.ndarray, y: np.ndarray) -> tuple:
        """``(M, flip)``: the axes' projection matrix and which grid directions to reverse,
        computed again only when the view (angles, limits, box) or the grid changes:
        ``get_proj`` is most of the cost of a change of heights alone."""
        key = (
            ax.elev, ax.azim, getattr(ax, "roll", None),
            ax.get_xlim3d(), ax.get_ylim3d(), ax.get_zlim3d(),
            ax.get_xscale(), ax.get_yscale(), ax.get_zscale(),
            getattr(ax, "_dist", None), getattr(ax, "_focal_length", None),
            tuple(np.atleast_1d(getattr(ax, "_box_aspect", ()))),
            getattr(ax, "_vertical_axis", None),
            x.shape, x.tobytes(), y.tobytes(),
        )  # fmt: skip
        if self._view is None or self._view[0] != key:
            m = ax.get_proj()
            _, _, depth = proj3d.proj_transform(x.ravel(), y.ravel(), np.zeros(x.size), m)
            depth = depth.reshape(x.shape)
            # a larger depth is further from the viewer: run each axis from far to near
            flip = (bool(depth[-1, 0] > depth[0, 0]), bool(depth[0, -1] > depth[0, 0]))
            self._view = (key, m, flip)
        return self._view[1], self._view[2]

    def show(self, ax: Axes3D, x: np.ndarray, y: np.ndarray, z: np.ndarray) -> None:
        """Show the surface through the vertices ``(x, y, z)`` (grids of one shape), each
        quad coloured by the mean of its four corners (as ``plot_surface`` does)."""
        m, self.flip = self._projection(ax, x, y)
        shape = x.shape
        px, py, _ = proj3d.proj_transform(x.ravel(), y.ravel(), z.ravel(), m)
        px, py = px.reshape(shape), py.reshape(shape)
        order = (slice(None, None, -1 if self.flip[0] else 1),
                 slice(None, None, -1 if self.flip[1] else 1))  # fmt: skip
        xy = self.get_coordinates()
        xy[..., 0] = px[order]
        xy[..., 1] = py[order]
        zo = z[order]
        self.set_array((zo[:-1, :-1] + zo[1:, :-1] + zo[1:, 1:] + zo[:-1, 1:]) / 4)
        self.set_visible(True)
        self.stale = True

    def do_3d_projection(self) -> float:
        """Nothing to project (:meth:`show` did): the 3-D axes' own sort calls this."""
        return 0.0


class _FieldExplorer(Explorer):
    def __init__(self, scenario: scenarios.Scenario):
        self.scenario = scenario
        self.cs = scenario.cspace()
        try:
            self.goal = np.asarray(scenario.goal_q(), dtype=float)
        except UnreachableError:
            self.goal = None  # reported by every update
        controls = {
            **gain_controls(scenario),
            "aggregate": _toggle("aggregate", ["max", "sum"], scenario.aggregate),
        }
        fig = _new_figure(11.0, 4.6)
        # orthographic: the surface's quads are then drawn back to front exactly (see _Mesh)
        self.ax3 = fig.add_subplot(1, 2, 1, projection="3d", proj_type="ortho")
        self.ax_c = fig.add_subplot(1, 2, 2)
        self.cmap = "viridis"
        self.norm = colors.Normalize(0.0, 1.0)
        self.mappable = ScalarMappable(norm=self.norm, cmap=self.cmap)
        self.cbar = fig.colorbar(self.mappable, ax=self.ax_c, label="potential / cut", shrink=0.9)
        self.ax_c.set_title("contours")
        self.ax3.set_title("surface")
        lo, hi = self.cs.extent_deg[:2]
        self.ax_c.set(xlim=(lo, hi), ylim=(lo, hi), aspect="equal")
        self.ax_c.set(xlabel=P.ALPHA_LABEL, ylabel=P.BETA_LABEL)
        self.ax_c.set(xticks=[0, 90, 180, 270, 360], yticks=[0, 90, 180, 270, 360])
        # every level's contour lines, one path each, replaced in place (zorder and width of
        # Axes.contour's lines)
        self.contours = PathCollection(
            [], facecolors="none", zorder=2, linewidths=matplotlib.rcParams["lines.linewidth"]
        )
        self.ax_c.add_collection(self.contours, autolim=False)
        self.contour_levels = LEVELS[:0]
        self.level_colors = self.cbar.cmap(self.norm(LEVELS))  # each level's, once
        self._units: dict[tuple, tuple] = {}
        (self.goal_marker,) = self.ax_c.plot(
            [], [], "*", color=P.GOAL_COLOR, markeredgecolor="w", markersize=14, zorder=5
        )
        if self.goal is not None:
            g = _degrees(self.goal)
            self.goal_marker.set_data([g[0]], [g[1]])
        n = self.cs.n
        self.idx_surface, self.idx_contour = (
            _spread(n, SURFACE_SAMPLES),
            _spread(n, CONTOUR_SAMPLES),
        )
        a = np.degrees(self.cs.alphas)
        b = np.degrees(self.cs.betas)
        self.aa, self.bb = np.meshgrid(a[self.idx_surface], b[self.idx_surface], indexing="ij")
        self.a_c, self.b_c = a[self.idx_contour], b[self.idx_contour]
        self.surface = _Mesh(
            np.zeros(self.aa.shape + (2,)), antialiased=False, cmap=self.cmap, norm=self.norm,
            edgecolors="none", linewidth=0,
        )  # fmt: skip
        self.ax3.add_collection(self.surface, autolim=False)
        self.ax3.set(xlim=(0, 360), ylim=(0, 360), zlim=(0, 1))
        self.ax3.set(xticks=[0, 90, 180, 270, 360], yticks=[0, 90, 180, 270, 360])
        self.ax3.set(xlabel=P.ALPHA_LABEL, ylabel=P.BETA_LABEL, zlabel="potential / cut")
        self.ax3.set_autoscale_on(False)
        columns = [["zeta", "eta", "rho0_deg"], ["aggregate"]]
        super().__init__(controls, fig, columns=columns, dynamic=[self.goal_marker])
        self.lay_out()
        self.layer(self.surface, self.contours)
        self.update()

    def potential(self, task: scenarios.Scenario) -> np.ndarray:
        """``task.field(cs).grid()[0]``, from two cached unit grids: the potential is
        linear in the gains, ``zeta * U(1, 0) + eta * U(0, 1)`` (occupied cells ``inf``),
        so a new ``zeta`` or ``eta`` costs one multiply-add instead of a new field."""
        key = (task.rho0, task.aggregate)
        att, rep, blocked = memo(self._units, key, lambda: self._unit_grids(task), 8)
        u = task.zeta * att + task.eta * rep
        u[blocked] = np.inf
        return u

    def _unit_grids(self, task: scenarios.Scenario) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The attractive and the repulsive potential of unit gains (0 where blocked) and
        the blocked cells."""
        att = task.with_(zeta=1.0, eta=0.0).field(self.cs).grid()[0]
        rep = task.with_(zeta=0.0, eta=1.0).field(self.cs).grid()[0]
        blocked = ~(np.isfinite(att) & np.isfinite(rep))
        return np.where(blocked, 0.0, att), np.where(blocked, 0.0, rep), blocked

    def _compute(self) -> str:
        self.invalidate()
        self.contours.set_paths([])
        self.contour_levels = LEVELS[:0]
        if self.goal is None:
            self.surface.set_visible(False)
            x, y = self.scenario.goal
            lo, hi = self.scenario.arm.reach
            raise Problem(
                f"The scenario's goal ({x:.1f}, {y:.1f}) is out of the arm's reach ({lo:g} to "
                f"{hi:g} from the base): there is no goal configuration to attract the arm."
            )
        task = self.scenario.with_(**gains(self), aggregate=self.value("aggregate"))
        u = self.potential(task)
        z, top = P.clip_potential(u)
        rel = z / top  # 0 .. 1: the frame and the colour bar never change
        zs = rel[np.ix_(self.idx_surface, self.idx_surface)]
        self.surface.show(self.ax3, self.aa, self.bb, zs)
        zc = rel[np.ix_(self.idx_contour, self.idx_contour)]
        above = LEVELS > zc.min()
        levels = LEVELS[above]
        self.contours.set_paths(_contour_paths(self.a_c, self.b_c, zc.T, levels))
        self.contours.set_edgecolor(self.level_colors[above])
        self.contour_levels = levels
        free = np.isfinite(u)
        i, j = self.cs.cell_of(self.goal)
        g = _degrees(self.goal)
        return (
            f"Potential of zeta {task.zeta:.3g}, eta {task.eta:.3g}, rho0 "
            f"{np.degrees(task.rho0):.1f} deg ({task.aggregate} of the repulsive terms) is "
            f"{u[i, j]:.3g} in the grid "
            f"cell nearest the goal and up to {u[free].max():.3g} on free cells; both plots "
            f"show it divided by the cut at {top:.3g}. The goal (the star) is the pose "
            f"({g[0]:.0f}, {g[1]:.0f}) deg."
        )


def field_explorer(scenario: scenarios.Scenario | None = None) -> Explorer:
    """The potential field over the C-space as a surface and as contours.

    Controls: ``zeta`` (attraction), ``eta`` (repulsion), ``rho0_deg`` (the obstacles' range
    of influence, degrees) and ``aggregate`` (``"max"``: nearest obstacle point only,
    ``"sum"``: all of them, the notes' formula). The goal is the scenario's. Both plots
    show the potential divided by the cut (the 90th percentile of the free cells, given on
    the status line); values above the cut and obstacles show as the plateau at 1.

    Parameters
    ----------
    scenario : Scenario, optional
        The C-space grid and the goal of the potential, and the gains, ``rho0`` and the
        aggregation the controls start from. Default :data:`course_lib.scenarios.DEFAULT`.

    Returns
    -------
    Explorer
        ``w.cs`` is the C-space grid of the potential, ``w.contour_levels`` the contour
        levels drawn (shares of the cut).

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
    return _FieldExplorer(_scenario(scenario))
