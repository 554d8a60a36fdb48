"""The probabilistic roadmap: reproducible, its edges and paths densely free, neighbours right.

The neighbour sets are compared with a brute-force search on the torus written here; paths
are re-checked with the library's dense ``first_collision`` (two links) and the any-arm
dense check (three links), in every seed.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from course_lib import scenarios
from course_lib.arm3 import ARM3, GOAL3, START3
from course_lib.paths import collision_test, dense_first_collision, segments_clear
from course_lib.roadmap import build_roadmap
from course_lib.wavefront import first_collision

TWO_PI = 2 * math.pi
SETUPS = ("PATH_1", "PATH_2", "PATH_3", "LOCAL_MINIMUM")


def torus(a, b):
    d = (np.asarray(b) - np.asarray(a) + math.pi) % TWO_PI - math.pi
    return np.sqrt((d * d).sum(axis=-1))


def test_same_seed_same_roadmap_other_seed_other():
    test = collision_test(scenarios.PATH_1.arm, scenarios.WORKSPACE)
    a = build_roadmap(test, 2, samples=120, seed=4)
    b = build_roadmap(test, 2, samples=120, seed=4)
    c = build_roadmap(test, 2, samples=120, seed=5)
    np.testing.assert_array_equal(a.nodes, b.nodes)
    np.testing.assert_array_equal(a.edges, b.edges)
    assert not np.array_equal(a.nodes, c.nodes)
    s = scenarios.PATH_1
    np.testing.assert_array_equal(
        a.query(s.start_q(), s.goal_q()).path, b.query(s.start_q(), s.goal_q()).path
    )


def test_nodes_free_edges_densely_free_and_within_radius():
    s = scenarios.PATH_2
    test = collision_test(s.arm, s.workspace)
    rm = build_roadmap(test, 2, samples=150, seed=0, radius_deg=50)
    assert rm.nodes.shape == (150, 2) and not test(rm.nodes).any()
    assert np.all((rm.nodes >= 0) & (rm.nodes < TWO_PI))
    for a, b in rm.edges:
        assert first_collision(s.arm, s.workspace, rm.nodes[[a, b]]) is None
    assert np.all(torus(rm.nodes[rm.edges[:, 0]], rm.nodes[rm.edges[:, 1]]) <= math.radians(50))
    assert not rm.nodes.flags.writeable and not rm.edges.flags.writeable


def test_candidate_edges_are_the_k_nearest_on_the_torus():
    free = lambda q: np.zeros(np.shape(q)[:-1], dtype=bool)  # noqa: E731 - an empty room
    k = 4
    rm = build_roadmap(free, 2, samples=60, k=k, radius_deg=400, seed=2)
    nodes = rm.nodes
    dist = torus(nodes[:, None, :], nodes[None, :, :])
    want = set()
    for i in range(len(nodes)):
        order = [j for j in np.argsort(dist[i], kind="stable") if j != i][:k]
        want |= {(min(i, j), max(i, j)) for j in order}
    got = {tuple(e) for e in rm.edges.tolist()}
    assert got == want  # every candidate is kept in an empty room
    # a pair across the 0/360 seam counts as close
    assert any(abs(nodes[a] - nodes[b]).max() > math.pi for a, b in rm.edges)


@pytest.mark.parametrize("name", SETUPS)
def test_two_link_paths_pass_the_dense_check_in_every_seed(name):
    s = scenarios.ALL[name]
    test = collision_test(s.arm, s.workspace)
    reached = 0
    for seed in range(20):
        r = build_roadmap(test, 2, samples=200, seed=seed).query(s.start_q(), s.goal_q())
        if r.reached:
            reached += 1
            assert first_collision(s.arm, s.workspace, r.path) is None
            np.testing.assert_allclose(r.path[0], np.mod(s.start_q(), TWO_PI))
            np.testing.assert_allclose(r.path[-1], np.mod(s.goal_q(), TWO_PI))
        else:
            assert r.path.shape == (1, 2)
    assert reached >= 15


def test_three_link_paths_pass_the_dense_check_in_every_seed():
    test = collision_test(ARM3, scenarios.WORKSPACE)
    reached = 0
    for seed in range(20):
        r = build_roadmap(test, 3, samples=300, seed=seed).query(START3, GOAL3)
        if r.reached:
            reached += 1
            assert dense_first_collision(test, r.path) is None
            assert dense_first_collision(test, r.path, max_step_deg=0.1) is None
    assert reached >= 15


def test_disconnected_free_space_is_unreachable_and_terminates():
    def two_islands(q):  # free only near (1, 1) and near (4, 4)
        q = np.asarray(q)
        near = lambda c: np.all(np.abs(q - c) < 0.3, axis=-1)  # noqa: E731
        return ~(near(1.0) | near(4.0))

    rm = build_roadmap(two_islands, 2, samples=40, seed=0)
    r = rm.query([1.0, 1.0], [4.0, 4.0])
    assert r.status == "unreachable" and r.path.shape == (1, 2)
    # a full C-space: sampling gives up after a bounded number of draws
    full = build_roadmap(lambda q: np.ones(np.shape(q)[:-1], dtype=bool), 2, samples=5)
    assert len(full.nodes) == 0 and full.draws <= 200 * 5 + 64


def test_direct_edge_when_start_and_goal_see_each_other():
    free = lambda q: np.zeros(np.shape(q)[:-1], dtype=bool)  # noqa: E731
    rm = build_roadmap(free, 2, samples=30, seed=0)
    r = rm.query([1.0, 1.0], [1.2, 1.1])
    assert r.reached and r.iterations == 1


def test_bad_arguments():
    test = collision_test(scenarios.PATH_1.arm, scenarios.WORKSPACE)
    with pytest.raises(TypeError, match="samples"):
        build_roadmap(test, 2, samples=10.0)
    with pytest.raises(ValueError, match="k"):
        build_roadmap(test, 2, k=0)
    with pytest.raises(TypeError, match="test"):
        build_roadmap("test", 2)
    with pytest.raises(ValueError, match="radius_deg"):
        build_roadmap(test, 2, radius_deg=-1)
    rm = build_roadmap(test, 2, samples=20)
    with pytest.raises(ValueError, match="start"):
        rm.query([-math.pi / 2, 0.0], scenarios.PATH_1.goal_q())  # through the floor
    with pytest.raises(ValueError, match="goal"):
        rm.query(scenarios.PATH_1.start_q(), [0.0, 0.0, 0.0])


def test_segments_clear_is_what_the_roadmap_uses():
    s = scenarios.PATH_1
    test = collision_test(s.arm, s.workspace)
    rm = build_roadmap(test, 2, samples=80, seed=3)
    assert segments_clear(test, rm.nodes[rm.edges[:, 0]], rm.nodes[rm.edges[:, 1]]).all()


# ------------------------------------------------------------------ reuse of nodes and edges
def _old_build(test, ndim, *, samples, k, radius_deg, seed, max_step_deg=0.25):
    """The build as it was before ``reuse``: sample, every candidate tested, nothing kept.
    Written out here so that the library's result is compared with it, not with itself."""
    rng = np.random.default_rng(seed)
    found, have, draws = [], 0, 0
    batch = max(64, 2 * samples)
    while have < samples and draws < 200 * samples:
        q = np.mod(rng.random((batch, ndim)) * TWO_PI, TWO_PI)
        draws += batch
        free = q[~np.asarray(test(q), dtype=bool)]
        found.append(free[: samples - have])
        have += len(found[-1])
    nodes = np.concatenate(found)
    dist = torus(nodes[:, None, :], nodes[None, :, :])
    pairs = set()
    for i in range(len(nodes)):
        order = [j for j in np.argsort(dist[i], kind="stable") if j != i][:k]
        pairs |= {(min(i, j), max(i, j)) for j in order if dist[i, j] <= math.radians(radius_deg)}
    pairs = np.array(sorted(pairs))
    clear = segments_clear(test, nodes[pairs[:, 0]], nodes[pairs[:, 1]], max_step_deg=max_step_deg)
    return nodes, pairs[clear], draws, len(pairs)


