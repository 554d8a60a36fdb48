"""Joint lengths, tip travel, the any-arm dense check and the shortcut.

The dense check is compared with the library's two-link ``first_collision`` (the points are
meant to be the same) and with a loop; the shortcut with properties that must hold for any
path and any re-check.
"""

from __future__ import annotations

import math
from functools import partial

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from course_lib import scenarios
from course_lib.arm3 import ARM3, GOAL3, START3
from course_lib.paths import (
    collision_test,
    dense_first_collision,
    joint_length,
    segments_clear,
    shortcut,
    tip_travel,
)
from course_lib.wavefront import first_collision, wavefront_path

TWO_PI = 2 * math.pi


def loop_length(path):
    total = 0.0
    for a, b in zip(path, path[1:]):
        d = [((y - x + math.pi) % TWO_PI) - math.pi for x, y in zip(a, b)]
        total += math.sqrt(sum(v * v for v in d))
    return total


@settings(max_examples=50, deadline=None)
@given(st.integers(1, 30), st.integers(1, 3), st.integers(0, 10**6))
def test_joint_length_is_the_sum_of_wrapped_steps(m, d, seed):
    path = np.random.default_rng(seed).uniform(0, TWO_PI, size=(m, d))
    assert joint_length(path) == pytest.approx(loop_length(path.tolist()), abs=1e-9)


def test_joint_length_across_the_seam():
    assert joint_length([[TWO_PI - 0.1, 0.0], [0.1, 0.0]]) == pytest.approx(0.2)
    assert joint_length([[1.0, 2.0]]) == 0.0


def test_tip_travel_two_and_three_links():
    s = scenarios.PATH_1
    path = wavefront_path(s.cspace(), s.start_q(), s.goal_q()).path
    tips = [s.arm.forward(a, b)[1] for a, b in path]
    want = sum(math.dist(p, q) for p, q in zip(tips, tips[1:]))
    assert tip_travel(s.arm, path) == pytest.approx(want)
    path3 = np.linspace(START3, GOAL3, 9)
    tips3 = [ARM3.forward(q)[2] for q in path3]
    assert tip_travel(ARM3, path3) == pytest.approx(
        sum(math.dist(p, q) for p, q in zip(tips3, tips3[1:]))
    )
    with pytest.raises(TypeError, match="arm"):
        tip_travel("arm", path)
    with pytest.raises(ValueError, match="path"):  # a third column was ignored
        tip_travel(s.arm, np.zeros((3, 3)))
    with pytest.raises(ValueError, match="path"):
        tip_travel(ARM3, np.zeros((3, 2)))


def random_paths(rng, count):
    for _ in range(count):
        m = int(rng.integers(1, 8))
        yield np.cumsum(rng.normal(scale=0.6, size=(m, 2)), axis=0) + rng.uniform(0, TWO_PI, 2)


@pytest.mark.parametrize("step", [0.25, 1.0, 7.0])
def test_dense_check_agrees_with_first_collision(step):
    rng = np.random.default_rng(5)
    hits = 0
    for name in ("PATH_1", "PATH_2"):
        s = scenarios.ALL[name]
        test = collision_test(s.arm, s.workspace)
        for path in random_paths(rng, 60):
            want = first_collision(s.arm, s.workspace, path, max_step_deg=step)
            assert dense_first_collision(test, path, max_step_deg=step) == want
            hits += want is not None
    assert 0 < hits < 120


def test_segments_clear_agrees_with_a_loop_for_three_links():
    rng = np.random.default_rng(9)
    test = collision_test(ARM3, scenarios.WORKSPACE)
    p = rng.uniform(0, TWO_PI, size=(40, 3))
    q = p + rng.normal(scale=0.3, size=(40, 3))
    got = segments_clear(test, p, q, max_step_deg=1.0)
    for e in range(40):
        d = (q[e] - p[e] + math.pi) % TWO_PI - math.pi
        k = max(1, math.ceil(np.max(np.abs(d)) / math.radians(1.0)))
        pts = np.array([p[e] + t / k * d for t in range(k + 1)])
        assert got[e] == (not test(pts).any())
    assert 0 < got.sum() < 40


