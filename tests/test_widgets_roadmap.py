"""The roadmap explorer: it renders, follows its controls, says why when there is no path.

The path it shows is compared with a roadmap built here with the same settings, and
re-checked densely.
"""

from __future__ import annotations

import numpy as np

from course_lib import scenarios
from course_lib.paths import collision_test
from course_lib.roadmap import build_roadmap
from course_lib.wavefront import first_collision
from course_lib.widgets import roadmap_explorer


def png_of(w) -> bytes:
    return w.png()  # the figure as last rendered


def test_renders_and_the_path_is_the_roadmaps():
    w = roadmap_explorer(samples=120, seed=3)
    assert w.ok and png_of(w).startswith(b"\x89PNG")
    s = scenarios.PATH_1
    rm = build_roadmap(collision_test(s.arm, s.workspace), 2, samples=120, seed=3)
    np.testing.assert_array_equal(w.roadmap.nodes, rm.nodes)
    np.testing.assert_array_equal(w.result.path, rm.query(s.start_q(), s.goal_q()).path)
    assert first_collision(s.arm, s.workspace, w.result.path) is None
    assert f"{len(rm.nodes)} nodes, {len(rm.edges)} of" in w.message


def test_controls_redraw_and_a_bad_combination_recovers():
    w = roadmap_explorer(samples=100)
    first = png_of(w)
    w.controls["seed"].value = 7
    assert w.ok and png_of(w) != first
    w.controls["radius_deg"].value = 5
    assert not w.ok and "does not join" in w.message
    w.controls["radius_deg"].value = 60
    assert w.ok


def test_every_set_up_and_the_shortcut_toggle():
    w = roadmap_explorer(samples=150)
    for name in ("PATH_2", "PATH_3", "LOCAL_MINIMUM"):
        w.controls["setup"].value = name
        assert w.ok, w.message
        assert w.ax_cs.get_xlabel() == "alpha (deg)" and w.ax_ws.get_xlabel() == "x (units)"
    long = w.message
    w.controls["shorten"].value = False
    assert w.ok and w.message != long
