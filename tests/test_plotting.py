"""The drawers: what they draw matches the geometry and the kinematics exactly."""

from __future__ import annotations

import matplotlib
import matplotlib.legend

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402
from matplotlib import animation, patches  # noqa: E402
from matplotlib.artist import Artist  # noqa: E402

from course_lib import Arm, Circle, CSpace, Rectangle, Workspace, build_cspace  # noqa: E402
from course_lib import plotting as P  # noqa: E402

ARM = Arm(35, 35, base=(50, 10))
WS = Workspace(obstacles=[Circle((40, 55), 8), Rectangle(70, 80, 60, 90)])


@pytest.fixture(autouse=True)
def _close_figures():
    yield
    plt.close("all")


@pytest.fixture(scope="module")
def cspace() -> CSpace:
    return build_cspace(ARM, WS, resolution_deg=6)


def _ax(projection=None):
    fig = plt.figure()
    return fig.add_subplot(projection=projection)


def _bowl(cs: CSpace) -> np.ndarray:
    a, b = np.meshgrid(cs.alphas, cs.betas, indexing="ij")
    z = 0.5 * ((a - 2.0) ** 2 + (b - 1.0) ** 2)
    return np.where(cs.occupied, np.inf, z)


def _all_artists(drawn) -> bool:
    return isinstance(drawn, list) and len(drawn) > 0 and all(isinstance(a, Artist) for a in drawn)


# --------------------------------------------------------------------------- workspace


def test_workspace_patches_are_the_geometry():
    ax = _ax()
    drawn = P.draw_workspace(WS, ax=ax, arm=ARM, start=(20, 70), goal=(60, 40))
    assert _all_artists(drawn)
    discs = [a for a in drawn if isinstance(a, patches.Circle)]
    assert len(discs) == 1
    assert discs[0].center == (40.0, 55.0) and discs[0].radius == 8.0
    rects = [a for a in drawn if isinstance(a, patches.Rectangle)]
    walls, box = rects  # the wall outline first, then the obstacle
    assert walls.get_xy() == (0.0, 0.0) and (walls.get_width(), walls.get_height()) == (100, 100)
    assert not walls.get_fill()
    assert box.get_xy() == (70.0, 60.0) and (box.get_width(), box.get_height()) == (10, 30)
    assert ax.get_aspect() == 1.0
    lo, hi = ax.get_xlim()
    assert lo < 0 and hi > 100
    assert "x" in ax.get_xlabel() and "y" in ax.get_ylabel()
    assert ax.get_legend() is not None


def test_workspace_markers():
    ax = _ax()
    P.draw_workspace(WS, ax=ax, arm=ARM, start=(20, 70), goal=(60, 40))
    by_label = {ln.get_label(): ln for ln in ax.get_lines()}
    assert by_label["base"].get_xydata().tolist() == [[50.0, 10.0]]
    assert by_label["start"].get_xydata().tolist() == [[20.0, 70.0]]
    assert by_label["goal"].get_xydata().tolist() == [[60.0, 40.0]]


# --------------------------------------------------------------------------- arm


def test_draw_arm_vertices_are_forward_kinematics():
    q = np.array([1.1, 0.7])
    (line,) = P.draw_arm(ARM, q, ax=_ax())
    elbow, tip = ARM.forward(*q)
    np.testing.assert_allclose(line.get_xydata(), [ARM.base, elbow, tip])


def test_draw_arm_path_fades_older_poses_lighter():
    qs = np.column_stack([np.linspace(0.3, 2.0, 5), np.linspace(0.1, 1.0, 5)])
    lines = P.draw_arm(ARM, qs, ax=_ax())
    assert len(lines) == 5
    elbows, tips = ARM.forward(qs[:, 0], qs[:, 1])
    for line, e, t in zip(lines, elbows, tips, strict=True):
        np.testing.assert_allclose(line.get_xydata(), [ARM.base, e, t])
    alphas = [ln.get_alpha() for ln in lines]
    assert alphas == sorted(alphas) and alphas[0] < alphas[-1] == 1.0
    flat = P.draw_arm(ARM, qs, ax=_ax(), fade=False)
    assert {ln.get_alpha() for ln in flat} == {1.0}


