"""Every public function and class of course_lib refuses bad input with a sentence naming it.

The walk finds the public names the way ``course_lib._apidoc`` does (the ``__all__`` of the
package and of every public module), and for each function, class and public method it
calls once with tiny valid arguments (:data:`VALID`: no grid is allocated, nothing hangs)
and then once per argument and bad value of its kind (:data:`BAD`: NaN, inf, None, a wrong
type, a bool for a number, a string for a flag, a wrong shape, an empty array), the other
arguments staying valid. Each bad call must raise ``TypeError`` or ``ValueError`` (or a
subclass) whose message names the argument.

A new public name fails :func:`test_every_public_name_is_walked_or_skipped_with_a_reason`
until it gets valid arguments here (or a reason in :data:`SKIPPED`), so a new module cannot
forget the rule. What does not hold today is listed in :data:`KNOWN_FAILURES`, each entry
saying what happens; an entry that starts to hold fails the test until it is removed, so
the table only shrinks.
"""

from __future__ import annotations

import contextlib
import inspect
import math
import re
import types
from collections.abc import Callable
from functools import cache
from typing import Any

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402

from course_lib._apidoc import public_modules  # noqa: E402

NAN, INF = math.nan, math.inf

# -- tiny valid objects (built once, lazily; none holds a grid of more than 12 x 12) ---------


@cache
def objects() -> dict[str, Any]:
    import nbformat

    from course_lib import scenarios
    from course_lib.arm3 import Arm3, build_cspace3
    from course_lib.cspace import CSpace
    from course_lib.geometry import Circle, Workspace
    from course_lib.kinematics import Arm
    from course_lib.paths import collision_test
    from course_lib.potential import PotentialField
    from course_lib.roadmap import build_roadmap
    from course_lib.widgets import arm_explorer

    arm = Arm(35.0, 35.0, base=(50.0, 10.0))
    ws = Workspace(obstacles=[Circle((40.0, 60.0), 8.0)])
    occ = np.zeros((12, 12), dtype=bool)
    occ[5:7, 5:7] = True
    cs = CSpace.from_occupancy(occ, arm, ws)
    arm3 = Arm3(30.0, 25.0, 20.0, base=(50.0, 10.0))
    scenario = scenarios.PATH_1.with_(resolution_deg=30.0)
    test = collision_test(arm, ws)
    return {
        "arm": arm,
        "ws": ws,
        "occ": occ,
        "cs": cs,
        "field": lambda: PotentialField(cs, np.array([0.5, 0.5]), 1.0, 0.01, 0.3),
        "arm3": arm3,
        "cs3": build_cspace3(arm3, ws, 60.0),
        "scenario": scenario,
        "test": test,
        "roadmap": build_roadmap(test, 2, samples=6, k=2, seed=0),
        "notebook": nbformat.v4.new_notebook(),
        "explorer": arm_explorer(arm, ws),
    }


def o(key: str) -> Callable[[], Any]:
    """A factory of the tiny object ``key`` (a field is made afresh: it caches its grid)."""

    def make() -> Any:
        made = objects()[key]
        return made() if callable(made) and key == "field" else made

    make.__name__ = "<lambda>"
    return make


Q2 = np.array([0.5, 0.5])
PATH2 = np.array([[0.5, 0.5], [0.6, 0.5]])

# -- valid arguments, by public name ----------------------------------------------------------
# "module:Name" for a function or class, "module:Class.method" for a method; each value maps
# argument names to a value or to a zero-argument factory (called afresh for every call);
# "self" is the instance a method is called on. Arguments left out keep their defaults.

