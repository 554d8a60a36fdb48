"""Paths in joint space for arms of any number of joints: lengths, dense checks, shortcuts.

A path is an array of configurations, shape ``(M, d)``, radians. Joint angles are periodic,
so every step and every straight segment here is taken *the short way round* in each joint
(a difference wrapped into ``[-pi, pi)``), as :func:`course_lib.wavefront.first_collision` does.

A *collision test* is any vectorised function ``collides(q) -> bool array`` over
configurations ``q`` of shape ``(..., d)``; :func:`collision_test` makes the exact one of a
two- or three-link arm in a workspace.
"""

from __future__ import annotations

import numbers
from collections.abc import Callable

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ._constants import TWO_PI
from ._validate import configurations, function, instance, number, step_counts
from ._validate import path as path_of
from .arm3 import Arm3, collides3
from .cspace import collides
from .geometry import Workspace
from .kinematics import Arm

__all__ = [
    "collision_test",
    "joint_length",
    "tip_travel",
    "segments_clear",
    "dense_first_collision",
    "shortcut",
]

#: A vectorised collision test: configurations ``(..., d)`` to a bool array ``(...)``.
CollisionTest = Callable[[NDArray[np.float64]], NDArray[np.bool_]]

# segments_clear tests about this many configurations per vectorised call (and refuses a
# request for more than _constants.MAX_DENSE_CHECKS in all, by the shared step_counts rule)
_CHUNK_POINTS = 1 << 16


def collision_test(arm: Arm | Arm3, workspace: Workspace) -> CollisionTest:
    """The exact collision test of a two- or three-link ``arm`` as one function of ``q``.

    The test takes configurations of shape ``(..., 2)`` for an :class:`Arm` and
    ``(..., 3)`` for an :class:`~course_lib.arm3.Arm3`, finite radians; any other shape is
    a ``ValueError`` naming ``q`` (a third column is never silently ignored).

    Raises
    ------
    TypeError
        For an ``arm`` that is not an Arm or an Arm3, a ``workspace`` that is not a
        Workspace.

    Examples
    --------
    >>> from course_lib.scenarios import PATH_1
    >>> test = collision_test(PATH_1.arm, PATH_1.workspace)
    >>> test(np.array([PATH_1.start_q(), [-np.pi / 2, 0.0]])).tolist()  # down: through the floor
    [False, True]
    """
    instance("arm", arm, (Arm, Arm3), "an Arm or an Arm3")
    instance("workspace", workspace, Workspace)
    if isinstance(arm, Arm):

        def test2(q: NDArray[np.float64]) -> NDArray[np.bool_]:
            q = configurations("q", q)
            return collides(arm, workspace, q[..., 0], q[..., 1])

        return test2
    return lambda q: collides3(arm, workspace, q)


def _path(path: ArrayLike, name: str = "path", joints: int | None = None) -> NDArray[np.float64]:
    """A fresh finite ``(M, d)`` float path, ``M >= 1`` (``d == joints`` when given)."""
    return path_of(name, path, joints=joints)


def _hits(test: CollisionTest, pts: NDArray[np.float64], what: str) -> NDArray[np.bool_]:
    """``test(pts)`` as bools, one per configuration, or a ``TypeError`` naming ``test``.

    A test that refuses the configurations (a two-link test given three joints) says so
    naming ``what`` they came from as well as its own complaint.
    """
    try:
        hit = np.asarray(test(pts))
    except (TypeError, ValueError) as exc:
        error = TypeError if isinstance(exc, TypeError) else ValueError
        raise error(
            f"test refused the configurations of {what} ({pts.shape[-1]} joints): {exc}"
        ) from exc
    if hit.shape != pts.shape[:-1] or hit.dtype.kind not in "bui":
        raise TypeError(
            f"test must return one bool per configuration, shape {pts.shape[:-1]}, got "
            f"{type(hit).__name__} of dtype {hit.dtype} and shape {hit.shape}"
        )
    return hit.astype(bool)


