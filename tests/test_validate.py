"""The shared validation vocabulary: the type/value split, messages that name the argument,
the read-only copies and the memory budget."""

from __future__ import annotations

import math
from fractions import Fraction

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from course_lib import _validate as V


@pytest.mark.parametrize(
    "bad", [True, np.bool_(False), "1", b"1", None, [1.0], {1}, np.ones(2), 1j]
)
def test_number_refuses_non_numbers_with_a_type_error(bad):
    with pytest.raises(TypeError, match="^speed must be a finite number"):
        V.number("speed", bad)


@pytest.mark.parametrize("bad", [math.nan, math.inf, -math.inf, 10**400, -(10**400)])
def test_number_refuses_non_finite_values_with_a_value_error(bad):
    with pytest.raises(ValueError, match="^speed must be a finite number"):
        V.number("speed", bad)


@pytest.mark.parametrize(
    "good", [3, 3.5, np.float32(2.5), np.int16(4), np.array(1.5), Fraction(1, 4)]
)
def test_number_accepts_every_kind_of_real_number(good):
    assert V.number("x", good) == float(good)
    assert type(V.number("x", good)) is float


@given(st.floats(allow_nan=False, allow_infinity=False), st.floats(-1e6, 1e6), st.booleans())
def test_number_range_rule_is_exactly_the_documented_one(value, low, strict):
    inside = value > low if strict else value >= low
    if inside:
        assert V.number("x", value, low=low, strict=strict) == value
    else:
        with pytest.raises(ValueError, match=">" if strict else ">="):
            V.number("x", value, low=low, strict=strict)


def test_integer_flag_choice_instance():
    assert V.integer("n", np.uint8(3), low=0, high=3) == 3
    with pytest.raises(ValueError, match=r"n must be an integer in \[0, 2\], got 3"):
        V.integer("n", 3, low=0, high=2)
    for bad in (3.0, "3", True, None):
        with pytest.raises(TypeError, match="^n must be an integer"):
            V.integer("n", bad)
    assert V.flag("wrap", True) is True and V.flag("wrap", np.bool_(False)) is False
    for bad in ("no", "False", 0, 1, None, np.array([True])):
        with pytest.raises(TypeError, match="^wrap must be True or False"):
            V.flag("wrap", bad)
    assert V.choice("elbow", "down", ("up", "down")) == "down"
    with pytest.raises(ValueError, match='elbow must be one of "up", "down"'):
        V.choice("elbow", "Up", ("up", "down"))
    with pytest.raises(TypeError, match="elbow"):
        V.choice("elbow", ["up"], ("up", "down"))
    with pytest.raises(TypeError, match="^ws must be a Workspace, got list"):
        V.instance("ws", [], dict, "a Workspace")


@pytest.mark.parametrize(
    ("helper", "good", "shape"),
    [
        (V.configuration, [1, 2], (2,)),
        (V.configurations, np.zeros((3, 4, 2), dtype=np.float32), (3, 4, 2)),
        (V.path, [[0, 0]], (1, 2)),
        (V.finite_array, 5, ()),
    ],
)
def test_array_helpers_return_fresh_float_arrays(helper, good, shape):
    out = helper("q", good)
    assert out.dtype == np.float64 and out.shape == shape
    if isinstance(good, np.ndarray):
        assert not np.shares_memory(out, good)


@pytest.mark.parametrize(
    ("helper", "bad", "error"),
    [
        (V.configuration, [1, 2, 3], ValueError),
        (V.configuration, [[1, 2]], ValueError),
        (V.configuration, [np.nan, 0], ValueError),
        (V.configuration, None, TypeError),
        (V.configuration, "ab", TypeError),
        (V.configuration, [1, "a"], TypeError),
        (V.configuration, [True, False], TypeError),
        (V.configurations, [1, 2, 3], ValueError),
        (V.configurations, [[0, 0], [0, np.inf]], ValueError),
        (V.path, np.zeros((0, 2)), ValueError),
        (V.path, np.zeros((2, 2, 2)), ValueError),
        (V.path, [[0, 0], [1]], TypeError),
        (V.pair, (1,), ValueError),
        (V.pair, {"x": 1, "y": 2}, TypeError),
    ],
)
def test_array_helpers_split_type_from_value_errors_and_name_the_argument(helper, bad, error):
    with pytest.raises(error, match="^q must be"):
        helper("q", bad)


