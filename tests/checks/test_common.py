"""How a check runs an answer (course_lib/checks/common.py and the harness as the checks use
them): forbidden calls, lent helpers, slip matching, strictness, time, determinism."""

from __future__ import annotations

import math
import re

import numpy as np
import pytest
from helpers import (
    MODELS,
    SOURCES,
    arm_collides_library,
    arm_collides_link2,
    coarse_cspace_link2,
    descent_step_raw,
    forward_plus,
    ik_elbow_down,
    stub,
)
from oracles import FOUR

from course_lib import checks, scenarios
from course_lib.checks import CheckFailed, common
from course_lib.checks import nb07_comparing_planners as nb07
from course_lib.checks.harness import Fail
from course_lib.cspace import collides
from course_lib.geometry import Circle, Workspace
from course_lib.kinematics import Arm


def make_descend_with(own_step):
    """The model descend whose own descent_step is ``own_step``, wrapped by a function of the
    same namespace that turns every status into a wrong one: the note on the student's own
    helper must survive into strict mode."""
    descend, ns = _descend_in({"descent_step": own_step, "is_local_minimum": stub})
    exec(
        "def failing(field, start, step, max_iters):\n"
        "    uses = (descent_step, is_local_minimum)  # the helpers, as descend uses them\n"
        "    status, path = descend(field, start, step, max_iters)\n"
        "    return ('max_iterations' if status != 'max_iterations' else 'reached'), path\n",
        ns,
    )
    return ns["failing"]


def _descend_in(namespace: dict):
    """The model descend, defined in a notebook-like namespace of its own."""
    ns = {"np": np, **namespace}
    exec(SOURCES["descend"], ns)
    return ns["descend"], ns


def test_failure_names_the_input_and_the_expected_value():
    r = checks.check_forward(forward_plus)
    assert "Arm(35, 35, base=(50, 10))" in r.message
    assert "(90°, 0°), (30°, 60°)" in r.message and "it is at (" in r.message
    r = checks.check_coarse_cspace(coarse_cspace_link2)
    assert re.search(r"cell \[\d+, \d+\], i\.e\. alpha = \d+°, beta = \d+°", r.message)


def test_a_loop_that_never_ends_is_stopped_and_reported(monkeypatch):
    def descend_wave_four_loops(grid, start_cell):  # never ends where only a diagonal goes down
        i, j = start_cell
        path = [(i, j)]
        while grid[i, j] != 2:
            for di, dj in FOUR:
                a, b = i + di, j + dj
                if 0 <= a < grid.shape[0] and 0 <= b < grid.shape[1]:
                    if grid[a, b] == grid[i, j] - 1:
                        i, j = a, b
                        path.append((i, j))
                        break
        return path

    monkeypatch.setattr(checks.harness, "TIME_LIMIT", 0.3)
    r = checks.check_descend_wave(descend_wave_four_loops)
    assert r.state == "failed"
    assert "did not finish within 0.3 s" in r.message
    import signal

    assert signal.getitimer(signal.ITIMER_REAL)[0] == 0


def test_checks_are_deterministic_and_render_as_text_and_html():
    ik_down = ik_elbow_down
    a, b = checks.check_ik_up(ik_down), checks.check_ik_up(ik_down)
    assert str(a) == str(b) == repr(a)
    assert a._repr_html_() == b._repr_html_()
    assert "course-check-failed" in a._repr_html_()
    todo = checks.check_ik_up(stub)._repr_html_()
    assert "course-check-todo" in todo and "<code>ik_up</code>" in todo


def test_default_mode_never_raises_and_strict_mode_raises_unless_passed(monkeypatch):
    monkeypatch.setattr(checks.harness, "_STRICT_REASON", None)
    plus = forward_plus
    assert checks.check_forward(stub).state == "todo"
    assert checks.check_forward(plus).state == "failed"
    monkeypatch.setattr(checks.harness, "_STRICT_REASON", "nbgrader autograde")
    with pytest.raises(CheckFailed, match="(?i)not attempted yet"):
        checks.check_forward(stub)
    with pytest.raises(CheckFailed, match="alpha - beta"):
        checks.check_forward(plus)
    with pytest.raises(CheckFailed, match="only eta changed"):  # a variant's check is strict too
        checks.check_find_trap(lambda: scenarios.LOCAL_MINIMUM.with_(eta=0.02))
    with pytest.raises(CheckFailed, match="is not right yet"):  # a lent helper's note, strict
        checks.check_descend(make_descend_with(descent_step_raw))
    assert checks.check_forward(MODELS["forward"]).passed


