"""Checks of notebook 06, the wave-front planner: hand_wave, label_wavefront, descend_wave."""

from __future__ import annotations

from collections import deque
from collections.abc import Callable
from typing import Any

import numpy as np
from numpy.typing import NDArray

from .harness import (
    Fail,
    call,
    check,
    need_function,
    returned_none,
    show,
)
from .nb05_local_minima import _MOORE

#: The small grid of the by-hand exercise of notebook 06 (True = obstacle).
HAND_WAVE_OCCUPIED: NDArray[np.bool_] = np.array(
    [
        [0, 0, 0, 0, 0, 0],
        [0, 1, 1, 1, 0, 0],
        [0, 0, 0, 1, 0, 0],
        [1, 1, 0, 1, 0, 0],
        [0, 1, 0, 0, 1, 1],
        [1, 0, 0, 0, 1, 0],
    ],
    dtype=bool,
)
HAND_WAVE_OCCUPIED.flags.writeable = False

#: The goal cell ``(row, column)`` of :data:`HAND_WAVE_OCCUPIED`.
HAND_WAVE_GOAL: tuple[int, int] = (2, 2)


def _wave_labels(
    occupied: NDArray, goal: tuple[int, int], moves: list[tuple[int, int]] = _MOORE
) -> NDArray:
    """Breadth-first wave labels on a small grid (no wrap): a slow, obvious reference."""
    occ = np.asarray(occupied, dtype=bool)
    lab = np.where(occ, 1, 0)
    lab[goal] = 2
    todo = deque([goal])
    while todo:
        i, j = todo.popleft()
        for di, dj in moves:
            a, b = i + di, j + dj
            if 0 <= a < occ.shape[0] and 0 <= b < occ.shape[1] and lab[a, b] == 0:
                lab[a, b] = lab[i, j] + 1
                todo.append((a, b))
    return lab


def _wave_grids() -> list[tuple[str, NDArray, tuple[int, int]]]:
    g1 = np.zeros((7, 7), dtype=bool)
    g1[1, 1:6] = True
    g1[2:6, 5] = True
    g1[3, 1:4] = True
    g1[4, 3] = True
    g1[5, 0:2] = True
    g1[6, 2] = True  # with g1[5, 1]: a diagonal gap only Moore moves pass
    rng = np.random.default_rng(601)
    g2 = rng.random((8, 10)) < 0.3
    g2[0, 0] = False
    g2[5:8, 7:10] = True
    g2[6, 8] = False  # a sealed pocket: stays 0
    return [
        ("the 6 x 6 grid of the by-hand exercise", np.array(HAND_WAVE_OCCUPIED), HAND_WAVE_GOAL),
        ("a 7 x 7 test grid", g1, (0, 0)),
        ("an 8 x 10 test grid", g2, (0, 0)),
    ]


def _as_grid(value: Any, shape: tuple[int, int], fname: str, where: str) -> NDArray:
    try:
        got = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        got = None
    if got is None or got.shape != shape:
        raise Fail(
            f"your {fname} returned {show(value)} {where}; expected a grid of {shape[0]} rows "
            f"and {shape[1]} columns." + returned_none(value)
        )
    if not np.all(np.isfinite(got)) or np.any(got != np.round(got)):
        raise Fail(
            f"the grid your {fname} returned {where} holds non-integer values; expected "
            "whole numbers."
        )
    return got.astype(int)