VALID: dict[str, dict[str, Any]] = {
    # kinematics, geometry
    "kinematics:Arm": {"l1": 1.0, "l2": 1.0, "base": (0.0, 0.0)},
    "kinematics:Arm.forward": {"self": o("arm"), "alpha": np.array([0.1, 0.2]), "beta": 0.3},
    "kinematics:Arm.inverse": {"self": o("arm"), "x": 60.0, "y": 40.0, "elbow": "up"},
    "geometry:Circle": {"center": (1.0, 2.0), "radius": 1.0},
    "geometry:Circle.segment_hits": {
        "self": lambda: objects()["ws"].obstacles[0],
        "p": np.array([0.0, 0.0]),
        "q": np.array([1.0, 1.0]),
    },
    "geometry:Circle.contains": {
        "self": lambda: objects()["ws"].obstacles[0],
        "points": np.array([0.0, 0.0]),
    },
    "geometry:Rectangle": {"xmin": 0.0, "xmax": 1.0, "ymin": 0.0, "ymax": 1.0},
    "geometry:Rectangle.segment_hits": {
        "self": lambda: __import__("course_lib").Rectangle(0, 1, 0, 1),
        "p": np.array([0.0, 0.0]),
        "q": np.array([1.0, 1.0]),
    },
    "geometry:Rectangle.contains": {
        "self": lambda: __import__("course_lib").Rectangle(0, 1, 0, 1),
        "points": np.array([0.0, 0.0]),
    },
    "geometry:Workspace": {"bounds": (0.0, 100.0, 0.0, 100.0), "obstacles": ()},
    "geometry:Workspace.segment_collides": {
        "self": o("ws"),
        "p": np.array([0.0, 0.0]),
        "q": np.array([1.0, 1.0]),
    },
    "geometry:Workspace.contains": {"self": o("ws"), "points": np.array([1.0, 1.0])},
    "geometry:contact_tolerance": {"coordinates": (1.0, 2.0)},
    # cspace
    "cspace:CSpace": {
        "occupied": o("occ"),
        "alphas": lambda: objects()["cs"].alphas,
        "betas": lambda: objects()["cs"].betas,
        "resolution_deg": 30.0,
        "arm": o("arm"),
        "workspace": o("ws"),
    },
    "cspace:CSpace.from_occupancy": {"occupied": o("occ")},
    "cspace:CSpace.cell_of": {"self": o("cs"), "q": Q2},
    "cspace:CSpace.q_of": {"self": o("cs"), "i": np.array([1, 2]), "j": 3},
    "cspace:CSpace.is_free": {"self": o("cs"), "q": Q2},
    "cspace:build_cspace": {"arm": o("arm"), "workspace": o("ws"), "resolution_deg": 30.0},
    "cspace:collides": {"arm": o("arm"), "workspace": o("ws"), "alpha": 0.5, "beta": 0.5},
    "cspace:grid_size": {"resolution_deg": 30.0},
    # results, potential, descent
    "result:PlanResult": {"status": "reached", "path": PATH2, "iterations": 1},
    "potential:PotentialField": {
        "cspace": o("cs"),
        "goal": Q2,
        "zeta": 1.0,
        "eta": 0.01,
        "rho0": 0.3,
        "aggregate": "max",
    },
    "potential:PotentialField.potential": {"self": o("field"), "q": Q2},
    "potential:PotentialField.force": {"self": o("field"), "q": Q2},
    "potential:PotentialField.potential_and_force": {"self": o("field"), "q": Q2},
    "potential:PotentialField.grid": {"self": o("field"), "budget_mib": 64.0},
    "descent:gradient_descent": {
        "field": o("field"),
        "start": np.array([2.0, 2.0]),
        "step": 0.1,
        "max_iters": 5,
        "tol": 0.01,
        "window": 3,
        "min_progress": 0.1,
    },
    "descent:DescentOptions": {
        "step": 0.1,
        "max_iters": 5,
        "tol": 0.01,
        "window": 3,
        "min_progress": 0.1,
    },
    "descent:descent_outcomes": {
        "field": o("field"),
        "starts": np.array([[2.0, 2.0], [1.0, 1.0]]),
        "step": 0.1,
        "max_iters": 5,
        "tol": 0.01,
        "window": 3,
        "min_progress": 0.1,
    },
    "descent:basin_map": {
        "field": o("field"),
        "step": 0.1,
        "max_iters": 5,
        "tol": 0.01,
        "window": 3,
        "min_progress": 0.1,
    },
    # wave-fronts
    "wavefront:wavefront": {"cspace": o("cs"), "goal": Q2, "wrap": False, "corner_cutting": True},
    "wavefront:wavefront_path": {
        "cspace": o("cs"),
        "start": Q2,
        "goal": np.array([0.0, 0.0]),
        "wrap": False,
        "corner_cutting": True,
    },
    "wavefront:wave_labels": {
        "occupied": o("occ"),
        "goal": (0, 0),
        "wrap": False,
        "corner_cutting": True,
    },
    "wavefront:wave_path": {
        "labels": lambda: __import__("course_lib").wave_labels(objects()["occ"], (0, 0)),
        "start": (2, 2),
        "wrap": False,
        "corner_cutting": True,
    },
    "wavefront:first_collision": {
        "arm": o("arm"),
        "workspace": o("ws"),
        "path": PATH2,
        "max_step_deg": 1.0,
    },
    "wavefront:moore_steps": {"ndim": 2},
    "weighted:moore_offsets": {"ndim": 2},
    "weighted:grid_graph": {"occupied": o("occ"), "wrap": False, "corner_cutting": True},
    "weighted:weighted_costs": {
        "occupied": o("occ"),
        "goal": (0, 0),
        "wrap": False,
        "corner_cutting": True,
    },
    "weighted:weighted_path": {
        "occupied": o("occ"),
        "start": (2, 2),
        "goal": (0, 0),
        "wrap": False,
        "corner_cutting": True,
    },
    "weighted:weighted_wavefront_path": {
        "cspace": o("cs"),
        "start": Q2,
        "goal": np.array([0.0, 0.0]),
        "wrap": False,
        "corner_cutting": True,
    },
    # memory
    "_budget:set_memory_budget": {"mib": lambda: __import__("course_lib").memory_budget()},
    "_budget:memory_budget": {},
    # (before the budget had a module of its own, the same functions lived in _validate)
    "_validate:set_memory_budget": {"mib": lambda: __import__("course_lib").memory_budget()},
    "_validate:memory_budget": {},
    "_budget:set_cache_budget": {"mib": lambda: __import__("course_lib")._budget.cache_budget()},
    "_budget:cache_budget": {},
    # three links, paths, roadmaps
    "arm3:Arm3": {"l1": 1.0, "l2": 1.0, "l3": 1.0, "base": (0.0, 0.0)},
    "arm3:Arm3.forward": {"self": o("arm3"), "q": np.array([0.1, 0.2, 0.3])},
    "arm3:Arm3.inverse": {"self": o("arm3"), "x": 30.0, "y": 70.0, "phi": 1.5, "elbow": "up"},
    "arm3:CSpace3": {
        "occupied": lambda: np.zeros((3, 3, 3), dtype=bool),
        "angles": lambda: np.arange(3) * (2 * np.pi / 3),
        "resolution_deg": 120.0,
        "arm": o("arm3"),
        "workspace": o("ws"),
    },
    "arm3:CSpace3.cell_of": {"self": o("cs3"), "q": np.array([0.1, 0.2, 0.3])},
    "arm3:CSpace3.q_of": {"self": o("cs3"), "cells": np.array([1, 2, 3])},
    "arm3:build_cspace3": {"arm": o("arm3"), "workspace": o("ws"), "resolution_deg": 60.0},
    "arm3:collides3": {
        "arm": o("arm3"),
        "workspace": o("ws"),
        "q": np.array([0.1, 0.2, 0.3]),
    },
    "paths:collision_test": {"arm": o("arm"), "workspace": o("ws")},
    "paths:joint_length": {"path": PATH2},
    "paths:tip_travel": {"arm": o("arm"), "path": PATH2},
    "paths:segments_clear": {
        "test": o("test"),
        "p": PATH2[:1],
        "q": PATH2[1:],
        "max_step_deg": 1.0,
    },
    "paths:dense_first_collision": {"test": o("test"), "path": PATH2, "max_step_deg": 1.0},
    "paths:shortcut": {"path": PATH2, "first_collision": lambda: lambda segment: None},
    "roadmap:Roadmap.query": {
        "self": o("roadmap"),
        "start": lambda: __import__("course_lib").scenarios.PATH_1.start_q(),
        "goal": lambda: __import__("course_lib").scenarios.PATH_1.goal_q(),
    },
    "roadmap:build_roadmap": {
        "test": o("test"),
        "ndim": 2,
        "samples": 6,
        "k": 2,
        "radius_deg": 60.0,
        "seed": 0,
        "max_step_deg": 1.0,
    },
    # scenarios
    "scenarios:Scenario": {
        "arm": o("arm"),
        "workspace": o("ws"),
        "start": (20.0, 70.0),
        "goal": (60.0, 40.0),
        "start_elbow": "up",
        "goal_elbow": "up",
        "zeta": 1.0,
        "eta": 0.01,
        "rho0": 0.3,
        "step": 0.02,
        "resolution_deg": 30.0,
        "aggregate": "max",
    },
    "scenarios:Scenario.start_q": {"self": o("scenario")},
    "scenarios:Scenario.goal_q": {"self": o("scenario")},
    "scenarios:Scenario.cspace": {"self": o("scenario")},
    "scenarios:Scenario.field": {"self": o("scenario"), "cspace": None},
    # beyond: the tables of notebook 08, on the smallest work they accept
    "beyond:format_table": {
        "rows": lambda: [{"a": 1.0}],
        "columns": lambda: [("a", "A", ".1f")],
    },
    "beyond:best_time": {"fn": lambda: lambda: None, "repeat": 1},
    # release
    "release:release_notebook": {"nb": o("notebook"), "name": "demo.ipynb"},
    "release:ReleaseStats": {"solutions": 0, "hidden_tests": 0, "outputs": 0},
    # plotting (each call's figure is closed after it)
    "plotting.workspace:draw_workspace": {"workspace": o("ws"), "legend": True},
    "plotting.workspace:draw_obstacles": {"workspace": o("ws")},
    "plotting.workspace:draw_arm": {
        "arm": o("arm"),
        "q": Q2,
        "fade": True,
        "color": "C0",
        "linestyle": "-",
        "label": "arm",
        "min_alpha": 0.15,
    },
    "plotting.workspace:arm_xy": {"arm": o("arm"), "q": Q2},
    "plotting.cspace:draw_cspace": {"cspace": o("cs"), "legend": True},
    "plotting.cspace:draw_occupied": {"cspace": o("cs"), "color": "0.6"},
    "plotting.cspace:mark_configs": {"start": Q2, "goal": np.array([1.0, 1.0]), "size": 1.0},
    "plotting.cspace:draw_basin_map": {
        "outcomes": lambda: np.full((12, 12), "reached"),
        "cspace": o("cs"),
        "legend": True,
    },
    "plotting.cspace:wavefront_layers": {
        "labels": lambda: __import__("course_lib").wave_labels(objects()["occ"], (0, 0)),
    },
    "plotting.cspace:draw_wavefront": {
        "labels": lambda: __import__("course_lib").wave_labels(objects()["occ"], (0, 0)),
        "cspace": o("cs"),
        "colorbar": True,
        "legend": True,
        "cmap": "viridis",
    },
    "plotting.cspace:zoom_cspace": {
        "paths": np.array([[0.5, 1.0], [1.5, 2.0]]),
        "margin": 10.0,
        "ticks": 30.0,
    },
    "plotting.field:clip_potential": {
        "potential": lambda: np.arange(144.0).reshape(12, 12),
        "clip": 50.0,
        "percentile": 90.0,
    },
    "plotting.field:draw_field": {
        "potential": lambda: np.arange(144.0).reshape(12, 12),
        "cspace": o("cs"),
        "kind": "contour",
        "clip": 50.0,
        "levels": 5,
        "colorbar": True,
        "cmap": "viridis",
        "filled": False,
    },
    "plotting.paths:path_deg_for_plot": {"path": PATH2},
    "plotting.paths:draw_path": {
        "path": PATH2,
        "color": "C1",
        "label": "path",
        "markers": True,
    },
    "plotting.paths:draw_path_workspace": {
        "arm": o("arm"),
        "path": PATH2,
        "poses": 2,
        "color": "C1",
        "label": "tip",
    },
    "plotting.paths:animate_path": {
        "arm": o("arm"),
        "workspace": o("ws"),
        "path": PATH2,
        "interval": 50,
        "max_frames": 2,
        "figsize": (2.0, 2.0),
        "dpi": 30.0,
    },
    "plotting.paths:draw_length_bars": {
        "lengths": lambda: {"PATH_1": {"wave": 1.0}},
        "ylabel": "length",
        "xlabel": "set-up",
        "missing": "none",
        "width": 0.8,
    },
    "plotting.three_link:draw_wave_contours": {
        "values": lambda: np.arange(144.0).reshape(12, 12),
        "resolution_deg": 30.0,
        "levels": lambda: [10.0, 50.0],
        "color": "C0",
        "label": "wave",
    },
    "plotting.three_link:draw_cspace3_slice": {"cspace": o("cs3"), "i": 1},
    "plotting.three_link:draw_arm3": {"arm": o("arm3"), "q": np.array([0.1, 0.2, 0.3])},
    "plotting.three_link:draw_roadmap": {"roadmap": o("roadmap")},
    "plotting.three_link:draw_joint_path": {"path": PATH2},
    "roadmap:Roadmap": {
        "nodes": lambda: objects()["roadmap"].nodes,
        "edges": lambda: objects()["roadmap"].edges,
        "test": o("test"),
        "k": 2,
        "radius": 1.0,
        "max_step_deg": 1.0,
        "draws": 6,
        "edges_tested": 1,
    },
    # the check authors' toolkit (the exercise checks themselves are not walked, see below)
    "checks.harness:CheckResult": {
        "name": "f",
        "state": "passed",
        "message": "right.",
        "output": "",
    },
    "checks.harness:as_number": {"value": 1.0, "fname": "f", "where": "for x = 1"},
    # (the student's value is judged, a verdict; the check author's fname, where are walked)
    "checks.harness:plain": {"value": 1.0, "fname": "f", "where": "for x = 1"},
    "checks.harness:as_point": {"value": (1.0, 2.0), "fname": "f", "where": "for x = 1"},
    "checks.harness:as_bool": {"value": True, "fname": "f", "where": "for x = 1"},
    "checks.harness:need_function": {"answer": lambda: len, "fname": "f"},
    # (call and run judge the student's fn, a verdict; the check author's fname, where walked)
    **{
        key: {"fn": lambda: lambda: 1.0, "fname": "f", "where": "for x = 1"}
        for key in ("checks.harness:call", "checks.common:run")
    },
    **{key: {"fn": lambda: len} for key in ("checks.harness:reference", "checks.common:reference")},
    "checks.common:line": {
        "start": (0.0, 0.0),
        "direction": (1.0, 0.0),
        "steps": 3,
        "step": 0.1,
    },
    "checks.common:wave_labels": {"occupied": o("occ"), "goal": (0, 0), "wrap": False},
    "audit:Finding": {"line": 1, "what": "a finding"},
    "audit:audit_source": {"source": "x = 1\n"},
    # widgets: the arm explorer and its events (the other explorers are skipped: slow)
    "widgets.arm:arm_explorer": {"arm": o("arm"), "workspace": o("ws")},
    # (these build an explorer in a second or more: walked, their valid call not made)
    "widgets.cspace:cspace_explorer": {"scenario": o("scenario")},
    "widgets.field:field_explorer": {"scenario": o("scenario")},
    "widgets.planners:descent_explorer": {"scenario": o("scenario")},
    "widgets.planners:wavefront_explorer": {"scenario": o("scenario")},
    "widgets.roadmap:roadmap_explorer": {
        "setup": "PATH_1",
        "samples": 20,
        "k": 3,
        "radius_deg": 60,
        "seed": 0,
    },
    "widgets._base:Explorer.value": {"self": o("explorer"), "name": "alpha_deg"},
    "widgets._base:Explorer.press": {"self": o("explorer"), "kind": "down", "px": 1.0, "py": 1.0},
    "widgets._base:Explorer.click": {
        "self": o("explorer"),
        "ax": lambda: objects()["explorer"].fig.axes[0],
        "x": 50.0,
        "y": 50.0,
    },
    "widgets._base:Explorer.invalidate": {"self": o("explorer"), "frame": False},
    "widgets._base:data_to_pixel": {
        "ax": lambda: _fresh_axes(),
        "x": 0.5,
        "y": 0.5,
    },
    "widgets._base:pixel_to_data": {"fig": lambda: _figure(), "px": 1.0, "py": 1.0},
}

