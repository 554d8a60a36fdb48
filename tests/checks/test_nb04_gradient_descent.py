"""Checks of notebook 04 (course_lib/checks/nb04_gradient_descent.py): the edges of the
stop rules and the exercise's defaults (issue 20)."""

from __future__ import annotations

import numpy as np

from course_lib import checks


def is_local_minimum_library_defaults(path, step, window=20, min_progress=0.1):
    if len(path) - 1 < window:
        return False
    return bool(np.linalg.norm(path[-1] - path[-1 - window]) < min_progress * window * step)


def is_local_minimum_at_most(path, step, window=10, min_progress=0.3):  # <= at the threshold
    if len(path) - 1 < window:
        return False
    return bool(np.linalg.norm(path[-1] - path[-1 - window]) <= min_progress * window * step)


def is_local_minimum_needs_more(path, step, window=10, min_progress=0.3):  # exactly window: no
    if len(path) - 1 <= window:
        return False
    return bool(np.linalg.norm(path[-1] - path[-1 - window]) < min_progress * window * step)


def make_descend(model, *, zero_stop=True, reached_strict=False):
    """The model's loop with one rule changed."""

    def within(q, field, step):
        d = np.linalg.norm(q - field.goal)
        return d < step if reached_strict else d <= step

    def descend(field, start, step, max_iters):
        g = model.__globals__
        q = np.array(start, dtype=float)
        path = [q]
        if within(q, field, step):
            return "reached", np.array(path)
        for _ in range(max_iters):
            f = field.force(q)
            if zero_stop and not np.any(f):
                return "local_minimum", np.array(path)
            q = g["descent_step"](q, f, step)
            path.append(q)
            if not field.cspace.is_free(q):
                return "collision", np.array(path)
            if within(q, field, step):
                return "reached", np.array(path)
            if g["is_local_minimum"](np.array(path), step):
                return "local_minimum", np.array(path)
        return "max_iterations", np.array(path)

    return descend


def test_the_librarys_defaults_fail_and_are_named(models):
    assert checks.check_is_local_minimum(models["is_local_minimum"]).passed
    result = checks.check_is_local_minimum(is_local_minimum_library_defaults)
    assert result.state == "failed"
    assert "defaults are window=10, min_progress=0.3" in result.message


def test_the_threshold_and_the_window_edge_are_judged():
    at_most = checks.check_is_local_minimum(is_local_minimum_at_most)
    assert at_most.state == "failed" and "exactly 1 net" in at_most.message
    more = checks.check_is_local_minimum(is_local_minimum_needs_more)
    assert more.state == "failed" and "exactly window steps is long enough" in more.message


def test_descend_without_the_zero_force_stop_fails(models):
    model = models["descend"]
    assert checks.check_descend(model).passed
    result = checks.check_descend(make_descend(model, zero_stop=False))
    assert result.state == "failed" and "exactly zero" in result.message


def test_descend_with_a_strict_reached_test_fails(models):
    result = checks.check_descend(make_descend(models["descend"], reached_strict=True))
    assert result.state == "failed"
    assert '"reached" means |q - goal| <= step' in result.message
