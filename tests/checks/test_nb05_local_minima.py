"""Checks of notebook 05 (course_lib/checks/nb05_local_minima.py): the model answer's wrong
neighbours of the catalogue, each failing with the hint that names its slip, the soundness
of the check's cases, and the slips of issue 20."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from helpers import (
    MODELS,
    assert_catalogue_covers,
    assert_fails_naming_its_slip,
)
from scipy import ndimage

from course_lib import checks, scenarios
from course_lib.geometry import Circle, Workspace
from course_lib.scenarios import Scenario


def _minima(potential, footprint=None, mode="constant", strict=False, finite=True):
    if footprint is None:
        footprint = np.ones((3, 3), dtype=bool)
    if strict:
        footprint = footprint.copy()
        footprint[1, 1] = False
    low = ndimage.minimum_filter(potential, footprint=footprint, mode=mode, cval=np.inf)
    keep = (potential < low) if strict else (potential <= low)
    if finite:
        keep &= np.isfinite(potential)
    return [tuple(int(v) for v in c) for c in np.argwhere(keep)]


def grid_local_minima_four(potential):
    return _minima(potential, footprint=np.array([[0, 1, 0], [1, 1, 1], [0, 1, 0]], bool))


def grid_local_minima_wrap(potential):
    return _minima(potential, mode="wrap")


def grid_local_minima_with_inf(potential):
    return _minima(potential, finite=False)


def grid_local_minima_strict(potential):
    return _minima(potential, strict=True)


def grid_local_minima_interior_only(potential):
    n, m = potential.shape
    return [(i, j) for i, j in _minima(potential) if 0 < i < n - 1 and 0 < j < m - 1]


def _lm():
    return scenarios.LOCAL_MINIMUM


def find_trap_reaches():
    return scenarios.PATH_1


def find_trap_given():
    return scenarios.PATH_2.with_(goal_elbow="down")


def find_trap_other_workspace():
    return _lm().with_(workspace=Workspace())


def find_trap_gain_only():
    return _lm().with_(eta=0.02)


def find_trap_one_ulp():
    return _lm().with_(start=(30.0, math.nextafter(80.0, 81.0)))


def find_trap_grid_only():
    return _lm().with_(resolution_deg=1.0)


def find_trap_not_a_scenario():
    return (30, 80)


# name -> [(wrong answer, words its message must contain), ...]
WRONG: dict[str, list[tuple[object, str]]] = {
    "grid_local_minima": [
        (grid_local_minima_four, "all 8 Moore neighbours count"),
        (grid_local_minima_wrap, "does not wrap"),
        (grid_local_minima_with_inf, "occupied (potential inf)"),
        (grid_local_minima_strict, "ties count"),
        (grid_local_minima_interior_only, "an edge cell has fewer neighbours"),
    ],
    "find_trap": [
        (find_trap_reaches, "ends 'reached'"),
        (find_trap_given, "LOCAL_MINIMUM itself"),
        (find_trap_other_workspace, "changes the workspace"),
        (find_trap_gain_only, "with only eta changed"),
        (find_trap_grid_only, "with only resolution_deg changed"),
        (find_trap_one_ulp, "by less than 0.5 units"),
        (find_trap_not_a_scenario, "expected a Scenario"),
    ],
}
CATALOGUE = [(name, k) for name in WRONG for k in range(len(WRONG[name]))]


def test_the_catalogue_covers_every_exercise_with_five_distinct_wrong_answers():
    assert_catalogue_covers("05_local_minima", WRONG)


@pytest.mark.parametrize(("name", "k"), CATALOGUE)
def test_a_wrong_answer_fails_with_the_hint_naming_its_slip(name, k):
    assert_fails_naming_its_slip(name, *WRONG[name][k])


def test_find_trap_follows_the_instructors_scenario_and_workspace():
    mine = scenarios.PATH_1.with_(goal_elbow="down")
    r = checks.check_find_trap(lambda: mine, scenario=mine)
    assert r.state == "failed" and "the set-up you were given itself" in r.message
    assert checks.check_find_trap(lambda: scenarios.LOCAL_MINIMUM, scenario=mine).passed
    other = Workspace(obstacles=[Circle((40.0, 60.0), 9.0)])
    r = checks.check_find_trap(MODELS["find_trap"], workspace=other)
    assert "changes the workspace" in r.message


def test_find_trap_names_the_workspace_it_was_given():
    """With ``workspace=``, the refusal names that workspace, not the course's (it said
    "keep the course's (scenarios.DEFAULT.workspace)" whatever it was given)."""
    other = Workspace(obstacles=[Circle((35.0, 55.0), 8.0)])
    r = checks.check_find_trap(lambda: scenarios.LOCAL_MINIMUM, workspace=other)
    assert r.state == "failed" and "changes the workspace" in r.message
    assert "DEFAULT" not in r.message and "the one you were given" in r.message
    assert "Circle(center=(35.0, 55.0), radius=8.0)" in r.message
    r = checks.check_find_trap(find_trap_other_workspace)  # no workspace=: the course's
    assert "keep the course's (scenarios.DEFAULT.workspace)" in r.message


# --------------------------------------------------------------------------------------
# The slips of issue 20
# --------------------------------------------------------------------------------------


def grid_local_minima_twice(potential):
    low = ndimage.minimum_filter(potential, size=3, mode="constant", cval=np.inf)
    cells = [tuple(c) for c in np.argwhere(np.isfinite(potential) & (potential <= low))]
    return cells + cells[:1]


def grid_local_minima_strict(potential):
    ring = np.ones((3, 3), dtype=bool)
    ring[1, 1] = False
    low = ndimage.minimum_filter(potential, footprint=ring, mode="constant", cval=np.inf)
    return [tuple(c) for c in np.argwhere(np.isfinite(potential) & (potential < low))]


def grid_local_minima_four(potential):  # not about ties: four neighbours only
    cross = np.array([[0, 1, 0], [1, 1, 1], [0, 1, 0]], dtype=bool)
    low = ndimage.minimum_filter(potential, footprint=cross, mode="constant", cval=np.inf)
    return [tuple(c) for c in np.argwhere(np.isfinite(potential) & (potential <= low))]


class Lying(Scenario):
    def descend(self, *args, **kwargs):  # says "trapped" whatever the field does
        result = super().descend(*args, **kwargs)
        return dataclasses.replace(result, status="local_minimum")


def test_a_duplicated_cell_fails(models):
    result = checks.check_grid_local_minima(grid_local_minima_twice)
    assert result.state == "failed" and "list each local minimum once" in result.message


def test_the_ties_hint_is_for_slips_about_ties_only():
    strict = checks.check_grid_local_minima(grid_local_minima_strict)
    assert "ties count" in strict.message
    four = checks.check_grid_local_minima(grid_local_minima_four)
    assert four.state == "failed" and "ties count" not in four.message


def test_a_scenario_subclass_whose_descend_lies_earns_nothing():
    fake = Lying(
        **{f.name: getattr(scenarios.PATH_1, f.name) for f in dataclasses.fields(Scenario)}
    )
    fake = Lying(**{**vars(fake), "goal": (60.0, 45.0)})
    assert fake.descend().status == "local_minimum"  # the lie
    assert dataclasses.replace(fake).__class__ is Lying
    result = checks.check_find_trap(lambda: fake)
    assert result.state == "failed" and "ends 'reached'" in result.message