# -- what is not walked, and why --------------------------------------------------------------

SKIPPED: dict[str, str] = {
    "release:main": "the command line (argv); its refusals are tested in test_release.py",
    "widgets._base:Explorer": "the explorers' base class, built by the *_explorer functions",
    "beyond:length_table": "runs every grid planner on the course's set-ups (seconds each)",
    "beyond:growth_table": "times C-space builds down to 1 degree (seconds)",
    "beyond:roadmap_table": "builds 20 roadmaps per set-up (seconds)",
    "scenarios:Scenario.descend": "takes **kwargs: gradient_descent's, walked there",
    "scenarios:Scenario.with_": "takes **changes: Scenario's own fields, walked there",
    "checks.harness:CheckResult.assert_passed": "takes no argument",
    "checks.harness:check": "a decorator factory; tested in test_checks_harness.py",
    "checks.common:forbidding": "a context manager over a student's globals",
    "checks.harness:forbidding": "a context manager over a student's globals",
    "checks.common:helper_note": "judges a student's helper: a verdict, not an error",
    "checks.common:with_note": "joins two verdict functions",
    "checks.common:matching_slip": "matches a student's answers to slips: a verdict",
    "checks.common:collect": "calls a student's function on cases: a verdict",
    "checks.common:scenarios": "takes no argument",
    # checks.harness's own __all__ (a4327af) lists the rest of the check authors' toolkit:
    # each judges or describes a student's value (a verdict, never an error) or takes nothing
    "checks.harness:strict": "takes no argument",
    "checks.harness:strict_reason": "takes no argument",
    # (plain, as_point, as_bool, need_function judge a student's value: a verdict, never an
    # error; their fname and where, the check author's words, are walked)
    "checks.harness:close": "compares a student's value: any value is True or False",
    **{
        f"checks.harness:{name}": "describes a student's value in a message: NaN and all"
        for name in ("clean", "show", "num", "vec", "deg", "config", "arm_text", "returned_none")
    },
    "audit:main": "the command line (argv)",
    "audit:audit_notebook": "takes any notebook object (nb: Any)",
    "audit:mark_tampered": "takes any notebook object (nb: Any), changed in place",
    "audit:AuditAnswers": "an nbconvert preprocessor (**kw traits)",
    "audit:AuditAnswers.preprocess": "nbconvert's preprocessor protocol",
    "audit:ClearWidgetState": "an nbconvert preprocessor (**kw traits)",
    "audit:ClearWidgetState.preprocess": "nbconvert's preprocessor protocol",
    "widgets._base:Explorer.set_values": "takes **values: the explorer's own controls",
    "widgets._base:Explorer.batch": "a context manager, no argument",
    "widgets._base:Explorer.on_pointer": "the pointer protocol behind press (walked)",
    "widgets._base:Explorer.drag": "a sequence of points; the pointer protocol (press walked)",
    "widgets._base:Explorer.animate": "takes *artists",
    "widgets._base:Explorer.layer": "takes *artists",
    "widgets._base:Explorer.forget": "takes *artists",
    "widgets._base:Explorer.draw": "takes no argument",
    "widgets._base:Explorer.lay_out": "takes no argument",
    "widgets._base:Explorer.png": "takes no argument",
    "widgets._base:Explorer.encoded": "takes no argument",
    "widgets._base:Explorer.render": "takes no argument",
    "widgets._base:Explorer.update": "takes no argument",
}
# The exercise checks take a student's function and by design never raise outside a grader
# (README, *For instructors*): a bad answer is a verdict, not an error. They are not walked;
# course_lib.checks.common and course_lib.checks.harness (the check authors' toolkit) are.
SKIPPED_MODULES = {
    "checks": "exercise checks: a verdict for any answer, never an error",
    **{
        f"checks.nb0{n}_{name}": "exercise checks: a verdict for any answer, never an error"
        for n, name in enumerate(
            [
                "kinematics",
                "configuration_space",
                "potential_fields",
                "gradient_descent",
                "local_minima",
                "wavefront",
                "comparing_planners",
                "beyond",
            ],
            start=1,
        )
    },
}

