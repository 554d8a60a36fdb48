"""Checks of notebook 07 (course_lib/checks/nb07_comparing_planners.py): a lying str, the
default substeps, and numbers printed so that they differ."""

from __future__ import annotations

import numpy as np

from course_lib import checks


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
    assert checks.check_better_planner(models["better_planner"]).passed
    result = checks.check_better_planner(better_planner_agreeable)
    assert result.state == "failed" and "returned 'neither'" in result.message


def test_the_default_substeps_is_judged_without_passing_it(models):
    assert checks.check_path_length_workspace(models["path_length_workspace"]).passed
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