def test_a_forbidden_call_is_refused_even_when_the_student_swallows_errors():
    def sneaky(arm, alpha, beta):
        try:
            return arm.forward(alpha, beta)
        except BaseException:  # noqa: BLE001 - what a student might write
            return None

    r = checks.check_forward(sneaky)
    assert r.state == "failed" and "calls `Arm.forward`" in r.message
    assert "asks you to write that part yourself" in r.message


def test_a_forbidden_function_is_caught_however_it_was_imported():
    import course_lib.cspace as cspace_module

    def via_module(arm, workspace, alpha, beta):
        return bool(cspace_module.collides(arm, workspace, alpha, beta))

    def via_package(arm, workspace, alpha, beta):
        import course_lib

        return bool(course_lib.cspace.collides(arm, workspace, alpha, beta))

    for fn in (via_module, via_package, arm_collides_library):
        r = checks.check_arm_collides(fn)
        assert "calls `collides`" in r.message, r.message


def test_spies_are_removed_afterwards_and_references_are_exempt():
    import course_lib
    import course_lib.cspace as cspace_module

    before = (Arm.forward, cspace_module.collides, course_lib.build_cspace, Circle.segment_hits)
    g = {"collides": collides}
    with common.forbidding(
        ("Arm.forward", "course_lib.cspace:collides", "course_lib.cspace:build_cspace"), g
    ) as used:
        assert Arm.forward is not before[0] and g["collides"] is not collides
        common.reference(lambda: Arm(1, 1).forward(0.0, 0.0))()
        assert used == []
        Arm(1, 1).forward(0.0, 0.0)
        g["collides"](Arm(1, 1), Workspace(), 0.0, 0.0)
    assert used == ["Arm.forward", "collides"]
    after = (Arm.forward, cspace_module.collides, course_lib.build_cspace, Circle.segment_hits)
    assert after == before and g["collides"] is collides


def test_arm_collides_may_use_segment_collides_but_segment_hits_circle_may_not():
    assert checks.check_arm_collides(MODELS["arm_collides"]).passed  # uses segment_collides

    def via_workspace(p, q, center, radius):
        return bool(Workspace(obstacles=[Circle(tuple(center), radius)]).segment_collides(p, q))

    r = checks.check_segment_hits_circle(via_workspace)
    assert "calls `Workspace.segment_collides`" in r.message


def test_a_chained_answer_is_graded_with_the_course_helpers_and_says_so():
    descend, ns = _descend_in({"descent_step": stub, "is_local_minimum": stub})
    r = checks.check_descend(descend)
    assert r.passed, str(r)
    assert "your descent_step is not written yet" in r.message
    assert "your is_local_minimum is not written yet" in r.message
    assert ns["descent_step"] is stub and ns["is_local_minimum"] is stub  # restored

    descend, ns = _descend_in(
        {
            "descent_step": descent_step_raw,
            "is_local_minimum": MODELS["is_local_minimum"],
        }
    )
    r = checks.check_descend(descend)
    assert r.passed and "your own descent_step is not right yet" in r.message, str(r)
    assert "is_local_minimum is not" not in r.message

    descend, ns = _descend_in({})  # helpers never defined: lent, then taken away again
    assert checks.check_descend(descend).passed
    assert "descent_step" not in ns and "is_local_minimum" not in ns


def test_a_right_chained_answer_with_right_helpers_says_nothing_against_them():
    descend, _ = _descend_in(
        {"descent_step": MODELS["descent_step"], "is_local_minimum": MODELS["is_local_minimum"]}
    )
    r = checks.check_descend(descend)
    assert r.passed and "but" not in r.message.split("(Graded")[1]


def test_better_planner_and_coarse_cspace_are_graded_on_their_own():
    ns = {"np": np, "wavefront_path": nb07.wavefront_path, "path_length_workspace": stub}
    exec(SOURCES["better_planner"], ns)
    r = checks.check_better_planner(ns["better_planner"])
    assert r.passed and "your path_length_workspace is not written yet" in r.message, str(r)
    ns = {"np": np, "arm_collides": arm_collides_link2}
    exec(SOURCES["coarse_cspace"], ns)
    r = checks.check_coarse_cspace(ns["coarse_cspace"])
    assert r.passed and "your own arm_collides is not right yet" in r.message, str(r)


