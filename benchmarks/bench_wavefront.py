"""Wave-front labelling, path extraction and dense path checking.

Baselines, measured in the same run:

- ``scipy.sparse.csgraph.breadth_first_order`` (compiled BFS) on the same graph: the free
  cells with their Moore edges. The sparse matrix is built *outside* the timed region, so
  scipy is timed on the search alone while ``wavefront`` is timed end to end (input checks,
  labels, output array). scipy returns the visiting order only, not the wave values.
- A plain Python ``collections.deque`` BFS over nested lists, the version a student writes.
- For ``first_collision``: one ``collides`` call per segment in a Python loop.

``wavefront`` caches its neighbour table per grid shape, so the medians are warm calls; the
"cold" row clears that cache inside the timed region.

The comparison with scipy is also timed in CPU time of this thread (``time.thread_time``),
ours and scipy back to back in each of 15 rounds, and the median of the per-round ratios
reported: on a machine shared with other processes the wall time mostly measures the load,
while the CPU time of two single-threaded searches measured together compares the work.
"""

from __future__ import annotations

import statistics
import time
from collections import deque

import numpy as np
from _timing import Row, median_time
from scipy.sparse import csr_matrix
from scipy.sparse.csgraph import breadth_first_order

from course_lib import Arm, Circle, Workspace, build_cspace
from course_lib.cspace import collides
from course_lib.wavefront import (
    _cached_table,
    _neighbour_table,
    first_collision,
    wave_labels,
    wavefront,
    wavefront_path,
)

ARM = Arm(35, 35, base=(50, 10))
WORKSPACE = Workspace(obstacles=[Circle((40, 55), 8)])
START = np.array(ARM.inverse(20, 70, elbow="up"))
GOAL = np.array(ARM.inverse(60, 40, elbow="up"))


def _sparse_graph(cs) -> csr_matrix:
    n = cs.n
    table = _neighbour_table((n, n), False)
    occ = np.append(cs.occupied.ravel(), True)
    src = np.repeat(np.arange(n * n), 8)
    dst = table.ravel()
    keep = ~occ[src] & ~occ[dst]
    data = np.ones(int(keep.sum()), dtype=np.int8)
    return csr_matrix((data, (src[keep], dst[keep])), shape=(n * n, n * n))


def _deque_bfs(occ: list[list[bool]], goal: tuple[int, int]) -> list[list[int]]:
    n = len(occ)
    lab = [[1 if c else 0 for c in row] for row in occ]
    lab[goal[0]][goal[1]] = 2
    queue = deque([goal])
    steps = [(a, b) for a in (-1, 0, 1) for b in (-1, 0, 1) if a or b]
    while queue:
        i, j = queue.popleft()
        v = lab[i][j] + 1
        for a, b in steps:
            p, q = i + a, j + b
            if 0 <= p < n and 0 <= q < n and lab[p][q] == 0:
                lab[p][q] = v
                queue.append((p, q))
    return lab


def _deque_bfs_nd(occ: np.ndarray, goal: tuple[int, ...]) -> np.ndarray:
    """A plain deque BFS over any shape (Moore steps, no wrap): the slow baseline in 3-D."""
    steps = [d for d in np.ndindex(*(3,) * occ.ndim) if any(k != 1 for k in d)]
    steps = [tuple(k - 1 for k in d) for d in steps]
    lab = np.where(occ, 1, 0)
    lab[goal] = 2
    queue = deque([goal])
    shape = occ.shape
    while queue:
        cell = queue.popleft()
        v = lab[cell] + 1
        for d in steps:
            nxt = tuple(c + k for c, k in zip(cell, d))
            if all(0 <= c < s for c, s in zip(nxt, shape)) and lab[nxt] == 0:
                lab[nxt] = v
                queue.append(nxt)
    return lab


def _check_path_loop(path: np.ndarray, max_step_deg: float) -> int | None:
    for k, (a, b) in enumerate(zip(path[:-1], path[1:])):
        d = b - a
        d = np.where(np.abs(d) > np.pi, (d + np.pi) % (2 * np.pi) - np.pi, d)
        m = max(1, int(np.ceil(np.degrees(np.max(np.abs(d))) / max_step_deg)))
        q = a + np.linspace(0.0, 1.0, m + 1)[:, None] * d
        if collides(ARM, WORKSPACE, q[:, 0], q[:, 1]).any():
            return k
    return None


def _best_medians(*fns, rounds: int = 5, repeat: int = 11) -> list[float]:
    """Median times of ``fns``, measured in alternating rounds; the best round for each.

    Alternating keeps a comparison fair when other processes share the cores: both sides
    see the same load, and the best of several rounds discards the rounds that lost the CPU.
    """
    best = [float("inf")] * len(fns)
    for _ in range(rounds):
        for k, fn in enumerate(fns):
            best[k] = min(best[k], median_time(fn, repeat=repeat))
    return best