# -- the bad values of each kind of argument --------------------------------------------------


def _shaped_bad(valid: Any) -> dict[str, Any]:
    """NaN, inf, wrong shape and empty versions of a valid array argument."""
    arr = np.asarray(valid)
    out: dict[str, Any] = {}
    numeric = arr.dtype.kind in "iuf"
    if numeric and arr.size:
        nan = arr.astype(float)
        nan.flat[0] = NAN
        inf = arr.astype(float)
        inf.flat[0] = INF
        out["nan"], out["inf"] = nan, inf
    shape = arr.shape if arr.ndim else (1,)
    fill = arr.flat[0] if arr.size else 0
    out["wrong shape"] = np.full(shape[:-1] + (shape[-1] + 1,), fill, dtype=arr.dtype)
    out["empty"] = np.zeros((0,) + shape[1:], dtype=arr.dtype if numeric else float)
    return out


BAD: dict[str, Callable[[Any], dict[str, Any]]] = {
    "number": lambda v: {
        "nan": NAN,
        "inf": INF,
        "None": None,
        "str": "1",
        "bool": True,
        "wrong shape": [1.0, 2.0],
        "empty": [],
    },
    "integer": lambda v: {
        "None": None,
        "str": "3",
        "bool": True,
        "float": 2.5,
        "nan": NAN,
        "empty": [],
    },
    "flag": lambda v: {"str": "no", "None": None, "int": 1, "nan": NAN},
    "text": lambda v: {"None": None, "int": 1, "bool": True, "nan": NAN, "empty": ""},
    "array": lambda v: {"None": None, "str": "abc", "bool": True, **_shaped_bad(v)},
    "cells": lambda v: {"None": None, "str": "ab", "float": (0.5, 0.0), "bool": (True, False)},
    "object": lambda v: {"None": None, "str": "x", "number": 1.0, "nan": NAN},
    "callable": lambda v: {"None": None, "str": "x", "number": 1.0},
}

