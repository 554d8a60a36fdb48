"""Potential field on the grid and at points, gradient descent, and the basin-of-success map.

Baselines, measured in the same run:

- For ``grid()`` and ``potential()``/``force()``: the obvious loop over the obstacle points,
  each iteration one numpy expression over every sample (or query point), summing the
  terms or keeping the largest. On the 4 deg grid (90 x 90) so the loop finishes quickly;
  ``grid()`` is timed end to end (a new field each time, its KD-tree build included, since
  the field caches its grid).
- For ``gradient_descent``: the same descent with the force from that brute-force loop,
  the version a student writes first; timed over its first 10 steps and scaled to the
  number of steps the descent takes (every step costs the same).

The slow baselines are timed once (no warm-up, no median); the library side is a median.
- For ``descent_outcomes``: ``gradient_descent`` called once per start, timed on an evenly
  spaced sample of the starts and scaled up to all of them (the note says how many).

- For construction + ``grid()`` (issue 11's speed goal): one bare
  ``scipy.signal.fftconvolve`` of the same obstacle points (the occupancy as floats) with
  the same potential kernel, for ``"sum"``; one bare ``scipy.ndimage.distance_transform_edt``
  of the same occupancy, for ``"max"``. Both are medians timed in the same run, on the 1 deg
  and 2 deg grids; the goal is a ratio of at most 3 (the ``"sum"`` field computes the
  potential *and* the two force components, so it does three convolutions' work). The
  field caches the FFTs of its kernels per (grid, rho0); "cold" rows clear that cache before
  every call, "warm" rows (what an explorer that changes zeta, eta or the goal sees) do not.

The set-up is :data:`course_lib.scenarios.PATH_1` (2 deg grid unless said otherwise).
"""

from __future__ import annotations

import math
import time

import numpy as np
from _timing import Row, median_time, paired_ratio
from scipy import ndimage, signal

import course_lib.potential as potential_module
from course_lib.descent import descent_outcomes, gradient_descent
from course_lib.potential import PotentialField
from course_lib.scenarios import PATH_1