class _Counting:
    """A collision test that counts the configurations it was asked about."""

    def __init__(self, test):
        self.test, self.calls = test, 0

    def __call__(self, q):
        self.calls += int(np.prod(np.shape(q)[:-1]))
        return self.test(q)


def test_reuse_gives_the_old_builds_roadmap_and_tests_only_new_edges():
    s = scenarios.PATH_1
    test = _Counting(collision_test(s.arm, s.workspace))
    steps = [  # as the explorer's sliders go: k, radius, samples, and back
        dict(samples=120, k=10, radius_deg=60),
        dict(samples=120, k=5, radius_deg=60),
        dict(samples=120, k=5, radius_deg=30),
        dict(samples=120, k=10, radius_deg=60),
        dict(samples=120, k=11, radius_deg=60),
        dict(samples=130, k=11, radius_deg=60),
        dict(samples=110, k=11, radius_deg=60),
        dict(samples=110, k=11, radius_deg=65),
    ]
    rm = None
    for i, kw in enumerate(steps):
        test.calls = 0
        rm = build_roadmap(test, 2, seed=2, reuse=rm, **kw)
        calls = test.calls
        nodes, edges, draws, tested = _old_build(test.test, 2, seed=2, **kw)
        np.testing.assert_array_equal(rm.nodes, nodes)
        np.testing.assert_array_equal(rm.edges, edges)
        assert (rm.draws, rm.edges_tested) == (draws, tested)
        test.calls = 0
        build_roadmap(test, 2, seed=2, **kw)
        fresh = test.calls
        if i in (1, 2, 3):  # fewer neighbours, a shorter radius, then back: nothing tested
            assert calls == 0, kw
        elif i:  # one more neighbour, more or fewer samples, a longer radius: a few edges
            assert rm.draws <= calls < fresh / 3, (kw, calls, fresh)


