"""Drawing the arm, its workspace, the C-space, potential fields, wave-fronts and paths.

matplotlib only. Every ``draw_*`` function takes ``ax=None`` (a new figure is made only
then), never calls ``plt.show()``, and returns the artists it drew. Positions come from
:meth:`Arm.forward` and obstacle shapes from the :mod:`course_lib.geometry` objects, so what is
drawn is exactly what the collision test checks.

Angles are radians in the library; the C-space plots show degrees (converted here, at the
edge), with ``alpha`` on the horizontal axis and ``beta`` on the vertical one.
"""

from __future__ import annotations

from collections.abc import Sequence

import matplotlib.pyplot as plt
import numpy as np
from matplotlib import animation, colors, patches
from matplotlib.artist import Artist
from matplotlib.axes import Axes
from matplotlib.lines import Line2D
from numpy.typing import ArrayLike, NDArray

from .cspace import CSpace
from .geometry import Circle, Obstacle, Rectangle, Workspace
from .kinematics import Arm

__all__ = [
    "FREE_COLOR",
    "OCCUPIED_COLOR",
    "CSPACE_CMAP",
    "draw_workspace",
    "draw_obstacles",
    "draw_arm",
    "arm_xy",
    "draw_cspace",
    "draw_field",
    "clip_potential",
    "draw_basin_map",
    "BASIN_COLORS",
    "draw_wavefront",
    "wavefront_layers",
    "draw_path",
    "path_deg_for_plot",
    "draw_path_workspace",
    "animate_path",
]

#: The course's C-space colours: the two ends of viridis (free purple, occupied yellow).
FREE_COLOR = "#440154"
OCCUPIED_COLOR = "#fde725"
CSPACE_CMAP = colors.ListedColormap([FREE_COLOR, OCCUPIED_COLOR], name="cspace")

#: Wave-front map colours for the cells that carry no wave value.
WAVE_OBSTACLE_COLOR = "#2b2b2b"
WAVE_UNREACHED_COLOR = "#d9d9d9"

#: Colours of a basin-of-success map, by outcome.
BASIN_COLORS = {
    "occupied": "0.25",
    "reached": "#4daf4a",
    "local_minimum": "#e41a1c",
    "collision": "#ff7f00",
    "max_iterations": "#984ea3",
}
START_COLOR = "tab:green"
GOAL_COLOR = "tab:red"
ARM_COLOR = "C0"
PATH_COLOR = "#ff4f4f"

ALPHA_LABEL = "alpha (deg)"
BETA_LABEL = "beta (deg)"
X_LABEL = "x (units)"
Y_LABEL = "y (units)"

TWO_PI = 2.0 * np.pi


def _new_axes(ax: Axes | None, *, projection: str | None = None, figsize=None) -> Axes:
    """``ax`` itself, or the axes of a new pyplot figure when ``ax`` is None."""
    if ax is not None:
        return ax
    fig = plt.figure(figsize=figsize)
    return fig.add_subplot(projection=projection)


def _patch_legend(ax: Axes, colours: dict[str, str], **placement) -> Artist:
    """A small legend of colour patches, edged grey so light colours still show."""
    handles = [patches.Patch(facecolor=c, edgecolor="0.5", label=n) for n, c in colours.items()]
    return ax.legend(handles=handles, fontsize="small", borderaxespad=0.0, **placement)


def _style_workspace_axes(ax: Axes) -> None:
    ax.set_aspect("equal")
    ax.set_xlabel(X_LABEL)
    ax.set_ylabel(Y_LABEL)


def _style_cspace_axes(ax: Axes, cspace: CSpace) -> None:
    lo, hi = cspace.extent_deg[:2]
    ax.set_xlim(lo, hi)
    ax.set_ylim(lo, hi)
    ticks = [0, 90, 180, 270, 360]
    ax.set_xticks(ticks)
    ax.set_yticks(ticks)
    ax.set_xlabel(ALPHA_LABEL)
    ax.set_ylabel(BETA_LABEL)


# --------------------------------------------------------------------------- workspace


def _obstacle_patch(ob: Obstacle, **style) -> patches.Patch:
    if isinstance(ob, Circle):
        return patches.Circle(ob.center, ob.radius, **style)
    if isinstance(ob, Rectangle):
        return patches.Rectangle((ob.xmin, ob.ymin), ob.xmax - ob.xmin, ob.ymax - ob.ymin, **style)
    raise ValueError(f"cannot draw obstacle {ob!r}; expected a Circle or a Rectangle")


