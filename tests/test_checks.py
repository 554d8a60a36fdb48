"""Exercise checks: how they run a student's answer (stub, errors, strictness, determinism),
the mechanisms of course_lib.checks.common (forbidden calls, lent helpers, slip matching,
instructors' variants), and the soundness of their test inputs against slow references.

The answers themselves, right and wrong, are the catalogue's (test_checks_catalogue.py)."""

from __future__ import annotations

import math
import re

import numpy as np
import pytest
from oracles import FOUR, bfs_labels
from test_checks_catalogue import MODELS, SOURCES, WRONG

from course_lib import checks, scenarios
from course_lib.checks import EXERCISES, CheckFailed, CheckResult, common
from course_lib.checks import nb02_configuration_space as nb02
from course_lib.checks import nb03_potential_fields as nb03
from course_lib.checks import nb04_gradient_descent as nb04
from course_lib.checks import nb06_wavefront as nb06
from course_lib.checks import nb07_comparing_planners as nb07
from course_lib.cspace import CSpace, build_cspace, collides
from course_lib.descent import gradient_descent
from course_lib.geometry import Circle, Rectangle, Workspace
from course_lib.kinematics import Arm
from course_lib.potential import PotentialField
from course_lib.wavefront import wave_labels

ALL = [n for ex in EXERCISES.values() for n in ex]


def stub(*args, **kwargs):
    # YOUR CODE HERE
    raise NotImplementedError()


def check_of(name):
    return getattr(checks, f"check_{name}")


def wrong(name, fn_name):
    return next(fn for fn, _ in WRONG[name] if fn.__name__ == fn_name)


def assert_message_is_plain(result: CheckResult):
    text = result.message
    assert "Traceback" not in text and 'File "' not in text
    assert not re.search(r"0x[0-9a-f]{6,}", text), text
    assert len(text) < 800, text


# --------------------------------------------------------------------------------------
# The exercise set and how a check treats an answer
# --------------------------------------------------------------------------------------


def test_every_notebook_has_two_to_four_exercises_each_with_a_check():
    assert list(EXERCISES) == [
        "01_kinematics",
        "02_configuration_space",
        "03_potential_fields",
        "04_gradient_descent",
        "05_local_minima",
        "06_wavefront",
        "07_comparing_planners",
        "08_beyond_the_grid",
    ]
    assert len(ALL) == len(set(ALL))
    for notebook, exercises in EXERCISES.items():
        assert 2 <= len(exercises) <= 4, notebook
        for name in exercises:
            assert callable(check_of(name)), name
            assert f"check_{name}" in checks.__all__


@pytest.mark.parametrize("name", ALL)
def test_model_answer_passes_with_a_plain_message(name):
    result = check_of(name)(MODELS[name])
    assert result.passed and result.message.startswith("Your "), str(result)
    assert str(result).startswith(f"[{name}] Correct: Your ")
    assert_message_is_plain(result)


@pytest.mark.parametrize("name", ALL)
def test_stub_is_not_attempted_yet(name):
    result = check_of(name)(stub)
    assert result.state == "todo", str(result)
    assert f"`{name}` still raises NotImplementedError" in result.message


@pytest.mark.parametrize("name", ALL)
def test_other_errors_become_a_message_naming_type_and_input(name):
    def broken(*args):
        return {}["missing"]

    result = check_of(name)(broken)
    assert result.state == "failed"
    assert re.search(r"raised KeyError: 'missing' (for|on|when called)", result.message)
    assert_message_is_plain(result)


@pytest.mark.parametrize("name", ALL)
def test_no_wrong_answer_is_called_a_bug_in_course_lib(name):
    for fn, _ in WRONG[name]:
        result = check_of(name)(fn)
        assert "bug in course_lib" not in result.message, f"{fn.__name__}: {result}"
        assert_message_is_plain(result)


@pytest.mark.parametrize("name", ["forward", "label_wavefront", "path_length_joint"])
def test_passing_a_value_instead_of_the_function_is_explained(name):
    result = check_of(name)(3.5)
    assert result.state == "failed"
    assert f"check_{name}({name})" in result.message


