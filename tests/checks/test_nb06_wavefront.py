"""Checks of notebook 06 (course_lib/checks/nb06_wavefront.py): the model answer's wrong
neighbours of the catalogue, each failing with the hint that names its slip, the soundness
of the check's cases, and the slips of issue 20."""

from __future__ import annotations

from collections import deque

import numpy as np
import pytest
from helpers import (
    MODELS,
    assert_catalogue_covers,
    assert_fails_naming_its_slip,
)
from oracles import FOUR, bfs_labels

from course_lib import checks, weighted
from course_lib.checks import common
from course_lib.checks import nb06_wavefront as nb06
from course_lib.wavefront import wave_labels, wave_path


def _hand():
    return [list(r) for r in MODELS["hand_wave"]()]


def hand_wave_four():
    return bfs_labels(checks.HAND_WAVE_OCCUPIED, checks.HAND_WAVE_GOAL, steps=FOUR).tolist()


def hand_wave_pocket():  # the walled-in corner labelled as if reached
    grid = _hand()
    grid[5][5] = 7
    return grid


def hand_wave_obstacles_zero():
    return [[0 if v == 1 else v for v in row] for row in _hand()]


def hand_wave_goal_zero():
    grid = _hand()
    grid[2][2] = 0
    return grid


def hand_wave_library():
    return wave_labels(np.array(checks.HAND_WAVE_OCCUPIED), checks.HAND_WAVE_GOAL).tolist()


def wave_by_hand(occupied, goal):  # the notebook's worked example, verbatim
    labels = np.where(occupied, 1, 0)
    labels[goal] = 2
    queue = deque([goal])
    while queue:
        i, j = queue.popleft()
        for di in (-1, 0, 1):
            for dj in (-1, 0, 1):
                a, b = i + di, j + dj
                if 0 <= a < labels.shape[0] and 0 <= b < labels.shape[1] and labels[a, b] == 0:
                    labels[a, b] = labels[i, j] + 1
                    queue.append((a, b))
    return labels


def hand_wave_by_worked_code():
    return wave_by_hand(np.array(checks.HAND_WAVE_OCCUPIED), checks.HAND_WAVE_GOAL).tolist()


def _bfs(occupied, goal, wrap, moves, lower_bound=True):
    grid = np.where(occupied, 1, 0)
    grid[goal] = 2
    n, m = grid.shape
    todo = deque([tuple(goal)])
    while todo:
        i, j = todo.popleft()
        for di, dj in moves:
            a, b = i + di, j + dj
            if wrap:
                a, b = a % n, b % m
            elif not (
                (not lower_bound or 0 <= a) and a < n and (not lower_bound or 0 <= b) and b < m
            ):
                continue
            if grid[a, b] == 0:
                grid[a, b] = grid[i, j] + 1
                todo.append((a % n, b % m))
    return grid


MOORE = [(di, dj) for di in (-1, 0, 1) for dj in (-1, 0, 1) if (di, dj) != (0, 0)]


def label_wavefront_worked_code(occupied, goal_cell, wrap):  # wave_by_hand, wrap ignored
    return _bfs(occupied, goal_cell, False, MOORE)


def label_wavefront_four(occupied, goal_cell, wrap):
    return _bfs(occupied, goal_cell, wrap, FOUR)


def label_wavefront_zero_obstacles(occupied, goal_cell, wrap):
    grid = _bfs(occupied, goal_cell, wrap, MOORE)
    grid[np.asarray(occupied)] = 0
    return grid


def label_wavefront_in_place(occupied, goal_cell, wrap):
    labels = _bfs(occupied, goal_cell, wrap, MOORE)
    occupied[...] = False
    return labels


def label_wavefront_no_lower_bound(occupied, goal_cell, wrap):
    return _bfs(occupied, goal_cell, wrap, MOORE, lower_bound=False)


def label_wavefront_library(occupied, goal_cell, wrap):
    return wave_labels(occupied, tuple(goal_cell), wrap=wrap)


def label_wavefront_calls_worked_code(occupied, goal_cell, wrap):
    if not wrap:
        return wave_by_hand(occupied, tuple(goal_cell))
    return _bfs(occupied, goal_cell, True, MOORE)


def _walk(grid, start_cell, moves=MOORE, lower_bound=True, one_lower=True):
    i, j = start_cell
    if grid[i, j] < 2:
        return []
    path = [(i, j)]
    while grid[i, j] != 2:
        for di, dj in moves:
            a, b = i + di, j + dj
            inside = (
                (not lower_bound or (0 <= a and 0 <= b)) and a < grid.shape[0] and b < grid.shape[1]
            )
            if inside and (grid[a, b] == grid[i, j] - 1 if one_lower else grid[a, b] < grid[i, j]):
                i, j = a, b
                break
        else:
            break
        path.append((i, j))
    return path


def descend_wave_four_stops(grid, start_cell):
    return _walk(grid, start_cell, moves=FOUR)


def descend_wave_no_empty(grid, start_cell):
    return _walk(grid, start_cell) or [tuple(start_cell)]


def descend_wave_no_lower_bound(grid, start_cell):
    return _walk(grid, start_cell, lower_bound=False)


def descend_wave_library(grid, start_cell):
    cells = wave_path(grid, tuple(start_cell))
    return [] if cells is None else [tuple(c) for c in cells]


def descend_wave_without_start(grid, start_cell):
    return _walk(grid, start_cell)[1:]


def descend_wave_any_lower(grid, start_cell):  # any lower label, obstacles (1) included
    return _walk(grid, start_cell, one_lower=False)