def draw_obstacles(workspace: Workspace, *, ax: Axes | None = None, **style) -> list[Artist]:
    """Draw the workspace's obstacles as patches of exactly their geometry.

    A :class:`~course_lib.geometry.Circle` becomes a :class:`matplotlib.patches.Circle` with
    the same centre and radius, a :class:`~course_lib.geometry.Rectangle` a
    :class:`matplotlib.patches.Rectangle` with the same corners.

    Parameters
    ----------
    workspace : Workspace
        Its ``obstacles`` are drawn (workspace units).
    ax : matplotlib Axes, optional
        Where to draw; a new figure is made when omitted.
    **style
        Patch properties (``facecolor``, ``edgecolor``, ``alpha`` ...), overriding the
        course's yellow obstacles.

    Returns
    -------
    list of Artist
        One patch per obstacle, in ``workspace.obstacles`` order.

    Examples
    --------
    >>> from course_lib import Workspace, Circle
    >>> fig, ax = plt.subplots()
    >>> (disc,) = draw_obstacles(Workspace(obstacles=[Circle((40, 55), 8)]), ax=ax)
    >>> disc.center, disc.radius
    ((40.0, 55.0), 8.0)
    >>> plt.close(fig)
    """
    ax = _new_axes(ax)
    kw = {"facecolor": OCCUPIED_COLOR, "edgecolor": "k", "linewidth": 1.2, "zorder": 2}
    kw.update(style)
    drawn: list[Artist] = []
    for k, ob in enumerate(workspace.obstacles):
        p = _obstacle_patch(ob, label="obstacle" if k == 0 else None, **kw)
        ax.add_patch(p)
        drawn.append(p)
    return drawn


def draw_workspace(
    workspace: Workspace,
    *,
    ax: Axes | None = None,
    arm: Arm | None = None,
    start: ArrayLike | None = None,
    goal: ArrayLike | None = None,
    legend: bool = True,
    **style,
) -> list[Artist]:
    """Draw the walls, the obstacles, and optionally the arm's base and start/goal points.

    Parameters
    ----------
    workspace : Workspace
        The walled box ``(xmin, xmax, ymin, ymax)`` and its obstacles, workspace units.
    ax : matplotlib Axes, optional
        Where to draw; a new figure is made when omitted.
    arm : Arm, optional
        When given, its base is marked with a square.
    start, goal : (x, y), optional
        Workspace points (e.g. the tip's start and goal), marked with a green circle and a
        red star.
    legend : bool
        Add a small legend naming what was drawn.
    **style
        Patch properties for the obstacles (see :func:`draw_obstacles`).

    Returns
    -------
    list of Artist
        The wall outline, the obstacle patches, then the markers and the legend (when drawn).

    Examples
    --------
    >>> from course_lib import Arm, Workspace, Circle
    >>> fig, ax = plt.subplots()
    >>> ws = Workspace(obstacles=[Circle((40, 55), 8)])
    >>> artists = draw_workspace(ws, ax=ax, arm=Arm(35, 35, base=(50, 10)), goal=(60, 40))
    >>> ax.get_xlabel(), ax.get_aspect()
    ('x (units)', 1.0)
    >>> plt.close(fig)
    """
    ax = _new_axes(ax)
    xmin, xmax, ymin, ymax = workspace.bounds
    walls = patches.Rectangle(
        (xmin, ymin),
        xmax - xmin,
        ymax - ymin,
        fill=False,
        edgecolor="k",
        linewidth=2.0,
        label="walls",
        zorder=1,
    )
    ax.add_patch(walls)
    drawn: list[Artist] = [walls]
    drawn += draw_obstacles(workspace, ax=ax, **style)
    if arm is not None:
        (base,) = ax.plot(*arm.base, "s", color="k", markersize=8, label="base", zorder=4)
        drawn.append(base)
    if start is not None:
        sx, sy = np.asarray(start, dtype=float)
        (s,) = ax.plot(sx, sy, "o", color=START_COLOR, markersize=8, label="start", zorder=5)
        drawn.append(s)
    if goal is not None:
        gx, gy = np.asarray(goal, dtype=float)
        (g,) = ax.plot(gx, gy, "*", color=GOAL_COLOR, markersize=13, label="goal", zorder=5)
        drawn.append(g)
    mx = 0.05 * (xmax - xmin)
    my = 0.05 * (ymax - ymin)
    ax.set_xlim(xmin - mx, xmax + mx)
    ax.set_ylim(ymin - my, ymax + my)
    _style_workspace_axes(ax)
    if legend and len(drawn) > 1:
        drawn.append(ax.legend(loc="upper right", fontsize="small", framealpha=0.85))
    return drawn


# --------------------------------------------------------------------------- the arm


