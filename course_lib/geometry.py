"""Obstacles, the walled workspace, and vectorised segment tests.

Every shape is a *closed* set: a link that only touches an obstacle collides. The workspace
box is closed too: a link lying on a wall is still inside it, one point beyond is outside.

All segment tests take endpoint arrays ``p`` and ``q`` with a last axis of 2 that broadcast
against each other, and return a boolean array of the broadcast leading shape.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Union

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ._validate import number

__all__ = ["Circle", "Rectangle", "Workspace", "Obstacle"]


def _split(p: ArrayLike, q: ArrayLike) -> tuple[NDArray, NDArray]:
    p = np.asarray(p, dtype=float)
    q = np.asarray(q, dtype=float)
    if p.shape[-1:] != (2,) or q.shape[-1:] != (2,):
        raise ValueError("segment endpoints need a last axis of length 2")
    return p, q


def segment_point_distance(p: ArrayLike, q: ArrayLike, c: ArrayLike) -> NDArray:
    """Distance from point ``c`` to the closed segment ``p``-``q`` (broadcasting).

    Examples
    --------
    >>> float(segment_point_distance([0, 0], [10, 0], [5, 3]))
    3.0
    >>> float(segment_point_distance([0, 0], [10, 0], [13, 4]))
    5.0
    """
    p, q = _split(p, q)
    c = np.asarray(c, dtype=float)
    d = q - p
    w = c - p
    dd = np.sum(d * d, axis=-1)
    t = np.sum(w * d, axis=-1) / np.where(dd > 0, dd, 1.0)
    t = np.clip(t, 0.0, 1.0)
    closest = p + t[..., None] * d
    return np.hypot(*np.moveaxis(c - closest, -1, 0))


def segment_in_box(
    p: ArrayLike, q: ArrayLike, box: tuple[float, float, float, float]
) -> NDArray[np.bool_]:
    """True where the segment lies wholly inside the closed box ``(xmin, xmax, ymin, ymax)``.

    The box is convex, so this is: both endpoints inside.

    Examples
    --------
    >>> segment_in_box([[0, 0], [50, 50]], [[100, 100], [50, 101]], (0, 100, 0, 100)).tolist()
    [True, False]
    """
    p, q = _split(p, q)
    xmin, xmax, ymin, ymax = box

    def inside(r: NDArray) -> NDArray:
        x, y = r[..., 0], r[..., 1]
        return (x >= xmin) & (x <= xmax) & (y >= ymin) & (y <= ymax)

    return inside(p) & inside(q)


@dataclass(frozen=True)
class Circle:
    """A closed disc obstacle.

    Parameters
    ----------
    center : (float, float)
        Centre in workspace units.
    radius : float
        Radius in workspace units, ``>= 0`` (0 is a single point).

    Examples
    --------
    >>> Circle((40, 55), 8).segment_hits([0, 55], [32, 55]).item()
    True
    """

    center: tuple[float, float]
    radius: float

    def __post_init__(self) -> None:
        try:
            cx, cy = self.center
        except (TypeError, ValueError):
            raise ValueError(f"center must be a pair (x, y), got {self.center!r}") from None
        object.__setattr__(self, "center", (number("center x", cx), number("center y", cy)))
        r = number("radius", self.radius)
        if r < 0:
            raise ValueError(f"radius must be >= 0, got {self.radius!r}")
        object.__setattr__(self, "radius", r)

    def segment_hits(self, p: ArrayLike, q: ArrayLike) -> NDArray[np.bool_]:
        """True where the closed segment ``p``-``q`` touches the disc.

        The squared distance from the centre to the nearest point of the segment is compared
        with ``radius**2`` (component arrays, no square roots: this is the hot loop of
        ``build_cspace``).
        """
        p, q = _split(p, q)
        px, py = p[..., 0], p[..., 1]
        dx, dy = q[..., 0] - px, q[..., 1] - py
        wx, wy = self.center[0] - px, self.center[1] - py
        dd = dx * dx + dy * dy
        t = np.clip((wx * dx + wy * dy) / np.where(dd > 0, dd, 1.0), 0.0, 1.0)
        ex = wx - t * dx
        ey = wy - t * dy
        return ex * ex + ey * ey <= self.radius * self.radius

    @property
    def bounding_circle(self) -> tuple[tuple[float, float], float]:
        """Centre and radius of a circle containing the obstacle."""
        return self.center, self.radius

    def contains(self, points: ArrayLike) -> NDArray[np.bool_]:
        """True where a point lies in the closed disc."""
        pts = np.asarray(points, dtype=float)
        return np.hypot(pts[..., 0] - self.center[0], pts[..., 1] - self.center[1]) <= self.radius


@dataclass(frozen=True)
class Rectangle:
    """A closed axis-aligned rectangle obstacle ``[xmin, xmax] x [ymin, ymax]``.

    Examples
    --------
    >>> r = Rectangle(10, 20, 10, 20)
    >>> r.segment_hits([[0, 0], [0, 0]], [[30, 30], [30, 5]]).tolist()
    [True, False]
    """

    xmin: float
    xmax: float
    ymin: float
    ymax: float

    def __post_init__(self) -> None:
        for name in ("xmin", "xmax", "ymin", "ymax"):
            object.__setattr__(self, name, number(name, getattr(self, name)))
        if self.xmin > self.xmax:
            raise ValueError(f"xmin ({self.xmin:g}) must not exceed xmax ({self.xmax:g})")
        if self.ymin > self.ymax:
            raise ValueError(f"ymin ({self.ymin:g}) must not exceed ymax ({self.ymax:g})")

    def segment_hits(self, p: ArrayLike, q: ArrayLike) -> NDArray[np.bool_]:
        """True where the closed segment ``p``-``q`` meets the closed rectangle.

        Liang-Barsky clipping: the segment ``p + t (q - p)``, ``t`` in ``[0, 1]``, is cut to
        each slab in turn; it meets the rectangle when the surviving interval is non-empty.
        """
        p, q = _split(p, q)
        d = q - p
        lo = np.zeros(np.broadcast_shapes(p.shape, q.shape)[:-1])
        hi = np.ones_like(lo)
        ok = np.ones(lo.shape, dtype=bool)
        for axis, (a, b) in enumerate(((self.xmin, self.xmax), (self.ymin, self.ymax))):
            s = p[..., axis]
            v = d[..., axis]
            moving = v != 0
            safe_v = np.where(moving, v, 1.0)
            # a nearly parallel segment sends t to +-inf, which is the right limit here
            with np.errstate(over="ignore"):
                t1 = (a - s) / safe_v
                t2 = (b - s) / safe_v
            tmin = np.minimum(t1, t2)
            tmax = np.maximum(t1, t2)
            lo = np.where(moving, np.maximum(lo, tmin), lo)
            hi = np.where(moving, np.minimum(hi, tmax), hi)
            ok &= moving | ((s >= a) & (s <= b))
        return ok & (lo <= hi)

    @property
    def bounding_circle(self) -> tuple[tuple[float, float], float]:
        """Centre and radius of a circle containing the obstacle."""
        cx, cy = (self.xmin + self.xmax) / 2, (self.ymin + self.ymax) / 2
        return (cx, cy), math.hypot(self.xmax - cx, self.ymax - cy) * (1 + 1e-12)

    def contains(self, points: ArrayLike) -> NDArray[np.bool_]:
        """True where a point lies in the closed rectangle."""
        pts = np.asarray(points, dtype=float)
        x, y = pts[..., 0], pts[..., 1]
        return (x >= self.xmin) & (x <= self.xmax) & (y >= self.ymin) & (y <= self.ymax)


Obstacle = Union[Circle, Rectangle]  # noqa: UP007 (a runtime alias; X | Y needs 3.10 types)


@dataclass(frozen=True)
class Workspace:
    """The walled box the arm works in, and its obstacles.

    Parameters
    ----------
    bounds : (xmin, xmax, ymin, ymax)
        The closed box, workspace units. Default ``(0, 100, 0, 100)``.
    obstacles : sequence of Circle or Rectangle
        Stored as a tuple.

    Examples
    --------
    >>> ws = Workspace(obstacles=[Circle((40, 55), 8)])
    >>> ws.segment_collides([[50, 10], [50, 10]], [[50, 80], [120, 10]]).tolist()
    [False, True]
    """

    bounds: tuple[float, float, float, float] = (0.0, 100.0, 0.0, 100.0)
    obstacles: tuple[Obstacle, ...] = ()

    def __post_init__(self) -> None:
        try:
            xmin, xmax, ymin, ymax = (float(b) for b in self.bounds)
        except (TypeError, ValueError):
            raise ValueError(
                f"bounds must be (xmin, xmax, ymin, ymax), got {self.bounds!r}"
            ) from None
        for name, v in zip(("xmin", "xmax", "ymin", "ymax"), (xmin, xmax, ymin, ymax)):
            number(f"bounds {name}", v)
        if not (xmin < xmax and ymin < ymax):
            raise ValueError(f"bounds need xmin < xmax and ymin < ymax, got {self.bounds!r}")
        object.__setattr__(self, "bounds", (xmin, xmax, ymin, ymax))
        obstacles = tuple(self.obstacles)
        for ob in obstacles:
            if not isinstance(ob, (Circle, Rectangle)):
                raise ValueError(f"obstacles must be Circle or Rectangle, got {ob!r}")
        object.__setattr__(self, "obstacles", obstacles)

    def segment_collides(self, p: ArrayLike, q: ArrayLike) -> NDArray[np.bool_]:
        """True where segment ``p``-``q`` leaves the box or touches any obstacle."""
        hit = ~segment_in_box(p, q, self.bounds)
        for ob in self.obstacles:
            hit |= ob.segment_hits(p, q)
        return hit

    def contains(self, points: ArrayLike) -> NDArray[np.bool_]:
        """True where a point is inside the box and outside every obstacle."""
        pts = np.asarray(points, dtype=float)
        xmin, xmax, ymin, ymax = self.bounds
        x, y = pts[..., 0], pts[..., 1]
        ok = (x >= xmin) & (x <= xmax) & (y >= ymin) & (y <= ymax)
        for ob in self.obstacles:
            ok &= ~ob.contains(pts)
        return ok