# name -> [(wrong answer, words its message must contain), ...]
WRONG: dict[str, list[tuple[object, str]]] = {
    "hand_wave": [
        (hand_wave_four, "diagonal moves count"),
        (hand_wave_pocket, "walled in"),
        (hand_wave_obstacles_zero, "obstacles are labelled 1"),
        (hand_wave_goal_zero, "the goal cell is labelled 2"),
        (hand_wave_library, "calls `wave_labels`"),
        (hand_wave_by_worked_code, "calls `wave_by_hand`"),
    ],
    "label_wavefront": [
        (label_wavefront_worked_code, "modulo the grid's shape"),
        (label_wavefront_four, "diagonal moves count"),
        (label_wavefront_zero_obstacles, "obstacles are labelled 1"),
        (label_wavefront_in_place, "changed the occupied grid"),
        (label_wavefront_no_lower_bound, "negative indices wrap round"),
        (label_wavefront_library, "calls `wave_labels`"),
        (label_wavefront_calls_worked_code, "calls `wave_by_hand`"),
    ],
    "descend_wave": [
        (descend_wave_four_stops, "Diagonal steps are allowed"),
        (descend_wave_no_empty, "expected []"),
        (descend_wave_no_lower_bound, "Negative indices wrap round"),
        (descend_wave_library, "calls `wave_path`"),
        (descend_wave_without_start, "must start at the start cell"),
        (descend_wave_any_lower, "exactly one lower"),
    ],
}
CATALOGUE = [(name, k) for name in WRONG for k in range(len(WRONG[name]))]


def test_the_catalogue_covers_every_exercise_with_five_distinct_wrong_answers():
    assert_catalogue_covers("06_wavefront", WRONG)


@pytest.mark.parametrize(("name", "k"), CATALOGUE)
def test_a_wrong_answer_fails_with_the_hint_naming_its_slip(name, k):
    assert_fails_naming_its_slip(name, *WRONG[name][k])


def test_wave_checks_use_the_library_wave_which_is_the_oracles():
    for _, occ, goal in nb06._wave_grids():
        for wrap in (False, True):
            expected = bfs_labels(occ, goal, wrap=wrap)
            assert np.array_equal(common.wave_labels(occ, goal, wrap=wrap), expected)
            assert np.array_equal(MODELS["label_wavefront"](occ, goal, wrap), expected)
    labels = [wave_labels(occ, goal) for _, occ, goal in nb06._wave_grids()]
    # a sealed pocket, a diagonal-only gap, and grids where wrapping changes the labels
    assert (labels[0] == 0).any() and (labels[2] == 0).any()
    assert bfs_labels(nb06._wave_grids()[1][1], (0, 0), steps=FOUR)[6, 0] == 0
    assert labels[1][6, 0] > 2
    for _, occ, goal in nb06._wave_grids():
        assert not np.array_equal(wave_labels(occ, goal), wave_labels(occ, goal, wrap=True))


def test_descend_wave_cases_include_one_where_a_missing_lower_bound_steps_off_the_grid():
    hits = 0
    for _, lab, _, (i, j) in nb06._descend_wave_cases():
        if i == 0 and lab[i, j] > 2:
            hits += any(lab[-1, (j + dj) % lab.shape[1]] == lab[i, j] - 1 for dj in (-1, 0, 1))
    assert hits


# --------------------------------------------------------------------------------------
# The slips of issue 20
# --------------------------------------------------------------------------------------

OUTSIDE = wave_labels(np.array(checks.HAND_WAVE_OCCUPIED), checks.HAND_WAVE_GOAL).tolist()


def hand_wave_outside():
    return OUTSIDE


def hand_wave_default(grid=OUTSIDE):
    return grid


def label_wavefront_graph(occupied, goal_cell, wrap):  # no search written
    from scipy.sparse.csgraph import shortest_path

    graph = weighted.grid_graph(occupied, wrap=wrap)
    steps = shortest_path(
        graph, unweighted=True, indices=np.ravel_multi_index(goal_cell, occupied.shape)
    )
    labels = np.where(np.isfinite(steps), steps + 2, 0).reshape(occupied.shape).astype(int)
    labels[np.asarray(occupied, dtype=bool)] = 1
    return labels


def label_wavefront_right_edge_unwrapped(occupied, goal_cell, wrap):  # b % m left out
    from collections import deque

    grid = np.where(occupied, 1, 0)
    grid[goal_cell] = 2
    n, m = grid.shape
    todo = deque([tuple(goal_cell)])
    while todo:
        i, j = todo.popleft()
        for di in (-1, 0, 1):
            for dj in (-1, 0, 1):
                a, b = i + di, j + dj
                if wrap:
                    a = a % n
                elif not (0 <= a < n and 0 <= b < m):
                    continue
                if grid[a, b] == 0:
                    grid[a, b] = grid[i, j] + 1
                    todo.append((a, b))
    return grid


def test_the_by_hand_grid_cannot_be_made_writeable():
    grid = checks.HAND_WAVE_OCCUPIED
    for array in (grid, grid.base):
        with pytest.raises(ValueError):
            array.flags.writeable = True
    assert np.array_equal(bfs_labels(grid, checks.HAND_WAVE_GOAL), wave_labels(grid, (2, 2)))


@pytest.mark.parametrize("answer", [hand_wave_outside, hand_wave_default])
def test_a_grid_computed_outside_the_function_earns_nothing(models, answer):
    result = checks.check_hand_wave(answer)
    assert result.state == "failed", result
    assert "hand_wave itself" in result.message


def test_a_library_graph_search_is_refused(models):
    result = checks.check_label_wavefront(label_wavefront_graph)
    assert result.state == "failed" and "calls `" in result.message


def test_the_torus_is_tested_off_the_last_row_and_column():
    result = checks.check_label_wavefront(label_wavefront_right_edge_unwrapped)
    assert result.state == "failed" and "last corner" in result.message
