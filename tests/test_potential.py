"""The potential field: exact evaluation, the grid, the force as minus the gradient.

Everything is compared with a brute-force evaluation over *all* obstacle points written
here, or with central finite differences; no numbers come from the code under test.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from course_lib import CSpace
from course_lib.potential import PotentialField

AGGREGATES = ("max", "sum")


# ----------------------------------------------------------------------------- references
def brute_force(field: PotentialField, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Potential and force at each q by looping over every obstacle point."""
    cs = field.cspace
    pts = [(cs.alphas[i], cs.betas[j]) for i, j in zip(*np.nonzero(cs.occupied))]
    goal = np.asarray(field.goal)
    pots, forces = [], []
    for x in np.asarray(q, dtype=float).reshape(-1, 2):
        u = 0.5 * field.zeta * float(np.sum((x - goal) ** 2))
        f = -field.zeta * (x - goal)
        terms = []
        for p in pts:
            d = x - np.asarray(p)
            rho = math.hypot(d[0], d[1])
            if rho == 0:
                terms = None
                break
            if rho < field.rho0:
                g = 1 / rho - 1 / field.rho0
                terms.append((0.5 * field.eta * g * g, field.eta * g / rho**3 * d, rho))
        if terms is None:
            pots.append(np.inf)
            forces.append(np.zeros(2))
            continue
        if terms and field.aggregate == "sum":
            u += sum(t[0] for t in terms)
            f = f + sum(t[1] for t in terms)
        elif terms:
            best = max(terms, key=lambda t: t[0])
            u += best[0]
            f = f + best[1]
        pots.append(u)
        forces.append(f)
    return np.array(pots), np.array(forces)


def nearest_two(field: PotentialField, q: np.ndarray) -> np.ndarray:
    """Distances to the nearest and second-nearest obstacle points, shape (K, 2)."""
    pts = field.obstacle_points
    d = np.hypot(*(q[:, None, :] - pts[None, :, :]).transpose(2, 0, 1))
    d.sort(axis=1)
    return d[:, :2]


