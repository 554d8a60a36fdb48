"""Wave-front labels, wave-front paths and the dense path re-check.

The labels are compared with the slow, obviously-correct deque BFS of ``oracles.py``; the paths
and ``first_collision`` are checked through properties and hand-made cases, never against
numbers produced by the code under test.
"""

from __future__ import annotations

import tracemalloc

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from oracles import bfs_labels, moore, neighbours

from course_lib import Arm, Circle, CSpace, Rectangle, Workspace, build_cspace
from course_lib._validate import MemoryBudgetError, memory_budget, set_memory_budget
from course_lib.cspace import collides
from course_lib.wavefront import (
    _cached_table,
    _neighbour_table,
    first_collision,
    moore_steps,
    wave_labels,
    wave_path,
    wavefront,
    wavefront_path,
)

MOORE = moore(2)


def moves(occ, i, j, wrap, corner_cutting):
    """The cells one Moore step from (i, j) by the planner's rules (the shared oracle's)."""
    return neighbours(occ, (i, j), wrap=wrap, corner_cutting=corner_cutting)


def reference_labels(occ, goal, wrap, corner_cutting):
    return bfs_labels(occ, goal, wrap=wrap, corner_cutting=corner_cutting)


def step_of(c0: tuple[int, int], c1: tuple[int, int], n: int, wrap: bool) -> tuple[int, int]:
    di, dj = c1[0] - c0[0], c1[1] - c0[1]
    if wrap:
        di = (di + 1) % n - 1
        dj = (dj + 1) % n - 1
    return di, dj


def cells_of(cs: CSpace, path: np.ndarray) -> list[tuple[int, int]]:
    i, j = cs.cell_of(path)
    return list(zip(i.tolist(), j.tolist()))


def random_grid(n: int, density: float, seed: int) -> tuple[np.ndarray, tuple[int, int]]:
    rng = np.random.default_rng(seed)
    occ = rng.random((n, n)) < density
    goal = (int(rng.integers(n)), int(rng.integers(n)))
    occ[goal] = False
    return occ, goal


grids = st.tuples(
    st.integers(3, 30),
    st.floats(0.0, 0.75),
    st.integers(0, 2**32 - 1),
    st.booleans(),
    st.booleans(),
)


@settings(max_examples=120, deadline=None)
@given(grids)
def test_labels_match_a_deque_bfs(grid):
    n, density, seed, wrap, corner_cutting = grid
    occ, goal = random_grid(n, density, seed)
    cs = CSpace.from_occupancy(occ)
    before = cs.occupied.copy()
    lab = wavefront(cs, cs.q_of(*goal), wrap=wrap, corner_cutting=corner_cutting)
    np.testing.assert_array_equal(lab, reference_labels(occ, goal, wrap, corner_cutting))
    np.testing.assert_array_equal(cs.occupied, before)
    assert lab.shape == (n, n) and np.issubdtype(lab.dtype, np.integer)
    assert lab[goal] == 2
    assert np.all(lab[occ] == 1)
    assert np.all(lab[~occ] != 1)


@settings(max_examples=60, deadline=None)
@given(grids)
def test_every_reached_cell_has_a_neighbour_one_lower(grid):
    n, density, seed, wrap, corner_cutting = grid
    occ, goal = random_grid(n, density, seed)
    cs = CSpace.from_occupancy(occ)
    lab = wavefront(cs, cs.q_of(*goal), wrap=wrap, corner_cutting=corner_cutting)
    for i, j in zip(*np.nonzero(lab > 2)):
        lower = []
        for a, b in moves(occ, i, j, wrap, corner_cutting):
            lower.append(lab[a, b] == lab[i, j] - 1)
            if not occ[a, b]:  # a free neighbour is reached too, at most one value away
                assert lab[a, b] >= 2 and abs(lab[a, b] - lab[i, j]) <= 1
        assert any(lower), (i, j)