def test_readonly_copies_stay_read_only_for_good():
    source = np.arange(6.0).reshape(2, 3)
    frozen = V.readonly(source)
    source[0, 0] = 99.0
    assert frozen[0, 0] == 0.0 and frozen.shape == (2, 3)
    with pytest.raises(ValueError, match="read-only"):
        frozen[...] = 0
    with pytest.raises(ValueError):
        frozen.flags.writeable = True
    view = frozen[1:]
    with pytest.raises(ValueError):
        view.flags.writeable = True
    assert V.readonly(np.array([True, False])).dtype == bool


def test_check_memory_refuses_before_allocating_and_says_how_much():
    V.check_memory("small", 2**20)
    with pytest.raises(
        V.MemoryBudgetError,
        match=r"^the grid \(3 arrays\) needs 1,024 MiB, more than the memory budget of 512 MiB",
    ):
        V.check_memory("the grid (3 arrays)", 2**30)
    assert issubclass(V.MemoryBudgetError, ValueError)
    V.check_memory("big", 2**30, budget_mib=2048)
    V.check_memory("any", 10**30, budget_mib=math.inf)
    with pytest.raises(V.MemoryBudgetError, match="inf MiB"):
        V.check_memory("past any int64", 10**400)
    with pytest.raises(ValueError, match="budget_mib"):
        V.check_memory("x", 1, budget_mib=0)
    with pytest.raises(TypeError, match="budget_mib"):
        V.check_memory("x", 1, budget_mib="1")


def test_set_memory_budget_round_trips_and_validates():
    old = V.set_memory_budget(1)
    try:
        assert V.memory_budget() == 1.0
        with pytest.raises(V.MemoryBudgetError, match="budget of 1 MiB"):
            V.check_memory("two MiB", 2 * 2**20)
        assert V.set_memory_budget(None) == 1.0
        assert V.memory_budget() == 512.0
        for bad, error in (
            (0, ValueError),
            (-1, ValueError),
            ("big", TypeError),
            (True, TypeError),
        ):
            with pytest.raises(error, match="mib"):
                V.set_memory_budget(bad)
        assert V.memory_budget() == 512.0  # a refused setting changes nothing
    finally:
        V.set_memory_budget(old)


# Issue 24: the shared vocabulary for cells, callables, bool-free pairs and dense checks.


@pytest.mark.parametrize("value", [(True, 0), [0.0, np.bool_(True)], (False, False)])
def test_a_pair_of_bools_is_not_a_point(value):
    with pytest.raises(TypeError, match="base"):  # np.array((True, 0)) is ints: was (1.0, 0.0)
        V.pair("base", value)
    with pytest.raises(TypeError, match="start"):
        V.configuration("start", value)


def test_configurations_of_three_joints():
    assert V.configurations("q", np.zeros((4, 3)), joints=3).shape == (4, 3)
    with pytest.raises(ValueError, match=r"q must .*\(q1, q2, q3\).*shape \(\.\.\., 3\)"):
        V.configurations("q", np.zeros((4, 2)), joints=3)
    with pytest.raises(ValueError, match="q must"):
        V.configurations("q", [0, np.nan, 0], joints=3)


@pytest.mark.parametrize(
    ("value", "error"),
    [
        ((0.9, 0), TypeError),
        ((True, 0), TypeError),
        ((np.float64(1), 0), TypeError),
        (("0", 0), TypeError),
        ("01", TypeError),
        (None, TypeError),
        (7, TypeError),
        ((0,), ValueError),
        ((0, 0, 0), ValueError),
        ((3, 0), ValueError),
        ((0, -1), ValueError),
    ],
)
def test_cell_refuses_what_is_not_in_range_integers(value, error):
    with pytest.raises(error, match="goal"):
        V.cell("goal", value, (3, 4))


