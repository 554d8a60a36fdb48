"""The three-link arm: kinematics, the exact collision test and the 3-D C-space grid.

Everything is compared with slow loops written here (one configuration, one segment at a
time) or with the two-link arm, never with numbers the code under test produced.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from course_lib import Arm, Circle, Rectangle, Workspace, scenarios
from course_lib.arm3 import (
    ARM3,
    GOAL3,
    MAX_CELLS3,
    START3,
    Arm3,
    CSpace3,
    build_cspace3,
    collides3,
)
from course_lib.paths import collision_test, dense_first_collision

ANGLE = st.floats(-10, 10, allow_nan=False)
ROOM = Workspace(obstacles=[Circle((40, 60), 8), Rectangle(70, 80, 20, 45)])


def slow_points(arm: Arm3, q) -> list[tuple[float, float]]:
    """Base, joints and tip, one link at a time."""
    pts = [arm.base]
    heading = 0.0
    for k, (length, angle) in enumerate(zip(arm.lengths, q)):
        heading = angle if k == 0 else heading - angle  # each joint clockwise from the last
        x, y = pts[-1]
        pts.append((x + length * math.cos(heading), y + length * math.sin(heading)))
    return pts


def slow_collides(arm: Arm3, ws: Workspace, q) -> bool:
    pts = slow_points(arm, q)
    return any(bool(ws.segment_collides(np.array(a), np.array(b))) for a, b in zip(pts, pts[1:]))


@settings(max_examples=60, deadline=None)
@given(ANGLE, ANGLE, ANGLE)
def test_forward_is_the_chain_of_links(a, b, c):
    arm = Arm3(30, 25, 20, base=(50, 10))
    got = arm.forward([a, b, c])
    want = slow_points(arm, (a, b, c))[1:]
    for g, w in zip(got, want):
        np.testing.assert_allclose(g, w, atol=1e-9)


@settings(max_examples=40, deadline=None)
@given(ANGLE, ANGLE, ANGLE)
def test_first_two_links_are_the_two_link_arm(a, b, c):
    arm3 = Arm3(35, 30, 12, base=(5, -3))
    _, tip2 = Arm(35, 30, base=(5, -3)).forward(a, b)
    np.testing.assert_allclose(arm3.forward([a, b, c])[1], tip2, atol=1e-9)


def test_forward_broadcasts_over_leading_axes():
    q = np.random.default_rng(0).uniform(-4, 4, size=(4, 5, 3))
    p1, p2, tip = ARM3.forward(q)
    assert tip.shape == (4, 5, 2)
    np.testing.assert_allclose(tip[2, 3], ARM3.forward(q[2, 3])[2])


@settings(max_examples=60, deadline=None)
@given(st.floats(0, 2 * math.pi), st.floats(5, 50), st.floats(0, 2 * math.pi))
def test_inverse_round_trip(theta, r, phi):
    arm = Arm3(30, 25, 20, base=(50, 10))
    # a target whose joint-3 point is at distance r (reachable by links 1 and 2)
    w = np.array([50 + r * math.cos(theta), 10 + r * math.sin(theta)])
    target = w + 20 * np.array([math.cos(phi), math.sin(phi)])
    for elbow in ("up", "down"):
        q = arm.inverse(*target, phi, elbow=elbow)
        _, p2, tip = arm.forward(q)
        np.testing.assert_allclose(tip, target, atol=1e-7)
        d = tip - p2
        turn = (math.atan2(d[1], d[0]) - phi + math.pi) % (2 * math.pi) - math.pi
        assert abs(turn) < 1e-7  # the last link points along phi
        assert np.all((q >= 0) & (q < 2 * math.pi))


def test_collides3_agrees_with_a_loop():
    rng = np.random.default_rng(3)
    q = rng.uniform(0, 2 * math.pi, size=(300, 3))
    got = collides3(ARM3, ROOM, q)
    want = [slow_collides(ARM3, ROOM, row) for row in q]
    assert got.tolist() == want
    assert 0 < sum(want) < 300  # both kinds of configuration were tested


@pytest.mark.parametrize("res", [30, 20, 10])
def test_grid_agrees_with_the_exact_test_in_every_cell(res):
    cs = build_cspace3(ARM3, ROOM, res)
    n = cs.n
    i, j, k = np.meshgrid(np.arange(n), np.arange(n), np.arange(n), indexing="ij")
    q = np.stack([cs.angles[i], cs.angles[j], cs.angles[k]], axis=-1)
    np.testing.assert_array_equal(cs.occupied, collides3(ARM3, ROOM, q))
    np.testing.assert_allclose(cs.angles, np.arange(n) * 2 * math.pi / n)


def test_grid_samples_by_a_loop_at_30_degrees():
    cs = build_cspace3(ARM3, ROOM, 30)
    a = np.radians(np.arange(0, 360, 30))
    for ii in range(0, 12, 3):
        for jj in range(12):
            for kk in range(0, 12, 2):
                assert cs.occupied[ii, jj, kk] == slow_collides(ARM3, ROOM, (a[ii], a[jj], a[kk]))


def test_grid_is_read_only_and_its_cells_round_trip():
    cs = build_cspace3(ARM3, ROOM, 10)
    with pytest.raises(ValueError):
        cs.occupied[0, 0, 0] = True
    with pytest.raises(ValueError):
        cs.angles[0] = 1.0
    cells = np.array([[0, 5, 35], [12, 0, 7]])
    for c in cells:
        assert cs.cell_of(cs.q_of(c)) == tuple(c)
    assert cs.cell_of(np.radians([-1.0, 361.0, 725.0])) == (0, 0, 0)


def test_resolution_limits():
    with pytest.raises(ValueError, match="resolution_deg"):
        build_cspace3(ARM3, ROOM, 0)
    with pytest.raises(ValueError, match="at most 120"):
        build_cspace3(ARM3, ROOM, 200)
    with pytest.raises(ValueError, match="cells"):
        build_cspace3(ARM3, ROOM, 1)  # 360**3 cells, refused before any allocation
    assert 180**3 == MAX_CELLS3


def test_bad_arguments_name_themselves():
    with pytest.raises(ValueError, match="l3"):
        Arm3(1, 1, 0)
    with pytest.raises(ValueError, match="base"):
        Arm3(1, 1, 1, base=(0, "x"))
    with pytest.raises(ValueError, match="arm"):
        build_cspace3(Arm(1, 1), ROOM, 10)
    with pytest.raises(ValueError, match="last axis of 3"):
        ARM3.forward([0.0, 1.0])
    with pytest.raises(ValueError, match="cubic"):
        CSpace3(np.zeros((3, 3, 4), dtype=bool), np.zeros(3), 120.0, ARM3, ROOM)


def test_course_task_is_free_on_the_course_base_and_needs_planning():
    assert ARM3.base == scenarios.BASE
    test = collision_test(ARM3, scenarios.WORKSPACE)
    assert not test(np.stack([START3, GOAL3])).any()
    assert dense_first_collision(test, [START3, GOAL3]) == 0  # the straight line hits the disc
    np.testing.assert_allclose(ARM3.forward(START3)[2], [20, 70], atol=1e-9)
    np.testing.assert_allclose(ARM3.forward(GOAL3)[2], [60, 40], atol=1e-9)
    assert not START3.flags.writeable