def _first_wrong_wave_cell(
    got: NDArray, expected: NDArray, occupied: NDArray, goal: tuple[int, int]
) -> str | None:
    wrong = np.argwhere(got != expected)
    if len(wrong) == 0:
        return None

    # the most telling cell first: the goal, then obstacles, then reached cells nearest the goal
    def rank(cell: NDArray) -> tuple[int, int]:
        v = int(expected[tuple(cell)])
        return (0 if v == 2 else 1 if v == 1 else 3 if v == 0 else 2, v)

    i, j = (int(k) for k in min(wrong, key=rank))
    v, w = int(expected[i, j]), int(got[i, j])
    cell = f"cell [{i}, {j}] (row {i}, column {j}) is {w}; expected {v}"
    if v == 2:
        return f"{cell}: the goal cell is labelled 2."
    if v == 1:
        return f"{cell}: it is an obstacle, and obstacles are labelled 1."
    if v == 0:
        return f"{cell}: the wave never reaches it (it is walled in), so it stays 0."
    best = None
    for di, dj in _MOORE:
        a, b = i + di, j + dj
        if 0 <= a < expected.shape[0] and 0 <= b < expected.shape[1] and expected[a, b] == v - 1:
            best = (a, b)
            if a != i and b != j:
                break
    a, b = best if best else (i, j)
    four = _wave_labels(occupied, goal, [(-1, 0), (1, 0), (0, -1), (0, 1)])
    if np.array_equal(got, four):
        return (
            f"{cell}, one more than its diagonal neighbour [{a}, {b}]: diagonal moves count too "
            "(Moore neighbourhood, 8 cells around each cell)."
        )
    return f"{cell}, one more than its lowest labelled Moore neighbour [{a}, {b}] = {v - 1}."


def _hand_wave_text() -> str:
    return "for the grid checks.HAND_WAVE_OCCUPIED with the goal at checks.HAND_WAVE_GOAL"


@check("hand_wave")
def check_hand_wave(hand_wave: Callable[[], Any]) -> str:
    """Check ``hand_wave() -> grid``: the wave-front labels of :data:`HAND_WAVE_OCCUPIED`.

    Written by hand as a nested list (rows of whole numbers): obstacles 1, the goal
    :data:`HAND_WAVE_GOAL` 2, every other reachable cell one more than its lowest Moore
    neighbour, unreachable free cells 0. The grid does not wrap.

    Parameters
    ----------
    hand_wave : callable
        The student's function, called with no arguments.

    Returns
    -------
    CheckResult

    Examples
    --------
    >>> def hand_wave():
    ...     return [[0] * 6 for _ in range(6)]
    >>> r = check_hand_wave(hand_wave)
    >>> r.state, "labelled 2" in r.message
    ('failed', True)
    """
    need_function(hand_wave, "hand_wave")
    occ = np.array(HAND_WAVE_OCCUPIED)
    expected = _wave_labels(occ, HAND_WAVE_GOAL)
    where = _hand_wave_text()
    value = call(hand_wave, "hand_wave", where)
    got = _as_grid(value, occ.shape, "hand_wave", where)
    wrong = _first_wrong_wave_cell(got, expected, occ, HAND_WAVE_GOAL)
    if wrong:
        n = int(np.count_nonzero(got != expected))
        raise Fail(f"in your grid {wrong[:-1]} ({n} of {occ.size} cells differ).")
    return "your hand-made wave-front grid is right in every cell."


@check("label_wavefront")
def check_label_wavefront(label_wavefront: Callable[..., Any]) -> str:
    """Check ``label_wavefront(occupied, goal_cell) -> int grid``, the wave-front labels.

    ``occupied`` is a bool array (rows, columns), ``goal_cell`` a pair ``(row, column)``.
    The labels must equal the breadth-first labels of the notes: obstacles 1, goal 2, every
    reached cell 2 + its number of Moore (8-neighbour) steps to the goal, unreached free
    cells 0; no wrap. The input must not be changed.

    Parameters
    ----------
    label_wavefront : callable
        The student's function.

    Returns
    -------
    CheckResult

    Examples
    --------
    >>> from course_lib.cspace import CSpace
    >>> from course_lib.wavefront import wavefront
    >>> def label_wavefront(occupied, goal_cell):
    ...     cs = CSpace.from_occupancy(occupied)  # square grids only
    ...     return wavefront(cs, cs.q_of(*goal_cell))
    >>> r = check_label_wavefront(label_wavefront)
    >>> r.state, "8 x 10" in r.message
    ('failed', True)
    """
    need_function(label_wavefront, "label_wavefront")
    grids = _wave_grids()
    for text, occ, goal in grids:
        where = f"for {text} with the goal at {goal}"
        given = occ.copy()
        value = call(label_wavefront, "label_wavefront", where, given, goal)
        got = _as_grid(value, occ.shape, "label_wavefront", where)
        if not np.array_equal(given, occ):
            raise Fail(
                f"your label_wavefront changed the occupied grid it was given {where}; build a "
                "new grid for the labels instead."
            )
        expected = _wave_labels(occ, goal)
        wrong = _first_wrong_wave_cell(got, expected, occ, goal)
        if wrong:
            n = int(np.count_nonzero(got != expected))
            raise Fail(f"{where}, {wrong[:-1]} ({n} of {occ.size} cells differ).")
    return f"your label_wavefront labels all {len(grids)} test grids exactly as the notes do."