def _wrap(d: NDArray[np.float64]) -> NDArray[np.float64]:
    return (d + np.pi) % TWO_PI - np.pi


def joint_length(path: ArrayLike) -> float:
    """Length of a path in joint space, radians: the sum of its wrapped step lengths.

    Examples
    --------
    >>> round(joint_length([[0, 0], [0.3, 0.4]]), 12)
    0.5
    >>> round(joint_length([[6.2, 1.0], [0.05, 1.0]]), 6)  # across 0/360 deg: a short step
    0.133185
    """
    d = _wrap(np.diff(_path(path), axis=0))
    return float(np.sqrt((d * d).sum(axis=1)).sum())


def tip_travel(arm: Arm | Arm3, path: ArrayLike) -> float:
    """How far the tip of a two- or three-link ``arm`` travels along ``path``, workspace units.

    Examples
    --------
    >>> arm = Arm(1, 1)
    >>> round(tip_travel(arm, [[0, 0], [np.pi / 2, 0]]), 6)  # the stretched arm, a quarter turn
    2.828427
    """
    instance("arm", arm, (Arm, Arm3), "an Arm or an Arm3")
    if isinstance(arm, Arm):
        p = _path(path, joints=2)
        tips = arm.forward(p[:, 0], p[:, 1])[1]
    else:
        tips = arm.forward(_path(path, joints=3))[-1]
    return float(np.linalg.norm(np.diff(tips, axis=0), axis=1).sum())


def segments_clear(
    test: CollisionTest, p: ArrayLike, q: ArrayLike, *, max_step_deg: float = 0.25
) -> NDArray[np.bool_]:
    """For each straight joint-space segment ``p[e] -> q[e]``: is it free all along?

    Each segment is cut, the short way round in every joint, into the fewest equal
    sub-steps in which no joint moves more than ``max_step_deg``; both endpoints and every
    sub-step point are tested with ``test`` (the same points
    :func:`course_lib.wavefront.first_collision` tests), in vectorised blocks.

    Parameters
    ----------
    test : callable
        The exact collision test, configurations ``(..., d)`` to bools.
    p, q : array_like, shape (E, d)
        Segment ends, radians.
    max_step_deg : float
        Largest joint motion between two tested points, degrees; positive.

    Returns
    -------
    ndarray of bool, shape (E,)

    Examples
    --------
    >>> from course_lib.scenarios import PATH_1
    >>> test = collision_test(PATH_1.arm, PATH_1.workspace)
    >>> s, g = PATH_1.start_q(), PATH_1.goal_q()
    >>> segments_clear(test, [s, s], [s, g]).tolist()  # the straight line crosses the disc
    [True, False]
    """
    function("test", test, "a collision test, configurations (..., d) to bools")
    step_deg = number("max_step_deg", max_step_deg, low=0, strict=True, unit="degrees")
    a = _path(p, "p")
    b = _path(q, "q")
    if a.shape != b.shape:
        raise ValueError(f"p and q must have the same shape, got {a.shape} and {b.shape}")
    return _clear(test, a, b, step_deg, "p and q")


def _clear(
    test: CollisionTest,
    a: NDArray[np.float64],
    b: NDArray[np.float64],
    step_deg: float,
    what: str,
) -> NDArray[np.bool_]:
    """:func:`segments_clear` on validated ends; ``what`` names them in a message."""
    delta = _wrap(b - a)
    steps = step_counts("max_step_deg", np.max(np.abs(delta), axis=1), step_deg)
    counts = steps + 1
    clear = np.ones(len(a), dtype=bool)
    ends = np.cumsum(counts)
    lo = 0
    while lo < len(a):
        base = ends[lo - 1] if lo else 0
        hi = max(int(np.searchsorted(ends, base + _CHUNK_POINTS, side="right")), lo + 1)
        c = counts[lo:hi]
        seg = np.repeat(np.arange(lo, hi), c)
        local = np.arange(int(c.sum())) - np.repeat(np.cumsum(c) - c, c)
        t = local / steps[seg]
        pts = a[seg] + t[:, None] * delta[seg]
        hit = _hits(test, pts, what)
        bad = np.unique(seg[hit])
        clear[bad] = False
        lo = hi
    return clear