def assert_valid_path(cs, lab, res, start, goal, wrap, corner_cutting):
    occ = cs.occupied
    n = cs.n
    cells = cells_of(cs, res.path)
    assert res.path.shape == (len(cells), 2)
    assert res.status == "reached" and res.reached
    assert cells[0] == start and cells[-1] == goal
    np.testing.assert_allclose(res.path[0], cs.q_of(*start))
    assert res.iterations == len(cells) - 1 == lab[start] - 2
    assert np.all((res.path >= 0) & (res.path < 2 * np.pi))
    for c0, c1 in zip(cells, cells[1:]):
        di, dj = step_of(c0, c1, n, wrap)
        assert (di, dj) in MOORE, (c0, c1)
        assert lab[c1] == lab[c0] - 1
        assert not occ[c1]
        if not corner_cutting and di and dj:
            assert not (occ[(c0[0] + di) % n, c0[1]] and occ[c0[0], (c0[1] + dj) % n])


@settings(max_examples=60, deadline=None)
@given(grids, st.integers(0, 2**32 - 1))
def test_paths_descend_one_value_per_moore_step(grid, pick):
    n, density, seed, wrap, corner_cutting = grid
    occ, goal = random_grid(n, density, seed)
    cs = CSpace.from_occupancy(occ)
    lab = reference_labels(occ, goal, wrap, corner_cutting)
    reached = np.argwhere(lab >= 2)
    rng = np.random.default_rng(pick)
    for start in reached[rng.permutation(len(reached))[:8]]:
        start = tuple(int(k) for k in start)
        res = wavefront_path(
            cs, cs.q_of(*start), cs.q_of(*goal), wrap=wrap, corner_cutting=corner_cutting
        )
        assert_valid_path(cs, lab, res, start, goal, wrap, corner_cutting)
    for start in np.argwhere(lab == 0)[:3]:
        res = wavefront_path(
            cs, cs.q_of(*start), cs.q_of(*goal), wrap=wrap, corner_cutting=corner_cutting
        )
        assert res.status == "unreachable" and not res.reached
        assert res.iterations == 0
        np.testing.assert_allclose(res.path, cs.q_of(*start)[None])


def test_orphan_start_is_unreachable():
    occ = np.zeros((7, 7), dtype=bool)
    occ[2:5, 2:5] = True
    occ[3, 3] = False  # a free cell walled in on all eight sides
    cs = CSpace.from_occupancy(occ)
    for wrap in (False, True):
        lab = wavefront(cs, cs.q_of(0, 0), wrap=wrap)
        assert lab[3, 3] == 0
        res = wavefront_path(cs, cs.q_of(3, 3), cs.q_of(0, 0), wrap=wrap)
        assert res.status == "unreachable"
        assert res.path.shape == (1, 2) and res.iterations == 0


def test_corner_cutting_applies_to_the_wave_and_the_path():
    # the start (0, 0) touches the rest only through a diagonal between two obstacles
    occ = np.array([[0, 1, 0], [1, 0, 0], [0, 0, 0]], dtype=bool)
    cs = CSpace.from_occupancy(occ)
    start, goal = cs.q_of(0, 0), cs.q_of(2, 2)
    assert wavefront(cs, goal)[0, 0] == 4
    assert wavefront(cs, goal, corner_cutting=False)[0, 0] == 0
    assert wavefront_path(cs, start, goal).iterations == 2
    assert wavefront_path(cs, start, goal, corner_cutting=False).status == "unreachable"
    # with wrap the start has other, legal ways out
    res = wavefront_path(cs, start, goal, wrap=True, corner_cutting=False)
    assert res.reached
    lab = reference_labels(occ, (2, 2), True, False)
    assert_valid_path(cs, lab, res, (0, 0), (2, 2), True, False)


def test_wrap_crosses_the_seam():
    occ = np.zeros((12, 12), dtype=bool)
    occ[:, 6] = True  # a wall at beta = 180 deg: without wrap the two halves are cut apart
    cs = CSpace.from_occupancy(occ)
    start, goal = cs.q_of(5, 2), cs.q_of(5, 9)
    assert wavefront_path(cs, start, goal).status == "unreachable"
    res = wavefront_path(cs, start, goal, wrap=True)
    assert res.reached and res.iterations == 5  # 2 -> 1 -> 0 -> 11 -> 10 -> 9
    betas = np.degrees(res.path[:, 1])
    assert betas.min() >= 0 and betas.max() < 360
    assert np.any(np.abs(np.diff(betas)) > 180)  # the stored angles jump at the seam


