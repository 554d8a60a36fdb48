"""The explorers, built headless and driven through their controls as a student would."""

from __future__ import annotations

import re

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402
from ipywidgets import FloatSlider as W_FloatSlider  # noqa: E402
from matplotlib import colors  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402

from course_lib import Arm, Circle, build_cspace, scenarios, widgets  # noqa: E402
from course_lib import plotting as P  # noqa: E402
from course_lib.wavefront import wavefront  # noqa: E402
from course_lib.widgets._compositor import JPEG_QUALITY  # noqa: E402
from course_lib.widgets.field import LEVELS  # noqa: E402

SC = scenarios.DEFAULT


@pytest.fixture(autouse=True)
def _no_pyplot_figures():
    """Explorers draw on figures of their own: pyplot never sees a new one."""
    before = plt.get_fignums()
    yield
    assert plt.get_fignums() == before
    plt.close("all")


def _png(w: widgets.Explorer) -> bytes:
    """What the page shows now (a JPEG), checked to decode to the figure's size; returned
    as the figure's PNG, pixel for pixel."""
    import io

    import PIL.Image

    data = bytes(w.out.value)
    assert w.out.format == "jpeg" and data.startswith(b"\xff\xd8")
    shown = PIL.Image.open(io.BytesIO(data))
    assert shown.size == w.fig.canvas.get_width_height()
    png = w.png()
    assert png.startswith(b"\x89PNG")
    return png


def _set(w: widgets.Explorer, **values) -> None:
    for name, v in values.items():
        w.controls[name].value = v


def _healthy(w: widgets.Explorer) -> None:
    assert w.ok, w.message
    assert not w.message.startswith("Unexpected"), w.message
    assert "color" not in w.status.value
    _png(w)


def _problem(w: widgets.Explorer, *words: str) -> None:
    assert not w.ok
    assert not w.message.startswith("Unexpected"), w.message
    text = w.message.lower()
    for word in words:
        assert word.lower() in text, (word, w.message)
    assert "Traceback" not in w.message and w.message.count(".") >= 1
    assert "color" in w.status.value  # shown as a problem
    _png(w)  # still a figure


def _xy(line) -> np.ndarray:
    return np.asarray(line.get_xydata(), dtype=float)


BUILDERS = [
    widgets.arm_explorer,
    widgets.cspace_explorer,
    widgets.field_explorer,
    widgets.descent_explorer,
    widgets.wavefront_explorer,
]


@pytest.mark.parametrize("build", BUILDERS, ids=lambda b: b.__name__)
def test_builds_headless_with_a_figure_and_a_status(build):
    w = build()
    assert isinstance(w, widgets.Explorer)
    assert w.sliders is w.controls and len(w.controls) >= 4
    assert w.out in w.children and w.status in w.children
    _healthy(w)
    assert w.message  # a sentence describing the result


@pytest.mark.parametrize("build", BUILDERS, ids=lambda b: b.__name__)
def test_first_slider_one_step_redraws_the_same_figure(build):
    """What the browser test does: one keyboard step of the first slider."""
    w = build()
    fig = w.fig
    before = _png(w)
    name, slider = next((k, c) for k, c in w.controls.items() if hasattr(c, "step"))
    step = slider.step if slider.value < slider.max else -slider.step
    slider.value = slider.value + step
    assert _png(w) != before, name
    assert w.fig is fig
    for _ in range(3):
        w.update()
    assert w.fig is fig


# --------------------------------------------------------------------------- arm explorer


def test_arm_explorer_pose_and_both_elbows():
    w = widgets.arm_explorer()
    _set(w, alpha_deg=90, beta_deg=90, l1=35, l2=35)
    _healthy(w)
    arm = Arm(35, 35, base=SC.arm.base)
    elbow, tip = arm.forward(np.pi / 2, np.pi / 2)
    np.testing.assert_allclose(_xy(w.pose_line), [arm.base, elbow, tip], atol=1e-9)
    x, y = w.controls["x"].value, w.controls["y"].value
    for line in (w.up_line, w.down_line):
        assert line.get_visible()
        np.testing.assert_allclose(_xy(line)[-1], [x, y], atol=1e-6)
    assert w.up_line.get_linestyle() == "-" and w.down_line.get_linestyle() == "--"
    assert "elbow up" in w.message and "elbow down" in w.message


def test_arm_explorer_unreachable_target_then_recovers():
    w = widgets.arm_explorer()
    _set(w, l1=30, l2=30)
    xmin, xmax, ymin, ymax = SC.workspace.bounds
    far = max(
        ((x, y) for x in (xmin, xmax) for y in (ymin, ymax)),
        key=lambda p: np.hypot(p[0] - SC.arm.base[0], p[1] - SC.arm.base[1]),
    )
    assert np.hypot(far[0] - SC.arm.base[0], far[1] - SC.arm.base[1]) > 60
    _set(w, x=far[0], y=far[1])
    _problem(w, "unreachable", "reaches")
    assert not w.up_line.get_visible() and not w.down_line.get_visible()
    assert w.pose_line.get_visible()  # the forward pose still shows
    # the base itself is too close for unequal links
    _set(w, l1=40, l2=20, x=SC.arm.base[0], y=SC.arm.base[1] + 5)
    _problem(w, "unreachable")
    _set(w, l1=35, l2=35, x=SC.goal[0], y=SC.goal[1])
    _healthy(w)
    assert w.up_line.get_visible()


def test_arm_explorer_zero_length_link_then_recovers():
    w = widgets.arm_explorer()
    w.controls["l2"].value = 0
    _problem(w, "l2", "length 0")
    assert not w.pose_line.get_visible()
    w.controls["l2"].value = 35
    _healthy(w)
    w.controls["l1"].value = 0
    _problem(w, "l1")
    w.controls["l1"].value = 20
    _healthy(w)


def test_arm_explorer_edge_values():
    w = widgets.arm_explorer()
    for name in ("alpha_deg", "beta_deg"):
        for v in (w.controls[name].min, w.controls[name].max):
            w.controls[name].value = v
            assert not w.message.startswith("Unexpected")
    _set(w, l1=35, l2=35)
    base = SC.arm.base
    assert base[1] + 70 <= SC.workspace.bounds[3]
    _set(w, x=base[0], y=base[1] + 70)  # on the outer circle: stretched, one solution twice
    _healthy(w)
    np.testing.assert_allclose(_xy(w.up_line), _xy(w.down_line), atol=1e-6)


# --------------------------------------------------------------------------- C-space explorer


def _shown(w) -> np.ndarray:
    """The occupancy the C-space image shows, ``[i, j]`` as ``CSpace.occupied``: its pixels
    are exactly the map's colour for occupied or for free cells (one of the two)."""
    img = np.asarray(w.image.get_array())
    free, occupied = (np.all(img == c, axis=-1) for c in w.colours)
    assert (free ^ occupied).all()
    assert not np.array_equal(w.colours[0], w.colours[1])
    return occupied.T


def _assert_shows(w, occupied) -> None:
    np.testing.assert_array_equal(_shown(w), occupied)


def test_cspace_explorer_image_is_the_cspace_of_the_controls():
    w = widgets.cspace_explorer()
    _set(w, resolution_deg=4.0, radius=10.0)
    _healthy(w)
    cs = build_cspace(
        Arm(w.controls["l1"].value, w.controls["l2"].value, base=SC.arm.base),
        w._workspace(),
        resolution_deg=4.0,
    )
    _assert_shows(w, cs.occupied)
    assert tuple(w.image.get_extent()) == cs.extent_deg
    disc = w.obstacle_artists[w.value("obstacle")]
    assert disc.center == (w.controls["obstacle_x"].value, w.controls["obstacle_y"].value)
    assert disc.radius == 10.0
    assert w.message.startswith("C-space 90 x 90 at 4 deg")


def test_cspace_explorer_pose_marker_and_collision_state():
    w = widgets.cspace_explorer()
    _set(w, alpha_deg=270, beta_deg=0)  # straight down, through the floor
    _healthy(w)
    assert _xy(w.marker).tolist() == [[270.0, 0.0]]
    assert "collides" in w.message
    q = np.asarray(SC.start_q())
    _set(w, alpha_deg=round(np.degrees(q[0])), beta_deg=round(np.degrees(q[1])))
    assert "free" in w.message


def test_cspace_explorer_zero_link_then_recovers():
    w = widgets.cspace_explorer()
    image_before = _shown(w)
    w.controls["l1"].value = 0
    _problem(w, "l1")
    w.controls["l1"].value = SC.arm.l1
    _healthy(w)
    np.testing.assert_array_equal(_shown(w), image_before)