def random_field(seed: int, aggregate: str, n: int | None = None) -> PotentialField:
    """A random blobby occupancy, gains and free goal."""
    rng = np.random.default_rng(seed)
    n = int(rng.integers(16, 40)) if n is None else n
    occ = rng.random((n, n)) < 0.04
    # grow a few blobs so there are clusters (and concave bits) as well as single points
    for _ in range(int(rng.integers(1, 4))):
        ci, cj = rng.integers(0, n, size=2)
        r = rng.integers(1, max(2, n // 6))
        ii, jj = np.ogrid[:n, :n]
        occ |= (ii - ci) ** 2 + (jj - cj) ** 2 <= r * r
    cs = CSpace.from_occupancy(occ)
    free = np.argwhere(~occ)
    gi, gj = free[rng.integers(len(free))]
    goal = cs.q_of(gi, gj) + rng.uniform(-0.3, 0.3, size=2) * cs.step
    return PotentialField(
        cs,
        goal,
        zeta=float(rng.uniform(0.2, 3.0)),
        eta=float(rng.uniform(0.001, 0.1)),
        rho0=float(rng.uniform(1.5, 6.0) * cs.step),
        aggregate=aggregate,
    )


def random_points(field: PotentialField, rng: np.random.Generator, k: int) -> np.ndarray:
    """Points anywhere in and a little beyond the grid square (the plane is not wrapped)."""
    return rng.uniform(-0.5, 2 * np.pi + 0.5, size=(k, 2))


# ----------------------------------------------------------------------- exact evaluation
@pytest.mark.parametrize("aggregate", AGGREGATES)
@pytest.mark.parametrize("seed", range(6))
def test_potential_and_force_match_brute_force(aggregate: str, seed: int) -> None:
    field = random_field(seed, aggregate)
    rng = np.random.default_rng(100 + seed)
    q = random_points(field, rng, 150)
    # include points close to obstacle points, where the repulsion is strong
    pts = field.obstacle_points
    q = np.concatenate([q, pts[rng.integers(len(pts), size=50)] + rng.normal(0, 0.05, (50, 2))])
    u_ref, f_ref = brute_force(field, q)
    u, f = field.potential(q), field.force(q)
    assert u.shape == (len(q),) and f.shape == (len(q), 2)
    np.testing.assert_allclose(u, u_ref, rtol=1e-10, atol=1e-12)
    if aggregate == "max":
        # where two obstacle points tie for nearest, "max" has no gradient: skip those
        d2 = nearest_two(field, q)
        ok = d2[:, 1] - d2[:, 0] > 1e-9
    else:
        ok = np.ones(len(q), dtype=bool)
    np.testing.assert_allclose(f[ok], f_ref[ok], rtol=1e-10, atol=1e-10)


@pytest.mark.parametrize("aggregate", AGGREGATES)
def test_shapes_broadcast_over_leading_axes(aggregate: str) -> None:
    field = random_field(7, aggregate)
    q = np.random.default_rng(0).uniform(0, 2 * np.pi, size=(3, 4, 2))
    u, f = field.potential_and_force(q)
    assert u.shape == (3, 4) and f.shape == (3, 4, 2)
    np.testing.assert_array_equal(u, field.potential(q.reshape(-1, 2)).reshape(3, 4))
    np.testing.assert_array_equal(f, field.force(q.reshape(-1, 2)).reshape(3, 4, 2))
    assert np.shape(field.potential(q[0, 0])) == ()
    assert field.force(q[0, 0]).shape == (2,)


@settings(max_examples=30, deadline=None)
@given(seed=st.integers(0, 2**31 - 1), aggregate=st.sampled_from(AGGREGATES))
def test_force_is_minus_the_finite_difference_gradient(seed: int, aggregate: str) -> None:
    field = random_field(seed, aggregate)
    rng = np.random.default_rng(seed)
    q = random_points(field, rng, 60)
    d2 = nearest_two(field, q)
    h = field.cspace.step
    eps = 1e-6
    # away from the obstacle points themselves (the potential blows up there) and, for
    # "max", away from ties between two nearest points (no gradient there)
    keep = d2[:, 0] > 0.2 * h
    if aggregate == "max":
        keep &= d2[:, 1] - d2[:, 0] > 1e3 * eps
    q = q[keep]
    num = np.empty_like(q)
    for axis in range(2):
        e = np.zeros(2)
        e[axis] = eps
        num[:, axis] = -(field.potential(q + e) - field.potential(q - e)) / (2 * eps)
    f = field.force(q)
    scale = np.maximum(np.linalg.norm(f, axis=-1, keepdims=True), 1.0)
    np.testing.assert_allclose(f / scale, num / scale, atol=1e-5)


def test_force_is_twice_the_course_notes_repulsion() -> None:
    """The notes' force has a stray 1/2: it is the exact force of a field with eta / 2."""
    occ = np.zeros((36, 36), dtype=bool)
    occ[10, 10] = True
    cs = CSpace.from_occupancy(occ)
    field = PotentialField(cs, goal=(4.0, 4.0), zeta=0.0, eta=0.2, rho0=1.0)
    q = cs.q_of(10, 10) + np.array([0.3, 0.1])
    rho = np.hypot(0.3, 0.1)
    notes = 0.5 * 0.2 * (1 / rho - 1 / 1.0) / rho**2 * np.array([0.3, 0.1]) / rho
    np.testing.assert_allclose(field.force(q), 2 * notes, rtol=1e-12)


@pytest.mark.parametrize("aggregate", AGGREGATES)
def test_on_an_obstacle_sample_potential_is_inf_and_force_zero(aggregate: str) -> None:
    field = random_field(3, aggregate)
    pts = field.obstacle_points[:5]
    assert np.all(np.isinf(field.potential(pts)))
    np.testing.assert_array_equal(field.force(pts), 0.0)
    # just off the sample the potential is finite and large
    assert np.all(np.isfinite(field.potential(pts + 1e-3)))


def test_beyond_rho0_only_the_attraction_acts() -> None:
    occ = np.zeros((40, 40), dtype=bool)
    occ[30:, 30:] = True
    cs = CSpace.from_occupancy(occ)
    goal = np.array([1.0, 2.0])
    field = PotentialField(cs, goal, zeta=1.5, eta=10.0, rho0=0.5, aggregate="sum")
    q = np.array([[0.5, 0.5], [1.0, 4.0], [-3.0, 1.0]])
    np.testing.assert_allclose(field.potential(q), 0.75 * np.sum((q - goal) ** 2, axis=-1))
    np.testing.assert_allclose(field.force(q), -1.5 * (q - goal))


def test_the_plane_is_not_wrapped() -> None:
    """An obstacle at alpha = 0 does not repel a point just below alpha = 2*pi."""
    occ = np.zeros((36, 36), dtype=bool)
    occ[0, 18] = True
    cs = CSpace.from_occupancy(occ)
    field = PotentialField(cs, goal=(3.0, 3.0), zeta=0.0, eta=1.0, rho0=0.5)
    assert field.potential([2 * np.pi - 0.05, cs.betas[18]]) == 0.0
    assert field.potential([-0.05, cs.betas[18]]) > 0.0


@pytest.mark.parametrize("aggregate", AGGREGATES)
def test_no_obstacles_or_no_repulsion_is_pure_attraction(aggregate: str) -> None:
    q = np.random.default_rng(1).uniform(0, 6, size=(20, 2))
    goal = np.array([2.0, 3.0])
    empty = CSpace.from_occupancy(np.zeros((12, 12), dtype=bool))
    some = CSpace.from_occupancy(np.eye(12, dtype=bool)[::-1])
    for cs, eta in ((empty, 1.0), (some, 0.0)):
        field = PotentialField(cs, goal, zeta=2.0, eta=eta, rho0=1.0, aggregate=aggregate)
        np.testing.assert_allclose(field.potential(q), np.sum((q - goal) ** 2, axis=-1))
        np.testing.assert_allclose(field.force(q), -2.0 * (q - goal))
        pot, force = field.grid()
        a, b = np.meshgrid(cs.alphas, cs.betas, indexing="ij")
        expect = (a - goal[0]) ** 2 + (b - goal[1]) ** 2
        np.testing.assert_allclose(pot, np.where(cs.occupied, np.inf, expect))


# --------------------------------------------------------------------------------- grid()
def samples(cs: CSpace) -> np.ndarray:
    return np.stack(np.meshgrid(cs.alphas, cs.betas, indexing="ij"), axis=-1)


@pytest.mark.parametrize("aggregate", AGGREGATES)
@pytest.mark.parametrize("seed", range(4))
def test_grid_equals_exact_evaluation_at_the_samples(aggregate: str, seed: int) -> None:
    field = random_field(seed, aggregate)
    cs = field.cspace
    occ = cs.occupied
    pot, force = field.grid()
    n = cs.n
    assert pot.shape == (n, n) and force.shape == (n, n, 2)
    assert np.all(np.isinf(pot[occ]))
    np.testing.assert_array_equal(force[occ], 0.0)
    q = samples(cs)
    u, f = field.potential(q), field.force(q)
    # and both against the brute force on the free samples
    u_ref, f_ref = brute_force(field, q[~occ])
    np.testing.assert_allclose(pot[~occ], u_ref, rtol=1e-9, atol=1e-9)
    np.testing.assert_allclose(pot[~occ], u[~occ], rtol=1e-9, atol=1e-9)
    ok = np.ones(int((~occ).sum()), dtype=bool)
    if aggregate == "max":
        d2 = nearest_two(field, q[~occ])
        ok = d2[:, 1] - d2[:, 0] > 1e-9
    scale = max(1.0, float(np.abs(f_ref).max()))
    np.testing.assert_allclose(force[~occ][ok] / scale, f_ref[ok] / scale, atol=1e-9)
    np.testing.assert_allclose(force[~occ][ok] / scale, f[~occ][ok] / scale, atol=1e-9)


def test_max_grid_force_at_a_tie_is_one_of_the_nearest_points() -> None:
    occ = np.zeros((20, 20), dtype=bool)
    occ[5, 8] = occ[5, 12] = True  # sample (5, 10) is equally near both
    cs = CSpace.from_occupancy(occ)
    field = PotentialField(cs, goal=(5.0, 5.0), zeta=0.0, eta=1.0, rho0=1.0)
    _, force = field.grid()
    d = cs.step * 2
    g = 1 / d - 1
    mag = g / d**2
    assert force[5, 10].tolist() in ([0.0, pytest.approx(mag)], [0.0, pytest.approx(-mag)])


def test_grid_is_cached_and_read_only() -> None:
    field = random_field(11, "sum")
    pot, force = field.grid()
    pot2, force2 = field.grid()
    assert pot is pot2 and force is force2
    with pytest.raises(ValueError):
        pot[0, 0] = 1.0
    with pytest.raises(ValueError):
        force[0, 0, 0] = 1.0


def test_large_rho0_kernel_is_capped_to_the_grid() -> None:
    occ = np.zeros((10, 10), dtype=bool)
    occ[0, 0] = occ[9, 9] = True
    cs = CSpace.from_occupancy(occ)
    field = PotentialField(cs, goal=(3.0, 3.0), zeta=1.0, eta=0.01, rho0=100.0, aggregate="sum")
    pot, _ = field.grid()
    u_ref, _ = brute_force(field, samples(cs)[~occ])
    np.testing.assert_allclose(pot[~occ], u_ref, rtol=1e-9)


@pytest.mark.parametrize(("n", "rho0"), [(12, 0.9), (17, 2.0), (10, 100.0), (31, 1.3)])
def test_sum_grid_takes_nothing_from_the_opposite_border(n: int, rho0: float) -> None:
    # Obstacle points along two borders: an FFT too short for the linear convolution folds
    # the repulsion of one border onto the other.
    occ = np.zeros((n, n), dtype=bool)
    occ[0, : n // 2] = True
    occ[n // 3 :, -1] = True
    cs = CSpace.from_occupancy(occ)
    field = PotentialField(cs, goal=(3.0, 3.0), zeta=0.5, eta=0.3, rho0=rho0, aggregate="sum")
    pot, force = field.grid()
    u_ref, f_ref = brute_force(field, samples(cs)[~occ])
    np.testing.assert_allclose(pot[~occ], u_ref, rtol=1e-9, atol=1e-9)
    np.testing.assert_allclose(force[~occ], f_ref, rtol=1e-9, atol=1e-9)


@pytest.mark.parametrize(("n", "rho0"), [(12, 0.9), (36, 0.5), (90, 0.35), (10, 100.0)])
def test_kernel_spectra_are_the_ffts_of_the_kernels(n: int, rho0: float) -> None:
    # the sums of cosines and sines over one quadrant against numpy's FFT of the whole
    # kernel, origin at index 0 (negative offsets wrapped to the end)
    from course_lib import potential

    r = min(math.ceil(rho0 / (2 * math.pi / n)), n - 1)
    size = potential._fft_size(n, r)
    tables = potential._offset_tables(2 * math.pi / n, rho0, 1.0, r)
    k = np.arange(-r, r + 1) * (2 * math.pi / n)
    count = (np.hypot(k[:, None], k[None, :]) < rho0).astype(float)
    wrap = np.arange(-r, r + 1) % size
    expected = []
    for table in (*tables, count):
        full = np.zeros((size, size))
        full[np.ix_(wrap, wrap)] = table
        expected.append(np.fft.rfft2(full))
    got = potential._kernel_spectra(n, rho0, r, size)
    scale = max(float(np.abs(e).max()) for e in expected[:3])
    np.testing.assert_allclose(got[0], expected[0].real, atol=1e-12 * scale)
    np.testing.assert_allclose(expected[0].imag, 0.0, atol=1e-12 * scale)
    for row, e in zip(got[1:], expected[1:3], strict=True):
        np.testing.assert_allclose(row, e.imag, atol=1e-12 * scale)  # stored as K / i
        np.testing.assert_allclose(e.real, 0.0, atol=1e-12 * scale)
    count_got = potential._count_spectrum(n, rho0, r, size)
    np.testing.assert_allclose(count_got, expected[3].real, atol=1e-12 * count.sum())


@pytest.mark.parametrize("seed", range(6))
def test_one_configuration_gives_the_same_bits_as_a_batch(seed: int) -> None:
    # one configuration with "max" (each step of a descent) applies the same rules to floats
    # (course_lib.potential._FLOATS): its answer is its row of a batch's, to the bit
    rng = np.random.default_rng(seed)
    field = random_field(seed, "max")
    pts = field.obstacle_points
    q = np.concatenate(
        [
            rng.uniform(-0.5, 2 * np.pi + 0.5, size=(150, 2)),  # anywhere, off the grid too
            pts[rng.integers(0, len(pts), size=10)],  # on an obstacle point: inf, no force
            pts[rng.integers(0, len(pts), size=40)] + rng.normal(0, field.rho0, (40, 2)),
        ]
    )
    batch_u, batch_f = field.potential_and_force(q)
    for k, one in enumerate(q):
        u, f = field.potential_and_force(one)
        assert u.shape == () and f.shape == (2,)
        np.testing.assert_array_equal(u, batch_u[k])
        np.testing.assert_array_equal(f, batch_f[k])
        np.testing.assert_array_equal(field.force(one[None]), batch_f[k][None])
    for eta, occupied in ((0.0, True), (1.0, False)):
        occ = field.cspace.occupied if occupied else np.zeros_like(field.cspace.occupied)
        other = PotentialField(
            CSpace.from_occupancy(occ), field.goal, 1.5, eta, field.rho0, aggregate="max"
        )
        u2, f2 = other.potential_and_force(q[:20])
        for k in range(20):
            np.testing.assert_array_equal(other.potential(q[k]), u2[k])
            np.testing.assert_array_equal(other.force(q[k]), f2[k])


# ----------------------------------------------------------------------------- validation
@pytest.fixture
def cs() -> CSpace:
    occ = np.zeros((18, 18), dtype=bool)
    occ[4:8, 4:8] = True
    return CSpace.from_occupancy(occ)


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"rho0": 0.0}, "rho0"),
        ({"rho0": -1.0}, "rho0"),
        ({"rho0": float("nan")}, "rho0"),
        ({"rho0": float("inf")}, "rho0"),
        ({"zeta": -0.5}, "zeta.*-0.5"),
        ({"zeta": float("nan")}, "zeta"),
        ({"eta": -2.0}, "eta.*-2.0"),
        ({"eta": float("inf")}, "eta"),
        ({"aggregate": "mean"}, "aggregate.*mean"),
        ({"goal": (1.0, 2.0, 3.0)}, "goal"),
        ({"goal": (np.nan, 1.0)}, "goal"),
    ],
)
def test_bad_parameters_raise_value_error(cs: CSpace, kwargs: dict, match: str) -> None:
    args = {"goal": (0.2, 0.2), "zeta": 1.0, "eta": 0.1, "rho0": 0.5, "aggregate": "max"}
    args.update(kwargs)
    with pytest.raises(ValueError, match=match):
        PotentialField(cs, **args)


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"eta": "lots"}, "eta.*lots"),
        ({"zeta": True}, "zeta"),
        ({"rho0": None}, "rho0"),
        ({"aggregate": 1}, "aggregate"),
        ({"goal": None}, "goal"),
        ({"goal": "ab"}, "goal"),
    ],
)
def test_parameters_of_the_wrong_type_raise_type_error(
    cs: CSpace, kwargs: dict, match: str
) -> None:
    args = {"goal": (0.2, 0.2), "zeta": 1.0, "eta": 0.1, "rho0": 0.5, "aggregate": "max"}
    args.update(kwargs)
    with pytest.raises(TypeError, match=match):
        PotentialField(cs, **args)