def test_draw_arm_rejects_bad_shape():
    with pytest.raises(ValueError, match="shape"):
        P.draw_arm(ARM, [1.0, 2.0, 3.0], ax=_ax())


# --------------------------------------------------------------------------- C-space


def test_draw_cspace_image_is_the_transposed_grid(cspace):
    ax = _ax()
    drawn = P.draw_cspace(cspace, ax=ax)
    assert _all_artists(drawn)
    im = drawn[0]
    np.testing.assert_array_equal(np.asarray(im.get_array()), cspace.occupied.T)
    assert im.origin == "lower"
    assert tuple(im.get_extent()) == cspace.extent_deg
    assert "deg" in ax.get_xlabel() and "deg" in ax.get_ylabel()
    assert "alpha" in ax.get_xlabel() and "beta" in ax.get_ylabel()
    assert list(ax.get_xticks()) == [0, 90, 180, 270, 360]
    # the course's colours: free purple, occupied yellow
    assert matplotlib.colors.to_hex(im.cmap(im.norm(0))) == P.FREE_COLOR
    assert matplotlib.colors.to_hex(im.cmap(im.norm(1))) == P.OCCUPIED_COLOR
    texts = [t.get_text() for t in ax.get_legend().get_texts()]
    assert texts == ["free", "occupied"]


def test_draw_cspace_colours_hold_when_all_free():
    cs = CSpace.from_occupancy(np.zeros((8, 8), dtype=bool))
    im = P.draw_cspace(cs, ax=_ax())[0]
    assert matplotlib.colors.to_hex(im.cmap(im.norm(0))) == P.FREE_COLOR


# --------------------------------------------------------------------------- field


def test_draw_field_contour_and_surface(cspace):
    z = _bowl(cspace)
    ax = _ax()
    drawn = P.draw_field(z, cspace, ax=ax)
    assert _all_artists(drawn)
    assert "deg" in ax.get_xlabel() and "deg" in ax.get_ylabel()
    assert len(ax.figure.axes) == 2  # the colour bar
    ax3 = _ax("3d")
    surf = P.draw_field(z, cspace, kind="surface", ax=ax3)
    assert _all_artists(surf)
    assert ax3.get_zlabel() == "potential"
    assert "deg" in ax3.get_xlabel()


def test_draw_field_clips_inf_and_huge_values(cspace):
    z = _bowl(cspace)
    z[~cspace.occupied] += np.where(np.arange((~cspace.occupied).sum()) % 50 == 0, 1e12, 0)
    ax3 = _ax("3d")
    P.draw_field(z, cspace, kind="surface", ax=ax3, clip=3.0)
    assert ax3.get_zlim()[1] == pytest.approx(3.0)
    clipped, top = P.clip_potential(z)
    assert np.isfinite(clipped).all() and clipped.max() == top < 1e12


def test_draw_field_surface_needs_3d_axes_and_makes_one(cspace):
    with pytest.raises(ValueError, match="3-D"):
        P.draw_field(_bowl(cspace), cspace, kind="surface", ax=_ax())
    before = len(plt.get_fignums())
    surf = P.draw_field(_bowl(cspace), cspace, kind="surface")
    assert surf[0].axes.name == "3d"
    assert len(plt.get_fignums()) == before + 1


def test_draw_field_surface_is_downsampled():
    cs = CSpace.from_occupancy(np.zeros((360, 360), dtype=bool))
    surf = P.draw_field(_bowl(cs), cs, kind="surface", ax=_ax("3d"))[0]
    assert len(surf.get_paths()) <= 64 * 64


