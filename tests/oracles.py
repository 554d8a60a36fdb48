"""Slow, obviously-correct reference implementations shared by the tests.

Nothing here is fast or clever: one cell at a time, plain Python, written to be read and
believed. The tests compare the vectorised library against these.
"""

from __future__ import annotations

import itertools
import math
from collections import deque
from collections.abc import Iterator, Sequence

import numpy as np


def moore(ndim: int) -> list[tuple[int, ...]]:
    """Every step in ``{-1, 0, 1}**ndim`` except standing still: ``3**ndim - 1`` of them."""
    return [d for d in itertools.product((-1, 0, 1), repeat=ndim) if any(d)]


FOUR = [(-1, 0), (1, 0), (0, -1), (0, 1)]


def squeezes(occ: np.ndarray, cell: tuple[int, ...], step: tuple[int, ...], wrap: bool) -> bool:
    """True when ``step`` from ``cell`` is a diagonal whose box has all other corners occupied.

    The other corners are the cells reached by taking only some (not none, not all) of the
    step's non-zero components; in 2-D these are the two orthogonal neighbours.
    """
    axes = [a for a, d in enumerate(step) if d]
    if len(axes) < 2:
        return False
    for r in range(1, len(axes)):
        for part in itertools.combinations(axes, r):
            corner = list(cell)
            for a in part:
                corner[a] += step[a]
                if wrap:
                    corner[a] %= occ.shape[a]
            if not occ[tuple(corner)]:
                return False
    return True


def neighbours(
    occ: np.ndarray,
    cell: tuple[int, ...],
    *,
    wrap: bool = False,
    corner_cutting: bool = True,
    steps: Sequence[tuple[int, ...]] | None = None,
) -> Iterator[tuple[int, ...]]:
    """The cells one allowed step from ``cell``, one at a time (free or not)."""
    for step in moore(occ.ndim) if steps is None else steps:
        nxt = []
        for c, d, n in zip(cell, step, occ.shape):
            c += d
            if wrap:
                c %= n
            elif not 0 <= c < n:
                break
            nxt.append(c)
        else:
            if not corner_cutting and squeezes(occ, cell, step, wrap):
                continue
            yield tuple(nxt)


def bfs_labels(
    occupied: np.ndarray,
    goal: tuple[int, ...],
    *,
    wrap: bool = False,
    corner_cutting: bool = True,
    steps: Sequence[tuple[int, ...]] | None = None,
) -> np.ndarray:
    """Wave-front labels by a plain deque breadth-first search from ``goal``.

    Any shape. Obstacles 1, the goal 2, a free cell ``k`` steps away ``2 + k``, free cells
    never reached 0. ``steps`` defaults to all Moore steps (pass :data:`FOUR` for the
    4-neighbour wave in 2-D).
    """
    occ = np.asarray(occupied, dtype=bool)
    goal = tuple(int(g) for g in goal)
    lab = np.where(occ, 1, 0)
    lab[goal] = 2
    queue = deque([goal])
    while queue:
        cell = queue.popleft()
        for nxt in neighbours(occ, cell, wrap=wrap, corner_cutting=corner_cutting, steps=steps):
            if lab[nxt] == 0:
                lab[nxt] = lab[cell] + 1
                queue.append(nxt)
    return lab


def straightest_walk(
    lab: np.ndarray,
    start: tuple[int, ...],
    goal: tuple[int, ...],
    steps: Sequence[tuple[int, ...]],
    *,
    wrap: bool = False,
    corner_cutting: bool = True,
) -> list[tuple[int, ...]]:
    """The documented walk, written out plainly: from ``start``, every step goes to an
    allowed neighbour labelled one lower, chosen by, in turn, no coordinate taken further
    from the goal, the smallest turn from the previous step (minus the signed squared
    cosine), the step pointing most nearly at the goal, and the first in ``steps``."""
    occ = lab == 1
    cells = [start]
    cur, prev = start, None
    while lab[cur] > 2:
        to_goal = [g - c for g, c in zip(goal, cur)]
        if wrap:
            to_goal = [(d + n // 2) % n - n // 2 for d, n in zip(to_goal, lab.shape)]
        best = None
        for k, s in enumerate(steps):
            nxt = list(neighbours(occ, cur, wrap=wrap, corner_cutting=corner_cutting, steps=[s]))
            if not nxt or lab[nxt[0]] != lab[cur] - 1:
                continue
            away = any(abs(g - d) > abs(g) for g, d in zip(to_goal, s))
            n2 = sum(d * d for d in s)
            if prev is None:
                turn = 0.0
            else:
                p = steps[prev]
                dot = sum(a * b for a, b in zip(s, p))
                turn = -dot * abs(dot) / (n2 * sum(d * d for d in p))
            cos = sum(a * b for a, b in zip(s, to_goal)) / math.sqrt(n2)
            key = (away, turn, -cos, k)
            if best is None or key < best[0]:
                best = (key, k, nxt[0])
        assert best is not None, "no neighbour one lower: not a wave"
        _, prev, cur = best
        cells.append(cur)
    return cells