def arm_xy(arm: Arm, q: ArrayLike) -> NDArray[np.float64]:
    """The polyline base -> elbow -> tip of the arm at ``q``, from :meth:`Arm.forward`.

    Parameters
    ----------
    arm : Arm
    q : array_like, shape (2,) or (M, 2)
        Configuration(s) ``(alpha, beta)`` in radians.

    Returns
    -------
    ndarray, shape (3, 2) or (M, 3, 2)
        Base, elbow and tip positions in workspace units.

    Examples
    --------
    >>> from course_lib import Arm
    >>> arm_xy(Arm(35, 35, base=(50, 10)), [np.pi / 2, 0.0]).round(6).tolist()
    [[50.0, 10.0], [50.0, 45.0], [50.0, 80.0]]
    """
    q = np.asarray(q, dtype=float)
    if q.shape[-1:] != (2,) or q.ndim not in (1, 2):
        raise ValueError(f"q must have shape (2,) or (M, 2), got {q.shape}")
    elbow, tip = arm.forward(q[..., 0], q[..., 1])
    base = np.broadcast_to(np.asarray(arm.base, dtype=float), elbow.shape)
    return np.stack([base, elbow, tip], axis=-2)


def draw_arm(
    arm: Arm,
    q: ArrayLike,
    *,
    ax: Axes | None = None,
    fade: bool = True,
    color: str = ARM_COLOR,
    linestyle: str = "-",
    label: str | None = None,
    min_alpha: float = 0.15,
    **style,
) -> list[Artist]:
    """Draw the arm's links, joints and tip at one pose or along several.

    Parameters
    ----------
    arm : Arm
        Link lengths and base (workspace units); positions come from ``arm.forward``.
    q : array_like, shape (2,) or (M, 2)
        Configuration(s) ``(alpha, beta)`` in radians.
    ax : matplotlib Axes, optional
        Where to draw; a new figure (equal aspect) is made when omitted.
    fade : bool
        With several poses, draw earlier ones lighter (opacity rising from ``min_alpha`` to 1)
        so the direction of motion shows.
    color, linestyle : str
        Line colour and style of the links (e.g. ``"--"`` for a second elbow branch).
    label : str, optional
        Legend label, given to the last (most opaque) pose only.
    min_alpha : float
        Opacity of the first pose when fading.
    **style
        Further :class:`~matplotlib.lines.Line2D` properties (``linewidth``, ``markersize``...).

    Returns
    -------
    list of Line2D
        One line per pose; its vertices are ``[base, elbow, tip]``, joints marked.

    Examples
    --------
    >>> from course_lib import Arm
    >>> arm = Arm(35, 35, base=(50, 10))
    >>> fig, ax = plt.subplots()
    >>> (line,) = draw_arm(arm, [np.pi / 2, np.pi / 2], ax=ax)
    >>> line.get_xydata().round(6).tolist()
    [[50.0, 10.0], [50.0, 45.0], [85.0, 45.0]]
    >>> len(draw_arm(arm, [[0.5, 0.1], [1.0, 0.2], [1.5, 0.3]], ax=ax))
    3
    >>> plt.close(fig)
    """
    new = ax is None
    ax = _new_axes(ax)
    xy = arm_xy(arm, q)
    poses = xy[None] if xy.ndim == 2 else xy
    m = len(poses)
    if fade and m > 1:
        alphas = np.linspace(min_alpha, 1.0, m)
    else:
        alphas = np.ones(m)
    kw = {"linewidth": 3.0, "marker": "o", "markersize": 6, "solid_capstyle": "round"}
    kw.update(style)
    drawn: list[Artist] = []
    for k, (pose, a) in enumerate(zip(poses, alphas, strict=True)):
        (line,) = ax.plot(
            pose[:, 0],
            pose[:, 1],
            color=color,
            linestyle=linestyle,
            alpha=float(a),
            label=label if k == m - 1 else None,
            zorder=3,
            **kw,
        )
        drawn.append(line)
    if new:
        _style_workspace_axes(ax)
    return drawn


# --------------------------------------------------------------------------- C-space


def draw_cspace(
    cspace: CSpace, *, ax: Axes | None = None, legend: bool = True, **style
) -> list[Artist]:
    """Draw the occupancy grid: free configurations purple, occupied ones yellow.

    Parameters
    ----------
    cspace : CSpace
        ``occupied[i, j]`` is ``(alphas[i], betas[j])``; it is drawn transposed so that
        ``alpha`` runs along the horizontal axis and ``beta`` up the vertical one, in degrees.
    ax : matplotlib Axes, optional
        Where to draw; a new figure is made when omitted.
    legend : bool
        Add a small legend (outside the axes, on the right) saying which colour is which.
    **style
        Further :meth:`~matplotlib.axes.Axes.imshow` options (``alpha``, ``interpolation``...).

    Returns
    -------
    list of Artist
        The image (its data is ``cspace.occupied.T``) and the legend when drawn.

    Examples
    --------
    >>> from course_lib import Arm, Workspace, Circle, build_cspace
    >>> ws = Workspace(obstacles=[Circle((40, 55), 8)])
    >>> cs = build_cspace(Arm(35, 35, base=(50, 10)), ws, resolution_deg=10)
    >>> fig, ax = plt.subplots()
    >>> im = draw_cspace(cs, ax=ax)[0]
    >>> bool(np.array_equal(im.get_array(), cs.occupied.T)), ax.get_xlabel()
    (True, 'alpha (deg)')
    >>> plt.close(fig)
    """
    ax = _new_axes(ax)
    kw = {"interpolation": "nearest"}
    kw.update(style)
    im = ax.imshow(
        cspace.occupied.T,
        origin="lower",
        extent=cspace.extent_deg,
        cmap=CSPACE_CMAP,
        vmin=0,
        vmax=1,
        **kw,
    )
    _style_cspace_axes(ax, cspace)
    drawn: list[Artist] = [im]
    if legend:
        colours = {"free": FREE_COLOR, "occupied": OCCUPIED_COLOR}
        drawn.append(_patch_legend(ax, colours, loc="upper left", bbox_to_anchor=(1.02, 1.0)))
    return drawn


