"""A probabilistic roadmap (PRM): a sampling planner that never builds the C-space grid.

Build once: draw random configurations (seeded, so reproducible), keep the free ones as
nodes, and join each node to its ``k`` nearest neighbours within ``radius`` by a straight
joint-space segment, kept only when the exact collision test passes along it densely
(:func:`course_lib.paths.segments_clear`). Query many times: join the start and the goal
to their nearest nodes the same way and run Dijkstra on the graph.

Joint angles are periodic, so distances are measured on the torus (each joint difference
the short way round), which ``scipy.spatial.cKDTree`` does with ``boxsize=2*pi``, and each
edge is the short-way segment that :func:`course_lib.wavefront.first_collision` re-checks.

Works for any number of joints: pass the arm's collision test
(:func:`course_lib.paths.collision_test`) and the number of joints.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.sparse import csr_matrix
from scipy.sparse.csgraph import dijkstra
from scipy.spatial import cKDTree

from ._validate import integer, number
from .paths import CollisionTest, segments_clear
from .result import PlanResult

__all__ = ["Roadmap", "build_roadmap"]

TWO_PI = 2.0 * np.pi

# at most this many random draws per requested node, so a nearly full C-space still ends
_DRAWS_PER_NODE = 200


def _wrapped_distance(a: NDArray, b: NDArray) -> NDArray:
    d = (b - a + np.pi) % TWO_PI - np.pi
    return np.sqrt((d * d).sum(axis=-1))


@dataclass(frozen=True, eq=False)
class Roadmap:
    """A built roadmap.

    Attributes
    ----------
    nodes : ndarray, shape (N, d), read-only
        Free configurations, radians in ``[0, 2*pi)``.
    edges : ndarray of int, shape (E, 2), read-only
        Node pairs ``(a, b)``, ``a < b``, whose straight segment passed the dense check.
    test : callable
        The exact collision test used.
    k : int
    radius : float
        Connection radius, radians (torus distance).
    max_step_deg : float
        Spacing of the dense edge check, degrees.
    draws : int
        Random configurations drawn to find the nodes.
    edges_tested : int
        Candidate edges checked (kept or not).
    """

    nodes: NDArray[np.float64]
    edges: NDArray[np.intp]
    test: CollisionTest
    k: int
    radius: float
    max_step_deg: float
    draws: int
    edges_tested: int

    def __post_init__(self) -> None:
        for name in ("nodes", "edges"):
            arr = np.array(getattr(self, name))
            arr.flags.writeable = False
            object.__setattr__(self, name, arr)
        tree = cKDTree(self.nodes, boxsize=TWO_PI) if len(self.nodes) else None
        object.__setattr__(self, "_tree", tree)

    @property
    def ndim(self) -> int:
        """Number of joints."""
        return self.nodes.shape[1]

    def _graph(self, extra: NDArray, extra_edges: NDArray) -> csr_matrix:
        pts = np.concatenate([self.nodes, extra])
        e = np.concatenate([self.edges.reshape(-1, 2), extra_edges.reshape(-1, 2)])
        w = _wrapped_distance(pts[e[:, 0]], pts[e[:, 1]])
        w = np.maximum(w, 1e-300)  # a zero weight would read as "no edge"
        n = len(pts)
        return csr_matrix((w, (e[:, 0], e[:, 1])), shape=(n, n))

    def _connect(self, q: NDArray, me: int) -> NDArray[np.intp]:
        """Edges from extra point ``q`` (index ``me``) to its clear nearest nodes."""
        if self._tree is None:
            return np.zeros((0, 2), dtype=np.intp)
        kk = min(self.k, len(self.nodes))
        dist, idx = self._tree.query(q, k=kk, distance_upper_bound=self.radius)
        idx = np.atleast_1d(idx)[np.isfinite(np.atleast_1d(dist))]
        if idx.size == 0:
            return np.zeros((0, 2), dtype=np.intp)
        ok = segments_clear(
            self.test,
            np.broadcast_to(q, (idx.size, self.ndim)),
            self.nodes[idx],
            max_step_deg=self.max_step_deg,
        )
        idx = idx[ok]
        return np.stack([np.full(idx.size, me), idx], axis=-1).astype(np.intp)

    def query(self, start: ArrayLike, goal: ArrayLike) -> PlanResult:
        """Plan from ``start`` to ``goal`` on the roadmap.

        Both are joined to up to ``k`` nearest nodes within ``radius`` by densely checked
        segments (and to each other, if that segment is clear and short enough); Dijkstra
        then finds the shortest path in joint-space length.

        Returns
        -------
        PlanResult
            ``"reached"`` with the path ``[start, nodes..., goal]`` (radians, the exact
            start and goal modulo 2*pi), or ``"unreachable"`` with the start alone when the
            graph does not join them. ``iterations`` is the number of segments.

        Raises
        ------
        ValueError
            If ``start`` or ``goal`` is not one configuration of this arm, or collides.
        """
        qs = []
        for name, q in (("start", start), ("goal", goal)):
            q = np.mod(np.asarray(q, dtype=float), TWO_PI)
            if q.shape != (self.ndim,) or not np.all(np.isfinite(q)):
                raise ValueError(f"{name} must be one finite configuration of {self.ndim} angles")
            if bool(np.asarray(self.test(q[None, :]))[0]):
                raise ValueError(f"{name} {np.degrees(q).round(1).tolist()} deg is in collision")
            qs.append(q)
        s, g = len(self.nodes), len(self.nodes) + 1
        extra = [self._connect(qs[0], s), self._connect(qs[1], g)]
        if (
            _wrapped_distance(qs[0], qs[1]) <= self.radius
            and segments_clear(self.test, qs[0][None], qs[1][None], max_step_deg=self.max_step_deg)[
                0
            ]
        ):
            extra.append(np.array([[s, g]], dtype=np.intp))
        graph = self._graph(np.stack(qs), np.concatenate(extra))
        _, pred = dijkstra(graph, directed=False, indices=s, return_predecessors=True)
        if pred[g] < 0:
            return PlanResult("unreachable", qs[0][None, :].copy(), 0)
        order = [g]
        while order[-1] != s:  # predecessors lead back to the start, one edge at a time
            order.append(int(pred[order[-1]]))
        pts = np.concatenate([self.nodes, np.stack(qs)])
        path = pts[order[::-1]]
        return PlanResult("reached", path, len(path) - 1)


def build_roadmap(
    test: CollisionTest,
    ndim: int,
    *,
    samples: int = 300,
    k: int = 10,
    radius_deg: float = 60.0,
    seed: int = 0,
    max_step_deg: float = 0.25,
) -> Roadmap:
    """Sample a probabilistic roadmap of ``samples`` free configurations.

    Parameters
    ----------
    test : callable
        The exact collision test, configurations ``(..., ndim)`` to bools.
    ndim : int
        Number of joints, 1 to 6.
    samples : int
        Free nodes wanted. Random configurations are drawn (uniform on ``[0, 2*pi)^ndim``)
        until that many are free or ``200 * samples`` have been drawn, so it always ends.
    k : int
        Neighbours tried per node (and for a query's start and goal).
    radius_deg : float
        Longest edge, degrees of torus distance.
    seed : int
        Seed of ``numpy.random.default_rng``: the same seed gives the same roadmap.
    max_step_deg : float
        Spacing of the dense edge check, degrees (as ``first_collision``).

    Returns
    -------
    Roadmap

    Examples
    --------
    >>> from course_lib.paths import collision_test
    >>> from course_lib.scenarios import PATH_1
    >>> test = collision_test(PATH_1.arm, PATH_1.workspace)
    >>> rm = build_roadmap(test, 2, samples=200, seed=1)
    >>> rm.nodes.shape
    (200, 2)
    >>> r = rm.query(PATH_1.start_q(), PATH_1.goal_q())
    >>> r.status
    'reached'
    >>> from course_lib.wavefront import first_collision
    >>> first_collision(PATH_1.arm, PATH_1.workspace, r.path) is None
    True
    """
    if not callable(test):
        raise TypeError(f"test must be a collision test (a function of q), got {test!r}")
    ndim = integer("ndim", ndim, low=1, high=6)
    samples = integer("samples", samples, low=1, high=100_000)
    k = integer("k", k, low=1, high=100)
    seed = integer("seed", seed, low=0)
    radius = np.radians(number("radius_deg", radius_deg, low=0, strict=True, unit="degrees"))
    number("max_step_deg", max_step_deg, low=0, strict=True, unit="degrees")
    rng = np.random.default_rng(int(seed))
    found: list[NDArray] = []
    have = draws = 0
    batch = max(64, 2 * int(samples))
    while have < samples and draws < _DRAWS_PER_NODE * samples:
        q = np.mod(rng.random((batch, int(ndim))) * TWO_PI, TWO_PI)
        draws += batch
        free = q[~np.asarray(test(q), dtype=bool)]
        found.append(free[: samples - have])
        have += len(found[-1])
    nodes = np.concatenate(found) if found else np.zeros((0, int(ndim)))
    edges = np.zeros((0, 2), dtype=np.intp)
    tested = 0
    if len(nodes) > 1:
        tree = cKDTree(nodes, boxsize=TWO_PI)
        kk = min(int(k) + 1, len(nodes))
        dist, idx = tree.query(nodes, k=kk, distance_upper_bound=radius)
        a = np.repeat(np.arange(len(nodes)), kk)
        b = idx.ravel()
        ok = np.isfinite(dist.ravel()) & (b != a)
        pairs = np.unique(np.sort(np.stack([a[ok], b[ok]], axis=-1), axis=1), axis=0)
        tested = len(pairs)
        if tested:
            clear = segments_clear(
                test, nodes[pairs[:, 0]], nodes[pairs[:, 1]], max_step_deg=max_step_deg
            )
            edges = pairs[clear].astype(np.intp)
    return Roadmap(nodes, edges, test, int(k), float(radius), float(max_step_deg), draws, tested)