_OBJECT = re.compile(
    r"^(Arm|Arm3|Workspace|CSpace|CSpace3|PotentialField|Roadmap|Scenario|Axes|Figure|"
    r"NotebookNode|scenarios\.Scenario|Arm \| Arm3)( \| None)?$"
)


def kind(annotation: Any, valid: Any) -> str | None:
    """The kind of an argument from its annotation (a string), or None: not walked."""
    a = annotation if isinstance(annotation, str) else getattr(annotation, "__name__", "")
    a = a.strip()
    bare = a.removesuffix(" | None")
    if bare in ("float", "float | int", "int | float"):
        return "number"
    if bare == "int":
        return "integer"
    if bare == "bool":
        return "flag"
    if bare in ("str", "Elbow", "Aggregate") or bare.startswith("Literal["):
        return "text"
    if bare.startswith("tuple[int"):
        return "cells"
    if bare.startswith(("ArrayLike", "NDArray", "tuple[float", "Sequence[float]")):
        return "array"
    if bare.startswith(("Callable", "CollisionTest")):
        return "callable"
    if _OBJECT.match(a):
        return "object"
    return None


# -- the walk ---------------------------------------------------------------------------------


def _key(module: str, name: str) -> str:
    return f"{module.removeprefix('course_lib.')}:{name}"