def test_cspace_explorer_edge_values():
    w = widgets.cspace_explorer()
    _set(w, radius=0.0)
    _healthy(w)
    _set(w, obstacle_x=w.controls["obstacle_x"].max, obstacle_y=w.controls["obstacle_y"].min)
    _healthy(w)
    _set(w, l1=w.controls["l1"].max, l2=w.controls["l2"].max)  # longer than the box
    _healthy(w)
    assert w.cs.occupied.mean() > 0.9  # only folded poses stay inside


# --------------------------------------------------------------------------- field explorer


def test_field_explorer_redraws_layers_in_place():
    w = widgets.field_explorer()
    fig = w.fig
    n_axes = len(fig.axes)
    artists = len(w.ax_c.get_children())
    first = [p.vertices.copy() for p in w.contours.get_paths()]
    w.controls["eta"].value = w.controls["eta"].value * 2
    _healthy(w)
    # the contours' paths are replaced in their one collection; nothing is added
    assert w.contours.axes is w.ax_c
    assert len(w.ax_c.get_children()) == artists
    now = [p.vertices for p in w.contours.get_paths()]
    assert len(now) == len(first)
    assert any(a.shape != b.shape or not np.array_equal(a, b) for a, b in zip(now, first))
    assert len(w.ax3.collections) == 1  # one surface, not one per change
    assert len(fig.axes) == n_axes  # no new colour bar per change
    w.controls["aggregate"].value = "sum"
    _healthy(w)
    assert "sum" in w.message


def test_field_explorer_impossible_rho0_then_recovers():
    w = widgets.field_explorer()
    good = w.controls["rho0_deg"].value
    w.controls["rho0_deg"].value = 0.0
    _problem(w, "rho0")
    w.controls["rho0_deg"].value = good
    _healthy(w)


def test_field_explorer_edge_gains():
    w = widgets.field_explorer()
    _set(w, eta=0.0)  # no repulsion: a bowl
    _healthy(w)
    _set(w, zeta=0.0)  # nothing at all: flat
    _healthy(w)
    _set(w, zeta=w.controls["zeta"].max, eta=w.controls["eta"].max)
    _healthy(w)


# --------------------------------------------------------------------------- planners


def _colliding_point(w) -> tuple[float, float]:
    """A workspace point (on the slider grid) whose start pose collides."""
    cs = w.cs
    arm = cs.arm
    xmin, xmax, ymin, ymax = cs.workspace.bounds
    elbow = w.controls["start_elbow"].value
    for ob in cs.workspace.obstacles:
        if isinstance(ob, Circle):
            cx, cy = ob.center
        else:
            cx, cy = (ob.xmin + ob.xmax) / 2, (ob.ymin + ob.ymax) / 2
        p = (float(round(cx)), float(round(cy)))
        try:
            q = arm.inverse(*p, elbow=elbow)
        except ValueError:
            continue
        if not cs.is_free(np.array(q)):
            return p
    for x in np.arange(xmin, xmax + 1):
        for y in np.arange(ymin, ymax + 1):
            try:
                q = arm.inverse(x, y, elbow=elbow)
            except ValueError:
                continue
            if not cs.is_free(np.array(q)):
                return float(x), float(y)
    raise AssertionError("no colliding start found")


@pytest.mark.parametrize("build", [widgets.descent_explorer, widgets.wavefront_explorer])
def test_planner_start_and_goal_problems_then_recover(build):
    w = build()
    start = (w.controls["start_x"].value, w.controls["start_y"].value)
    goal = (w.controls["goal_x"].value, w.controls["goal_y"].value)
    # a start out of reach: the farthest corner of the box
    xmin, xmax, ymin, ymax = SC.workspace.bounds
    base = SC.arm.base
    corner = max(
        ((x, y) for x in (xmin, xmax) for y in (ymin, ymax)),
        key=lambda p: np.hypot(p[0] - base[0], p[1] - base[1]),
    )
    if np.hypot(corner[0] - base[0], corner[1] - base[1]) > SC.arm.l1 + SC.arm.l2:
        _set(w, start_x=corner[0], start_y=corner[1])
        _problem(w, "start", "reach")
        assert len(w.path_line.get_xdata()) == 0  # no stale path
        assert _xy(w.ws_start).tolist() == [list(corner)]  # the marker follows the slider
        _set(w, start_x=start[0], start_y=start[1])
        _healthy(w)
    # a start that collides
    p = _colliding_point(w)
    _set(w, start_x=p[0], start_y=p[1])
    _problem(w, "start", "collides")
    _set(w, start_x=start[0], start_y=start[1])
    _healthy(w)
    # a goal that collides
    _set(w, goal_x=p[0], goal_y=p[1], goal_elbow=w.controls["start_elbow"].value)
    _problem(w, "goal", "collides")
    _set(w, goal_x=goal[0], goal_y=goal[1], goal_elbow=SC.goal_elbow)
    _healthy(w)
    assert w.result.reached


def test_descent_explorer_reports_the_descent():
    w = widgets.descent_explorer()
    _healthy(w)
    r = w.result
    assert w.message.startswith("descent: reached") == r.reached
    assert f"{len(r.path) - 1} steps" in w.message
    # the drawn C-space path is the result's path in degrees (NaN rows only at wraps)
    x = np.asarray(w.path_line.get_xdata(), dtype=float)
    finite = x[~np.isnan(x)]
    np.testing.assert_allclose(finite, np.mod(np.degrees(r.path[:, 0]), 360), atol=1e-9)
    _, tips = SC.arm.forward(r.path[:, 0], r.path[:, 1])
    np.testing.assert_allclose(_xy(w.trace), tips)


def test_descent_explorer_zero_step_then_recovers():
    w = widgets.descent_explorer()
    good = w.controls["step_deg"].value
    w.controls["step_deg"].value = 0.0
    _problem(w, "step")
    w.controls["step_deg"].value = good
    _healthy(w)


def test_descent_and_field_explorers_share_their_gain_controls():
    """From one scenario the two explorers' zeta, eta and rho0 sliders run alike: 0 to four
    times the scenario's value in 200 steps; a rho0 of 0 is the same sentence in both."""
    sc = SC.with_(zeta=2.0, eta=0.05)
    d, f = widgets.descent_explorer(sc), widgets.field_explorer(sc)
    for name, start in (("zeta", 2.0), ("eta", 0.05), ("rho0_deg", np.degrees(sc.rho0))):
        a, b = d.controls[name], f.controls[name]
        assert a.description == b.description and a.readout_format == b.readout_format
        assert a.value == b.value == pytest.approx(start), name
        assert a.min == b.min == 0.0, name
        assert a.max == b.max == pytest.approx(4 * start), name
        assert a.step == b.step == pytest.approx(4 * start / 200), name
    d.set_values(rho0_deg=0.0)
    f.set_values(rho0_deg=0.0)
    assert not d.ok and not f.ok
    assert d.message == f.message and "rho0 must be positive" in d.message


def test_descent_explorer_local_minimum_is_reported():
    lm = scenarios.LOCAL_MINIMUM
    w = widgets.descent_explorer(lm)
    assert w.result.status == "local_minimum"
    assert "local minimum" in w.message
    assert w.ok  # a result, not an error


def _cut_off_start(w) -> tuple[float, float, str] | None:
    """A workspace start (slider grid) whose pose is free but never reached by the wave."""
    cs = w.cs
    goal = np.array(SC.goal_q())
    grid = wavefront(cs, goal, wrap=False)
    xmin, xmax, ymin, ymax = cs.workspace.bounds
    for elbow in ("up", "down"):
        for x in np.arange(xmin, xmax + 1, 2.0):
            for y in np.arange(ymin, ymax + 1, 2.0):
                try:
                    q = np.array(cs.arm.inverse(x, y, elbow=elbow))
                except ValueError:
                    continue
                i, j = cs.cell_of(q)
                if grid[i, j] == 0:
                    return float(x), float(y), elbow
    return None


def test_wavefront_explorer_unreachable_by_the_wave_then_recovers():
    w = widgets.wavefront_explorer()
    _set(w, wrap=False)
    found = _cut_off_start(w)
    if found is None:
        pytest.skip("every free start pose of this scenario is reached by the wave")
    x, y, elbow = found
    _set(w, start_x=x, start_y=y, start_elbow=elbow)
    _problem(w, "never reaches")
    assert w.result.status == "unreachable"
    _set(w, start_x=SC.start[0], start_y=SC.start[1], start_elbow=SC.start_elbow)
    _healthy(w)