def test_failure_names_the_input_and_the_expected_value():
    r = checks.check_forward(wrong("forward", "forward_plus"))
    assert "Arm(35, 35, base=(50, 10))" in r.message
    assert "(90°, 0°), (30°, 60°)" in r.message and "it is at (" in r.message
    r = checks.check_coarse_cspace(wrong("coarse_cspace", "coarse_cspace_link2"))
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
    ik_down = wrong("ik_up", "ik_elbow_down")
    a, b = checks.check_ik_up(ik_down), checks.check_ik_up(ik_down)
    assert str(a) == str(b) == repr(a)
    assert a._repr_html_() == b._repr_html_()
    assert "course-check-failed" in a._repr_html_()
    todo = checks.check_ik_up(stub)._repr_html_()
    assert "course-check-todo" in todo and "<code>ik_up</code>" in todo


def test_default_mode_never_raises_and_strict_mode_raises_unless_passed(monkeypatch):
    monkeypatch.setattr(checks.harness, "_STRICT_REASON", None)
    plus = wrong("forward", "forward_plus")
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
        checks.check_descend(make_descend_with(wrong("descent_step", "descent_step_raw")))
    assert checks.check_forward(MODELS["forward"]).passed


# --------------------------------------------------------------------------------------
# common: forbidden library calls
# --------------------------------------------------------------------------------------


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

    for fn in (via_module, via_package, wrong("arm_collides", "arm_collides_library")):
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


# --------------------------------------------------------------------------------------
# common: each exercise graded on its own (the course's helpers lent)
# --------------------------------------------------------------------------------------


def make_descend_with(own_step):
    """The model descend whose own descent_step is ``own_step`` and which is otherwise right."""
    descend, _ = _descend_in({"descent_step": own_step, "is_local_minimum": stub})
    return _Failing(descend)


class _Failing:
    """Wrap a passing descend so that it also fails: the note must survive into strict mode."""

    def __init__(self, descend):
        self.descend = descend
        self.__globals__ = descend.__globals__
        self.__code__ = descend.__code__

    def __call__(self, field, start, step, max_iters):
        status, path = self.descend(field, start, step, max_iters)
        return ("max_iterations" if status != "max_iterations" else "reached"), path


def _descend_in(namespace: dict):
    """The model descend, defined in a notebook-like namespace of its own."""
    ns = {"np": np, **namespace}
    exec(SOURCES["descend"], ns)
    return ns["descend"], ns