def test_draw_field_rejects_wrong_shape(cspace):
    with pytest.raises(ValueError, match="shape"):
        P.draw_field(np.zeros((3, 3)), cspace, ax=_ax())


# --------------------------------------------------------------------------- wave-front


def test_draw_wavefront_layers(cspace):
    occ = cspace.occupied
    grid = np.where(occ, 1, 2 + np.add.outer(np.arange(cspace.n), np.arange(cspace.n)))
    grid[:5, :5][~occ[:5, :5]] = 0  # some unreached free cells
    ax = _ax()
    drawn = P.draw_wavefront(grid, cspace, ax=ax)
    assert _all_artists(drawn)
    bg, wave = drawn[:2]
    w = wave.get_array()
    np.testing.assert_array_equal(w.mask, (grid < 2).T)
    np.testing.assert_array_equal(w.compressed(), grid.T[grid.T >= 2])
    np.testing.assert_array_equal(np.asarray(bg.get_array()), (grid == 1).T)
    assert "deg" in ax.get_xlabel()
    cbar_ax = drawn[2]
    assert "wave value" in cbar_ax.get_ylabel()
    # obstacles, unreached and the lowest wave value all look different
    obstacle = bg.cmap(bg.norm(1))
    unreached = bg.cmap(bg.norm(0))
    goal = wave.cmap(wave.norm(2))
    assert len({obstacle, unreached, goal}) == 3


# --------------------------------------------------------------------------- paths


def test_draw_path_breaks_where_it_wraps():
    # alpha wraps 355 -> 5 deg, then beta wraps 2 -> -4 (= 356) deg
    path = np.radians([[340, 20], [355, 12], [5, 6], [20, 2], [30, -4], [40, -10]])
    ax = _ax()
    line, start, end = P.draw_path(path, ax=ax)
    x, y = line.get_xdata(), line.get_ydata()
    gaps = np.flatnonzero(np.isnan(x))
    assert len(gaps) == 2 and np.isnan(y[gaps]).all()
    finite = np.column_stack([x, y])[~np.isnan(x)]
    np.testing.assert_allclose(finite, np.mod(np.degrees(path), 360))
    pieces = np.split(np.column_stack([x, y]), gaps)
    for piece in pieces:
        piece = piece[~np.isnan(piece[:, 0])]
        assert np.all(np.abs(np.diff(piece, axis=0)) <= 180)
    assert start.get_xydata().tolist() == [[340.0, 20.0]]
    assert "deg" in ax.get_xlabel() and "deg" in ax.get_ylabel()


def test_draw_path_without_wrap_has_no_break():
    path = np.radians([[10, 10], [20, 30], [40, 50]])
    (line, *_) = P.draw_path(path, ax=_ax())
    assert not np.isnan(line.get_xdata()).any()
    np.testing.assert_allclose(line.get_xydata(), np.degrees(path))


def test_draw_path_workspace_trace_is_the_tip():
    path = np.column_stack([np.linspace(0.5, 2.5, 40), np.full(40, 0.4)])
    drawn = P.draw_path_workspace(ARM, path, ax=_ax(), poses=4)
    assert _all_artists(drawn)
    _, tips = ARM.forward(path[:, 0], path[:, 1])
    np.testing.assert_allclose(drawn[0].get_xydata(), tips)
    arms = drawn[1:]
    assert len(arms) == 4
    np.testing.assert_allclose(arms[0].get_xydata()[-1], tips[0])
    np.testing.assert_allclose(arms[-1].get_xydata()[-1], tips[-1])


def test_animate_path_subsamples_and_closes_its_figure():
    before = set(plt.get_fignums())
    path = np.column_stack([np.linspace(0.5, 2.5, 500), np.full(500, 0.4)])
    anim = P.animate_path(ARM, WS, path, max_frames=10)
    assert isinstance(anim, animation.FuncAnimation)
    assert set(plt.get_fignums()) == before  # closed: not shown again as a still
    frames = list(anim.new_frame_seq())
    assert len(frames) == 10
    html = anim.to_jshtml()
    assert "<script" in html
    # a short path gives one frame per pose
    short = P.animate_path(ARM, WS, path[:3])
    assert len(list(short.new_frame_seq())) == 3
    short.to_jshtml()


