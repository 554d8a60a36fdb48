"""The named set-ups: what api.md promises about them, and that they do what they are for."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from course_lib import Arm, Workspace, build_cspace, first_collision, wavefront_path
from course_lib.potential import PotentialField
from course_lib.scenarios import (
    ALL,
    DEFAULT,
    LOCAL_MINIMUM,
    PATH_1,
    PATH_2,
    PATH_3,
    WORKSPACE,
    Scenario,
)

PATHS = {"PATH_1": PATH_1, "PATH_2": PATH_2, "PATH_3": PATH_3}


def test_the_paths_are_the_course_notes_set_ups() -> None:
    spec = {
        "PATH_1": (35, (20, 70), (60, 40)),
        "PATH_2": (40, (30, 80), (60, 40)),
        "PATH_3": (40, (30, 80), (50, 40)),
    }
    for name, (length, start, goal) in spec.items():
        sc = PATHS[name]
        assert (sc.arm.l1, sc.arm.l2) == (length, length)
        assert sc.start == start and sc.goal == goal


def test_one_workspace_and_base_for_all() -> None:
    assert set(ALL) == {"DEFAULT", "PATH_1", "PATH_2", "PATH_3", "LOCAL_MINIMUM"}
    bases = {sc.arm.base for sc in ALL.values()}
    assert len(bases) == 1 and bases != {(0.0, 0.0)}  # the base is off the origin
    assert all(sc.workspace == WORKSPACE for sc in ALL.values())
    assert WORKSPACE.bounds == (0.0, 100.0, 0.0, 100.0)
    assert len(WORKSPACE.obstacles) == 1
    assert DEFAULT is ALL["DEFAULT"] and LOCAL_MINIMUM is ALL["LOCAL_MINIMUM"]


@pytest.mark.parametrize("name", sorted(ALL))
def test_start_and_goal_configurations(name: str) -> None:
    sc = ALL[name]
    cs = sc.cspace()
    for point, q, elbow in (
        (sc.start, sc.start_q(), sc.start_elbow),
        (sc.goal, sc.goal_q(), sc.goal_elbow),
    ):
        assert isinstance(q, np.ndarray) and q.shape == (2,)
        _, tip = sc.arm.forward(*q)
        np.testing.assert_allclose(tip, point, atol=1e-9)
        assert (np.sin(q[1]) >= 0) == (elbow == "up") or abs(np.sin(q[1])) < 1e-12
        assert cs.is_free(q), f"{name}: {point} ({elbow}) is in an occupied cell"


@pytest.mark.parametrize("name", sorted(PATHS))
def test_descent_reaches_the_goal_on_the_paths(name: str) -> None:
    sc = PATHS[name]
    r = sc.descend()
    assert r.status == "reached"
    assert np.linalg.norm(r.path[-1] - sc.goal_q()) <= sc.step
    assert np.all(sc.cspace().is_free(r.path))
    # re-checked densely with the exact collision test, between the grid samples too
    assert first_collision(sc.arm, sc.workspace, r.path) is None
    # the obstacle matters: the path comes within rho0 of the disc's C-space image
    bare = build_cspace(sc.arm, dataclasses.replace(sc.workspace, obstacles=()), sc.resolution_deg)
    image = sc.cspace().occupied & ~bare.occupied
    cs = sc.cspace()
    ii, jj = np.nonzero(image)
    pts = np.stack([cs.alphas[ii], cs.betas[jj]], axis=-1)
    d = np.linalg.norm(r.path[:, None, :] - pts[None, :, :], axis=-1)
    assert d.min() < sc.rho0


def test_local_minimum_traps_descent_but_not_the_wavefront() -> None:
    sc = LOCAL_MINIMUM
    r = sc.descend()
    assert r.status == "local_minimum"
    assert np.all(sc.cspace().is_free(r.path))
    assert np.linalg.norm(r.path[-1] - sc.goal_q()) > 10 * sc.step  # nowhere near the goal
    w = wavefront_path(sc.cspace(), sc.start_q(), sc.goal_q())
    assert w.status == "reached"
    assert first_collision(sc.arm, sc.workspace, w.path) is None


@pytest.mark.parametrize("aggregate", ["max", "sum"])
@pytest.mark.parametrize(("eta", "rho0", "step_deg"), [(0.005, 0.25, 2.0), (0.02, 0.4, 0.5)])
def test_outcomes_survive_nearby_gains(
    aggregate: str, eta: float, rho0: float, step_deg: float
) -> None:
    changes = {"eta": eta, "rho0": rho0, "step": np.radians(step_deg), "aggregate": aggregate}
    for sc in PATHS.values():
        assert sc.with_(**changes).descend().status == "reached"
    if aggregate == "max":
        assert LOCAL_MINIMUM.with_(**changes).descend().status == "local_minimum"


def test_cspace_is_cached_and_equals_a_fresh_build() -> None:
    cs = PATH_2.cspace()
    assert PATH_2.cspace() is cs
    assert PATH_3.cspace() is cs  # same arm, workspace and resolution
    fresh = build_cspace(PATH_2.arm, PATH_2.workspace, PATH_2.resolution_deg)
    np.testing.assert_array_equal(cs.occupied, fresh.occupied)
    assert cs.occupied.shape == (180, 180)


def test_field_uses_the_scenario() -> None:
    f = PATH_1.field()
    assert isinstance(f, PotentialField)
    np.testing.assert_allclose(f.goal, PATH_1.goal_q())
    assert (f.zeta, f.eta, f.rho0, f.aggregate) == (PATH_1.zeta, PATH_1.eta, PATH_1.rho0, "max")
    assert PATH_1.field() is f  # cached: its grid() is computed once
    own = build_cspace(PATH_1.arm, PATH_1.workspace, PATH_1.resolution_deg)  # equal, not cached
    assert PATH_1.field(own).cspace is own


@pytest.mark.parametrize(
    ("other", "what"),
    [
        (PATH_1.with_(resolution_deg=5), "grid"),  # before: accepted without a word
        (PATH_2, "arm"),
        (PATH_1.with_(workspace=Workspace()), "workspace"),
    ],
)
def test_field_refuses_another_scenarios_cspace(other, what) -> None:
    with pytest.raises(ValueError, match=f"not this scenario's C-space: its {what}"):
        PATH_1.field(other.cspace())
    with pytest.raises(ValueError, match="not this scenario's"):
        PATH_1.descend(other.cspace())


def test_field_refuses_what_is_not_a_cspace() -> None:
    with pytest.raises(TypeError, match="cspace must be a CSpace"):
        PATH_1.field(np.zeros((180, 180), dtype=bool))


def test_what_a_scenario_caches_is_read_only_for_good() -> None:
    # before: a student's `a = cs.alphas; a *= 180 / np.pi` turned every later plan to degrees
    cs = PATH_1.cspace()
    field = PATH_1.field()
    for arr in (cs.alphas, cs.betas, cs.occupied, field.goal, *field.grid(), field.obstacle_points):
        with pytest.raises(ValueError, match="read-only"):
            arr *= 2 if arr.dtype != bool else True
        with pytest.raises(ValueError):
            arr.flags.writeable = True
    assert PATH_1.cspace() is cs and np.allclose(np.diff(cs.alphas), np.radians(2))
    assert PATH_1.with_(eta=0.02).descend().status == "reached"


def test_with_and_validation() -> None:
    sc = PATH_1.with_(goal_elbow="down", eta=0.5)
    assert (sc.goal_elbow, sc.eta, PATH_1.eta) == ("down", 0.5, 0.01)
    with pytest.raises(dataclasses.FrozenInstanceError):
        sc.eta = 1.0  # type: ignore[misc]
    bad = [
        {"start_elbow": "sideways"},
        {"rho0": 0.0},
        {"step": -1.0},
        {"zeta": float("nan")},
        {"resolution_deg": 0.0},
        {"aggregate": "mean"},
        {"start": (1.0,)},
        {"goal": (1.0, float("inf"))},
    ]
    for changes in bad:
        with pytest.raises(ValueError, match=next(iter(changes))):
            PATH_1.with_(**changes)
    wrong_type = [
        {"arm": "arm"},
        {"workspace": None},
        {"start": None},
        {"goal_elbow": True},
        {"eta": "0.5"},
        {"aggregate": None},
        {"resolution_deg": "2"},
    ]
    for changes in wrong_type:
        with pytest.raises(TypeError, match=next(iter(changes))):
            PATH_1.with_(**changes)


def test_an_unreachable_target_raises_on_use() -> None:
    sc = Scenario(Arm(10, 10, base=(50, 10)), WORKSPACE, start=(90, 90), goal=(55, 15))
    with pytest.raises(ValueError, match="reaches"):
        sc.start_q()
