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

Rebuilding with another ``k``, ``radius_deg`` or ``samples`` (an explorer's sliders) need
not test again what was tested: ``build_roadmap(..., reuse=rm)`` takes ``rm``'s nodes (same
samples and seed) and the verdicts of every edge tested between nodes the two share, and
tests only candidate edges never tested; the roadmap is the one a fresh build gives. The
candidate edges' arrays are estimated before anything is sampled, and a build they would
not fit is refused through the memory budget (:func:`course_lib.set_memory_budget`).
"""

from __future__ import annotations

from contextvars import ContextVar
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.sparse import csr_matrix
from scipy.sparse.csgraph import dijkstra
from scipy.spatial import cKDTree

from ._budget import check_memory
from ._constants import TWO_PI
from ._validate import finite_array, function, integer, number, readonly
from .paths import CollisionTest, _hits, segments_clear
from .result import PlanResult

__all__ = ["Roadmap", "build_roadmap"]


# at most this many random draws per requested node, so a nearly full C-space still ends
_DRAWS_PER_NODE = 200

# peak bytes per candidate slot (a node and one of its k + 1 nearest) while the candidate
# edges are found and tested: the neighbour query's distances and indices, the pairs, their
# sort and codes, and the segments' ends and steps (8 bytes a joint, 3 arrays); measured
# with tracemalloc at 2, 3 and 6 joints (107, 124, 233 bytes), rounded up
_PAIR_BYTES = 128
_PAIR_BYTES_PER_JOINT = 24
# and, whatever the size, the dense check's blocks of configurations and the collision test
# on one block (11 MiB measured for the two- and the three-link test)
_BLOCK_BYTES = 16 * 2**20

# True while build_roadmap makes its Roadmap: its nodes were drawn through the test itself,
# so the width probe of Roadmap.__post_init__ (one more test call) is skipped
_WIDTH_KNOWN: ContextVar[bool] = ContextVar("_WIDTH_KNOWN", default=False)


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
    samples, seed : int or None
        The arguments of :func:`build_roadmap` that drew the nodes (None for a roadmap
        made by hand): with both equal, ``build_roadmap(..., reuse=...)`` takes the nodes.
    """

    nodes: NDArray[np.float64]
    edges: NDArray[np.intp]
    test: CollisionTest
    k: int
    radius: float
    max_step_deg: float
    draws: int
    edges_tested: int
    samples: int | None = None
    seed: int | None = None
    # every pair tested for these nodes so far (codes a * N + b, sorted) and its verdict
    _tested: tuple[NDArray[np.int64], NDArray[np.bool_]] = field(
        default=None, init=False, repr=False, compare=False
    )

    def __post_init__(self) -> None:
        nodes = finite_array("nodes", self.nodes, "finite configurations, shape (N, d)")
        if nodes.ndim != 2 or not 1 <= nodes.shape[1] <= 6:
            raise ValueError(f"nodes must have shape (N, d), 1 <= d <= 6, got {nodes.shape}")
        edges = _edge_array(self.edges, len(nodes))
        function("test", self.test, "a collision test (a function of q)")
        # the test must take configurations as wide as the nodes (a two-link test refuses
        # three columns): one probe, at the zero configuration, names the nodes if not
        if not _WIDTH_KNOWN.get():
            _hits(self.test, np.zeros((1, nodes.shape[1])), "nodes")
        for name, low in (("k", 1), ("draws", 0), ("edges_tested", 0)):
            object.__setattr__(self, name, integer(name, getattr(self, name), low=low))
        for name in ("samples", "seed"):
            if getattr(self, name) is not None:
                object.__setattr__(self, name, integer(name, getattr(self, name), low=0))
        object.__setattr__(self, "radius", number("radius", self.radius, low=0, strict=True))
        step = number("max_step_deg", self.max_step_deg, low=0, strict=True, unit="degrees")
        object.__setattr__(self, "max_step_deg", step)
        # read-only for good: the memory is immutable bytes, the flag cannot be set back
        object.__setattr__(self, "nodes", readonly(nodes))
        object.__setattr__(self, "edges", readonly(edges))
        tree = cKDTree(self.nodes, boxsize=TWO_PI) if len(self.nodes) else None
        object.__setattr__(self, "_tree", tree)
        codes = np.zeros(0, dtype=np.int64)
        object.__setattr__(self, "_tested", (codes, np.zeros(0, dtype=bool)))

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
        TypeError
            If ``start`` or ``goal`` is not numbers (None, a string, ...).
        ValueError
            If ``start`` or ``goal`` is not one finite configuration of this arm, or collides.
        """
        qs = []
        for name, q in (("start", start), ("goal", goal)):
            what = f"one finite configuration of {self.ndim} angles (radians)"
            q = np.mod(finite_array(name, q, what), TWO_PI)
            if q.shape != (self.ndim,):
                raise ValueError(f"{name} must be {what}, got shape {q.shape}")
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


def _edge_array(edges: object, n: int) -> NDArray[np.intp]:
    """``edges`` as an ``(E, 2)`` array of node indices in ``[0, n)``, or the error."""
    rule = f"node index pairs, shape (E, 2), each index in [0, {n}) (one of the {n} nodes)"
    if edges is None or isinstance(edges, (str, bytes, dict, set)):
        raise TypeError(f"edges must be {rule}, got {type(edges).__name__}")
    try:
        arr = np.asarray(edges)
    except (TypeError, ValueError):
        raise TypeError(f"edges must be {rule}, got {type(edges).__name__}") from None
    if arr.size == 0:
        return np.zeros((0, 2), dtype=np.intp)
    if arr.dtype.kind not in "iu":
        raise TypeError(f"edges must be {rule}, got an array of dtype {arr.dtype}")
    if arr.ndim != 2 or arr.shape[1] != 2 or arr.min() < 0 or arr.max() >= n:
        raise ValueError(f"edges must be {rule}, got shape {arr.shape}")
    return arr.astype(np.intp)


def _candidates(tree: cKDTree, n: int, k: int, radius: float) -> NDArray[np.intp]:
    """The candidate edges: each node with its ``k`` nearest within ``radius``, as sorted
    unique pairs ``(a, b)``, ``a < b``."""
    nodes = tree.data
    kk = min(k + 1, n)
    dist, idx = tree.query(nodes, k=kk, distance_upper_bound=radius)
    a = np.repeat(np.arange(n), kk)
    b = idx.ravel()
    ok = np.isfinite(dist.ravel()) & (b != a)
    return np.unique(np.sort(np.stack([a[ok], b[ok]], axis=-1), axis=1), axis=0)


def _sample(
    test: CollisionTest, ndim: int, samples: int, seed: int
) -> tuple[NDArray[np.float64], int]:
    """``samples`` free configurations (fewer if the draws run out) and the draws made."""
    rng = np.random.default_rng(seed)
    found: list[NDArray] = []
    have = draws = 0
    batch = max(64, 2 * samples)
    while have < samples and draws < _DRAWS_PER_NODE * samples:
        q = np.mod(rng.random((batch, ndim)) * TWO_PI, TWO_PI)
        draws += batch
        hit = np.asarray(test(q))
        if hit.shape != (batch,) or hit.dtype.kind not in "bui":
            raise TypeError(
                f"test must return one bool per configuration, shape ({batch},) for "
                f"configurations of shape {q.shape}, got {type(hit).__name__} of dtype "
                f"{hit.dtype} and shape {hit.shape}"
            )
        free = q[~hit.astype(bool)]
        found.append(free[: samples - have])
        have += len(found[-1])
    nodes = np.concatenate(found) if found else np.zeros((0, ndim))
    return nodes, draws


def _reusable(reuse: object, test: CollisionTest, ndim: int, max_step_deg: float) -> Roadmap:
    """``reuse`` if its edge verdicts hold for this build: the same test, joints and step."""
    if not isinstance(reuse, Roadmap):
        raise TypeError(f"reuse must be a Roadmap or None, got {type(reuse).__name__}")
    for name, have, want in (
        ("test", reuse.test, test),
        ("ndim", reuse.ndim, ndim),
        ("max_step_deg", reuse.max_step_deg, max_step_deg),
    ):
        if not (have is want if name == "test" else have == want):
            raise ValueError(
                "reuse must be a roadmap built with the same test (the same object), ndim and "
                f"max_step_deg; its {name} is {have!r:.60}, this build's {want!r:.60}"
            )
    return reuse


def _known_verdicts(
    reuse: Roadmap, nodes: NDArray[np.float64]
) -> tuple[NDArray[np.int64], NDArray[np.bool_]]:
    """The edge verdicts of ``reuse`` that hold for ``nodes``: those between nodes of the
    longest common prefix of both node lists (a verdict depends only on the two ends), as
    sorted codes ``a * len(nodes) + b``."""
    old = reuse.nodes
    n, m = len(nodes), min(len(nodes), len(old))
    same = np.all(nodes[:m] == old[:m], axis=1)
    m = int(np.argmin(same)) if not same.all() else m
    codes, verdicts = reuse._tested
    a, b = np.divmod(codes, max(len(old), 1))
    keep = b < m  # a < b
    # (a, b) order is the codes' order for any node count: still sorted
    return a[keep] * n + b[keep], verdicts[keep]


def build_roadmap(
    test: CollisionTest,
    ndim: int,
    *,
    samples: int = 300,
    k: int = 10,
    radius_deg: float = 60.0,
    seed: int = 0,
    max_step_deg: float = 0.25,
    reuse: Roadmap | None = None,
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
    reuse : Roadmap, optional
        A roadmap built with the same ``test`` (the same object), ``ndim`` and
        ``max_step_deg``, any ``k`` and ``radius_deg``: with the same ``samples`` and
        ``seed`` its nodes are taken as they are, without sampling; and no candidate edge
        between nodes it shares with this build (the nodes are the first free draws of the
        seed's stream, so another ``samples`` shares all of the smaller set) is tested
        again, its verdict is reused. The result is the roadmap a build without ``reuse``
        gives; it carries every verdict so far, so a chain of rebuilds tests each edge once.

    Returns
    -------
    Roadmap

    Raises
    ------
    TypeError
        For an argument of the wrong type (a ``test`` that is not callable or does not
        return one bool per configuration, a float ``samples``, ...).
    ValueError
        For a value out of range, or a ``reuse`` built with another test, ``ndim`` or
        ``max_step_deg``.
    MemoryBudgetError
        Before anything is sampled, when the candidate edges' arrays (``samples`` nodes
        times ``k + 1`` neighbours) would need more than the memory budget.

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
    >>> fewer = build_roadmap(test, 2, samples=200, seed=1, k=5, reuse=rm)  # no edge tested
    >>> len(fewer.edges) < len(rm.edges)
    True
    """
    if not callable(test):
        raise TypeError(f"test must be a collision test (a function of q), got {test!r:.80}")
    ndim = integer("ndim", ndim, low=1, high=6)
    samples = integer("samples", samples, low=1, high=100_000)
    k = integer("k", k, low=1, high=100)
    seed = integer("seed", seed, low=0)
    radius = float(np.radians(number("radius_deg", radius_deg, low=0, strict=True, unit="degrees")))
    max_step_deg = number("max_step_deg", max_step_deg, low=0, strict=True, unit="degrees")
    check_memory(
        f"the roadmap's candidate edges ({samples:,} nodes x {k + 1} neighbours, {ndim} joints)",
        _BLOCK_BYTES + samples * (k + 1) * (_PAIR_BYTES + _PAIR_BYTES_PER_JOINT * ndim),
    )
    known, verdicts = np.zeros(0, dtype=np.int64), np.zeros(0, dtype=bool)
    if reuse is not None:
        reuse = _reusable(reuse, test, ndim, max_step_deg)
    if reuse is not None and (reuse.samples, reuse.seed) == (samples, seed):
        nodes, draws = reuse.nodes, reuse.draws  # the same draws: the same nodes
        known, verdicts = reuse._tested
    else:
        nodes, draws = _sample(test, ndim, samples, seed)
        if reuse is not None:
            known, verdicts = _known_verdicts(reuse, nodes)
    n = len(nodes)
    edges = np.zeros((0, 2), dtype=np.intp)
    pairs = edges
    if n > 1:
        pairs = _candidates(cKDTree(nodes, boxsize=TWO_PI), n, k, radius)
    codes = pairs[:, 0].astype(np.int64) * n + pairs[:, 1]
    at = np.searchsorted(known, codes)
    seen = at < len(known)
    seen[seen] = known[at[seen]] == codes[seen]
    clear = np.zeros(len(pairs), dtype=bool)
    clear[seen] = verdicts[at[seen]]
    new = ~seen
    if new.any():
        fresh = pairs[new]
        clear[new] = segments_clear(
            test, nodes[fresh[:, 0]], nodes[fresh[:, 1]], max_step_deg=max_step_deg
        )
        # codes are unique and disjoint from ``known``: a merge keeps them sorted
        known = np.concatenate([known, codes[new]])
        verdicts = np.concatenate([verdicts, clear[new]])
        order = np.argsort(known, kind="stable")
        known, verdicts = known[order], verdicts[order]
    if len(pairs):
        edges = pairs[clear].astype(np.intp)
    known_width = _WIDTH_KNOWN.set(True)
    try:
        rm = Roadmap(
            nodes,
            edges,
            test,
            k,
            radius,
            max_step_deg,
            draws,
            len(pairs),
            samples=samples,
            seed=seed,
        )
    finally:
        _WIDTH_KNOWN.reset(known_width)
    object.__setattr__(rm, "_tested", (readonly(known), readonly(verdicts)))
    return rm
