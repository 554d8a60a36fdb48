"""Checks of notebook 04 (course_lib/checks/nb04_gradient_descent.py): the model answer's wrong
neighbours of the catalogue, each failing with the hint that names its slip, the soundness
of the check's cases, and the slips of issue 20."""

from __future__ import annotations

import numpy as np
import pytest
from helpers import (
    MODELS,
    assert_catalogue_covers,
    assert_fails_naming_its_slip,
    descent_step_raw,
)

from course_lib import checks
from course_lib.checks import nb04_gradient_descent as nb04
from course_lib.descent import gradient_descent


def descent_step_worked_loop(q, force, step):  # the notebook's worked loop, pasted
    return q + step * force / np.linalg.norm(force)


def descent_step_nan_at_zero(q, force, step):
    return q + step * force / np.linalg.norm(force, axis=-1, keepdims=True)


def descent_step_against(q, force, step):
    norm = np.linalg.norm(force, axis=-1, keepdims=True)
    return q - step * force / np.where(norm > 0, norm, 1.0)


def descent_step_only_the_step(q, force, step):
    norm = np.linalg.norm(force, axis=-1, keepdims=True)
    return step * force / np.where(norm > 0, norm, 1.0)


def descent_step_in_place(q, force, step):
    norm = np.linalg.norm(force, axis=-1, keepdims=True)
    q += step * force / np.where(norm > 0, norm, 1.0)
    return q


def _net(path, back):
    return float(np.linalg.norm(path[-1] - back))


def is_local_minimum_from_start(path, step, window=10, min_progress=0.3):
    if len(path) - 1 < window:
        return False
    return _net(path, path[0]) < min_progress * window * step


def is_local_minimum_travelled(path, step, window=10, min_progress=0.3):
    if len(path) - 1 < window:
        return False
    tail = np.diff(path[-1 - window :], axis=0)
    return bool(np.linalg.norm(tail, axis=1).sum() < min_progress * window * step)


def is_local_minimum_no_window(path, step, window=10, min_progress=0.3):
    if len(path) - 1 < window:
        return False
    return _net(path, path[-1 - window]) < min_progress * step


def is_local_minimum_off_by_one(path, step, window=10, min_progress=0.3):
    if len(path) < window:
        return False
    return _net(path, path[-window]) < min_progress * window * step


def is_local_minimum_fixed_window(path, step, window=10, min_progress=0.3):
    return MODELS["is_local_minimum"](path, step, 10, min_progress)


def is_local_minimum_fixed_progress(path, step, window=10, min_progress=0.3):
    return MODELS["is_local_minimum"](path, step, window, 0.3)


def make_descend(
    check_collision=True,
    check_minimum=True,
    precheck=True,
    step_fn=None,
    reached_first=False,
    library=False,
):
    def descend(field, start, step, max_iters):
        if library:
            r = gradient_descent(field, start, step, max_iters, window=10, min_progress=0.3)
            return r.status, r.path
        q = np.array(start, dtype=float)
        path = [q]
        if precheck and np.linalg.norm(q - field.goal) <= step:
            return "reached", np.array(path)
        for _ in range(max_iters):
            f = field.force(q)
            if not np.any(f):
                return "local_minimum", np.array(path)
            q = (step_fn or descent_step)(q, f, step)
            path.append(q)
            near = np.linalg.norm(q - field.goal) <= step
            if reached_first and near:
                return "reached", np.array(path)
            if check_collision and not field.cspace.is_free(q):
                return "collision", np.array(path)
            if near:
                return "reached", np.array(path)
            if check_minimum and is_local_minimum(np.array(path), step):
                return "local_minimum", np.array(path)
        return "max_iterations", np.array(path)

    return descend


descent_step = MODELS["descent_step"]

is_local_minimum = MODELS["is_local_minimum"]

# name -> [(wrong answer, words its message must contain), ...]
WRONG: dict[str, list[tuple[object, str]]] = {
    "descent_step": [
        (descent_step_worked_loop, "its own length"),
        (descent_step_nan_at_zero, "no direction to step in"),
        (descent_step_raw, "Divide each force by its length"),
        (descent_step_against, "against the force"),
        (descent_step_only_the_step, "the step itself"),
        (descent_step_in_place, "changed the q or force"),
    ],
    "is_local_minimum": [
        (is_local_minimum_from_start, "not with the start"),
        (is_local_minimum_travelled, "not the distance travelled"),
        (is_local_minimum_no_window, "left window out"),
        (is_local_minimum_off_by_one, "path[-window] is only window - 1 steps back"),
        (is_local_minimum_fixed_window, "not a fixed 10"),
        (is_local_minimum_fixed_progress, "not a fixed 0.3"),
    ],
    "descend": [
        (make_descend(check_minimum=False), "is_local_minimum(path, step"),
        (make_descend(check_collision=False), "not field.cspace.is_free(q)"),
        (make_descend(precheck=False), "(0 steps, ending 'reached')"),
        (make_descend(step_fn=descent_step_raw), "every step must have length step"),
        (make_descend(reached_first=True), 'Test "collision" before "reached"'),
        (make_descend(library=True), "calls `gradient_descent`"),
    ],
}
CATALOGUE = [(name, k) for name in WRONG for k in range(len(WRONG[name]))]


