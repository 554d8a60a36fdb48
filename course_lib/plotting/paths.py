"""Drawing paths: over the C-space, as the tip's trace in the room, and as an animation."""

from __future__ import annotations

from collections.abc import Mapping

import matplotlib.pyplot as plt
import numpy as np
from matplotlib import animation, cbook
from matplotlib.artist import Artist
from matplotlib.axes import Axes
from matplotlib.lines import Line2D
from numpy.typing import ArrayLike, NDArray

from .._validate import integer, number, pair
from .._validate import path as valid_path
from ..geometry import Workspace
from ..kinematics import Arm
from ._style import (
    ALPHA_LABEL,
    ARM_COLOR,
    BETA_LABEL,
    GOAL_COLOR,
    PATH_COLOR,
    START_COLOR,
    _colour,
    _flags,
    _label,
    _need,
    _new_axes,
    _style_workspace_axes,
    _text,
)
from .workspace import arm_xy, draw_arm, draw_workspace

__all__ = [
    "path_deg_for_plot",
    "draw_path",
    "draw_path_workspace",
    "animate_path",
    "draw_length_bars",
]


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
    p = valid_path("path", path)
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
    d = path_deg_for_plot(path)
    _colour("color", color, none=True)
    _label("label", label)
    _flags(markers=markers)
    new = ax is None
    ax = _new_axes(ax)
    kw = {"linewidth": 2.0, **cbook.normalize_kwargs(style, Line2D)}  # lw= as well as linewidth=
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
    _need("arm", arm, Arm)
    p = valid_path("path", path)
    poses = integer("poses", poses, low=0)
    _colour("color", color, none=True)
    _label("label", label)
    new = ax is None
    ax = _new_axes(ax)
    _, tips = arm.forward(p[:, 0], p[:, 1])
    kw = {"linewidth": 2.0, **cbook.normalize_kwargs(style, Line2D)}  # lw= as well as linewidth=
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
    _need("arm", arm, Arm)
    _need("workspace", workspace, Workspace)
    p = valid_path("path", path)
    interval = integer("interval", interval, low=1)
    max_frames = integer("max_frames", max_frames, low=1)
    size = "a pair of positive finite numbers (width, height) in inches"
    figsize = pair("figsize", figsize, size)
    if min(figsize) <= 0:
        raise ValueError(f"figsize must be {size}, got {figsize!r}")
    dpi = number("dpi", dpi, low=0.0, strict=True)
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


def draw_length_bars(
    lengths: Mapping[str, Mapping[str, float | None]],
    *,
    ax: Axes | None = None,
    ylabel: str = "path length",
    xlabel: str = "set-up",
    missing: str = "not reached",
    width: float = 0.8,
) -> list[Artist]:
    """A grouped bar chart of path lengths: one group per set-up, one bar per planner.

    Parameters
    ----------
    lengths : mapping of str to mapping of str to float or None
        ``lengths[setup][planner]``; every set-up names the same planners, in the same
        order. ``None`` (a planner that did not arrive) gets no bar but the word
        ``missing`` where the bar would stand.
    ax : matplotlib Axes, optional
        Where to draw; a new figure is made when omitted.
    ylabel, xlabel : str
        Axis labels; give ``ylabel`` with its unit, e.g. ``"path length (deg)"``.
    missing : str
        Text written in place of a missing bar.
    width : float
        Width of a whole group (all its bars), in units of the spacing between groups.

    Returns
    -------
    list of Artist
        The bars (planner by planner, set-up by set-up, missing ones skipped), then the
        texts for the missing ones.

    Examples
    --------
    >>> fig, ax = plt.subplots()
    >>> drawn = draw_length_bars(
    ...     {"A": {"descent": 110.0, "wave": 95.0}, "B": {"descent": None, "wave": 240.0}}, ax=ax
    ... )
    >>> [round(b.get_height()) for b in drawn[:3]], drawn[3].get_text()
    ([110, 95, 240], 'not reached')
    >>> plt.close(fig)
    """
    _text("ylabel", ylabel)
    _text("xlabel", xlabel)
    _text("missing", missing)
    width = number("width", width, low=0.0, strict=True)
    if not isinstance(lengths, Mapping) or not lengths:
        raise TypeError(f"lengths must be a non-empty mapping of set-ups, got {lengths!r:.60}")
    setups = list(lengths)
    planners = list(lengths[setups[0]])
    for name in setups:
        if list(lengths[name]) != planners:
            raise ValueError(
                f"lengths[{name!r}] names {list(lengths[name])}, expected {planners} "
                "(every set-up the same planners, in the same order)"
            )
    ax = _new_axes(ax)
    bar = width / len(planners)
    offsets = (np.arange(len(planners)) - (len(planners) - 1) / 2) * bar
    bars: list[Artist] = []
    texts: list[Artist] = []
    for k, planner in enumerate(planners):
        labelled = False
        for i, name in enumerate(setups):
            value = lengths[name][planner]
            x = i + offsets[k]
            if value is None:
                texts.append(
                    ax.text(
                        x,
                        0.02,
                        missing,
                        rotation=90,
                        ha="center",
                        va="bottom",
                        fontsize="small",
                        transform=ax.get_xaxis_transform(),
                    )
                )
                continue
            (rect,) = ax.bar(
                x, float(value), bar, color=f"C{k}", label=None if labelled else planner
            )
            labelled = True
            bars.append(rect)
    ax.set_xticks(np.arange(len(setups)), setups)
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    return bars + texts
