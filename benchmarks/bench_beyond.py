"""Notebook 08's planners: the weighted wave, the 3-link C-space, the roadmap.

Baselines, measured in the same run (alternating rounds, best median of each):

- weighted wave (``weighted_costs``: graph build plus ``scipy.sparse.csgraph.dijkstra``)
  against the plain wave (``wave_labels``) on the same grid, at 2 and 1 deg; and against a
  ``heapq`` Dijkstra over Python lists, the version a student writes, at 2 deg.
- the 3-link C-space (``build_cspace3``, links 1-2 tested once per pose and link 3 only
  where they are free) at 10, 5 and 4 deg, against one ``collides3`` call over every cell;
  peak memory of both (tracemalloc).
- the roadmap: build (200 samples, 2 links; 300, 3 links) with its vectorised dense edge
  check, against the same build checking each candidate edge in its own call; and a query.
"""

from __future__ import annotations

import heapq
import math
from functools import partial

import numpy as np
from _timing import Row, median_time, peak_memory
from scipy.spatial import cKDTree

from course_lib import scenarios
from course_lib.arm3 import ARM3, GOAL3, START3, build_cspace3, collides3
from course_lib.paths import collision_test, segments_clear
from course_lib.roadmap import build_roadmap
from course_lib.wavefront import wave_labels
from course_lib.weighted import weighted_costs

S = scenarios.PATH_1


def _best(*fns, rounds: int = 3, repeat: int = 5) -> list[float]:
    best = [math.inf] * len(fns)
    for _ in range(rounds):
        for k, fn in enumerate(fns):
            best[k] = min(best[k], median_time(fn, repeat=repeat))
    return best


def _heapq_dijkstra(occ: list[list[bool]], goal: tuple[int, int]) -> list[list[float]]:
    n, m = len(occ), len(occ[0])
    cost = [[math.inf] * m for _ in range(n)]
    cost[goal[0]][goal[1]] = 0.0
    heap = [(0.0, goal)]
    steps = [(a, b, math.hypot(a, b)) for a in (-1, 0, 1) for b in (-1, 0, 1) if a or b]
    while heap:
        c, (i, j) = heapq.heappop(heap)
        if c > cost[i][j]:
            continue
        for a, b, w in steps:
            p, q = i + a, j + b
            if 0 <= p < n and 0 <= q < m and not occ[p][q] and c + w < cost[p][q]:
                cost[p][q] = c + w
                heapq.heappush(heap, (c + w, (p, q)))
    return cost


def _all_cells(cs) -> np.ndarray:
    n = cs.n
    i, j, k = np.meshgrid(np.arange(n), np.arange(n), np.arange(n), indexing="ij")
    return collides3(ARM3, cs.workspace, np.stack([cs.angles[i], cs.angles[j], cs.angles[k]], -1))


def _edge_loop_build(test, ndim: int, samples: int, seed: int):
    """The roadmap's candidate edges checked one call per edge (the per-edge baseline)."""
    nodes = build_roadmap(test, ndim, samples=samples, seed=seed, radius_deg=1e-9).nodes
    dist, idx = cKDTree(nodes, boxsize=2 * np.pi).query(
        nodes, k=11, distance_upper_bound=math.radians(60)
    )
    pairs = {
        (min(a, b), max(a, b))
        for a in range(len(nodes))
        for b, d in zip(idx[a], dist[a])
        if np.isfinite(d) and b != a
    }
    return [e for e in sorted(pairs) if segments_clear(test, nodes[[e[0]]], nodes[[e[1]]])[0]]


def _waves(res: float) -> list[Row]:
    cs = S.with_(resolution_deg=res).cspace()
    goal = tuple(int(k) for k in cs.cell_of(S.goal_q()))
    t_w, t_p = _best(
        partial(weighted_costs, cs.occupied, goal), partial(wave_labels, cs.occupied, goal)
    )
    rows = [
        Row(
            f"weighted wave {res:g} deg",
            t_w,
            "plain wave",
            t_p,
            f"{cs.n}x{cs.n}; weighted/plain = {t_w / t_p:.1f}",
        )
    ]
    if res == 2.0:
        occ = cs.occupied.tolist()
        ref = np.array(_heapq_dijkstra(occ, goal))
        assert np.allclose(ref, weighted_costs(cs.occupied, goal), equal_nan=True)
        t_h = median_time(partial(_heapq_dijkstra, occ, goal), repeat=3)
        rows.append(Row(f"weighted wave {res:g} deg", t_w, "heapq Dijkstra (Python)", t_h))
    return rows


def _cspace3(res: float) -> Row:
    cs = build_cspace3(ARM3, S.workspace, res)
    assert np.array_equal(cs.occupied, _all_cells(cs))
    build = partial(build_cspace3, ARM3, S.workspace, res)
    t_b, t_all = _best(build, partial(_all_cells, cs), repeat=3)
    _, peak = peak_memory(build)
    _, peak_all = peak_memory(partial(_all_cells, cs))
    note = f"{cs.n}^3 = {cs.n**3:,} cells; peak {peak / 2**20:.1f} MiB vs {peak_all / 2**20:.1f}"
    return Row(f"3-link C-space {res:g} deg", t_b, "collides3 on every cell", t_all, note)


def _roadmap(name: str, test, ndim: int, samples: int, start, goal) -> list[Row]:
    rm = build_roadmap(test, ndim, samples=samples, seed=0)
    assert [tuple(e) for e in rm.edges.tolist()] == _edge_loop_build(test, ndim, samples, 0)
    t_build, t_loop = _best(
        partial(build_roadmap, test, ndim, samples=samples, seed=0),
        partial(_edge_loop_build, test, ndim, samples, 0),
        rounds=2,
        repeat=3,
    )
    note = f"{len(rm.nodes)} nodes, {len(rm.edges)} of {rm.edges_tested} edges free"
    t_q = median_time(partial(rm.query, start, goal), repeat=5)
    return [
        Row(f"roadmap build, {name}", t_build, "one call per edge", t_loop, note),
        Row(f"roadmap query, {name}", t_q, note=rm.query(start, goal).status),
    ]


def run() -> tuple[str, list[Row]]:
    rows: list[Row] = []
    for res in (2.0, 1.0):
        rows += _waves(res)
    for res in (10.0, 5.0, 4.0):
        rows.append(_cspace3(res))
    rows += _roadmap("2-link", collision_test(S.arm, S.workspace), 2, 200, S.start_q(), S.goal_q())
    rows += _roadmap("3-link", collision_test(ARM3, S.workspace), 3, 300, START3, GOAL3)
    return "notebook 08: weighted wave, 3-link C-space, roadmap (PATH_1's arm and room)", rows


if __name__ == "__main__":
    from _timing import print_table

    print_table(*run())