# --------------------------------------------------------------------------- potential field


def clip_potential(
    potential: ArrayLike, clip: float | None = None, *, percentile: float = 90
) -> tuple[NDArray[np.float64], float]:
    """The potential with ``inf`` and huge values cut to a ceiling, for plotting.

    Near an obstacle the repulsive term grows without bound and occupied cells are ``inf``;
    drawn as they are, they flatten everything else. Values above the ceiling (and every
    non-finite value) are replaced by it.

    Parameters
    ----------
    potential : array_like
        Potential values (any shape).
    clip : float, optional
        The ceiling. By default the ``percentile``-th percentile of the finite values.
    percentile : float
        Used when ``clip`` is None.

    Returns
    -------
    clipped : ndarray
        Same shape, all finite and ``<= ceiling``.
    ceiling : float

    Examples
    --------
    >>> z, top = clip_potential([0.0, 1.0, 2.0, 1e9, np.inf], clip=5.0)
    >>> z.tolist(), top
    ([0.0, 1.0, 2.0, 5.0, 5.0], 5.0)
    """
    z = np.asarray(potential, dtype=float)
    finite = np.isfinite(z)
    if clip is None:
        ceiling = float(np.percentile(z[finite], percentile)) if finite.any() else 1.0
    else:
        ceiling = float(clip)
    if not np.isfinite(ceiling):
        raise ValueError(f"clip must be finite, got {clip!r}")
    lo = float(z[finite].min()) if finite.any() else 0.0
    if ceiling <= lo:
        ceiling = lo + 1.0
    out = np.where(finite, np.minimum(z, ceiling), ceiling)
    return out, ceiling