def test_goal_in_an_occupied_cell_raises(cs: CSpace) -> None:
    goal = cs.q_of(5, 6)
    with pytest.raises(ValueError, match=r"goal .*occupied cell \(5, 6\)"):
        PotentialField(cs, goal, zeta=1.0, eta=0.1, rho0=0.5)


def test_cspace_must_be_a_cspace() -> None:
    with pytest.raises(TypeError, match="cspace must be a CSpace"):
        PotentialField(np.zeros((4, 4), dtype=bool), (0, 0), 1.0, 1.0, 1.0)


def test_field_is_immutable_and_goal_is_an_array(cs: CSpace) -> None:
    field = PotentialField(cs, [0.2, 0.2], zeta=1.0, eta=0.1, rho0=0.5)
    assert isinstance(field.goal, np.ndarray) and field.goal.shape == (2,)
    with pytest.raises(AttributeError):
        field.eta = 5.0
    with pytest.raises(ValueError):
        field.goal[0] = 1.0
    assert "aggregate='max'" in repr(field)


def test_inputs_are_not_mutated(cs: CSpace) -> None:
    goal = np.array([0.2, 0.2])
    field = PotentialField(cs, goal, zeta=1.0, eta=0.1, rho0=0.5)
    goal[0] = 3.0
    assert field.goal[0] == 0.2
    q = np.array([[1.0, 1.0], [2.0, 0.5]])
    before = q.copy()
    field.force(q)
    field.potential(q)
    np.testing.assert_array_equal(q, before)


