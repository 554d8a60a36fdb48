"""Checks of notebook 06, the wave-front planner: hand_wave, label_wavefront, descend_wave."""

from __future__ import annotations

import builtins
import math
import re
import types
from collections import deque
from collections.abc import Callable
from typing import Any

import numpy as np
from numpy.typing import NDArray

from .common import MOORE, WAVE, _as_cells, _frozen, _inputs_kept, check, run, wave_labels
from .harness import (
    Fail,
    need_function,
    returned_none,
    show,
)

#: The by-hand grid, row by row, as immutable bytes (the check rebuilds it from these).
_HAND_WAVE_BYTES = bytes(
    [0, 0, 0, 0, 0, 0]
    + [0, 1, 1, 1, 0, 0]
    + [0, 0, 0, 1, 0, 0]
    + [1, 1, 0, 1, 0, 0]
    + [0, 1, 0, 0, 1, 1]
    + [1, 0, 0, 0, 1, 0]
)


def _hand_wave_grid() -> NDArray[np.bool_]:
    """The by-hand grid, read-only for good: its memory is a ``bytes`` object, so no view of
    it can be made writeable again."""
    return np.frombuffer(_HAND_WAVE_BYTES, dtype=bool).reshape(6, 6)


#: The small grid of the by-hand exercise of notebook 06 (True = obstacle); read-only.
HAND_WAVE_OCCUPIED: NDArray[np.bool_] = _hand_wave_grid()

#: The goal cell ``(row, column)`` of :data:`HAND_WAVE_OCCUPIED`.
HAND_WAVE_GOAL: tuple[int, int] = (2, 2)


#: What the wave exercises may not call: the library's wave, the notebook's worked one, or
#: a graph search of the library or scipy that does the labelling for them.
_WAVE_FORBIDDEN = (
    *WAVE,
    "wave_by_hand",
    "course_lib.weighted:grid_graph",
    "course_lib.weighted:weighted_costs",
    "scipy.sparse.csgraph:shortest_path",
    "scipy.sparse.csgraph:dijkstra",
    "scipy.sparse.csgraph:bellman_ford",
    "scipy.sparse.csgraph:johnson",
    "scipy.sparse.csgraph:breadth_first_order",
    "scipy.sparse.csgraph:breadth_first_tree",
)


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
    g3 = np.zeros((6, 9), dtype=bool)
    g3[1:5, 4] = True  # a wall the wave passes round, or across the edges on the torus
    g3[0, 7] = g3[5, 1] = True
    grids = [
        ("the 6 x 6 grid of the by-hand exercise", np.array(_hand_wave_grid()), (2, 2)),
        ("a 7 x 7 test grid", g1, (0, 0)),
        ("an 8 x 10 test grid", g2, (0, 0)),
        ("a 6 x 9 test grid", g3, (2, 1)),
    ]
    # the goal in a corner: on the torus the wave steps off the last row and column at once
    g4 = rng.random((5, 8)) < 0.25
    g4[4, 7] = False
    grids.append(("a 5 x 8 test grid with the goal in its last corner", g4, (4, 7)))
    return grids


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


def _neighbour_labels(
    grid: NDArray, i: int, j: int, wrap: bool, moves: tuple[tuple[int, int], ...] = MOORE
) -> list[tuple[tuple[int, int], int, bool]]:
    """``((a, b), label, across an edge)`` of each neighbour of ``[i, j]``."""
    n, m = grid.shape
    out = []
    for di, dj in moves:
        a, b = i + di, j + dj
        inside = 0 <= a < n and 0 <= b < m
        if inside or wrap:
            out.append(((a % n, b % m), int(grid[a % n, b % m]), not inside))
    return out


def _is_four_wave(got: NDArray, wrap: bool) -> bool:
    """Every reached cell but the goal has a 4-neighbour exactly one lower."""
    four = ((-1, 0), (1, 0), (0, -1), (0, 1))
    for i, j in np.argwhere(got > 2):
        labels = [v for _, v, _ in _neighbour_labels(got, int(i), int(j), wrap, four)]
        if got[i, j] - 1 not in labels:
            return False
    return True


