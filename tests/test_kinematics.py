"""Kinematics: round trips, branch signs, the annulus boundary, bad input."""

import math

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from course_lib import Arm, UnreachableError

lengths = st.floats(0.5, 60.0)
coords = st.floats(-100.0, 100.0)
angles = st.floats(0.0, 2 * math.pi, exclude_max=True)


def tip_by_hand(l1, l2, base, a, b):
    """The course's forward kinematics written out, one configuration at a time."""
    ex = base[0] + l1 * math.cos(a)
    ey = base[1] + l1 * math.sin(a)
    return ex + l2 * math.cos(a - b), ey + l2 * math.sin(a - b)


@given(lengths, lengths, coords, coords, angles, angles)
def test_forward_matches_the_formula(l1, l2, bx, by, a, b):
    arm = Arm(l1, l2, base=(bx, by))
    elbow, tip = arm.forward(a, b)
    assert elbow == pytest.approx([bx + l1 * math.cos(a), by + l1 * math.sin(a)], abs=1e-9)
    assert tip == pytest.approx(tip_by_hand(l1, l2, (bx, by), a, b), abs=1e-9)


def test_forward_broadcasts():
    arm = Arm(3, 2, base=(1, -1))
    a = np.linspace(0, 6, 12).reshape(3, 4)
    b = np.linspace(-1, 1, 4)
    elbow, tip = arm.forward(a, b)
    assert elbow.shape == tip.shape == (3, 4, 2)
    for idx in np.ndindex(3, 4):
        assert tip[idx] == pytest.approx(tip_by_hand(3, 2, (1, -1), a[idx], b[idx[1]]))


@settings(max_examples=300)
@given(
    lengths, lengths, coords, coords, angles, st.floats(0.0, 1.0), st.sampled_from(["up", "down"])
)
def test_inverse_round_trips_on_both_branches(l1, l2, bx, by, theta, s, branch):
    arm = Arm(l1, l2, base=(bx, by))
    inner, outer = abs(l1 - l2), l1 + l2
    d = inner + s * (outer - inner)
    x, y = bx + d * math.cos(theta), by + d * math.sin(theta)
    alpha, beta = arm.inverse(x, y, elbow=branch)
    assert 0 <= alpha < 2 * math.pi and 0 <= beta < 2 * math.pi
    _, tip = arm.forward(alpha, beta)
    assert tip == pytest.approx([x, y], abs=1e-6 * (1 + outer))
    sb = math.sin(beta)
    if branch == "up":
        assert sb >= -1e-12
    else:
        assert sb <= 1e-12


@given(lengths, lengths, angles, st.floats(0.05, 0.95))
def test_up_elbow_is_on_the_counter_clockwise_side(l1, l2, theta, s):
    arm = Arm(l1, l2)
    inner, outer = abs(l1 - l2), l1 + l2
    assume(outer - inner > 1e-3)
    d = inner + s * (outer - inner)
    target = np.array([d * math.cos(theta), d * math.sin(theta)])
    for branch, sign in (("up", 1), ("down", -1)):
        elbow, _ = arm.forward(*arm.inverse(*target, elbow=branch))
        cross = target[0] * elbow[1] - target[1] * elbow[0]  # base -> target x base -> elbow
        assert sign * cross >= -1e-9 * outer * outer


def test_inverse_vectorised_matches_scalar_calls():
    arm = Arm(35, 35, base=(50, 10))
    rng = np.random.default_rng(0)
    th = rng.uniform(0, 2 * np.pi, 50)
    d = rng.uniform(1, 70, 50)
    x, y = 50 + d * np.cos(th), 10 + d * np.sin(th)
    a, b = arm.inverse(x, y, elbow="down")
    for k in range(50):
        ak, bk = arm.inverse(x[k], y[k], elbow="down")
        assert (a[k], b[k]) == pytest.approx((ak, bk))


@pytest.mark.parametrize("d", [81.0, 100.0, 15.0, 0.0])
def test_unreachable_targets_raise_with_distance_and_range(d):
    arm = Arm(50, 30)  # reaches 20..80
    with pytest.raises(UnreachableError) as info:
        arm.inverse(d, 0.0)
    msg = str(info.value)
    assert f"{d:.4g}" in msg and "20" in msg and "80" in msg
    assert isinstance(info.value, ValueError)


def test_one_unreachable_target_in_an_array_raises():
    arm = Arm(50, 30)
    with pytest.raises(UnreachableError):
        arm.inverse([30.0, 90.0], [0.0, 0.0])


@pytest.mark.parametrize(
    "l1,l2,d", [(50, 30, 80), (50, 30, 20), (30, 50, 20), (40, 40, 0), (40, 40, 80)]
)
def test_on_the_boundary_both_branches_agree_and_are_finite(l1, l2, d):
    arm = Arm(l1, l2, base=(5, 5))
    for theta in np.linspace(0, 2 * np.pi, 7, endpoint=False):
        x, y = 5 + d * np.cos(theta), 5 + d * np.sin(theta)
        up = np.array(arm.inverse(x, y, "up"))
        down = np.array(arm.inverse(x, y, "down"))
        assert np.all(np.isfinite(up)) and np.all(np.isfinite(down))
        assert arm.forward(*up)[1] == pytest.approx([x, y], abs=1e-6)
        if d > 0:  # at d == 0 every alpha works; the tip is what matters
            diff = np.angle(np.exp(1j * (up - down)))
            assert np.abs(diff) == pytest.approx([0, 0], abs=1e-6)