def test_cell_accepts_every_kind_of_integer():
    assert V.cell("goal", (np.int32(1), np.array(3)), (3, 4)) == (1, 3)
    assert V.cell("goal", np.array([2, 0]), (3, 4)) == (2, 0)
    assert all(type(k) is int for k in V.cell("goal", np.array([2, 0]), (3, 4)))


@pytest.mark.parametrize("value", [None, 3, "f", np.zeros(2)])
def test_function_refuses_what_cannot_be_called(value):
    with pytest.raises(TypeError, match="test must be"):
        V.function("test", value)


def test_step_counts_are_made_in_floats_and_bounded():
    spans = np.radians([1.0, 0.0, 0.1, 0.25])
    assert V.step_counts("max_step_deg", spans, 0.25).tolist() == [4, 1, 1, 1]
    # int64 would wrap round here (1e22 steps) to a small or negative count
    for step in (1e-20, 1e-300, 5e-324):
        with pytest.raises(ValueError, match="max_step_deg=.* would test"):
            V.step_counts("max_step_deg", np.radians([90.0]), step)
    with pytest.raises(ValueError, match="the limit is 10"):
        V.step_counts("max_step_deg", np.radians([10.0]), 1.0, limit=10)  # 11 points
    assert V.step_counts("max_step_deg", np.radians([9.0]), 1.0, limit=10).tolist() == [9]


# Issue 24: TWO_PI is defined once, in _constants; arm3.py, paths.py and
# plotting/three_link.py defined it again.


def test_two_pi_comes_from_constants_everywhere():
    import importlib
    import pathlib
    import re

    import course_lib
    from course_lib import _constants

    root = pathlib.Path(course_lib.__file__).parent
    defining = {
        p.relative_to(root).as_posix()
        for p in root.rglob("*.py")
        if p.name != "_constants.py"
        and re.search(r"^TWO_PI\s*(:[^=]*)?=", p.read_text(encoding="utf-8"), re.M)
    }
    assert not defining, f"define TWO_PI only in _constants, import it from there: {defining}"
    for name in (
        "arm3",
        "paths",
        "kinematics",
        "wavefront",
        "plotting.three_link",
    ):  # (course_lib.wavefront is a function)
        assert importlib.import_module(f"course_lib.{name}").TWO_PI is _constants.TWO_PI


@pytest.mark.parametrize(
    "value, error, words",
    [
        (0, ValueError, "l2 must be a finite number in (0, 1e+09] (a length), got 0"),
        (1e10, ValueError, "l2 must be a finite number in (0, 1e+09]"),
        (True, TypeError, "l2 must be a finite number in (0, 1e+09] (a length), got bool"),
    ],
)
def test_every_arm_checks_its_links_by_the_one_length_rule(value, error, words):
    from course_lib.arm3 import Arm3
    from course_lib.kinematics import Arm

    for make in (lambda: V.length("l2", value), lambda: Arm(1, value), lambda: Arm3(1, value, 1)):
        with pytest.raises(error) as info:
            make()
        assert str(info.value).startswith(words)


@pytest.mark.parametrize(
    "base, error, words",
    [
        ((1e10, 0), ValueError, "base x must be a finite number in [-1e+09, 1e+09]"),
        ((0, -1e10), ValueError, "base y must be a finite number in [-1e+09, 1e+09]"),
        ((True, 0), TypeError, "base must be a pair of finite numbers (x, y), not bools"),
        ((1, 2, 3), ValueError, "base must be a pair of finite numbers (x, y), got shape (3,)"),
    ],
)
def test_every_arm_checks_its_base_by_the_one_position_rule(base, error, words):
    from course_lib.arm3 import Arm3
    from course_lib.kinematics import Arm

    assert V.position("base", (1e9, -1e9)) == (1e9, -1e9)
    for make in (
        lambda: V.position("base", base),
        lambda: Arm(1, 1, base=base),
        lambda: Arm3(1, 1, 1, base=base),
    ):
        with pytest.raises(error) as info:
            make()
        assert str(info.value).startswith(words)
