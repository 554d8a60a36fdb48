"""Checks of notebook 08, beyond the grid: a shortcut step, a roadmap edge, a relaxation."""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any

import numpy as np
from numpy.typing import NDArray

from .._constants import TWO_PI
from ..paths import segments_clear
from .common import _frozen, _inputs_kept
from .harness import (
    Fail,
    as_bool,
    as_number,
    call,
    check,
    need_function,
    num,
    returned_none,
    show,
)

# --------------------------------------------------------------------------- shortcut step


def _line_path(m: int) -> NDArray[np.float64]:
    return np.column_stack([np.arange(m, dtype=float), np.zeros(m)])


def _reach_oracle(reach: dict[int, set[int]], steps: bool = True) -> Callable[[Any, Any], bool]:
    """segment_free(p, q) for a path along x: free for the listed index pairs (and, when
    ``steps``, for the path's own steps)."""

    def segment_free(p: Any, q: Any) -> bool:
        a, b = (int(round(float(np.asarray(v, dtype=float)[0]))) for v in (p, q))
        a, b = min(a, b), max(a, b)
        return (steps and b == a + 1) or b in reach.get(a, set())

    return segment_free


def _shortcut_cases() -> list[tuple[str, NDArray, int, dict[int, set[int]], bool]]:
    return [
        ("everything is free", _line_path(8), 0, {0: set(range(2, 8))}, True),
        ("only the next point is free", _line_path(6), 2, {}, True),
        ("free to points 3 and 5 of 9 (not 4, not beyond 5)", _line_path(9), 1, {1: {3, 5}}, True),
        ("free to 2, 3 and 6 from point 0 of 7", _line_path(7), 0, {0: {2, 3, 6}}, True),
        ("from the last-but-one point", _line_path(5), 3, {}, True),
        ("free to point 4 of 8 only (two ahead)", _line_path(8), 2, {2: {4}}, True),
        (
            "segment_free flags every segment, even the path's own next step",
            _line_path(6),
            1,
            {},
            False,
        ),
    ]


@check("shortcut_step")
@_inputs_kept
def check_shortcut_step(shortcut_step: Callable[..., Any]) -> str:
    """Check ``shortcut_step(path, i, segment_free) -> int``, one step of the shortcut.

    From ``path[i]`` the shortcut jumps to the *furthest* later point ``j`` whose straight
    segment ``segment_free(path[i], path[j])`` says is free; the next point, ``i + 1``, is
    always allowed (it is the path's own step). It is tested with made-up
    ``segment_free`` functions whose answers are known.

    Examples
    --------
    >>> def shortcut_step(path, i, segment_free):
    ...     for j in range(i + 1, len(path)):  # the nearest free point, not the furthest
    ...         if segment_free(path[i], path[j]):
    ...             return j
    >>> r = check_shortcut_step(shortcut_step)
    >>> r.state, "furthest" in r.message
    ('failed', True)
    """
    need_function(shortcut_step, "shortcut_step")
    cases = _shortcut_cases()
    for text, path, i, reach, steps in cases:
        oracle = _reach_oracle(reach, steps)
        where = f"for point {i} of a path of {len(path)} points where {text}"
        value = call(shortcut_step, "shortcut_step", where, _frozen(path), i, oracle)
        if value is None and not steps:
            raise Fail(
                f"{where} your shortcut_step returned None; expected {i + 1}. When no longer "
                "segment is free, keep the path's own step: return i + 1."
            )
        got = as_number(value, "shortcut_step", where, "an index j (an integer)")
        allowed = {i + 1} | {j for j in reach.get(i, set()) if j > i}
        expected = max(allowed)
        if got == expected:
            continue
        hint = ""
        if got == float(len(path)):
            hint = " The last point's index is len(path) - 1."
        elif got == i + 1 and expected > i + 1:
            hint = (
                " You returned the nearest point: the shortcut wants the furthest free one, so "
                "search from the end of the path back towards i."
            )
        elif got in allowed:
            hint = " That point is free, but a later one is free too: take the furthest."
        elif got.is_integer() and i < got < len(path):
            hint = f" The segment from point {i} to point {int(got)} is not free."
        elif got <= i:
            hint = " The next point must come after i."
        raise Fail(
            f"{where} your shortcut_step returned {show(value)}; expected {expected}." + hint
        )
    return (
        f"your shortcut_step jumps to the furthest free point in all {len(cases)} cases, and "
        "falls back on the path's own step."
    )