def test_wavefront_explorer_wrap_and_corner_cutting():
    w = widgets.wavefront_explorer()
    plain = len(w.result.path)
    grid_before = np.asarray(w.wave_image.get_array()).copy()
    _set(w, wrap=True)
    _healthy(w)
    assert len(w.result.path) <= plain  # the torus has every plain path and more
    _set(w, corner_cutting=False)
    _healthy(w)
    assert len(w.result.path) >= 1
    _set(w, wrap=False, corner_cutting=True)
    _healthy(w)
    np.testing.assert_array_equal(np.asarray(w.wave_image.get_array()), grid_before)
    assert len(w.result.path) == plain
    assert "grid steps" in w.message


# --------------------------------------------------------------------------- issue 10


@pytest.mark.parametrize("build", BUILDERS, ids=lambda b: b.__name__)
def test_a_slider_set_to_nan_is_never_ok(build):
    """A NaN control gives a sentence naming it, never ``ok`` ("Tip at (nan, nan)")."""
    w = build()
    for c in w.controls.values():
        if not isinstance(c, W_FloatSlider):
            continue
        good = c.value
        c.value = float("nan")
        _problem(w, "not a number", c.description)
        c.value = good
        _healthy(w)


def _out_of_reach(sc: scenarios.Scenario) -> scenarios.Scenario:
    far = (sc.workspace.bounds[1], sc.workspace.bounds[3])  # the top-right corner
    assert np.hypot(far[0] - sc.arm.base[0], far[1] - sc.arm.base[1]) > sum(sc.arm.reach[1:])
    return sc.with_(start=far, goal=far)


@pytest.mark.parametrize("build", BUILDERS[1:], ids=lambda b: b.__name__)
def test_an_unreachable_scenario_gives_a_sentence_not_an_exception(build):
    w = build(_out_of_reach(SC))
    assert not w.message.startswith("Unexpected"), w.message
    _png(w)
    if build in (widgets.field_explorer, widgets.descent_explorer, widgets.wavefront_explorer):
        _problem(w, "reach")
    else:
        _healthy(w)  # the C-space needs no start


# --------------------------------------------------------------------------- the mouse


def _red_centroid(png: bytes) -> tuple[float, float]:
    import io

    import PIL.Image

    img = np.asarray(PIL.Image.open(io.BytesIO(png)).convert("RGB")).astype(int)
    red = (img[..., 0] > 200) & (img[..., 1] < 40) & (img[..., 2] < 40)
    assert red.sum() > 10
    rows, cols = np.nonzero(red)
    return cols.mean() + 0.5, rows.mean() + 0.5  # pixel centres, from the top-left


@pytest.mark.parametrize("point", [(30.0, 300.0), (200.0, 100.0), (355.0, 5.0)])
def test_pixel_to_data_finds_a_marker_drawn_at_a_data_point(point):
    """Independent of the transforms: find a red dot in the PNG and map its pixel back."""
    w = widgets.cspace_explorer()
    (dot,) = w.ax_cs.plot([point[0]], [point[1]], "s", color=(1, 0, 0), markersize=6)
    w.animate(dot)
    w.render()
    px, py = _red_centroid(_png(w))
    ax, x, y = widgets.pixel_to_data(w.fig, px, py)
    assert ax is w.ax_cs
    deg_per_pixel = 360.0 / w.ax_cs.bbox.width
    assert abs(x - point[0]) <= 1.5 * deg_per_pixel
    assert abs(y - point[1]) <= 1.5 * deg_per_pixel
    assert widgets.pixel_to_data(w.fig, 1, 1) is None  # the figure's corner: no axes


def test_cspace_click_puts_the_arm_there():
    w = widgets.cspace_explorer()
    w.click(w.ax_cs, 120.3, 45.6)
    _healthy(w)
    assert w.value("alpha_deg") == pytest.approx(120.3, abs=0.01)
    assert w.value("beta_deg") == pytest.approx(45.6, abs=0.01)
    assert "pose (120, 46) deg" in w.message
    np.testing.assert_allclose(
        _xy(w.arm_line), [SC.arm.base, *SC.arm.forward(*np.radians([120.3, 45.6]))], atol=1e-6
    )
    q = np.radians([120.3, 45.6])
    assert ("free" in w.message) == bool(w.cs.is_free(q))


def test_cspace_drag_moves_and_resizes_the_disc_and_the_cspace_follows():
    w = widgets.cspace_explorer()
    _set(w, resolution_deg=4.0)
    (disc,) = SC.workspace.obstacles
    before = _shown(w)
    cx, cy = disc.center
    w.drag(w.ax_ws, [(cx, cy), (cx + 5, cy + 2), (cx + 10, cy + 5)])
    _healthy(w)
    (moved,) = w.scenario.workspace.obstacles
    assert moved.center == pytest.approx((cx + 10, cy + 5)) and moved.radius == disc.radius
    # its edge: press on the rim, release 4 further out
    w.drag(w.ax_ws, [(cx + 10 + disc.radius, cy + 5), (cx + 14 + disc.radius, cy + 5)])
    (grown,) = w.scenario.workspace.obstacles
    assert grown.center == moved.center and grown.radius == pytest.approx(disc.radius + 4)
    expect = build_cspace(w.scenario.arm, w.scenario.workspace, resolution_deg=4.0)
    _assert_shows(w, expect.occupied)
    assert not np.array_equal(before, expect.occupied)


def test_cspace_any_workspace_add_edit_remove_and_read_back():
    from course_lib import Rectangle

    w = widgets.cspace_explorer()
    _set(w, resolution_deg=4.0)
    w.add("rectangle")
    assert w.value("obstacle") == 1
    assert w.controls["radius"].layout.display == "none"
    _set(w, obstacle_x=70.0, obstacle_y=40.0, width=10.0, height=6.0)
    _healthy(w)
    rect = w.scenario.workspace.obstacles[1]
    assert (rect.xmin, rect.xmax, rect.ymin, rect.ymax) == (65.0, 75.0, 37.0, 43.0)
    # drag its right edge from x = 75 to x = 80, its top-left corner to (60, 50)
    w.drag(w.ax_ws, [(75.0, 40.0), (80.0, 40.0)])
    w.drag(w.ax_ws, [(65.0, 43.0), (60.0, 50.0)])
    rect = w.scenario.workspace.obstacles[1]
    assert (rect.xmin, rect.xmax, rect.ymin, rect.ymax) == pytest.approx((60, 80, 37, 50))
    sc = w.scenario
    assert isinstance(sc, scenarios.Scenario) and isinstance(rect, Rectangle)
    expect = build_cspace(sc.arm, sc.workspace, resolution_deg=4.0)
    _assert_shows(w, expect.occupied)
    # the first obstacle is still editable by choosing it
    _set(w, obstacle=0)
    assert w.value("radius") == SC.workspace.obstacles[0].radius
    _set(w, radius=3.0)
    assert w.scenario.workspace.obstacles[0].radius == 3.0
    assert w.scenario.workspace.obstacles[1] == rect
    w.remove()
    w.remove()
    _healthy(w)
    assert w.scenario.workspace.obstacles == ()
    _set(w, radius=9.0, obstacle_x=30.0)  # no obstacle: nothing is added silently
    assert w.scenario.workspace.obstacles == ()
    assert not w.cs.occupied.all() and "0 obstacles" in w.message
    w.add("circle")
    _healthy(w)
    assert len(w.scenario.workspace.obstacles) == 1


def test_arm_explorer_tip_drag_follows_by_ik_and_says_when_out_of_reach():
    w = widgets.arm_explorer()
    tip = _xy(w.pose_line)[-1]
    for elbow in ("up", "down"):
        _set(w, tip_elbow=elbow)
        w.drag(w.ax, [tuple(tip), (55.0, 50.0), (60.0, 55.0)])
        _healthy(w)
        np.testing.assert_allclose(_xy(w.pose_line)[-1], [60.0, 55.0], atol=1e-6)
        q = SC.arm.inverse(60.0, 55.0, elbow=elbow)
        np.testing.assert_allclose(
            [w.value("alpha_deg"), w.value("beta_deg")], np.degrees(np.mod(q, 2 * np.pi))
        )
        tip = (60.0, 55.0)
    w.drag(w.ax, [tip, (99.0, 99.0)])
    _problem(w, "cannot reach", "reaches only")
    assert w.reach[1].get_edgecolor()[:3] != (0.55, 0.55, 0.55)
    np.testing.assert_allclose(_xy(w.pose_line)[-1], [60.0, 55.0], atol=1e-6)  # kept
    w.click(w.ax, 30.0, 40.0)  # away from the tip: the target moves there
    _healthy(w)
    assert (w.value("x"), w.value("y")) == pytest.approx((30.0, 40.0))


