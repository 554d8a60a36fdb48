"""The weighted wave: costs against Dijkstra by hand and csgraph on a graph built here.

The reference graph is built one cell and one offset at a time in plain Python, so an error
in the library's vectorised graph would show; the reference costs come from a ``heapq``
Dijkstra written here and from ``scipy.sparse.csgraph.dijkstra`` on that reference graph.
"""

from __future__ import annotations

import heapq
import itertools
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.sparse import lil_matrix
from scipy.sparse.csgraph import dijkstra

from course_lib import scenarios
from course_lib.wavefront import first_collision, wave_labels, wave_path, wavefront_path
from course_lib.weighted import (
    grid_graph,
    moore_offsets,
    weighted_costs,
    weighted_path,
    weighted_wavefront_path,
)


def ref_moves(occ, cell, wrap, corner_cutting):
    """(neighbour, step length) pairs by the rules, one offset at a time."""
    shape = occ.shape
    for o in itertools.product((-1, 0, 1), repeat=occ.ndim):
        if not any(o):
            continue
        nb = [c + d for c, d in zip(cell, o)]
        if wrap:
            nb = [x % n for x, n in zip(nb, shape)]
        elif any(not 0 <= x < n for x, n in zip(nb, shape)):
            continue
        nb = tuple(nb)
        if occ[nb]:
            continue
        nz = [a for a in range(occ.ndim) if o[a]]
        if not corner_cutting and len(nz) > 1:
            corners = []
            for mask in itertools.product((0, 1), repeat=len(nz)):
                if 0 < sum(mask) < len(nz):
                    c = list(cell)
                    for a, m in zip(nz, mask):
                        c[a] += m * o[a]
                    corners.append(tuple(x % n for x, n in zip(c, shape)))
            if all(occ[c] for c in corners):
                continue
        yield nb, math.sqrt(sum(d * d for d in o))


def ref_costs(occ, goal, wrap, corner_cutting):
    cost = np.full(occ.shape, np.inf)
    cost[goal] = 0.0
    heap = [(0.0, goal)]
    while heap:
        c, cell = heapq.heappop(heap)
        if c > cost[cell]:
            continue
        for nb, w in ref_moves(occ, cell, wrap, corner_cutting):
            if c + w < cost[nb] - 1e-12:
                cost[nb] = c + w
                heapq.heappush(heap, (c + w, nb))
    return cost


def ref_graph(occ, wrap, corner_cutting):
    g = lil_matrix((occ.size, occ.size))
    for cell in itertools.product(*(range(n) for n in occ.shape)):
        if occ[cell]:
            continue
        a = np.ravel_multi_index(cell, occ.shape)
        for nb, w in ref_moves(occ, cell, wrap, corner_cutting):
            g[a, np.ravel_multi_index(nb, occ.shape)] = w
    return g.tocsr()


def random_grid(seed, shape, density):
    rng = np.random.default_rng(seed)
    occ = rng.random(shape) < density
    free = np.argwhere(~occ)
    goal = tuple(int(x) for x in free[rng.integers(len(free))])
    return occ, goal


CASES = [
    (seed, shape, density, wrap, cc)
    for seed, shape, density in [(0, (9, 11), 0.3), (1, (12, 12), 0.45), (2, (5, 6, 7), 0.35)]
    for wrap in (False, True)
    for cc in (True, False)
]


@pytest.mark.parametrize("seed, shape, density, wrap, cc", CASES)
def test_agrees_with_csgraph_dijkstra_on_the_same_graph_cell_for_cell(
    seed, shape, density, wrap, cc
):
    occ, goal = random_grid(seed, shape, density)
    graph = ref_graph(occ, wrap, cc)
    want = dijkstra(graph, indices=np.ravel_multi_index(goal, shape)).reshape(shape)
    want[occ] = np.inf
    got = weighted_costs(occ, goal, wrap=wrap, corner_cutting=cc)
    np.testing.assert_allclose(got, want, rtol=0, atol=1e-9)
    np.testing.assert_allclose(got, ref_costs(occ, goal, wrap, cc), rtol=0, atol=1e-9)
    # and the library's graph is that graph (each undirected edge stored once)
    lib = grid_graph(occ, wrap=wrap, corner_cutting=cc)
    sym = (lib + lib.T).toarray()
    np.testing.assert_allclose(sym, graph.toarray(), atol=1e-12)


