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
from numpy.typing import ArrayLike, NDArray

from .._constants import TWO_PI
from .._validate import configurations, finite_array, finite_or_inf_array, integer, number
from .._validate import path as valid_path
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

FREE_COLOR = "#440154"
OCCUPIED_COLOR = "#fde725"


def _axes(ax: Axes | None, figsize: tuple[float, float] = (5.0, 4.5)) -> Axes:
    if ax is None:
        _, ax = plt.subplots(figsize=figsize, layout="constrained")
        return ax
    return P._need("ax", ax, Axes)


def _wave_values(values: ArrayLike) -> NDArray[np.float64]:
    """``values`` as a float grid of at least 2 x 2: numbers, ``+inf`` allowed (no wave)."""
    rule = "a 2-D grid (at least 2 x 2) of wave values: numbers, or +inf where there is none"
    v = finite_or_inf_array("values", values, rule)
    if v.ndim != 2 or min(v.shape) < 2:
        raise ValueError(f"values must be {rule}, got shape {v.shape}")
    return v


def _levels(levels: Sequence[float]) -> list[float]:
    """``levels`` as a list: finite, increasing, at least one (matplotlib's own rule)."""
    rule = "a non-empty increasing sequence of finite contour levels"
    lv = finite_array("levels", levels, rule)
    if lv.ndim != 1 or lv.size == 0 or np.any(np.diff(lv) <= 0):
        raise ValueError(f"levels must be {rule}, got {np.asarray(levels).tolist()!r:.80}")
    return list(levels)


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
    index along x; ``+inf`` values (obstacles, unreached) are left out.

    Parameters
    ----------
    values : array_like, shape (N, M)
        The wave, ``N, M >= 2``: numbers, ``+inf`` where there is none (NaN is refused).
    resolution_deg : float
        The grid spacing, degrees, ``> 0``.
    levels : sequence of float
        The contour levels: finite, increasing, at least one.
    ax : Axes, optional
        Where to draw; a new figure when None.
    color : str
        The lines' colour (a matplotlib colour).
    label : str, optional
        A legend entry for the lines (a non-empty string), or None for none.

    Returns
    -------
    list of Artist
        The ``ContourSet``, then the legend proxy ``Line2D`` when ``label`` is given.

    Raises
    ------
    TypeError, ValueError
        For a bad argument, naming it.

    Examples
    --------
    >>> from course_lib.weighted import weighted_costs
    >>> cost = weighted_costs(np.zeros((21, 21), dtype=bool), (10, 10))
    >>> artists = draw_wave_contours(cost, resolution_deg=1, levels=[3, 6, 9])
    >>> artists[0].axes.get_xlabel()
    'alpha (deg)'
    >>> draw_wave_contours(cost, resolution_deg=float("nan"), levels=[3])  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    ValueError: resolution_deg must be a finite number > 0 (degrees), got nan
    """
    raw = _wave_values(values)
    resolution_deg = number("resolution_deg", resolution_deg, low=0.0, strict=True, unit="degrees")
    levels = _levels(levels)
    P._colour("color", color)
    P._label("label", label)
    v = np.ma.masked_invalid(raw)
    ax = _axes(ax)
    n, m = v.shape
    x = np.arange(n) * resolution_deg
    y = np.arange(m) * resolution_deg
    cs = ax.contour(x, y, v.T, levels=levels, colors=color, linewidths=1.2)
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

    Parameters
    ----------
    cspace : CSpace3
        The three-link C-space.
    i : int
        The slice's ``q1`` cell index, ``0 <= i < cspace.n``.
    ax : Axes, optional
        Where to draw; a new figure when None.
    path_cells : array_like of int, shape (K, 3), optional
        A path's cells (``wave_path``'s), each in the grid.

    Returns
    -------
    list of Artist
        The image, then the path's markers when some of its cells lie in this slice.

    Examples
    --------
    >>> from course_lib.arm3 import ARM3, build_cspace3
    >>> from course_lib.scenarios import WORKSPACE
    >>> cs = build_cspace3(ARM3, WORKSPACE, 10)
    >>> draw_cspace3_slice(cs, 9)[0].axes.get_title()
    'q1 = 90°'
    >>> draw_cspace3_slice(cs, 36)
    Traceback (most recent call last):
    ...
    ValueError: i must be an integer in [0, 35], got 36
    """
    P._need("cspace", cspace, CSpace3)
    n = cspace.occupied.shape[0]
    i = integer("i", i, low=0, high=n - 1)
    cells = None if path_cells is None else _path_cells(path_cells, cspace.occupied.shape)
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
    if cells is not None:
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


