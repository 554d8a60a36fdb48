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


def test_builder_arguments_are_checked_naming_them():
    import math

    import pytest

    for kwargs, error, name in [
        ({"radius_deg": math.nan}, ValueError, "radius_deg"),
        ({"radius_deg": 1000}, ValueError, "radius_deg"),
        ({"samples": 100.5}, TypeError, "samples"),
        ({"samples": 5}, ValueError, "samples"),
        ({"k": "3"}, TypeError, "k"),
        ({"seed": -1}, ValueError, "seed"),
        ({"setup": 3}, TypeError, "setup"),
        ({"setup": "PATH_9"}, ValueError, "setup"),
    ]:
        with pytest.raises(error, match=name):
            roadmap_explorer(**kwargs)
    assert roadmap_explorer(radius_deg=62.4).value("radius_deg") == 62  # the slider's unit
    w = roadmap_explorer(samples=60)
    with pytest.raises(TypeError, match="samples must be a whole number"):
        w.set_values(samples=70.5)
    w.set_values(samples=10_000)  # clipped, as the slider does
    assert w.value("samples") == 600 and w.ok


def test_a_change_of_k_or_the_radius_tests_no_edge_and_gives_the_fresh_roadmap(monkeypatch):
    import course_lib.roadmap as R

    tested = []
    clear = R.segments_clear
    monkeypatch.setattr(
        R,
        "segments_clear",
        lambda test, p, q, **kw: (tested.append(len(p)), clear(test, p, q, **kw))[1],
    )
    w = roadmap_explorer(samples=150, seed=2)
    s = scenarios.PATH_1
    test = collision_test(s.arm, s.workspace)
    for name, value in [("k", 6), ("radius_deg", 40), ("k", 10), ("radius_deg", 60)]:
        tested.clear()
        w.controls[name].value = value
        # no roadmap edge tested: only the query's links of start and goal (k at most each)
        assert len(tested) == 2 and sum(tested) <= 2 * w.value("k"), (name, value, tested)
        rm = build_roadmap(
            test, 2, samples=150, seed=2, k=w.value("k"), radius_deg=w.value("radius_deg")
        )
        np.testing.assert_array_equal(w.roadmap.edges, rm.edges)
    tested.clear()
    w.controls["k"].value = 11  # one more neighbour: only the new candidates
    assert 2 * 11 < sum(tested) < len(w.roadmap.edges) / 3


def _wrapped_length_deg(path: np.ndarray) -> float:
    """The path's length in the joints, degrees, each step the short way round."""
    d = np.diff(np.degrees(path), axis=0)
    d = (d + 180.0) % 360.0 - 180.0
    return float(np.hypot(d[:, 0], d[:, 1]).sum())


def test_the_status_line_names_the_ends_the_outcome_and_the_length():
    import re

    w = roadmap_explorer(samples=120, seed=3)
    s = scenarios.PATH_1
    text = w.message
    for name, q in (("start", s.start_q()), ("goal", s.goal_q())):
        a, b = np.degrees(np.mod(q, 2 * np.pi))
        assert f"the {name} ({a:.0f}, {b:.0f}) deg" in text, text
    path = w.result.path
    m = re.search(r"a path of (\d+) segments joins .*: (\d+) deg in the joints", text)
    assert m, text
    from course_lib.paths import shortcut

    shown = shortcut(path, lambda p: first_collision(s.arm, s.workspace, p))
    assert int(m.group(1)) == len(shown) - 1
    assert abs(int(m.group(2)) - _wrapped_length_deg(shown)) <= 0.5
    assert "the dense re-check finds no collision" in text
    w.controls["radius_deg"].value = 5
    assert not w.ok and "does not join the start" in w.message


def test_the_explorer_imports_no_private_name_of_the_plotting_helpers():
    import ast
    from pathlib import Path

    import course_lib.widgets.roadmap as mod

    tree = ast.parse(Path(mod.__file__).read_text(encoding="utf-8"))
    private = [
        alias.name
        for node in ast.walk(tree)
        if isinstance(node, ast.ImportFrom) and "plotting" in (node.module or "")
        for alias in node.names
        if alias.name.startswith("_")
    ]
    assert private == []


def test_the_browser_benchmark_times_real_sliders_of_every_explorer():
    """Each row of its explorer table names a slider the explorer has (the page finds the
    slider by that label); the roadmap explorer's three are among them."""
    import sys
    from pathlib import Path

    from course_lib import widgets

    sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "benchmarks"))
    try:
        import bench_widgets_browser as bench
    finally:
        sys.path.pop(0)
    rows = {name: (build, description) for name, build, description, _ in bench.EXPLORERS[1:]}
    for name in ("roadmap_k", "roadmap_samples", "roadmap_radius"):
        assert rows[name][0].startswith("widgets.roadmap_explorer("), name
    # a slider walked to and fro changes the roadmap at every step of the walk, so every
    # change paints a new figure and is timed
    w = eval(rows["roadmap_radius"][0], {"widgets": widgets})
    low, high = bench.BOUNCE["radius (deg)"]
    assert w.controls["radius_deg"].value == low
    edges = [len(w.roadmap.edges)]
    for value in range(low + 5, high + 1, 5):
        w.controls["radius_deg"].value = value
        edges.append(len(w.roadmap.edges))
    assert all(a < b for a, b in zip(edges, edges[1:])), edges
    for name, (build, description) in rows.items():
        w = eval(build, {"widgets": widgets})
        labels = [c.description for c in w.controls.values() if hasattr(c, "step")]
        assert description in labels, (name, description, labels)


def test_every_slider_and_menu_of_the_explorers_is_made_by_one_factory():
    """No explorer module builds a slider or a menu itself (the roadmap's had a slider
    factory of its own): each goes through ``_base._slider`` or ``_base._dropdown``, so all
    carry the same label and control widths."""
    import ast
    from pathlib import Path

    import course_lib.widgets as pkg

    folder = Path(pkg.__file__).parent
    made_here = {
        (path.name, node.lineno)
        for path in sorted(folder.glob("*.py"))
        if path.name != "_base.py"
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8")))
        if isinstance(node, ast.Call)
        and isinstance(node.func, ast.Attribute)
        and node.func.attr in ("FloatSlider", "IntSlider", "Dropdown")
    }
    assert made_here == set()
    arm = pkg.arm_explorer().controls["alpha_deg"]
    w = roadmap_explorer(samples=100)
    for name in ("samples", "k", "radius_deg", "seed"):
        c = w.controls[name]
        assert type(c).__name__ == "IntSlider" and not c.continuous_update, name
        assert c.style.description_width == arm.style.description_width, name
        assert c.layout.width == arm.layout.width, name
