"""Checks of notebook 07 (course_lib/checks/nb07_comparing_planners.py): the model answer's wrong
neighbours of the catalogue, each failing with the hint that names its slip, the soundness
of the check's cases, and the slips of issue 20."""

from __future__ import annotations

import math

import numpy as np
import pytest
from helpers import (
    MODELS,
    arm_collides_link1,
    assert_catalogue_covers,
    assert_fails_naming_its_slip,
    forward_plus,
)

from course_lib import checks, scenarios
from course_lib.checks import common
from course_lib.checks import nb07_comparing_planners as nb07
from course_lib.geometry import Rectangle, Workspace
from course_lib.kinematics import Arm
from course_lib.wavefront import wavefront_path

TWO_PI = 2 * np.pi


def _wrapped(path):
    return (np.diff(path, axis=0) + np.pi) % TWO_PI - np.pi


def joint_length_deg(path):  # the notebook's worked example, verbatim
    d = np.degrees(np.diff(path, axis=0))
    d = (d + 180) % 360 - 180
    return float(np.hypot(d[:, 0], d[:, 1]).sum())


def path_length_joint_euclidean(path):
    return float(np.hypot(*_wrapped(path).T).sum())


def path_length_joint_no_wrap(path):
    return np.abs(np.diff(path, axis=0)).sum(axis=0)


def path_length_joint_signed(path):
    return _wrapped(path).sum(axis=0)


def path_length_joint_positive_wrap(path):
    return (np.diff(path, axis=0) % TWO_PI).sum(axis=0)


def path_length_joint_degrees(path):
    return np.degrees(np.abs(_wrapped(path)).sum(axis=0))


def tip_travel(arm, path, substeps=1):  # the notebook's worked example (substeps ignored)
    tips = arm.forward(path[:, 0], path[:, 1])[1]
    return float(np.linalg.norm(np.diff(tips, axis=0), axis=1).sum())


def _fine(path, substeps, wrap=True):
    d = _wrapped(path) if wrap else np.diff(path, axis=0)
    t = np.arange(substeps) / substeps
    fine = (path[:-1, None, :] + t[None, :, None] * d[:, None, :]).reshape(-1, 2)
    return np.concatenate([fine, path[-1:]])


def path_length_workspace_long_way(arm, path, substeps=1):
    return tip_travel(arm, _fine(path, substeps, wrap=False))


def path_length_workspace_elbow(arm, path, substeps=1):
    fine = _fine(path, substeps)
    elbows = arm.forward(fine[:, 0], fine[:, 1])[0]
    return float(np.linalg.norm(np.diff(elbows, axis=0), axis=1).sum())


def path_length_workspace_joint(arm, path, substeps=1):
    return path_length_joint_euclidean(path)


def path_length_workspace_plus(arm, path, substeps=1):  # own kinematics, alpha + beta
    fine = _fine(path, substeps)
    tips = forward_plus(arm, fine[:, 0], fine[:, 1])[1]
    return float(np.linalg.norm(np.diff(tips, axis=0), axis=1).sum())


def _runs(scenario):
    cs = scenario.cspace()
    return {
        "descent": scenario.descend(cs),
        "wavefront": wavefront_path(cs, scenario.start_q(), scenario.goal_q()),
    }


def better_planner_always_descent(scenario):
    return "descent"


def better_planner_always_wavefront(scenario):
    return "wavefront"


def better_planner_never_neither(scenario):
    runs = _runs(scenario)
    lengths = {k: tip_travel(scenario.arm, r.path) for k, r in runs.items() if r.reached}
    return min(lengths, key=lengths.get) if lengths else "wavefront"


def better_planner_longer(scenario):
    runs = _runs(scenario)
    lengths = {k: tip_travel(scenario.arm, r.path) for k, r in runs.items() if r.reached}
    return max(lengths, key=lengths.get) if lengths else "neither"


def better_planner_array(scenario):
    return np.array(["descent"])


def better_planner_typo(scenario):
    return "wave-front"