def test_reuse_refuses_a_roadmap_of_another_test_or_step():
    s = scenarios.PATH_1
    test = collision_test(s.arm, s.workspace)
    rm = build_roadmap(test, 2, samples=30)
    with pytest.raises(ValueError, match="reuse.*test"):
        build_roadmap(collision_test(s.arm, s.workspace), 2, samples=30, reuse=rm)
    with pytest.raises(ValueError, match="reuse.*max_step_deg"):
        build_roadmap(test, 2, samples=30, max_step_deg=0.5, reuse=rm)
    with pytest.raises(TypeError, match="reuse"):
        build_roadmap(test, 2, samples=30, reuse="rm")
    other_seed = build_roadmap(test, 2, samples=30, seed=1, reuse=rm)  # nothing shared
    np.testing.assert_array_equal(
        other_seed.edges, build_roadmap(test, 2, samples=30, seed=1).edges
    )


# ------------------------------------------------------------------ issue 24: bad input, memory
def test_nodes_and_edges_stay_read_only_for_good():
    free = lambda q: np.zeros(np.shape(q)[:-1], dtype=bool)  # noqa: E731
    rm = build_roadmap(free, 2, samples=20)
    for arr in (rm.nodes, rm.edges):
        with pytest.raises(ValueError):
            arr.flags.writeable = True
        with pytest.raises(ValueError):
            arr[0] = 0


def test_a_roadmap_too_large_for_the_memory_budget_is_refused_before_sampling():
    from course_lib._validate import MemoryBudgetError

    def never(q):
        raise AssertionError("sampled before refusing")

    with pytest.raises(MemoryBudgetError, match="candidate edges"):
        build_roadmap(never, 3, samples=100_000, k=50)


def test_the_memory_estimate_covers_what_a_build_allocates():
    import tracemalloc

    from course_lib import roadmap as R
    from course_lib._validate import MemoryBudgetError, set_memory_budget

    free = lambda q: np.zeros(np.shape(q)[:-1], dtype=bool)  # noqa: E731 - every edge kept
    arm3_test = collision_test(ARM3, scenarios.WORKSPACE)
    for test, n, k, d in [
        (free, 4000, 20, 2),
        (free, 3000, 30, 3),
        (free, 1000, 40, 6),
        (arm3_test, 300, 10, 3),
    ]:
        tracemalloc.start()
        try:
            step = 90 if test is free else 0.25  # the real test: a real dense check
            build_roadmap(
                test, d, samples=n, k=k, radius_deg=400 if test is free else 60, max_step_deg=step
            )
            peak = tracemalloc.get_traced_memory()[1]
        finally:
            tracemalloc.stop()
        estimate = R._BLOCK_BYTES + n * (k + 1) * (R._PAIR_BYTES + R._PAIR_BYTES_PER_JOINT * d)
        assert peak <= estimate, (n, k, d, peak, estimate)
    old = set_memory_budget(20)  # 20 MiB: 4000 nodes x 21 neighbours need 30
    try:
        with pytest.raises(MemoryBudgetError):
            build_roadmap(free, 2, samples=4000, k=20)
    finally:
        set_memory_budget(old)