# --------------------------------------------------------------------------- axes handling


@pytest.mark.parametrize(
    "draw",
    [
        lambda ax, cs: P.draw_workspace(WS, ax=ax, arm=ARM),
        lambda ax, cs: P.draw_obstacles(WS, ax=ax),
        lambda ax, cs: P.draw_arm(ARM, [1.0, 0.5], ax=ax),
        lambda ax, cs: P.draw_cspace(cs, ax=ax),
        lambda ax, cs: P.draw_field(_bowl(cs), cs, ax=ax),
        lambda ax, cs: P.draw_wavefront(np.where(cs.occupied, 1, 2), cs, ax=ax),
        lambda ax, cs: P.draw_path(np.radians([[10, 10], [50, 60]]), ax=ax),
        lambda ax, cs: P.draw_path_workspace(ARM, np.radians([[10, 10], [50, 60]]), ax=ax),
    ],
)
def test_no_new_figure_when_ax_is_given(draw, cspace):
    ax = _ax()
    before = plt.get_fignums()
    drawn = draw(ax, cspace)
    assert _all_artists(drawn)
    assert plt.get_fignums() == before


def test_new_figure_only_without_ax(cspace):
    before = len(plt.get_fignums())
    P.draw_cspace(cspace)
    assert len(plt.get_fignums()) == before + 1


def test_draw_basin_map_colours_each_outcome():
    from course_lib import CSpace
    from course_lib.plotting import BASIN_COLORS, draw_basin_map

    cs = CSpace.from_occupancy(np.eye(4, dtype=bool))
    out = np.where(cs.occupied, "occupied", "reached").astype("<U14")
    out[0, 3], out[3, 0], out[1, 2] = "local_minimum", "collision", "max_iterations"
    fig, ax = plt.subplots()
    im = draw_basin_map(out, cs, ax=ax)[0]
    names = list(BASIN_COLORS)
    expected = np.vectorize(names.index)(out).T
    np.testing.assert_array_equal(im.get_array(), expected)
    assert "deg" in ax.get_xlabel() and "deg" in ax.get_ylabel()
    with pytest.raises(ValueError, match="unknown outcomes"):
        draw_basin_map(np.full((4, 4), "lost"), cs, ax=ax)
    plt.close(fig)


@pytest.mark.parametrize(
    ("draw", "name"),
    [
        (lambda cs, g: P.draw_wavefront(np.full(g, 1), cs), "labels"),
        (lambda cs, g: P.draw_field(np.zeros(g), cs), "potential"),
        (lambda cs, g: P.draw_basin_map(np.full(g, "reached"), cs), "outcomes"),
    ],
)
def test_every_grid_drawn_over_a_cspace_must_have_its_shape(draw, name):
    cs = CSpace.from_occupancy(np.eye(4, dtype=bool))
    for shape in [(3, 3), (4, 5), (5, 4)]:
        with pytest.raises(ValueError) as info:
            draw(cs, shape)
        assert str(info.value) == f"{name} has shape {shape} but the C-space grid is (4, 4)"


# --------------------------------------------------------------------------- bad input