@pytest.mark.parametrize("wrap", [False, True])
def test_paths_in_free_space_turn_at_most_once(wrap):
    # in an empty grid the straightest shortest path is one straight run and one diagonal run
    n = 21  # odd: on the torus every cell has one shortest way round to each other cell
    cs = CSpace.from_occupancy(np.zeros((n, n), dtype=bool))
    rng = np.random.default_rng(1)
    for _ in range(40):
        s, g = rng.integers(n, size=(2, 2))
        res = wavefront_path(cs, cs.q_of(*s), cs.q_of(*g), wrap=wrap)
        offset = g - s
        if wrap:
            offset = (offset + n // 2) % n - n // 2
        assert res.iterations == np.max(np.abs(offset))
        cells = np.array(cells_of(cs, res.path))
        steps = np.diff(cells, axis=0)
        if wrap:
            steps = (steps + 1) % n - 1
        turns = np.sum(np.any(steps[1:] != steps[:-1], axis=1))
        assert turns <= 1, (s, g, cells)
        again = wavefront_path(cs, cs.q_of(*s), cs.q_of(*g), wrap=wrap)
        np.testing.assert_array_equal(again.path, res.path)


def test_goal_or_start_in_collision_raises():
    occ = np.zeros((8, 8), dtype=bool)
    occ[4, 4] = True
    cs = CSpace.from_occupancy(occ)
    with pytest.raises(ValueError, match=r"goal.*180 deg.*collision"):
        wavefront(cs, cs.q_of(4, 4))
    with pytest.raises(ValueError, match="goal"):
        wavefront_path(cs, cs.q_of(0, 0), cs.q_of(4, 4))
    with pytest.raises(ValueError, match=r"start.*collision"):
        wavefront_path(cs, cs.q_of(4, 4), cs.q_of(0, 0))
    with pytest.raises(ValueError, match="shape"):
        wavefront(cs, [0.0, 0.0, 0.0])
    with pytest.raises(TypeError, match="cspace must be a CSpace"):
        wavefront(occ, [0.0, 0.0])


def test_real_cspace_matches_the_reference():
    arm = Arm(35, 35, base=(50, 10))
    ws = Workspace(obstacles=[Circle((40, 55), 8)])
    cs = build_cspace(arm, ws, resolution_deg=5)
    goal_q = np.array(arm.inverse(60, 40, elbow="up"))
    start_q = np.array(arm.inverse(20, 70, elbow="up"))
    goal = tuple(int(k) for k in cs.cell_of(goal_q))
    start = tuple(int(k) for k in cs.cell_of(start_q))
    for wrap in (False, True):
        lab = wavefront(cs, goal_q, wrap=wrap)
        ref = reference_labels(cs.occupied, goal, wrap, True)
        np.testing.assert_array_equal(lab, ref)
        res = wavefront_path(cs, start_q, goal_q, wrap=wrap)
        assert_valid_path(cs, ref, res, start, goal, wrap, True)


# ---------------------------------------------------------------- first_collision

ARM = Arm(35, 35, base=(50, 10))
DISC = Workspace(obstacles=[Circle((40, 55), 8)])


def deg(*rows):
    return np.radians(np.array(rows, dtype=float))


def test_first_collision_finds_a_collision_through_an_obstacle():
    # the stretched arm (beta = 0) swept from 60 to 120 deg passes over the disc
    assert collides(ARM, DISC, np.radians(100), 0.0)
    assert first_collision(ARM, DISC, deg([60, 0], [100, 0], [120, 0])) == 0
    assert first_collision(ARM, DISC, deg([60, 0], [80, 0], [100, 0], [120, 0])) == 1
    assert first_collision(ARM, DISC, deg([60, 0], [70, 0], [80, 0], [90, 0], [120, 0])) == 3


def test_first_collision_checks_both_endpoints():
    # a block whose lower edge the tip reaches only at the very end (alpha = 90 deg, y = 80)
    cap = Workspace(obstacles=[Rectangle(49, 51, 80 - 1e-4, 90)])
    assert collides(ARM, cap, np.radians(90), 0.0)
    assert not collides(ARM, cap, np.radians(90 - 0.1), 0.0)
    assert first_collision(ARM, cap, deg([60, 0], [75, 0], [90, 0])) == 1
    assert first_collision(ARM, cap, deg([90, 0], [60, 0])) == 0
    assert first_collision(ARM, cap, deg([90, 0])) == 0  # a one-point path
    assert first_collision(ARM, cap, deg([60, 0])) is None


def test_first_collision_passes_a_clearly_free_path():
    path = deg([60, 0], [75, 10], [90, 0], [90, 40])
    # independently: every configuration on a much finer sampling is free
    t = np.linspace(0, 1, 2001)[:, None]
    for a, b in zip(path, path[1:]):
        q = a + t * (b - a)
        assert not collides(ARM, DISC, q[:, 0], q[:, 1]).any()
    assert first_collision(ARM, DISC, path) is None
    assert first_collision(ARM, DISC, path[:1]) is None


def test_first_collision_catches_a_thin_obstacle_between_free_samples():
    wall = Workspace(obstacles=[Rectangle(49.9, 50.1, 40, 60)])  # 0.2 units thick
    path = deg([60, 0], [80, 0], [100, 0])
    assert not collides(ARM, wall, path[:, 0], path[:, 1]).any()  # every sample is free
    assert first_collision(ARM, wall, path) == 1  # the arm is vertical (x = 50) at 90 deg
    assert first_collision(ARM, wall, path, max_step_deg=25) is None  # too coarse to see it


def test_first_collision_takes_the_short_way_round():
    arm = Arm(20, 20, base=(50, 50))
    ws = Workspace(obstacles=[Rectangle(75, 76, 49, 51)])  # on the arm's line at alpha = 0
    short = deg([350, 0], [10, 0])
    assert first_collision(arm, ws, short) == 0
    # the long way round (through 180 deg) is free: the wrap rule really changes the answer
    assert first_collision(arm, ws, deg([350, 0], [180, 0], [10, 0])) is None
    assert first_collision(arm, ws, deg([0, 350], [0, 10])) == 0


def test_first_collision_matches_a_per_segment_loop():
    rng = np.random.default_rng(3)
    step = 0.5
    for _ in range(20):
        path = rng.uniform(0, 2 * np.pi, size=(int(rng.integers(1, 6)), 2))
        path = path[0] + np.cumsum(rng.normal(0, 0.3, size=path.shape), axis=0)
        expected = None
        segments = zip(path, path[1:]) if len(path) > 1 else [(path[0], path[0])]
        for k, (a, b) in enumerate(segments):
            d = (b - a + np.pi) % (2 * np.pi) - np.pi  # all |d| < pi here
            m = max(1, int(np.ceil(np.max(np.abs(np.degrees(d))) / step)))
            q = a + np.linspace(0, 1, m + 1)[:, None] * d
            if collides(ARM, DISC, q[:, 0], q[:, 1]).any():
                expected = k
                break
        assert first_collision(ARM, DISC, path, max_step_deg=step) == expected


def test_first_collision_validates_its_input():
    good = deg([60, 0], [90, 0])
    for bad_step in (0, -1, np.nan, np.inf):
        with pytest.raises(ValueError, match="max_step_deg"):
            first_collision(ARM, DISC, good, max_step_deg=bad_step)
    for bad_path in (np.zeros(2), np.zeros((0, 2)), np.zeros((3, 3)), [[0.0, np.nan]]):
        with pytest.raises(ValueError, match="path"):
            first_collision(ARM, DISC, bad_path)
    with pytest.raises(ValueError, match="max_step_deg"):
        first_collision(ARM, DISC, good, max_step_deg=1e-7)


def test_given_labels_give_the_same_paths_and_are_checked():
    rng = np.random.default_rng(7)
    occ = rng.random((25, 25)) < 0.25
    occ[12, 12] = False
    cs = CSpace.from_occupancy(occ)
    goal = cs.q_of(12, 12)
    for wrap in (False, True):
        for cut in (True, False):
            wave = wavefront(cs, goal, wrap=wrap, corner_cutting=cut)
            for i, j in zip(*np.nonzero(~occ)):
                a = wavefront_path(cs, cs.q_of(i, j), goal, wrap=wrap, corner_cutting=cut)
                b = wavefront_path(
                    cs, cs.q_of(i, j), goal, wrap=wrap, corner_cutting=cut, labels=wave
                )
                assert a.status == b.status
                np.testing.assert_array_equal(a.path, b.path)
    free = np.argwhere(~occ)
    other_goal = cs.q_of(*free[0])
    with pytest.raises(ValueError, match="another goal"):
        wavefront_path(cs, cs.q_of(*free[1]), goal, labels=wavefront(cs, other_goal))
    with pytest.raises(ValueError, match="another C-space"):
        bad = wavefront(cs, goal)
        bad[bad == 1] = 0
        wavefront_path(cs, cs.q_of(*free[1]), goal, labels=bad)
    with pytest.raises(ValueError, match="wave grid"):
        wavefront_path(cs, cs.q_of(*free[1]), goal, labels=np.zeros((3, 3), dtype=int))


# ---------------------------------------------------------------- the grid-level wave

shapes = st.lists(st.integers(1, 7), min_size=1, max_size=3).map(tuple)


def random_occupancy(shape, density, seed):
    rng = np.random.default_rng(seed)
    occ = rng.random(shape) < density
    goal = tuple(int(rng.integers(s)) for s in shape)
    occ[goal] = False
    return occ, goal


@settings(max_examples=150, deadline=None)
@given(shapes, st.floats(0.0, 0.7), st.integers(0, 2**32 - 1), st.booleans(), st.booleans())
def test_wave_labels_match_the_oracle_in_any_dimension(shape, density, seed, wrap, cut):
    occ, goal = random_occupancy(shape, density, seed)
    occ.flags.writeable = False  # a read-only grid is fine: it is only read
    lab = wave_labels(occ, goal, wrap=wrap, corner_cutting=cut)
    assert lab.shape == occ.shape and np.issubdtype(lab.dtype, np.integer)
    np.testing.assert_array_equal(lab, bfs_labels(occ, goal, wrap=wrap, corner_cutting=cut))


@settings(max_examples=100, deadline=None)
@given(shapes, st.floats(0.0, 0.6), st.integers(0, 2**32 - 1), st.booleans(), st.booleans())
def test_wave_path_descends_one_value_per_allowed_step(shape, density, seed, wrap, cut):
    occ, goal = random_occupancy(shape, density, seed)
    lab = bfs_labels(occ, goal, wrap=wrap, corner_cutting=cut)
    for start in map(tuple, np.argwhere(lab != 1)):
        path = wave_path(lab, start, wrap=wrap, corner_cutting=cut)
        if lab[start] == 0:
            assert path is None
            continue
        assert path.shape == (lab[start] - 1, occ.ndim)
        assert np.issubdtype(path.dtype, np.integer)
        cells = [tuple(int(k) for k in c) for c in path]
        assert cells[0] == start and cells[-1] == goal
        for c0, c1 in zip(cells, cells[1:]):
            allowed = set(neighbours(occ, c0, wrap=wrap, corner_cutting=cut))
            assert c1 in allowed and lab[c1] == lab[c0] - 1


def test_a_rectangular_grid_needs_no_padding():
    # notebook 06's 7 x 9 hand-made grid used to be padded to 9 x 9
    occ = np.zeros((7, 9), dtype=bool)
    occ[1:6, 4] = True
    lab = wave_labels(occ, (3, 7))
    np.testing.assert_array_equal(lab, bfs_labels(occ, (3, 7)))
    path = wave_path(lab, (3, 1))
    assert path[0].tolist() == [3, 1] and path[-1].tolist() == [3, 7]
    assert len(path) - 1 == lab[3, 1] - 2


def test_corner_cutting_in_three_dimensions():
    # a body diagonal between six occupied corners, and a face diagonal between two
    cube = np.ones((2, 2, 2), dtype=bool)
    cube[0, 0, 0] = cube[1, 1, 1] = False
    assert wave_labels(cube, (1, 1, 1))[0, 0, 0] == 3
    assert wave_labels(cube, (1, 1, 1), corner_cutting=False)[0, 0, 0] == 0
    assert wave_path(wave_labels(cube, (1, 1, 1)), (0, 0, 0)).tolist() == [[0, 0, 0], [1, 1, 1]]
    cube[0, 1, 1] = False  # one free corner: the body diagonal is no longer a squeeze
    assert wave_labels(cube, (1, 1, 1), corner_cutting=False)[0, 0, 0] == 3
    face = np.array([[[False, True], [True, False]]])
    assert wave_labels(face, (0, 1, 1))[0, 0, 0] == 3
    assert wave_labels(face, (0, 1, 1), corner_cutting=False)[0, 0, 0] == 0
    assert len(moore_steps(3)) == 26 and len(set(moore_steps(3))) == 26


def test_grid_level_input_is_checked():
    occ = np.zeros((4, 5), dtype=bool)
    with pytest.raises(TypeError, match="wrap"):
        wave_labels(occ, (0, 0), wrap="no")
    with pytest.raises(TypeError, match="corner_cutting"):
        wave_labels(occ, (0, 0), corner_cutting=1)
    with pytest.raises(TypeError, match="occupied"):
        wave_labels(occ.astype(int), (0, 0))
    with pytest.raises(ValueError, match="goal"):
        wave_labels(occ, (0, 5))
    with pytest.raises(ValueError, match="goal"):
        wave_labels(occ, (0, 0, 0))
    with pytest.raises(TypeError, match="goal"):
        wave_labels(occ, (0.0, 1))
    with pytest.raises(TypeError, match="goal"):
        wave_labels(occ, 3)
    occ[1, 1] = True
    with pytest.raises(ValueError, match="goal.*occupied"):
        wave_labels(occ, (1, 1))
    lab = wave_labels(occ, (0, 0))
    with pytest.raises(ValueError, match="start.*obstacle"):
        wave_path(lab, (1, 1))
    with pytest.raises(TypeError, match="labels"):
        wave_path(lab.astype(float), (0, 1))
    with pytest.raises(TypeError, match="wrap"):
        wave_path(lab, (0, 1), wrap="no")
    with pytest.raises(ValueError, match="labelled 2"):
        wave_path(np.where(lab == 2, 3, lab), (0, 1))
    assert wave_path(lab, (0, 0)).tolist() == [[0, 0]]  # the goal itself: no step


def test_wrappers_take_their_flags_by_keyword_only_and_as_bools():
    cs = CSpace.from_occupancy(np.zeros((6, 6), dtype=bool))
    a, b = cs.q_of(0, 0), cs.q_of(3, 3)
    with pytest.raises(TypeError):
        wavefront(cs, b, True)
    with pytest.raises(TypeError):
        wavefront_path(cs, a, b, True)
    for call in (
        lambda: wavefront(cs, b, wrap="no"),
        lambda: wavefront_path(cs, a, b, wrap="no"),
        lambda: wavefront_path(cs, a, b, wrap=np.array([True, False])),
    ):
        with pytest.raises(TypeError, match="wrap"):
            call()
    with pytest.raises(TypeError, match="corner_cutting"):
        wavefront_path(cs, a, b, corner_cutting="False")
    with pytest.raises(TypeError):
        first_collision(ARM, DISC, deg([60, 0], [90, 0]), 0.5)


def test_labels_that_are_not_a_wave_get_a_sentence():
    occ = np.zeros((8, 8), dtype=bool)
    occ[2:6, 4] = True
    cs = CSpace.from_occupancy(occ)
    goal, start = cs.q_of(4, 7), cs.q_of(4, 0)
    lab = wavefront(cs, goal)
    bad = lab.copy()
    bad[4, 0] = 40  # no neighbour is labelled 39
    with pytest.raises(ValueError, match="not a wave-front"):
        wavefront_path(cs, start, goal, labels=bad)
    # labels computed on the torus, walked without wrap: a step the walk may not take
    torus = wavefront(cs, cs.q_of(4, 7), wrap=True)
    with pytest.raises(ValueError, match="not a wave-front.*wrap"):
        wavefront_path(cs, start, goal, labels=torus)


def test_the_cached_neighbour_table_stays_read_only():
    table = _neighbour_table((9, 9), False)
    assert table is _neighbour_table((9, 9), False)  # cached: shared by every call
    with pytest.raises(ValueError):
        table[0, 0] = 5
    with pytest.raises(ValueError):
        table.flags.writeable = True
    with pytest.raises(ValueError):  # nor through the array it is a view of
        np.asarray(table.base).flags.writeable = True


def test_first_collision_refuses_a_step_too_small_to_count():
    # max_step_deg=1e-20 overflowed the step count and called a colliding path safe
    wall = Workspace(obstacles=[Rectangle(49.9, 50.1, 40, 60)])  # the old code said None
    for ws, path in ((wall, deg([60, 0], [80, 0], [100, 0])), (DISC, deg([60, 0], [100, 0]))):
        assert first_collision(ARM, ws, path) is not None
        for tiny in (1e-20, 1e-300, 5e-324):
            with pytest.raises(ValueError, match="max_step_deg"):
                first_collision(ARM, ws, path, max_step_deg=tiny)
    path = deg([60, 0], [100, 0], [120, 0])
    # a zero-length segment needs no sub-steps: it is tested at its point whatever the step
    for tiny in (1e-6, 1e-320, 5e-324):
        assert first_collision(ARM, DISC, deg([100, 0], [100, 0]), max_step_deg=tiny) == 0
        assert first_collision(ARM, DISC, deg([60, 0]), max_step_deg=tiny) is None
    assert first_collision(ARM, DISC, path, max_step_deg=1e300) == 0  # one step, both ends


# ---------------------------------------------------------------- the memory budget


@pytest.fixture
def budget():
    """Set the memory budget for one test; the default comes back afterwards."""
    old = memory_budget()
    yield set_memory_budget
    set_memory_budget(old)


def test_a_wave_too_big_for_the_budget_is_refused_before_allocating(budget):
    # 0.125 deg: the old code needed over 700 MiB for this (a 2 GB Binder kernel dies)
    occ = np.zeros((2880, 2880), dtype=bool)
    cs = CSpace.from_occupancy(occ)
    tracemalloc.start()
    try:
        with pytest.raises(MemoryBudgetError, match=r"2880 x 2880 grid \(8,294,400 cells.*MiB"):
            wavefront(cs, cs.q_of(0, 0))
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    assert peak < 2**20  # refused before anything grid-sized was allocated
    assert isinstance(MemoryBudgetError("x"), ValueError)
    budget(1)
    small = np.zeros((200, 200), dtype=bool)
    with pytest.raises(MemoryBudgetError):
        wave_labels(small, (0, 0))
    with pytest.raises(MemoryBudgetError):
        wave_path(np.full((400, 400), 3), (0, 0))
    budget(None)
    assert wave_labels(small, (0, 0))[199, 199] == 201


@pytest.mark.parametrize(
    ("shape", "cut"),
    [((700, 700), True), ((700, 700), False), ((1100, 1000), True), ((60, 60, 60), False)],
)
def test_the_memory_estimate_bounds_the_real_peak(budget, shape, cut):
    rng = np.random.default_rng(5)
    occ = rng.random(shape) < 0.2
    occ[(0,) * len(shape)] = False
    _cached_table.cache_clear()  # a cold call: the table is built inside the measurement
    tracemalloc.start()
    try:
        wave_labels(occ, (0,) * len(shape), corner_cutting=cut)
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    budget(peak / 2**20)  # a budget of exactly the real peak: the estimate must exceed it
    with pytest.raises(MemoryBudgetError):
        wave_labels(occ, (0,) * len(shape), corner_cutting=cut)
    budget(2 * peak / 2**20)  # and it is not wildly pessimistic
    wave_labels(occ, (0,) * len(shape), corner_cutting=cut)


@settings(max_examples=120, deadline=None)
@given(shapes, st.floats(0.0, 0.5), st.integers(0, 2**32 - 1), st.booleans(), st.booleans())
def test_wave_path_is_the_documented_straightest_walk(shape, density, seed, wrap, cut):
    from oracles import straightest_walk

    from course_lib.wavefront import moore_steps

    occ, goal = random_occupancy(shape, density, seed)
    lab = bfs_labels(occ, goal, wrap=wrap, corner_cutting=cut)
    steps = moore_steps(occ.ndim)
    for start in map(tuple, np.argwhere(lab >= 2)):
        got = wave_path(lab, start, wrap=wrap, corner_cutting=cut)
        want = straightest_walk(lab, start, goal, steps, wrap=wrap, corner_cutting=cut)
        assert [tuple(int(k) for k in c) for c in got] == want


def test_wave_path_is_the_documented_walk_on_the_course_cspace():
    from oracles import straightest_walk

    from course_lib import scenarios
    from course_lib.wavefront import MOORE_STEPS

    cs = scenarios.DEFAULT.cspace()
    goal = tuple(int(k) for k in cs.cell_of(scenarios.DEFAULT.goal_q()))
    rng = np.random.default_rng(0)
    for wrap in (False, True):
        lab = wave_labels(cs.occupied, goal, wrap=wrap)
        reached = np.argwhere(lab > 2)
        for start in map(tuple, reached[rng.choice(len(reached), 25, replace=False)]):
            got = wave_path(lab, start, wrap=wrap)
            want = straightest_walk(lab, start, goal, MOORE_STEPS, wrap=wrap)
            assert [tuple(int(k) for k in c) for c in got] == want


# Issue 24: moore_steps(25) ran until killed; moore_steps(True) was accepted.


def test_moore_steps_bounded_and_counts_are_integers():
    import time

    t0 = time.perf_counter()
    with pytest.raises(ValueError, match="ndim"):
        moore_steps(25)
    assert time.perf_counter() - t0 < 1.0
    with pytest.raises(ValueError, match="ndim"):
        moore_steps(0)
    for bad in (True, False, 2.0, "2", None, np.nan):
        with pytest.raises(TypeError, match="ndim"):
            moore_steps(bad)
    assert moore_steps(np.int64(2)) == moore_steps(2)
    assert len(moore_steps(10)) == 3**10 - 1


def test_a_grid_of_too_many_axes_is_refused_before_listing_its_steps():
    grid = np.zeros((1,) * 11, dtype=bool)
    with pytest.raises(ValueError, match="occupied"):
        wave_labels(grid, (0,) * 11)
    with pytest.raises(ValueError, match="labels"):
        wave_path(np.full((1,) * 11, 2), (0,) * 11)


@pytest.mark.parametrize("goal", [(0.9, 0), (True, False), np.array([0.0, 0.0]), "00"])
def test_a_goal_cell_is_integers(goal):
    with pytest.raises(TypeError, match="goal"):
        wave_labels(np.zeros((3, 3), dtype=bool), goal)


def test_zero_d_integer_arrays_are_cell_indices():
    occ = np.zeros((3, 3), dtype=bool)
    want = wave_labels(occ, (1, 2))
    np.testing.assert_array_equal(wave_labels(occ, (np.array(1), np.array(2))), want)


def test_the_cached_neighbour_table_is_read_only_for_good():
    table = _cached_table((5, 5), False)
    with pytest.raises(ValueError):
        table.flags.writeable = True
    with pytest.raises(ValueError):
        np.ndarray.setflags(table.base, write=True)