def _naive_terms(field: PotentialField, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Repulsive potential and force at ``q`` (K, 2) by a loop over every obstacle point."""
    pot = np.zeros(len(q))
    force = np.zeros_like(q)
    for p in field.obstacle_points:
        d = q - p
        rho = np.hypot(d[:, 0], d[:, 1])
        near = (rho < field.rho0) & (rho > 0)
        r = np.where(near, rho, 1.0)
        g = np.where(near, 1 / r - 1 / field.rho0, 0.0)
        u = 0.5 * field.eta * g * g
        f = (field.eta * g / r**3)[:, None] * d
        if field.aggregate == "sum":
            pot += u
            force += f
        else:
            better = u > pot
            pot = np.where(better, u, pot)
            force = np.where(better[:, None], f, force)
    dg = q - field.goal
    return pot + 0.5 * field.zeta * np.sum(dg * dg, axis=-1), force - field.zeta * dg


def _naive_grid(field: PotentialField) -> tuple[np.ndarray, np.ndarray]:
    cs = field.cspace
    q = np.stack(np.meshgrid(cs.alphas, cs.betas, indexing="ij"), axis=-1).reshape(-1, 2)
    pot, force = _naive_terms(field, q)
    occ = cs.occupied.ravel()
    pot[occ] = np.inf
    force[occ] = 0.0
    return pot.reshape(cs.n, cs.n), force.reshape(cs.n, cs.n, 2)


def _naive_descent(field: PotentialField, start: np.ndarray, step: float, max_iters: int):
    q = np.array(start, dtype=float)
    path = [q]
    for _ in range(max_iters):
        _, f = _naive_terms(field, q[None, :])
        q = q + step * f[0] / np.linalg.norm(f[0])
        path.append(q)
        if not field.cspace.is_free(q) or np.linalg.norm(q - field.goal) <= step:
            break
    return np.array(path)


def _bare_kernel(field: PotentialField) -> np.ndarray:
    """The ``"sum"`` potential kernel over every offset within rho0, written out here."""
    h = field.cspace.step
    r = min(int(math.ceil(field.rho0 / h)), field.cspace.n - 1)
    k = np.arange(-r, r + 1) * h
    rho = np.hypot(k[:, None], k[None, :])
    near = (rho < field.rho0) & (rho > 0)
    g = np.where(near, 1 / np.where(near, rho, 1.0) - 1 / field.rho0, 0.0)
    return 0.5 * field.eta * g * g


def _clear_kernel_cache() -> None:
    for name in ("_kernel_spectra", "_count_spectrum", "_dft_terms", "_kernel_floor"):
        cache = getattr(potential_module, name, None)
        if cache is not None:
            cache.cache_clear()


def _grid_against_bare(rows: list[Row], resolution_deg: float) -> None:
    """Construction + grid() against one bare FFT convolution / distance transform."""
    sc = PATH_1.with_(resolution_deg=resolution_deg)
    cs = sc.cspace()
    goal = sc.goal_q()
    n = cs.n
    src = cs.occupied.astype(float)
    probe = PotentialField(cs, goal, sc.zeta, sc.eta, sc.rho0, aggregate="sum")
    kernel = _bare_kernel(probe)
    free = ~cs.occupied
    bare = {
        "sum": lambda: signal.fftconvolve(src, kernel, mode="same"),
        "max": lambda: ndimage.distance_transform_edt(free, sampling=cs.step),
    }
    tool = {"sum": "one bare fftconvolve", "max": "one bare distance_transform_edt"}
    # "sum" three ways: a new rho0 on every call (new kernels: what dragging the rho0 slider
    # costs), every cache cleared before each call (nothing from an earlier call, not even
    # the allocator's free memory), and the same field again (kernels cached: every other
    # slider); "max" has no kernel to cache.
    modes = {
        "sum": [
            ("a new rho0 each call", "new"),
            ("caches cleared each call", "clear"),
            ("same rho0 (kernels cached)", "warm"),
        ],
        "max": [("", "warm")],
    }
    for aggregate in ("sum", "max"):
        for words, mode in modes[aggregate]:
            rho0s = iter(sc.rho0 * (1.0 + 1e-4 * np.arange(1, 10_000)))

            def build(aggregate=aggregate, mode=mode, rho0s=rho0s):
                if mode == "clear":
                    _clear_kernel_cache()
                rho0 = float(next(rho0s)) if mode == "new" else sc.rho0
                return PotentialField(cs, goal, sc.zeta, sc.eta, rho0, aggregate=aggregate).grid()

            # timed in alternation with the bare call: the ratio is the median of the pairs'
            t, t_bare, ratio = paired_ratio(build, bare[aggregate], repeat=21)
            ok = "meets" if ratio <= 3 else "MISSES"
            label = f'PotentialField(...).grid() "{aggregate}", {n} x {n} ({resolution_deg:g} deg)'
            if words:
                label += f", {words}"
            rows.append(
                Row(
                    label,
                    t,
                    tool[aggregate],
                    t_bare,
                    f"{ok} the 3x goal: {ratio:.2f}x the bare call (median of 21 pairs)",
                )
            )


def _once(fn) -> float:
    t0 = time.perf_counter()
    fn()
    return time.perf_counter() - t0


def run() -> tuple[str, list[Row]]:
    sc = PATH_1
    goal = sc.goal_q()
    rows: list[Row] = []

    # grid(), "sum" and "max", against the loop over obstacle points on the same 4 deg grid
    small = sc.with_(resolution_deg=4).cspace()
    m_small = int(small.occupied.sum())
    for aggregate in ("sum", "max"):

        def fresh(cs=small, aggregate=aggregate):
            return PotentialField(cs, goal, sc.zeta, sc.eta, sc.rho0, aggregate=aggregate)

        fast = median_time(lambda f=fresh: f().grid(), repeat=7)
        f = fresh()
        t0 = time.perf_counter()
        naive = _naive_grid(f)
        slow = time.perf_counter() - t0
        # the two must agree, or the timing is meaningless
        np.testing.assert_allclose(f.grid()[0], naive[0], rtol=1e-8)
        tool = "FFT convolution" if aggregate == "sum" else "distance transform"
        rows.append(
            Row(
                f'grid() "{aggregate}", 90 x 90 (4 deg), {m_small} obstacle points',
                fast,
                "loop over obstacle points",
                slow,
                f"{tool}; new field each call",
            )
        )
    for aggregate in ("sum", "max"):
        cs = sc.cspace()

        def fresh(cs=cs, aggregate=aggregate):
            return PotentialField(cs, goal, sc.zeta, sc.eta, sc.rho0, aggregate=aggregate)

        t = median_time(lambda f=fresh: f().grid(), repeat=7)
        rows.append(
            Row(
                f'grid() "{aggregate}", 180 x 180 (2 deg), {int(cs.occupied.sum())} points',
                t,
                note="the notebooks' size; no baseline",
            )
        )

    # construction + grid() against one bare FFT convolution / distance transform
    for res in (1.0, 2.0):
        _grid_against_bare(rows, res)

    # potential() and force() at many points, exact (KD-tree), against the loop
    rng = np.random.default_rng(0)
    q = rng.uniform(0, 2 * np.pi, size=(5_000, 2))
    for aggregate in ("max", "sum"):
        field = PotentialField(small, goal, sc.zeta, sc.eta, sc.rho0, aggregate=aggregate)
        fast = median_time(lambda f=field: f.potential_and_force(q), repeat=7)
        t0 = time.perf_counter()
        u_ref, _ = _naive_terms(field, q)
        slow = time.perf_counter() - t0
        u, _ = field.potential_and_force(q)
        finite = np.isfinite(u)
        np.testing.assert_allclose(u[finite], u_ref[finite], rtol=1e-8)
        rows.append(
            Row(
                f'potential + force, 5,000 points, "{aggregate}", 4 deg grid',
                fast,
                "loop over obstacle points",
                slow,
                "KD-tree, only points within rho0",
            )
        )

    # gradient_descent on PATH_1
    field = sc.field()
    start = sc.start_q()
    result = gradient_descent(field, start, sc.step)
    fast = median_time(lambda: gradient_descent(field, start, sc.step), repeat=7)
    slow = _once(lambda: _naive_descent(field, start, sc.step, 10)) * result.iterations / 10
    rows.append(
        Row(
            f"gradient_descent, PATH_1 ({result.status}, {result.iterations} steps)",
            fast,
            "brute-force force per step",
            slow,
            "exact force both sides; baseline: 10 steps, scaled",
        )
    )

    # descent_outcomes over every free cell at 2 deg: the basin-of-success map
    cs = sc.cspace()
    ii, jj = np.nonzero(~cs.occupied)
    starts = cs.q_of(ii, jj)
    fast = median_time(lambda: descent_outcomes(field, starts, sc.step), repeat=5)
    sample = starts[:: max(1, len(starts) // 300)]
    t0 = time.perf_counter()
    for s in sample:
        gradient_descent(field, s, sc.step)
    per_start = (time.perf_counter() - t0) / len(sample)
    status, _ = descent_outcomes(field, starts, sc.step)
    reached = float(np.mean(status == "reached"))
    goal_ok = "meets" if fast < 2.0 else "MISSES"
    rows.append(
        Row(
            f"descent_outcomes, all {len(starts):,} free cells (2 deg), PATH_1",
            fast,
            "gradient_descent per start",
            per_start * len(starts),
            f"{goal_ok} the < 2 s goal; {reached:.0%} reach; baseline timed on "
            f"{len(sample)} starts, scaled x{len(starts) / len(sample):.1f}",
        )
    )
    assert math.isfinite(fast)
    return "Potential field and gradient descent", rows