@settings(max_examples=40, deadline=None)
@given(
    st.integers(0, 10**6),
    st.integers(3, 9),
    st.integers(3, 9),
    st.floats(0, 0.5),
    st.booleans(),
    st.booleans(),
)
def test_hypothesis_against_heapq(seed, n, m, density, wrap, cc):
    occ, goal = random_grid(seed, (n, m), density)
    got = weighted_costs(occ, goal, wrap=wrap, corner_cutting=cc)
    np.testing.assert_allclose(got, ref_costs(occ, goal, wrap, cc), rtol=0, atol=1e-9)


def test_free_space_cost_is_the_octile_distance():
    occ = np.zeros((15, 20), dtype=bool)
    cost = weighted_costs(occ, (3, 4))
    i, j = np.indices(occ.shape)
    a, b = np.abs(i - 3), np.abs(j - 4)
    np.testing.assert_allclose(cost, np.maximum(a, b) + (math.sqrt(2) - 1) * np.minimum(a, b))
    # its contours are rounder than the plain wave's squares: along the diagonal it is
    # sqrt(2) per step, where the plain wave's step count is 1 per step
    steps = wave_labels(occ, (3, 4)) - 2
    assert cost[13, 14] == pytest.approx(10 * math.sqrt(2))
    assert steps[13, 14] == 10


def test_3d_offsets_and_cost():
    assert len(moore_offsets(3)) == 26 and len(moore_offsets(2)) == 8
    cost = weighted_costs(np.zeros((4, 4, 4), dtype=bool), (0, 0, 0))
    assert cost[3, 3, 3] == pytest.approx(3 * math.sqrt(3))
    assert cost[3, 1, 0] == pytest.approx(2 + math.sqrt(2))


@pytest.mark.parametrize("seed, shape, density, wrap, cc", CASES)
def test_path_is_a_chain_of_allowed_moves_of_the_optimal_length(seed, shape, density, wrap, cc):
    occ, goal = random_grid(seed, shape, density)
    cost = weighted_costs(occ, goal, wrap=wrap, corner_cutting=cc)
    rng = np.random.default_rng(seed + 100)
    reachable = np.argwhere(np.isfinite(cost))
    for start in reachable[rng.choice(len(reachable), size=min(10, len(reachable)))]:
        start = tuple(int(x) for x in start)
        path = weighted_path(occ, start, goal, wrap=wrap, corner_cutting=cc)
        assert tuple(path[0]) == start and tuple(path[-1]) == goal
        total = 0.0
        for a, b in zip(path, path[1:]):
            moves = dict(ref_moves(occ, tuple(a), wrap, cc))
            assert tuple(b) in moves
            total += moves[tuple(b)]
        assert total == pytest.approx(cost[start], abs=1e-9)
    unreached = np.argwhere(~occ & ~np.isfinite(cost))
    for start in unreached[:3]:
        assert weighted_path(occ, tuple(start), goal, wrap=wrap, corner_cutting=cc) is None


def grid_len(path, step):
    d = np.rint(np.diff(path, axis=0) / step)
    return float(np.hypot(d[:, 0], d[:, 1]).sum())


def test_never_longer_than_the_plain_wave_on_the_course_set_ups():
    for name in ("PATH_1", "PATH_2", "PATH_3", "LOCAL_MINIMUM"):
        s = scenarios.ALL[name]
        cs = s.cspace()
        weighted = weighted_wavefront_path(cs, s.start_q(), s.goal_q())
        plain = wavefront_path(cs, s.start_q(), s.goal_q())
        assert weighted.reached and plain.reached
        assert grid_len(weighted.path, cs.step) <= grid_len(plain.path, cs.step) + 1e-9
        assert not cs.occupied[cs.cell_of(weighted.path)].any()
        np.testing.assert_allclose(weighted.path[0], cs.q_of(*cs.cell_of(s.start_q())))


def test_plain_wave_path_agrees_with_unweighted_step_counts():
    occ, goal = random_grid(7, (10, 10), 0.3)
    lab = wave_labels(occ, goal)
    hops = dijkstra(
        grid_graph(occ),
        directed=False,
        unweighted=True,
        indices=np.ravel_multi_index(goal, occ.shape),
    ).reshape(occ.shape)
    reached = lab >= 2
    np.testing.assert_array_equal(lab[reached] - 2, hops[reached])
    free = np.argwhere(reached)[0]
    assert wave_path(lab, tuple(free)) is not None