def test_a_wrong_chained_answer_still_fails_on_its_own_fault():
    descend, _ = _descend_in({"descent_step": stub, "is_local_minimum": stub})
    ns = {}
    exec("def descend(field, start, step, max_iters):\n    return 'reached', [start]\n", ns)
    r = checks.check_descend(ns["descend"])
    assert r.state == "failed"


def test_matching_slip_names_only_a_slip_that_explains_every_answer():
    answers = [(1, 2), (2, 4), (3, 6)]
    slips = [(lambda c: c + 1, "plus one"), (lambda c: 2 * c, "doubled"), (lambda c: 1 / 0, "x")]
    assert common.matching_slip(answers, slips) == " doubled"
    assert common.matching_slip(answers + [(4, 5)], slips) == ""
    assert common.matching_slip([], slips) == " plus one"  # vacuous: callers pass answers


def test_line_gives_points_step_apart_along_the_direction():
    pts = common.line((1.0, 2.0), (3, 4), 2, 0.5)  # (3, 4) / 5: steps of (0.3, 0.4)
    np.testing.assert_allclose(pts, [[1.0, 2.0], [1.3, 2.4], [1.6, 2.8]])
    assert common.line((0.0, 0.0), (0, -2), 0, 1.0).tolist() == [[0.0, 0.0]]


@pytest.mark.parametrize(
    ("args", "error", "named"),
    [
        (((math.nan, 0.0), (1, 0), 3, 0.1), ValueError, "start"),
        ((None, (1, 0), 3, 0.1), TypeError, "start"),
        (((0.0, 0.0), (0, 0), 3, 0.1), ValueError, "direction"),
        (((0.0, 0.0), (math.inf, 0), 3, 0.1), ValueError, "direction"),
        (((0.0, 0.0), (1, 0), True, 0.1), TypeError, "steps"),
        (((0.0, 0.0), (1, 0), 2.5, 0.1), TypeError, "steps"),
        (((0.0, 0.0), (1, 0), -1, 0.1), ValueError, "steps"),
        (((0.0, 0.0), (1, 0), 3, math.nan), ValueError, "step"),
        (((0.0, 0.0), (1, 0), 3, 0.0), ValueError, "step"),
        (((0.0, 0.0), (1, 0), 3, True), TypeError, "step"),
    ],
)
def test_line_refuses_bad_input_naming_the_argument(args, error, named):
    with pytest.raises(error, match=rf"^{named}\b"):
        common.line(*args)


def test_wave_labels_refuses_a_missing_goal_naming_it():
    with pytest.raises(TypeError, match=r"^goal must be"):
        common.wave_labels(np.zeros((3, 3), dtype=bool), None)  # type: ignore[arg-type]
    assert common.wave_labels(np.zeros((1, 2), dtype=bool), [0, 1]).tolist() == [[3, 2]]


def test_apart_prints_numbers_that_differ_differently():
    said, want = common._apart(109.94, 109.9)
    assert said != want
    assert common._apart(1.0, 2.0) == ("1", "2")
    assert not common._frozen(np.zeros(3)).flags.writeable


@pytest.mark.parametrize("value", [None, 3, [(1, 2, 3)], [("a", 1)]])
def test_as_cells_refuses_what_is_not_a_list_of_cells_naming_it(value):
    with pytest.raises(Fail) as info:
        common._as_cells(value, "descend_wave", "for the grid", "a list of cells (row, column)")
    text = str(info.value)
    assert text.startswith("your descend_wave returned ")
    assert "for the grid; expected a list of cells (row, column)." in text
    assert text.endswith("Did you forget `return`?") == (value is None)


def test_graded_alone_says_when_the_students_own_helper_is_wrong():
    from course_lib.checks.nb04_gradient_descent import check_descent_step

    namespace = {"np": np}
    exec(
        "def descent_step(q, force, step):\n"
        "    return q + force\n"  # no unit step: wrong
        "def descend(q):\n"
        "    return descent_step(q, q, 1.0)\n",
        namespace,
    )
    text = common._graded_alone(
        namespace["descend"], lambda: "right.", {"descent_step": check_descent_step}
    )
    assert text.startswith("right. (Graded with the course's descent_step in place of yours")
    assert "your own descent_step is not right yet (see its check)" in text