# ------------------------------------------------- frozen value, lazy KD-tree, read-only
def test_field_is_a_frozen_dataclass_with_its_constructor_kept(cs: CSpace) -> None:
    import dataclasses

    field = PotentialField(cs, (0.2, 0.2), 1.0, 0.1, 0.5, "sum")
    assert dataclasses.is_dataclass(field)
    assert (field.zeta, field.eta, field.rho0, field.aggregate) == (1.0, 0.1, 0.5, "sum")
    with pytest.raises(dataclasses.FrozenInstanceError):
        field.rho0 = 1.0
    pot = field.grid()[0]
    other = dataclasses.replace(field, eta=0.5)  # a new field computes its own grid
    assert other.eta == 0.5 and other.grid()[0] is not pot
    assert not np.array_equal(other.grid()[0][~cs.occupied], pot[~cs.occupied])


@pytest.mark.parametrize("aggregate", AGGREGATES)
def test_grid_builds_no_kd_tree(monkeypatch: pytest.MonkeyPatch, aggregate: str) -> None:
    import course_lib.potential as potential

    def no_tree(*args: object, **kwargs: object) -> None:
        raise AssertionError("grid() built a KD-tree")

    monkeypatch.setattr(potential, "cKDTree", no_tree)
    field = random_field(3, aggregate)
    field.grid()
    with pytest.raises(AssertionError, match="KD-tree"):
        field.force(field.obstacle_points[0] + 0.01)  # an exact query near an obstacle does