@pytest.mark.parametrize(
    ("draw", "name"),
    [
        (lambda cs: P.draw_cspace(None), "cspace"),
        (lambda cs: P.draw_field(_bowl(cs), None), "cspace"),
        (lambda cs: P.draw_wavefront(np.where(cs.occupied, 1, 2), None), "cspace"),
        (lambda cs: P.draw_basin_map(np.full(cs.occupied.shape, "reached"), "cs"), "cspace"),
        (lambda cs: P.draw_occupied([[True]]), "cspace"),
        (lambda cs: P.draw_workspace(None), "workspace"),
        (lambda cs: P.draw_workspace(WS, arm=(35, 35)), "arm"),
        (lambda cs: P.draw_obstacles([Circle((40, 55), 8)]), "workspace"),
        (lambda cs: P.draw_arm(None, [1.0, 0.5]), "arm"),
        (lambda cs: P.arm_xy("arm", [1.0, 0.5]), "arm"),
        (lambda cs: P.draw_path_workspace(None, np.zeros((2, 2))), "arm"),
        (lambda cs: P.animate_path(ARM, None, np.zeros((2, 2))), "workspace"),
        (lambda cs: P.draw_cspace(cs, ax="axes"), "ax"),
    ],
)
def test_wrong_kind_of_argument_is_a_type_error_naming_it(draw, name, cspace):
    with pytest.raises(TypeError, match=rf"^{name} must be an? "):
        draw(cspace)


def test_an_unknown_obstacle_shape_is_a_type_error():
    class Blob:
        pass

    ws = Workspace()
    object.__setattr__(ws, "obstacles", (Blob(),))
    with pytest.raises(TypeError, match="Circle or a Rectangle"):
        P.draw_obstacles(ws, ax=_ax())


# --------------------------------------------------------------------------- markers, grey, bars


def test_mark_configs_puts_each_marker_at_its_angles_in_degrees():
    ax = _ax()
    start, goal = np.radians([30.0, 400.0]), np.radians([-90.0, 180.0])
    others = {"a": np.radians([359.0, 1.0]), "b": [2 * np.pi, 0.0]}
    drawn = P.mark_configs(ax=ax, start=start, goal=goal, others=others)
    assert [m.get_label() for m in drawn] == ["start", "goal", "a", "b"]
    xy = [m.get_xydata()[0].tolist() for m in drawn]
    np.testing.assert_allclose(xy, [[30, 40], [270, 180], [359, 1], [0, 0]], atol=1e-9)
    assert drawn[0].get_color() == P.START_COLOR and drawn[0].get_marker() == "o"
    assert drawn[1].get_color() == P.GOAL_COLOR and drawn[1].get_marker() == "*"
    # a legend names them all
    assert [t.get_text() for t in ax.legend().get_texts()] == ["start", "goal", "a", "b"]


def test_mark_configs_on_a_surface_uses_the_height():
    ax = _ax("3d")
    (m,) = P.mark_configs(ax=ax, goal=[1.0, 2.0], height=lambda q: float(q.sum()) + 0.5)
    xs, ys, zs = m.get_data_3d()
    np.testing.assert_allclose([xs[0], ys[0], zs[0]], [np.degrees(1.0), np.degrees(2.0), 3.5])


def test_mark_configs_rejects_a_path():
    with pytest.raises(ValueError, match=r"start must be a finite configuration \(alpha, beta\)"):
        P.mark_configs(ax=_ax(), start=np.zeros((3, 2)))


def test_draw_occupied_is_the_occupied_cells_only(cspace):
    ax = _ax()
    (im,) = P.draw_occupied(cspace, ax=ax)
    arr = im.get_array()
    np.testing.assert_array_equal(arr.mask, ~cspace.occupied.T)
    assert np.all(arr.compressed() == 1)
    assert im.get_extent() == list(cspace.extent_deg)
    assert im.cmap(im.norm(1))[:3] == pytest.approx((0.6, 0.6, 0.6))