def _paired_cpu(ours, theirs, *, rounds: int = 15, number: int = 10) -> tuple[float, float, float]:
    """CPU times (this thread) of ``ours`` and ``theirs``, measured back to back per round.

    Returns the median of each and the median of the per-round ratios ours/theirs: the
    two sides of a ratio see the same moment of a shared machine's load.
    """
    a, b, ratios = [], [], []
    ours(), theirs()
    for _ in range(rounds):
        pair = []
        for fn in (ours, theirs):
            t0 = time.thread_time()
            for _ in range(number):
                fn()
            pair.append((time.thread_time() - t0) / number)
        a.append(pair[0])
        b.append(pair[1])
        ratios.append(pair[0] / pair[1])
    return statistics.median(a), statistics.median(b), statistics.median(ratios)


def run() -> tuple[str, list[Row]]:
    rows: list[Row] = []
    for res in (2.0, 1.0, 0.5):
        cs = build_cspace(ARM, WORKSPACE, resolution_deg=res)
        n = cs.n
        gi, gj = (int(k) for k in cs.cell_of(GOAL))
        graph = _sparse_graph(cs)  # outside the timed region
        labels = wavefront(cs, GOAL)
        order = breadth_first_order(graph, gi * n + gj, directed=True, return_predecessors=False)
        assert order.size == int(np.sum(labels >= 2))  # the same graph, the same reached set
        t, t_scipy = _best_medians(
            lambda cs=cs: wavefront(cs, GOAL),
            lambda g=graph, s=gi * n + gj: breadth_first_order(
                g, s, directed=True, return_predecessors=False
            ),
        )
        note = f"{n}x{n}, {int(labels.max()) - 2} rings; scipy/ours = {t_scipy / t:.2f}"
        rows.append(Row(f"wavefront {res:g} deg", t, "scipy BFS (order only)", t_scipy, note))
        c, c_scipy, ratio = _paired_cpu(
            lambda cs=cs: wavefront(cs, GOAL),
            lambda g=graph, s=gi * n + gj: breadth_first_order(
                g, s, directed=True, return_predecessors=False
            ),
        )
        note = f"CPU time, median of paired rounds: ours/scipy = {ratio:.2f} (goal <= 3)"
        rows.append(Row(f"wavefront {res:g} deg, CPU", c, "scipy BFS, CPU", c_scipy, note))
        occ = cs.occupied.tolist()
        assert _deque_bfs(occ, (gi, gj)) == labels.tolist()
        t_naive = median_time(lambda o=occ, g=(gi, gj): _deque_bfs(o, g), repeat=3)
        rows.append(Row(f"wavefront {res:g} deg", t, "deque BFS (Python)", t_naive))

    cs = build_cspace(ARM, WORKSPACE, resolution_deg=1.0)
    result = wavefront_path(cs, START, GOAL)

    def cold() -> None:
        _cached_table.cache_clear()
        wavefront(cs, GOAL)

    t_warm, t_cold, t_wrap, t_corner, t_path = _best_medians(
        lambda: wavefront(cs, GOAL),
        cold,
        lambda: wavefront(cs, GOAL, wrap=True),
        lambda: wavefront(cs, GOAL, corner_cutting=False),
        lambda: wavefront_path(cs, START, GOAL),
    )
    rows += [
        Row("wavefront 1 deg, cold", t_cold, "warm call", t_warm, "builds the neighbour table"),
        Row("wavefront 1 deg, wrap=True", t_wrap, "wrap=False", t_warm),
        Row(
            "wavefront 1 deg, corner_cutting=False",
            t_corner,
            "corner_cutting=True",
            t_warm,
            "masks blocked diagonals per call",
        ),
        Row(
            "wavefront_path 1 deg",
            t_path,
            "wavefront alone",
            t_warm,
            f"{result.status}, {result.iterations} steps",
        ),
    ]

    occ3 = np.random.default_rng(8).random((40, 40, 40)) < 0.2
    occ3[0, 0, 0] = False
    assert np.array_equal(wave_labels(occ3, (0, 0, 0)), _deque_bfs_nd(occ3, (0, 0, 0)))
    (t3,) = _best_medians(lambda: wave_labels(occ3, (0, 0, 0)), rounds=3, repeat=5)
    t3_naive = median_time(lambda: _deque_bfs_nd(occ3, (0, 0, 0)), repeat=1)
    rows.append(
        Row(
            "wave_labels 40x40x40 (26 neighbours)",
            t3,
            "deque BFS (Python)",
            t3_naive,
            "the grid-level wave in 3-D",
        )
    )

    path = result.path
    hit = first_collision(ARM, WORKSPACE, path)
    assert hit == _check_path_loop(path, 0.25)
    checks = int(
        np.sum(np.maximum(1, np.ceil(np.degrees(np.max(np.abs(np.diff(path, axis=0)), 1)) / 0.25)))
        + len(path)
        - 1
    )
    t_check, t_loop = _best_medians(
        lambda: first_collision(ARM, WORKSPACE, path), lambda: _check_path_loop(path, 0.25)
    )
    rows.append(
        Row(
            "first_collision, that path, 0.25 deg",
            t_check,
            "collides per segment",
            t_loop,
            f"{len(path) - 1} segments, {checks} configurations, first hit: {hit}",
        )
    )
    return "wave-front planner (Arm(35, 35), one disc, PATH_1 start/goal)", rows


if __name__ == "__main__":
    from _timing import print_table

    print_table(*run())
