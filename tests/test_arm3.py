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


@settings(max_examples=50, deadline=None)
@given(st.tuples(ANGLE, ANGLE, ANGLE))
def test_the_nearest_cell_is_the_two_link_grids_rule_one_axis_longer(q):
    """Both grids take the nearest of N samples per joint, modulo 2*pi: a slow loop here."""
    from course_lib import CSpace

    n = 12
    cs3 = CSpace3(
        np.zeros((n, n, n), dtype=bool), np.arange(n) * (2 * math.pi / n), 30.0, ARM3, ROOM
    )
    cs2 = CSpace.from_occupancy(np.zeros((n, n), dtype=bool))

    def slow(angle):
        a = math.fmod(angle, 2 * math.pi) % (2 * math.pi)
        return min(
            range(n),
            key=lambda m: min(abs(a - m * 2 * math.pi / n), abs(a - (m + n) * 2 * math.pi / n)),
        )

    expected = tuple(slow(a) for a in q)
    away = all(
        abs((a % (2 * math.pi)) / (2 * math.pi / n) % 1 - 0.5) > 1e-9 for a in q
    )  # not on a half-way point, where rounding may go either way
    if away:
        assert cs3.cell_of(q) == expected
        assert tuple(int(k) for k in cs2.cell_of(q[:2])) == expected[:2]
    assert cs3.n == cs2.n == n and cs3.step == cs2.step == 2 * math.pi / n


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
    with pytest.raises(TypeError, match="base"):
        Arm3(1, 1, 1, base=(0, "x"))
    with pytest.raises(TypeError, match="arm"):
        build_cspace3(Arm(1, 1), ROOM, 10)
    with pytest.raises(ValueError, match=r"q must .*shape \(\.\.\., 3\)"):
        ARM3.forward([0.0, 1.0])
    with pytest.raises(ValueError, match="cubic"):
        CSpace3(np.zeros((3, 3, 4), dtype=bool), np.zeros(3), 120.0, ARM3, ROOM)


# Issue 24: before these, each was accepted or answered wrongly (said in each case).


def test_a_bool_is_not_a_base_coordinate():
    with pytest.raises(TypeError, match="base"):  # was Arm3(..., base=(1.0, 0.0))
        Arm3(1, 1, 1, base=(True, 0))
    with pytest.raises(ValueError, match="l1"):  # was accepted: squares overflow past 1e154
        Arm3(1e300, 1, 1)


@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf])
def test_a_non_finite_angle_is_refused_not_a_nan_pose(bad):
    q = [bad, 0.0, 0.0]
    with pytest.raises(ValueError, match="q must"):  # was three NaN points
        ARM3.forward(q)
    with pytest.raises(ValueError, match="q must"):  # was True: "collides"
        collides3(ARM3, ROOM, q)
    cs = build_cspace3(ARM3, ROOM, 30)
    with pytest.raises(ValueError, match="q must"):  # was the cell (4, 0, 0)
        cs.cell_of(q)


@pytest.mark.parametrize("bad", [None, "0, 0, 0", {"q1": 0}])
def test_wrong_types_are_type_errors_naming_the_argument(bad):
    with pytest.raises(TypeError, match="q must"):
        ARM3.forward(bad)
    with pytest.raises(TypeError, match="arm must"):  # was ValueError
        collides3(bad, ROOM, [0, 0, 0])
    with pytest.raises(TypeError, match="workspace must"):
        collides3(ARM3, bad, [0, 0, 0])
    with pytest.raises(TypeError, match="workspace must"):
        build_cspace3(ARM3, bad, 30)


def test_cells_are_integers_never_truncated():
    cs = build_cspace3(ARM3, ROOM, 30)
    with pytest.raises(TypeError, match="cells"):  # was the cell (0, 1, 2) of (0.9, 1.5, 2.2)
        cs.q_of([0.9, 1.5, 2.2])
    with pytest.raises(ValueError, match="cells"):
        cs.q_of([0, 1])
    assert cs.q_of([1, 2, 3]).tolist() == [cs.angles[1], cs.angles[2], cs.angles[3]]


def _make_writeable(a: np.ndarray) -> None:
    """Every way back to writing, short of copying: the flag, setflags, and via the base."""
    for owner in (a, a.base):
        if owner is None or not isinstance(owner, np.ndarray):
            continue
        for attempt in (
            lambda o=owner: setattr(o.flags, "writeable", True),
            lambda o=owner: np.ndarray.setflags(o, write=True),
        ):
            with pytest.raises(ValueError):
                attempt()
    with pytest.raises(ValueError):
        a[...] = 9


def test_shared_arrays_are_read_only_for_good():
    start, goal = START3.copy(), GOAL3.copy()
    for shared in (START3, GOAL3):  # START3.flags.writeable = True used to work
        _make_writeable(shared)
    np.testing.assert_array_equal(START3, start)
    np.testing.assert_array_equal(GOAL3, goal)
    # the course task is what its docstring says, whatever a notebook tried above
    assert ARM3.forward(START3)[-1] == pytest.approx([20, 70])
    cs = build_cspace3(ARM3, ROOM, 30)
    for shared in (cs.occupied, cs.angles):  # both could be made writeable
        _make_writeable(shared)
    given = np.zeros((3, 3, 3), dtype=bool)
    made = CSpace3(given, np.arange(3) * (2 * np.pi / 3), 120.0, ARM3, ROOM)
    given[0, 0, 0] = True  # the caller's array is copied, not shared
    assert not made.occupied[0, 0, 0]
    _make_writeable(made.occupied)


def test_cspace3_checks_its_fields():
    occ = np.zeros((3, 3, 3), dtype=bool)
    angles = np.arange(3) * (2 * np.pi / 3)
    with pytest.raises(TypeError, match="occupied"):
        CSpace3(occ.astype(int), angles, 120.0, ARM3, ROOM)
    with pytest.raises(ValueError, match="angles"):
        CSpace3(occ, angles[:2], 120.0, ARM3, ROOM)
    with pytest.raises(ValueError, match="angles"):
        CSpace3(occ, [0, np.nan, 1], 120.0, ARM3, ROOM)
    with pytest.raises(ValueError, match="resolution_deg"):
        CSpace3(occ, angles, np.nan, ARM3, ROOM)
    with pytest.raises(TypeError, match="arm"):
        CSpace3(occ, angles, 120.0, Arm(1, 1), ROOM)


def test_course_task_is_free_on_the_course_base_and_needs_planning():
    assert ARM3.base == scenarios.BASE
    test = collision_test(ARM3, scenarios.WORKSPACE)
    assert not test(np.stack([START3, GOAL3])).any()
    assert dense_first_collision(test, [START3, GOAL3]) == 0  # the straight line hits the disc
    np.testing.assert_allclose(ARM3.forward(START3)[2], [20, 70], atol=1e-9)
    np.testing.assert_allclose(ARM3.forward(GOAL3)[2], [60, 40], atol=1e-9)
    assert not START3.flags.writeable