# --------------------------------------------------------------------------- roadmap edge


def _wall(lo: float, hi: float) -> Callable[[NDArray], NDArray]:
    """A collision test: the band lo <= q[0] <= hi of the first joint (radians) collides."""

    def collides(q: NDArray) -> NDArray:
        q = np.asarray(q, dtype=float)
        a = np.mod(q[..., 0], TWO_PI)
        return (a >= lo) & (a <= hi)

    return collides


def _edge_cases() -> list[tuple[str, Callable, NDArray, NDArray, float]]:
    thin = _wall(3.0, 3.0 + math.radians(0.6))  # a band 0.6 deg wide
    seam = _wall(1.0, 5.5)  # everything but the 0/360 deg neighbourhood collides
    rng = np.random.default_rng(802)
    cases = [
        ("a segment across a 0.6° wall", thin, np.array([2.0, 1.0]), np.array([4.0, 1.5]), 0.25),
        ("a segment beside that wall", thin, np.array([1.0, 0.0]), np.array([2.9, 2.0]), 0.25),
        (
            "from 6.2 to 0.3 rad in alpha, free the short way across 0/360°",
            seam,
            np.array([6.2, 0.0]),
            np.array([0.3, 0.5]),
            0.25,
        ),
        (
            "from 0.5 to 5.8 rad in alpha (the short way crosses 0/360°: free)",
            seam,
            np.array([0.5, 3.0]),
            np.array([5.8, 3.0]),
            0.25,
        ),
        (
            "a one-point segment on the wall",
            thin,
            np.array([3.001, 0.0]),
            np.array([3.001, 0.0]),
            0.25,
        ),
    ]
    wide = _wall(3.0, 3.0 + math.radians(3.0))  # wider than any step: one right answer
    for k in range(4):
        p = rng.uniform(0, TWO_PI, 2)
        q = p + rng.normal(scale=0.8, size=2)
        cases.append((f"random segment {k + 1} with max_step_deg=1", wide, p, q, 1.0))
    s = math.radians(1.0)
    cases += [
        (
            "a segment of 3.5 steps past a wall 1.05 steps wide",
            _wall(0.5 + 0.05 * s, 0.5 + 1.1 * s),
            np.array([0.5, 1.0]),
            np.array([0.5 + 3.5 * s, 1.0]),
            1.0,
        ),
        ("a segment backwards in both joints across a 3° wall", wide, *_ends(3.3, 2.0, 2.7, 1.5)),
        ("a segment ending on a 0.6° wall", thin, *_ends(2.5, 1.0, 3.002, 1.0)),
        ("a segment starting on a 0.6° wall", thin, *_ends(3.002, 1.0, 3.5, 1.0)),
    ]
    # seeded walls just wider than the step, anywhere, and segments in every direction
    for k in range(6):
        step = float(rng.choice([0.5, 1.0, 2.0]))
        lo = float(rng.uniform(1.0, 5.0))
        wall = _wall(lo, lo + math.radians(step) * float(rng.uniform(1.0, 1.4)))
        p = np.array([lo + float(rng.uniform(-0.3, 0.3)), float(rng.uniform(0, TWO_PI))])
        q = p + rng.normal(scale=0.3, size=2)
        text = f"random segment {k + 5} near a wall a little wider than max_step_deg={step:g}"
        cases.append((text, wall, p, q, step))
    return cases


def _ends(a0: float, b0: float, a1: float, b1: float) -> tuple[NDArray, NDArray, float]:
    return np.array([a0, b0]), np.array([a1, b1]), 1.0


