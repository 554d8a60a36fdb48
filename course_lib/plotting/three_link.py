"""Figures of notebook 08: wave contours, slices of the 3-D C-space, the 3-link arm, roadmaps.

matplotlib only, in the style of :mod:`course_lib.plotting`: every ``draw_*`` takes
``ax=None`` (a new figure only then), never calls ``plt.show()``, returns what it drew, and
shows angles in degrees with labelled axes.
"""

from __future__ import annotations

from collections.abc import Sequence

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.artist import Artist
from matplotlib.axes import Axes
from matplotlib.collections import LineCollection
from numpy.typing import ArrayLike

from ..arm3 import Arm3, CSpace3
from ..roadmap import Roadmap
from . import _style as P

__all__ = [
    "draw_wave_contours",
    "draw_cspace3_slice",
    "draw_arm3",
    "draw_roadmap",
    "draw_joint_path",
]

TWO_PI = 2.0 * np.pi
FREE_COLOR = "#440154"
OCCUPIED_COLOR = "#fde725"


def _axes(ax: Axes | None, figsize: tuple[float, float] = (5.0, 4.5)) -> Axes:
    if ax is None:
        _, ax = plt.subplots(figsize=figsize, layout="constrained")
    return ax


def draw_wave_contours(
    values: ArrayLike,
    *,
    resolution_deg: float,
    levels: Sequence[float],
    ax: Axes | None = None,
    color: str = "C0",
    label: str | None = None,
) -> list[Artist]:
    """Contour lines of a wave over a 2-D grid: a cost or a step count, in grid steps.

    ``values[i, j]`` belongs to ``(i, j) * resolution_deg`` degrees, drawn with the first
    index along x; non-finite values (obstacles, unreached) are left out.

    Examples
    --------
    >>> from course_lib.weighted import weighted_costs
    >>> cost = weighted_costs(np.zeros((21, 21), dtype=bool), (10, 10))
    >>> artists = draw_wave_contours(cost, resolution_deg=1, levels=[3, 6, 9])
    >>> artists[0].axes.get_xlabel()
    'alpha (deg)'
    """
    v = np.ma.masked_invalid(np.asarray(values, dtype=float))
    ax = _axes(ax)
    n, m = v.shape
    x = np.arange(n) * resolution_deg
    y = np.arange(m) * resolution_deg
    cs = ax.contour(x, y, v.T, levels=list(levels), colors=color, linewidths=1.2)
    artists: list[Artist] = [cs]
    if label:
        (proxy,) = ax.plot([], [], color=color, label=label)
        artists.append(proxy)
    ax.set_aspect("equal")
    ax.set_xlabel(P.ALPHA_LABEL)
    ax.set_ylabel(P.BETA_LABEL)
    return artists


def draw_cspace3_slice(
    cspace: CSpace3,
    i: int,
    *,
    ax: Axes | None = None,
    path_cells: ArrayLike | None = None,
) -> list[Artist]:
    """The slice ``q1 = angles[i]`` of a 3-link C-space, ``q2`` along x and ``q3`` up.

    Free cells purple, occupied yellow (the course's colours). With ``path_cells`` (an
    ``(K, 3)`` int array), the path's cells that lie in this slice are marked.

    Examples
    --------
    >>> from course_lib.arm3 import ARM3, build_cspace3
    >>> from course_lib.scenarios import WORKSPACE
    >>> cs = build_cspace3(ARM3, WORKSPACE, 10)
    >>> draw_cspace3_slice(cs, 9)[0].axes.get_title()
    'q1 = 90°'
    """
    ax = _axes(ax)
    h = cspace.resolution_deg / 2
    img = ax.imshow(
        cspace.occupied[i].T,
        origin="lower",
        extent=(-h, 360 - h, -h, 360 - h),
        cmap=P.CSPACE_CMAP,
        vmin=0,
        vmax=1,
        interpolation="nearest",
    )
    artists: list[Artist] = [img]
    if path_cells is not None:
        cells = np.asarray(path_cells)
        here = cells[cells[:, 0] == i]
        if len(here):
            artists += ax.plot(
                here[:, 1] * cspace.resolution_deg,
                here[:, 2] * cspace.resolution_deg,
                "o",
                color="#ff4f4f",
                markersize=4,
            )
    ax.set_xticks([0, 90, 180, 270, 360])
    ax.set_yticks([0, 90, 180, 270, 360])
    ax.set_xlabel("q2 (deg)")
    ax.set_ylabel("q3 (deg)")
    ax.set_title(f"q1 = {np.degrees(cspace.angles[i]):.0f}°")
    return artists


