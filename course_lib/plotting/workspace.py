"""Drawing the room: walls, obstacles, the base, start and goal points, and the arm."""

from __future__ import annotations

import numpy as np
from matplotlib import patches
from matplotlib.artist import Artist
from matplotlib.axes import Axes
from numpy.typing import ArrayLike, NDArray

from .._validate import configurations, number, pair
from ..geometry import Circle, Obstacle, Rectangle, Workspace
from ..kinematics import Arm
from ._style import (
    ARM_COLOR,
    GOAL_COLOR,
    OCCUPIED_COLOR,
    START_COLOR,
    _colour,
    _flags,
    _label,
    _need,
    _new_axes,
    _style_workspace_axes,
)

__all__ = ["draw_obstacles", "draw_workspace", "arm_xy", "draw_arm"]


def _obstacle_patch(ob: Obstacle, **style) -> patches.Patch:
    if isinstance(ob, Circle):
        return patches.Circle(ob.center, ob.radius, **style)
    if isinstance(ob, Rectangle):
        return patches.Rectangle((ob.xmin, ob.ymin), ob.xmax - ob.xmin, ob.ymax - ob.ymin, **style)
    raise TypeError(f"cannot draw obstacle {ob!r}; expected a Circle or a Rectangle")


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
    >>> import matplotlib.pyplot as plt
    >>> fig, ax = plt.subplots()
    >>> (disc,) = draw_obstacles(Workspace(obstacles=[Circle((40, 55), 8)]), ax=ax)
    >>> disc.center, disc.radius
    ((40.0, 55.0), 8.0)
    >>> plt.close(fig)
    """
    _need("workspace", workspace, Workspace)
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
        Add a small legend naming what was drawn, outside the axes on the right (inside,
        it would cover part of the room).
    **style
        Patch properties for the obstacles (see :func:`draw_obstacles`).

    Returns
    -------
    list of Artist
        The wall outline, the obstacle patches, then the markers and the legend (when drawn).

    Examples
    --------
    >>> from course_lib import Arm, Workspace, Circle
    >>> import matplotlib.pyplot as plt
    >>> fig, ax = plt.subplots()
    >>> ws = Workspace(obstacles=[Circle((40, 55), 8)])
    >>> artists = draw_workspace(ws, ax=ax, arm=Arm(35, 35, base=(50, 10)), goal=(60, 40))
    >>> ax.get_xlabel(), ax.get_aspect()
    ('x (units)', 1.0)
    >>> plt.close(fig)
    """
    _need("workspace", workspace, Workspace)
    if arm is not None:
        _need("arm", arm, Arm)
    start = None if start is None else pair("start", start)
    goal = None if goal is None else pair("goal", goal)
    _flags(legend=legend)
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
        sx, sy = start
        (s,) = ax.plot(sx, sy, "o", color=START_COLOR, markersize=8, label="start", zorder=5)
        drawn.append(s)
    if goal is not None:
        gx, gy = goal
        (g,) = ax.plot(gx, gy, "*", color=GOAL_COLOR, markersize=13, label="goal", zorder=5)
        drawn.append(g)
    mx = 0.05 * (xmax - xmin)
    my = 0.05 * (ymax - ymin)
    ax.set_xlim(xmin - mx, xmax + mx)
    ax.set_ylim(ymin - my, ymax + my)
    _style_workspace_axes(ax)
    if legend and len(drawn) > 1:
        # outside, to the right: inside the axes it would cover a corner of the room
        drawn.append(
            ax.legend(
                loc="upper left", bbox_to_anchor=(1.02, 1.0), fontsize="small", borderaxespad=0
            )
        )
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
    _need("arm", arm, Arm)
    q = configurations("q", q)
    if q.ndim not in (1, 2):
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
    >>> import matplotlib.pyplot as plt
    >>> fig, ax = plt.subplots()
    >>> (line,) = draw_arm(arm, [np.pi / 2, np.pi / 2], ax=ax)
    >>> line.get_xydata().round(6).tolist()
    [[50.0, 10.0], [50.0, 45.0], [85.0, 45.0]]
    >>> len(draw_arm(arm, [[0.5, 0.1], [1.0, 0.2], [1.5, 0.3]], ax=ax))
    3
    >>> plt.close(fig)
    """
    xy = arm_xy(arm, q)
    _flags(fade=fade)
    _colour("color", color, none=True)
    _label("label", label)
    min_alpha = number("min_alpha", min_alpha, low=0.0, high=1.0)
    new = ax is None
    ax = _new_axes(ax)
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