def draw_field(
    potential: ArrayLike,
    cspace: CSpace,
    *,
    kind: str = "contour",
    ax: Axes | None = None,
    clip: float | None = None,
    levels: int | Sequence[float] = 20,
    stride: int | None = None,
    colorbar: bool = True,
    cmap: str = "viridis",
    filled: bool = False,
    **style,
) -> list[Artist]:
    """Draw a potential over ``(alpha, beta)`` as contours or as a 3-D surface.

    Parameters
    ----------
    potential : array_like, shape (N, N)
        ``potential[i, j]`` at ``(alphas[i], betas[j])`` (as from ``PotentialField.grid()``);
        occupied cells may be ``inf``.
    cspace : CSpace
        The grid the potential was sampled on (for the angles).
    kind : {"contour", "surface"}
        Contour lines (with a colour bar) or a 3-D surface.
    ax : matplotlib Axes, optional
        Where to draw. For ``"surface"`` it must be a 3-D axes
        (``fig.add_subplot(projection="3d")``); one is made when omitted.
    clip : float, optional
        Ceiling for the plotted values; ``inf`` and anything above become the ceiling, so
        obstacles show as a flat plateau. Default: the 90th percentile of the finite values
        (see :func:`clip_potential`).
    levels : int or sequence of float
        Contour levels (``"contour"`` only).
    stride : int, optional
        Use every ``stride``-th sample in each direction. By default all samples for
        contours and, for the surface, a stride that leaves at most 64 x 64 samples (fast to
        render).
    colorbar : bool
        Add a colour bar labelled "potential" (``"contour"`` only).
    cmap : str
        Colour map.
    filled : bool
        Filled contours instead of lines.
    **style
        Passed to ``contour`` / ``contourf`` / ``plot_surface``.

    Returns
    -------
    list of Artist
        The ``ContourSet`` or the surface, then the colour bar's Axes when one was added.

    Examples
    --------
    >>> from course_lib import CSpace
    >>> cs = CSpace.from_occupancy(np.zeros((36, 36), dtype=bool))
    >>> a, b = np.meshgrid(cs.alphas, cs.betas, indexing="ij")
    >>> bowl = 0.5 * ((a - np.pi) ** 2 + (b - np.pi) ** 2)
    >>> fig = plt.figure()
    >>> artists = draw_field(bowl, cs, ax=fig.add_subplot(1, 2, 1))
    >>> surf = draw_field(bowl, cs, kind="surface", ax=fig.add_subplot(1, 2, 2, projection="3d"))
    >>> surf[0].axes.get_zlabel()
    'potential'
    >>> plt.close(fig)
    """
    if kind not in ("contour", "surface"):
        raise ValueError(f'kind must be "contour" or "surface", got {kind!r}')
    z = np.asarray(potential, dtype=float)
    if z.shape != cspace.occupied.shape:
        raise ValueError(
            f"potential has shape {z.shape} but the C-space grid is {cspace.occupied.shape}"
        )
    z, ceiling = clip_potential(z, clip)
    n = z.shape[0]
    if stride is None:
        s = max(1, int(np.ceil(n / 64))) if kind == "surface" else 1
    else:
        s = int(stride)
        if s < 1:
            raise ValueError(f"stride must be >= 1, got {stride!r}")
    idx = np.r_[0:n:s]
    a_deg = np.degrees(cspace.alphas[idx])
    b_deg = np.degrees(cspace.betas[idx])
    z = z[np.ix_(idx, idx)]
    norm = colors.Normalize(vmin=float(z.min()), vmax=ceiling)
    drawn: list[Artist] = []
    if kind == "surface":
        ax = _new_axes(ax, projection="3d")
        if getattr(ax, "name", "") != "3d":
            raise ValueError('kind="surface" needs a 3-D axes: add_subplot(projection="3d")')
        aa, bb = np.meshgrid(a_deg, b_deg, indexing="ij")
        kw = {"linewidth": 0, "antialiased": False, "rstride": 1, "cstride": 1}
        kw.update(style)
        surf = ax.plot_surface(aa, bb, z, cmap=cmap, norm=norm, **kw)
        ax.set_xlim(0, 360)
        ax.set_ylim(0, 360)
        ax.set_zlim(norm.vmin, ceiling)
        ax.set_xticks([0, 90, 180, 270, 360])
        ax.set_yticks([0, 90, 180, 270, 360])
        ax.set_xlabel(ALPHA_LABEL)
        ax.set_ylabel(BETA_LABEL)
        ax.set_zlabel("potential")
        drawn.append(surf)
        return drawn
    ax = _new_axes(ax)
    if isinstance(levels, (int, np.integer)):
        levels = np.linspace(norm.vmin, ceiling, int(levels))
    draw = ax.contourf if filled else ax.contour
    cs = draw(a_deg, b_deg, z.T, levels=levels, cmap=cmap, norm=norm, **style)
    _style_cspace_axes(ax, cspace)
    ax.set_aspect("equal")
    drawn.append(cs)
    if colorbar:
        sm = plt.cm.ScalarMappable(norm=norm, cmap=cs.cmap)
        cbar = ax.figure.colorbar(sm, ax=ax, label="potential", shrink=0.9)
        drawn.append(cbar.ax)
    return drawn


# --------------------------------------------------------------------------- wave-front


def draw_basin_map(
    outcomes: ArrayLike, cspace: CSpace, *, ax: Axes | None = None, legend: bool = True
) -> list[Artist]:
    """Colour every C-space cell by how descent from it ended (``descent.basin_map``).

    Parameters
    ----------
    outcomes : array_like of str, shape (N, N)
        ``"occupied"`` or a descent status per cell, ``outcomes[i, j]`` for
        ``(alphas[i], betas[j])``.
    cspace : CSpace
        The grid the outcomes belong to (for the extent, in degrees).
    ax : matplotlib Axes, optional
        Where to draw; a new figure is made when omitted.
    legend : bool
        Add a legend of the outcomes, outside the axes on the right.

    Returns
    -------
    list of Artist
        The image (its data are indices into :data:`BASIN_COLORS`) and the legend.

    Examples
    --------
    >>> from course_lib import CSpace
    >>> cs = CSpace.from_occupancy(np.eye(3, dtype=bool))
    >>> out = np.where(cs.occupied, "occupied", "reached")
    >>> draw_basin_map(out, cs)[0].get_array().tolist()
    [[0, 1, 1], [1, 0, 1], [1, 1, 0]]
    """
    names = list(BASIN_COLORS)
    out = np.asarray(outcomes)
    if out.shape != cspace.occupied.shape:
        raise ValueError(f"outcomes must have shape {cspace.occupied.shape}, got {out.shape}")
    unknown = set(np.unique(out)) - set(names)
    if unknown:
        raise ValueError(f"unknown outcomes {sorted(unknown)}; expected some of {names}")
    codes = np.zeros(out.shape, dtype=int)
    for k, name in enumerate(names):
        codes[out == name] = k
    ax = _new_axes(ax)
    im = ax.imshow(
        codes.T,
        origin="lower",
        extent=cspace.extent_deg,
        interpolation="nearest",
        cmap=colors.ListedColormap(list(BASIN_COLORS.values())),
        vmin=-0.5,
        vmax=len(names) - 0.5,
    )
    _style_cspace_axes(ax, cspace)
    drawn: list[Artist] = [im]
    if legend:
        drawn.append(_patch_legend(ax, BASIN_COLORS, loc="upper left", bbox_to_anchor=(1.02, 1.0)))
    return drawn