def _path_cells(path_cells: ArrayLike, shape: tuple[int, ...]) -> NDArray[np.integer]:
    """``path_cells`` as an ``(K, 3)`` integer array of cells inside a grid of ``shape``."""
    rule = "an (K, 3) array of integer cell indices"
    cells = np.asarray(path_cells) if not isinstance(path_cells, (str, bytes)) else None
    if cells is None or cells.dtype.kind not in "iu":
        raise TypeError(f"path_cells must be {rule}, got {type(path_cells).__name__}")
    if cells.ndim != 2 or cells.shape[1] != 3:
        raise ValueError(f"path_cells must be {rule}, got shape {cells.shape}")
    if np.any((cells < 0) | (cells >= np.asarray(shape))):
        raise ValueError(f"path_cells must lie inside the grid of shape {shape}")
    return cells


def draw_arm3(arm: Arm3, q: ArrayLike, *, ax: Axes | None = None, **style) -> list[Artist]:
    """Draw the three-link arm at one configuration or a stack of them, ``(K, 3)``.

    Parameters
    ----------
    arm : Arm3
        The arm.
    q : array_like, shape (3,) or (K, 3)
        Finite configurations ``(q1, q2, q3)``, radians.
    ax : Axes, optional
        Where to draw; a new figure when None.
    **style
        Passed to ``Axes.plot`` (``label`` to the first pose only).

    Returns
    -------
    list of Line2D
        One line per pose, through the base and the three joints.

    Examples
    --------
    >>> from course_lib.arm3 import ARM3, START3
    >>> len(draw_arm3(ARM3, START3))
    1
    >>> draw_arm3(None, START3)
    Traceback (most recent call last):
    ...
    TypeError: arm must be an Arm3, got NoneType None
    """
    P._need("arm", arm, Arm3)
    qs = configurations("q", q, joints=3)
    if qs.ndim > 2:
        raise ValueError(f"q must be one configuration (3,) or a stack (K, 3), got {qs.shape}")
    ax = _axes(ax)
    qs = np.atleast_2d(qs)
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

    Parameters
    ----------
    roadmap : Roadmap
        A two-joint roadmap (``roadmap.ndim == 2``).
    ax : Axes, optional
        Where to draw; a new figure when None.
    path : array_like, shape (M, 2), optional
        A path of finite configurations, radians; ``M = 0`` draws an empty collection (the
        roadmap explorer keeps its artists so when no path is found).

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
    >>> draw_roadmap("rm")
    Traceback (most recent call last):
    ...
    TypeError: roadmap must be a Roadmap, got str 'rm'
    """
    P._need("roadmap", roadmap, Roadmap)
    if roadmap.ndim != 2:
        raise ValueError(
            f"roadmap must be a two-joint roadmap (draw_roadmap draws those), "
            f"this one has {roadmap.ndim}"
        )
    p = None if path is None else configurations("path", path)
    if p is not None and p.ndim != 2:
        raise ValueError(f"path must be a path of configurations, shape (M, 2), got {p.shape}")
    ax = _axes(ax)
    nodes = roadmap.nodes
    e = roadmap.edges
    segs = _segments_deg(nodes[e[:, 0]], nodes[e[:, 1]]) if len(e) else np.zeros((0, 2, 2))
    (lines,) = ax.plot(*_broken(segs), color="0.85", lw=0.6, solid_capstyle="butt", label="edges")
    (dots,) = ax.plot(*np.degrees(nodes).T, ".", color="white", markersize=3, label="nodes")
    artists: list[Artist] = [lines, dots]
    if p is not None:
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

    Parameters
    ----------
    path : array_like, shape (M, k)
        A path of finite configurations of any number of joints, radians, ``M >= 1``.
    ax : Axes, optional
        Where to draw; a new figure when None.
    names : sequence of str, optional
        One legend label per joint, default ``q1``, ``q2``, ...
    **style
        Passed to ``Axes.plot``.

    Returns
    -------
    list of Line2D
        One line per joint.

    Examples
    --------
    >>> from course_lib.arm3 import GOAL3, START3
    >>> len(draw_joint_path(np.linspace(START3, GOAL3, 5)))
    3
    >>> draw_joint_path([[0.0, float("inf")]])  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    ValueError: path must be a path of finite configurations, shape (M, k) with M >= 1; it ...
    """
    p = valid_path("path", path, joints=None)
    if names is not None:
        given = names
        try:
            names = None if isinstance(given, (str, bytes)) else list(given)
        except TypeError:  # not iterable
            names = None
        if names is None or not all(isinstance(n, str) for n in names):
            raise TypeError(
                f"names must be a sequence of strings, one per joint, got {given!r:.80}"
            )
        if len(names) != p.shape[1]:
            raise ValueError(
                f"names must give one label per joint ({p.shape[1]}), got {len(names)}"
            )
    ax = _axes(ax, (6.0, 3.2))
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
