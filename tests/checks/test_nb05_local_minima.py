"""Checks of notebook 05 (course_lib/checks/nb05_local_minima.py): duplicated cells, the
ties hint only for a slip about ties, and a returned Scenario judged by its fields."""

from __future__ import annotations

import dataclasses

import numpy as np
from scipy import ndimage

from course_lib import checks, scenarios
from course_lib.scenarios import Scenario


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
    assert checks.check_grid_local_minima(models["grid_local_minima"]).passed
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
