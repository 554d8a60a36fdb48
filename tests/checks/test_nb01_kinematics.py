"""Checks of notebook 01 (course_lib/checks/nb01_kinematics.py): the slips added for
issue 20, beside the catalogue's."""

from __future__ import annotations

import math

import numpy as np

from course_lib import checks
from course_lib.checks.nb01_kinematics import _apart, _frozen


def ik_up_unclamped(arm, x, y):  # right inside the annulus, a domain error on its edge
    dx, dy = x - arm.base[0], y - arm.base[1]
    c = (dx * dx + dy * dy - arm.l1**2 - arm.l2**2) / (2 * arm.l1 * arm.l2)
    beta = math.atan2(math.sqrt(1 - c * c), c)
    return math.atan2(dy, dx) + math.atan2(arm.l2 * math.sin(beta), arm.l1 + arm.l2 * c), beta


def forward_in_place(arm, alpha, beta):
    elbow = np.asarray(arm.base) + arm.l1 * np.stack([np.cos(alpha), np.sin(alpha)], -1)
    alpha -= beta  # reuses the caller's array
    return elbow, elbow + arm.l2 * np.stack([np.cos(alpha), np.sin(alpha)], -1)


def test_ik_up_without_a_clamp_fails_on_the_edge_of_the_reach(models):
    assert checks.check_ik_up(models["ik_up"]).passed
    result = checks.check_ik_up(ik_up_unclamped)
    assert result.state == "failed"
    assert "edge of the reach" in result.message and "clamp" in result.message


def test_forward_that_changes_its_input_fails(models):
    assert checks.check_forward(models["forward"]).passed
    result = checks.check_forward(forward_in_place)
    assert result.state == "failed" and "read-only" in result.message


def test_apart_prints_numbers_that_differ_differently():
    said, want = _apart(109.94, 109.9)
    assert said != want
    assert _apart(1.0, 2.0) == ("1", "2")
    assert not _frozen(np.zeros(3)).flags.writeable
