"""Checks of notebook 08 (course_lib/checks/nb08_beyond.py): the edge_free and relax slips
of issue 20, and hints that name the slip made without printing the model's line."""

from __future__ import annotations

import numpy as np
import pytest

from course_lib import checks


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
    assert checks.check_edge_free(models["edge_free"]).passed
    result = checks.check_edge_free(answer)
    assert result.state == "failed", answer.__name__
    assert "% (2 * pi)" not in result.message  # never the model's own line


def test_a_missing_end_is_named():
    for answer, end in ((edge_free_without_p, "p"), (edge_free_without_q, "q")):
        result = checks.check_edge_free(answer)
        assert f"The end {end} itself collides" in result.message, result.message


def test_relax_changing_its_input_fails(models):
    assert checks.check_relax(models["relax"]).passed
    result = checks.check_relax(relax_in_place)
    assert result.state == "failed" and "read-only" in result.message


def test_relax_returning_integers_is_told_so_not_about_the_far_side():
    result = checks.check_relax(relax_int)
    assert result.state == "failed" and "dtype float" in result.message
    assert "far side" not in result.message