def dense_first_collision(
    test: CollisionTest, path: ArrayLike, *, max_step_deg: float = 0.25
) -> int | None:
    """Index of the first segment of ``path`` that collides (densely checked), or None.

    The any-number-of-joints version of :func:`course_lib.wavefront.first_collision`: the same
    test points, for a collision test of any arm. A one-point path is its own segment 0.

    Examples
    --------
    >>> from course_lib.scenarios import PATH_1
    >>> test = collision_test(PATH_1.arm, PATH_1.workspace)
    >>> dense_first_collision(test, [PATH_1.start_q(), PATH_1.goal_q()])
    0
    """
    function("test", test, "a collision test, configurations (..., d) to bools")
    step_deg = number("max_step_deg", max_step_deg, low=0, strict=True, unit="degrees")
    p = _path(path)
    if len(p) == 1:
        p = np.concatenate([p, p])
    clear = _clear(test, p[:-1], p[1:], step_deg, "path")
    return None if clear.all() else int(np.argmin(clear))


def shortcut(
    path: ArrayLike,
    first_collision: Callable[[NDArray[np.float64]], int | None],
) -> NDArray[np.float64]:
    """Replace runs of path steps by straight joint-space segments while they stay free.

    Greedy and deterministic: from the current point ``path[i]`` (starting at the start),
    jump to the *furthest* later point ``path[j]`` whose straight segment from ``path[i]``
    the dense re-check ``first_collision`` passes, then go on from ``j``. Each kept segment
    has passed the re-check; if ``path`` itself passes it, the result does (its segments are
    either checked shortcuts or the original steps, ``j = i + 1``) and its joint length is
    never longer (a straight segment is no longer than the steps it replaces).

    Parameters
    ----------
    path : array_like, shape (M, d)
        Configurations, radians, start first.
    first_collision : callable
        ``first_collision(segment)`` with ``segment`` of shape ``(2, d)``: ``None`` when the
        segment is free, as :func:`course_lib.wavefront.first_collision` with its arm and
        workspace bound (``functools.partial(first_collision, arm, workspace)``).

    Returns
    -------
    ndarray, shape (K, d)
        A subsequence of ``path``: its first and last points and ``K <= M``.

    Raises
    ------
    TypeError
        For a ``first_collision`` that is not callable, or that returns anything but None
        or an integer (a string is not a verdict: it is refused, not read as "collides").

    Examples
    --------
    >>> import functools
    >>> from course_lib.scenarios import PATH_1
    >>> from course_lib.wavefront import first_collision, wavefront_path
    >>> cs = PATH_1.cspace()
    >>> grid = wavefront_path(cs, PATH_1.start_q(), PATH_1.goal_q()).path
    >>> short = shortcut(grid, functools.partial(first_collision, PATH_1.arm, PATH_1.workspace))
    >>> len(grid), len(short), joint_length(short) < joint_length(grid)
    (47, 4, True)
    """
    p = _path(path)
    function("first_collision", first_collision, "a function segment -> int or None")

    def collides_at(segment: NDArray[np.float64]) -> bool:
        got = first_collision(segment)
        if got is not None and (
            isinstance(got, (bool, np.bool_)) or not isinstance(got, (numbers.Integral, np.integer))
        ):
            raise TypeError(
                "first_collision must return None (free) or the int index of the first "
                f"colliding segment, got {type(got).__name__} {got!r:.60}"
            )
        return got is not None

    keep = [0]
    i = 0
    last = len(p) - 1
    while i < last:
        j = last
        while j > i + 1 and collides_at(p[[i, j]]):
            j -= 1
        keep.append(j)
        i = j
    return p[keep].copy()