def draw_arm3(arm: Arm3, q: ArrayLike, *, ax: Axes | None = None, **style) -> list[Artist]:
    """Draw the three-link arm at one configuration or a stack of them, ``(K, 3)``.

    Examples
    --------
    >>> from course_lib.arm3 import ARM3, START3
    >>> len(draw_arm3(ARM3, START3))
    1
    """
    ax = _axes(ax)
    qs = np.atleast_2d(np.asarray(q, dtype=float))
    p1, p2, tip = arm.forward(qs)
    base = np.broadcast_to(np.asarray(arm.base), p1.shape)
    style = {"color": "C0", "marker": "o", "markersize": 4, "linewidth": 2.5} | style
    artists: list[Artist] = []
    for k in range(len(qs)):
        pts = np.stack([base[k], p1[k], p2[k], tip[k]])
        line = ax.plot(pts[:, 0], pts[:, 1], **style)
        artists += line
        style.pop("label", None)
    ax.set_aspect("equal")
    ax.set_xlabel(P.X_LABEL)
    ax.set_ylabel(P.Y_LABEL)
    return artists


def _segments_deg(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Segments ``a -> b`` (radians) in degrees, the short way; a wrapping one is cut in two."""
    d = (b - a + np.pi) % TWO_PI - np.pi
    end = a + d
    segs = [np.stack([a, end], axis=1)]
    out = np.any((end < 0) | (end >= TWO_PI), axis=1)
    if out.any():  # the same segment drawn again from the other side of the seam
        shift = np.where(end[out] < 0, TWO_PI, 0.0) - np.where(end[out] >= TWO_PI, TWO_PI, 0.0)
        segs.append(np.stack([a[out] + shift, end[out] + shift], axis=1))
    return np.degrees(np.concatenate(segs))


def _broken(segments: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Line segments ``(M, 2, 2)`` as the x and y of one line, a NaN between segments."""
    pts = np.full((len(segments), 3, 2), np.nan)
    pts[:, :2] = segments
    return pts[..., 0].ravel(), pts[..., 1].ravel()


def draw_roadmap(
    roadmap: Roadmap, *, ax: Axes | None = None, path: ArrayLike | None = None
) -> list[Artist]:
    """A two-joint roadmap over the C-space square: nodes, edges, and optionally a path.

    Edges across the 0/360 deg seam are drawn on both sides of it. The edges are one line
    (a ``Line2D``, its segments separated by NaNs): drawn in one call, however many edges
    (a collection draws its paths one by one); the path is a ``LineCollection``.

    Returns
    -------
    list of Artist
        The edges (one ``Line2D``), the nodes (a ``Line2D`` of markers) and, with a
        ``path``, its ``LineCollection``.

    Examples
    --------
    >>> from course_lib.paths import collision_test
    >>> from course_lib.roadmap import build_roadmap
    >>> from course_lib.scenarios import PATH_1
    >>> rm = build_roadmap(collision_test(PATH_1.arm, PATH_1.workspace), 2, samples=50)
    >>> len(draw_roadmap(rm))
    2
    """
    if roadmap.ndim != 2:
        raise ValueError(f"draw_roadmap draws two-joint roadmaps, this one has {roadmap.ndim}")
    ax = _axes(ax)
    nodes = roadmap.nodes
    e = roadmap.edges
    segs = _segments_deg(nodes[e[:, 0]], nodes[e[:, 1]]) if len(e) else np.zeros((0, 2, 2))
    (lines,) = ax.plot(*_broken(segs), color="0.85", lw=0.6, solid_capstyle="butt", label="edges")
    (dots,) = ax.plot(*np.degrees(nodes).T, ".", color="white", markersize=3, label="nodes")
    artists: list[Artist] = [lines, dots]
    if path is not None:
        p = np.asarray(path, dtype=float)
        psegs = _segments_deg(p[:-1], p[1:])
        route = LineCollection(psegs, colors="#ff4f4f", linewidths=2.2, label="path")
        ax.add_collection(route)
        artists.append(route)
    ax.set_xlim(0, 360)
    ax.set_ylim(0, 360)
    ax.set_xticks([0, 90, 180, 270, 360])
    ax.set_yticks([0, 90, 180, 270, 360])
    ax.set_aspect("equal")
    ax.set_xlabel(P.ALPHA_LABEL)
    ax.set_ylabel(P.BETA_LABEL)
    return artists


def draw_joint_path(
    path: ArrayLike, *, ax: Axes | None = None, names: Sequence[str] | None = None, **style
) -> list[Artist]:
    """Each joint angle (deg, unwrapped from the start) against the path's joint length.

    Examples
    --------
    >>> from course_lib.arm3 import GOAL3, START3
    >>> len(draw_joint_path(np.linspace(START3, GOAL3, 5)))
    3
    """
    ax = _axes(ax, (6.0, 3.2))
    p = np.asarray(path, dtype=float)
    d = (np.diff(p, axis=0) + np.pi) % TWO_PI - np.pi
    s = np.concatenate([[0.0], np.cumsum(np.sqrt((d * d).sum(axis=1)))])
    angles = np.degrees(p[0] + np.concatenate([np.zeros((1, p.shape[1])), np.cumsum(d, axis=0)]))
    names = list(names) if names is not None else [f"q{k + 1}" for k in range(p.shape[1])]
    artists: list[Artist] = []
    for k in range(p.shape[1]):
        artists += ax.plot(np.degrees(s), angles[:, k], label=names[k], **style)
    ax.set_xlabel("joint-space distance along the path (deg)")
    ax.set_ylabel("joint angle (deg)")
    return artists