def _first_wrong_wave_cell(
    got: NDArray, expected: NDArray, occupied: NDArray, goal: tuple[int, int], wrap: bool = False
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
    around = _neighbour_labels(expected, i, j, wrap)
    best = next((c for c, lab, _ in around if lab == v - 1), (i, j))
    a, b = best
    if wrap and np.array_equal(got, wave_labels(occupied, goal, wrap=False)):
        return (
            f"{cell}: on the torus the wave also spreads across the edges (a step off one "
            "edge comes back on the opposite one), so take the neighbours' indices modulo "
            "the grid's shape when wrap is True."
        )
    theirs = _neighbour_labels(got, i, j, True)
    if (
        not wrap
        and w > 2
        and any(lab == w - 1 and edge for _, lab, edge in theirs)
        and not any(lab == w - 1 and not edge for _, lab, edge in theirs)
    ):
        return (
            f"{cell}: yours reaches it across the grid's edge. Without wrap there is no "
            "neighbour off the grid; negative indices wrap round in numpy (grid[-1] is the "
            "last row), so test 0 <= index as well as index < size."
        )
    if w > v and _is_four_wave(got, wrap):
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
    occ = np.array(_hand_wave_grid())
    expected = wave_labels(occ, (2, 2))
    where = _hand_wave_text()
    value = run(hand_wave, "hand_wave", where, forbidden=_WAVE_FORBIDDEN)
    got = _as_grid(value, occ.shape, "hand_wave", where)
    wrong = _first_wrong_wave_cell(got, expected, occ, (2, 2))
    if wrong:
        n = int(np.count_nonzero(got != expected))
        raise Fail(f"in your grid {wrong[:-1]} ({n} of {occ.size} cells differ).")
    # the labels must be written in the function: run it again with nothing of the answer
    # cell's own around it, so a grid computed at the top of the cell is not found
    if getattr(hand_wave, "__defaults__", None) or getattr(hand_wave, "__kwdefaults__", None):
        raise Fail(
            "your hand_wave takes a default argument, made outside the function when it was "
            "defined; write the labels in hand_wave itself, as a list of six rows."
        )
    alone = _on_its_own(hand_wave)
    try:
        again = run(alone, "hand_wave", where, forbidden=_WAVE_FORBIDDEN)
    except Fail as exc:
        name = re.search(r"NameError: name '(\w+)'", str(exc))
        if name is None:
            raise
        raise Fail(
            f"your hand_wave uses `{name.group(1)}`, which is made outside the function; "
            "write the labels in hand_wave itself, as a list of six rows."
        ) from None
    if not np.array_equal(_as_grid(again, occ.shape, "hand_wave", where), expected):
        raise Fail(
            "your hand_wave returns another grid when called on its own; write the labels "
            "in hand_wave itself, as a list of six rows."
        )
    return "your hand-made wave-front grid is right in every cell."


def _on_its_own(fn: Callable[..., Any]) -> Callable[..., Any]:
    """``fn`` with globals of its own (builtins and the notebooks' imports, nothing the
    answer cell made) and no defaults or closure: what it returns is its own work."""
    code = getattr(fn, "__code__", None)
    if not isinstance(fn, types.FunctionType) or code is None or code.co_freevars:
        return lambda: None  # not a plain function: it cannot show its own work
    from .. import checks as course_checks

    namespace = {
        "__builtins__": builtins,
        "__name__": "hand_wave",
        "np": np,
        "math": math,
        "deque": deque,
        "checks": course_checks,
    }
    return types.FunctionType(code, namespace, fn.__name__)


@check("label_wavefront")
def check_label_wavefront(label_wavefront: Callable[..., Any]) -> str:
    """Check ``label_wavefront(occupied, goal_cell, wrap) -> int grid``, on a grid or a torus.

    ``occupied`` is a bool array (rows, columns), ``goal_cell`` a pair ``(row, column)``.
    The labels must equal the wave of the notes: obstacles 1, goal 2, every reached cell
    2 + its number of Moore (8-neighbour) steps to the goal, unreached free cells 0; with
    ``wrap=True`` the grid's opposite edges are joined (a torus, as the C-space is), with
    ``wrap=False`` they are not. Compared with :func:`course_lib.wavefront.wave_labels`,
    which the answer may not call (nor the notebook's ``wave_by_hand``). The input must not
    be changed. Besides the grids the notebook shows, the check uses a seeded random grid.

    Parameters
    ----------
    label_wavefront : callable
        The student's function.

    Returns
    -------
    CheckResult

    Examples
    --------
    >>> from collections import deque
    >>> def label_wavefront(occupied, goal_cell, wrap):  # ignores wrap
    ...     grid = np.where(occupied, 1, 0)
    ...     grid[goal_cell] = 2
    ...     todo = deque([tuple(goal_cell)])
    ...     while todo:
    ...         i, j = todo.popleft()
    ...         for a in (i - 1, i, i + 1):
    ...             for b in (j - 1, j, j + 1):
    ...                 inside = 0 <= a < grid.shape[0] and 0 <= b < grid.shape[1]
    ...                 if inside and grid[a, b] == 0:
    ...                     grid[a, b] = grid[i, j] + 1
    ...                     todo.append((a, b))
    ...     return grid
    >>> r = check_label_wavefront(label_wavefront)
    >>> r.state, "modulo" in r.message
    ('failed', True)
    """
    need_function(label_wavefront, "label_wavefront")
    grids = _wave_grids()
    runs = [(text, occ, goal, wrap) for wrap in (False, True) for text, occ, goal in grids]
    for text, occ, goal, wrap in runs:
        where = f"for {text} with the goal at {goal} and wrap={wrap}"
        given = occ.copy()
        value = run(
            label_wavefront,
            "label_wavefront",
            where,
            given,
            goal,
            wrap,
            forbidden=_WAVE_FORBIDDEN,
        )
        got = _as_grid(value, occ.shape, "label_wavefront", where)
        if not np.array_equal(given, occ):
            raise Fail(
                f"your label_wavefront changed the occupied grid it was given {where}; build a "
                "new grid for the labels instead."
            )
        expected = wave_labels(occ, goal, wrap=wrap)
        wrong = _first_wrong_wave_cell(got, expected, occ, goal, wrap)
        if wrong:
            n = int(np.count_nonzero(got != expected))
            raise Fail(f"{where}, {wrong[:-1]} ({n} of {occ.size} cells differ).")
    return (
        f"your label_wavefront labels all {len(grids)} test grids exactly as the notes do, "
        "with and without wrap-around."
    )


def _descend_wave_cases() -> list[tuple[str, NDArray, tuple[int, int], tuple[int, int]]]:
    grids = _wave_grids()
    out = []
    for (text, occ, goal), starts in zip(
        grids,
        (
            [(0, 5), (4, 0), (5, 3), (4, 5)],
            [(2, 0), (6, 0), (6, 6), (4, 4), (0, 0), (1, 1)],
            [(7, 0), (6, 8), (3, 4), (2, 9)],
            [(0, 8), (5, 8), (3, 3)],
        ),
    ):
        lab = wave_labels(occ, goal)
        for start in starts:
            out.append((text, lab, goal, start))
    # an open grid, goal in the bottom-left corner: from the top row, the cell "above"
    # (row -1, the bottom row to numpy) is labelled one lower, so a missing 0 <= test shows
    open_grid = np.zeros((5, 6), dtype=bool)
    out.append(("an open 5 x 6 test grid", wave_labels(open_grid, (4, 0)), (4, 0), (0, 5)))
    # the same for columns: from column 0, column -1 (the last) is one lower on the way
    tall = np.zeros((6, 5), dtype=bool)
    out.append(("an open 6 x 5 test grid", wave_labels(tall, (0, 4)), (0, 4), (5, 0)))
    # more rows than columns: the path runs down to rows beyond the number of columns
    narrow = np.zeros((8, 4), dtype=bool)
    out.append(("an open 8 x 4 test grid", wave_labels(narrow, (7, 0)), (7, 0), (0, 3)))
    return out


@check("descend_wave")
@_inputs_kept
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
        value = run(
            descend_wave, "descend_wave", where, _frozen(lab), start, forbidden=_WAVE_FORBIDDEN
        )
        cells = _as_cells(value, "descend_wave", where, "a list of cells (row, column)")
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
                hint = ""
                if min(a, b) < 0:
                    hint = (
                        " Negative indices wrap round in numpy (grid[-1] is the last row), "
                        "so test 0 <= i + di as well as i + di < size."
                    )
                raise Fail(
                    f"{where}, step {k + 1} of your path goes from [{i}, {j}] ({int(lab[i, j])}) "
                    f"to [{a}, {b}] ({got}); each step must go to a Moore neighbour exactly "
                    "one lower." + hint
                )
        last = cells[-1]
        if lab[last] != 2:
            raise Fail(
                f"{where}, your path stops at {last}, labelled {int(lab[last])}; it must go on "
                "down to the goal (2)."
                + (" Diagonal steps are allowed (Moore neighbours)." if lab[last] > 2 else "")
            )
    return f"your descend_wave walks down the wave correctly from all {len(cases)} test starts."