def test_draw_length_bars_heights_positions_and_missing():
    lengths = {
        "A": {"p": 10.0, "q": 20.0, "r": 30.0},
        "B": {"p": None, "q": 5.0, "r": 6.0},
    }
    ax = _ax()
    drawn = P.draw_length_bars(lengths, ax=ax, ylabel="path length (deg)")
    bars = [a for a in drawn if isinstance(a, patches.Rectangle)]
    texts = [a for a in drawn if not isinstance(a, patches.Rectangle)]
    assert [b.get_height() for b in bars] == [10.0, 20.0, 5.0, 30.0, 6.0]  # planner by planner
    centres = [b.get_x() + b.get_width() / 2 for b in bars]
    # each group is centred on its tick: p left of the tick, q on it, r right of it
    np.testing.assert_allclose(centres, [0 - 0.8 / 3, 0, 1, 0.8 / 3, 1 + 0.8 / 3])
    assert len(texts) == 1 and texts[0].get_text() == "not reached"
    assert texts[0].get_position()[0] == pytest.approx(1 - 0.8 / 3)
    assert [t.get_text() for t in ax.get_xticklabels()] == ["A", "B"]
    assert ax.get_ylabel() == "path length (deg)" and ax.get_xlabel() == "set-up"
    handles, labels = ax.get_legend_handles_labels()
    assert labels == ["p", "q", "r"]


def test_draw_length_bars_needs_the_same_planners_everywhere():
    with pytest.raises(ValueError, match="same planners"):
        P.draw_length_bars({"A": {"p": 1.0}, "B": {"q": 1.0}}, ax=_ax())
    with pytest.raises(TypeError, match="lengths must be"):
        P.draw_length_bars([1.0, 2.0], ax=_ax())


# --------------------------------------------------------------------------- wave legend


def test_wave_legend_stays_below_the_x_label_and_survives_a_marker_legend(cspace):
    labels = np.where(cspace.occupied, 1, 2)
    labels[:3, :3][~cspace.occupied[:3, :3]] = 0
    for size in [(6, 5), (4, 3), (11, 4.8)]:
        fig, ax = plt.subplots(figsize=size)
        P.draw_wavefront(labels, cspace, ax=ax)
        P.mark_configs(ax=ax, start=[1.0, 1.0], goal=[2.0, 2.0])
        ax.legend(loc="upper right")
        fig.canvas.draw()
        legends = [a for a in ax.get_children() if isinstance(a, matplotlib.legend.Legend)]
        texts = {t.get_text() for leg in legends for t in leg.get_texts()}
        assert {"obstacle", "unreached (free)", "start", "goal"} <= texts
        patch_legend = next(
            leg for leg in legends if "obstacle" in {t.get_text() for t in leg.get_texts()}
        )
        renderer = fig.canvas.get_renderer()
        box = patch_legend.get_window_extent(renderer)
        label = ax.xaxis.label.get_window_extent(renderer)
        assert box.y1 < label.y0, f"legend overlaps the x label at figsize {size}"
        # and it is drawn: not clipped away, inside what a tight savefig (inline backend) keeps
        assert not patch_legend.get_clip_on()
        tight = fig.get_tightbbox(renderer).transformed(fig.dpi_scale_trans)
        assert tight.y0 <= box.y0 + 1e-6 and tight.x0 <= box.x0 and box.x1 <= tight.x1
        plt.close(fig)


def test_workspace_legend_covers_no_part_of_the_room():
    fig, ax = plt.subplots(figsize=(5, 5))
    drawn = P.draw_workspace(WS, ax=ax, arm=ARM, start=(20, 70), goal=(100, 100))
    fig.canvas.draw()
    legend = drawn[-1]
    assert isinstance(legend, matplotlib.legend.Legend)
    box = legend.get_window_extent(fig.canvas.get_renderer())
    room = ax.transData.transform([[0, 0], [100, 100]])  # display corners of the walls
    assert box.x0 > room[1, 0] or box.y1 < room[0, 1] or box.y0 > room[1, 1]


def test_draw_occupied_over_a_zoomed_plot_keeps_its_limits_and_ticks(cspace):
    ax = _ax()
    ax.set(xlim=(100, 150), ylim=(40, 90), xticks=[100, 125, 150])
    P.draw_occupied(cspace, ax=ax)
    assert ax.get_xlim() == (100, 150) and ax.get_ylim() == (40, 90)
    assert list(ax.get_xticks()) == [100, 125, 150]