def test_just_outside_the_boundary_by_rounding_is_accepted():
    arm = Arm(0.1, 0.2)
    x = 0.1 + 0.2  # 0.30000000000000004
    a, b = arm.inverse(x, 0.0)
    assert arm.forward(a, b)[1] == pytest.approx([x, 0.0])


@pytest.mark.parametrize("bad", [0, -1, float("nan"), float("inf"), 1e400])
def test_bad_lengths_are_refused(bad):
    with pytest.raises(ValueError, match="l1"):
        Arm(bad, 1)
    with pytest.raises(ValueError, match="l2"):
        Arm(1, bad)


@pytest.mark.parametrize("bad", ["x", "35", True, None, [35]])
def test_lengths_of_the_wrong_type_are_a_type_error(bad):
    # Arm(True, 35) was an arm of length 1
    with pytest.raises(TypeError, match="l1"):
        Arm(bad, 35)
    with pytest.raises(TypeError, match="l2"):
        Arm(35, bad)


def test_bad_base_and_branch_are_refused():
    with pytest.raises(ValueError, match="base"):
        Arm(1, 1, base=(0, float("nan")))
    with pytest.raises(ValueError, match="base"):
        Arm(1, 1, base=(1, 2, 3))
    with pytest.raises(ValueError, match="elbow"):
        Arm(1, 1).inverse(1, 0, elbow="left")


def test_arm_is_frozen_and_hashable():
    arm = Arm(1, 2, base=(3, 4))
    with pytest.raises(AttributeError):
        arm.l1 = 5
    assert hash(arm) == hash(Arm(1.0, 2.0, base=(3.0, 4.0)))


@pytest.mark.parametrize(
    ("alpha", "beta", "error", "match"),
    [
        (None, 0.0, TypeError, "alpha"),  # before: NaN positions
        (0.0, "x", TypeError, "beta"),
        (np.nan, 0.0, ValueError, "alpha"),
        (0.0, [0.0, np.inf], ValueError, "beta"),
        ([0.0, 1.0], [0.0, 1.0, 2.0], ValueError, "broadcast"),
    ],
)
def test_forward_refuses_what_is_not_finite_angles(alpha, beta, error, match):
    with pytest.raises(error, match=match):
        Arm(35, 35).forward(alpha, beta)


def test_inverse_names_its_bad_arguments():
    arm = Arm(35, 35)
    with pytest.raises(TypeError, match="elbow"):
        arm.inverse(10, 10, elbow=None)
    with pytest.raises(ValueError, match="elbow"):
        arm.inverse(10, 10, elbow="sideways")
    with pytest.raises(TypeError, match="x must be"):
        arm.inverse(None, 10)
    with pytest.raises(ValueError, match="y must be"):
        arm.inverse(10, np.nan)


@pytest.mark.parametrize(
    ("base", "error"),
    [
        (None, TypeError),
        ((1, 2, 3), ValueError),
        ((0, np.nan), ValueError),
        ((1e300, 0), ValueError),
        ((True, 0), TypeError),  # issue 24: was the base (1.0, 0.0)
        ([0, np.bool_(False)], TypeError),
    ],
)
def test_bad_bases_are_refused(base, error):
    with pytest.raises(error, match="base"):
        Arm(35, 35, base=base)


# Issue 24: Arm(1e-300, 1e-300).inverse(1e-300, 0) returned (nan, nan).


@pytest.mark.parametrize("scale", [1e-300, 1e-200, 1e-120, 1e-101])
@pytest.mark.parametrize("elbow", ["up", "down"])
def test_inverse_of_a_tiny_arm_is_the_unit_arms_scaled(scale, elbow):
    arm = Arm(scale, scale)
    alpha, beta = arm.inverse(scale, 0.0, elbow=elbow)
    assert np.isfinite(alpha) and np.isfinite(beta)
    # the same shape as the unit arm reaching (1, 0): an equilateral triangle
    want = Arm(1.0, 1.0).inverse(1.0, 0.0, elbow=elbow)
    assert float(alpha) == pytest.approx(float(want[0]), abs=1e-12)
    assert float(beta) == pytest.approx(float(want[1]), abs=1e-12)
    tip = Arm(1.0, 1.0).forward(alpha, beta)[1] * scale  # the tiny arm's tip, by hand
    assert tip == pytest.approx([scale, 0.0], abs=1e-9 * scale)


def test_a_tiny_arm_still_refuses_an_unreachable_target_in_its_own_units():
    with pytest.raises(UnreachableError, match="3e-300"):
        Arm(1e-300, 2e-300).inverse(1.0, 1.0)
    with pytest.raises(UnreachableError):
        Arm(1e-300, 2e-300).inverse(0.0, 0.0)  # inside the inner circle, radius 1e-300
