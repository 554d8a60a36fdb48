"""Drawing over the configuration space: occupancy, wave-front labels, basin maps, markers."""

from __future__ import annotations

from collections.abc import Callable, Mapping

import matplotlib.pyplot as plt
import numpy as np
from matplotlib import colors
from matplotlib.artist import Artist
from matplotlib.axes import Axes
from numpy.typing import ArrayLike, NDArray

from .._validate import configuration, configurations, finite_array, function, number
from ..cspace import CSpace
from ._style import (
    BASIN_COLORS,
    CSPACE_CMAP,
    FREE_COLOR,
    GOAL_COLOR,
    OCCUPIED_COLOR,
    START_COLOR,
    WAVE_OBSTACLE_COLOR,
    WAVE_UNREACHED_COLOR,
    _cmap,
    _colour,
    _flags,
    _legend_below,
    _need,
    _new_axes,
    _on_grid,
    _patch_legend,
    _style_cspace_axes,
)

__all__ = [
    "draw_cspace",
    "draw_occupied",
    "mark_configs",
    "draw_basin_map",
    "wavefront_layers",
    "draw_wavefront",
    "zoom_cspace",
]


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
    _need("cspace", cspace, CSpace)
    _flags(legend=legend)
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
    _need("cspace", cspace, CSpace)
    _flags(legend=legend)
    names = list(BASIN_COLORS)
    out = np.asarray(outcomes)
    _on_grid("outcomes", out.shape, cspace)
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


def _wave_labels(labels: ArrayLike) -> NDArray:
    """``labels`` as an array (its own dtype), once it is a non-empty 2-D grid of integers."""
    rule = "a non-empty 2-D grid of integer wave labels"
    values = finite_array("labels", labels, rule)
    if values.ndim != 2 or values.size == 0:
        raise ValueError(f"labels must be {rule}, got shape {values.shape}")
    if not np.array_equal(values, np.round(values)):
        raise ValueError(f"labels must be {rule}; it holds a fraction")
    return np.asarray(labels)


def wavefront_layers(labels: ArrayLike) -> tuple[NDArray, np.ma.MaskedArray]:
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
    g = _wave_labels(labels)
    background = (g == 1).astype(np.uint8).T
    waves = np.ma.masked_less(g, 2).T
    return background, waves


