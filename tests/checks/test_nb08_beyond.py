"""Checks of notebook 08 (course_lib/checks/nb08_beyond.py): the model answer's wrong
neighbours of the catalogue, each failing with the hint that names its slip, the soundness
of the check's cases, and the slips of issue 20."""

from __future__ import annotations

import math

import numpy as np
import pytest
from helpers import (
    assert_catalogue_covers,
    assert_fails_naming_its_slip,
    stub,
)

from course_lib import checks
from course_lib.checks.nb08_beyond import check_edge_free, check_relax, check_shortcut_step


def shortcut_returns_none(path, i, segment_free):
    return None


def shortcut_returns_the_point(path, i, segment_free):
    return shortcut_step(path, i, segment_free) and path[i]


def edge_free_says_yes(collides, p, q, max_step_deg):
    return "yes"


def edge_free_as_int(collides, p, q, max_step_deg):
    return int(edge_free(collides, p, q, max_step_deg))


def relax_returns_none(cost, cell, occupied):
    return None


def relax_returns_two_values(cost, cell, occupied):
    return cost[:2]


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


# name -> [(wrong answer, words its message must contain), ...]
WRONG: dict[str, list[tuple[object, str]]] = {
    "shortcut_step": [
        (nearest, "furthest"),
        (furthest_ignoring_freedom, "is not free"),
        (first_free_from_end_no_fallback, "return i + 1"),
        (shortcut_returns_none, "return"),
        (shortcut_returns_the_point, "expected"),
    ],
    "edge_free": [
        (endpoints_only, "Both endpoints are free"),
        (ten_points, "no more than max_step_deg apart"),
        (no_wrap, "wrap each difference"),
        (edge_free_says_yes, "True or False"),
        (edge_free_as_int, "True or False"),
    ],
    "relax": [
        (diagonal_one, "sqrt(2) long"),
        (no_min, "already had a lower cost"),
        (into_obstacles, "occupied"),
        (negative_wrap, "negative index"),
        (relax_returns_none, "return"),
        (relax_returns_two_values, "shape"),
    ],
}
CATALOGUE = [(name, k) for name in WRONG for k in range(len(WRONG[name]))]


def test_the_catalogue_covers_every_exercise_with_five_distinct_wrong_answers():
    assert_catalogue_covers("08_beyond_the_grid", WRONG)


@pytest.mark.parametrize(("name", "k"), CATALOGUE)
def test_a_wrong_answer_fails_with_the_hint_naming_its_slip(name, k):
    assert_fails_naming_its_slip(name, *WRONG[name][k])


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
    assert check_shortcut_step(stub).state == "todo"
    assert check_shortcut_step(3).state == "failed"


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


# --------------------------------------------------------------------------------------
# The slips of issue 20
# --------------------------------------------------------------------------------------


def _walk(collides, p, q, k, ends=(True, True)):
    d = (np.asarray(q) - p + np.pi) % (2 * np.pi) - np.pi
    t = np.linspace(0.0, 1.0, k + 1)
    t = t[(0 if ends[0] else 1) : (None if ends[1] else -1)][:, None]
    return not collides(p + t * d).any()


def edge_free_ends_and_middle(collides, p, q, max_step_deg):
    return _walk(collides, p, q, 2)


def edge_free_radians(collides, p, q, max_step_deg):
    d = (np.asarray(q) - p + np.pi) % (2 * np.pi) - np.pi
    return _walk(collides, p, q, max(1, int(np.ceil(np.abs(d).max() / max_step_deg))))


def edge_free_int(collides, p, q, max_step_deg):
    d = (np.asarray(q) - p + np.pi) % (2 * np.pi) - np.pi
    return _walk(collides, p, q, max(1, int(np.abs(d).max() / np.radians(max_step_deg))))


def _dense(p, q, max_step_deg):
    d = (np.asarray(q) - p + np.pi) % (2 * np.pi) - np.pi
    return max(1, int(np.ceil(np.abs(d).max() / np.radians(max_step_deg))))


def edge_free_without_p(collides, p, q, max_step_deg):
    return _walk(collides, p, q, _dense(p, q, max_step_deg), ends=(False, True))


def edge_free_without_q(collides, p, q, max_step_deg):
    return _walk(collides, p, q, _dense(p, q, max_step_deg), ends=(True, False))


def relax_in_place(cost, cell, occupied):
    i, j = cell
    for di in (-1, 0, 1):
        for dj in (-1, 0, 1):
            a, b = i + di, j + dj
            inside = 0 <= a < cost.shape[0] and 0 <= b < cost.shape[1]
            if (di or dj) and inside and not occupied[a, b]:
                cost[a, b] = min(cost[a, b], cost[i, j] + np.hypot(di, dj))
    return cost


def relax_int(cost, cell, occupied):
    new = np.zeros(cost.shape, dtype=int)
    return new


@pytest.mark.parametrize(
    "answer",
    [
        edge_free_ends_and_middle,
        edge_free_radians,
        edge_free_int,
        edge_free_without_p,
        edge_free_without_q,
    ],
)
def test_edge_free_slips_of_the_issue_fail(models, answer):
    result = checks.check_edge_free(answer)
    assert result.state == "failed", answer.__name__
    assert "% (2 * pi)" not in result.message  # never the model's own line


def test_a_missing_end_is_named():
    for answer, end in ((edge_free_without_p, "p"), (edge_free_without_q, "q")):
        result = checks.check_edge_free(answer)
        assert f"The end {end} itself collides" in result.message, result.message


def test_relax_changing_its_input_fails(models):
    result = checks.check_relax(relax_in_place)
    assert result.state == "failed" and "read-only" in result.message
    assert "work on a copy" in result.message


def test_relax_returning_integers_is_told_so_not_about_the_far_side():
    result = checks.check_relax(relax_int)
    assert result.state == "failed" and "dtype float" in result.message
    assert "far side" not in result.message