def wavefront_layers(grid: ArrayLike) -> tuple[NDArray, np.ma.MaskedArray]:
    """The two image layers of :func:`draw_wavefront`, transposed for ``imshow``.

    Returns ``(background, waves)``: ``background`` is 1 on obstacle cells and 0 elsewhere;
    ``waves`` holds the wave values, masked where there is none (obstacles, unreached).
    An explorer updates a drawn map with ``bg.set_data(background)``, ``im.set_data(waves)``.

    Examples
    --------
    >>> bg, waves = wavefront_layers(np.array([[2, 1], [0, 3]]))
    >>> bg.tolist(), waves.filled(-1).tolist()
    ([[0, 0], [1, 0]], [[2, -1], [-1, 3]])
    """
    g = np.asarray(grid)
    background = (g == 1).astype(np.uint8).T
    waves = np.ma.masked_less(g, 2).T
    return background, waves


def draw_wavefront(
    grid: ArrayLike,
    cspace: CSpace,
    *,
    ax: Axes | None = None,
    colorbar: bool = True,
    legend: bool = True,
    cmap: str = "viridis",
) -> list[Artist]:
    """Draw a wave-front grid: reached cells coloured by wave value, the rest solid.

    Parameters
    ----------
    grid : array_like of int, shape (N, N)
        As from :func:`course_lib.wavefront.wavefront`: 1 obstacle, 0 free but never reached,
        2 the goal, ``2 + k`` a cell ``k`` Moore steps from the goal. ``grid[i, j]`` is
        ``(alphas[i], betas[j])``.
    cspace : CSpace
        The grid's C-space (for the angles in degrees).
    ax : matplotlib Axes, optional
        Where to draw; a new figure is made when omitted.
    colorbar : bool
        Add a colour bar "wave value (steps to goal + 2)".
    legend : bool
        Add a legend for obstacle (dark) and unreached (light grey) cells.
    cmap : str
        Colour map for the wave values.

    Returns
    -------
    list of Artist
        The background image (obstacle / unreached), the wave image, then the colour bar's
        Axes and the legend when drawn.

    Examples
    --------
    >>> from course_lib import CSpace
    >>> cs = CSpace.from_occupancy(np.zeros((4, 4), dtype=bool))
    >>> grid = np.array([[2, 3, 4, 1], [3, 3, 4, 1], [4, 4, 4, 1], [1, 1, 1, 0]])
    >>> fig, ax = plt.subplots()
    >>> bg, wave = draw_wavefront(grid, cs, ax=ax)[:2]
    >>> int(wave.get_array().max()), int(wave.get_array().count())
    (4, 9)
    >>> plt.close(fig)
    """
    g = np.asarray(grid)
    if g.shape != cspace.occupied.shape:
        raise ValueError(
            f"grid has shape {g.shape} but the C-space grid is {cspace.occupied.shape}"
        )
    ax = _new_axes(ax)
    background, waves = wavefront_layers(g)
    bg = ax.imshow(
        background,
        origin="lower",
        extent=cspace.extent_deg,
        cmap=colors.ListedColormap([WAVE_UNREACHED_COLOR, WAVE_OBSTACLE_COLOR]),
        vmin=0,
        vmax=1,
        interpolation="nearest",
    )
    wave_cmap = plt.get_cmap(cmap).with_extremes(bad=(0, 0, 0, 0))
    top = int(g.max()) if g.max() >= 2 else 3
    wave = ax.imshow(
        waves,
        origin="lower",
        extent=cspace.extent_deg,
        cmap=wave_cmap,
        vmin=2,
        vmax=max(top, 3),
        interpolation="nearest",
    )
    _style_cspace_axes(ax, cspace)
    drawn: list[Artist] = [bg, wave]
    if colorbar:
        cbar = ax.figure.colorbar(wave, ax=ax, label="wave value (steps to goal + 2)", shrink=0.9)
        drawn.append(cbar.ax)
    if legend:
        colours = {"obstacle": WAVE_OBSTACLE_COLOR, "unreached": WAVE_UNREACHED_COLOR}
        # below the axis label, clear of any title
        drawn.append(
            _patch_legend(ax, colours, loc="upper center", bbox_to_anchor=(0.5, -0.13), ncols=2)
        )
    return drawn