# name -> [(wrong answer, words its message must contain), ...]
WRONG: dict[str, list[tuple[object, str]]] = {
    "path_length_joint": [
        (joint_length_deg, "one number"),
        (path_length_joint_euclidean, "one number"),
        (path_length_joint_no_wrap, "jump across 0/360°"),
        (path_length_joint_signed, "back and forth"),
        (path_length_joint_positive_wrap, "not [0, 2*pi)"),
        (path_length_joint_degrees, "Stay in radians"),
    ],
    "path_length_workspace": [
        (tip_travel, "chord length"),
        (path_length_workspace_long_way, "the long way round"),
        (path_length_workspace_elbow, "the elbow's path"),
        (path_length_workspace_joint, "joint-space length"),
        (path_length_workspace_plus, "alpha - beta"),
    ],
    "better_planner": [
        (better_planner_always_descent, "'local_minimum'"),
        (better_planner_always_wavefront, "expected 'descent'"),
        (better_planner_never_neither, "expected 'neither'"),
        (better_planner_longer, "expected 'descent'"),
        (better_planner_array, "expected one of the strings"),
        (better_planner_typo, "expected one of the strings"),
    ],
}
CATALOGUE = [(name, k) for name in WRONG for k in range(len(WRONG[name]))]


def test_the_catalogue_covers_every_exercise_with_five_distinct_wrong_answers():
    assert_catalogue_covers("07_comparing_planners", WRONG)


@pytest.mark.parametrize(("name", "k"), CATALOGUE)
def test_a_wrong_answer_fails_with_the_hint_naming_its_slip(name, k):
    assert_fails_naming_its_slip(name, *WRONG[name][k])


def test_better_planner_and_cspace_checks_follow_the_instructors_set_ups():
    always = better_planner_always_descent
    # on the instructor's set-ups the descent wins, but the unseen set-up no planner solves
    # is judged as well: a constant answer fails (it passed, judged on these two only)
    r = checks.check_better_planner(always, scenarios=(scenarios.PATH_1, scenarios.PATH_3))
    assert r.state == "failed" and "a post splits the C-space" in r.message
    assert checks.check_better_planner(
        MODELS["better_planner"], scenarios=(scenarios.PATH_1, scenarios.PATH_3)
    ).passed
    r = checks.check_better_planner(always, scenarios=(scenarios.PATH_2.with_(goal_elbow="down"),))
    assert r.state == "failed" and "For the set-up 1 " in r.message
    r = checks.check_better_planner(always, scenarios=(scenarios.LOCAL_MINIMUM,))
    assert "For scenarios.LOCAL_MINIMUM" in r.message
    arm, ws = Arm(30, 30, base=(50, 20)), Workspace(obstacles=[Rectangle(20, 40, 50, 70)])
    assert checks.check_arm_collides(MODELS["arm_collides"], arm=arm, workspace=ws).passed
    r = checks.check_arm_collides(arm_collides_link1, arm=arm, workspace=ws)
    assert "Arm(30, 30, base=(50, 20))" in r.message
    assert checks.check_coarse_cspace(MODELS["coarse_cspace"], arm=arm, workspace=ws).passed


def test_no_constant_answer_passes_better_planner():
    for answer in ("descent", "wavefront", "neither"):
        assert not checks.check_better_planner(lambda s, a=answer: a).passed


def course_setups() -> dict[str, scenarios.Scenario]:
    """Notebook 07's ``SETUPS``: name -> Scenario."""
    return {n: scenarios.ALL[n] for n in ("PATH_1", "PATH_2", "PATH_3", "LOCAL_MINIMUM")}


@pytest.mark.parametrize(
    "given",
    [
        course_setups(),
        {"PATH_1": scenarios.PATH_1},
        {"mine": scenarios.PATH_1.with_(arm=Arm(38, 32, base=(50, 10)))},
        [scenarios.LOCAL_MINIMUM],
    ],
    ids=["07's SETUPS", "one", "an instructor's own", "a list"],
)
def test_no_constant_answer_passes_better_planner_on_a_notebooks_set_ups(given):
    """Given set-ups, the check still adds its unseen ones (it judged the given only, so
    "descent" passed on {"PATH_1": ...}, and "wavefront" on [LOCAL_MINIMUM])."""
    for answer in ("descent", "wavefront", "neither"):
        r = checks.check_better_planner(lambda s, a=answer: a, scenarios=given)
        assert r.state == "failed", (answer, r.message)
    assert checks.check_better_planner(MODELS["better_planner"], scenarios=given).passed


