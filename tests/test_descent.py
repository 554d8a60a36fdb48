"""Gradient descent: stop rules, path invariants, and the vectorised many-starts version.

The invariants are checked on random fields; the stop reasons on hand-made grids whose
outcome is clear from the geometry, never from numbers printed by the code under test.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from course_lib import CSpace, MemoryBudgetError
from course_lib.descent import (
    DEFAULT_MIN_PROGRESS,
    DEFAULT_WINDOW,
    STATUSES,
    descent_outcomes,
    gradient_descent,
)
from course_lib.potential import PotentialField


def blobs(seed: int, n: int = 36) -> np.ndarray:
    rng = np.random.default_rng(seed)
    occ = np.zeros((n, n), dtype=bool)
    ii, jj = np.ogrid[:n, :n]
    for _ in range(int(rng.integers(2, 6))):
        ci, cj = rng.integers(0, n, size=2)
        r = rng.integers(2, n // 5)
        occ |= (ii - ci) ** 2 + (jj - cj) ** 2 <= r * r
    return occ


def random_setup(seed: int) -> tuple[PotentialField, np.ndarray, float]:
    rng = np.random.default_rng(seed)
    occ = blobs(seed)
    cs = CSpace.from_occupancy(occ)
    free = np.argwhere(~occ)
    g, s = free[rng.choice(len(free), size=2, replace=False)]
    field = PotentialField(
        cs,
        cs.q_of(*g),
        zeta=1.0,
        eta=float(rng.uniform(0.0, 0.05)),
        rho0=float(rng.uniform(1.0, 4.0) * cs.step),
        aggregate=str(rng.choice(["max", "sum"])),
    )
    start = cs.q_of(*s) + rng.uniform(-0.4, 0.4, size=2) * cs.step
    step = float(rng.uniform(0.2, 1.0) * cs.step)
    return field, start, step


def check_invariants(field: PotentialField, result, start, step, tol, max_iters) -> None:
    cs = field.cspace
    path = result.path
    assert result.status in STATUSES
    assert path.ndim == 2 and path.shape[1] == 2
    np.testing.assert_array_equal(path[0], start)
    assert len(path) == result.iterations + 1
    assert result.iterations <= max_iters
    # every step has the requested length, except a last "collision" step that ended early,
    # at the first point inside an occupied cell it crossed
    free = np.atleast_1d(cs.is_free(path))
    if len(path) > 1:
        lengths = np.linalg.norm(np.diff(path, axis=0), axis=-1)
        if result.status == "collision":
            assert lengths[-1] <= step * (1 + 1e-12)
            lengths = lengths[:-1]
        np.testing.assert_allclose(lengths, step)
    if len(path) > 1 and result.status != "collision":
        # no step passed through an occupied cell (fine samples along every step)
        s = np.linspace(0, 1, 201)[None, :, None]
        between = path[:-1, None, :] + s * (path[1:] - path[:-1])[:, None, :]
        assert np.all(cs.is_free(between)), "a step crossed an occupied cell"
    dist = np.linalg.norm(path - field.goal, axis=-1)
    if result.status == "collision":
        assert not free[-1] and np.all(free[:-1])
    else:
        assert np.all(free), "a descent path point lies in an occupied cell"
    if result.status == "reached":
        assert dist[-1] <= tol
        assert np.all(dist[:-1] > tol)  # it would have stopped earlier
    else:
        assert np.all(dist[free] > tol)  # never within tol without saying so
    if result.status == "max_iterations":
        assert result.iterations == max_iters
    if result.status == "local_minimum" and result.iterations >= DEFAULT_WINDOW:
        # the documented rule, recomputed: the last window is the first slow one
        w = DEFAULT_WINDOW
        net = np.linalg.norm(path[w:] - path[:-w], axis=-1)
        slow = net < DEFAULT_MIN_PROGRESS * w * step
        assert slow[-1] and not np.any(slow[:-1])


@settings(max_examples=40, deadline=None)
@given(seed=st.integers(0, 2**31 - 1), max_iters=st.sampled_from([0, 3, 40, 2000]))
def test_descent_invariants_on_random_fields(seed: int, max_iters: int) -> None:
    field, start, step = random_setup(seed)
    r = gradient_descent(field, start, step, max_iters=max_iters)
    check_invariants(field, r, start, step, step, max_iters)


@pytest.mark.parametrize("tol_factor", [0.0, 0.5, 3.0])
def test_explicit_tol_is_respected(tol_factor: float) -> None:
    for seed in range(5):
        field, start, step = random_setup(seed)
        tol = tol_factor * step
        r = gradient_descent(field, start, step, max_iters=500, tol=tol)
        check_invariants(field, r, start, step, tol, 500)


# --------------------------------------------------------------------- hand-made outcomes
def open_field(eta: float = 0.0, zeta: float = 1.0) -> PotentialField:
    cs = CSpace.from_occupancy(np.zeros((36, 36), dtype=bool))
    return PotentialField(cs, goal=(1.0, 1.0), zeta=zeta, eta=eta, rho0=0.5)


def test_free_space_goes_straight_to_the_goal() -> None:
    field = open_field()
    start = np.array([4.0, 5.0])
    step = 0.1
    r = gradient_descent(field, start, step)
    assert r.status == "reached"
    d = np.linalg.norm(start - field.goal)  # 5.0
    assert r.iterations == math.ceil((d - step) / step - 1e-9)
    direction = (field.goal - start) / d
    np.testing.assert_allclose(
        r.path, start + np.outer(np.arange(r.iterations + 1) * step, direction)
    )


def test_start_within_tol_is_reached_without_a_step() -> None:
    field = open_field()
    r = gradient_descent(field, field.goal + 0.01, step=0.1)
    assert (r.status, r.iterations, r.path.shape) == ("reached", 0, (1, 2))


def test_zero_force_is_a_local_minimum() -> None:
    field = open_field(zeta=0.0)  # no attraction, no obstacles: F = 0 everywhere
    r = gradient_descent(field, (4.0, 4.0), step=0.1)
    assert (r.status, r.iterations) == ("local_minimum", 0)


def wall_grid() -> CSpace:
    """A wall across the alpha axis at alpha ~ 3.5 rad, with a pocket opening to alpha < 3.5."""
    occ = np.zeros((36, 36), dtype=bool)
    occ[20, 8:28] = True  # the wall
    occ[14:21, 8] = True  # the pocket's sides
    occ[14:21, 27] = True
    return CSpace.from_occupancy(occ)


def test_pocket_traps_the_descent() -> None:
    cs = wall_grid()
    field = PotentialField(cs, goal=(5.5, 3.1), zeta=1.0, eta=0.05, rho0=0.6)
    r = gradient_descent(field, (2.0, 3.1), step=0.05)
    assert r.status == "local_minimum"
    check_invariants(field, r, np.array([2.0, 3.1]), 0.05, 0.05, 10_000)
    assert r.path[-1, 0] < cs.alphas[20]  # stuck in front of the wall


def test_without_repulsion_it_walks_into_the_wall() -> None:
    cs = wall_grid()
    field = PotentialField(cs, goal=(5.5, 3.1), zeta=1.0, eta=0.0, rho0=0.6)
    start = np.array([2.0, 3.1])
    r = gradient_descent(field, start, step=0.05)
    assert r.status == "collision"
    assert not cs.is_free(r.path[-1])
    check_invariants(field, r, start, 0.05, 0.05, 10_000)


def test_max_iters_bounds_the_steps() -> None:
    field = open_field()
    r = gradient_descent(field, (6.0, 6.0), step=0.01, max_iters=25)
    assert (r.status, r.iterations, len(r.path)) == ("max_iterations", 25, 26)
    r0 = gradient_descent(field, (6.0, 6.0), step=0.01, max_iters=0)
    assert (r0.status, r0.iterations, len(r0.path)) == ("max_iterations", 0, 1)


# ---------------------------------------------------------------------------- bad input
@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"step": 0.0}, "step"),
        ({"step": -0.1}, "step.*-0.1"),
        ({"step": float("nan")}, "step"),
        ({"max_iters": -1}, "max_iters"),
        ({"tol": -1.0}, "tol"),
        ({"window": 0}, "window"),
        ({"min_progress": 2.0}, "min_progress"),
    ],
)
def test_bad_arguments_raise(kwargs: dict, match: str) -> None:
    field = open_field()
    args = {"step": 0.1}
    args.update(kwargs)
    with pytest.raises(ValueError, match=match):
        gradient_descent(field, (3.0, 3.0), **args)
    with pytest.raises(ValueError, match=match):
        descent_outcomes(field, [(3.0, 3.0)], **args)


def test_start_in_collision_raises() -> None:
    cs = wall_grid()
    field = PotentialField(cs, goal=(5.5, 3.1), zeta=1.0, eta=0.05, rho0=0.6)
    bad = cs.q_of(20, 15)
    with pytest.raises(ValueError, match=r"start .*occupied cell \(20, 15\)"):
        gradient_descent(field, bad, step=0.05)
    with pytest.raises(ValueError, match=r"index 1"):
        descent_outcomes(field, [(1.0, 1.0), bad], step=0.05)


def test_shape_and_type_errors() -> None:
    field = open_field()
    with pytest.raises(ValueError, match="shape"):
        gradient_descent(field, (1.0, 2.0, 3.0), step=0.1)
    with pytest.raises(ValueError, match="shape"):
        descent_outcomes(field, (1.0, 2.0), step=0.1)
    with pytest.raises(TypeError, match="field must be a PotentialField"):
        gradient_descent("field", (1.0, 2.0), step=0.1)
    for bad in ({"max_iters": 2.5}, {"window": 2.0}, {"step": "0.1"}, {"max_iters": True}):
        args = {"step": 0.1, **bad}
        with pytest.raises(TypeError, match=next(iter(bad))):
            gradient_descent(field, (3.0, 3.0), **args)
        with pytest.raises(TypeError, match=next(iter(bad))):
            descent_outcomes(field, [(3.0, 3.0)], **args)
    with pytest.raises(ValueError, match="start must be"):
        gradient_descent(field, (np.nan, 2.0), step=0.1)
    with pytest.raises(TypeError, match="start must be"):
        gradient_descent(field, None, step=0.1)


# ------------------------------------------------------------------------ many starts
@pytest.mark.parametrize("seed", range(4))
def test_descent_outcomes_agrees_with_gradient_descent(seed: int) -> None:
    field, _, step = random_setup(seed)
    cs = field.cspace
    rng = np.random.default_rng(seed)
    free = np.argwhere(~cs.occupied)
    starts = cs.q_of(*free[rng.choice(len(free), size=30, replace=False)].T)
    starts = starts + rng.uniform(-0.3, 0.3, size=starts.shape) * cs.step
    starts = starts[np.atleast_1d(cs.is_free(starts))]
    before = starts.copy()
    status, final = descent_outcomes(field, starts, step, max_iters=400)
    np.testing.assert_array_equal(starts, before)
    assert status.shape == (len(starts),) and final.shape == (len(starts), 2)
    for k, s in enumerate(starts):
        r = gradient_descent(field, s, step, max_iters=400)
        assert status[k] == r.status
        np.testing.assert_array_equal(final[k], r.path[-1])


def test_descent_outcomes_covers_every_status() -> None:
    cs = wall_grid()
    field = PotentialField(cs, goal=(5.5, 3.1), zeta=1.0, eta=0.05, rho0=0.6)
    starts = np.array([[2.0, 3.1], [5.0, 1.0], [5.5, 3.12], [0.3, 6.0]])
    # the last start is 5.96 rad from the goal: more than 80 steps of 0.05
    status, final = descent_outcomes(field, starts, step=0.05, max_iters=80)
    assert status[0] == "local_minimum"  # in front of the pocket's wall
    assert status[2] == "reached"  # starts within tol
    assert status[3] == "max_iterations"
    np.testing.assert_array_equal(final[2], starts[2])
    assert set(status) <= set(STATUSES)


def test_descent_outcomes_on_no_starts() -> None:
    status, final = descent_outcomes(open_field(), np.empty((0, 2)), step=0.1)
    assert status.shape == (0,) and final.shape == (0, 2)


def test_basin_map_agrees_with_single_descents():
    from course_lib import basin_map, scenarios

    s = scenarios.LOCAL_MINIMUM.with_(resolution_deg=6)
    cs = s.cspace()
    field = s.field(cs)
    outcomes = basin_map(field, s.step)
    assert outcomes.shape == cs.occupied.shape
    assert np.all((outcomes == "occupied") == cs.occupied)
    rng = np.random.default_rng(3)
    free = np.argwhere(~cs.occupied)
    for i, j in free[rng.choice(len(free), 15, replace=False)]:
        assert outcomes[i, j] == gradient_descent(field, cs.q_of(i, j), s.step).status
    assert {"reached", "local_minimum"} <= set(np.unique(outcomes))  # the trap shows


# ------------------------------------------------------------- swept cells, memory, options
def thin_wall_field(eta: float = 0.0) -> PotentialField:
    """A one-cell wall across the whole alpha range at row 18 of 36 (alpha = pi)."""
    occ = np.zeros((36, 36), dtype=bool)
    occ[18, :] = True
    cs = CSpace.from_occupancy(occ)
    return PotentialField(cs, goal=(5.0, 2.0), zeta=1.0, eta=eta, rho0=0.3)


@pytest.mark.parametrize("cells", [1.5, 2.0, 3.0, 7.3])
def test_a_long_step_never_jumps_a_one_cell_wall(cells: float) -> None:
    # before: "reached", the path stepping over the wall (steps longer than it is thick)
    field = thin_wall_field()
    cs = field.cspace
    start = np.array([1.0, 2.0])
    step = cells * cs.step
    r = gradient_descent(field, start, step)
    assert r.status == "collision"
    assert not cs.is_free(r.path[-1])
    assert np.all(cs.is_free(r.path[:-1]))
    assert r.path[-1, 0] == pytest.approx(np.pi, abs=cs.step / 2)  # it stops in the wall
    check_invariants(field, r, start, step, step, 10_000)
    status, final = descent_outcomes(field, [start, [1.0, 1.0]], step)
    assert status.tolist() == ["collision", "collision"]
    np.testing.assert_array_equal(final[0], r.path[-1])


def test_a_diagonal_step_through_one_occupied_cell_is_a_collision() -> None:
    occ = np.zeros((36, 36), dtype=bool)
    occ[10, 10] = True  # one occupied cell, alpha and beta in [9.5 h, 10.5 h]
    cs = CSpace.from_occupancy(occ)
    h = cs.step
    # one step of 2 cells from cell (9, 10) to the goal in cell (11, 11) crosses (10, 10)
    field = PotentialField(cs, goal=(11.4 * h, 10.65 * h), zeta=1.0, eta=0.0, rho0=0.3)
    start = np.array([9.45 * h, 10.2 * h])
    r = gradient_descent(field, start, 2.0 * h)
    assert r.status == "collision" and not cs.is_free(r.path[-1])
    assert tuple(int(k) for k in cs.cell_of(r.path[-1])) == (10, 10)


def test_window_longer_than_max_iters_allocates_nothing_and_never_fires() -> None:
    # before: gradient_descent(window=10**9) tried to allocate 15 GiB
    import tracemalloc

    field = open_field()
    tracemalloc.start()
    try:
        r = gradient_descent(field, (4.0, 5.0), 0.1, window=10**9)
        _, peak = tracemalloc.get_traced_memory()
    finally:
        tracemalloc.stop()
    assert r.status == "reached" and peak < 2**20
    assert r.iterations == gradient_descent(field, (4.0, 5.0), 0.1).iterations


def test_descent_buffers_over_the_budget_are_refused_before_allocating() -> None:
    field = open_field()
    with pytest.raises(MemoryBudgetError, match="MiB"):
        gradient_descent(field, (4.0, 5.0), 0.1, max_iters=10**9, window=10**9)
    with pytest.raises(MemoryBudgetError, match="100,000 starts, 2,001 positions each"):
        descent_outcomes(field, np.full((100_000, 2), 4.0), 0.1, window=2_000)


@pytest.mark.parametrize("step", [1e300, 1e30, 1e12])
def test_a_huge_step_is_refused_in_one_short_sentence(step: float) -> None:
    # the swept pieces of a step of 1e300 rad were a 300-digit integer: a 927-character message
    with pytest.raises(MemoryBudgetError) as caught:
        gradient_descent(open_field(), (4.0, 5.0), step)
    message = str(caught.value)
    assert len(message) < 240 and message.count(". ") == 0 and message.endswith("window")
    assert f"per step of {step:g} rad" in message and "use a shorter step" in message


def test_basin_map_respects_the_memory_budget() -> None:
    from course_lib import basin_map, set_memory_budget

    old = set_memory_budget(0.01)
    try:
        with pytest.raises(MemoryBudgetError, match="36 x 36"):
            basin_map(open_field(), 0.1)
    finally:
        set_memory_budget(old)


def test_the_three_signatures_are_the_options() -> None:
    import dataclasses
    import inspect

    from course_lib import basin_map
    from course_lib.descent import DescentOptions

    fields = [(f.name, f.default) for f in dataclasses.fields(DescentOptions)]
    for fn, skip in ((gradient_descent, 2), (descent_outcomes, 2), (basin_map, 1)):
        params = list(inspect.signature(fn).parameters.values())[skip:]
        assert [(p.name, p.default) for p in params] == [
            (name, inspect.Parameter.empty if default is dataclasses.MISSING else default)
            for name, default in fields
        ], fn.__name__
        kinds = [p.kind for p in params]
        assert kinds[-2:] == [inspect.Parameter.KEYWORD_ONLY] * 2


def test_a_plan_result_is_a_validated_value() -> None:
    from course_lib import PlanResult

    r = gradient_descent(open_field(), (4.0, 5.0), 0.1)
    with pytest.raises(ValueError, match="read-only"):
        r.path[0, 0] = 9.0
    with pytest.raises(ValueError, match="WRITEABLE"):
        r.path.flags.writeable = True
    with pytest.raises(ValueError, match="status"):
        PlanResult("done", np.zeros((1, 2)), 0)
    with pytest.raises(ValueError, match="path"):
        PlanResult("reached", np.zeros((0, 2)), 0)
    with pytest.raises(TypeError, match="iterations"):
        PlanResult("reached", np.zeros((1, 2)), 0.0)


@settings(max_examples=60, deadline=None)
@given(seed=st.integers(0, 2**31 - 1), cells=st.floats(0.05, 4.0))
def test_swept_cells_against_dense_sampling(seed: int, cells: float) -> None:
    from course_lib.descent import _step, _swept_hits
    from course_lib.potential import _ARRAYS

    rng = np.random.default_rng(seed)
    cs = CSpace.from_occupancy(rng.random((12, 12)) < 0.3)
    h = cs.step
    p = rng.uniform(-2 * np.pi, 4 * np.pi, size=(200, 2))  # across the wrap, too
    p = p[cs.is_free(p)][:40]  # a descent step starts from a free configuration
    angle = rng.uniform(0, 2 * np.pi, size=len(p))
    u = np.stack([np.cos(angle), np.sin(angle)], axis=-1)
    q = p + cells * h * u
    end = ~cs.is_free(q)
    crossed, inside = _swept_hits(cs, p, q)
    # the descent's step (a unit force, so the same q) tests only the steps that can cross
    # another cell than their ends' in full: it must decide exactly what the full test does
    na, nb, hit = _step(_ARRAYS, cs, p[:, 0], p[:, 1], u[:, 0], u[:, 1], np.ones(len(p)), cells * h)
    np.testing.assert_array_equal(np.stack([na, nb], axis=-1)[~hit], q[~hit])
    np.testing.assert_array_equal(hit, crossed | end)
    jumped = crossed & ~end
    np.testing.assert_array_equal(np.stack([na, nb], axis=-1)[jumped], inside[jumped])
    s = np.linspace(0, 1, 4001)[None, :, None]
    dense = ~cs.is_free(p[:, None, :] + s * (q - p)[:, None, :])
    assert np.all(crossed[dense.any(axis=1)]), "an occupied cell on the step was missed"
    for k in np.flatnonzero(crossed):
        assert not cs.is_free(inside[k])
        # the reported point lies on the step, in the first occupied cell along it
        t = np.dot(inside[k] - p[k], q[k] - p[k]) / np.dot(q[k] - p[k], q[k] - p[k])
        np.testing.assert_allclose(inside[k], p[k] + t * (q[k] - p[k]), atol=1e-12)
        if dense[k].any():
            first = p[k] + s[0, np.argmax(dense[k]), 0] * (q[k] - p[k])
            same = [int(c) for c in cs.cell_of(inside[k])] == [int(c) for c in cs.cell_of(first)]
            assert same or t < s[0, np.argmax(dense[k]), 0]  # or a clip too thin to sample


# ------------------------------------------------ the stop rules, against an oracle loop
def oracle_descent(field: PotentialField, start, step, max_iters, window):
    """The module docstring's rules as the obvious loop: the public force, the collision by
    sampling each step densely, the reach and progress rules as written there."""
    cs, goal = field.cspace, field.goal
    tol = step
    path = [np.asarray(start, dtype=float)]
    if np.hypot(*(path[0] - goal)) <= tol:
        return "reached", np.array(path), 0
    for t in range(1, max_iters + 1):
        q = path[-1]
        f = field.force(q)
        norm = math.sqrt(f[0] * f[0] + f[1] * f[1])
        if not (norm > 0 and math.isfinite(norm)):
            return "local_minimum", np.array(path), t - 1
        new = q + (step / norm) * f
        along = q + np.linspace(0, 1, 2001)[:, None] * (new - q)
        inside = ~np.atleast_1d(cs.is_free(along))
        if inside.any() or not cs.is_free(new):  # the end when it is inside, else the first
            path.append(new if not cs.is_free(new) else along[np.argmax(inside)])
            return "collision", np.array(path), t
        path.append(new)
        if np.hypot(*(new - goal)) <= tol:
            return "reached", np.array(path), t
        if (
            t >= window
            and np.hypot(*(new - path[t - window])) < DEFAULT_MIN_PROGRESS * window * step
        ):
            return "local_minimum", np.array(path), t
    return "max_iterations", np.array(path), max_iters


def _against_the_oracle(field: PotentialField, start, step, max_iters, window) -> str:
    r = gradient_descent(field, start, step, max_iters, window=window)
    status, path, iterations = oracle_descent(field, start, step, max_iters, window)
    assert (r.status, r.iterations) == (status, iterations)
    if status == "collision":  # the oracle's sample is only near the first point inside
        np.testing.assert_allclose(r.path[:-1], path[:-1], rtol=0, atol=1e-12)
        cs = field.cspace  # the first occupied cell along the step, as the oracle's sample
        assert [int(k) for k in cs.cell_of(r.path[-1])] == [int(k) for k in cs.cell_of(path[-1])]
    else:
        np.testing.assert_allclose(r.path, path, rtol=0, atol=1e-12)
    # the many-starts loop ends each start where this one does, to the bit
    many, final = descent_outcomes(field, [start, start], step, max_iters, window=window)
    assert many.tolist() == [r.status] * 2
    np.testing.assert_array_equal(final, [r.path[-1]] * 2)
    return r.status


@pytest.mark.parametrize("seed", range(24))
def test_the_stop_rules_are_those_of_the_oracle(seed: int) -> None:
    # steps up to 4 cells long take the swept-cells test; 'sum' and 'max' both appear
    rng = np.random.default_rng(seed)
    field, start, _ = random_setup(seed)
    step = float(rng.choice([0.3, 0.9, 1.4, 2.5, 4.0])) * field.cspace.step
    window = int(rng.choice([1, 5, DEFAULT_WINDOW, 10**6]))
    _against_the_oracle(field, start, step, int(rng.choice([0, 7, 300])), window)


def test_the_oracle_meets_every_status_and_the_course_set_ups():
    from course_lib import scenarios

    seen = set()
    for s in (scenarios.DEFAULT, scenarios.LOCAL_MINIMUM):
        cs = s.cspace()
        for sc in (s, s.with_(aggregate="sum"), s.with_(eta=0.0)):
            seen.add(_against_the_oracle(sc.field(cs), sc.start_q(), sc.step, 400, DEFAULT_WINDOW))
    # a start within tol, a zero force, and too few steps
    cs = wall_grid()
    field = PotentialField(cs, goal=(5.5, 3.1), zeta=1.0, eta=0.05, rho0=0.6)
    for start, max_iters in (((5.5, 3.12), 10_000), ((0.3, 6.0), 80), ((2.0, 3.1), 10_000)):
        seen.add(_against_the_oracle(field, start, 0.05, max_iters, DEFAULT_WINDOW))
    flat = PotentialField(
        CSpace.from_occupancy(np.zeros((8, 8), bool)), (1.0, 1.0), zeta=0.0, eta=0.0, rho0=1.0
    )
    seen.add(_against_the_oracle(flat, (3.0, 3.0), 0.1, 10_000, DEFAULT_WINDOW))
    assert seen == set(STATUSES)