@pytest.mark.parametrize("build", [widgets.descent_explorer, widgets.wavefront_explorer])
def test_planner_start_and_goal_by_clicks_in_either_view(build):
    w = build()
    first = w.result.path.copy()
    # the workspace: a new start tip position, same elbow
    w.click(w.ax_ws, 25.0, 65.0)
    _healthy(w)
    assert (w.value("start_x"), w.value("start_y")) == pytest.approx((25.0, 65.0))
    q = SC.arm.inverse(25.0, 65.0, elbow=w.value("start_elbow"))
    assert tuple(w.cs.cell_of(w.result.path[0])) == tuple(w.cs.cell_of(np.asarray(q)))
    assert not np.array_equal(w.result.path, first)  # re-planned
    # the C-space: the goal at a free configuration, either elbow
    _set(w, click="goal")
    free = np.argwhere(~w.cs.occupied)
    for i, j in free[[len(free) // 3, 2 * len(free) // 3]]:
        q = np.array([w.cs.alphas[i], w.cs.betas[j]])
        w.click(w.ax_cs, *np.degrees(q))
        assert not w.message.startswith("Unexpected"), w.message
        elbow = w.value("goal_elbow")
        g = np.asarray(SC.arm.inverse(w.value("goal_x"), w.value("goal_y"), elbow=elbow))
        gap = np.abs(np.angle(np.exp(1j * (g - q))))
        assert gap.max() < 1e-6  # the clicked configuration, up to slider clipping
        assert tuple(w.cs.cell_of(g)) == (i, j)


def test_set_values_updates_once_and_sends_one_figure():
    w = widgets.descent_explorer()
    calls = []
    update = w.update
    w.update = lambda: (calls.append(1), update())
    w.set_values(start_x=22.0, start_y=68.0, goal_x=58.0)
    assert len(calls) == 1
    assert (w.value("start_x"), w.value("start_y"), w.value("goal_x")) == (22.0, 68.0, 58.0)


def test_stale_pointer_moves_are_dropped_but_the_release_is_drawn(monkeypatch):
    """A move that queued behind slow updates is skipped; the release always lands."""
    import course_lib.widgets._base as base

    w = widgets.cspace_explorer()
    seen = []
    w.on_pointer = lambda kind, ax, x, y: seen.append((kind, round(x)))
    now = [1000.0]
    monkeypatch.setattr(base.time, "monotonic", lambda: now[0] / 1e3)

    def send(kind, x, stamp):
        px, py = widgets.data_to_pixel(w.ax_cs, x, 100.0)
        w._pointer({"type": kind, "dataX": px, "dataY": py, "timeStamp": stamp})

    send("mousedown", 10, 990.0)  # 10 ms in flight
    now[0] = 1100.0
    send("mousemove", 20, 1090.0)  # fresh
    now[0] = 1300.0
    send("mousemove", 30, 1120.0)  # waited 180 ms: stale
    send("mousemove", 40, 1290.0)  # fresh
    send("mouseup", 35, 1150.0)  # the release, however late
    send("mousemove", 50, 1299.0)  # after the release: ignored
    assert seen == [("down", 10), ("move", 20), ("move", 40), ("up", 35)]


def test_a_release_while_the_page_decodes_a_frame_lands_where_the_pointer_is():
    """While the browser decodes a new frame it reports the image's natural size as 0 x 0,
    and ipyevents' pixel (scaled by that size) is (0, 0): the release of a drag is then
    placed from the pointer's place in the image's box (here shown at half size)."""
    w = widgets.cspace_explorer()
    (disc,) = w.obstacles
    cx, cy = disc.center
    width, height = w.fig.canvas.get_width_height()

    def event(kind, x, y, decoding=False):
        px, py = widgets.data_to_pixel(w.ax_ws, x, y)
        return {
            "type": kind,
            "dataX": 0 if decoding else round(px),
            "dataY": 0 if decoding else round(py),
            "relativeX": round(px / 2),
            "relativeY": round(py / 2),
            "boundingRectWidth": width / 2,
            "boundingRectHeight": height / 2,
        }

    w._pointer(event("mousedown", cx, cy))
    w._pointer(event("mousemove", cx + 4, cy - 2))
    w._pointer(event("mouseup", cx + 20, cy - 10, decoding=True))
    # half-size pixels are 2 image pixels: within two of them of the release point
    tol = 2 * 2 / w.ax_ws.transData.get_matrix()[0, 0]
    assert abs(w.value("obstacle_x") - (cx + 20)) <= tol, w.value("obstacle_x")
    assert abs(w.value("obstacle_y") - (cy - 10)) <= tol, w.value("obstacle_y")


def test_the_page_pixel_of_an_event():
    """The data pixel as sent, but for the (0, 0) of a frame being decoded."""
    from course_lib.widgets._base import _event_pixel

    box = {"relativeX": 30, "relativeY": 10, "boundingRectWidth": 200, "boundingRectHeight": 100}
    size = (400, 200)
    assert _event_pixel({"dataX": 61, "dataY": 19, **box}, size) == (61.0, 19.0)
    assert _event_pixel({"dataX": 0, "dataY": 0, **box}, size) == (60.0, 20.0)
    # no box to go by: the corner, as sent (outside every axes)
    assert _event_pixel({"dataX": 0, "dataY": 0}, size) == (0.0, 0.0)
    assert _event_pixel({"dataX": 0, "dataY": 0, **box, "boundingRectWidth": 0}, size) == (0, 0)
    assert _event_pixel({"dataY": 3}, size) is None


def test_continuous_sliders_follow_a_drag():
    for build in BUILDERS:
        w = build()
        for name, c in w.controls.items():
            if isinstance(c, W_FloatSlider):
                assert c.continuous_update, (build.__name__, name)


@pytest.mark.parametrize(
    "change", [{"eta": 1.5}, {"zeta": 0.4}, {"zeta": 0.0}, {"eta": 0.0}, {"rho0_deg": 0.7}]
)
def test_field_surface_is_the_field_over_its_cut(change):
    w = widgets.field_explorer()
    _set(w, **{k: w.value(k) * f for k, f in change.items()})
    _set(w, aggregate="sum")
    task = SC.with_(
        zeta=w.value("zeta"),
        eta=w.value("eta"),
        rho0=np.radians(w.value("rho0_deg")),
        aggregate="sum",
    )
    u, _ = task.field(w.cs).grid()
    mine = w.potential(task)
    np.testing.assert_array_equal(np.isinf(mine), np.isinf(u))
    scale = np.abs(u[np.isfinite(u)]).max()  # "sum" is an FFT convolution: noise ~1e-12 of it
    np.testing.assert_allclose(mine, u, rtol=1e-9, atol=1e-11 * scale)
    finite = np.isfinite(u)
    top = np.percentile(u[finite], 90)
    rel = np.where(finite, np.minimum(u, top), top) / top
    idx = w.idx_surface
    expect = rel[np.ix_(idx, idx)]
    fi, fj = w.surface.flip  # the mesh runs each axis from far to near
    expect = expect[:: -1 if fi else 1, :: -1 if fj else 1]
    # each quadrilateral is coloured by the mean of its four corners
    corners = (expect[:-1, :-1] + expect[1:, :-1] + expect[1:, 1:] + expect[:-1, 1:]) / 4
    np.testing.assert_allclose(np.asarray(w.surface.get_array()).ravel(), corners.ravel())
    assert f"{top:.3g}" in w.message


def test_wave_rgba_colours_every_cell_as_matplotlib_would():
    # the wave-front explorer's one RGBA image against matplotlib's colouring of the two
    # layers it replaces (a ListedColormap for obstacle/unreached, the wave map over 2..top)
    import matplotlib
    from matplotlib import colors

    from course_lib import plotting as P
    from course_lib.widgets.planners import _wave_rgba

    cmap = matplotlib.colormaps["viridis"].with_extremes(bad=(0, 0, 0, 0))
    rng = np.random.default_rng(5)
    for top in (3, 10, 150, 2000):
        grid = rng.integers(0, top + 1, size=(23, 17))
        grid[0, 0], grid[0, 1] = top, 2
        got = _wave_rgba(grid, top, cmap)
        g = grid.T
        want = cmap(colors.Normalize(2, top)(np.where(g >= 2, g, 2)), bytes=True)
        solid = colors.ListedColormap([P.WAVE_UNREACHED_COLOR, P.WAVE_OBSTACLE_COLOR])
        want[g < 2] = solid(g[g < 2], bytes=True)
        np.testing.assert_array_equal(got, want)


@pytest.mark.parametrize("change", [{}, {"eta": 3.0}, {"aggregate": "sum", "rho0_deg": 30.0}])
def test_field_explorer_contours_are_those_of_axes_contour(change):
    # the explorer traces its contours itself (one collection updated in place); drawn, they
    # must be Axes.contour's: the same paths, colours and widths, the same pixels
    w = widgets.field_explorer()
    w.set_values(**change)
    _healthy(w)
    task = w.scenario.with_(
        zeta=w.value("zeta"),
        eta=w.value("eta"),
        rho0=np.radians(w.value("rho0_deg")),
        aggregate=w.value("aggregate"),
    )
    z, top = P.clip_potential(w.potential(task))  # (checked against task.field elsewhere)
    zc = (z / top)[np.ix_(w.idx_contour, w.idx_contour)]
    levels = LEVELS[LEVELS > zc.min()]
    assert len(levels) > 3
    np.testing.assert_array_equal(w.contour_levels, levels)
    w.draw()
    ours = np.asarray(w.fig.canvas.buffer_rgba()).copy()
    ref = w.ax_c.contour(
        w.a_c, w.b_c, zc.T, levels=levels, cmap="viridis", norm=colors.Normalize(0, 1)
    )
    for got, want in zip(w.contours.get_paths(), ref.get_paths(), strict=True):
        np.testing.assert_array_equal(got.vertices, want.vertices)
        np.testing.assert_array_equal(got.codes, want.codes)
    np.testing.assert_array_equal(w.contours.get_edgecolor(), ref.get_edgecolor())
    np.testing.assert_array_equal(
        np.broadcast_to(w.contours.get_linewidth(), len(levels)), ref.get_linewidth()
    )
    w.contours.set_visible(False)
    w.layer(ref)
    w.invalidate()
    w.draw()
    np.testing.assert_array_equal(np.asarray(w.fig.canvas.buffer_rgba()), ours)


def test_field_explorer_change_leaves_the_colour_bar_alone(monkeypatch):
    # the contours have a Normalize of their own: a new contour set must not make the
    # colour bar (fixed: 0 to 1, drawn once with the frame) recompute itself
    w = widgets.field_explorer()
    calls = []
    # update_normal is connected before this test can patch it; what it calls is looked up
    monkeypatch.setattr(w.cbar, "_draw_all", lambda *a, **k: calls.append(a))
    w.controls["eta"].value = w.controls["eta"].value * 1.1
    _healthy(w)
    assert calls == []


def test_the_sent_jpeg_is_that_of_the_canvas_without_its_alpha():
    import io

    w = widgets.descent_explorer()
    w.draw()
    buf = io.BytesIO()
    w.compositor.rgb().save(buf, format="jpeg", quality=JPEG_QUALITY, subsampling=0)
    assert w.encoded() == buf.getvalue()


def test_the_sent_image_is_the_canvas_without_its_alpha():
    w = widgets.arm_explorer()
    w.draw()
    rgba = np.asarray(w.fig.canvas.buffer_rgba())
    np.testing.assert_array_equal(np.asarray(w.compositor.rgb()), rgba[..., :3])


# ------------------------------------------------ images painted straight into the canvas
def _pixels_both_ways(w: widgets.Explorer) -> tuple[np.ndarray, np.ndarray]:
    """The canvas drawn as the explorer draws it, and with every layer left to matplotlib."""
    w.invalidate()
    w.draw()
    fast = np.asarray(w.fig.canvas.buffer_rgba()).copy()
    c = w.compositor
    c.paint = lambda image: False
    try:
        w.invalidate()
        w.draw()
        slow = np.asarray(w.fig.canvas.buffer_rgba()).copy()
    finally:
        del c.paint  # the class's own method again
    return fast, slow


def test_cspace_image_painted_is_matplotlibs_at_every_resolution():
    w = widgets.cspace_explorer()
    options = [v for _, v in w.controls["resolution_deg"].options]
    assert len(options) >= 3
    for res in options:
        w.controls["resolution_deg"].value = res
        w.controls["radius"].value = w.controls["radius"].value + 1.0
        _healthy(w)
        cs = w.cs
        np.testing.assert_array_equal(w.rgba(cs), w.colours[cs.occupied.T.astype(int)])
        assert w.image.get_extent() == list(cs.extent_deg)
        fast, slow = _pixels_both_ways(w)
        assert all(m is not None for m in w.compositor.image_maps)  # it was painted
        np.testing.assert_array_equal(fast, slow, err_msg=f"at {res} deg")


@pytest.mark.parametrize("wrap", [False, True])
def test_wave_image_painted_is_matplotlibs(wrap):
    w = widgets.wavefront_explorer()
    w.set_values(wrap=wrap, goal_x=w.value("goal_x") - 6.0)
    _healthy(w)
    fast, slow = _pixels_both_ways(w)
    maps = w.compositor.image_maps
    assert maps and all(m is not None for m in maps)
    np.testing.assert_array_equal(fast, slow)


def test_an_image_that_is_not_opaque_is_left_to_matplotlib():
    w = widgets.cspace_explorer()
    translucent = w.rgba(w.cs).copy()
    translucent[0, 0, 3] = 128  # one translucent cell: matplotlib must blend it
    w.image.set_data(translucent)
    assert not w.compositor.paint(w.image)
    w.image.set_data(w.rgba(w.cs))
    w.image.set_alpha(0.5)
    assert not w.compositor.paint(w.image)
    w.image.set_alpha(None)
    assert w.compositor.paint(w.image)


def test_cspace_obstacles_move_in_place_and_stay_under_the_arm():
    w = widgets.cspace_explorer()
    patches_at_start = len(w.ax_ws.patches)
    w.buttons["add_rectangle"].click()
    patches = list(w.obstacle_artists)
    assert len(patches) == 2
    w.set_values(obstacle_x=30.0, obstacle_y=70.0, width=14.0, height=9.0)  # the rectangle
    w.controls["obstacle"].value = 0
    w.controls["radius"].value = 12.5
    _healthy(w)
    assert w.obstacle_artists == patches  # the same patches, moved and resized
    circle, rect = w.obstacles
    assert patches[0].center == tuple(circle.center) and patches[0].radius == 12.5
    assert patches[1].get_xy() == (23.0, 65.5)
    assert (patches[1].get_width(), patches[1].get_height()) == (14.0, 9.0)
    # only the selected obstacle is outlined; the arm and the pose are drawn over them
    assert [p.get_linewidth() for p in patches] == [2.0, w._obstacle_style[1]]
    order = w.compositor.dynamic
    assert max(order.index(p) for p in patches) < order.index(w.arm_line)
    # in place or drawn anew: the same pixels
    fast, _ = _pixels_both_ways(w)
    w._patch_obstacles = []  # forces new patches
    w.update()
    assert w.obstacle_artists != patches and all(p.axes is None for p in patches)
    anew, _ = _pixels_both_ways(w)
    np.testing.assert_array_equal(fast, anew)
    w.remove()
    _healthy(w)
    assert len(w.obstacle_artists) == 1 and len(w.ax_ws.patches) == patches_at_start


@pytest.mark.parametrize("resolution", [2.0, 5.0, 10.0])
def test_field_surface_and_contours_span_the_whole_cspace(resolution):
    # the drawn samples run from the first cell to the last (they used to stop one sample
    # step short of 360 deg: at 350 deg on the 2-degree grid)
    from course_lib.widgets.field import CONTOUR_SAMPLES, SURFACE_SAMPLES

    w = widgets.field_explorer(SC.with_(resolution_deg=resolution))
    _healthy(w)
    n = w.cs.n
    for idx, k in ((w.idx_surface, SURFACE_SAMPLES), (w.idx_contour, CONTOUR_SAMPLES)):
        assert idx[0] == 0 and idx[-1] == n - 1
        assert len(idx) == min(k, n) and np.all(np.diff(idx) > 0)
    top = np.degrees(w.cs.alphas[-1])
    assert w.aa.max() == top and w.bb.max() == top and w.a_c[-1] == top


def _surface_reference(w):
    """The explorer's surface heights now, and its axes' projection of a grid of points."""
    from mpl_toolkits.mplot3d import proj3d

    task = w.scenario.with_(
        zeta=w.value("zeta"),
        eta=w.value("eta"),
        rho0=np.radians(w.value("rho0_deg")),
        aggregate=w.value("aggregate"),
    )
    z, top = P.clip_potential(w.potential(task))
    zs = (z / top)[np.ix_(w.idx_surface, w.idx_surface)]
    m = w.ax3.get_proj()

    def project(height):
        px, py, depth = proj3d.proj_transform(w.aa.ravel(), w.bb.ravel(), height.ravel(), m)
        return px.reshape(w.aa.shape), py.reshape(w.aa.shape), depth.reshape(w.aa.shape)

    return zs, project


@pytest.mark.parametrize("change", [{}, {"eta": 3.0}, {"aggregate": "sum", "rho0_deg": 30.0}])
def test_field_surface_mesh_is_the_projected_surface_in_painters_order(change):
    w = widgets.field_explorer()
    w.set_values(**change)
    _healthy(w)
    zs, project = _surface_reference(w)
    fi, fj = w.surface.flip
    order = (slice(None, None, -1 if fi else 1), slice(None, None, -1 if fj else 1))
    # the mesh's vertices are the surface's points as the 3-D axes project them
    px, py, _ = project(zs)
    xy = w.surface.get_coordinates()
    np.testing.assert_allclose(xy[..., 0], px[order], rtol=0, atol=1e-12)
    np.testing.assert_allclose(xy[..., 1], py[order], rtol=0, atol=1e-12)
    # in the mesh's order both axes run from far to near (a larger depth is further away)
    _, _, depth = project(np.zeros_like(zs))
    d = depth[order]
    assert np.all(np.diff(d, axis=0) < 0) and np.all(np.diff(d, axis=1) < 0)
    # orthographic: a point's screen x does not depend on its height ...
    sx0, sx1 = project(np.zeros_like(zs))[0], project(np.ones_like(zs))[0]
    np.testing.assert_allclose(sx0, sx1, rtol=0, atol=1e-12)
    # ... so quads diagonal "the other way" (later row, earlier column) never overlap on
    # screen: with same-row and same-column quads drawn far to near, the order is correct
    sx = sx0[order]
    corners = np.stack([sx[:-1, :-1], sx[1:, :-1], sx[1:, 1:], sx[:-1, 1:]])
    lo, hi = corners.min(0), corners.max(0)
    rows, cols = lo.shape
    i, j = np.meshgrid(np.arange(rows), np.arange(cols), indexing="ij")
    i, j, lo, hi = i.ravel(), j.ravel(), lo.ravel(), hi.ravel()
    later = (i[None, :] > i[:, None]) & (j[None, :] < j[:, None])  # [first, second]
    apart = (hi[None, :] <= lo[:, None] + 1e-12) | (hi[:, None] <= lo[None, :] + 1e-12)
    assert later.sum() > 10_000 and np.all(apart[later])


@pytest.mark.parametrize(
    "turn",
    [
        lambda ax: ax.view_init(elev=20, azim=-120),  # the far corner changes: new flips
        lambda ax: ax.view_init(elev=55, azim=-60),
        lambda ax: ax.set_zlim(0, 2),
        lambda ax: ax.set_box_aspect((1, 2, 1)),
    ],
)
def test_field_surface_mesh_follows_a_new_view(turn):
    # the projection is kept between changes: a new view must still be projected anew
    w = widgets.field_explorer()
    flip_before = w.surface.flip
    turn(w.ax3)
    w.invalidate(frame=True)
    w.set_values(eta=1.5 * w.value("eta"))
    _healthy(w)
    zs, project = _surface_reference(w)
    _, _, depth = project(np.zeros_like(zs))
    fi, fj = w.surface.flip
    assert (fi, fj) == (bool(depth[-1, 0] > depth[0, 0]), bool(depth[0, -1] > depth[0, 0]))
    order = (slice(None, None, -1 if fi else 1), slice(None, None, -1 if fj else 1))
    px, py, _ = project(zs)
    xy = w.surface.get_coordinates()
    np.testing.assert_allclose(xy[..., 0], px[order], rtol=0, atol=1e-12)
    np.testing.assert_allclose(xy[..., 1], py[order], rtol=0, atol=1e-12)
    if w.ax3.azim == -120:
        assert w.surface.flip != flip_before


def test_field_surface_mesh_draws_what_plot_surface_draws():
    # the same surface drawn by matplotlib's plot_surface (each quad a polygon, sorted by its
    # centre's depth): the pictures agree but for quad edges and the steep walls, where a
    # centre-depth sort and the exact order differ
    w = widgets.field_explorer()
    w.invalidate()
    w.draw()
    ours = np.asarray(w.fig.canvas.buffer_rgba())[..., :3].astype(int)
    zs, _ = _surface_reference(w)
    ref = w.ax3.plot_surface(
        w.aa, w.bb, zs, cmap="viridis", norm=w.norm, linewidth=0, antialiased=False,
        rstride=1, cstride=1,
    )  # fmt: skip
    w.surface.set_visible(False)
    w.layer(ref)
    w.invalidate()
    w.draw()
    theirs = np.asarray(w.fig.canvas.buffer_rgba())[..., :3].astype(int)
    x0, y0, x1, y1 = w.ax3.bbox.extents
    height = ours.shape[0]
    box = (slice(int(height - y1), int(height - y0)), slice(int(x0), int(x1)))
    surface = (theirs[box] < 235).any(-1) | (ours[box] < 235).any(-1)
    differ = np.abs(ours[box] - theirs[box]).max(-1) > 8
    assert surface.sum() > 20_000
    assert differ.sum() < 0.15 * surface.sum()


# ------------------------------------------------ issue 24: calls from code name the control
@pytest.mark.parametrize(
    ("values", "error", "words"),
    [
        ({"unknown": 1}, TypeError, "'unknown' is not a control"),
        ({"alpha_deg": None}, TypeError, "alpha_deg must be a number"),
        ({"l1": "abc"}, TypeError, "l1 must be a number"),
        ({"l1": True}, TypeError, "l1 must be a number"),
        ({"tip_elbow": "sideways"}, ValueError, "tip_elbow must be one of"),
        ({"tip_elbow": 1}, TypeError, "tip_elbow must be one of"),
    ],
)
def test_set_values_refuses_a_bad_call_naming_the_control_and_changes_nothing(values, error, words):
    w = widgets.arm_explorer()
    before = {name: c.value for name, c in w.controls.items()}
    message = w.message
    with pytest.raises(error, match=words):
        w.set_values(beta_deg=120.0, **values)  # the good value is not set either
    assert {name: c.value for name, c in w.controls.items()} == before
    assert w.message == message and w.ok


def test_set_values_of_the_right_kind_clip_or_go_to_the_status_line():
    w = widgets.arm_explorer()
    w.set_values(alpha_deg=400, beta_deg=np.float32(-5))  # ints and numpy floats are numbers
    assert (w.value("alpha_deg"), w.value("beta_deg")) == (360.0, 0.0)  # clipped, as a slider
    w.set_values(alpha_deg=float("nan"))  # no answer: said on the status line, not raised
    _problem(w, "not a number")
    w.set_values(alpha_deg=90.0)
    _healthy(w)
    c = widgets.cspace_explorer()
    c.set_values(resolution_deg=4)  # an int for a dropdown of floats
    assert c.value("resolution_deg") == 4.0
    with pytest.raises(ValueError, match="resolution_deg"):
        c.set_values(resolution_deg=3)
    p = widgets.wavefront_explorer()
    with pytest.raises(TypeError, match="wrap must be True or False"):
        p.set_values(wrap="no")


@pytest.mark.parametrize("build", BUILDERS, ids=lambda b: b.__name__)
def test_a_builder_refuses_an_argument_of_the_wrong_type_naming_it(build):
    name = "arm" if build is widgets.arm_explorer else "scenario"
    with pytest.raises(TypeError, match=name):
        build("x")
    if build is widgets.arm_explorer:
        with pytest.raises(TypeError, match="workspace"):
            build(workspace="x")


_OTHER_AXES = Figure().add_subplot()  # an axes of another figure
_NAN, _INF = float("nan"), float("inf")


@pytest.mark.parametrize(
    ("act", "error", "words"),
    [
        (lambda w: w.press(None, 1.0, 1.0), TypeError, "kind must be one of"),
        (lambda w: w.press("click", 1.0, 1.0), ValueError, "kind must be one of"),
        (lambda w: w.press("down", _NAN, 1.0), ValueError, "px must be a finite number"),
        (lambda w: w.press("down", 1.0, _INF), ValueError, "py must be a finite number"),
        (lambda w: w.press("down", True, 1.0), TypeError, "px must be a finite number"),
        (lambda w: w.press("down", 1.0, None), TypeError, "py must be a finite number"),
        (lambda w: w.click(None, 30.0, 40.0), TypeError, "ax must be an Axes"),
        (lambda w: w.click("ax", 30.0, 40.0), TypeError, "ax must be an Axes"),
        (lambda w: w.click(_OTHER_AXES, 30.0, 40.0), ValueError, "ax must be one of this"),
        (lambda w: w.click(w.ax, _NAN, 40.0), ValueError, "x must be a finite number"),
        (lambda w: w.click(w.ax, 30.0, _INF), ValueError, "y must be a finite number"),
        (lambda w: w.click(w.ax, 30.0, None), TypeError, "y must be a finite number"),
        (lambda w: w.click(w.ax, False, 40.0), TypeError, "x must be a finite number"),
        (lambda w: w.drag(w.ax, [(30.0, 40.0), (_NAN, 40.0)]), ValueError, "x must be a finite"),
        (lambda w: w.drag(None, [(30.0, 40.0)]), TypeError, "ax must be an Axes"),
        (lambda w: w.value(None), TypeError, "name must be one of .alpha_deg."),
        (lambda w: w.value(3), TypeError, "name must be one of .alpha_deg."),
        (lambda w: w.value("gamma_deg"), ValueError, "name must be one of .alpha_deg."),
        (lambda w: w.invalidate(frame="no"), TypeError, "frame must be True or False"),
        (lambda w: w.invalidate(frame=None), TypeError, "frame must be True or False"),
    ],
)
def test_pointer_calls_from_code_refuse_bad_arguments_and_change_nothing(act, error, words):
    """Issue 24: press, click, drag, value and invalidate took NaN, None, bools and strings
    (or raised AttributeError, KeyError); a call from code now names its bad argument."""
    w = widgets.arm_explorer()
    before = {name: c.value for name, c in w.controls.items()}
    message, image = w.message, bytes(w.out.value)
    with pytest.raises(error, match=words):
        act(w)
    assert {name: c.value for name, c in w.controls.items()} == before
    assert (w.message, bytes(w.out.value)) == (message, image) and w.ok


def test_data_and_pixel_mapping_refuse_bad_arguments_naming_them():
    w = widgets.arm_explorer()
    px, py = widgets.data_to_pixel(w.ax, 30.0, 40.0)
    for bad, error, words in [
        (lambda: widgets.data_to_pixel(None, 30.0, 40.0), TypeError, "ax must be an Axes"),
        (lambda: widgets.data_to_pixel(w.ax, _NAN, 40.0), ValueError, "x must be a finite"),
        (lambda: widgets.data_to_pixel(w.ax, 30.0, "40"), TypeError, "y must be a finite"),
        (lambda: widgets.data_to_pixel(w.ax, [30.0, 1.0], 40.0), TypeError, "x must be a fin"),
        (lambda: widgets.pixel_to_data(None, px, py), TypeError, "fig must be a Figure"),
        (lambda: widgets.pixel_to_data(w.ax, px, py), TypeError, "fig must be a Figure"),
        (lambda: widgets.pixel_to_data(w.fig, _INF, py), ValueError, "px must be a finite"),
        (lambda: widgets.pixel_to_data(w.fig, px, True), TypeError, "py must be a finite"),
        (lambda: widgets.pixel_to_data(w.fig, px, py, axes=[None]), TypeError, r"axes\[0\]"),
    ]:
        with pytest.raises(error, match=words):
            bad()
    ax, x, y = widgets.pixel_to_data(w.fig, px, py)  # the valid round trip is untouched
    assert ax is w.ax and (x, y) == pytest.approx((30.0, 40.0))
    assert widgets.pixel_to_data(w.fig, px, py, axes=[]) is None


def test_a_page_event_with_a_nan_position_is_outside_every_axes_never_an_error():
    """The page's events go round press's checks: a NaN position (a browser's oddity) is
    "outside", as before; the explorer answers, nothing is raised."""
    w = widgets.arm_explorer()
    seen = []
    w.on_pointer = lambda kind, ax, x, y: seen.append((kind, ax, x, y))
    w._pointer({"type": "mousedown", "dataX": float("nan"), "dataY": 10.0})
    w._pointer({"type": "mouseup", "dataX": "nan", "dataY": 10.0})
    assert [(k, ax) for k, ax, _, _ in seen] == [("down", None), ("up", None)]
    assert all(np.isnan(x) and np.isnan(y) for _, _, x, y in seen)
    assert w.ok


# ------------------------------------------------- keyboard alone, and the status in words
# Every pointer action has controls that do the same: the action on one explorer, and on a
# fresh one only those controls (sliders, fields, buttons: all reachable by Tab, moved by
# the arrow keys, pressed by Enter), give the same state, status line and figure.

_DISC = SC.workspace.obstacles[0]


def _arm_tip_drag(w):
    w.drag(w.ax, [tuple(_xy(w.pose_line)[-1]), (30.0, 50.0)])


def _arm_tip_by_keys(w):
    target = (w.value("x"), w.value("y"))
    w.set_values(x=30.0, y=50.0)
    w.buttons["tip_to_target"].click()  # what Enter on the focused button does
    w.set_values(x=target[0], y=target[1])


def _goal_config():
    cs = SC.cspace()
    free = np.argwhere(~cs.occupied)
    i, j = free[len(free) // 3]
    return np.array([cs.alphas[i], cs.betas[j]])


def _goal_by_keys(w):
    q = _goal_config()
    _, tip = SC.arm.forward(*q)
    for elbow in ("up", "down"):  # the elbow whose inverse gives q back
        g = np.asarray(SC.arm.inverse(*tip, elbow=elbow))
        if np.abs(np.angle(np.exp(1j * (g - q)))).max() < 1e-6:
            break
    w.set_values(goal_x=float(tip[0]), goal_y=float(tip[1]), goal_elbow=elbow)


POINTER_AND_KEYS = {
    "arm: drag the tip": (widgets.arm_explorer, _arm_tip_drag, _arm_tip_by_keys),
    "arm: press away from the tip": (
        widgets.arm_explorer,
        lambda w: w.click(w.ax, 30.0, 40.0),
        lambda w: w.set_values(x=30.0, y=40.0),
    ),
    "cspace: click the C-space": (
        widgets.cspace_explorer,
        lambda w: w.click(w.ax_cs, 120.0, 45.0),
        lambda w: w.set_values(alpha_deg=120.0, beta_deg=45.0),
    ),
    "cspace: drag the obstacle": (
        widgets.cspace_explorer,
        lambda w: w.drag(w.ax_ws, [_DISC.center, (_DISC.center[0] + 10, _DISC.center[1] - 5)]),
        lambda w: w.set_values(obstacle_x=_DISC.center[0] + 10, obstacle_y=_DISC.center[1] - 5),
    ),
    "cspace: drag the obstacle's edge": (
        widgets.cspace_explorer,
        lambda w: w.drag(
            w.ax_ws,
            [
                (_DISC.center[0] + _DISC.radius, _DISC.center[1]),
                (_DISC.center[0] + _DISC.radius + 4, _DISC.center[1]),
            ],
        ),
        lambda w: w.set_values(radius=_DISC.radius + 4),
    ),
    "descent: click the workspace for the start": (
        widgets.descent_explorer,
        lambda w: w.click(w.ax_ws, 25.0, 65.0),
        lambda w: w.set_values(start_x=25.0, start_y=65.0),
    ),
    "wavefront: click the C-space for the goal": (
        widgets.wavefront_explorer,
        lambda w: (w.set_values(click="goal"), w.click(w.ax_cs, *np.degrees(_goal_config()))),
        lambda w: (w.set_values(click="goal"), _goal_by_keys(w)),
    ),
}


@pytest.mark.parametrize("case", list(POINTER_AND_KEYS))
def test_every_pointer_action_has_controls_that_do_the_same(case):
    build, pointer, keys = POINTER_AND_KEYS[case]
    by_mouse, by_keys = build(), build()
    before = by_keys.message
    pointer(by_mouse)
    keys(by_keys)
    assert by_keys.message != before, "the action changed nothing"
    assert by_keys.message == by_mouse.message and by_keys.ok == by_mouse.ok
    for name, c in by_mouse.controls.items():
        got, want = by_keys.value(name), c.value
        if isinstance(want, float):
            assert got == pytest.approx(want, abs=1e-6), name
        else:
            assert got == want, name
    assert _png(by_keys) == _png(by_mouse)


def test_the_tip_button_moves_the_tip_to_the_target_and_says_when_it_cannot():
    w = widgets.arm_explorer()
    button = w.buttons["tip_to_target"]
    assert button in w.children[0].children  # shown above the sliders
    for elbow in ("up", "down"):
        w.set_values(tip_elbow=elbow, x=60.0, y=55.0)
        button.click()
        _healthy(w)
        np.testing.assert_allclose(_xy(w.pose_line)[-1], [60.0, 55.0], atol=1e-6)
        q = SC.arm.inverse(60.0, 55.0, elbow=elbow)
        np.testing.assert_allclose(
            [w.value("alpha_deg"), w.value("beta_deg")], np.degrees(np.mod(q, 2 * np.pi))
        )
    by_mouse = widgets.arm_explorer()
    by_mouse.drag(by_mouse.ax, [tuple(_xy(by_mouse.pose_line)[-1]), (99.0, 99.0)])
    w.set_values(x=99.0, y=99.0)  # out of reach: the pose stays, the status says why
    button.click()
    _problem(w, "cannot reach", "reaches only")
    assert w.message == by_mouse.message
    np.testing.assert_allclose(_xy(w.pose_line)[-1], [60.0, 55.0], atol=1e-6)


ALL_BUILDERS = [*BUILDERS, widgets.roadmap_explorer]

#: A label 9em wide (the explorers' ``description_width``) holds about 17 characters of
#: JupyterLab's 13 px widget font; the browser test measures that none is cut.
LABEL_CHARS = 17


@pytest.mark.parametrize("build", ALL_BUILDERS, ids=lambda b: b.__name__)
def test_every_control_has_a_visible_label_that_fits(build):
    import ipywidgets as W

    w = build()
    shown = [*w.controls.items(), *getattr(w, "buttons", {}).items()]
    for name, c in shown:
        text = c.description.strip()
        assert text, f"{name} has no visible label"
        assert not text.startswith("<"), name  # words, not markup
        if isinstance(c, (W.Button, W.Checkbox)):
            continue  # the label is the button's face, or beside the box: as wide as needed
        assert c.style.description_width == "9em", name
        assert len(text) <= LABEL_CHARS, f"{name}: {text!r} would be cut in a 9em label"


def _numbers(pattern: str, text: str) -> list[float]:
    m = re.search(pattern, text)
    assert m, (pattern, text)
    return [float(g) for g in m.groups()]


@pytest.mark.parametrize("pose", [(133.0, 33.0), (100.0, 0.0)], ids=["free", "colliding"])
def test_arm_status_says_the_pose_the_tip_and_whether_it_collides(pose):
    from course_lib.cspace import collides

    w = widgets.arm_explorer()
    w.set_values(alpha_deg=pose[0], beta_deg=pose[1])
    text = w.message
    a, b, x, y = _numbers(
        r"^Pose \(alpha, beta\) = \(([\d.]+), ([\d.]+)\) deg: the tip is at "
        r"\((-?[\d.]+), (-?[\d.]+)\)",
        text,
    )
    assert (a, b) == pose
    _, tip = SC.arm.forward(*np.radians(pose))
    assert (x, y) == pytest.approx(tuple(tip), abs=0.051)
    hit = bool(collides(SC.arm, SC.workspace, *np.radians(pose)))
    assert hit == (pose == (100.0, 0.0))  # the straight arm at 100 deg crosses the disc
    assert ("the arm collides with an obstacle" in text) == hit, text
    assert ("the arm is clear of the obstacles" in text) == (not hit), text
    assert text.count(". ") <= 1  # one or two sentences


@pytest.mark.parametrize("pose", [(133.0, 33.0), (100.0, 0.0)], ids=["free", "colliding"])
def test_cspace_status_says_the_pose_the_tip_and_whether_it_collides(pose):
    w = widgets.cspace_explorer()
    w.set_values(alpha_deg=pose[0], beta_deg=pose[1])
    text = w.message
    a, b, x, y = _numbers(
        r"the pose \((\d+), (\d+)\) deg puts the tip at \((-?[\d.]+), (-?[\d.]+)\)", text
    )
    assert (a, b) == pose
    _, tip = SC.arm.forward(*np.radians(pose))
    assert (x, y) == pytest.approx(tuple(tip), abs=0.051)
    free = bool(w.cs.is_free(np.radians(pose)))
    assert ("is free (purple): no collision" in text) == free, text
    assert ("the arm collides" in text) == (not free), text


def test_field_status_names_the_field_drawn_and_the_goal_pose():
    w = widgets.field_explorer()
    g = np.degrees(np.mod(SC.goal_q(), 2 * np.pi))
    assert f"The goal (the star) is the pose ({g[0]:.0f}, {g[1]:.0f}) deg." in w.message
    w.set_values(zeta=2.0, eta=0.02, rho0_deg=25.0, aggregate="sum")
    assert w.message.startswith("Potential of zeta 2, eta 0.02, rho0 25.0 deg (sum of "), w.message


def _length_deg(path: np.ndarray) -> float:
    d = (np.diff(np.degrees(path), axis=0) + 180.0) % 360.0 - 180.0
    return float(np.hypot(d[:, 0], d[:, 1]).sum())


def _deg_pair(q) -> tuple[float, float]:
    d = np.degrees(np.mod(np.asarray(q, dtype=float), 2 * np.pi))
    return float(f"{d[0]:.0f}"), float(f"{d[1]:.0f}")


def _assert_route_in_words(w, text: str) -> None:
    path = w.result.path
    a0, b0, j, a1, b1, x, y, ga, gb = _numbers(
        r"From the start \((\d+), (\d+)\) deg the arm moves (\d+) deg in the joints to "
        r"\((\d+), (\d+)\) deg, tip at \((-?[\d.]+), (-?[\d.]+)\); the goal is "
        r"\((\d+), (\d+)\) deg\.$",
        text,
    )
    assert (a0, b0) == _deg_pair(path[0]) and (a1, b1) == _deg_pair(path[-1])
    assert abs(j - _length_deg(path)) <= 0.5
    _, tip = w.arm.forward(*path[-1])
    assert (x, y) == pytest.approx(tuple(tip), abs=0.051)
    goal = (w.value("goal_x"), w.value("goal_y"))
    assert (ga, gb) == _deg_pair(w.arm.inverse(*goal, elbow=w.value("goal_elbow")))


@pytest.mark.parametrize(
    "setup, outcome",
    [(None, "reached the goal"), ("LOCAL_MINIMUM", "stuck in a local minimum")],
)
def test_descent_status_says_the_outcome_the_length_and_the_poses(setup, outcome):
    sc = None if setup is None else scenarios.ALL[setup]
    w = widgets.descent_explorer(sc)
    r = w.result
    want = {"reached": "reached the goal", "local_minimum": "stuck in a local minimum"}
    assert want[r.status] == outcome  # the scenario gives the outcome the case names
    text = w.message
    assert text.startswith(f"descent: {outcome} ") and f" {len(r.path) - 1} steps. " in text
    _assert_route_in_words(w, text)


def test_wavefront_status_says_the_outcome_the_length_the_check_and_the_poses():
    from course_lib.wavefront import first_collision

    w = widgets.wavefront_explorer()
    r = w.result
    text = w.message
    assert r.reached and text.startswith(f"wave-front: reached the goal in {len(r.path) - 1} ")
    clear = first_collision(SC.arm, SC.workspace, r.path) is None
    assert ("the dense re-check finds no collision" in text) == clear
    _assert_route_in_words(w, text)
    w.set_values(goal_x=95.0, goal_y=95.0)  # out of reach: a sentence, no route
    assert not w.ok and "out of the arm's reach" in w.message


def test_status_texts_are_the_same_on_every_build():
    """Deterministic (no timings): notebooks store the status line and nbval compares it."""
    for build in ALL_BUILDERS:
        assert build().message == build().message, build.__name__