def test_dense_check_limits():
    test = collision_test(ARM3, scenarios.WORKSPACE)
    with pytest.raises(ValueError, match="max_step_deg"):
        dense_first_collision(test, [START3, GOAL3], max_step_deg=0)
    with pytest.raises(ValueError, match="would test"):
        dense_first_collision(test, [START3, GOAL3], max_step_deg=1e-6)
    with pytest.raises(ValueError, match="path"):
        dense_first_collision(test, np.zeros((0, 3)))
    with pytest.raises(ValueError, match="same shape"):
        segments_clear(test, np.zeros((2, 3)), np.zeros((3, 3)))


def test_shortcut_with_everything_free_is_one_segment():
    path = np.random.default_rng(1).uniform(0, 6, size=(12, 2))
    out = shortcut(path, lambda seg: None)
    np.testing.assert_array_equal(out, path[[0, -1]])


def test_shortcut_keeps_the_original_step_when_nothing_else_is_free():
    path = np.arange(20, dtype=float).reshape(10, 2)

    def only_steps(seg):  # free only between neighbours of the original path
        return None if abs(seg[1, 0] - seg[0, 0]) <= 2.0 else 0

    np.testing.assert_array_equal(shortcut(path, only_steps), path)


def test_shortcut_takes_the_furthest_free_point():
    path = np.column_stack([np.arange(10.0), np.zeros(10)])

    def wall(seg):  # a segment may not span more than 3 steps
        return None if seg[1, 0] - seg[0, 0] <= 3 else 0

    np.testing.assert_array_equal(shortcut(path, wall)[:, 0], [0, 3, 6, 9])


@pytest.mark.parametrize("name", ["PATH_1", "PATH_2", "PATH_3", "LOCAL_MINIMUM"])
def test_shortcut_on_the_course_set_ups(name):
    s = scenarios.ALL[name]
    path = wavefront_path(s.cspace(), s.start_q(), s.goal_q()).path
    check = partial(first_collision, s.arm, s.workspace)
    assert check(path) is None
    short = shortcut(path, check)
    assert check(short) is None
    assert joint_length(short) <= joint_length(path) + 1e-12
    np.testing.assert_array_equal(short[[0, -1]], path[[0, -1]])
    rows = [int(np.flatnonzero((path == q).all(axis=1))[0]) for q in short]
    assert rows == sorted(rows)  # a subsequence, in order


@settings(max_examples=60, deadline=None)
@given(st.integers(2, 25), st.integers(0, 10**6), st.floats(0.0, 1.0))
def test_shortcut_properties_for_any_recheck(m, seed, p_free):
    rng = np.random.default_rng(seed)
    path = np.cumsum(rng.normal(scale=0.2, size=(m, 2)), axis=0)
    free_pairs = {}  # a made-up re-check: each (i, j) free or not, fixed per pair

    def index(q):
        return int(np.flatnonzero((path == q).all(axis=1))[0])

    def recheck(seg):
        key = (index(seg[0]), index(seg[1]))
        if key not in free_pairs:
            free_pairs[key] = bool(rng.random() < p_free)
        return None if free_pairs[key] else 0

    out = shortcut(path, recheck)
    rows = [index(q) for q in out]
    assert rows[0] == 0 and rows[-1] == m - 1 and rows == sorted(set(rows))
    for a, b in zip(rows, rows[1:]):
        # each kept jump is the path's own step or a segment the re-check passed, and no
        # later point from a was free (greedy: the furthest)
        assert b == a + 1 or free_pairs[(a, b)]
        assert all(not free_pairs.get((a, c), False) for c in range(b + 1, m))
    assert joint_length(out) <= joint_length(path) + 1e-9


# Issue 24: each of these was accepted or answered wrongly before (said in each case).

S, G = scenarios.PATH_1.start_q(), scenarios.PATH_1.goal_q()


@pytest.mark.parametrize("step", [1e-20, 1e-300, 5e-324])
def test_a_tiny_step_is_refused_never_a_colliding_segment_reported_clear(step):
    test = collision_test(scenarios.PATH_1.arm, scenarios.PATH_1.workspace)
    assert not segments_clear(test, [S], [G])[0]  # the straight line crosses the disc
    with pytest.raises(ValueError, match="max_step_deg.*would test"):  # was [True]
        segments_clear(test, [S], [G], max_step_deg=step)
    with pytest.raises(ValueError, match="max_step_deg.*would test"):
        dense_first_collision(test, [S, G], max_step_deg=step)