def _descend_wave_cases() -> list[tuple[str, NDArray, tuple[int, int], tuple[int, int]]]:
    grids = _wave_grids()
    out = []
    for (text, occ, goal), starts in zip(
        grids,
        (
            [(0, 5), (4, 0), (5, 3), (4, 5)],
            [(2, 0), (6, 0), (6, 6), (4, 4), (0, 0), (1, 1)],
            [(7, 0), (6, 8), (3, 4), (2, 9)],
        ),
    ):
        lab = _wave_labels(occ, goal)
        for start in starts:
            out.append((text, lab, goal, start))
    return out


@check("descend_wave")
def check_descend_wave(descend_wave: Callable[..., Any]) -> str:
    """Check ``descend_wave(grid, start_cell) -> list of cells``, a path down the wave.

    ``grid`` is a labelled wave-front grid (int array); the path must start at
    ``start_cell``, move one Moore step at a time to a neighbour exactly one lower, and end
    on the goal (value 2). A start on an obstacle (1) or never reached (0) has no path:
    return ``[]``.

    Parameters
    ----------
    descend_wave : callable
        The student's function.

    Returns
    -------
    CheckResult

    Examples
    --------
    >>> def descend_wave(grid, start_cell):
    ...     return [start_cell]
    >>> check_descend_wave(descend_wave).state
    'failed'
    """
    need_function(descend_wave, "descend_wave")
    cases = _descend_wave_cases()
    for text, lab, goal, start in cases:
        v0 = int(lab[start])
        where = f"for {text} (goal {goal}) from the start cell {start}, labelled {v0}"
        value = call(descend_wave, "descend_wave", where, lab.copy(), start)
        try:
            cells = [(int(i), int(j)) for i, j in value]
        except Exception:
            raise Fail(
                f"your descend_wave returned {show(value)} {where}; expected a list of cells "
                "(row, column)." + returned_none(value)
            ) from None
        if v0 < 2:
            if cells:
                why = "an obstacle" if v0 == 1 else "never reached by the wave"
                raise Fail(
                    f"{where}, your descend_wave returned {show(value)}; the start is "
                    f"{why}, so there is no path: expected []."
                )
            continue
        if not cells or cells[0] != tuple(start):
            raise Fail(
                f"{where}, your path starts at {cells[0] if cells else 'nothing (empty list)'}; "
                "it must start at the start cell."
            )
        for k in range(len(cells) - 1):
            (i, j), (a, b) = cells[k], cells[k + 1]
            inside = 0 <= a < lab.shape[0] and 0 <= b < lab.shape[1]
            if not inside or max(abs(a - i), abs(b - j)) != 1 or lab[a, b] != lab[i, j] - 1:
                got = f"{int(lab[a, b])}" if inside else "off the grid"
                raise Fail(
                    f"{where}, step {k + 1} of your path goes from [{i}, {j}] ({int(lab[i, j])}) "
                    f"to [{a}, {b}] ({got}); each step must go to a Moore neighbour exactly "
                    "one lower."
                )
        last = cells[-1]
        if lab[last] != 2:
            raise Fail(
                f"{where}, your path stops at {last}, labelled {int(lab[last])}; it must go on "
                "down to the goal (2)."
                + (" Diagonal steps are allowed (Moore neighbours)." if lab[last] > 2 else "")
            )
    return f"your descend_wave walks down the wave correctly from all {len(cases)} test starts."
