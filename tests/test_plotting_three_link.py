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
