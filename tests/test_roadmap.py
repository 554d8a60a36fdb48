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