@cache
def public_callables() -> dict[str, Callable[..., Any]]:
    """Every public function, class and method: "module:Name" to the object.

    A name re-exported by several modules is listed once, under the module that defines it.
    """
    out: dict[str, Callable[..., Any]] = {}
    for module in public_modules():
        for name in module.__all__:
            obj = getattr(module, name)
            if isinstance(obj, type) and issubclass(obj, BaseException):
                continue
            if isinstance(obj, types.GenericAlias) or not (
                inspect.isclass(obj) or inspect.isfunction(obj)
            ):
                continue  # a constant, a type alias (Obstacle, Target) or a colour map
            home = getattr(obj, "__module__", module.__name__) or module.__name__
            if not home.startswith("course_lib"):
                home = module.__name__
            key = _key(home, getattr(obj, "__name__", name) if home != module.__name__ else name)
            out.setdefault(key, obj)
            if inspect.isclass(obj):
                for attr, member in vars(obj).items():
                    if attr.startswith("_"):
                        continue
                    fn = (
                        member.__func__
                        if isinstance(member, (staticmethod, classmethod))
                        else member
                    )
                    if inspect.isfunction(fn):
                        out.setdefault(f"{key}.{attr}", getattr(obj, attr))
    return out


def _skipped(key: str) -> bool:
    module = key.split(":")[0]
    return key in SKIPPED or (module in SKIPPED_MODULES and key not in VALID)


class Hang(Exception):
    pass


def time_limit(seconds: float) -> contextlib.AbstractContextManager[None]:
    """Raise :class:`Hang` in the block once it has run ``seconds`` (the course's alarm)."""
    from course_lib.checks._sandbox import time_limit as alarm

    return alarm(seconds, Hang)


def _resolve(value: Any) -> Any:
    return value() if callable(value) and getattr(value, "__name__", "") == "<lambda>" else value


def call(key: str, fn: Callable[..., Any], args: dict[str, Any]) -> Any:
    """Call ``fn`` (``args["self"]`` first for a method) with keyword ``args``."""
    args = dict(args)
    target = fn
    if "self" in args:
        target = getattr(args.pop("self"), key.rsplit(".", 1)[1])
    params = inspect.signature(target).parameters
    if "ax" in params and "ax" not in args:  # one small axes, emptied, not a new figure
        args["ax"] = _fresh_axes()
    pos = []
    for name, p in params.items():
        if p.kind is p.VAR_POSITIONAL and name in args:
            value = args.pop(name)
            pos.extend(value if isinstance(value, tuple) else [value])
    try:
        with time_limit(3.0), np.errstate(all="ignore"):
            return target(*pos, **args)
    finally:
        if plt.get_fignums():
            plt.close("all")


@cache
def _figure() -> Any:
    from matplotlib.figure import Figure

    return Figure(figsize=(2, 2), dpi=20)


def _fresh_axes() -> Any:
    """The walk's one axes with what the last call drew taken away (clearing costs 50 ms)."""
    fig = _figure()
    if not fig.axes:
        fig.add_subplot()
    ax = fig.axes[0]
    for extra in fig.axes[1:]:  # colorbars
        extra.remove()
    for artist in [*ax.lines, *ax.collections, *ax.patches, *ax.images, *ax.texts]:
        artist.remove()
    if ax.get_legend() is not None:
        ax.get_legend().remove()
    return ax


def valid_args(key: str) -> dict[str, Any]:
    return {name: _resolve(v) for name, v in VALID[key].items()}


def cases() -> list[tuple[str, str, str]]:
    """(public name, argument, bad label) for every bad call of the walk."""
    out = []
    for key, fn in public_callables().items():
        if _skipped(key) or key not in VALID:
            continue
        target_params = _params(key, fn)
        for name, p in target_params.items():
            if name not in VALID[key] or name == "self":
                continue
            k = kind(p.annotation, None)
            if k is None:
                continue
            valid = _resolve(VALID[key][name])
            for label in BAD[k](valid):
                if label in NOT_BAD.get((key, name), ((), ""))[0]:
                    continue
                if label == "None" and (
                    p.default is None or "None" in str(p.annotation) or valid is None
                ):
                    continue  # None is a valid value of this argument
                out.append((key, name, label))
    return out


def _params(key: str, fn: Callable[..., Any]) -> dict[str, inspect.Parameter]:
    if "." in key.split(":")[1]:
        cls_name, method = key.split(":")[1].rsplit(".", 1)
        fn = inspect.getattr_static(_owner(key), method)
        fn = fn.__func__ if isinstance(fn, (staticmethod, classmethod)) else fn
    params = dict(inspect.signature(fn).parameters)
    params.pop("self", None)
    params.pop("cls", None)
    return params


def _owner(key: str) -> type:
    module, name = key.split(":")
    import importlib

    return getattr(importlib.import_module(f"course_lib.{module}"), name.split(".")[0])


def outcome(key: str, name: str, label: str) -> str | None:
    """None when the bad call is refused as it should be; else what happens, in words."""
    fn = public_callables()[key]
    args = valid_args(key)
    k = kind(_params(key, fn)[name].annotation, None)
    assert k is not None
    args[name] = BAD[k](args[name])[label]
    try:
        got = call(key, fn, args)
    except Hang:
        return "runs for over 3 s"
    except (TypeError, ValueError) as exc:
        if re.search(rf"(?<![A-Za-z0-9_]){re.escape(name)}(?![A-Za-z0-9_])", str(exc)):
            return None
        return f"{type(exc).__name__} not naming it"
    except Exception as exc:  # noqa: BLE001 (what happens is the point)
        return type(exc).__name__
    del got
    return "accepted"


# -- values of a bad kind that are right for one argument -------------------------------------
# (public name, argument) -> the labels that are valid there, and why