@pytest.mark.parametrize("alias", ["lw", "linewidth"])
def test_path_drawers_take_line_property_aliases(alias):
    path = np.radians([[10, 10], [50, 60]])
    (line, *_) = P.draw_path(path, ax=_ax(), **{alias: 3.5})
    (trace, *_) = P.draw_path_workspace(ARM, path, ax=_ax(), poses=0, **{alias: 3.5})
    assert line.get_linewidth() == trace.get_linewidth() == 3.5


# -- issue 24: every drawer refuses bad arguments at its entry, naming them --------------------


def test_a_path_with_nan_is_refused_naming_it_not_drawn_with_a_gap():
    bad = np.array([[0.5, 0.5], [np.nan, 0.5], [0.7, 0.5]])
    for draw in (
        lambda: P.draw_path(bad, ax=_ax()),
        lambda: P.path_deg_for_plot(bad),
        lambda: P.draw_path_workspace(Arm(35, 35, base=(50, 10)), bad, ax=_ax()),
    ):
        with pytest.raises(ValueError, match=r"^path must be .*NaN"):
            draw()
    with pytest.raises(ValueError, match=r"^path must be .*M >= 1"):
        P.draw_path(np.zeros((0, 2)), ax=_ax())


def test_a_string_is_not_a_flag_of_a_drawer(cspace):
    # "no" is truthy: before, draw_arm(fade="no") faded and draw_cspace(legend="no") drew one
    arm = Arm(35, 35, base=(50, 10))
    calls = {
        "fade": lambda: P.draw_arm(arm, [[0, 0], [1, 1]], ax=_ax(), fade="no"),
        "legend": lambda: P.draw_cspace(cspace, ax=_ax(), legend="no"),
        "markers": lambda: P.draw_path([[0, 0], [1, 1]], ax=_ax(), markers="no"),
        "colorbar": lambda: P.draw_field(_bowl(cspace), cspace, ax=_ax(), colorbar="no"),
        "filled": lambda: P.draw_field(_bowl(cspace), cspace, ax=_ax(), filled="no"),
    }
    for name, call in calls.items():
        with pytest.raises(TypeError, match=rf"^{name} must be True or False, got str 'no'"):
            call()


def test_a_refused_drawing_leaves_no_figure_behind():
    # draw_arm and draw_path made their figure before looking at q: a refusal left it open
    plt.close("all")
    arm = Arm(35, 35, base=(50, 10))
    with pytest.raises(ValueError, match="^q must be"):
        P.draw_arm(arm, [np.inf, 0.0])
    with pytest.raises(TypeError, match="^label must be"):
        P.draw_path([[0, 0], [1, 1]], label=3)
    with pytest.raises(TypeError, match="^min_alpha must be"):
        P.draw_arm(arm, [0.0, 0.0], min_alpha="0.2")
    assert plt.get_fignums() == []


def test_animate_path_checks_its_frames_and_figure():
    arm, ws = Arm(35, 35, base=(50, 10)), Workspace(obstacles=[Circle((40, 60), 8)])
    path = [[0.5, 0.5], [0.6, 0.5]]
    for kw, error, name in [
        ({"interval": True}, TypeError, "interval"),  # was a 1 ms interval
        ({"interval": 12.5}, TypeError, "interval"),
        ({"max_frames": 2.5}, TypeError, "max_frames"),
        ({"max_frames": True}, TypeError, "max_frames"),  # was one frame
        ({"figsize": (5.0, np.nan)}, ValueError, "figsize"),
        ({"figsize": (5.0, 0.0)}, ValueError, "figsize"),
        ({"dpi": -72}, ValueError, "dpi"),
    ]:
        with pytest.raises(error, match=rf"^{name} must be"):
            P.animate_path(arm, ws, path, **kw)
    assert plt.get_fignums() == []