def test_every_dense_check_counts_steps_by_one_rule():
    # the two-link first_collision and the any-arm checks refuse the same request in the
    # same words: one shared step-count rule, not three copies of it
    arm, ws = scenarios.PATH_1.arm, scenarios.PATH_1.workspace
    test = collision_test(arm, ws)
    messages = []
    for call in (
        lambda: first_collision(arm, ws, [S, G], max_step_deg=1e-6),
        lambda: dense_first_collision(test, [S, G], max_step_deg=1e-6),
        lambda: segments_clear(test, [S], [G], max_step_deg=1e-6),
    ):
        with pytest.raises(ValueError, match="would test") as info:
            call()
        messages.append(str(info.value))
    assert len(set(messages)) == 1


def test_a_roadmap_with_a_tiny_step_is_refused_not_built_through_the_disc():
    from course_lib.roadmap import build_roadmap

    test = collision_test(scenarios.PATH_1.arm, scenarios.PATH_1.workspace)
    with pytest.raises(ValueError, match="max_step_deg"):  # was 49 colliding edges
        build_roadmap(test, 2, samples=30, k=4, max_step_deg=1e-20)


def test_the_two_link_test_refuses_a_third_column_and_a_single_one():
    test = collision_test(scenarios.PATH_1.arm, scenarios.WORKSPACE)
    with pytest.raises(ValueError, match="q must"):  # was read as (alpha, beta)
        test(np.zeros((2, 3)))
    with pytest.raises(ValueError, match="q must"):  # was an IndexError
        test(np.zeros((1, 1)))
    with pytest.raises(ValueError, match="q must"):
        test([np.nan, 0.0])
    three = collision_test(ARM3, scenarios.WORKSPACE)
    with pytest.raises(ValueError, match="q must"):
        three(np.zeros((2, 2)))


@pytest.mark.parametrize("bad", [None, "arm", 3.0, np.zeros(2)])
def test_wrong_types_are_type_errors_naming_the_argument(bad):
    with pytest.raises(TypeError, match="arm must"):  # was ValueError
        collision_test(bad, scenarios.WORKSPACE)
    with pytest.raises(TypeError, match="workspace must"):
        collision_test(ARM3, bad)
    with pytest.raises(TypeError, match="test must"):  # was "'NoneType' object is not callable"
        segments_clear(bad, [S], [G])
    with pytest.raises(TypeError, match="test must"):
        dense_first_collision(bad, [S, G])
    with pytest.raises(TypeError, match="first_collision must"):
        shortcut([S, G], bad)


@pytest.mark.parametrize("bad", [None, "0 1", {"a": 1}, [[0, "x"]]])
def test_a_path_that_is_not_numbers_is_a_type_error(bad):
    with pytest.raises(TypeError, match="path must"):  # joint_length(None) was a ValueError
        joint_length(bad)


@pytest.mark.parametrize("bad", [[[np.nan, 0]], [[0, np.inf]], np.zeros((0, 2)), [1.0, 2.0]])
def test_a_path_that_is_not_finite_or_not_m_by_d_is_a_value_error(bad):
    with pytest.raises(ValueError, match="path must"):
        joint_length(bad)


@pytest.mark.parametrize("verdict", ["x", 1.0, True, [0], np.zeros(1)])
def test_shortcut_refuses_a_recheck_that_does_not_answer(verdict):
    path = np.column_stack([np.arange(5.0), np.zeros(5)])
    with pytest.raises(TypeError, match="first_collision must"):  # "x" returned the path
        shortcut(path, lambda seg: verdict)


@pytest.mark.parametrize(
    "answer", [lambda q: "x", lambda q: None, lambda q: np.zeros(3, dtype=bool), lambda q: 1.5]
)
def test_segments_clear_refuses_a_test_that_does_not_answer(answer):
    with pytest.raises(TypeError, match="test must"):
        segments_clear(answer, [S], [G])


def test_a_path_the_test_refuses_is_named():
    two = collision_test(scenarios.PATH_1.arm, scenarios.WORKSPACE)
    with pytest.raises(ValueError, match=r"configurations of path \(3 joints\).*q must"):
        dense_first_collision(two, np.zeros((2, 3)))
    with pytest.raises(ValueError, match=r"configurations of p and q \(3 joints\)"):
        segments_clear(two, np.zeros((1, 3)), np.zeros((1, 3)))