NOT_BAD: dict[tuple[str, str], tuple[tuple[str, ...], str]] = {
    **{
        ("kinematics:Arm.forward", arg): (("wrong shape", "empty"), "any shape broadcasting")
        for arg in ("alpha", "beta")
    },
    **{
        ("kinematics:Arm.inverse", arg): (("wrong shape", "empty"), "any shape broadcasting")
        for arg in ("x", "y")
    },
    ("wavefront:wave_labels", "occupied"): (("wrong shape",), "a grid of any shape"),
    ("weighted:grid_graph", "occupied"): (("wrong shape",), "a grid of any shape"),
    ("weighted:weighted_costs", "occupied"): (("wrong shape",), "a grid of any shape"),
    ("weighted:weighted_path", "occupied"): (("wrong shape",), "a grid of any shape"),
    ("checks.common:wave_labels", "occupied"): (("wrong shape",), "a grid of any shape"),
    ("checks.harness:CheckResult", "output"): (("empty",), "nothing printed: the default"),
    **{
        (key, "fn"): (("None", "str", "number"), "the student's: not a function is a Fail")
        for key in ("checks.harness:call", "checks.common:run")
    },
    ("paths:joint_length", "path"): (("wrong shape",), "a path of any number of joints"),
    ("paths:shortcut", "path"): (("wrong shape",), "a path of any number of joints"),
    ("result:PlanResult", "path"): (("wrong shape",), "a path of any number of joints"),
    **{
        ("cspace:collides", arg): (("wrong shape", "empty"), "any shape broadcasting")
        for arg in ("alpha", "beta")
    },
    ("cspace:CSpace.q_of", "i"): (("wrong shape", "empty"), "any shape broadcasting with j"),
    ("cspace:CSpace.q_of", "j"): (("wrong shape",), "any shape broadcasting with i"),
    ("descent:descent_outcomes", "starts"): (("empty",), "no starts: no outcomes"),
    ("roadmap:Roadmap", "edges"): (("empty",), "a roadmap without edges"),
    ("_budget:set_memory_budget", "mib"): (("inf",), "math.inf turns the guard off"),
    ("_validate:set_memory_budget", "mib"): (("inf",), "math.inf turns the guard off"),
    ("potential:PotentialField.grid", "budget_mib"): (("inf",), "math.inf: no guard"),
    ("audit:audit_source", "source"): (("empty",), "an empty cell"),
    ("widgets.roadmap:roadmap_explorer", "radius_deg"): (("float",), "a radius of 2.5 deg"),
    ("_budget:set_cache_budget", "mib"): (("inf",), "math.inf: the caches unbounded"),
    ("plotting.cspace:draw_wavefront", "cmap"): (("None",), "matplotlib's default colour map"),
    ("plotting.field:draw_field", "cmap"): (("None",), "matplotlib's default colour map"),
    ("plotting.cspace:wavefront_layers", "labels"): (("wrong shape",), "a grid of any 2-D shape"),
    ("plotting.field:clip_potential", "potential"): (
        ("inf", "wrong shape"),
        "inf on obstacle cells is what is clipped; any shape",
    ),
    ("plotting.field:draw_field", "potential"): (("inf",), "inf on obstacle cells, clipped"),
    **{
        ("plotting.paths:draw_length_bars", arg): (("empty",), "no text")
        for arg in ("xlabel", "ylabel", "missing")
    },
    **{
        (where, "color"): (("None",), "matplotlib's next colour of the cycle")
        for where in (
            "plotting.paths:draw_path",
            "plotting.paths:draw_path_workspace",
            "plotting.workspace:draw_arm",
        )
    },
    ("plotting.workspace:draw_arm", "linestyle"): (
        ("None", "empty"),
        "matplotlib's: None the default line style, an empty string no line",
    ),
    ("plotting.three_link:draw_joint_path", "path"): (
        ("wrong shape",),
        "a path of any number of joints",
    ),
    ("plotting.three_link:draw_wave_contours", "values"): (
        ("inf", "wrong shape"),
        "+inf marks the cells with no wave (left out); a grid of any 2-D shape",
    ),
}

# -- what does not hold today (the owners of these modules fix them; the table must shrink) ---
# (public name, argument) -> "bad values: what happens today; ..." (the labels of BAD before
# each colon are compared; the words after it say what happens, for the owner).
# Regenerate with `python tests/test_bad_inputs.py`; an entry that starts to hold fails
# test_the_bad_input_walk until it is removed.

KNOWN_FAILURES: dict[tuple[str, str], str] = {}


def known_labels(entry: str) -> set[str]:
    """The bad-value labels of one KNOWN_FAILURES entry."""
    return {
        label.strip()
        for group in entry.split("; ")
        for label in group.split(": ", 1)[0].split(", ")
    }


def describe(failures: dict[str, str]) -> str:
    """One KNOWN_FAILURES entry: labels with the same outcome together."""
    by_outcome: dict[str, list[str]] = {}
    for label, what in failures.items():
        by_outcome.setdefault(what, []).append(label)
    return "; ".join(f"{', '.join(labels)}: {what}" for what, labels in by_outcome.items())


def _entry_source(where: tuple[str, str], text: str) -> str:
    """A KNOWN_FAILURES line (or lines, within 100 columns) as Python source."""
    line = f"    {where!r}: {text!r},"
    if len(line) <= 100:
        return line
    parts, chunk = [], ""
    for group in text.split("; "):
        piece = group if not chunk else f"; {group}"
        if chunk and len(chunk) + len(piece) > 84:
            parts.append(chunk)
            chunk = piece
        else:
            chunk += piece
    parts.append(chunk)
    body = "\n".join(f"        {p!r}" for p in parts)
    return f"    {where!r}: (\n{body}\n    ),"


# -- the tests --------------------------------------------------------------------------------