def test_a_chained_answer_is_graded_with_the_course_helpers_and_says_so():
    descend, ns = _descend_in({"descent_step": stub, "is_local_minimum": stub})
    r = checks.check_descend(descend)
    assert r.passed, str(r)
    assert "your descent_step is not written yet" in r.message
    assert "your is_local_minimum is not written yet" in r.message
    assert ns["descent_step"] is stub and ns["is_local_minimum"] is stub  # restored

    descend, ns = _descend_in(
        {
            "descent_step": wrong("descent_step", "descent_step_raw"),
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
    ns = {"np": np, "arm_collides": wrong("arm_collides", "arm_collides_link2")}
    exec(SOURCES["coarse_cspace"], ns)
    r = checks.check_coarse_cspace(ns["coarse_cspace"])
    assert r.passed and "your own arm_collides is not right yet" in r.message, str(r)


def test_a_wrong_chained_answer_still_fails_on_its_own_fault():
    descend, _ = _descend_in({"descent_step": stub, "is_local_minimum": stub})
    ns = {}
    exec("def descend(field, start, step, max_iters):\n    return 'reached', [start]\n", ns)
    r = checks.check_descend(ns["descend"])
    assert r.state == "failed"


# --------------------------------------------------------------------------------------
# common: hints that explain every answer
# --------------------------------------------------------------------------------------


def test_matching_slip_names_only_a_slip_that_explains_every_answer():
    answers = [(1, 2), (2, 4), (3, 6)]
    slips = [(lambda c: c + 1, "plus one"), (lambda c: 2 * c, "doubled"), (lambda c: 1 / 0, "x")]
    assert common.matching_slip(answers, slips) == " doubled"
    assert common.matching_slip(answers + [(4, 5)], slips) == ""
    assert common.matching_slip([], slips) == " plus one"  # vacuous: callers pass answers


def test_reachable_hint_follows_the_answers_not_one_case():
    # squared distance and "from the origin" both fail the first case; only the squared
    # slip explains all the answers of the squared answer, and vice versa
    r1 = checks.check_reachable(wrong("reachable", "reachable_squared"))
    r2 = checks.check_reachable(wrong("reachable", "reachable_from_origin"))
    assert "squared" in r1.message and "origin" not in r1.message
    assert "origin" in r2.message and "squared" not in r2.message


def test_is_local_minimum_without_window_in_the_threshold_is_not_told_to_look_back():
    r = checks.check_is_local_minimum(wrong("is_local_minimum", "is_local_minimum_no_window"))
    assert "left window out" in r.message and "path[-1 - window], not" not in r.message


# --------------------------------------------------------------------------------------
# Instructors' variants
# --------------------------------------------------------------------------------------


def test_find_trap_follows_the_instructors_scenario_and_workspace():
    mine = scenarios.PATH_1.with_(goal_elbow="down")
    r = checks.check_find_trap(lambda: mine, scenario=mine)
    assert r.state == "failed" and "the set-up you were given itself" in r.message
    assert checks.check_find_trap(lambda: scenarios.LOCAL_MINIMUM, scenario=mine).passed
    other = Workspace(obstacles=[Circle((40.0, 60.0), 9.0)])
    r = checks.check_find_trap(MODELS["find_trap"], workspace=other)
    assert "changes the workspace" in r.message


def test_better_planner_and_cspace_checks_follow_the_instructors_set_ups():
    always = wrong("better_planner", "better_planner_always_descent")
    assert checks.check_better_planner(
        always, scenarios=(scenarios.PATH_1, scenarios.PATH_3)
    ).passed
    r = checks.check_better_planner(always, scenarios=(scenarios.PATH_2.with_(goal_elbow="down"),))
    assert r.state == "failed" and "For the set-up 1 " in r.message
    r = checks.check_better_planner(always, scenarios=(scenarios.LOCAL_MINIMUM,))
    assert "For scenarios.LOCAL_MINIMUM" in r.message
    arm, ws = Arm(30, 30, base=(50, 20)), Workspace(obstacles=[Rectangle(20, 40, 50, 70)])
    assert checks.check_arm_collides(MODELS["arm_collides"], arm=arm, workspace=ws).passed
    r = checks.check_arm_collides(
        wrong("arm_collides", "arm_collides_link1"), arm=arm, workspace=ws
    )
    assert "Arm(30, 30, base=(50, 20))" in r.message
    assert checks.check_coarse_cspace(MODELS["coarse_cspace"], arm=arm, workspace=ws).passed


def test_no_constant_answer_passes_better_planner():
    for answer in ("descent", "wavefront", "neither"):
        assert not checks.check_better_planner(lambda s, a=answer: a).passed


# --------------------------------------------------------------------------------------
# The checks' references agree with the library and the slow oracles; the inputs are sound
# --------------------------------------------------------------------------------------


def test_wave_checks_use_the_library_wave_which_is_the_oracles():
    for _, occ, goal in nb06._wave_grids():
        for wrap in (False, True):
            expected = bfs_labels(occ, goal, wrap=wrap)
            assert np.array_equal(common.wave_labels(occ, goal, wrap=wrap), expected)
            assert np.array_equal(MODELS["label_wavefront"](occ, goal, wrap), expected)
    labels = [wave_labels(occ, goal) for _, occ, goal in nb06._wave_grids()]
    # a sealed pocket, a diagonal-only gap, and grids where wrapping changes the labels
    assert (labels[0] == 0).any() and (labels[2] == 0).any()
    assert bfs_labels(nb06._wave_grids()[1][1], (0, 0), steps=FOUR)[6, 0] == 0
    assert labels[1][6, 0] > 2
    for _, occ, goal in nb06._wave_grids():
        assert not np.array_equal(wave_labels(occ, goal), wave_labels(occ, goal, wrap=True))


def test_descend_wave_cases_include_one_where_a_missing_lower_bound_steps_off_the_grid():
    hits = 0
    for _, lab, _, (i, j) in nb06._descend_wave_cases():
        if i == 0 and lab[i, j] > 2:
            hits += any(lab[-1, (j + dj) % lab.shape[1]] == lab[i, j] - 1 for dj in (-1, 0, 1))
    assert hits


def test_repulsive_reference_is_the_library_force_and_minus_the_gradient():
    occ = np.zeros((36, 36), dtype=bool)
    occ[18, 18] = True
    cs = CSpace.from_occupancy(occ)
    qk = cs.q_of(18, 18)
    field = PotentialField(cs, goal=(0.5, 0.5), zeta=0.0, eta=0.7, rho0=0.6)
    rng = np.random.default_rng(0)
    for _ in range(20):
        q = qk + rng.uniform(-0.5, 0.5, size=2)
        assert np.allclose(nb03._f_rep(q, qk, 0.7, 0.6), field.force(q), rtol=1e-9, atol=1e-12)
        assert math.isclose(nb03._u_rep(q, qk, 0.7, 0.6), float(field.potential(q)), rel_tol=1e-9)


def test_cspace_check_has_no_near_ties():
    """No configuration of the 30/15 deg grids is within 1e-6 of touching anything, so any
    correct implementation (own geometry, other float order) agrees cell for cell."""
    arm, ws = nb02._CS_ARM, nb02._CS_WORKSPACE
    eps = 1e-6

    def grown(e):
        obstacles = []
        for ob in ws.obstacles:
            if isinstance(ob, Circle):
                obstacles.append(Circle(ob.center, ob.radius + e))
            else:
                obstacles.append(Rectangle(ob.xmin - e, ob.xmax + e, ob.ymin - e, ob.ymax + e))
        x0, x1, y0, y1 = ws.bounds
        return Workspace((x0 + e, x1 - e, y0 + e, y1 - e), obstacles)

    for res in (30, 15):
        plain = build_cspace(arm, ws, res).occupied
        assert np.array_equal(plain, build_cspace(arm, grown(eps), res).occupied)
        assert np.array_equal(plain, build_cspace(arm, grown(-eps), res).occupied)


def test_collision_configs_cover_every_kind_of_collision():
    arm, ws = nb02._CS_ARM, nb02._CS_WORKSPACE
    reasons = {nb02._collision_reason(arm, ws, a, b) for a, b in nb02._collide_configs()}
    for words in ("link 1 (base to elbow) touches the circle", "link 2 touches", "link 2 leaves"):
        assert any(words in r for r in reasons), reasons
    assert "both links stay inside the box and clear of the obstacles" in reasons


def test_descend_cases_cover_every_status_and_the_collision_near_the_goal():
    runs = [
        (gradient_descent(field, start, step, n, window=10, min_progress=0.3), field, step)
        for _, field, start, step, n in nb04._descend_fields()
    ]
    assert {r.status for r, _, _ in runs} == {
        "reached",
        "local_minimum",
        "collision",
        "max_iterations",
    }
    # a run whose colliding step lands within step of the goal: order of the tests matters
    assert any(
        r.status == "collision" and np.linalg.norm(r.path[-1] - f.goal) <= s for r, f, s in runs
    )


def test_descend_reference_is_the_library_descent_on_the_check_fields():
    for _, field, start, step, n in nb04._descend_fields():
        ref = nb04._reference_descend(field, start, step, n)
        lib = gradient_descent(field, start, step, n, window=10, min_progress=0.3)
        assert ref.status == lib.status and ref.iterations == lib.iterations
        assert np.allclose(ref.path, lib.path, rtol=0, atol=1e-12)


def test_local_minimum_cases_have_both_verdicts_and_ties_only_where_exact():
    verdicts = set()
    edges = {case[0] for case in nb04._edge_cases()}
    for text, path, step, window, progress, _ in nb04._local_minimum_cases():
        verdict, net = nb04._is_local_minimum(path, step, window, progress)
        verdicts.add(verdict)
        if net is None:
            continue
        threshold = progress * window * step
        if text in edges and abs(net - threshold) <= 1e-6:
            # a tie on purpose: every order of the product and the norm is exact there
            assert net == threshold == progress * (step * window) == (progress * step) * window
        else:
            assert abs(net - threshold) > 1e-6, text
    assert verdicts == {True, False}


def test_descent_step_reference_is_a_unit_step_or_none():
    for _, q, force, step in nb04._step_cases():
        moved = np.atleast_2d(nb04._unit_step(q, force, step) - q)
        norms = np.linalg.norm(np.atleast_2d(force), axis=-1)
        lengths = np.linalg.norm(moved, axis=-1)
        assert np.allclose(lengths[norms > 0], step) and np.all(lengths[norms == 0] == 0)
        cos = np.sum(moved * np.atleast_2d(force), axis=-1)[norms > 0]
        assert np.all(cos > 0)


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


FD_FORCE = """
def repulsive_force(q, qk, eta, rho0):
    h = 1e-6 * max(float(np.linalg.norm(q - qk)), 1e-3)
    e = np.eye(2) * h
    u = repulsive_potential  # the student's own, by name
    return -np.array([(u(q + d, qk, eta, rho0) - u(q - d, qk, eta, rho0)) / (2 * h) for d in e])
"""


def test_a_finite_difference_force_is_graded_with_the_course_potential():
    ns = {"np": np, "repulsive_potential": stub}
    exec(FD_FORCE, ns)
    r = checks.check_repulsive_force(ns["repulsive_force"])
    assert r.passed and "your repulsive_potential is not written yet" in r.message, str(r)
    assert ns["repulsive_potential"] is stub
