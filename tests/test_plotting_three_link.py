"""Figures of notebook 08: what is drawn is what the library computed, axes labelled."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg", force=False)

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402

from course_lib import scenarios  # noqa: E402
from course_lib.arm3 import ARM3, GOAL3, START3, build_cspace3  # noqa: E402
from course_lib.paths import collision_test  # noqa: E402
from course_lib.plotting.three_link import (  # noqa: E402
    _segments_deg,
    draw_arm3,
    draw_cspace3_slice,
    draw_joint_path,
    draw_roadmap,
    draw_wave_contours,
)
from course_lib.roadmap import build_roadmap  # noqa: E402
from course_lib.weighted import weighted_costs  # noqa: E402


@pytest.fixture(autouse=True)
def close_figures():
    yield
    plt.close("all")


def test_slice_shows_the_grid_and_the_path_cells_on_it():
    cs = build_cspace3(ARM3, scenarios.WORKSPACE, 10)
    cells = np.array([[9, 0, 0], [9, 3, 4], [10, 1, 1]])
    img, marks = draw_cspace3_slice(cs, 9, path_cells=cells)
    np.testing.assert_array_equal(np.asarray(img.get_array()), cs.occupied[9].T)
    np.testing.assert_allclose(marks.get_xdata(), [0, 30])
    np.testing.assert_allclose(marks.get_ydata(), [0, 40])
    assert img.axes.get_xlabel() == "q2 (deg)" and img.axes.get_ylabel() == "q3 (deg)"


def test_arm3_is_drawn_through_its_joints():
    (line,) = draw_arm3(ARM3, START3)
    want = np.vstack([ARM3.base, *ARM3.forward(START3)])
    np.testing.assert_allclose(np.column_stack(line.get_data()), want)
    assert len(draw_arm3(ARM3, np.stack([START3, GOAL3]))) == 2


def test_roadmap_edges_across_the_seam_are_drawn_on_both_sides():
    segs = _segments_deg(np.radians([[350.0, 10.0]]), np.radians([[10.0, 20.0]]))
    np.testing.assert_allclose(segs[0], [[350, 10], [370, 20]])
    np.testing.assert_allclose(segs[1], [[-10, 10], [10, 20]])
    s = scenarios.PATH_1
    rm = build_roadmap(collision_test(s.arm, s.workspace), 2, samples=40)
    lines, dots = draw_roadmap(rm)
    np.testing.assert_allclose(np.column_stack(dots.get_data()), np.degrees(rm.nodes))
    # the edges are one line, its segments separated by NaNs: every edge is one of them
    assert isinstance(lines, Line2D) and lines.get_label() == "edges"
    xy = np.column_stack(lines.get_data())
    pieces = [p for p in np.split(xy, np.flatnonzero(np.isnan(xy[:, 0]))) if len(p)]
    pieces = [p[~np.isnan(p[:, 0])] for p in pieces]
    pieces = [p for p in pieces if len(p)]
    assert all(len(p) == 2 for p in pieces)
    assert len(pieces) >= len(rm.edges)
    starts = {tuple(np.round(p[0], 6)) for p in pieces}
    for i, _ in rm.edges:
        assert tuple(np.round(np.degrees(rm.nodes[i]), 6)) in starts
    with pytest.raises(ValueError, match="two-joint"):
        draw_roadmap(build_roadmap(lambda q: np.zeros(q.shape[:-1], bool), 3, samples=5))


def test_contours_and_joint_path_have_labelled_axes():
    cost = weighted_costs(np.zeros((20, 20), dtype=bool), (10, 10))
    cs, proxy = draw_wave_contours(cost, resolution_deg=2, levels=[4], label="weighted")
    assert proxy.get_label() == "weighted" and cs.axes.get_xlabel() == "alpha (deg)"
    lines = draw_joint_path(np.radians([[350.0, 0, 0], [10.0, 0, 0]]))
    np.testing.assert_allclose(lines[0].get_ydata(), [350, 370])  # unwrapped, the short way
    assert lines[0].axes.get_ylabel() == "joint angle (deg)"


# -- issue 24: bad arguments refused at the entry, naming them, before any figure is made ---
_NAN = float("nan")


def _bad_calls():
    cs = build_cspace3(ARM3, scenarios.WORKSPACE, 60)  # 6 slices
    s = scenarios.PATH_1
    rm = build_roadmap(collision_test(s.arm, s.workspace), 2, samples=10, seed=0)
    grid = np.arange(16.0).reshape(4, 4)
    return [
        (lambda: draw_arm3(None, START3), TypeError, "arm must be an Arm3"),
        (lambda: draw_arm3(s.arm, START3), TypeError, "arm must be an Arm3"),  # two links
        (lambda: draw_arm3(ARM3, "abc"), TypeError, "q must be finite configurations"),
        (lambda: draw_arm3(ARM3, [_NAN, 0, 0]), ValueError, "q must be finite configurations"),
        (lambda: draw_arm3(ARM3, [0.0, 0.0]), ValueError, "q must be finite configurations"),
        (lambda: draw_arm3(ARM3, np.zeros((2, 2, 3))), ValueError, "q must be one config"),
        (lambda: draw_cspace3_slice(None, 1), TypeError, "cspace must be a CSpace3"),
        (lambda: draw_cspace3_slice(cs, "x"), TypeError, "i must be an integer"),
        (lambda: draw_cspace3_slice(cs, 1.0), TypeError, "i must be an integer"),
        (lambda: draw_cspace3_slice(cs, True), TypeError, "i must be an integer"),
        (lambda: draw_cspace3_slice(cs, 6), ValueError, r"i must be an integer in \[0, 5\]"),
        (lambda: draw_cspace3_slice(cs, -1), ValueError, r"i must be an integer in \[0, 5\]"),
        (lambda: draw_cspace3_slice(cs, 1, path_cells=[[0.5, 0, 0]]), TypeError, "path_cells"),
        (lambda: draw_cspace3_slice(cs, 1, path_cells=[[1, 0]]), ValueError, "path_cells"),
        (lambda: draw_cspace3_slice(cs, 1, path_cells=[[1, 0, 6]]), ValueError, "path_cells"),
        (lambda: draw_roadmap(None), TypeError, "roadmap must be a Roadmap"),
        (lambda: draw_roadmap(rm, path=[[_NAN, 0.0]]), ValueError, "path must be finite conf"),
        (lambda: draw_roadmap(rm, path=np.zeros((3, 3))), ValueError, "path must be finite conf"),
        (lambda: draw_roadmap(rm, path=np.zeros((1, 2, 2))), ValueError, "path must be a path"),
        (lambda: draw_roadmap(rm, path="abc"), TypeError, "path must be finite conf"),
        (lambda: draw_joint_path(None), TypeError, "path must be a path"),
        (lambda: draw_joint_path([[0.0, np.inf, 0.0]]), ValueError, "path must be a path"),
        (lambda: draw_joint_path(np.zeros((0, 3))), ValueError, "path must be a path"),
        (lambda: draw_joint_path(np.zeros((2, 3)), names=["a", "b"]), ValueError, "names"),
        (lambda: draw_joint_path(np.zeros((2, 3)), names="abc"), TypeError, "names"),
        (lambda: draw_wave_contours("abc", resolution_deg=1, levels=[1]), TypeError, "values"),
        (lambda: draw_wave_contours(grid * _NAN, resolution_deg=1, levels=[1]), ValueError, "val"),
        (lambda: draw_wave_contours(-np.inf + grid, resolution_deg=1, levels=[1]), ValueError, "v"),
        (lambda: draw_wave_contours(grid[:1], resolution_deg=1, levels=[1]), ValueError, "values"),
        (lambda: draw_wave_contours(grid, resolution_deg=_NAN, levels=[1]), ValueError, "resol"),
        (lambda: draw_wave_contours(grid, resolution_deg=True, levels=[1]), TypeError, "resol"),
        (lambda: draw_wave_contours(grid, resolution_deg=0, levels=[1]), ValueError, "resol"),
        (lambda: draw_wave_contours(grid, resolution_deg=1, levels=[]), ValueError, "levels"),
        (lambda: draw_wave_contours(grid, resolution_deg=1, levels=[5, 3]), ValueError, "levels"),
        (lambda: draw_wave_contours(grid, resolution_deg=1, levels=[_NAN]), ValueError, "levels"),
        (lambda: draw_wave_contours(grid, resolution_deg=1, levels=None), TypeError, "levels"),
        (
            lambda: draw_wave_contours(grid, resolution_deg=1, levels=[1], color=None),
            TypeError,
            "c",
        ),
        (lambda: draw_wave_contours(grid, resolution_deg=1, levels=[1], label=""), ValueError, "l"),
        (lambda: draw_wave_contours(grid, resolution_deg=1, levels=[1], label=3), TypeError, "l"),
        (lambda: draw_wave_contours(grid, resolution_deg=1, levels=[1], ax="ax"), TypeError, "ax"),
    ]


def test_bad_arguments_are_refused_naming_them_before_a_figure_is_made():
    plt.close("all")
    for k, (bad, error, words) in enumerate(_bad_calls()):
        with pytest.raises(error, match=words):
            bad()
        assert not plt.get_fignums(), f"call {k} made a figure before refusing"


def test_a_wave_with_unreached_cells_is_drawn_without_them():
    occ = np.zeros((20, 20), dtype=bool)
    occ[5:15, 9:11] = True  # a wall: its cells are +inf
    cost = weighted_costs(occ, (2, 10))
    assert np.isinf(cost).any()
    (cs,) = draw_wave_contours(cost, resolution_deg=2, levels=[4, 8])
    assert list(cs.levels) == [4, 8]
    # the wall's cells are left out: every vertex lies in a grid square of four reached cells
    # grid units; a level's segments are a list of arrays (matplotlib 3.9+) or, on 3.8, one
    # array when the level has a single segment
    segments = [s for level in cs.allsegs for s in (level if isinstance(level, list) else [level])]
    xy = np.concatenate([np.reshape(s, (-1, 2)) for s in segments]) / 2
    assert len(xy) > 10
    lo, hi = np.floor(xy + 1e-9).astype(int), np.ceil(xy - 1e-9).astype(int)
    for i in (lo[:, 0], hi[:, 0]):
        for j in (lo[:, 1], hi[:, 1]):
            assert not occ[i, j].any()


def test_an_empty_roadmap_path_draws_an_empty_collection():
    """The roadmap explorer passes ``nodes[:0]`` when no path is found, to keep its artists."""
    s = scenarios.PATH_1
    rm = build_roadmap(collision_test(s.arm, s.workspace), 2, samples=10, seed=0)
    lines, dots, route = draw_roadmap(rm, path=rm.nodes[:0])
    assert route.get_label() == "path" and len(route.get_segments()) == 0