@check("edge_free")
@_inputs_kept
def check_edge_free(edge_free: Callable[..., Any]) -> str:
    """Check ``edge_free(collides, p, q, max_step_deg) -> bool``, a roadmap's edge test.

    True when the straight joint-space segment from ``p`` to ``q``, taken the short way
    round in each joint, is free: every point of it, at sub-steps no larger than
    ``max_step_deg`` in any joint, endpoints included, passes ``collides`` (a vectorised
    test, ``(K, 2)`` configurations to ``K`` bools). It is tested on made-up C-spaces: walls
    across ``alpha`` wider than ``max_step_deg`` (so every dense enough test agrees), and
    one free only around 0/360°.

    Examples
    --------
    >>> def edge_free(collides, p, q, max_step_deg):
    ...     return not collides(np.array([p, q])).any()  # the endpoints only
    >>> r = check_edge_free(edge_free)
    >>> r.state, "endpoints" in r.message
    ('failed', True)
    """
    need_function(edge_free, "edge_free")
    cases = _edge_cases()
    for text, test, p, q, step in cases:
        where = f"for {text} (p = {_pt(p)}, q = {_pt(q)} rad)"
        value = call(edge_free, "edge_free", where, test, _frozen(p), _frozen(q), step)
        got = as_bool(value, "edge_free", where)
        expected = bool(segments_clear(test, p[None], q[None], max_step_deg=step)[0])
        if got == expected:
            continue
        ends_free = not bool(test(np.stack([p, q])).any())
        hint = ""
        if got == _long_way_free(test, p, q, step) and "0/360" in text:
            hint = (
                " The joints are periodic: wrap each difference q - p into "
                "[-pi, pi) (the short way round) before you walk from p towards q."
            )
        elif got and ends_free:
            hint = (
                " Both endpoints are free, but a point between them is not: test the points "
                "along the segment, no more than max_step_deg apart."
            )
        elif got:
            end = "p" if bool(test(p[None])[0]) else "q"
            hint = f" The end {end} itself collides: both ends count."
        state = "free" if expected else "not free"
        raise Fail(f"{where} your edge_free returned {got}; the segment is {state}." + hint)
    return f"your edge_free is right on all {len(cases)} segments, across 0/360° too."


def _long_way_free(collides: Callable, p: NDArray, q: NDArray, max_step_deg: float) -> bool:
    """What a walk from p to q without wrapping (the long way round) finds."""
    d = np.asarray(q, dtype=float) - p
    k = max(1, math.ceil(float(np.abs(d).max()) / math.radians(max_step_deg)))
    t = np.linspace(0.0, 1.0, k + 1)[:, None]
    return not bool(np.asarray(collides(p + t * d)).any())


def _pt(p: NDArray) -> str:
    return "(" + ", ".join(num(float(v)) for v in p) + ")"


# --------------------------------------------------------------------------- relaxation


def _relax_reference(cost: NDArray, cell: tuple[int, int], occupied: NDArray) -> NDArray:
    out = np.array(cost, dtype=float)
    i, j = cell
    n, m = occupied.shape
    for di in (-1, 0, 1):
        for dj in (-1, 0, 1):
            a, b = i + di, j + dj
            if (di or dj) and 0 <= a < n and 0 <= b < m and not occupied[a, b]:
                out[a, b] = min(out[a, b], cost[i, j] + math.hypot(di, dj))
    return out


def _wrapped_neighbours(cell: tuple[int, int], shape: tuple[int, ...]) -> set[tuple[int, int]]:
    """The cells numpy reaches for the Moore neighbours of ``cell`` outside the grid (a
    negative index wraps round; only those, as an index past the end raises)."""
    i, j = cell
    out = set()
    for di, dj in ((di, dj) for di in (-1, 0, 1) for dj in (-1, 0, 1) if di or dj):
        a, b = i + di, j + dj
        if (a < 0 or b < 0) and a < shape[0] and b < shape[1]:
            out.add((a % shape[0], b % shape[1]))
    return out


def _relax_cases() -> list[tuple[str, NDArray, tuple[int, int], NDArray]]:
    inf = math.inf
    occ = np.zeros((4, 5), dtype=bool)
    occ[1, 2] = True
    fresh = np.full((4, 5), inf)
    fresh[2, 1] = 0.0
    partly = np.full((4, 5), inf)
    partly[1, 1], partly[0, 0], partly[2, 2], partly[0, 2] = 3.0, 2.5, 4.5, 3.9
    corner = np.full((4, 5), inf)
    corner[0, 0] = 1.0
    edge = np.full((4, 5), inf)
    edge[3, 4] = 2.0
    edge[0, 4] = 0.5
    return [
        ("the goal cell (2, 1) of a fresh grid", fresh, (2, 1), occ),
        ("cell (1, 1) with cost 3, some neighbours already cheaper", partly, (1, 1), occ),
        ("the corner cell (0, 0)", corner, (0, 0), occ),
        ("the corner cell (3, 4), next to a cheap cell", edge, (3, 4), occ),
    ] + _random_relax_cases()


