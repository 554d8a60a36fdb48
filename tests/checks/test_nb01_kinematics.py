"""Checks of notebook 01 (course_lib/checks/nb01_kinematics.py): the model answer's wrong
neighbours of the catalogue, each failing with the hint that names its slip, the soundness
of the check's cases, and the slips of issue 20."""

from __future__ import annotations

import math

import numpy as np
import pytest
from helpers import (
    assert_catalogue_covers,
    assert_fails_naming_its_slip,
    forward_plus,
    forward_with,
    ik_elbow_down,
)

from course_lib import checks


def forward_notes_y_row(arm, alpha, beta):  # the notes' L1 in the y row
    return forward_with(arm, alpha, beta, l2y=arm.l1)


def forward_l1_for_l2(arm, alpha, beta):
    return forward_with(arm, alpha, beta, l2x=arm.l1, l2y=arm.l1)


def forward_no_base(arm, alpha, beta):
    return forward_with(arm, alpha, beta, base=False)


def forward_degrees(arm, alpha, beta):
    return forward_with(arm, alpha, beta, conv=np.radians)


def forward_library(arm, alpha, beta):
    return arm.forward(alpha, beta)


def forward_like_tip_by_hand(arm, alpha, beta):  # the worked example, stacked as it does
    x = arm.base[0] + arm.l1 * np.cos(alpha) + arm.l2 * np.cos(alpha - beta)
    y = arm.base[1] + arm.l1 * np.sin(alpha) + arm.l2 * np.sin(alpha - beta)
    elbow = np.array([arm.base[0] + arm.l1 * np.cos(alpha), arm.base[1] + arm.l1 * np.sin(alpha)])
    return elbow, np.array([x, y])


def forward_tip_only(arm, alpha, beta):
    return forward_with(arm, alpha, beta)[1]


def forward_no_return(arm, alpha, beta):
    forward_with(arm, alpha, beta)


def _d(arm, x, y):
    return math.hypot(x - arm.base[0], y - arm.base[1])


def reachable_outer_only(arm, x, y):
    return _d(arm, x, y) <= arm.l1 + arm.l2


def reachable_strict(arm, x, y):
    return abs(arm.l1 - arm.l2) < _d(arm, x, y) < arm.l1 + arm.l2


def reachable_strict_outer(arm, x, y):
    return abs(arm.l1 - arm.l2) <= _d(arm, x, y) < arm.l1 + arm.l2


def reachable_from_origin(arm, x, y):
    return abs(arm.l1 - arm.l2) <= math.hypot(x, y) <= arm.l1 + arm.l2


def reachable_squared(arm, x, y):
    d2 = (x - arm.base[0]) ** 2 + (y - arm.base[1]) ** 2
    return abs(arm.l1 - arm.l2) <= d2 <= arm.l1 + arm.l2


def reachable_no_abs(arm, x, y):
    return arm.l1 - arm.l2 <= _d(arm, x, y) <= arm.l1 + arm.l2


def _ik(arm, x, y, *, base=True, sign=1, l2_alpha=None, clamp=True, swap=False):
    l1, l2 = (arm.l2, arm.l1) if swap else (arm.l1, arm.l2)
    dx, dy = (x - arm.base[0], y - arm.base[1]) if base else (x, y)
    c = (dx * dx + dy * dy - l1**2 - l2**2) / (2 * l1 * l2)
    if clamp:
        c = min(1.0, max(-1.0, c))
    beta = math.atan2(math.sqrt(1 - c * c), c)
    la = l2 if l2_alpha is None else l2_alpha
    alpha = math.atan2(dy, dx) + sign * math.atan2(la * math.sin(beta), l1 + la * c)
    return alpha, beta


def ik_textbook(arm, x, y):  # beta counter-clockwise: alpha - atan2(...)
    return _ik(arm, x, y, sign=-1)


def ik_degrees(arm, x, y):
    return tuple(math.degrees(v) for v in _ik(arm, x, y))


def ik_no_base(arm, x, y):
    return _ik(arm, x, y, base=False, clamp=False)


def ik_l1_for_l2(arm, x, y):
    return _ik(arm, x, y, l2_alpha=arm.l1)


def ik_library(arm, x, y):
    return arm.inverse(x, y, elbow="up")


# name -> [(wrong answer, words its message must contain), ...]
WRONG: dict[str, list[tuple[object, str]]] = {
    "forward": [
        (forward_plus, "alpha - beta"),
        (forward_notes_y_row, "`L1` in the y row"),
        (forward_l1_for_l2, "Link 2's terms use l1"),
        (forward_no_base, "left out the base"),
        (forward_degrees, "already radians"),
        (forward_library, "calls `Arm.forward`"),
        (forward_like_tip_by_hand, "Yours is (2, M)"),
        (forward_tip_only, "Return both points"),
        (forward_no_return, "forget `return`"),
    ],
    "reachable": [
        (reachable_outer_only, "|l1 - l2|"),
        (reachable_strict, "on the two circles"),
        (reachable_strict_outer, "on the outer circle"),
        (reachable_from_origin, "from the base"),
        (reachable_squared, "squared distance"),
        (reachable_no_abs, "absolute value"),
    ],
    "ik_up": [
        (ik_elbow_down, "elbow-down"),
        (ik_textbook, "alpha + beta"),
        (ik_degrees, "radians, not degrees"),
        (ik_no_base, "subtract the base"),
        (ik_l1_for_l2, "both lengths"),
        (ik_library, "calls `Arm.inverse`"),
    ],
}
CATALOGUE = [(name, k) for name in WRONG for k in range(len(WRONG[name]))]


def test_the_catalogue_covers_every_exercise_with_five_distinct_wrong_answers():
    assert_catalogue_covers("01_kinematics", WRONG)


@pytest.mark.parametrize(("name", "k"), CATALOGUE)
def test_a_wrong_answer_fails_with_the_hint_naming_its_slip(name, k):
    assert_fails_naming_its_slip(name, *WRONG[name][k])


def test_reachable_hint_follows_the_answers_not_one_case():
    # squared distance and "from the origin" both fail the first case; only the squared
    # slip explains all the answers of the squared answer, and vice versa
    r1 = checks.check_reachable(reachable_squared)
    r2 = checks.check_reachable(reachable_from_origin)
    assert "squared" in r1.message and "origin" not in r1.message
    assert "origin" in r2.message and "squared" not in r2.message


# --------------------------------------------------------------------------------------
# The slips of issue 20
# --------------------------------------------------------------------------------------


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
    result = checks.check_ik_up(ik_up_unclamped)
    assert result.state == "failed"
    assert "edge of the reach" in result.message and "clamp" in result.message


def test_forward_that_changes_its_input_fails(models):
    result = checks.check_forward(forward_in_place)
    assert result.state == "failed" and "wrote into one of its inputs" in result.message
