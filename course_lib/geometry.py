"""Obstacles, the walled workspace, and vectorised segment tests.

Every shape is a *closed* set: a link that only touches an obstacle collides. The workspace
box is closed too: a link lying on a wall is still inside it, one point beyond is outside.
One rule decides an exact contact, whatever computed the link: each shape (and the box) is
widened by ``CONTACT_RTOL = 1e-12`` times its scale, ``max(1, |coordinates|)``, so a
contact that is exact on paper (integer set-ups make many) is a contact for
:func:`~course_lib.cspace.build_cspace` and :func:`~course_lib.cspace.collides` alike,
not a coin toss of round-off. In the 100-unit workspace that is 1e-10 units.

Coordinates, lengths and radii are finite numbers of at most ``1e9`` in size.

All segment tests take endpoint arrays ``p`` and ``q`` with a last axis of 2 that broadcast
against each other, and return a boolean array of the broadcast leading shape.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Union

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ._constants import CONTACT_RTOL, MAX_COORDINATE
from ._validate import instance, number, pair

__all__ = ["Circle", "Rectangle", "Workspace", "Obstacle", "contact_tolerance"]


def contact_tolerance(*coordinates: float) -> float:
    """How far a shape is widened for the exact-contact rule: ``CONTACT_RTOL * max(1, |c|)``.

    Examples
    --------
    >>> contact_tolerance(0.0, 100.0, -5.0)
    1e-10

    Each coordinate is a finite number (a bool or a string is a ``TypeError``, NaN a
    ``ValueError``, naming ``coordinates[k]``).
    """
    scale = [abs(number(f"coordinates[{k}]", c)) for k, c in enumerate(coordinates)]
    return CONTACT_RTOL * max([1.0] + scale)


def _coordinate(name: str, value: object, *, low: float | None = None) -> float:
    return number(name, value, low=-MAX_COORDINATE if low is None else low, high=MAX_COORDINATE)


def _points(name: str, value: ArrayLike, what: str = "points") -> NDArray[np.float64]:
    """``value`` as a float array of finite points ``(..., 2)``; errors name ``name``.

    Float input is used as it is (no copy: this is the hot loop of ``build_cspace``).
    """
    rule = f"finite {what} (x, y), shape (..., 2)"
    if value is None or isinstance(value, (str, bytes, dict, set)):
        raise TypeError(f"{name} must be {rule}, got {type(value).__name__} {value!r:.60}")
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise TypeError(f"{name} must be {rule}, got {value!r:.60}") from None
    if isinstance(value, np.ndarray) and value.dtype.kind not in "iuf":
        raise TypeError(f"{name} must be {rule}, got an array of dtype {value.dtype}")
    if arr.shape[-1:] != (2,):
        raise ValueError(f"{name} must be {rule}, got shape {arr.shape}")
    if not np.isfinite(arr).all():
        raise ValueError(f"{name} must be {rule}; it holds NaN or an infinity")
    return arr


def _split(p: ArrayLike, q: ArrayLike) -> tuple[NDArray, NDArray]:
    """Segment ends ``p`` and ``q`` as finite float points that broadcast together."""
    p = _points("p", p, "segment endpoints")
    q = _points("q", q, "segment endpoints")
    try:
        np.broadcast_shapes(p.shape, q.shape)
    except ValueError:
        raise ValueError(
            f"p and q must broadcast together, got shapes {p.shape} and {q.shape}"
        ) from None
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
    c = _points("c", c)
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

    The box is convex, so this is: both endpoints inside (within the contact tolerance).

    Examples
    --------
    >>> segment_in_box([[0, 0], [50, 50]], [[100, 100], [50, 101]], (0, 100, 0, 100)).tolist()
    [True, False]
    """
    p, q = _split(p, q)
    tol = contact_tolerance(*box)
    xmin, xmax, ymin, ymax = box[0] - tol, box[1] + tol, box[2] - tol, box[3] + tol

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
        cx, cy = pair("center", self.center, "a pair of finite numbers (x, y)")
        object.__setattr__(
            self, "center", (_coordinate("center x", cx), _coordinate("center y", cy))
        )
        object.__setattr__(self, "radius", _coordinate("radius", self.radius, low=0))

    @property
    def _tol(self) -> float:
        cx, cy = self.center
        return contact_tolerance(cx, cy, self.radius)

    def segment_hits(self, p: ArrayLike, q: ArrayLike) -> NDArray[np.bool_]:
        """True where the closed segment ``p``-``q`` touches the disc.

        The squared distance from the centre to the nearest point of the segment is compared
        with ``(radius + tol)**2``, ``tol`` the contact tolerance (component arrays, no square
        roots: this is the hot loop of ``build_cspace``).
        """
        p, q = _split(p, q)
        px, py = p[..., 0], p[..., 1]
        dx, dy = q[..., 0] - px, q[..., 1] - py
        wx, wy = self.center[0] - px, self.center[1] - py
        dd = dx * dx + dy * dy
        t = np.clip((wx * dx + wy * dy) / np.where(dd > 0, dd, 1.0), 0.0, 1.0)
        ex = wx - t * dx
        ey = wy - t * dy
        reach = self.radius + self._tol
        return ex * ex + ey * ey <= reach * reach

    @property
    def bounding_circle(self) -> tuple[tuple[float, float], float]:
        """Centre and radius of a circle containing the obstacle (and its contact band)."""
        return self.center, self.radius + 2 * self._tol

    def contains(self, points: ArrayLike) -> NDArray[np.bool_]:
        """True where a point lies in the closed disc (within the contact tolerance).

        ``points`` has shape ``(..., 2)``, finite; another shape or a NaN is a
        ``ValueError`` naming ``points``.

        Examples
        --------
        >>> Circle((0, 0), 1).contains([[0, 1], [1, 1]]).tolist()
        [True, False]
        """
        pts = _points("points", points)
        d = np.hypot(pts[..., 0] - self.center[0], pts[..., 1] - self.center[1])
        return d <= self.radius + self._tol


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
            object.__setattr__(self, name, _coordinate(name, getattr(self, name)))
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
        tol = self._tol
        d = q - p
        lo = np.zeros(np.broadcast_shapes(p.shape, q.shape)[:-1])
        hi = np.ones_like(lo)
        ok = np.ones(lo.shape, dtype=bool)
        slabs = ((self.xmin - tol, self.xmax + tol), (self.ymin - tol, self.ymax + tol))
        for axis, (a, b) in enumerate(slabs):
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
    def _tol(self) -> float:
        return contact_tolerance(self.xmin, self.xmax, self.ymin, self.ymax)

    @property
    def bounding_circle(self) -> tuple[tuple[float, float], float]:
        """Centre and radius of a circle containing the obstacle (and its contact band)."""
        cx, cy = (self.xmin + self.xmax) / 2, (self.ymin + self.ymax) / 2
        return (cx, cy), math.hypot(self.xmax - cx, self.ymax - cy) * (1 + 1e-12) + 3 * self._tol

    def contains(self, points: ArrayLike) -> NDArray[np.bool_]:
        """True where a point lies in the closed rectangle (within the contact tolerance).

        Examples
        --------
        >>> Rectangle(0, 1, 0, 1).contains([[1, 1], [2, 0]]).tolist()
        [True, False]
        """
        pts = _points("points", points)
        x, y = pts[..., 0], pts[..., 1]
        t = self._tol
        return (
            (x >= self.xmin - t)
            & (x <= self.xmax + t)
            & (y >= self.ymin - t)
            & (y <= self.ymax + t)
        )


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
        bounds = self.bounds
        if not isinstance(bounds, (tuple, list, np.ndarray)):
            raise TypeError(
                f"bounds must be (xmin, xmax, ymin, ymax), got {type(bounds).__name__} {bounds!r}"
            )
        if len(bounds) != 4:
            raise ValueError(f"bounds must be (xmin, xmax, ymin, ymax), got {bounds!r}")
        xmin, xmax, ymin, ymax = (
            _coordinate(f"bounds {name}", v)
            for name, v in zip(("xmin", "xmax", "ymin", "ymax"), bounds)
        )
        if not (xmin < xmax and ymin < ymax):
            raise ValueError(f"bounds need xmin < xmax and ymin < ymax, got {bounds!r}")
        object.__setattr__(self, "bounds", (xmin, xmax, ymin, ymax))
        if isinstance(self.obstacles, (Circle, Rectangle)):
            raise TypeError(
                "obstacles must be a sequence of Circle or Rectangle, got one "
                f"{type(self.obstacles).__name__}; write obstacles=[{self.obstacles!r}]"
            )
        if not isinstance(self.obstacles, (tuple, list)):
            raise TypeError(
                "obstacles must be a sequence (list or tuple) of Circle or Rectangle, got "
                f"{type(self.obstacles).__name__} {self.obstacles!r}"
            )
        obstacles = tuple(self.obstacles)
        for k, ob in enumerate(obstacles):
            instance(f"obstacles[{k}]", ob, (Circle, Rectangle), "a Circle or a Rectangle")
        object.__setattr__(self, "obstacles", obstacles)

    def segment_collides(self, p: ArrayLike, q: ArrayLike) -> NDArray[np.bool_]:
        """True where segment ``p``-``q`` leaves the box or touches any obstacle."""
        hit = ~segment_in_box(p, q, self.bounds)
        for ob in self.obstacles:
            hit |= ob.segment_hits(p, q)
        return hit

    def contains(self, points: ArrayLike) -> NDArray[np.bool_]:
        """True where a point is inside the box and outside every obstacle.

        Examples
        --------
        >>> Workspace(obstacles=[Circle((50, 50), 5)]).contains([[10, 10], [50, 52]]).tolist()
        [True, False]
        """
        pts = _points("points", points)
        tol = contact_tolerance(*self.bounds)
        xmin, xmax, ymin, ymax = np.add(self.bounds, (-tol, tol, -tol, tol))
        x, y = pts[..., 0], pts[..., 1]
        ok = (x >= xmin) & (x <= xmax) & (y >= ymin) & (y <= ymax)
        for ob in self.obstacles:
            ok &= ~ob.contains(pts)
        return ok