def test_wrong_types_name_the_argument():
    s = scenarios.PATH_1
    test = collision_test(s.arm, s.workspace)
    rm = build_roadmap(test, 2, samples=20)
    for bad in (None, "abc", [None, None]):
        with pytest.raises(TypeError, match="start"):
            rm.query(bad, s.goal_q())
        with pytest.raises(TypeError, match="goal"):
            rm.query(s.start_q(), bad)
    with pytest.raises(ValueError, match="start"):
        rm.query([math.nan, 0.0], s.goal_q())
    with pytest.raises(TypeError, match="radius_deg"):
        build_roadmap(test, 2, radius_deg="60")
    with pytest.raises(TypeError, match="seed"):
        build_roadmap(test, 2, seed=1.5)
    with pytest.raises(TypeError, match="test"):
        build_roadmap(lambda q: "no", 2, samples=10)  # not one bool per configuration
    with pytest.raises(TypeError, match="test"):
        build_roadmap(lambda q: np.zeros(3, dtype=bool), 2, samples=10)


def test_a_roadmap_made_by_hand_checks_its_fields_naming_them():
    from course_lib.roadmap import Roadmap

    free = lambda q: np.zeros(np.shape(q)[:-1], dtype=bool)  # noqa: E731
    nodes = [[0.0, 0.0], [1.0, 1.0]]
    good = Roadmap(nodes, [[0, 1]], free, 2, 1.0, 0.25, 2, 1)
    assert good.edges.tolist() == [[0, 1]] and good.samples is None
    for args, error, name in [
        (("x", [[0, 1]], free, 2, 1.0, 0.25, 2, 1), TypeError, "nodes"),
        (([[math.nan, 0.0]], [], free, 2, 1.0, 0.25, 2, 1), ValueError, "nodes"),
        ((nodes, [[0, 2]], free, 2, 1.0, 0.25, 2, 1), ValueError, "edges"),
        ((nodes, [[0.0, 1.0]], free, 2, 1.0, 0.25, 2, 1), TypeError, "edges"),
        ((nodes, [[0, 1]], None, 2, 1.0, 0.25, 2, 1), TypeError, "test"),
        ((nodes, [[0, 1]], free, 1.5, 1.0, 0.25, 2, 1), TypeError, "k"),
        ((nodes, [[0, 1]], free, 2, "1", 0.25, 2, 1), TypeError, "radius"),
        ((nodes, [[0, 1]], free, 2, 1.0, 0.0, 2, 1), ValueError, "max_step_deg"),
        ((nodes, [[0, 1]], free, 2, 1.0, 0.25, None, 1), TypeError, "draws"),
        # issue 24: no node index is valid for no nodes (the message said only "edges")
        ((np.zeros((0, 2)), [[0, 1]], free, 2, 1.0, 0.25, 2, 1), ValueError, "nodes"),
    ]:
        with pytest.raises(error, match=name):
            Roadmap(*args)


def test_a_roadmap_by_hand_refuses_nodes_wider_than_its_test_takes():
    from course_lib.roadmap import Roadmap

    s = scenarios.PATH_1
    test = collision_test(s.arm, s.workspace)  # two joints
    nodes = np.zeros((2, 3))
    with pytest.raises(ValueError, match=r"^test refused the configurations of nodes \(3 joints\)"):
        Roadmap(nodes, [[0, 1]], test, 2, 1.0, 0.25, 2, 1)  # was accepted
    assert Roadmap(nodes[:, :2], [[0, 1]], test, 2, 1.0, 0.25, 2, 1).ndim == 2