def test_bad_input():
    with pytest.raises(TypeError, match="occupied"):
        weighted_costs(np.zeros((4, 4), dtype=int), (0, 0))
    occ = np.zeros((4, 4), dtype=bool)
    occ[1, 1] = True
    with pytest.raises(ValueError, match="goal"):
        weighted_costs(occ, (1, 1))
    with pytest.raises(ValueError, match="goal"):
        weighted_costs(occ, (4, 0))
    with pytest.raises(ValueError, match="start"):
        weighted_path(occ, (1, 1), (0, 0))
    with pytest.raises(ValueError, match="at least 3"):
        weighted_costs(np.zeros((2, 5), dtype=bool), (0, 0))
    with pytest.raises(TypeError, match="cspace"):
        weighted_wavefront_path(occ, (0, 0), (1, 1))


def test_memory_guard_refuses_before_allocating():
    big = np.broadcast_to(np.zeros(1, dtype=bool), (4096, 4096))  # no memory of its own
    with pytest.raises(ValueError, match="cells"):
        weighted_costs(big, (0, 0))


def test_shortened_weighted_path_is_free_by_the_dense_check():
    from functools import partial

    from course_lib.paths import shortcut

    s = scenarios.PATH_1
    path = weighted_wavefront_path(s.cspace(), s.start_q(), s.goal_q()).path
    short = shortcut(path, partial(first_collision, s.arm, s.workspace))
    assert first_collision(s.arm, s.workspace, short) is None


# Issue 24: the weighted wave validated neither its flags nor its cells.


@pytest.mark.parametrize("flag", ["no", 0, 1, None, np.nan])
@pytest.mark.parametrize("name", ["wrap", "corner_cutting"])
def test_flags_are_true_or_false(name, flag):
    occ = np.zeros((3, 3), dtype=bool)
    with pytest.raises(TypeError, match=f"{name} must be True or False"):  # "no" wrapped
        weighted_costs(occ, (0, 0), **{name: flag})
    with pytest.raises(TypeError, match=name):
        weighted_path(occ, (0, 0), (2, 2), **{name: flag})
    with pytest.raises(TypeError, match=name):
        grid_graph(occ, **{name: flag})
    cs = scenarios.PATH_1.cspace()
    with pytest.raises(TypeError, match=name):
        weighted_wavefront_path(
            cs, scenarios.PATH_1.start_q(), scenarios.PATH_1.goal_q(), **{name: flag}
        )


@pytest.mark.parametrize("goal", [(0.9, 0), (True, False), (np.float64(1.0), 0), ("0", "0")])
def test_a_cell_is_integers_never_truncated_nor_bools(goal):
    occ = np.zeros((3, 3), dtype=bool)
    with pytest.raises(TypeError, match="goal"):  # (0.9, 0) was (0, 0); (True, False) (1, 0)
        weighted_costs(occ, goal)
    with pytest.raises(TypeError, match="start"):
        weighted_path(occ, goal, (2, 2))


def test_cells_of_numpy_integers_are_cells():
    occ = np.zeros((3, 4), dtype=bool)
    want = weighted_costs(occ, (1, 2))
    np.testing.assert_array_equal(weighted_costs(occ, (np.int64(1), np.intp(2))), want)
    np.testing.assert_array_equal(weighted_costs(occ, np.array([1, 2])), want)


@pytest.mark.parametrize("q", [[np.nan, 0.0], [0.0, 0.0, 0.0], None, "start", [True, 0.0]])
def test_configurations_are_checked_by_the_shared_vocabulary(q):
    cs = scenarios.PATH_1.cspace()
    with pytest.raises((TypeError, ValueError), match="start must"):
        weighted_wavefront_path(cs, q, scenarios.PATH_1.goal_q())


def test_moore_offsets_bounded_and_read_only_for_good():
    with pytest.raises(TypeError, match="ndim"):
        moore_offsets(True)
    with pytest.raises(TypeError, match="ndim"):
        moore_offsets(2.0)
    with pytest.raises(ValueError, match="ndim"):  # 25 would list 8.5e11 offsets
        moore_offsets(25)
    with pytest.raises(ValueError, match="ndim"):
        moore_offsets(0)
    shared = moore_offsets(2)
    with pytest.raises(ValueError):  # was: shared.flags.writeable = True, for every caller
        shared.flags.writeable = True
    with pytest.raises(ValueError):
        np.ndarray.setflags(shared.base, write=True)
    assert moore_offsets(2).tolist()[0] == [-1, -1]


def test_an_occupancy_of_too_many_axes_is_refused():
    with pytest.raises(ValueError, match="occupied"):
        weighted_costs(np.zeros((3,) * 11, dtype=bool), (0,) * 11)  # 177,147 cells, 11 axes
    with pytest.raises(TypeError, match="occupied"):
        weighted_costs(None, (0, 0))
