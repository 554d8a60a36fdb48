"""The artificial potential field over a sampled configuration space.

The goal attracts and every occupied C-space sample repels::

    U_att(q)   = 0.5 * zeta * |q - goal|^2
    U_rep,k(q) = 0.5 * eta * (1/rho_k - 1/rho0)^2   if rho_k < rho0, else 0
    rho_k(q)   = |q - q_k|

where ``q_k`` runs over the samples ``(alphas[i], betas[j])`` of the occupied cells.
``aggregate="sum"`` adds the repulsive terms (the course notes' formula),
``aggregate="max"`` keeps the largest one, which is the term of the nearest obstacle point
(``U_rep,k`` falls as ``rho_k`` grows).

The force is exactly minus the gradient of that potential::

    F_att(q)   = -zeta * (q - goal)
    F_rep,k(q) = eta * (1/rho_k - 1/rho0) * (1/rho_k^2) * (q - q_k) / rho_k

Two corrections to the course notes: their repulsive force carries a factor ``1/2`` that
the derivative of ``0.5 * eta * (...)^2`` does not have (using it only rescales ``eta`` by
one half: the force of the notes is the exact force of a field with ``eta / 2``); and the
line ``F_attractive = max_k(F_repulsive^k)`` should read ``F_repulsive``, the force of the
largest (nearest) repulsive term, not a maximum of vectors.

Geometry: distances are Euclidean in ``(alpha, beta)`` radians on the plain plane of the
sample coordinates. The grid is **not** treated as periodic: an obstacle sample near
``alpha = 2*pi`` does not repel a configuration near ``alpha = 0``. That is the course's
model (a matrix of samples); the joint angles themselves are periodic, which the
wave-front's ``wrap=True`` option shows.
"""

from __future__ import annotations

import itertools
import math
import weakref
from dataclasses import dataclass
from dataclasses import field as _dc_field
from functools import lru_cache
from typing import Any, Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy import fft as sfft
from scipy import ndimage
from scipy.spatial import cKDTree

from ._budget import (
    MemoryBudgetError,
    allocating,
    array_parts,
    byte_cached,
    check_memory,
    trim_caches,
)
from ._constants import AGGREGATES, TWO_PI
from ._validate import (
    choice,
    configuration,
    configurations,
    instance,
    number,
    readonly,
)
from .cspace import CSpace

__all__ = ["PotentialField"]

Aggregate = Literal["max", "sum"]


#: Per C-space object (while it lives), what every field over it shares: see _shared.
_GEOMETRY: weakref.WeakKeyDictionary[CSpace, dict[str, Any]] = weakref.WeakKeyDictionary()

#: Half a cell's diagonal, in steps (a little over, for round-off).
_HALF_DIAGONAL = math.sqrt(0.5) * (1 + 1e-9)

#: Cells whose candidate obstacle points one field keeps (a descent visits a few hundred).
_CANDIDATE_CELLS = 4096

# Peak bytes of the geometry the exact queries build (measured, rounded up): the distance
# transform per cell; the obstacle points (the indices of np.nonzero, the stacked pairs and
# the read-only copy) and the KD-tree (its copy of the points, indices and nodes) per point.
_EDT_BYTES = 36
_POINT_BYTES = 48
_TREE_BYTES = 36
_KEPT_PER_CELL, _KEPT_PER_POINT = 8, 16  # the distances and the points, once built


class _Arrays:
    """The operations the field's and the descent's rules are written in, on float arrays.

    Every rule (the force's terms, the reach of an obstacle point, the descent's step and
    stop rules) is one function of these operations and of ``+ - * / < <= & |``, called with
    :data:`_ARRAYS` by the batch paths and with :data:`_FLOATS` for one configuration (each
    step of :func:`~course_lib.descent.gradient_descent`, where arrays of one row would cost
    most of the time). IEEE arithmetic, ``sqrt`` and round-half-to-even are the same on both,
    so both give the same bits.
    """

    scalar = False
    sqrt = staticmethod(np.sqrt)
    where = staticmethod(np.where)
    not_ = staticmethod(np.logical_not)

    @staticmethod
    def index(x: Any) -> Any:
        """The nearest integer of every ``x`` (half to even), as indices."""
        return np.rint(x).astype(np.intp)

    @staticmethod
    def clipped_index(x: Any, n: int) -> Any:
        """:meth:`index` clipped to ``0 .. n - 1``."""
        return np.clip(np.rint(x), 0, n - 1).astype(np.intp)