@pytest.mark.parametrize("aggregate", AGGREGATES)
def test_handed_out_arrays_cannot_be_written_or_unlocked(aggregate: str) -> None:
    field = random_field(5, aggregate)
    pot, force = field.grid()
    for arr in (pot, force, field.obstacle_points, field.goal):
        before = arr.copy()
        with pytest.raises(ValueError, match="read-only"):
            arr *= 2.0
        with pytest.raises(ValueError, match="WRITEABLE"):
            arr.flags.writeable = True
        np.testing.assert_array_equal(arr, before)


@pytest.mark.parametrize("aggregate", AGGREGATES)
@pytest.mark.parametrize("bad", [[np.nan, 0.0], [0.0, np.inf], [[0.1, 0.1], [np.nan, np.nan]]])
def test_exact_queries_refuse_nan_and_inf(aggregate: str, bad: list) -> None:
    # before: an IndexError from deep inside the neighbour search
    field = random_field(2, aggregate)
    for query in (field.force, field.potential, field.potential_and_force):
        with pytest.raises(ValueError, match="q must be"):
            query(bad)
    with pytest.raises(TypeError, match="q must be"):
        field.force(None)


@pytest.mark.parametrize("seed", range(3))
def test_sum_grid_is_exactly_attractive_beyond_rho0_on_both_round_off_rules(
    monkeypatch: pytest.MonkeyPatch, seed: int
) -> None:
    import course_lib.potential as potential

    results = []
    for safety in (potential._ROUNDOFF_SAFETY, math.inf):  # threshold rule, counting rule
        monkeypatch.setattr(potential, "_ROUNDOFF_SAFETY", safety)
        field = random_field(seed, "sum")
        results.append(field.grid())
    cs, goal = field.cspace, field.goal
    q = samples(cs)
    pts = field.obstacle_points
    nearest = np.hypot(*(q.reshape(-1, 1, 2) - pts[None]).transpose(2, 0, 1)).min(axis=1)
    far = (nearest >= field.rho0).reshape(cs.n, cs.n)
    near = ~far & ~cs.occupied
    assert far.any() and near.any()
    da = cs.alphas[:, None] - goal[0]
    db = cs.betas[None, :] - goal[1]
    attract = 0.5 * field.zeta * (da * da + db * db)
    for pot, force in results:
        np.testing.assert_array_equal(pot[far], attract[far])
        np.testing.assert_array_equal(
            force[far][:, 0], np.broadcast_to(-field.zeta * da, attract.shape)[far]
        )
        assert np.all(pot[near] > attract[near])
    np.testing.assert_allclose(results[0][0][near], results[1][0][near], rtol=1e-12)


