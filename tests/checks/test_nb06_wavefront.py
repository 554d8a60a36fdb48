"""Checks of notebook 06 (course_lib/checks/nb06_wavefront.py): answers made outside the
function, a library graph search, the torus's last corner, and the by-hand grid kept
read-only for good."""

from __future__ import annotations

import numpy as np
import pytest
from oracles import bfs_labels

from course_lib import checks, weighted
from course_lib.wavefront import wave_labels

#: Computed at the top of an answer cell, outside the function (issue 20).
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
    assert checks.check_hand_wave(models["hand_wave"]).passed
    result = checks.check_hand_wave(answer)
    assert result.state == "failed", result
    assert "hand_wave itself" in result.message


def test_a_library_graph_search_is_refused(models):
    assert checks.check_label_wavefront(models["label_wavefront"]).passed
    result = checks.check_label_wavefront(label_wavefront_graph)
    assert result.state == "failed" and "calls `" in result.message


def test_the_torus_is_tested_off_the_last_row_and_column():
    result = checks.check_label_wavefront(label_wavefront_right_edge_unwrapped)
    assert result.state == "failed" and "last corner" in result.message