class _Floats:
    """:class:`_Arrays` for Python floats and bools (one configuration)."""

    scalar = True
    sqrt = staticmethod(math.sqrt)

    @staticmethod
    def where(condition: Any, x: Any, y: Any) -> Any:
        return x if condition else y

    @staticmethod
    def not_(condition: Any) -> bool:
        return not condition

    index = staticmethod(round)

    @staticmethod
    def clipped_index(x: float, n: int) -> int:
        return min(max(round(x), 0), n - 1)


_ARRAYS = _Arrays()
_FLOATS = _Floats()


def _attraction(zeta: float, da: Any, db: Any) -> tuple[Any, Any, Any]:
    """Attractive potential and force at offsets ``(da, db) = q - goal`` (floats or arrays)."""
    return 0.5 * zeta * (da * da + db * db), -zeta * da, -zeta * db


def _terms(xp: Any, d0: Any, d1: Any, rho0: float, eta: float) -> tuple[Any, Any, Any, Any]:
    """Repulsive potential and force of obstacle points at offsets ``(d0, d1) = q - q_k``.

    The one home of the repulsive term (the grid's offset tables, the exact queries and one
    configuration all use it). Returns ``(potential, f0, f1, on_point)``; terms with
    ``rho >= rho0`` or ``rho == 0`` are zero (the latter flagged in ``on_point``).
    """
    rho = xp.sqrt(d0 * d0 + d1 * d1)
    on_point = rho == 0
    near = (rho < rho0) & xp.not_(on_point)
    safe = xp.where(near, rho, 1.0)
    gap = xp.where(near, 1.0 / safe - 1.0 / rho0, 0.0)
    coef = eta * gap / (safe * safe * safe)
    return 0.5 * eta * gap * gap, coef * d0, coef * d1, on_point


def _within_reach(near: Any, off: Any, rho0: float) -> Any:
    """Whether an obstacle point may lie within ``rho0`` of ``q``: with ``s`` its nearest
    grid sample, ``off = |q - s|`` and ``near`` the distance from ``s`` to its nearest obstacle
    point, the triangle inequality gives ``rho(q) >= near - off`` (a margin for round-off)."""
    return near - off < rho0 * (1 + 1e-9) + 1e-12


def geometry_nbytes(cspace: CSpace) -> int:
    """Bytes of what the fields over ``cspace`` share (obstacle points, KD-tree, distances,
    candidates), built so far; for the cache budget (:mod:`course_lib._budget`)."""
    shared = _GEOMETRY.get(cspace)
    if not shared:
        return 0
    total = 0
    for key in ("points", "dist"):
        if key in shared:
            total += int(shared[key].nbytes)
    if shared.get("tree") is not None:
        total += _TREE_BYTES * int(shared["tree"].n)
    return total + 100 * shared.get("candidate_count", 0)  # about 100 bytes a float pair