def test_the_catalogue_covers_every_exercise_with_five_distinct_wrong_answers():
    assert_catalogue_covers("04_gradient_descent", WRONG)


@pytest.mark.parametrize(("name", "k"), CATALOGUE)
def test_a_wrong_answer_fails_with_the_hint_naming_its_slip(name, k):
    assert_fails_naming_its_slip(name, *WRONG[name][k])


def test_is_local_minimum_without_window_in_the_threshold_is_not_told_to_look_back():
    r = checks.check_is_local_minimum(is_local_minimum_no_window)
    assert "left window out" in r.message and "path[-1 - window], not" not in r.message


def test_descend_cases_cover_every_status_and_the_collision_near_the_goal():
    runs = [
        (gradient_descent(field, start, step, n, window=10, min_progress=0.3), field, step)
        for _, field, start, step, n in nb04._descend_fields()
    ]
    assert {r.status for r, _, _ in runs} == {
        "reached",
        "local_minimum",
        "collision",
        "max_iterations",
    }
    # a run whose colliding step lands within step of the goal: order of the tests matters
    assert any(
        r.status == "collision" and np.linalg.norm(r.path[-1] - f.goal) <= s for r, f, s in runs
    )


def test_descend_reference_is_the_library_descent_on_the_check_fields():
    for _, field, start, step, n in nb04._descend_fields():
        ref = nb04._reference_descend(field, start, step, n)
        lib = gradient_descent(field, start, step, n, window=10, min_progress=0.3)
        assert ref.status == lib.status and ref.iterations == lib.iterations
        assert np.allclose(ref.path, lib.path, rtol=0, atol=1e-12)


def test_local_minimum_cases_have_both_verdicts_and_ties_only_where_exact():
    verdicts = set()
    edges = {case[0] for case in nb04._edge_cases()}
    for text, path, step, window, progress, _ in nb04._local_minimum_cases():
        verdict, net = nb04._is_local_minimum(path, step, window, progress)
        verdicts.add(verdict)
        if net is None:
            continue
        threshold = progress * window * step
        if text in edges and abs(net - threshold) <= 1e-6:
            # a tie on purpose: every order of the product and the norm is exact there
            assert net == threshold == progress * (step * window) == (progress * step) * window
        else:
            assert abs(net - threshold) > 1e-6, text
    assert verdicts == {True, False}


def test_descent_step_reference_is_a_unit_step_or_none():
    for _, q, force, step in nb04._step_cases():
        moved = np.atleast_2d(nb04._unit_step(q, force, step) - q)
        norms = np.linalg.norm(np.atleast_2d(force), axis=-1)
        lengths = np.linalg.norm(moved, axis=-1)
        assert np.allclose(lengths[norms > 0], step) and np.all(lengths[norms == 0] == 0)
        cos = np.sum(moved * np.atleast_2d(force), axis=-1)[norms > 0]
        assert np.all(cos > 0)


# --------------------------------------------------------------------------------------
# The slips of issue 20
# --------------------------------------------------------------------------------------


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


def test_descend_testing_local_minimum_before_reached_fails(models):
    g = models["descend"].__globals__

    def descend(field, start, step, max_iters):
        q = np.array(start, dtype=float)
        path = [q]
        if np.linalg.norm(q - field.goal) <= step:
            return "reached", np.array(path)
        for _ in range(max_iters):
            f = field.force(q)
            if not np.any(f):
                return "local_minimum", np.array(path)
            q = g["descent_step"](q, f, step)
            path.append(q)
            if not field.cspace.is_free(q):
                return "collision", np.array(path)
            if g["is_local_minimum"](np.array(path), step):  # before "reached"
                return "local_minimum", np.array(path)
            if np.linalg.norm(q - field.goal) <= step:
                return "reached", np.array(path)
        return "max_iterations", np.array(path)

    result = checks.check_descend(descend)
    assert result.state == "failed"
    assert 'test "reached" before "local_minimum"' in result.message
