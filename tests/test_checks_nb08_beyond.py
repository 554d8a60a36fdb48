"""The checks of notebook 08: right answers pass, each common slip fails with its hint.

Every wrong answer here is a plausible student slip written out by hand; the expected
verdicts come from what the exercise asks, not from the check's own output.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from course_lib.checks.nb08_beyond import check_edge_free, check_relax, check_shortcut_step


def todo(*args):
    raise NotImplementedError()


# --------------------------------------------------------------------------- shortcut step


def shortcut_step(path, i, segment_free):
    for j in range(len(path) - 1, i, -1):
        if j == i + 1 or segment_free(path[i], path[j]):
            return j


def nearest(path, i, segment_free):
    for j in range(i + 2, len(path)):
        if segment_free(path[i], path[j]):
            return j
    return i + 1


def first_free_from_end_no_fallback(path, i, segment_free):
    for j in range(len(path) - 1, i, -1):
        if segment_free(path[i], path[j]):
            return j


def furthest_ignoring_freedom(path, i, segment_free):
    return len(path) - 1


def test_shortcut_step_right_answers_pass():
    assert check_shortcut_step(shortcut_step).passed
    assert check_shortcut_step(lambda p, i, f: np.int64(shortcut_step(p, i, f))).passed


@pytest.mark.parametrize(
    "answer, words",
    [
        (nearest, "furthest"),
        (furthest_ignoring_freedom, "is not free"),
        (lambda p, i, f: None, "return"),
        (lambda p, i, f: p[shortcut_step(p, i, f)], "expected"),
    ],
)
def test_shortcut_step_slips(answer, words):
    r = check_shortcut_step(answer)
    assert r.state == "failed" and words in r.message, r.message


def test_shortcut_step_fallback_slip():
    # the path's own step is always free; this answer only finds it when segment_free says so
    r = check_shortcut_step(first_free_from_end_no_fallback)
    assert r.state == "failed" and "return i + 1" in r.message, r.message


def test_shortcut_step_todo_and_not_a_function():
    assert check_shortcut_step(todo).state == "todo"
    assert check_shortcut_step(3).state == "failed"


# --------------------------------------------------------------------------- edge test


def edge_free(collides, p, q, max_step_deg):
    d = (np.asarray(q) - p + np.pi) % (2 * np.pi) - np.pi
    k = max(1, math.ceil(np.abs(d).max() / math.radians(max_step_deg)))
    t = np.linspace(0, 1, k + 1)[:, None]
    return not collides(p + t * d).any()


def finer(collides, p, q, max_step_deg):
    return edge_free(collides, p, q, max_step_deg / 3)


def endpoints_only(collides, p, q, max_step_deg):
    return not collides(np.array([p, q])).any()


def no_wrap(collides, p, q, max_step_deg):
    d = np.asarray(q) - p
    k = max(1, math.ceil(np.abs(d).max() / math.radians(max_step_deg)))
    t = np.linspace(0, 1, k + 1)[:, None]
    return not collides(p + t * d).any()


def ten_points(collides, p, q, max_step_deg):
    d = (np.asarray(q) - p + np.pi) % (2 * np.pi) - np.pi
    t = np.linspace(0, 1, 10)[:, None]
    return not collides(p + t * d).any()


def test_edge_free_right_answers_pass():
    assert check_edge_free(edge_free).passed
    assert check_edge_free(finer).passed  # denser than asked is still right
    assert check_edge_free(lambda *a: np.bool_(edge_free(*a))).passed


@pytest.mark.parametrize(
    "answer, words",
    [
        (endpoints_only, "Both endpoints are free"),
        (ten_points, "no more than max_step_deg apart"),
        (no_wrap, "wrap each difference"),
        (lambda *a: "yes", "True or False"),
        (lambda *a: int(edge_free(*a)), "True or False"),
    ],
)
def test_edge_free_slips(answer, words):
    r = check_edge_free(answer)
    assert r.state == "failed" and words in r.message, r.message


# --------------------------------------------------------------------------- relaxation


def relax(cost, cell, occupied):
    new = np.array(cost, dtype=float)
    i, j = cell
    for di in (-1, 0, 1):
        for dj in (-1, 0, 1):
            a, b = i + di, j + dj
            if (di or dj) and 0 <= a < cost.shape[0] and 0 <= b < cost.shape[1]:
                if not occupied[a, b]:
                    new[a, b] = min(new[a, b], cost[i, j] + math.hypot(di, dj))
    return new


def in_place(cost, cell, occupied):
    cost[...] = relax(cost, cell, occupied)
    return cost


def diagonal_one(cost, cell, occupied):
    new = cost.copy()
    i, j = cell
    for di in (-1, 0, 1):
        for dj in (-1, 0, 1):
            a, b = i + di, j + dj
            if (di or dj) and 0 <= a < cost.shape[0] and 0 <= b < cost.shape[1]:
                if not occupied[a, b]:
                    new[a, b] = min(new[a, b], cost[i, j] + 1)
    return new


def no_min(cost, cell, occupied):
    new = cost.copy()
    i, j = cell
    for di in (-1, 0, 1):
        for dj in (-1, 0, 1):
            a, b = i + di, j + dj
            if (di or dj) and 0 <= a < cost.shape[0] and 0 <= b < cost.shape[1]:
                if not occupied[a, b]:
                    new[a, b] = cost[i, j] + math.hypot(di, dj)
    return new


def into_obstacles(cost, cell, occupied):
    return relax(cost, cell, np.zeros_like(occupied))


def negative_wrap(cost, cell, occupied):
    new = cost.copy()
    i, j = cell
    for di in (-1, 0, 1):
        for dj in (-1, 0, 1):
            a, b = i + di, j + dj
            if (di or dj) and a < cost.shape[0] and b < cost.shape[1] and not occupied[a, b]:
                new[a, b] = min(new[a, b], cost[i, j] + math.hypot(di, dj))
    return new


def test_relax_right_answers_pass():
    assert check_relax(relax).passed
    assert check_relax(lambda c, x, o: relax(c, x, o).tolist()).passed


def test_relax_changing_cost_in_place_fails():  # issue 20: the input is not the answer's
    result = check_relax(in_place)
    assert result.state == "failed" and "read-only" in result.message


@pytest.mark.parametrize(
    "answer, words",
    [
        (diagonal_one, "sqrt(2) long"),
        (no_min, "already had a lower cost"),
        (into_obstacles, "occupied"),
        (negative_wrap, "negative index"),
        (lambda c, x, o: None, "return"),
        (lambda c, x, o: c[:2], "shape"),
    ],
)
def test_relax_slips(answer, words):
    r = check_relax(answer)
    assert r.state == "failed" and words in r.message, r.message


def test_checks_never_raise_on_a_crashing_answer():
    for chk in (check_shortcut_step, check_edge_free, check_relax):
        r = chk(lambda *a: 1 / 0)
        assert r.state == "failed" and "ZeroDivisionError" in r.message