# --------------------------------------------------------------------------- paths


def path_deg_for_plot(path: ArrayLike) -> NDArray[np.float64]:
    """A C-space path in degrees in ``[0, 360)``, with a NaN row wherever it wraps.

    Joint angles are periodic: a path crossing 360 -> 0 deg reappears at the other edge of
    the map. Consecutive points more than 180 deg apart in either joint are split by a row
    of NaN so the plotted line breaks instead of crossing the whole map.

    Parameters
    ----------
    path : array_like, shape (M, 2)
        Configurations in radians.

    Returns
    -------
    ndarray, shape (M + breaks, 2)
        Degrees, ready for ``ax.plot(*p.T)``.

    Examples
    --------
    >>> p = path_deg_for_plot(np.radians([[350, 10], [358, 10], [2, 10], [6, 10]]))
    >>> p.round(6).tolist()
    [[350.0, 10.0], [358.0, 10.0], [nan, nan], [2.0, 10.0], [6.0, 10.0]]
    """
    p = np.asarray(path, dtype=float)
    if p.ndim != 2 or p.shape[1] != 2:
        raise ValueError(f"path must have shape (M, 2), got {p.shape}")
    d = np.mod(np.degrees(p), 360.0)
    d[np.isclose(d, 360.0)] = 0.0
    if len(d) < 2:
        return d
    jumps = np.flatnonzero(np.any(np.abs(np.diff(d, axis=0)) > 180.0, axis=1)) + 1
    return np.insert(d, jumps, np.nan, axis=0)


def draw_path(
    path: ArrayLike,
    *,
    ax: Axes | None = None,
    color: str = PATH_COLOR,
    label: str | None = "path",
    markers: bool = True,
    **style,
) -> list[Artist]:
    """Draw a C-space path (degrees), broken where it wraps across 0/360 deg.

    Parameters
    ----------
    path : array_like, shape (M, 2)
        Configurations ``(alpha, beta)`` in radians, start first (e.g. ``PlanResult.path``).
    ax : matplotlib Axes, optional
        Where to draw, typically over :func:`draw_cspace`; a new figure is made when omitted.
    color : str
        Line colour.
    label : str, optional
        Legend label of the line.
    markers : bool
        Mark the start (green circle) and the end (red cross: where the path stops).
    **style
        Further :class:`~matplotlib.lines.Line2D` properties for the line.

    Returns
    -------
    list of Line2D
        The path line, then the start and end markers.

    Examples
    --------
    >>> fig, ax = plt.subplots()
    >>> line, start, end = draw_path(np.radians([[350, 10], [358, 20], [4, 30]]), ax=ax)
    >>> bool(np.isnan(line.get_xdata()).any()), ax.get_xlabel()
    (True, 'alpha (deg)')
    >>> plt.close(fig)
    """
    new = ax is None
    ax = _new_axes(ax)
    d = path_deg_for_plot(path)
    kw = {"linewidth": 2.0}
    kw.update(style)
    (line,) = ax.plot(d[:, 0], d[:, 1], color=color, label=label, zorder=4, **kw)
    drawn: list[Artist] = [line]
    if markers and len(d):
        first = d[0]
        last = d[-1]
        (s,) = ax.plot(*first, "o", color=START_COLOR, markeredgecolor="w", markersize=8, zorder=5)
        (e,) = ax.plot(*last, "X", color=GOAL_COLOR, markeredgecolor="w", markersize=10, zorder=6)
        drawn += [s, e]
    if new:
        ax.set_xlim(0, 360)
        ax.set_ylim(0, 360)
        ax.set_xticks([0, 90, 180, 270, 360])
        ax.set_yticks([0, 90, 180, 270, 360])
        ax.set_aspect("equal")
    ax.set_xlabel(ALPHA_LABEL)
    ax.set_ylabel(BETA_LABEL)
    return drawn


def _pose_indices(m: int, count: int) -> NDArray[np.intp]:
    """Up to ``count`` evenly spaced indices into ``m`` items, first and last included."""
    if m == 0 or count <= 0:
        return np.zeros(0, dtype=np.intp)
    return np.unique(np.linspace(0, m - 1, min(m, count)).round().astype(np.intp))


