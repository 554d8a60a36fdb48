"""The course's colours, axis labels and the small helpers every drawer shares (private)."""

from __future__ import annotations

from typing import Any

import matplotlib
import matplotlib.pyplot as plt
from matplotlib import colors, patches, transforms
from matplotlib.artist import Artist
from matplotlib.axes import Axes
from matplotlib.legend import Legend

from .._validate import flag, instance
from ..cspace import CSpace

FREE_COLOR = "#440154"
OCCUPIED_COLOR = "#fde725"
CSPACE_CMAP = colors.ListedColormap([FREE_COLOR, OCCUPIED_COLOR], name="cspace")

#: Wave-front map colours for the cells that carry no wave value.
WAVE_OBSTACLE_COLOR = "#2b2b2b"
WAVE_UNREACHED_COLOR = "#bdbdbd"

#: Colours of a basin-of-success map, by outcome.
BASIN_COLORS = {
    "occupied": "0.25",
    "reached": "#1b9e77",
    "local_minimum": "#e41a1c",
    "collision": "#ffd92f",
    "max_iterations": "#984ea3",
}
START_COLOR = "#4daf4a"
GOAL_COLOR = "#a50f15"
ARM_COLOR = "C0"
PATH_COLOR = "#ff4f4f"

ALPHA_LABEL = "alpha (deg)"
BETA_LABEL = "beta (deg)"
X_LABEL = "x (units)"
Y_LABEL = "y (units)"


def _need(name: str, value: Any, kind: type | tuple[type, ...]) -> Any:
    """``value`` when it is a ``kind``, else the library's ``TypeError`` naming the argument.

    >>> _need("cspace", None, CSpace)
    Traceback (most recent call last):
    ...
    TypeError: cspace must be a CSpace, got NoneType None
    """
    return instance(name, value, kind)


def _on_grid(name: str, shape: tuple[int, ...], cspace: CSpace) -> None:
    """A ``ValueError`` naming ``name`` unless ``shape`` is the C-space grid's ``(N, N)``.

    The one rule for every grid drawn over a C-space (labels, a potential, outcomes).

    >>> _on_grid("labels", (3, 3), CSpace.from_occupancy([[0, 1], [1, 0]]))
    Traceback (most recent call last):
    ...
    ValueError: labels has shape (3, 3) but the C-space grid is (2, 2)
    """
    grid = cspace.occupied.shape
    if shape != grid:
        raise ValueError(f"{name} has shape {shape} but the C-space grid is {grid}")


def _colour(name: str, value: Any, *, none: bool = False) -> Any:
    """``value`` when matplotlib takes it as a colour (``None`` too when ``none``).

    A string or a tuple that is not a colour is a ``ValueError``; anything else (a number, a
    bool, ``None``) a ``TypeError``; both name the argument.

    >>> _colour("color", "0.6")
    '0.6'
    >>> _colour("color", 1)  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    TypeError: color must be a matplotlib colour (a name, "0.6", ...), got int 1
    """
    if value is None and none:
        return value
    if colors.is_color_like(value) and not isinstance(value, (bool, int, float)):
        return value
    rule = 'a matplotlib colour (a name, "0.6", "#rrggbb" or an RGB(A) tuple)'
    if isinstance(value, (str, tuple, list)):
        raise ValueError(f"{name} must be {rule}, got {value!r:.60}")
    raise TypeError(f"{name} must be {rule}, got {type(value).__name__} {value!r:.60}")


def _label(name: str, value: Any, *, none: bool = True) -> Any:
    """``value`` when it is a non-empty string (or ``None``, no label, when ``none``).

    >>> _label("label", "path")
    'path'
    >>> _label("label", "")
    Traceback (most recent call last):
    ...
    ValueError: label must be a non-empty string or None, got ''
    """
    if value is None and none:
        return value
    rule = "a non-empty string" + (" or None" if none else "")
    instance(name, value, str, rule)
    if not value:
        raise ValueError(f"{name} must be {rule}, got ''")
    return value


def _text(name: str, value: Any) -> str:
    """``value`` when it is a string (``""`` too: no text), else a ``TypeError`` naming it.

    >>> _text("xlabel", 3)
    Traceback (most recent call last):
    ...
    TypeError: xlabel must be a string, got int 3
    """
    return instance(name, value, str, "a string")


def _cmap(name: str, value: Any) -> Any:
    """``value`` when it is a registered colour map's name, a Colormap, or None (the default).

    >>> _cmap("cmap", "no such map")  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    ValueError: cmap must be the name of a matplotlib colour map ("viridis", ...), got 'no such map'
    """
    if value is None or isinstance(value, colors.Colormap):
        return value
    rule = 'the name of a matplotlib colour map ("viridis", ...)'
    instance(name, value, str, rule + " or a Colormap")
    if value not in matplotlib.colormaps:
        raise ValueError(f"{name} must be {rule}, got {value!r:.60}")
    return value


def _flags(**values: Any) -> None:
    """Each keyword's value must be a flag (True or False); the error names the keyword."""
    for name, value in values.items():
        flag(name, value)


def _new_axes(
    ax: Axes | None, *, projection: str | None = None, figsize: tuple[float, float] | None = None
) -> Axes:
    """``ax`` itself, or the axes of a new pyplot figure when ``ax`` is None."""
    if ax is not None:
        return _need("ax", ax, Axes)
    fig = plt.figure(figsize=figsize)
    return fig.add_subplot(projection=projection)


def _patch_legend(ax: Axes, colours: dict[str, str], **placement) -> Artist:
    """A small legend of colour patches, edged grey so light colours still show."""
    handles = [patches.Patch(facecolor=c, edgecolor="0.5", label=n) for n, c in colours.items()]
    return ax.legend(handles=handles, fontsize="small", borderaxespad=0.0, **placement)


def _legend_below(ax: Axes, colours: dict[str, str]) -> Artist:
    """A one-row patch legend under the axes, a fixed distance below the x label.

    The offset is in points, so it clears the tick labels and the x label at any figure
    size; the legend is kept as an artist, so a later ``ax.legend()`` adds a second legend
    instead of replacing this one.
    """
    below = transforms.offset_copy(ax.transAxes, fig=ax.figure, y=-42, units="points")
    handles = [patches.Patch(facecolor=c, edgecolor="0.5", label=n) for n, c in colours.items()]
    leg = Legend(
        ax,
        handles,
        list(colours),
        loc="upper center",
        bbox_to_anchor=(0.5, 0.0),
        bbox_transform=below,
        ncols=len(colours),
        fontsize="small",
        borderaxespad=0.0,
    )
    ax.add_artist(leg)
    leg.set_clip_on(False)  # add_artist clips to the axes, and the legend is outside them
    return leg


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