@dataclass(frozen=True, eq=False, repr=False)
class PotentialField:
    """Attractive plus repulsive potential over a C-space, and its force ``-grad U``.

    Parameters
    ----------
    cspace : CSpace
        The sampled configuration space; its occupied samples are the obstacle points.
    goal : array_like, shape (2,)
        Goal configuration ``(alpha, beta)`` in radians; its nearest sample must be free.
        Stored as a read-only float array.
    zeta : float
        Attractive gain, ``>= 0`` (potential units per radian squared).
    eta : float
        Repulsive gain, ``>= 0`` (potential units times radian squared).
    rho0 : float
        Radius of influence of an obstacle point in radians, ``> 0``.
    aggregate : {"max", "sum"}
        ``"max"`` keeps the nearest obstacle point's term, ``"sum"`` adds all terms.

    Raises
    ------
    TypeError
        For a ``cspace`` that is not a :class:`CSpace`, a gain or goal that is not numbers,
        an ``aggregate`` that is not a string.
    ValueError
        For a non-finite or negative gain, ``rho0 <= 0``, an unknown ``aggregate``, a goal
        of the wrong shape, or a goal whose nearest sample is occupied.
    MemoryBudgetError
        Before allocating, when what its exact queries build (the distance grid, the
        obstacle points and their KD-tree, shared by every field over the same C-space)
        would exceed the memory budget (``course_lib.set_memory_budget``) or what the machine
        can give; a field with ``eta = 0`` builds none of it.

    Notes
    -----
    Distances are Euclidean on the plain ``(alpha, beta)`` plane of the sample coordinates;
    the grid is not treated as periodic (see the module docstring).

    Where ``q`` lies exactly on an obstacle sample (``rho_k == 0``) the potential is
    ``inf`` and the force is undefined; :meth:`force` returns ``(0, 0)`` there, and so does
    :meth:`grid` in every occupied cell (whose potential is ``inf``). Away from the
    samples the potential is finite even inside an occupied cell.

    With ``"max"`` the potential is not differentiable where two obstacle points are
    equally near; there :meth:`force` uses one of them (which one may differ between
    :meth:`force` and :meth:`grid`, which find the nearest point by different methods).

    A frozen dataclass, like every other value of the library. What it computes is cached
    on first use and handed out read-only: :meth:`grid` (FFT convolutions or a distance
    transform, no KD-tree), :attr:`obstacle_points`, and the KD-tree that the exact queries
    :meth:`potential` and :meth:`force` use, built only when one of them first needs it.

    Examples
    --------
    >>> occ = np.zeros((36, 36), dtype=bool)
    >>> occ[18, 18] = True
    >>> cs = CSpace.from_occupancy(occ)
    >>> field = PotentialField(cs, goal=(0.5, 0.5), zeta=1.0, eta=0.1, rho0=0.5)
    >>> float(field.potential([0.5, 0.5]))  # at the goal, beyond rho0 of the obstacle
    0.0
    >>> float(field.potential(cs.q_of(18, 18)))  # on the obstacle sample
    inf
    >>> field.force([[1.5, 0.5], [0.5, 1.5]]).round(6).tolist()
    [[-1.0, 0.0], [0.0, -1.0]]
    >>> pot, force = field.grid()
    >>> pot.shape, force.shape
    ((36, 36), (36, 36, 2))
    """

    cspace: CSpace
    goal: NDArray[np.float64]
    zeta: float
    eta: float
    rho0: float
    aggregate: Aggregate = "max"
    # lazily computed, read-only results of this field (its grid); see also _shared
    _cache: dict[str, Any] = _dc_field(default_factory=dict, init=False, repr=False)

    def __post_init__(self) -> None:
        cspace = instance("cspace", self.cspace, CSpace)
        object.__setattr__(self, "aggregate", choice("aggregate", self.aggregate, AGGREGATES))
        object.__setattr__(self, "zeta", number("zeta", self.zeta, low=0))
        object.__setattr__(self, "eta", number("eta", self.eta, low=0))
        object.__setattr__(
            self, "rho0", number("rho0", self.rho0, low=0, strict=True, unit="radians")
        )
        g = configuration("goal", self.goal)
        if not cspace.is_free(g):
            i, j = (int(k) for k in cspace.cell_of(g))
            raise ValueError(
                f"goal {tuple(g.tolist())} rad lies in the occupied cell ({i}, {j}); "
                "the goal must be a free configuration"
            )
        object.__setattr__(self, "goal", readonly(g))
        if self.eta > 0 and "tree" not in _GEOMETRY.get(cspace, ()):
            # refuse now what the first exact query would build (force, potential, a descent)
            n, m = cspace.n, self._point_count
            peak = max(
                _EDT_BYTES * n * n, _KEPT_PER_CELL * n * n + (_KEPT_PER_POINT + _TREE_BYTES) * m
            )
            try:
                check_memory(self._geometry_words("its distance grid and KD-tree"), peak)
            except MemoryBudgetError as error:
                raise MemoryBudgetError(
                    f"{error} (a PotentialField builds them for force(), potential() and "
                    "gradient_descent)"
                ) from None

    def __repr__(self) -> str:
        return (
            f"PotentialField(N={self.cspace.n}, goal={tuple(np.round(self.goal, 4).tolist())}, "
            f"zeta={self.zeta:g}, eta={self.eta:g}, rho0={self.rho0:g}, "
            f"aggregate={self.aggregate!r})"
        )

    def _shared(self, key: str, make: Any) -> Any:
        """What depends on the C-space alone (obstacle points, KD-tree, distances, nearest
        candidates), computed once for every field over the same C-space object: a new
        gain or rho0 (a slider of the descent explorer) builds none of it again."""
        cache = _GEOMETRY.get(self.cspace)
        if cache is None:
            cache = _GEOMETRY.setdefault(self.cspace, {})
        if key not in cache:
            cache[key] = make()
            trim_caches()  # a cached C-space's geometry counts against the cache budget
        return cache[key]

    @property
    def _point_count(self) -> int:
        """How many obstacle points there are (the occupied cells)."""
        return self._shared("count", lambda: int(np.count_nonzero(self.cspace.occupied)))

    def _geometry_words(self, what: str) -> str:
        n = self.cspace.n
        return (
            f"a PotentialField over a {n} x {n} C-space ({self._point_count:,} obstacle "
            f"points): {what}"
        )

    @property
    def obstacle_points(self) -> NDArray[np.float64]:
        """The obstacle points: samples of the occupied cells, shape ``(M, 2)``, radians.

        Read-only (computed once, on first use).
        """

        def make() -> NDArray[np.float64]:
            cs = self.cspace
            with allocating(
                self._geometry_words("its obstacle points"), _POINT_BYTES * self._point_count
            ):
                ii, jj = np.nonzero(cs.occupied)
                return readonly(np.stack([cs.alphas[ii], cs.betas[jj]], axis=-1))

        return self._shared("points", make)

    @property
    def _tree(self) -> cKDTree | None:
        """The KD-tree of the obstacle points, built when an exact query first needs it."""
        pts = self.obstacle_points

        def make() -> cKDTree | None:
            if not len(pts):
                return None
            with allocating(self._geometry_words("its KD-tree"), _TREE_BYTES * len(pts)):
                return cKDTree(pts)

        return self._shared("tree", make)

    # -- exact evaluation at arbitrary configurations ------------------------------------
    def _evaluate(self, q: ArrayLike) -> tuple[NDArray, NDArray]:
        """Potential ``(...)`` and force ``(..., 2)`` at ``q``, exactly (KD-tree look-ups)."""
        q = configurations("q", q)
        shape = q.shape[:-1]
        flat = q.reshape(-1, 2)
        m = len(flat)
        if m == 1 and self.aggregate == "max":  # one point, as every step of a descent
            pot1, fa, fb = self._evaluate_one(float(flat[0, 0]), float(flat[0, 1]))
            return np.full(shape, pot1), np.array([fa, fb]).reshape(shape + (2,))
        pot, fa, fb = _attraction(self.zeta, flat[:, 0] - self.goal[0], flat[:, 1] - self.goal[1])
        force = np.stack([fa, fb], axis=-1)
        if self.eta > 0 and m and self._any_occupied:
            if self.aggregate == "max":
                rep_pot, rep_force, on_point = self._repulsion_max(flat)
            else:
                rep_pot, rep_force, on_point = self._repulsion_sum(flat)
            pot = pot + rep_pot
            force = force + rep_force
            pot[on_point] = np.inf
            force[on_point] = 0.0
        return pot.reshape(shape), force.reshape(shape + (2,))

    def _evaluate_one(self, a: float, b: float) -> tuple[float, float, float]:
        """:meth:`_evaluate` of one configuration with ``"max"``: the same rules (attraction,
        reach, the term of the nearest point) on floats, so the same bits; the nearest point
        from the candidates of the configuration's cell rather than the KD-tree."""
        pot, fa, fb = _attraction(self.zeta, a - float(self.goal[0]), b - float(self.goal[1]))
        if not (self.eta > 0 and self._any_occupied):
            return pot, fa, fb
        i, j, off, reach = self._reach(_FLOATS, a, b)
        rep_pot, r0, r1 = 0.0, 0.0, 0.0
        if reach:
            cs = self.cspace
            if off <= cs.step * _HALF_DIAGONAL:  # q lies in cell (i, j): its own candidates
                best = math.inf
                for pa, pb in self._candidates(i, j):
                    e0, e1 = a - pa, b - pb
                    e = e0 * e0 + e1 * e1
                    if e < best:
                        best, d0, d1 = e, e0, e1
                found = True
            else:  # off the grid: the tree
                tree = self._tree
                assert tree is not None  # there are obstacle points (checked above)
                dist, k = tree.query((a, b), k=1, distance_upper_bound=self.rho0)
                found = math.isfinite(dist)
                if found:
                    point = self.obstacle_points[k]
                    d0, d1 = a - float(point[0]), b - float(point[1])
            if found:
                rep_pot, r0, r1, on_point = _terms(_FLOATS, d0, d1, self.rho0, self.eta)
                if on_point:
                    return math.inf, 0.0, 0.0
        return pot + rep_pot, fa + r0, fb + r1

    def _candidates(self, i: int, j: int) -> list[tuple[float, float]]:
        """The obstacle points that can be nearest to a configuration in cell ``(i, j)``
        (within half a diagonal of its sample ``c``), as float pairs; cached per cell.

        With ``near`` the distance from ``c`` to its nearest obstacle point and ``q`` within
        ``r`` of ``c``, the nearest point ``p`` to ``q`` has ``|p - q| <= near + r``, so
        ``|p - c| <= near + 2r``: every point within that of ``c`` is a candidate."""
        cells = self._shared("candidates", dict)
        found = cells.get((i, j))
        if found is None:
            shared = _GEOMETRY[self.cspace]
            if len(cells) >= _CANDIDATE_CELLS:
                cells.clear()
                shared["candidate_count"] = 0
            cs = self.cspace
            tree = self._tree
            assert tree is not None  # there are obstacle points (checked by the caller)
            near = float(self._nearest_distance_grid()[i, j])
            reach = (near + 2 * cs.step * _HALF_DIAGONAL) * (1 + 1e-9) + 1e-12
            ks = tree.query_ball_point((float(cs.alphas[i]), float(cs.betas[j])), reach)
            found = [tuple(p) for p in self.obstacle_points[sorted(ks)].tolist()]
            cells[(i, j)] = found
            shared["candidate_count"] = shared.get("candidate_count", 0) + len(found) + 1
        return found

    @property
    def _any_occupied(self) -> bool:
        return self._shared("any", lambda: bool(self.cspace.occupied.any()))

    def _nearest_distance_grid(self) -> NDArray[np.float64]:
        """Distance from every sample to its nearest obstacle sample (cached)."""
        cs = self.cspace

        def make() -> NDArray[np.float64]:
            with allocating(self._geometry_words("its distance grid"), _EDT_BYTES * cs.n**2):
                return readonly(ndimage.distance_transform_edt(~cs.occupied, sampling=cs.step))

        return self._shared("dist", make)

    def _reach(self, xp: Any, a: Any, b: Any) -> tuple[Any, Any, Any, Any]:
        """The nearest grid sample ``(i, j)`` of ``(a, b)`` (clipped to the grid: the plane is
        not wrapped), the distance ``off`` to it, and whether an obstacle point may lie within
        ``rho0`` (:func:`_within_reach`, exact: rows where it is false are out of reach)."""
        cs = self.cspace
        i = xp.clipped_index(a / cs.step, cs.n)
        j = xp.clipped_index(b / cs.step, cs.n)
        da = a - cs.alphas[i]
        db = b - cs.betas[j]
        off = xp.sqrt(da * da + db * db)
        return i, j, off, _within_reach(self._nearest_distance_grid()[i, j], off, self.rho0)

    def _maybe_near(self, flat: NDArray) -> NDArray[np.intp]:
        """Indices of the rows of ``flat`` that may have an obstacle point within ``rho0``."""
        return np.flatnonzero(self._reach(_ARRAYS, flat[:, 0], flat[:, 1])[3])

    def _repulsion_max(self, flat: NDArray) -> tuple[NDArray, NDArray, NDArray]:
        pot = np.zeros(len(flat))
        force = np.zeros_like(flat)
        on_point = np.zeros(len(flat), dtype=bool)
        near = self._maybe_near(flat)
        if near.size == 0:
            return pot, force, on_point
        tree = self._tree
        assert tree is not None  # there are obstacle points (the caller checked)
        dist, idx = tree.query(flat[near], k=1, distance_upper_bound=self.rho0)
        found = np.isfinite(dist)
        if np.any(found):
            rows = near[found]
            d = flat[rows] - self.obstacle_points[idx[found]]
            p, f0, f1, on = _terms(_ARRAYS, d[:, 0], d[:, 1], self.rho0, self.eta)
            pot[rows] = p
            force[rows, 0] = f0
            force[rows, 1] = f1
            on_point[rows] = on
        return pot, force, on_point

    def _repulsion_sum(self, flat: NDArray) -> tuple[NDArray, NDArray, NDArray]:
        m = len(flat)
        pot = np.zeros(m)
        force = np.zeros_like(flat)
        on_point = np.zeros(m, dtype=bool)
        near = self._maybe_near(flat)
        if near.size == 0:
            return pot, force, on_point
        tree = self._tree
        assert tree is not None
        lists = tree.query_ball_point(flat[near], r=self.rho0, return_sorted=True)
        counts = np.fromiter((len(x) for x in lists), dtype=np.intp, count=near.size)
        total = int(counts.sum())
        if total:
            idx = np.fromiter(itertools.chain.from_iterable(lists), dtype=np.intp, count=total)
            owner = np.repeat(near, counts)
            d = flat[owner] - self.obstacle_points[idx]
            p, f0, f1, on = _terms(_ARRAYS, d[:, 0], d[:, 1], self.rho0, self.eta)
            pot = np.bincount(owner, weights=p, minlength=m)
            force = np.stack(
                [
                    np.bincount(owner, weights=f0, minlength=m),
                    np.bincount(owner, weights=f1, minlength=m),
                ],
                axis=-1,
            )
            on_point[owner[on]] = True
        return pot, force, on_point

    def potential(self, q: ArrayLike) -> NDArray[np.float64]:
        """The potential at configurations ``q``, exactly.

        Only obstacle points within ``rho0`` contribute; they are found with a KD-tree.

        Parameters
        ----------
        q : array_like, shape (..., 2)
            Configurations ``(alpha, beta)`` in radians (any values: the plane is not
            wrapped).

        Returns
        -------
        ndarray, shape (...)
            ``inf`` where ``q`` is exactly an obstacle sample.

        Examples
        --------
        >>> cs = CSpace.from_occupancy(np.zeros((8, 8), dtype=bool))
        >>> field = PotentialField(cs, goal=(0, 0), zeta=2.0, eta=1.0, rho0=1.0)
        >>> field.potential([[1.0, 0.0], [3.0, 4.0]]).tolist()
        [1.0, 25.0]
        """
        return self._evaluate(q)[0]

    def force(self, q: ArrayLike) -> NDArray[np.float64]:
        """The force ``-grad(potential)`` at configurations ``q``, exactly.

        Parameters
        ----------
        q : array_like, shape (..., 2)
            Configurations ``(alpha, beta)`` in radians.

        Returns
        -------
        ndarray, shape (..., 2)
            ``(0, 0)`` where ``q`` is exactly an obstacle sample (gradient undefined).

        Examples
        --------
        >>> cs = CSpace.from_occupancy(np.zeros((8, 8), dtype=bool))
        >>> field = PotentialField(cs, goal=(0, 0), zeta=2.0, eta=1.0, rho0=1.0)
        >>> field.force([1.0, -0.5]).tolist()
        [-2.0, 1.0]
        """
        return self._evaluate(q)[1]

    def potential_and_force(self, q: ArrayLike) -> tuple[NDArray, NDArray]:
        """Both :meth:`potential` and :meth:`force` at ``q`` from one neighbour search.

        Examples
        --------
        >>> cs = CSpace.from_occupancy(np.zeros((8, 8), dtype=bool))
        >>> field = PotentialField(cs, goal=(0, 0), zeta=1.0, eta=1.0, rho0=1.0)
        >>> u, f = field.potential_and_force([[2.0, 1.0]])
        >>> u.tolist(), f.tolist()
        ([2.5], [[-2.0, -1.0]])
        """
        return self._evaluate(q)

    # -- the whole grid at once -----------------------------------------------------------
    def grid(
        self, *, budget_mib: float | None = None
    ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """Potential and force at every C-space sample, without a loop over obstacle points.

        ``"sum"`` convolves the occupancy with radial kernels (the potential term and the
        two force components as functions of the offset, by FFT, the kernels' transforms
        cached per grid and ``rho0``); ``"max"`` takes the nearest occupied sample of every
        cell from a Euclidean distance transform and the term of that offset.

        Parameters
        ----------
        budget_mib : float, optional, keyword-only
            Memory budget of this computation in MiB; default the library's budget
            (512 MiB, see ``course_lib.set_memory_budget``).

        Returns
        -------
        potential : ndarray, shape (N, N)
            ``potential[i, j]`` at ``(alphas[i], betas[j])``; ``inf`` in occupied cells.
        force : ndarray, shape (N, N, 2)
            ``(0, 0)`` in occupied cells. Read-only arrays, computed once and cached.

        Raises
        ------
        MemoryBudgetError
            Before allocating, when the grid would need more than the budget.

        Examples
        --------
        >>> occ = np.zeros((36, 36), dtype=bool)
        >>> occ[10:14, 20:30] = True
        >>> cs = CSpace.from_occupancy(occ)
        >>> field = PotentialField(cs, goal=(0.5, 0.5), zeta=1, eta=0.1, rho0=0.6, aggregate="sum")
        >>> pot, force = field.grid()
        >>> bool(np.allclose(pot[~occ], field.potential(np.stack(np.meshgrid(
        ...     cs.alphas, cs.betas, indexing="ij"), axis=-1))[~occ]))
        True
        """
        if "grid" not in self._cache:
            n = self.cspace.n
            if self.aggregate == "sum":
                size = _fft_size(n, self._kernel_radius())
                # 9 half spectra (source, 4 kernels, 4 products) and about 10 n x n arrays
                need, arrays = 9 * 8 * size * size + 10 * 8 * n * n, f"FFTs of {size} x {size}"
            else:
                need, arrays = 14 * 8 * n * n, "about 14 float arrays"
            with allocating(
                f"PotentialField.grid() on a {n} x {n} C-space ({arrays} and {n} x {n} cells)",
                need,
                budget_mib=budget_mib,
            ):
                pot, force = self._compute_grid()
                self._cache["grid"] = (readonly(pot), readonly(force))
            trim_caches()  # a cached field's grid counts against the cache budget
        return self._cache["grid"]

    def _kernel_radius(self) -> int:
        """Offsets (in cells) of the kernel: every offset with ``h * |k| < rho0``, < n."""
        cs = self.cspace
        return min(int(math.ceil(self.rho0 / cs.step)), cs.n - 1)

    def _compute_grid(self) -> tuple[NDArray, NDArray]:
        cs = self.cspace
        occ = cs.occupied
        n = cs.n
        pot, fa, fb = _attraction(
            self.zeta, cs.alphas[:, None] - self.goal[0], cs.betas[None, :] - self.goal[1]
        )
        fa = np.broadcast_to(fa, (n, n))
        fb = np.broadcast_to(fb, (n, n))
        if self.eta > 0 and occ.any():
            if self.aggregate == "max":
                rep_pot, rep_fa, rep_fb = self._grid_max()
            else:
                rep_pot, rep_fa, rep_fb = self._grid_sum()
            pot += rep_pot
            rep_fa += fa  # in place: the repulsion's arrays are this call's own
            rep_fb += fb
            fa, fb = rep_fa, rep_fb
        else:
            fa, fb = fa.copy(), fb.copy()
        # masks on the 2-d components, then one stack (masking the (N, N, 2) array is slow)
        np.copyto(pot, np.inf, where=occ)
        np.copyto(fa, 0.0, where=occ)
        np.copyto(fb, 0.0, where=occ)
        return pot, np.stack([fa, fb], axis=-1)

    def _grid_max(self) -> tuple[NDArray, NDArray, NDArray]:
        cs = self.cspace
        occ = cs.occupied
        n = cs.n
        # indices of the nearest zero of ~occ, i.e. of the nearest occupied sample
        ni, nj = ndimage.distance_transform_edt(
            ~occ, sampling=cs.step, return_distances=False, return_indices=True
        )
        # The term depends only on the offset in cells; offsets beyond the kernel's radius
        # r are beyond rho0 and land on the zero border of the padded tables.
        r = self._kernel_radius()
        kp, kfa, kfb = (np.pad(t, 1) for t in _offset_tables(cs.step, self.rho0, self.eta, r))
        w = 2 * r + 3
        ki = np.clip(np.arange(n)[:, None] - ni, -r - 1, r + 1)
        kj = np.clip(np.arange(n)[None, :] - nj, -r - 1, r + 1)
        flat = (ki + (r + 1)) * w + (kj + (r + 1))
        return kp.ravel()[flat], kfa.ravel()[flat], kfb.ravel()[flat]

    def _grid_sum(self) -> tuple[NDArray, NDArray, NDArray]:
        cs = self.cspace
        n = cs.n
        r = self._kernel_radius()
        size = _fft_size(n, r)
        # out[q] = sum_k occ[k] * K[q - k]: a linear convolution, padded to `size`, with the
        # kernels' origin at index 0 (negative offsets wrap to the end), so out[:n, :n] is
        # the grid. The gain multiplies the source's spectrum once; each product is
        # transformed back in place.
        src = sfft.fft(sfft.rfft(cs.occupied.astype(float), n=size, axis=1), n=size, axis=0)
        src *= self.eta

        def back(product: NDArray) -> NDArray:
            rows = sfft.ifft(product, axis=0, overwrite_x=True)[:n]
            return sfft.irfft(rows, n=size, axis=1)[:, :n]

        k_pot, k_fa, k_fb = _kernel_spectra(n, self.rho0, r, size)
        rep_pot = back(src * k_pot)
        src_i = src * 1j  # the force kernels' spectra are imaginary: i * k_fa, i * k_fb
        rep_fa, rep_fb = back(src_i * k_fa), back(src_i * k_fb)
        # FFT round-off leaves tiny values where no obstacle point is within rho0: clear
        # them. Every cell with an obstacle point within rho0 has a repulsive potential of
        # at least the kernel's smallest nonzero value, kmin; the round-off of an FFT
        # convolution is below u * log2(size) * |occ|_2 * |kernel|_2 (u the unit round-off).
        # When kmin / 2 clears that bound by a wide margin, kmin / 2 separates the two;
        # otherwise a convolution with the indicator of the disc counts the points.
        kmin, knorm = _kernel_floor(n, self.rho0, r)
        noise = np.finfo(float).eps * math.log2(size) * math.sqrt(cs.occupied.sum()) * knorm
        if 0.5 * kmin > _ROUNDOFF_SAFETY * noise:
            far = rep_pot < 0.5 * kmin * self.eta
        else:
            far = back(src * _count_spectrum(n, self.rho0, r, size)) < 0.5 * self.eta
        for rep in (rep_pot, rep_fa, rep_fb):
            np.copyto(rep, 0.0, where=far)
        return rep_pot, rep_fa, rep_fb


#: How far the FFT round-off bound must stay below half the smallest kernel value for the
#: potential itself to tell cells within rho0 of an obstacle point from the others.
_ROUNDOFF_SAFETY = 1000.0


def _fft_size(n: int, r: int) -> int:
    """The FFT length for the centre ``n`` samples of the linear convolution of ``n`` samples
    with ``2r + 1``: the full result has ``n + 2r``, and a length ``S`` folds its sample
    ``m + S`` onto ``m``; the centre is ``r <= m < r + n``, so ``S >= n + r`` keeps it exact."""
    return int(sfft.next_fast_len(n + r, real=True))


def _offset_tables(
    step: float, rho0: float, eta: float, r: int
) -> tuple[NDArray, NDArray, NDArray]:
    """Potential and force terms of an obstacle point at every offset ``(k, l)`` cells,
    ``|k|, |l| <= r``, as ``(2r + 1, 2r + 1)`` tables (0 beyond ``rho0`` and at 0)."""
    k = np.arange(-r, r + 1) * step
    offsets = np.stack(np.meshgrid(k, k, indexing="ij"), axis=-1).reshape(-1, 2)
    kp, kf0, kf1, _ = _terms(_ARRAYS, offsets[:, 0], offsets[:, 1], rho0, eta)
    shape = (2 * r + 1, 2 * r + 1)
    return kp.reshape(shape), kf0.reshape(shape), kf1.reshape(shape)


@byte_cached(array_parts, maxsize=4)
def _kernel_spectra(n: int, rho0: float, r: int, size: int) -> NDArray:
    """Spectra of the three ``"sum"`` kernels for ``eta = 1``, origin at index 0, on a
    ``size x size`` grid in ``rfft2`` layout: one real ``(3, size, size // 2 + 1)`` array.

    The potential kernel is even in both offsets, so its spectrum is real; the force
    kernels are odd in one offset, so theirs are imaginary: rows 1 and 2 are ``K / i``.
    Each is a sum over the offsets ``0..r`` of one quadrant with cosines and sines (the
    other quadrants by symmetry), two small matrix products instead of an FFT.

    Cached (at most four entries, each about ``24 size**2`` bytes, within the cache budget
    of :mod:`course_lib._budget`), since an explorer rebuilds fields with other gains or
    goals on the same grid.
    """
    kp, kfa, kfb = (t[r:, r:] for t in _offset_tables(TWO_PI / n, rho0, 1.0, r))
    cos0, sin0, cos1, sin1 = _dft_terms(size, r)
    out = np.stack([cos0 @ kp @ cos1.T, -(sin0 @ kfa @ cos1.T), -(cos0 @ kfb @ sin1.T)])
    out.flags.writeable = False  # private to this module, never handed out
    return out


@byte_cached(array_parts, maxsize=4)
def _count_spectrum(n: int, rho0: float, r: int, size: int) -> NDArray:
    """Spectrum (real, as :func:`_kernel_spectra`) of the indicator of the offsets within
    rho0: convolved with the occupancy, it counts the obstacle points within rho0."""
    k = np.arange(r + 1) * (TWO_PI / n)
    cos0, _, cos1, _ = _dft_terms(size, r)
    out = cos0 @ (np.hypot(k[:, None], k[None, :]) < rho0).astype(float) @ cos1.T
    out.flags.writeable = False
    return out


@byte_cached(array_parts, maxsize=4)
def _dft_terms(size: int, r: int) -> tuple[NDArray, NDArray, NDArray, NDArray]:
    """``cos`` and ``sin`` of the DFT angles ``2 pi k h / size`` for offsets ``h = 0..r``:
    all ``size`` frequencies (rows 0) and the ``size // 2 + 1`` of the real transform
    (rows 1). Each column is weighted for the sum over ``+h`` and ``-h``: an even kernel
    counts ``h > 0`` twice, an odd one has no ``h = 0`` term and its two halves add."""
    h = np.arange(r + 1)
    even = np.where(h == 0, 1.0, 2.0)
    odd = np.where(h == 0, 0.0, 2.0)
    angles = np.outer(np.arange(size) * (TWO_PI / size), h)
    half = angles[: size // 2 + 1]
    return np.cos(angles) * even, np.sin(angles) * odd, np.cos(half) * even, np.sin(half) * odd


@lru_cache(maxsize=16)
def _kernel_floor(n: int, rho0: float, r: int) -> tuple[float, float]:
    """The smallest nonzero value and the 2-norm of the ``"sum"`` potential kernel, eta = 1."""
    kp = _offset_tables(TWO_PI / n, rho0, 1.0, r)[0]
    positive = kp[kp > 0]
    return (float(positive.min()) if positive.size else 0.0), float(np.sqrt(np.sum(kp * kp)))