def _random_relax_cases() -> list[tuple[str, NDArray, tuple[int, int], NDArray]]:
    """Seeded grids of mixed costs (inf and halves) and obstacles, edge cells included."""
    rng = np.random.default_rng(803)
    out = []
    for k in range(4):
        n, m = (int(v) for v in rng.integers(2, 6, 2))
        cost = np.where(rng.random((n, m)) < 0.5, math.inf, rng.integers(0, 9, (n, m)) / 2)
        occ = rng.random((n, m)) < 0.25
        cell = (int(rng.integers(n)), int(rng.choice([0, m - 1]) if k % 2 else rng.integers(m)))
        cost[cell], occ[cell] = float(rng.integers(0, 3)), False
        out.append((f"cell {cell} of random {n} x {m} test grid {k + 1}", cost, cell, occ))
    return out


@check("relax")
@_inputs_kept
def check_relax(relax: Callable[..., Any]) -> str:
    """Check ``relax(cost, cell, occupied) -> cost``, one step of the weighted wave.

    For each free Moore neighbour ``(a, b)`` of ``cell`` inside the grid (no wrap-around),
    the cost becomes ``min(cost[a, b], cost[cell] + length)`` with ``length`` 1 for a side
    step and ``sqrt(2)`` for a diagonal; nothing else changes. Occupied neighbours are left
    alone. The new grid is returned as floats; ``cost`` and ``occupied`` are not changed
    (the check hands them over read-only).

    Examples
    --------
    >>> def relax(cost, cell, occupied):
    ...     new = cost.copy()
    ...     i, j = cell
    ...     for di in (-1, 0, 1):
    ...         for dj in (-1, 0, 1):
    ...             a, b = i + di, j + dj
    ...             if 0 <= a < cost.shape[0] and 0 <= b < cost.shape[1] and not occupied[a, b]:
    ...                 new[a, b] = min(new[a, b], cost[i, j] + 1)  # diagonals cost 1 too
    ...     return new
    >>> r = check_relax(relax)
    >>> r.state, "sqrt(2)" in r.message
    ('failed', True)
    """
    need_function(relax, "relax")
    cases = _relax_cases()
    for text, cost, cell, occ in cases:
        where = f"for {text}"
        value = call(relax, "relax", where, _frozen(cost), cell, _frozen(occ))
        try:
            got = np.asarray(value, dtype=float)
        except (TypeError, ValueError):
            got = None
        if got is None or got.shape != cost.shape:
            raise Fail(
                f"your relax returned {show(value)} {where}; expected the cost grid of shape "
                f"{cost.shape}." + returned_none(value)
            )
        kind = np.asarray(value).dtype.kind
        if kind in "biu":
            raise Fail(
                f"your relax returned an array of {np.asarray(value).dtype} {where}; costs are "
                "floats (inf, and sqrt(2) for a diagonal, do not fit in an integer): build "
                "the new grid with dtype float."
            )
        expected = _relax_reference(cost, cell, occ)
        if np.array_equal(np.isinf(got), np.isinf(expected)) and np.allclose(
            got[np.isfinite(expected)], expected[np.isfinite(expected)], rtol=0, atol=1e-9
        ):
            continue
        wrong = np.argwhere(
            ~np.isclose(got, expected, rtol=0, atol=1e-9) & ~(np.isinf(got) & np.isinf(expected))
        )
        a, b = (int(x) for x in wrong[0])
        hint = ""
        i, j = cell
        if occ[a, b]:
            hint = " That cell is occupied: leave obstacles alone."
        elif (a, b) in _wrapped_neighbours(cell, cost.shape):
            hint = (
                " That cell is on the far side of the grid: a negative index wraps round in "
                "numpy (cost[-1] is the last row); skip neighbours outside the grid."
            )
        elif abs(a - i) == 1 and abs(b - j) == 1 and math.isclose(got[a, b], cost[i, j] + 1):
            hint = " A diagonal step is sqrt(2) long, not 1."
        elif got[a, b] > expected[a, b] and math.isfinite(cost[a, b]) and cost[a, b] < got[a, b]:
            hint = (
                " That cell already had a lower cost: keep the smaller of the old cost and "
                "the new one."
            )
        raise Fail(
            f"{where} your relax gave cell ({a}, {b}) the cost {num(float(got[a, b]))}; "
            f"expected {num(float(expected[a, b]))}." + hint
        )
    return f"your relax is right in all {len(cases)} cases: sqrt(2) diagonals, obstacles kept."