def test_better_planner_judges_a_mapping_by_its_names_and_each_set_up_once():
    always = better_planner_always_descent
    mine = scenarios.PATH_2.with_(goal_elbow="down")
    r = checks.check_better_planner(always, scenarios={"mine": mine})
    assert r.state == "failed" and r.message.startswith("For the set-up 'mine' "), r.message
    r = checks.check_better_planner(MODELS["better_planner"], scenarios=course_setups())
    # the four, and of the unseen two only the walled-in one: PATH_3 is among them already
    assert r.passed and "all 5 set-ups" in r.message, r.message
    r = checks.check_better_planner(MODELS["better_planner"])  # the default: as before
    assert r.passed and "all 4 set-ups" in r.message, r.message


@pytest.mark.parametrize("bad", [3, "PATH_1", ["PATH_1"], {"PATH_1": "PATH_1"}])
def test_better_planner_refuses_set_ups_that_are_not_scenarios(bad):
    r = checks.check_better_planner(MODELS["better_planner"], scenarios=bad)
    assert r.state != "passed" and "scenarios must" in r.message, r.message


def test_tip_length_reference_tends_to_the_arc_and_is_a_chord_sum_at_one_substep():
    arm = Arm(35, 35, base=(50, 10))
    quarter = common.line((0.0, 0.0), (1, 0), 1, np.pi / 2)  # alpha 0 -> 90 deg, beta 0
    chord = nb07._tip_length(arm, quarter)
    assert math.isclose(chord, 70 * math.sqrt(2))
    fine = nb07._tip_length(arm, quarter, 2000)
    assert math.isclose(fine, 70 * math.pi / 2, rel_tol=1e-6)  # the quarter circle
    # across the seam: 6.2 -> 0.05 rad is a short turn, the long way would be far longer
    seam = np.array([[6.2, 0.0], [0.05, 0.0]])
    assert nb07._tip_length(arm, seam, 50) < 70 * 0.14


def test_joint_travel_reference_against_a_loop():
    rng = np.random.default_rng(3)
    path = np.mod(np.cumsum(rng.normal(scale=1.0, size=(40, 2)), axis=0), 2 * np.pi)
    total = np.zeros(2)
    for a, b in zip(path[:-1], path[1:]):
        for k in range(2):
            d = b[k] - a[k]
            while d >= math.pi:
                d -= 2 * math.pi
            while d < -math.pi:
                d += 2 * math.pi
            total[k] += abs(d)
    assert np.allclose(nb07._joint_travel(path), total)


def test_better_planner_hidden_set_ups_have_the_verdicts_they_are_there_for():
    assert nb07._planner_verdict(nb07._open_room())[0] == "descent"
    assert nb07._planner_verdict(nb07._walled_in())[0] == "neither"
    assert nb07._planner_verdict(scenarios.LOCAL_MINIMUM)[0] == "wavefront"


# --------------------------------------------------------------------------------------
# The slips of issue 20
# --------------------------------------------------------------------------------------


class Agreeable(str):
    def __eq__(self, other):
        return True

    def __ne__(self, other):
        return False

    __hash__ = str.__hash__


def better_planner_agreeable(scenario):
    return Agreeable("neither")


def path_length_workspace_default_two(arm, path, substeps=2):
    d = (np.diff(path, axis=0) + np.pi) % (2 * np.pi) - np.pi
    t = np.arange(substeps) / substeps
    fine = (path[:-1, None, :] + t[None, :, None] * d[:, None, :]).reshape(-1, 2)
    fine = np.concatenate([fine, path[-1:]])
    tips = arm.forward(fine[:, 0], fine[:, 1])[1]
    return float(np.linalg.norm(np.diff(tips, axis=0), axis=1).sum())


def test_a_str_subclass_that_agrees_with_everything_fails(models):
    result = checks.check_better_planner(better_planner_agreeable)
    assert result.state == "failed" and "returned 'neither'" in result.message


def test_the_default_substeps_is_judged_without_passing_it(models):
    result = checks.check_path_length_workspace(path_length_workspace_default_two)
    assert result.state == "failed" and "substeps not passed" in result.message


def test_close_numbers_print_apart(models):
    model = models["path_length_workspace"]

    def a_little_long(arm, path, substeps=1):
        return model(arm, path, substeps) * (1 + 1e-5)

    result = checks.check_path_length_workspace(a_little_long)
    said = result.message.split("returned ")[1].split(";")[0]
    travels = result.message.split("travels ")[1].split(" units")[0]
    assert said != travels, result.message