def test_grid_refuses_a_computation_over_the_memory_budget() -> None:
    from course_lib._validate import MemoryBudgetError, set_memory_budget

    for aggregate in AGGREGATES:
        field = random_field(1, aggregate, n=64)
        with pytest.raises(MemoryBudgetError, match=r"64 x 64 .*MiB.*budget of"):
            field.grid(budget_mib=0.01)
        old = set_memory_budget(0.01)
        try:
            with pytest.raises(MemoryBudgetError):
                field.grid()
        finally:
            set_memory_budget(old)
        assert field.grid()[0].shape == (64, 64)  # refused, not broken


@pytest.mark.parametrize("seed", range(4))
def test_one_configuration_finds_the_nearest_point_from_its_cells_candidates(seed: int) -> None:
    # one configuration with "max" looks for its nearest obstacle point among its cell's
    # candidates, not in the KD-tree: at the edges of the cells (half a diagonal from the
    # sample, where the candidates' bound is tight), in every cell near an obstacle, and off
    # the grid (the tree), it must find the point the tree finds (the batch path's)
    import course_lib.potential as potential

    rng = np.random.default_rng(seed)
    field = random_field(seed, "max")
    cs = field.cspace
    near = np.argwhere(field._nearest_distance_grid() < field.rho0 + cs.step)
    centres = np.stack([cs.alphas[near[:, 0]], cs.betas[near[:, 1]]], axis=-1)
    angle = rng.uniform(0, 2 * np.pi, len(centres))
    edge = 0.5 * np.sqrt(2) * cs.step * (1 - 1e-9)
    q = np.concatenate(
        [
            centres + edge * np.stack([np.cos(angle), np.sin(angle)], axis=-1),
            centres + rng.uniform(-0.5, 0.5, centres.shape) * cs.step,
            rng.uniform(-0.3, 0.0, size=(20, 2)),  # off the grid: the tree
        ]
    )
    _, batch_f = field.potential_and_force(q)
    assert np.count_nonzero(np.abs(batch_f + field.zeta * (q - field.goal)).sum(-1)) > 50
    for k, one in enumerate(q):
        np.testing.assert_array_equal(field.force(one), batch_f[k])
    assert 0 < len(potential._GEOMETRY[cs]["candidates"]) <= len(near)


def test_fields_over_one_cspace_share_its_geometry_and_nothing_else() -> None:
    # a new gain or rho0 (the descent explorer's sliders) must not rebuild the KD-tree, the
    # distances or the candidates; a field over another C-space object gets its own
    import course_lib.potential as potential

    field = random_field(2, "max")
    q = field.obstacle_points[0] + 0.3 * field.rho0
    f1 = field.force(q)
    other = PotentialField(field.cspace, field.goal, 2 * field.zeta, 3 * field.eta, field.rho0)
    assert other._tree is field._tree
    assert other._nearest_distance_grid() is field._nearest_distance_grid()
    f2 = other.force(q)
    # the forces are those of a field with its own caches (a copy of the C-space)
    cs = CSpace.from_occupancy(field.cspace.occupied)
    fresh = PotentialField(cs, field.goal, 2 * field.zeta, 3 * field.eta, field.rho0)
    assert fresh._tree is not field._tree
    np.testing.assert_array_equal(fresh.force(q), f2)
    assert not np.array_equal(f1, f2)
    assert len(potential._GEOMETRY[field.cspace]["candidates"]) > 0
