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
from typing import Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy import ndimage, signal
from scipy.spatial import cKDTree

from ._validate import number
from .cspace import CSpace

__all__ = ["PotentialField"]

Aggregate = Literal["max", "sum"]


class PotentialField:
    """Attractive plus repulsive potential over a C-space, and its force ``-grad U``.

    Parameters
    ----------
    cspace : CSpace
        The sampled configuration space; its occupied samples are the obstacle points.
    goal : array_like, shape (2,)
        Goal configuration ``(alpha, beta)`` in radians; its nearest sample must be free.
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
    ValueError
        For a non-finite or negative gain, ``rho0 <= 0``, an unknown ``aggregate``, a goal
        of the wrong shape, or a goal whose nearest sample is occupied.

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

    The object is immutable; :meth:`grid` is computed once and cached.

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

    __slots__ = (
        "_cspace",
        "_goal",
        "_zeta",
        "_eta",
        "_rho0",
        "_aggregate",
        "_points",
        "_tree",
        "_grid",
        "_dist",
    )

    def __init__(
        self,
        cspace: CSpace,
        goal: ArrayLike,
        zeta: float,
        eta: float,
        rho0: float,
        aggregate: Aggregate = "max",
    ) -> None:
        if not isinstance(cspace, CSpace):
            raise ValueError(f"cspace must be a CSpace, got {type(cspace).__name__}")
        if aggregate not in ("max", "sum"):
            raise ValueError(f'aggregate must be "max" or "sum", got {aggregate!r}')
        zeta = number("zeta", zeta, low=0)
        eta = number("eta", eta, low=0)
        rho0 = number("rho0", rho0, low=0, strict=True, unit="radians")
        try:
            g = np.array(goal, dtype=float)
        except (TypeError, ValueError):
            raise ValueError(f"goal must be a configuration (alpha, beta), got {goal!r}") from None
        if g.shape != (2,):
            raise ValueError(f"goal must have shape (2,), got {g.shape} from {goal!r}")
        if not np.all(np.isfinite(g)):
            raise ValueError(f"goal must be finite, got {goal!r}")
        if not cspace.is_free(g):
            i, j = (int(k) for k in cspace.cell_of(g))
            raise ValueError(
                f"goal {tuple(g.tolist())} rad lies in the occupied cell ({i}, {j}); "
                "the goal must be a free configuration"
            )
        g.flags.writeable = False
        ii, jj = np.nonzero(cspace.occupied)
        points = np.stack([cspace.alphas[ii], cspace.betas[jj]], axis=-1)
        points.flags.writeable = False
        object.__setattr__(self, "_cspace", cspace)
        object.__setattr__(self, "_goal", g)
        object.__setattr__(self, "_zeta", zeta)
        object.__setattr__(self, "_eta", eta)
        object.__setattr__(self, "_rho0", rho0)
        object.__setattr__(self, "_aggregate", aggregate)
        object.__setattr__(self, "_points", points)
        object.__setattr__(self, "_tree", cKDTree(points) if len(points) else None)
        object.__setattr__(self, "_grid", None)
        object.__setattr__(self, "_dist", None)

    def __setattr__(self, name: str, value: object) -> None:
        raise AttributeError("PotentialField is immutable")

    def __repr__(self) -> str:
        return (
            f"PotentialField(N={self._cspace.n}, goal={tuple(np.round(self._goal, 4).tolist())}, "
            f"zeta={self._zeta:g}, eta={self._eta:g}, rho0={self._rho0:g}, "
            f"aggregate={self._aggregate!r})"
        )

    # -- read-only parameters -------------------------------------------------------------
    @property
    def cspace(self) -> CSpace:
        """The C-space the field is built on."""
        return self._cspace

    @property
    def goal(self) -> NDArray[np.float64]:
        """The goal configuration, radians, shape ``(2,)`` (read-only array)."""
        return self._goal

    @property
    def zeta(self) -> float:
        """Attractive gain."""
        return self._zeta

    @property
    def eta(self) -> float:
        """Repulsive gain."""
        return self._eta

    @property
    def rho0(self) -> float:
        """Radius of influence in radians."""
        return self._rho0

    @property
    def aggregate(self) -> str:
        """``"max"`` or ``"sum"``."""
        return self._aggregate

    @property
    def obstacle_points(self) -> NDArray[np.float64]:
        """The obstacle points: samples of the occupied cells, shape ``(M, 2)``, radians."""
        return self._points

    # -- exact evaluation at arbitrary configurations ------------------------------------
    def _evaluate(self, q: ArrayLike) -> tuple[NDArray, NDArray]:
        """Potential ``(...)`` and force ``(..., 2)`` at ``q``, exactly (KD-tree look-ups)."""
        q = np.asarray(q, dtype=float)
        if q.shape[-1:] != (2,):
            raise ValueError(f"a configuration needs a last axis of 2, got shape {q.shape}")
        shape = q.shape[:-1]
        flat = q.reshape(-1, 2)
        m = len(flat)
        d_goal = flat - self._goal
        pot = 0.5 * self._zeta * (d_goal[:, 0] * d_goal[:, 0] + d_goal[:, 1] * d_goal[:, 1])
        force = -self._zeta * d_goal
        if self._tree is not None and self._eta > 0 and m:
            if self._aggregate == "max":
                rep_pot, rep_force, on_point = self._repulsion_max(flat)
            else:
                rep_pot, rep_force, on_point = self._repulsion_sum(flat)
            pot = pot + rep_pot
            force = force + rep_force
            pot[on_point] = np.inf
            force[on_point] = 0.0
        return pot.reshape(shape), force.reshape(shape + (2,))

    def _terms(self, d: NDArray) -> tuple[NDArray, NDArray, NDArray]:
        """Repulsive potential and force of obstacle points at offsets ``d = q - q_k``.

        Returns ``(potential, force, on_point)``; terms with ``rho >= rho0`` or
        ``rho == 0`` are zero (the latter flagged in ``on_point``).
        """
        rho = np.sqrt(d[:, 0] * d[:, 0] + d[:, 1] * d[:, 1])
        on_point = rho == 0
        near = (rho < self._rho0) & ~on_point
        safe = np.where(near, rho, 1.0)
        gap = np.where(near, 1.0 / safe - 1.0 / self._rho0, 0.0)
        pot = 0.5 * self._eta * gap * gap
        coef = self._eta * gap / (safe * safe * safe)
        return pot, coef[:, None] * d, on_point

    def _nearest_distance_grid(self) -> NDArray[np.float64]:
        """Distance from every sample to its nearest obstacle sample (cached)."""
        if self._dist is None:
            cs = self._cspace
            dist = ndimage.distance_transform_edt(~cs.occupied, sampling=cs.step)
            dist.flags.writeable = False
            object.__setattr__(self, "_dist", dist)
        return self._dist

    def _maybe_near(self, flat: NDArray) -> NDArray[np.intp]:
        """Indices of the rows of ``flat`` that may have an obstacle point within ``rho0``.

        An exact pre-filter: with ``s`` the nearest grid sample (clipped to the grid, the
        plane is not wrapped) and ``D[s]`` its distance to the nearest obstacle point, the
        triangle inequality gives ``rho(q) >= D[s] - |q - s|``; rows where that bound is
        at least ``rho0`` (with a margin for round-off) are certainly out of reach.
        """
        cs = self._cspace
        n = cs.n
        i = np.clip(np.rint(flat[:, 0] / cs.step), 0, n - 1).astype(np.intp)
        j = np.clip(np.rint(flat[:, 1] / cs.step), 0, n - 1).astype(np.intp)
        da = flat[:, 0] - cs.alphas[i]
        db = flat[:, 1] - cs.betas[j]
        bound = self._nearest_distance_grid()[i, j] - np.sqrt(da * da + db * db)
        return np.flatnonzero(bound < self._rho0 * (1 + 1e-9) + 1e-12)

    def _repulsion_max(self, flat: NDArray) -> tuple[NDArray, NDArray, NDArray]:
        pot = np.zeros(len(flat))
        force = np.zeros_like(flat)
        on_point = np.zeros(len(flat), dtype=bool)
        near = self._maybe_near(flat)
        if near.size == 0:
            return pot, force, on_point
        dist, idx = self._tree.query(flat[near], k=1, distance_upper_bound=self._rho0)
        found = np.isfinite(dist)
        if np.any(found):
            rows = near[found]
            p, f, on = self._terms(flat[rows] - self._points[idx[found]])
            pot[rows] = p
            force[rows] = f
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
        lists = self._tree.query_ball_point(flat[near], r=self._rho0, return_sorted=True)
        counts = np.fromiter((len(x) for x in lists), dtype=np.intp, count=near.size)
        total = int(counts.sum())
        if total:
            idx = np.fromiter(itertools.chain.from_iterable(lists), dtype=np.intp, count=total)
            owner = np.repeat(near, counts)
            p, f, on = self._terms(flat[owner] - self._points[idx])
            pot = np.bincount(owner, weights=p, minlength=m)
            force = np.stack(
                [
                    np.bincount(owner, weights=f[:, 0], minlength=m),
                    np.bincount(owner, weights=f[:, 1], minlength=m),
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
    def grid(self) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """Potential and force at every C-space sample, without a loop over obstacle points.

        ``"sum"`` convolves the occupancy with radial kernels (the potential term and the
        two force components as functions of the offset, FFT convolution); ``"max"`` takes
        the nearest occupied sample of every cell from a Euclidean distance transform.

        Returns
        -------
        potential : ndarray, shape (N, N)
            ``potential[i, j]`` at ``(alphas[i], betas[j])``; ``inf`` in occupied cells.
        force : ndarray, shape (N, N, 2)
            ``(0, 0)`` in occupied cells. Read-only arrays, computed once and cached.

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
        if self._grid is None:
            pot, force = self._compute_grid()
            pot.flags.writeable = False
            force.flags.writeable = False
            object.__setattr__(self, "_grid", (pot, force))
        return self._grid

    def _compute_grid(self) -> tuple[NDArray, NDArray]:
        cs = self._cspace
        occ = cs.occupied
        n = cs.n
        da = cs.alphas[:, None] - self._goal[0]
        db = cs.betas[None, :] - self._goal[1]
        pot = 0.5 * self._zeta * (da * da + db * db)
        force = np.stack(np.broadcast_arrays(-self._zeta * da, -self._zeta * db), axis=-1)
        if occ.any() and self._eta > 0:
            if self._aggregate == "max":
                rep_pot, rep_force = self._grid_max()
            else:
                rep_pot, rep_force = self._grid_sum()
            pot = pot + rep_pot
            force = force + rep_force
        pot = np.where(occ, np.inf, pot)
        force = np.where(occ[..., None], 0.0, force)
        assert pot.shape == (n, n)
        return pot, force

    def _grid_max(self) -> tuple[NDArray, NDArray]:
        cs = self._cspace
        occ = cs.occupied
        # Distance to the nearest zero of ~occ, i.e. to the nearest occupied sample.
        _, (ni, nj) = ndimage.distance_transform_edt(
            ~occ, sampling=cs.step, return_distances=True, return_indices=True
        )
        d = np.stack(
            [cs.alphas[:, None] - cs.alphas[ni], cs.betas[None, :] - cs.betas[nj]], axis=-1
        )
        p, f, _ = self._terms(d.reshape(-1, 2))
        return p.reshape(occ.shape), f.reshape(occ.shape + (2,))

    def _grid_sum(self) -> tuple[NDArray, NDArray]:
        cs = self._cspace
        occ = cs.occupied
        n = cs.n
        h = cs.step
        # Offsets (in cells) of the kernel: every offset with h*|k| < rho0, at most n - 1.
        r = min(int(math.ceil(self._rho0 / h)), n - 1)
        k = np.arange(-r, r + 1)
        offsets = np.stack(np.meshgrid(k * h, k * h, indexing="ij"), axis=-1)
        kp, kf, _ = self._terms(offsets.reshape(-1, 2))
        kp = kp.reshape(2 * r + 1, 2 * r + 1)
        kf = kf.reshape(2 * r + 1, 2 * r + 1, 2)
        src = occ.astype(float)
        # out[q] = sum_k occ[k] * K[q - k]: a convolution; "same" keeps the grid centred.
        rep_pot = signal.fftconvolve(src, kp, mode="same")
        rep_fa = signal.fftconvolve(src, kf[..., 0], mode="same")
        rep_fb = signal.fftconvolve(src, kf[..., 1], mode="same")
        # FFT round-off leaves tiny values where no obstacle point is within rho0: clear
        # them using the exact nearest distance.
        far = self._nearest_distance_grid() >= self._rho0
        rep_pot[far] = 0.0
        rep_fa[far] = 0.0
        rep_fb[far] = 0.0
        return rep_pot, np.stack([rep_fa, rep_fb], axis=-1)