def draw_path_workspace(
    arm: Arm,
    path: ArrayLike,
    *,
    ax: Axes | None = None,
    poses: int = 3,
    color: str = PATH_COLOR,
    label: str | None = "tip path",
    **style,
) -> list[Artist]:
    """Draw the trace of the arm's tip along a C-space path, and the arm at a few poses.

    Parameters
    ----------
    arm : Arm
        Tip positions come from ``arm.forward`` (workspace units).
    path : array_like, shape (M, 2)
        Configurations in radians, start first.
    ax : matplotlib Axes, optional
        Where to draw, typically over :func:`draw_workspace`; a new figure is made when omitted.
    poses : int
        How many arm poses to draw, evenly spaced along the path (first and last included),
        earlier ones lighter; 0 draws only the trace.
    color : str
        Colour of the tip trace.
    label : str, optional
        Legend label of the trace.
    **style
        Further :class:`~matplotlib.lines.Line2D` properties for the trace.

    Returns
    -------
    list of Line2D
        The tip trace, then the arm poses.

    Examples
    --------
    >>> from course_lib import Arm
    >>> arm = Arm(35, 35, base=(50, 10))
    >>> path = np.column_stack([np.linspace(0.5, 2.5, 30), np.full(30, 0.4)])
    >>> fig, ax = plt.subplots()
    >>> trace, *arms = draw_path_workspace(arm, path, ax=ax, poses=3)
    >>> bool(np.allclose(trace.get_xydata(), arm.forward(path[:, 0], path[:, 1])[1])), len(arms)
    (True, 3)
    >>> plt.close(fig)
    """
    new = ax is None
    ax = _new_axes(ax)
    p = np.asarray(path, dtype=float)
    if p.ndim != 2 or p.shape[1] != 2:
        raise ValueError(f"path must have shape (M, 2), got {p.shape}")
    _, tips = arm.forward(p[:, 0], p[:, 1])
    kw = {"linewidth": 2.0}
    kw.update(style)
    (trace,) = ax.plot(tips[:, 0], tips[:, 1], color=color, label=label, zorder=4, **kw)
    drawn: list[Artist] = [trace]
    idx = _pose_indices(len(p), poses)
    if len(idx):
        drawn += draw_arm(arm, p[idx], ax=ax, fade=True)
    if new:
        _style_workspace_axes(ax)
    return drawn


def animate_path(
    arm: Arm,
    workspace: Workspace,
    path: ArrayLike,
    *,
    interval: int = 50,
    max_frames: int = 60,
    figsize: tuple[float, float] = (5.0, 5.0),
    dpi: float = 72,
) -> animation.FuncAnimation:
    """An animation of the arm following a C-space path through its workspace.

    The path is subsampled to at most ``max_frames`` evenly spaced frames (first and last
    included). The figure is closed before returning, so a notebook shows only the
    animation: ``HTML(anim.to_jshtml())``.

    Parameters
    ----------
    arm : Arm
    workspace : Workspace
        Drawn once as the background, with the tip's start and goal marked.
    path : array_like, shape (M, 2)
        Configurations in radians, start first.
    interval : int
        Delay between frames in milliseconds.
    max_frames : int
        Upper bound on the number of frames.
    figsize : (float, float)
        Figure size in inches.
    dpi : float
        Resolution of each frame; every frame is stored as a PNG in the notebook, so the
        default is modest (about 20 KB a frame at the default size).

    Returns
    -------
    matplotlib.animation.FuncAnimation
        Its ``frame_seq`` has one frame per drawn pose.

    Examples
    --------
    >>> from course_lib import Arm, Workspace
    >>> arm = Arm(35, 35, base=(50, 10))
    >>> path = np.column_stack([np.linspace(0.5, 2.5, 200), np.full(200, 0.4)])
    >>> anim = animate_path(arm, Workspace(), path, max_frames=4)
    >>> html = anim.to_jshtml()
    >>> "<script" in html
    True
    """
    p = np.asarray(path, dtype=float)
    if p.ndim != 2 or p.shape[1] != 2 or len(p) == 0:
        raise ValueError(f"path must have shape (M, 2) with M >= 1, got {p.shape}")
    if max_frames < 1:
        raise ValueError(f"max_frames must be >= 1, got {max_frames!r}")
    idx = _pose_indices(len(p), max_frames)
    xy = arm_xy(arm, p[idx])
    _, tips = arm.forward(p[:, 0], p[:, 1])
    fig, ax = plt.subplots(figsize=figsize, dpi=dpi)
    draw_workspace(workspace, ax=ax, arm=arm, start=tips[0], goal=tips[-1])
    fig.tight_layout()  # keep the axis labels inside small figures
    (trace,) = ax.plot([], [], color=PATH_COLOR, linewidth=1.5, zorder=3)
    (link,) = ax.plot([], [], color=ARM_COLOR, linewidth=3.0, marker="o", markersize=6, zorder=4)
    tip_idx = idx

    def frame(k: int) -> list[Line2D]:
        link.set_data(xy[k, :, 0], xy[k, :, 1])
        upto = tips[: tip_idx[k] + 1]
        trace.set_data(upto[:, 0], upto[:, 1])
        return [link, trace]

    frame(0)
    anim = animation.FuncAnimation(fig, frame, frames=len(idx), interval=interval, blit=False)
    plt.close(fig)
    return anim