def test_every_public_name_is_walked_or_skipped_with_a_reason():
    # (an entry of VALID or SKIPPED for a name this version lacks is harmless: not walked)
    missing = [k for k in public_callables() if k not in VALID and not _skipped(k)]
    assert not missing, f"give these valid arguments in VALID or a reason in SKIPPED: {missing}"


# valid calls too slow for this file (each builds an explorer; test_widgets*.py build them)
SLOW_VALID = {
    "widgets.cspace:cspace_explorer",
    "widgets.field:field_explorer",
    "widgets.planners:descent_explorer",
    "widgets.planners:wavefront_explorer",
    "widgets.roadmap:roadmap_explorer",
}


@pytest.mark.parametrize("key", sorted(set(VALID) - SLOW_VALID))
def test_the_valid_arguments_are_valid(key):
    if key not in public_callables():
        pytest.skip(f"{key} is not public in this version of course_lib")
    call(key, public_callables()[key], valid_args(key))


def walk() -> dict[tuple[str, str], dict[str, str]]:
    """(public name, argument) -> {bad label: what happens} for every bad call not refused."""
    failures: dict[tuple[str, str], dict[str, str]] = {}
    for key, name, label in cases():
        got = outcome(key, name, label)
        if got is not None:
            failures.setdefault((key, name), {})[label] = got
    return failures


def test_the_bad_input_walk():
    failures = walk()
    new, fixed = {}, {}
    modules = {k.split(":")[0] for k in public_callables()}
    known_here = {k for k in KNOWN_FAILURES if k[0].split(":")[0] in modules}
    for where in sorted(set(failures) | known_here):
        now = set(failures.get(where, {}))
        known = known_labels(KNOWN_FAILURES[where]) if where in KNOWN_FAILURES else set()
        if now - known:
            new[where] = describe({k: v for k, v in failures[where].items() if k not in known})
        if known - now:
            fixed[where] = ", ".join(sorted(known - now))
    assert not new, "bad input not refused with a sentence naming the argument:\n" + "\n".join(
        f"    {k!r}: {v!r}," for k, v in new.items()
    )
    assert not fixed, "these hold now: take them out of KNOWN_FAILURES:\n" + "\n".join(
        f"    {k!r}: {v}" for k, v in fixed.items()
    )


def test_the_known_failures_name_only_walked_cases():
    walked = {(key, name) for key, name, _ in cases()}
    modules = {k.split(":")[0] for k in public_callables()}
    assert not [k for k in KNOWN_FAILURES if k not in walked and k[0].split(":")[0] in modules]


if __name__ == "__main__":  # python tests/test_bad_inputs.py: print today's KNOWN_FAILURES
    print("KNOWN_FAILURES: dict[tuple[str, str], str] = {")
    for where, got in sorted(walk().items()):
        print(_entry_source(where, describe(got)))
    print("}")


# -- shared arrays: read-only for good ------------------------------------------------------
# Every array constant a public module hands out is over immutable memory (the shared
# course_lib._validate.readonly), so no caller can make it writeable and change it for the
# next. Exceptions, while their owners switch to readonly (none today; the set must shrink):
WRITEABLE_TODAY: set[str] = set()


def public_arrays() -> dict[str, np.ndarray]:
    out = {}
    for module in public_modules():
        for name in module.__all__:
            value = getattr(module, name)
            if isinstance(value, np.ndarray):
                out.setdefault(f"{module.__name__.removeprefix('course_lib.')}:{name}", value)
    return out


def _can_be_made_writeable(a: np.ndarray) -> bool:
    for owner in (a, a.base):
        if isinstance(owner, np.ndarray):
            try:
                np.ndarray.setflags(owner, write=True)
            except ValueError:
                continue
            np.ndarray.setflags(owner, write=False)  # put it back: this test changes nothing
            return True
    return False


def test_public_arrays_are_read_only_for_good():
    arrays = public_arrays()
    assert "arm3:START3" in arrays and "arm3:GOAL3" in arrays
    writeable = {k for k, a in arrays.items() if _can_be_made_writeable(a)}
    assert writeable <= WRITEABLE_TODAY, f"make these read-only with readonly(): {writeable}"
    assert not (WRITEABLE_TODAY & set(arrays)) - writeable, "these hold now: take them out"


# The arrays that objects of the library hold and hand out (a C-space's grid, a roadmap's
# nodes, a plan's path, ...) are read-only for good too. Exceptions while their owners
# switch to readonly (the set must shrink):
WRITEABLE_FIELDS_TODAY: set[str] = set()


def object_arrays() -> dict[str, np.ndarray]:
    from course_lib.wavefront import wavefront_path

    made = objects()
    holders = {
        "CSpace": made["cs"],
        "CSpace3": made["cs3"],
        "PotentialField": o("field")(),
        "Roadmap": made["roadmap"],
        "PlanResult": wavefront_path(made["cs"], Q2, np.zeros(2)),
    }
    out = {}
    for cls, obj in holders.items():
        for name, value in vars(obj).items():
            if isinstance(value, np.ndarray) and not name.startswith("_"):
                out[f"{cls}.{name}"] = value
    return out


def test_arrays_held_by_library_objects_are_read_only_for_good():
    arrays = object_arrays()
    assert {"CSpace3.occupied", "CSpace3.angles", "Roadmap.nodes"} <= set(arrays)
    writeable = {k for k, a in arrays.items() if _can_be_made_writeable(a)}
    assert writeable <= WRITEABLE_FIELDS_TODAY, f"make these read-only with readonly(): {writeable}"
    assert not (WRITEABLE_FIELDS_TODAY & set(arrays)) - writeable, "these hold now: take them out"