def draw_wavefront(
    labels: ArrayLike,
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
    labels : array_like of int, shape (N, N)
        As from :func:`course_lib.wavefront.wavefront`: 1 obstacle, 0 free but never reached,
        2 the goal, ``2 + k`` a cell ``k`` Moore steps from the goal. ``labels[i, j]`` is
        ``(alphas[i], betas[j])``.
    cspace : CSpace
        The grid's C-space (for the angles in degrees).
    ax : matplotlib Axes, optional
        Where to draw; a new figure is made when omitted.
    colorbar : bool
        Add a colour bar "wave value (steps to goal + 2)".
    legend : bool
        Add a legend for obstacle (dark) and unreached (light grey) cells, below the axes
        and clear of the x label. It stays when the caller adds a legend of its own
        (``ax.legend()`` for markers, say).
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
    >>> labels = np.array([[2, 3, 4, 1], [3, 3, 4, 1], [4, 4, 4, 1], [1, 1, 1, 0]])
    >>> fig, ax = plt.subplots()
    >>> bg, wave = draw_wavefront(labels, cs, ax=ax)[:2]
    >>> int(wave.get_array().max()), int(wave.get_array().count())
    (4, 9)
    >>> plt.close(fig)
    """
    _need("cspace", cspace, CSpace)
    g = _wave_labels(labels)
    _flags(colorbar=colorbar, legend=legend)
    _cmap("cmap", cmap)
    _on_grid("labels", g.shape, cspace)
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
        colours = {"obstacle": WAVE_OBSTACLE_COLOR, "unreached (free)": WAVE_UNREACHED_COLOR}
        drawn.append(_legend_below(ax, colours))
    return drawn


def draw_occupied(
    cspace: CSpace, *, ax: Axes | None = None, color: str = "0.6", **style
) -> list[Artist]:
    """Lay the occupied cells over another C-space plot in one flat colour (grey).

    Over a contour plot of the potential the occupied region is blank, since the field is
    infinite there; this makes it solid, so a path can be seen stopping against it. Free
    cells stay transparent.

    Parameters
    ----------
    cspace : CSpace
        ``occupied[i, j]`` is ``(alphas[i], betas[j])``; drawn transposed, in degrees.
    ax : matplotlib Axes, optional
        Where to draw, typically over :func:`~course_lib.plotting.draw_field`; a new figure
        is made when omitted.
    color : str
        Colour of the occupied cells.
    **style
        Further :meth:`~matplotlib.axes.Axes.imshow` options (``alpha``, ``zorder``...).

    Returns
    -------
    list of Artist
        The image; its data is ``cspace.occupied.T``, masked where free.

    Examples
    --------
    >>> from course_lib import CSpace
    >>> cs = CSpace.from_occupancy(np.eye(3, dtype=bool))
    >>> fig, ax = plt.subplots()
    >>> (im,) = draw_occupied(cs, ax=ax)
    >>> im.get_array().mask.tolist()
    [[False, True, True], [True, False, True], [True, True, False]]
    >>> plt.close(fig)
    """
    _need("cspace", cspace, CSpace)
    _colour("color", color)
    new = ax is None
    ax = _new_axes(ax)
    occ = cspace.occupied.T
    kw = {"interpolation": "nearest", "zorder": 2}
    kw.update(style)
    im = ax.imshow(
        np.ma.masked_where(~occ, occ.astype(np.uint8)),
        origin="lower",
        extent=cspace.extent_deg,
        cmap=colors.ListedColormap([color]),
        vmin=0,
        vmax=1,
        **kw,
    )
    if new:  # an overlay leaves the limits and ticks of the plot below alone
        _style_cspace_axes(ax, cspace)
    return [im]


def _deg(q: ArrayLike, name: str) -> NDArray[np.float64]:
    """One configuration (radians) as a point of a C-space plot: degrees in [0, 360)."""
    a = configuration(name, q)
    d = np.mod(np.degrees(a), 360.0)
    return np.where(np.isclose(d, 360.0), 0.0, d)


def mark_configs(
    *,
    ax: Axes | None = None,
    start: ArrayLike | None = None,
    goal: ArrayLike | None = None,
    others: Mapping[str, ArrayLike] | None = None,
    height: Callable[[NDArray[np.float64]], float] | None = None,
    size: float = 1.0,
) -> list[Artist]:
    """Mark configurations on a C-space plot, always the same way.

    The start is a green circle and the goal a red star, both edged white so they show on
    any colour map; each of ``others`` is a circle in the next colour of the cycle. Every
    marker is labelled, so ``ax.legend()`` names them. Angles are wrapped into
    ``[0, 360)`` degrees, the range of the C-space plots.

    Parameters
    ----------
    ax : matplotlib Axes, optional
        Where to draw (2-D, or 3-D with ``height``); a new figure is made when omitted.
    start, goal : (alpha, beta), optional
        Configurations in radians (e.g. ``scenario.start_q()``).
    others : mapping of str to (alpha, beta), optional
        Further configurations, by legend label.
    height : callable, optional
        For a 3-D axes: the height of the marker over configuration ``q`` (radians), e.g.
        the clipped potential there.
    size : float
        Scale of every marker (1 is the course's size).

    Returns
    -------
    list of Line2D
        One marker per configuration: start, goal, then ``others`` in order.

    Examples
    --------
    >>> fig, ax = plt.subplots()
    >>> s, g = mark_configs(ax=ax, start=[0.0, np.pi / 2], goal=[-np.pi / 2, 0.0])
    >>> s.get_xydata().tolist(), g.get_xydata().tolist(), g.get_label()
    ([[0.0, 90.0]], [[270.0, 0.0]], 'goal')
    >>> plt.close(fig)
    """
    size = number("size", size, low=0.0, strict=True)
    if height is not None:
        function("height", height)
    for name, q in [("start", start), ("goal", goal), *(others or {}).items()]:
        if q is not None:
            _deg(q, name)
    ax = _new_axes(ax)
    marks: list[tuple[str, ArrayLike, dict]] = []
    if start is not None:
        marks.append(("start", start, {"marker": "o", "color": START_COLOR, "ms": 9}))
    if goal is not None:
        marks.append(("goal", goal, {"marker": "*", "color": GOAL_COLOR, "ms": 15}))
    for k, (name, q) in enumerate((others or {}).items()):
        marks.append((name, q, {"marker": "o", "color": f"C{k}", "ms": 9}))
    drawn: list[Artist] = []
    for name, q, kw in marks:
        d = _deg(q, name)
        z = [] if height is None else [float(height(np.asarray(q, dtype=float)))]
        kw = {**kw, "ms": kw["ms"] * size}
        (m,) = ax.plot(*d, *z, ls="none", mec="w", mew=1.2, label=name, zorder=10, **kw)
        drawn.append(m)
    return drawn


def zoom_cspace(
    *paths: ArrayLike, ax: Axes, margin: float = 30.0, ticks: float = 30.0
) -> tuple[tuple[float, float], tuple[float, float]]:
    """Zoom a C-space plot in on configurations: a square window round them, inside the plot.

    The window is centred on the configurations (all of ``paths`` together, in degrees as
    given) and its side is their larger extent plus ``margin`` degrees on either side; it is
    then moved, not shrunk, to lie inside ``[0, 360]`` (a side over 360 degrees becomes the
    whole plot). Ticks are set every ``ticks`` degrees first, because setting ticks resets
    the limits.

    Parameters
    ----------
    *paths : array_like, shape (..., 2)
        Configurations in radians: paths, or single configurations.
    ax : matplotlib Axes
        A C-space plot (:func:`draw_cspace`).
    margin : float
        Degrees left round the configurations on each side of the square (``>= 0``).
    ticks : float
        Degrees between ticks on both axes (``> 0``).

    Returns
    -------
    (xlim, ylim) : tuple of (float, float)
        The limits set, in degrees.

    Examples
    --------
    >>> fig, ax = plt.subplots()
    >>> path = np.radians([[100.0, 40.0], [140.0, 60.0]])
    >>> zoom_cspace(path, ax=ax, margin=10, ticks=10)
    ((90.0, 150.0), (20.0, 80.0))
    >>> zoom_cspace(np.radians([350.0, 5.0]), ax=ax, margin=20)  # moved inside [0, 360]
    ((320.0, 360.0), (0.0, 40.0))
    >>> plt.close(fig)
    """
    ax = _need("ax", ax, Axes)
    if not paths:
        raise TypeError("zoom_cspace needs at least one path or configuration to zoom in on")
    margin = number("margin", margin, low=0.0)
    ticks = number("ticks", ticks, low=0.0, strict=True)
    points = [configurations(f"paths[{k}]", p).reshape(-1, 2) for k, p in enumerate(paths)]
    drawn = np.degrees(np.vstack(points))
    if len(drawn) == 0:
        raise ValueError("paths hold no configuration to zoom in on")
    mid = (drawn.min(axis=0) + drawn.max(axis=0)) / 2
    half = min(float(np.ptp(drawn, axis=0).max()) / 2 + margin, 180.0)
    lo = np.clip(mid - half, 0.0, 360.0 - 2 * half)
    hi = lo + 2 * half
    marks = np.arange(0.0, 360.0 + ticks / 2, ticks)
    ax.set(xticks=marks, yticks=marks)  # first: setting ticks resets the limits
    xlim, ylim = (float(lo[0]), float(hi[0])), (float(lo[1]), float(hi[1]))
    ax.set(xlim=xlim, ylim=ylim)
    return xlim, ylim