def test_clip_potential_takes_inf_on_obstacles_but_refuses_nan():
    z, top = P.clip_potential([0.0, 1.0, np.inf], clip=0.5)
    assert z.tolist() == [0.0, 0.5, 0.5] and top == 0.5
    with pytest.raises(ValueError, match="^potential must be .*NaN"):
        P.clip_potential([0.0, np.nan, 1.0])  # was clipped to the ceiling, unseen
    with pytest.raises(ValueError, match="^percentile must be a finite number in"):
        P.clip_potential([0.0, 1.0], percentile=150)  # numpy's own error before
    with pytest.raises(TypeError, match="^clip must be"):
        P.clip_potential([0.0, 1.0], clip=True)  # was a ceiling of 1.0


def test_colours_and_colour_maps_are_checked_naming_the_argument(cspace):
    with pytest.raises(TypeError, match="^color must be a matplotlib colour"):
        P.draw_occupied(cspace, ax=_ax(), color=None)  # was a colour map of None
    with pytest.raises(ValueError, match="^color must be a matplotlib colour"):
        P.draw_occupied(cspace, ax=_ax(), color="")
    labels = np.full(cspace.occupied.shape, 2)
    with pytest.raises(ValueError, match="^cmap must be the name of a matplotlib colour map"):
        P.draw_wavefront(labels, cspace, ax=_ax(), cmap="no such map")
    with pytest.raises(ValueError, match="^labels must be .*integer wave labels"):
        P.draw_wavefront(labels + 0.5, cspace, ax=_ax())


def test_mark_configs_checks_every_point_and_the_size_before_drawing():
    ax = _ax()
    with pytest.raises(ValueError, match="^q1 must be a finite configuration"):
        P.mark_configs(ax=ax, others={"q1": [np.nan, 0.0]})
    with pytest.raises(ValueError, match="^size must be a finite number > 0"):
        P.mark_configs(ax=ax, start=[0.0, 0.0], size=np.inf)
    assert len(ax.lines) == 0  # nothing drawn by a refused call


def test_zoom_cspace_is_a_square_round_every_point_inside_the_plot():
    rng = np.random.default_rng(7)
    ax = _ax()
    for _ in range(200):
        pts = [rng.uniform(0, 2 * np.pi, size=(rng.integers(1, 6), 2)) for _ in range(2)]
        margin, ticks = float(rng.uniform(0, 120)), float(rng.choice([10, 30, 45]))
        xlim, ylim = P.zoom_cspace(*pts, ax=ax, margin=margin, ticks=ticks)
        deg = np.degrees(np.vstack(pts))
        side = min(np.ptp(deg, axis=0).max() + 2 * margin, 360.0)
        for k, (lo, hi) in enumerate((xlim, ylim)):
            assert hi - lo == pytest.approx(side)  # square, of the stated side
            assert 0.0 <= lo and hi <= 360.0 + 1e-9  # inside the plot
            assert lo - 1e-9 <= deg[:, k].min() and deg[:, k].max() <= hi + 1e-9
            mid = (deg[:, k].min() + deg[:, k].max()) / 2
            if 0.0 < lo and hi < 360.0:  # not moved: centred on the points
                assert (lo + hi) / 2 == pytest.approx(mid)
        assert ax.get_xlim() == pytest.approx(xlim) and ax.get_ylim() == pytest.approx(ylim)
        assert np.allclose(np.diff(ax.get_xticks()), ticks)
    plt.close(ax.figure)


def test_zoom_cspace_refuses_what_it_cannot_zoom_on():
    with pytest.raises(TypeError, match="at least one path"):
        P.zoom_cspace(ax=_ax())
    with pytest.raises(ValueError, match="^margin must be"):
        P.zoom_cspace([0.0, 0.0], ax=_ax(), margin=-1)
    with pytest.raises(TypeError, match="^ax must be an Axes"):
        P.zoom_cspace([0.0, 0.0], ax=None)
