"""Every computed result the notebooks' prose states, recomputed from ``course_lib``.

One section per notebook. Each test quotes the sentence it keeps true (in its docstring or
the assertion's message), recomputes the number, range, ordering or winner with the
library, and fails when a library change moves it, so that the prose is corrected with the
change instead of silently going wrong. Claims about the course's own set-ups are checked
on those set-ups (``scenarios.ALL``); the notebooks print, rather than quote, whatever
depends on a set-up an instructor may switch. Claims about time are not checked here: the
notebooks state them as orders of magnitude or as ratios printed beside the measurement.

Expensive results (C-spaces, paths, the tables of notebook 08, basin maps) are computed
once per session by the cached functions below.
"""

from __future__ import annotations

import inspect
import math
from functools import cache, partial

import numpy as np
import pytest
from scipy import ndimage

from course_lib import (
    Arm,
    Workspace,
    arm3,
    basin_map,
    beyond,
    build_cspace,
    first_collision,
    gradient_descent,
    paths,
    scenarios,
    wavefront,
    wavefront_path,
)
from course_lib.cspace import collides
from course_lib.descent import STATUSES
from course_lib.roadmap import build_roadmap
from course_lib.wavefront import wave_labels, wave_path
from course_lib.weighted import weighted_costs, weighted_wavefront_path

P1, P2, P3, LM = scenarios.PATH_1, scenarios.PATH_2, scenarios.PATH_3, scenarios.LOCAL_MINIMUM
NOTES = ("PATH_1", "PATH_2", "PATH_3")  # the course notes' three set-ups
DISC = scenarios.WORKSPACE.obstacles[0]


def deg(q) -> np.ndarray:
    return np.degrees(np.asarray(q, dtype=float))


def pct_shorter(long: float, short: float) -> float:
    return 100 * (1 - short / long)


def obstacle_cells(s: scenarios.Scenario) -> np.ndarray:
    """Cells occupied only because of the obstacle (not by the walls)."""
    walls = build_cspace(s.arm, Workspace(bounds=s.workspace.bounds), s.resolution_deg)
    return s.cspace().occupied & ~walls.occupied


@cache
def descent(name: str):
    s = scenarios.ALL[name]
    return s.descend(s.cspace())


@cache
def wave(name: str, wrap: bool = False):
    s = scenarios.ALL[name]
    return wavefront_path(s.cspace(), s.start_q(), s.goal_q(), wrap=wrap)


@cache
def length_rows() -> dict[tuple[str, str], dict]:
    return {(r["setup"], r["planner"]): r for r in beyond.length_table()}


@cache
def roadmap_rows() -> dict[str, dict]:
    return {r["setup"]: r for r in beyond.roadmap_table()}


@cache
def basin(which: str) -> np.ndarray:
    g = {"LM": LM, "LM up": LM.with_(goal_elbow="up"), "PATH_1": P1}[which]
    return basin_map(g.field(), g.step)


def tip_travel(s: scenarios.Scenario, path: np.ndarray) -> float:
    return paths.tip_travel(s.arm, path)


def joint_deg(path: np.ndarray) -> float:
    return math.degrees(paths.joint_length(path))


# ======================================================================================
# 00 · Start here
# ======================================================================================


def test_00_the_notes_points_read_as_angles_leave_the_room_read_as_tips_are_free():
    """'Read as joint angles, every one of the six puts the tip outside the walls (`x` above
    100 or `y` below 0) ... Read as points in the room ... all six are free poses.'"""
    for name in NOTES:
        p = scenarios.ALL[name]
        for point, q in ((p.start, p.start_q()), (p.goal, p.goal_q())):
            tip = p.arm.forward(*np.radians(point))[1]
            assert tip[0] > 100 or tip[1] < 0, (name, point, tip)
            assert collides(p.arm, p.workspace, *np.radians(point))
            assert not collides(p.arm, p.workspace, *q)


def test_00_the_disc_bends_every_path_without_blocking_any():
    """'the disc sits close to the tip's way between the notes' starts and goals, so it
    bends every path without blocking any.'"""
    for name in NOTES:
        p = scenarios.ALL[name]
        line = np.linspace(p.start_q(), p.goal_q(), 50)  # straight in joint space
        assert first_collision(p.arm, p.workspace, line) is not None
        assert first_collision(p.arm, Workspace(bounds=p.workspace.bounds), line) is None
        assert wave(name).reached and descent(name).reached


def test_00_model_answers():
    """Exercise 1: '`beta = -90°` ... prints the tip `[15. 45.]`'; Exercise 2: 'the tip at
    about `(2.2, 57.8)` ... 2.2 units from the left wall ... The arm's nearest point to the
    disc's centre `(40, 60)` is about 20.8 units away ... `collides(...)` is `False`.'"""
    s = scenarios.DEFAULT
    elbow, tip = s.arm.forward(np.radians(90), np.radians(-90))
    assert np.allclose(elbow, (50, 45)) and np.allclose(tip, (15, 45))
    q = np.radians([120, -30])
    elbow, tip = s.arm.forward(*q)
    assert np.allclose(elbow.round(1), (32.5, 40.3)) and np.allclose(tip.round(1), (2.2, 57.8))
    assert not collides(s.arm, s.workspace, *q)
    pts = np.concatenate(
        [np.linspace(s.arm.base, elbow, 2001), np.linspace(elbow, tip, 2001)]
    )  # both links, densely
    nearest = np.linalg.norm(pts - DISC.center, axis=1).min()
    assert round(nearest, 1) == 20.8 and nearest > DISC.radius


def test_00_convention_check():
    """'with `alpha = 90°` link 1 points straight up; with `beta = 90°` link 2 ... points
    along +x.'"""
    elbow, tip = scenarios.DEFAULT.arm.forward(np.radians(90), np.radians(90))
    assert np.allclose(elbow - scenarios.DEFAULT.arm.base, (0, 35))
    assert np.allclose(tip - elbow, (35, 0))


# ======================================================================================
# 01 · Kinematics
# ======================================================================================


def test_01_the_tips_of_random_poses_fill_the_annulus():
    """'Every tip lies between the dashed circles of radius |l1 - l2| and l1 + l2'."""
    uneven = Arm(40, 25, base=(50, 50))
    a, b = np.random.default_rng(0).uniform(0, 2 * np.pi, (2, 5000))
    d = np.linalg.norm(uneven.forward(a, b)[1] - uneven.base, axis=1)
    assert uneven.reach == (15, 65)
    assert d.min() >= 15 - 1e-9 and d.max() <= 65 + 1e-9
    assert d.min() < 15.1 and d.max() > 64.9  # and they reach both circles


def test_01_the_two_elbows_mirror_beta_and_coincide_on_the_circle():
    """'Their `beta` values are mirror images (β and 360° − β)'; 'On the circles
    themselves ... the two elbows coincide'."""
    arm = scenarios.DEFAULT.arm
    (_, b_up), (_, b_down) = arm.inverse(60, 40, elbow="up"), arm.inverse(60, 40, elbow="down")
    assert math.isclose(math.degrees(b_up) + math.degrees(b_down), 360)
    stretched = (arm.base[0] + arm.l1 + arm.l2, arm.base[1])
    assert np.allclose(arm.inverse(*stretched, elbow="up"), arm.inverse(*stretched, elbow="down"))


def test_01_the_far_and_near_targets_fail_for_the_reasons_given():
    """'The first target is too far (beyond l1 + l2 ...), the second too close (inside
    |l1 - l2| ...)'."""
    lopsided = Arm(50, 30, base=(50, 10))
    lo, hi = lopsided.reach
    assert math.dist((50, 95), lopsided.base) > hi and math.dist((50, 12), lopsided.base) < lo


def test_01_the_slip_of_exercise_3_shows_only_with_unequal_links():
    """'with l1 there ... the stretched arm (beta = 0) would reach 2 * l1 ... The course's
    arm has l1 = l2 = 35, so there the slip changes nothing: only an arm with unequal links,
    such as `uneven` or `lopsided` above, shows it.'"""
    arm = scenarios.DEFAULT.arm
    assert arm.l1 == arm.l2 == 35
    for other in (Arm(40, 25, base=(50, 50)), Arm(50, 30, base=(50, 10))):
        assert other.l1 != other.l2


# ======================================================================================
# 02 · The configuration space
# ======================================================================================


def test_02_the_three_poses_collide_as_their_titles_say():
    """'The left pose is the set-up's start; in the course's set-up, in the middle link 1
    points below the base and leaves the room through the floor, and on the right link 2
    crosses the disc'."""
    s = scenarios.DEFAULT
    assert not collides(s.arm, s.workspace, *s.start_q())
    elbow = s.arm.forward(*np.radians([-60, 30]))[0]
    assert elbow[1] < 0  # link 1 through the floor
    q = np.radians([100, 20])
    assert collides(s.arm, s.workspace, *q)
    assert not collides(s.arm, Workspace(bounds=s.workspace.bounds), *q)  # the disc does it


def test_02_the_floor_columns_are_where_link_1_points_below_the_floor():
    """'The broad yellow block on the right ... is the floor: ... below the horizontal by
    more than arcsin(y_b / l_1), the elbow is under the floor' (every beta collides)."""
    s = scenarios.DEFAULT
    cs = s.cspace()
    floor = np.degrees(cs.alphas[cs.occupied.all(axis=1)])
    edge = math.degrees(math.asin(s.arm.base[1] / s.arm.l1))
    inside = np.degrees(cs.alphas)[
        (np.degrees(cs.alphas) > 180 + edge) & (np.degrees(cs.alphas) < 360 - edge)
    ]
    assert np.array_equal(floor, inside)


def test_02_the_obstacle_makes_two_strips_one_band_on_the_torus():
    """'The two thin curved yellow strips ... are the obstacle: poses where link 2 crosses
    the disc (link 1 is too short to reach it). The lower strip has `beta` below 180° ...,
    the upper one `beta` above 180°'; 'Even the two obstacle strips turn out to be one band
    that leaves the map at the top and comes back at the bottom.'"""
    s = scenarios.DEFAULT
    assert math.dist(s.arm.base, DISC.center) - DISC.radius > s.arm.l1
    only = obstacle_cells(s)
    labels, n = ndimage.label(only, structure=np.ones((3, 3)))
    assert n == 2
    betas = np.degrees(s.cspace().betas)
    sides = sorted(
        (betas[np.nonzero(labels == k)[1]].max() < 180, betas[np.nonzero(labels == k)[1]].min())
        for k in (1, 2)
    )
    assert [below for below, _ in sides] == [False, True]  # one above 180°, one below
    top, bottom = only[:, -1], only[:, 0]  # both strips reach the beta seam ...
    assert top.any() and bottom.any()
    stacked = np.concatenate([only, only], axis=1)  # ... and join across it
    assert (
        ndimage.label(stacked[:, s.cspace().n // 2 : -s.cspace().n // 2], np.ones((3, 3)))[1] == 1
    )


def test_02_the_mirror_answer_holds():
    """The think answer: 'occupied_mirrored[i, j] == occupied[(N // 2 - i) % N, (-j) % N]'
    for the disc mirrored to (60, 60)."""
    from course_lib import Circle

    s = scenarios.DEFAULT
    cs = s.cspace()
    n = cs.n
    mirrored = Workspace(obstacles=[Circle((60, 60), 8)])
    i, j = (n // 2 - np.arange(n)) % n, (-np.arange(n)) % n
    assert np.array_equal(
        build_cspace(s.arm, mirrored, cs.resolution_deg).occupied, cs.occupied[i][:, j]
    )


# ======================================================================================
# 03 · Potential fields
# ======================================================================================


@cache
def fields03():
    s = scenarios.DEFAULT
    cs = s.cspace()
    return s, cs, s.field(cs), s.with_(aggregate="sum").field(cs)


def test_03_the_gains_and_the_obstacle_points():
    """'$\\zeta = 1$, $\\eta = 0.01$ and $\\rho_0 = 0.3$ rad (about 17°)'; 'Most samples
    are obstacle points, and most of those come from the walls'; '32,400 × 21,058, about
    680 million distances'; 'Halving the grid spacing gives four times the samples *and*
    about four times the points.'"""
    s, cs, field, _ = fields03()
    assert (s.zeta, s.eta, s.rho0) == (1, 0.01, 0.3) and round(math.degrees(s.rho0)) == 17
    points = len(field.obstacle_points)
    walls = build_cspace(s.arm, Workspace(bounds=s.workspace.bounds), s.resolution_deg)
    assert points > cs.n**2 / 2 and walls.occupied.sum() > points / 2
    assert round(cs.n**2 * points / 1e7) * 10 == 680
    fine = build_cspace(s.arm, s.workspace, s.resolution_deg / 2)
    assert fine.occupied.size == 4 * cs.occupied.size
    assert 3.5 < fine.occupied.sum() / cs.occupied.sum() < 4.5


def test_03_at_the_start_the_attraction_is_most_and_max_repels_less():
    """'Most of either value is the attraction alone ...; with "sum" the rest comes from
    all the obstacle points within rho0 ..., with "max" only from the nearest one, so its
    repulsion is smaller.'"""
    s, _, field, field_sum = fields03()
    q = s.start_q()
    attraction = 0.5 * s.zeta * np.sum((q - s.goal_q()) ** 2)
    u_max, u_sum = float(field.potential(q)), float(field_sum.potential(q))
    assert attraction > u_max / 2 and attraction > u_sum / 2
    assert attraction < u_max < u_sum


def test_03_sum_and_max_along_the_line():
    """'In the middle of each free stretch the curves coincide ...; Near each occupied
    stretch both rise steeply, but "sum" (orange) rises earlier and higher'."""
    _, cs, field, field_sum = fields03()
    alphas = np.radians(np.linspace(60, 200, 701))
    line = np.stack([alphas, np.full_like(alphas, np.radians(60))], axis=-1)
    free = cs.is_free(line)
    u, u_sum = field.potential(line[free]), field_sum.potential(line[free])
    assert np.all(u_sum >= u - 1e-12)
    assert np.any(np.isclose(u_sum, u)) and np.any(u_sum > 2 * u)
    assert (~free).any() and free.any()


def test_03_the_force_at_the_start_points_up_the_channel_with_max_across_with_sum():
    """'with "max" the force at the start points mostly towards larger beta (the second
    component is the larger) ...; with "sum" the many wall points ... push mostly towards
    larger alpha.'"""
    s, _, field, field_sum = fields03()
    f, f_sum = field.force(s.start_q()), field_sum.force(s.start_q())
    assert f[1] > abs(f[0]) and f[1] > 0
    assert f_sum[0] > abs(f_sum[1]) and f_sum[0] > 0


def test_03_the_right_edge_pocket_joins_the_rest_only_across_the_seam():
    """'The small free pocket at the right edge (near α = 355°) is joined to the rest only
    across the 360°/0° seam'."""
    _, cs, _, _ = fields03()
    free = ~cs.occupied
    labels, _ = ndimage.label(free, structure=np.ones((3, 3)))
    edge = labels[-3:][free[-3:]]  # free cells at alpha 354-358 deg
    pocket = np.bincount(edge).argmax()
    assert pocket != labels[cs.cell_of(scenarios.DEFAULT.start_q())]
    assert labels[0][free[0]].size and pocket not in labels[0]
    wrapped = np.concatenate([free[-20:], free[:20]])  # across the alpha seam
    lab2, _ = ndimage.label(wrapped, structure=np.ones((3, 3)))
    assert lab2[19][free[-1]].size and set(lab2[19][free[-1]]) & set(lab2[20][free[0]])


# ======================================================================================
# 04 · Gradient descent
# ======================================================================================


def test_04_the_first_steps_grow_both_angles():
    """'in the course's set-up (`PATH_1`) `alpha` and `beta` both grow'."""
    path = descent("PATH_1").path[:6]
    assert np.all(np.diff(path, axis=0) > 0)


def test_04_the_stop_rules_and_their_defaults():
    """'The defaults are 20 steps and 0.1'; '"max_iterations": ... (default 10,000)'."""
    sig = inspect.signature(gradient_descent).parameters
    assert sig["window"].default == 20 and sig["min_progress"].default == 0.1
    assert sig["max_iters"].default == 10_000


def test_04_each_rule_provoked_on_the_course_set_up():
    """'As set up, the descent ends closer to the goal than one step ... Cut off after 30
    steps, it says so ("max_iterations") ... With `tol=0` ... the progress rule stops it; it
    is at the bottom of the valley ... Without repulsion ... it runs straight for the goal
    and into the disc's image ("collision"). The trapped set-up `trap` stops far from its
    goal'."""
    s = scenarios.DEFAULT
    cs = s.cspace()
    field = s.field(cs)
    r = descent("DEFAULT")
    assert r.status == "reached" and np.linalg.norm(r.path[-1] - s.goal_q()) < s.step
    assert gradient_descent(field, s.start_q(), s.step, max_iters=30).status == "max_iterations"
    r0 = gradient_descent(field, s.start_q(), s.step, tol=0)
    assert r0.status == "local_minimum" and np.linalg.norm(r0.path[-1] - s.goal_q()) < s.step
    free_run = s.with_(eta=0).descend(cs)
    assert free_run.status == "collision"
    assert obstacle_cells(s)[cs.cell_of(free_run.path[-1])]  # the disc's image, not a wall
    trapped = descent("LOCAL_MINIMUM")
    assert trapped.status == "local_minimum"
    assert np.linalg.norm(trapped.path[-1] - LM.goal_q()) > 1  # rad: far


def test_04_the_three_paths():
    """'with the elbow up at both ends'; 'Longer links change the C-space: the occupied
    regions grow ... and the disc's finger is thicker'; PATH_3: 'The goal configuration
    moves to larger `alpha` ..., so the path ... needs fewer steps'; 'On the course's
    set-ups PATH_1, PATH_2 and PATH_3 the descent reaches the goal'."""
    for name in NOTES:
        p = scenarios.ALL[name]
        assert p.start_elbow == p.goal_elbow == "up"
        assert descent(name).status == "reached"
    assert P2.cspace().occupied.mean() > P1.cspace().occupied.mean()
    assert obstacle_cells(P2).sum() > obstacle_cells(P1).sum()
    assert P3.goal_q()[0] > P2.goal_q()[0]
    assert descent("PATH_3").iterations < min(
        descent("PATH_1").iterations, descent("PATH_2").iterations
    )


def test_04_the_tip_passes_left_of_and_below_the_disc():
    """PATH_1: 'In the room the tip first drops down the left side of the disc, then runs
    right, below it, to the goal point; the elbow swings down towards the lower left on the
    way, and neither link touches the disc.'; PATH_2 'goes down past the left of the disc and
    then right, below it'; PATH_3: 'the tip again passes left of and below the disc.'"""
    for name in NOTES:
        s = scenarios.ALL[name]
        path = descent(name).path
        elbows, tips = s.arm.forward(path[:, 0], path[:, 1])
        rel = tips - DISC.center
        angle = np.degrees(np.unwrap(np.arctan2(rel[:, 1], rel[:, 0])))
        assert angle[0] < 180 < 270 < angle[-1] and np.all(np.diff(angle) > -5), name
        assert first_collision(s.arm, s.workspace, path) is None
    elbows = P1.arm.forward(descent("PATH_1").path[:, 0], descent("PATH_1").path[:, 1])[0]
    assert elbows[:, 0].min() < elbows[0, 0] - 5 and elbows[:, 1].min() < elbows[0, 1] - 5


def test_04_exercise_2_rule_gives_the_same_paths_but_stops_sooner_on_the_trap():
    """'on PATH_1 to PATH_3 both rules give the same paths, but on LOCAL_MINIMUM the
    stricter exercise rule stops sooner.'"""
    for name in (*NOTES, "LOCAL_MINIMUM"):
        s = scenarios.ALL[name]
        strict = gradient_descent(s.field(), s.start_q(), s.step, window=10, min_progress=0.3)
        if name == "LOCAL_MINIMUM":
            assert strict.iterations < descent(name).iterations
        else:
            assert np.array_equal(strict.path, descent(name).path)


def test_04_explorer_suggestions():
    """'make the step larger ...: far fewer steps'; 'raise `rho0` to about 60° and the
    repulsion fills the channel until the descent stalls.'"""
    s = scenarios.DEFAULT
    big = s.with_(step=math.radians(4)).descend()
    assert big.reached and big.iterations < descent("DEFAULT").iterations / 2
    assert not s.with_(rho0=math.radians(60)).descend().reached


# ======================================================================================
# 05 · Local minima
# ======================================================================================


def test_05_the_trap_and_where_the_arm_stops():
    """'the descent stopped making progress, still far from the goal'; 'the tip has moved
    a few units down from (30, 80) and the elbow has swung a little to the left: the arm is
    still beside the disc'."""
    r = descent("LOCAL_MINIMUM")
    stop = r.path[-1]
    tip0, tip = LM.arm.forward(*LM.start_q())[1], LM.arm.forward(*stop)[1]
    elbow0, elbow = LM.arm.forward(*LM.start_q())[0], LM.arm.forward(*stop)[0]
    assert 2 < tip0[1] - tip[1] < 10 and abs(tip[0] - tip0[0]) < 2
    assert 0 < elbow0[0] - elbow[0] < 10
    assert np.linalg.norm(tip - LM.goal) > 30


def test_05_the_forces_at_the_trap():
    """'the pull towards the goal points almost straight into the obstacle's image ... The
    repulsion of the nearest obstacle sample, a few degrees away, pushes back nearly as
    hard, and what is left ... is a small part of the pull'."""
    cs = LM.cspace()
    stop = descent("LOCAL_MINIMUM").path[-1]
    pts = cs.q_of(*np.nonzero(cs.occupied))
    rho_all = np.linalg.norm(pts - stop, axis=1)
    k = np.argmin(rho_all)
    rho = rho_all[k]
    f_att = -LM.zeta * (stop - LM.goal_q())
    f_rep = LM.eta * (1 / rho - 1 / LM.rho0) / rho**2 * (stop - pts[k]) / rho
    off = math.degrees(math.acos(f_att @ -f_rep / np.linalg.norm(f_att) / np.linalg.norm(f_rep)))
    assert off < 20 and math.degrees(rho) < 10
    assert 0.7 < np.linalg.norm(f_rep) / np.linalg.norm(f_att) < 1
    assert np.linalg.norm(f_att + f_rep) / np.linalg.norm(f_att) < 0.3


def test_05_the_walk_see_saws_and_the_dip_is_a_grid_minimum():
    """'The potential falls from its start value ... and at the end see-saws between two
    values ... (the two forces printed point in opposite directions). The goal has
    potential 0'; 'the small closed contour loop up and to the right of the stop (near
    (152°, 80°)) marks a real dip of the potential'."""
    field = LM.field()
    path = descent("LOCAL_MINIMUM").path
    along = field.potential(path)
    assert along[0] > along[-1] and along[0] > along[-2]
    assert np.allclose(path[-1], path[-3]) and np.allclose(path[-2], path[-4])
    f = field.force(path[-2:])
    assert f[0] @ f[1] < 0
    assert float(field.potential(LM.goal_q())) == pytest.approx(0, abs=1e-9)
    assert (152, 80) in grid_minima_deg()


@cache
def grid_minima() -> list[tuple[int, int]]:
    u = LM.field().grid()[0]
    low = ndimage.minimum_filter(u, size=3, mode="constant", cval=np.inf)
    return [tuple(int(v) for v in c) for c in np.argwhere(np.isfinite(u) & (u <= low))]


def grid_minima_deg() -> list[tuple[int, int]]:
    cs = LM.cspace()
    return [tuple(int(round(v)) for v in deg(cs.q_of(*c))) for c in grid_minima()]


def test_05_the_notes_remedies_all_reach_in_the_course_set_up():
    """'In the course's set-up all three reach their goal'."""
    shorter = Arm(LM.arm.l1, LM.arm.l2 - 10, base=LM.arm.base)
    kept = tuple(round(float(v), 1) for v in shorter.forward(*LM.start_q())[1])
    for v in (
        LM.with_(goal_elbow="up"),
        LM.with_(start=(70, 70)),
        LM.with_(arm=shorter, start=kept),
    ):
        assert v.descend(v.cspace()).reached
    assert LM.with_(goal_elbow="up") == P2  # 'for `LOCAL_MINIMUM`, elbow up: that is `PATH_2`'


def test_05_the_basin_maps():
    """'for `LOCAL_MINIMUM`'s goal, the whole corridor where the start lies is red'; 'With
    the elbow-up goal (`PATH_2`) the same corridor turns green'; 'For `PATH_1` almost
    everything is green'; 'the table shows no collisions and no runs out of iterations';
    'Most starts succeed'; 'the fraction depends on the goal'; 'The collision and iteration
    columns are empty or nearly so (a single start in ten thousand prints as 0.0%)'."""
    shares = {}
    for which in ("LM", "LM up", "PATH_1"):
        out = basin(which)
        free = out[out != "occupied"]
        shares[which] = {o: float(np.mean(free == o)) for o in STATUSES}
        assert shares[which]["collision"] < 0.0005 and shares[which]["max_iterations"] < 0.0005
        assert shares[which]["reached"] > 0.5
    start = LM.cspace().cell_of(LM.start_q())
    assert basin("LM")[tuple(start)] == "local_minimum"
    assert basin("LM up")[tuple(start)] == "reached"
    assert shares["PATH_1"]["reached"] > 0.9
    assert len({round(v["reached"], 3) for v in shares.values()}) == 3


def test_05_the_wave_front_reaches_the_goal_of_the_trap():
    """'on this very set-up it reaches the goal'."""
    assert wave("LOCAL_MINIMUM").reached


def test_05_explorer_gains_move_the_stop_but_do_not_free_it():
    """'changing `eta`, `rho0` or the step moves the point where the descent stops but does
    not free it, and `eta = 0` (no repulsion) sends the arm straight into the obstacle.'"""
    stop = descent("LOCAL_MINIMUM").path[-1]
    for change in ({"eta": 0.02}, {"rho0": 0.25}, {"step": math.radians(0.5)}):
        r = LM.with_(**change).descend()
        assert r.status == "local_minimum", change
        assert not np.allclose(r.path[-1], stop), change
    r = LM.with_(eta=0).descend()
    assert r.status == "collision" and obstacle_cells(LM)[LM.cspace().cell_of(r.path[-1])]


def test_05_the_think_answer():
    """'the grid has seven local minima. One is the goal's own cell, (4°, 226°), with
    potential 0 ... The two near where the descent ends lie in the corridor, at about
    (152°, 80°) and (164°, 94°); the other four lie far from the path ... (three near (108°,
    324°), one at (350°, 226°) ...). ... it stops at about (141.5°, 67.6°), some 16° from the
    nearest grid minimum, whose potential (about 6.68) is lower than at the stop (about
    6.81). ... the last points alternate between (141.5°, 67.6°) and (141.6°, 68.6°)'."""
    cs, u = LM.cspace(), LM.field().grid()[0]
    minima = grid_minima_deg()
    assert len(minima) == 7
    assert tuple(int(v) for v in cs.cell_of(LM.goal_q())) in grid_minima()
    assert (4, 226) in minima and (152, 80) in minima and (164, 94) in minima
    assert (350, 226) in minima
    assert sum(abs(a - 108) <= 2 and abs(b - 324) <= 8 for a, b in minima) == 3
    path = descent("LOCAL_MINIMUM").path
    stop, before = deg(path[-1]), deg(path[-2])
    assert np.allclose(stop.round(1), (141.5, 67.6)) and np.allclose(before.round(1), (141.6, 68.6))
    nearest = min(np.hypot(*(np.array(m) - stop)) for m in minima)
    assert round(nearest) == 16
    k = min(grid_minima(), key=lambda c: np.hypot(*(deg(cs.q_of(*c)) - stop)))
    assert round(float(u[k]), 2) == 6.68
    assert round(float(LM.field().potential(path[-1])), 2) == 6.81


# ======================================================================================
# 06 · The wave-front planner
# ======================================================================================


def test_06_the_start_label_is_the_best_path_plus_2_and_rings_are_squares():
    """'The value at the start is the number of steps of the best path, plus 2'; 'the label
    is 2 plus the larger of the two index differences to the goal (the Chebyshev distance)'."""
    cs = LM.cspace()
    labels = wavefront(cs, LM.goal_q())
    assert labels[cs.cell_of(LM.start_q())] - 2 == wave("LOCAL_MINIMUM").iterations
    i, j = np.indices((7, 7))
    assert np.array_equal(
        wave_labels(np.zeros((7, 7), bool), (3, 3)), 2 + np.maximum(abs(i - 3), abs(j - 3))
    )


def test_06_descent_is_trapped_and_the_wave_reaches():
    """'Gradient descent on the same set-up ... (in the course's set-up it is trapped ...)'."""
    assert descent("LOCAL_MINIMUM").status == "local_minimum" and wave("LOCAL_MINIMUM").reached


@cache
def two_ways() -> dict[str, np.ndarray]:
    cs = LM.cspace()
    strip = np.concatenate([cs.occupied, cs.occupied], axis=1)
    (i_s, j_s), (i_g, j_g) = (
        tuple(int(c) for c in cs.cell_of(q)) for q in (LM.start_q(), LM.goal_q())
    )
    ways = {}
    for name, goal_cell in {"inside": (i_g, j_g + cs.n), "seam": (i_g, j_g)}.items():
        ways[name] = wave_path(wave_labels(strip, goal_cell), (i_s, j_s + cs.n))
    return ways


def test_06_the_two_ways_and_the_shorter_one():
    """'In the course's set-up the way across the seam is the shorter (the lengths
    printed)'; 'The planner with `wrap=True` takes a path exactly as long as the shorter
    way'; 'Wrapping can only add ways, so the wrapped path is never longer.'"""
    ways = two_ways()
    inside, seam = len(ways["inside"]) - 1, len(ways["seam"]) - 1
    assert seam < inside == wave("LOCAL_MINIMUM").iterations
    assert wave("LOCAL_MINIMUM", True).iterations == seam
    for name in (*NOTES, "LOCAL_MINIMUM"):
        assert wave(name, True).iterations <= wave(name).iterations


def test_06_the_two_ways_differ_in_how_link_2_turns_not_in_the_side_of_the_disc():
    """'in the course's set-up the tip passes left of and below the disc along both. ...
    inside the map `beta` grows through 180°, so link 2 folds back over link 1 and the tip
    passes over the base; across the seam `beta` falls through 0°, so the arm stretches out
    straight, the tip at its full reach.'"""
    cs = LM.cspace()
    sweeps = {}
    for name, cells in two_ways().items():
        beta_unrolled = np.degrees(cells[:, 1] * cs.step)  # 360-720 deg: the upper copy
        q = cs.q_of(cells[:, 0], cells[:, 1] % cs.n)
        tips = LM.arm.forward(q[:, 0], q[:, 1])[1]
        rel = tips - DISC.center
        angle = np.degrees(np.unwrap(np.arctan2(rel[:, 1], rel[:, 0])))
        sweeps[name] = angle[-1] - angle[0]  # counter-clockwise: by the left, then below
        assert angle.min() < 180 < 270 < angle.max(), name
        reach = np.linalg.norm(tips - LM.arm.base, axis=1)
        if name == "inside":
            assert beta_unrolled.min() < 540 < beta_unrolled.max()  # through 180 deg
            assert np.all(np.diff(beta_unrolled) >= 0) and reach.min() < 1
        else:
            assert beta_unrolled.min() < 360 < beta_unrolled.max()  # through 0 deg
            assert np.all(np.diff(beta_unrolled) <= 0)
            assert reach.max() > LM.arm.l1 + LM.arm.l2 - 1
    assert sweeps["inside"] == pytest.approx(sweeps["seam"]) and sweeps["seam"] > 180


def test_06_a_coarse_grid_clips_the_obstacle_between_samples():
    """'on a coarse 5° grid it catches a step of the trapped set-up's path that clips the
    obstacle between two free samples'; 'on the set-up's own grid the same check finds
    nothing (`None`)'."""
    c = LM.with_(resolution_deg=5)
    p = wavefront_path(c.cspace(), c.start_q(), c.goal_q())
    hit = first_collision(c.arm, c.workspace, p.path)
    assert hit is not None
    assert first_collision(c.arm, Workspace(bounds=c.workspace.bounds), p.path) is None
    assert first_collision(LM.arm, LM.workspace, wave("LOCAL_MINIMUM").path) is None


def test_06_think_answer_steps_and_degrees():
    """'somewhere between 2° and 2.83° per step'; '$2\\sqrt2\\,k$°, 41% longer'."""
    path = wave("LOCAL_MINIMUM").path
    per_step = np.degrees(np.hypot(*np.diff(path, axis=0).T))
    assert np.all((per_step > 2 - 1e-9) & (per_step < 2 * math.sqrt(2) + 1e-9))
    assert round(100 * (math.sqrt(2) - 1)) == 41


# ======================================================================================
# 07 · Comparing the planners
# ======================================================================================


def lengths07(name: str, planner: str) -> tuple[float, float]:
    s = scenarios.ALL[name]
    r = {"descent": descent(name), "wave": wave(name), "wrap": wave(name, True)}[planner]
    return joint_deg(r.path), tip_travel(s, r.path)


def test_07_success_and_steps():
    """'Descent reaches the goal on the three set-ups of the notes and is trapped on
    `LOCAL_MINIMUM` ... The wave-front reaches the goal on all four.'; 'The wave-front needs
    far fewer steps (44 to 46 against 110 to 125)'."""
    assert all(descent(n).reached for n in NOTES) and not descent("LOCAL_MINIMUM").reached
    assert all(wave(n).reached and wave(n, True).reached for n in (*NOTES, "LOCAL_MINIMUM"))
    waves = [wave(n).iterations for n in NOTES]
    descents = [descent(n).iterations for n in NOTES]
    assert (min(waves), max(waves)) == (44, 46) and (min(descents), max(descents)) == (110, 125)


def test_07_joint_space_and_workspace():
    """'On the notes' three set-ups the wave-front's path is a little shorter in degrees
    (by 5 to 9 %)'; 'The tip, however, travels less with the descent on `PATH_1` and
    `PATH_3` and about the same on `PATH_2`'."""
    saved = [pct_shorter(lengths07(n, "descent")[0], lengths07(n, "wave")[0]) for n in NOTES]
    assert (round(min(saved)), round(max(saved))) == (5, 9)
    tips = {n: (lengths07(n, "descent")[1], lengths07(n, "wave")[1]) for n in NOTES}
    assert tips["PATH_1"][0] < tips["PATH_1"][1] and tips["PATH_3"][0] < tips["PATH_3"][1]
    assert abs(tips["PATH_2"][0] - tips["PATH_2"][1]) < 1


def test_07_wrap_and_the_seam():
    """'Wrap-around changes nothing where the best route does not cross the seam; on
    `LOCAL_MINIMUM` it saves 4 steps and about 35° of joint motion.'; 'the two numbers
    printed differ by about 360°'."""
    for n in NOTES:
        assert np.array_equal(wave(n).path, wave(n, True).path)
    assert wave("LOCAL_MINIMUM").iterations - wave("LOCAL_MINIMUM", True).iterations == 4
    diff = lengths07("LOCAL_MINIMUM", "wave")[0] - lengths07("LOCAL_MINIMUM", "wrap")[0]
    assert round(diff / 5) * 5 == 35
    path = wave("LOCAL_MINIMUM", True).path
    naive = float(np.hypot(*np.degrees(np.diff(path, axis=0)).T).sum())
    assert abs(naive - lengths07("LOCAL_MINIMUM", "wrap")[0] - 360) < 15


def test_07_every_path_is_clear_between_samples():
    """'Every path is clear: at 2° neither planner cuts a corner of the obstacle here'."""
    for n in (*NOTES, "LOCAL_MINIMUM"):
        s = scenarios.ALL[n]
        for r in (descent(n), wave(n), wave(n, True)):
            assert first_collision(s.arm, s.workspace, r.path) is None


def test_07_the_bars():
    """'the way round the obstacle's image costs more than twice the joint motion of the
    other set-ups, and wrap-around (green) shortens it a little'; 'the wave-front's tip
    trace ... travels further' on PATH_1."""
    others = max(lengths07(n, p)[0] for n in NOTES for p in ("descent", "wave"))
    assert min(lengths07("LOCAL_MINIMUM", p)[0] for p in ("wave", "wrap")) > 2 * others
    assert lengths07("LOCAL_MINIMUM", "wrap")[0] < lengths07("LOCAL_MINIMUM", "wave")[0]
    assert lengths07("PATH_1", "wave")[1] > lengths07("PATH_1", "descent")[1]


def test_07_one_set_up_two_paths():
    """'the descent (blue) ... curves round the tip of the obstacle's image, keeping a
    distance from it where the repulsion acts. The wave-front (orange) ... climbs right along
    the occupied cells'; 'the wave-front's tip trace hugs the disc ... and travels further;
    the descent's keeps away from it.'"""
    cs = P1.cspace()
    free_distance = ndimage.distance_transform_edt(~cs.occupied)  # in cells
    gaps = {}
    for name, r in (("descent", descent("PATH_1")), ("wave", wave("PATH_1"))):
        i, j = cs.cell_of(r.path)
        tips = P1.arm.forward(r.path[:, 0], r.path[:, 1])[1]
        gaps[name] = (free_distance[i, j].min(), np.linalg.norm(tips - DISC.center, axis=1).min())
    assert gaps["wave"][0] == 1 and gaps["descent"][0] >= 3  # next to occupied cells, or not
    assert gaps["wave"][1] < gaps["descent"][1]
    assert lengths07("PATH_1", "wave")[1] > lengths07("PATH_1", "descent")[1]


def test_07_the_newcomers():
    """'the roadmap's path is sometimes longer than the waves' (`PATH_1`: 126.5° against
    111.9°) and sometimes shorter (`PATH_2` and `PATH_3`: 108.6° and 101.2°, and its tip
    travels 60 and 51 units against the waves' 73 and 64)'; 'The weighted wave is never
    longer than the plain wave in joint space: equal on the notes' set-ups, 285.3° against
    288.6° on `LOCAL_MINIMUM`'; 'on `LOCAL_MINIMUM` the wave-front's tip goes from 176 units
    to 69, the roadmap's from 144 to 66'; 'the plain wave's straight-preferring walk already
    finds a shortest grid path on the notes' set-ups'."""
    got = {}
    for n in (*NOTES, "LOCAL_MINIMUM"):
        s = scenarios.ALL[n]
        r = build_roadmap(paths.collision_test(s.arm, s.workspace), 2, samples=200, seed=0).query(
            s.start_q(), s.goal_q()
        )
        short = paths.shortcut(r.path, partial(first_collision, s.arm, s.workspace))
        got[n] = (joint_deg(r.path), tip_travel(s, r.path), tip_travel(s, short))
    rows = length_rows()
    assert (
        round(got["PATH_1"][0], 1) == 126.5
        and round(rows["PATH_1", "wave"]["joint_deg"], 1) == 111.9
    )
    assert [round(got[n][0], 1) for n in ("PATH_2", "PATH_3")] == [108.6, 101.2]
    assert [round(got[n][1]) for n in ("PATH_2", "PATH_3")] == [60, 51]
    assert [round(rows[n, "wave"]["tip"]) for n in ("PATH_2", "PATH_3")] == [73, 64]
    for n in NOTES:
        assert rows[n, "weighted wave"]["joint_deg"] == pytest.approx(
            rows[n, "wave"]["joint_deg"], abs=0.05
        )
    lm_w, lm_p = rows["LOCAL_MINIMUM", "weighted wave"], rows["LOCAL_MINIMUM", "wave"]
    assert (round(lm_w["joint_deg"], 1), round(lm_p["joint_deg"], 1)) == (285.3, 288.6)
    assert (round(lm_p["tip"]), round(lm_p["tip_short"])) == (176, 69)
    assert (round(got["LOCAL_MINIMUM"][1]), round(got["LOCAL_MINIMUM"][2])) == (144, 66)


def test_07_think_answer():
    """'On `PATH_1` the descent's tip travels about 59 units against the wave-front's 68,
    ...; in joint space the descent turns the joints about 2.13 rad ... against the
    wave-front's 1.95 rad, and per motor 1.14 and 1.62 rad against 0.84 and 1.61 rad'."""
    d, w = descent("PATH_1").path, wave("PATH_1").path
    assert (round(tip_travel(P1, d)), round(tip_travel(P1, w))) == (59, 68)
    assert (round(paths.joint_length(d), 2), round(paths.joint_length(w), 2)) == (2.13, 1.95)

    def per_motor(p):
        step = (np.diff(p, axis=0) + np.pi) % (2 * np.pi) - np.pi
        return np.abs(step).sum(axis=0).round(2).tolist()

    assert per_motor(d) == [1.14, 1.62] and per_motor(w) == [0.84, 1.61]


# ======================================================================================
# 08 · Beyond the grid
# ======================================================================================


def test_08_octagon_contours_are_within_8_3_percent_of_the_distance():
    """'the distance ... is max(a, b) + (√2 − 1) min(a, b), which is never more than 8.3 %
    longer than the straight-line distance (the most, a factor √(4 − 2√2) ≈ 1.082, where
    min(a, b) / max(a, b) = √2 − 1, at 22.5° from an axis), and exact along the axes and the
    diagonals.'; 'a cell on a diagonal 20 steps away is 20√2 ≈ 28 spacings'."""
    cost = weighted_costs(np.zeros((41, 41), bool), (20, 20))
    a, b = np.abs(np.indices((41, 41)) - 20)
    octagon = np.maximum(a, b) + (math.sqrt(2) - 1) * np.minimum(a, b)
    assert np.allclose(cost, octagon)
    t = np.linspace(0, math.pi / 4, 100_001)
    ratio = np.cos(t) + (math.sqrt(2) - 1) * np.sin(t)  # on the unit circle, a >= b
    assert ratio.max() == pytest.approx(math.sqrt(4 - 2 * math.sqrt(2)), abs=1e-9)
    assert round(100 * (ratio.max() - 1), 1) == 8.2 < 8.3
    assert math.degrees(t[ratio.argmax()]) == pytest.approx(22.5, abs=1e-3)
    assert math.tan(t[ratio.argmax()]) == pytest.approx(math.sqrt(2) - 1, abs=1e-4)
    assert ratio[0] == pytest.approx(1) and ratio[-1] == pytest.approx(1)
    assert round(20 * math.sqrt(2)) == 28


def step_runs(path: np.ndarray) -> list[tuple[tuple[int, int], int]]:
    steps = [tuple(v) for v in np.rint(np.degrees(np.diff(path, axis=0)) / 2).astype(int).tolist()]
    runs: list[list] = []
    for st in steps:
        if runs and runs[-1][0] == st:
            runs[-1][1] += 1
        else:
            runs.append([st, 1])
    return [(tuple(r[0]), r[1]) for r in runs]


@cache
def plans08() -> dict[str, np.ndarray]:
    cs = P1.cspace()
    check = partial(first_collision, P1.arm, P1.workspace)
    plans = {
        "wave": wavefront_path(cs, P1.start_q(), P1.goal_q()).path,
        "weighted": weighted_wavefront_path(cs, P1.start_q(), P1.goal_q()).path,
    }
    plans.update({f"{k}, short": paths.shortcut(p, check) for k, p in list(plans.items())})
    return plans


def test_08_the_two_waves_take_the_same_steps_in_other_orders():
    """'the two waves' paths ... are made of the same 46 steps — 12 diagonal steps that
    raise both angles, 22 steps along `beta` and 12 diagonal steps that lower `alpha` as
    `beta` rises — taken in different orders: Dijkstra's shortest path takes them as three
    straight runs in that order, while the plain wave's walk starts along `beta` and mixes
    the first diagonal steps into that run as a staircase; both end with the same run of 12
    ... So their joint lengths are equal, and even their tip travels'; 'Shortened, both
    become the same three straight segments'."""
    plans = plans08()
    up, along, down = (1, 1), (0, 1), (-1, 1)
    assert step_runs(plans["weighted"]) == [(up, 12), (along, 22), (down, 12)]
    plain = step_runs(plans["wave"])
    assert plain[0][0] == along and plain[-1] == (down, 12)
    assert {st for st, _ in plain[:-1]} == {up, along} and len(plain) > 3
    for p in (plans["wave"], plans["weighted"]):
        counts = {
            st: n
            for st, n in ((s, sum(k for t, k in step_runs(p) if t == s)) for s in (up, along, down))
        }
        assert counts == {up: 12, along: 22, down: 12}
    assert np.allclose(plans["wave"][-13:], plans["weighted"][-13:])
    assert joint_deg(plans["wave"]) == pytest.approx(joint_deg(plans["weighted"]))
    assert tip_travel(P1, plans["wave"]) == pytest.approx(tip_travel(P1, plans["weighted"]))
    assert len(plans["wave, short"]) - 1 == 3
    assert np.allclose(plans["wave, short"], plans["weighted, short"])


def test_08_the_tip_routes_differ():
    """'the plain wave's tip first moves right, towards the disc, and hugs it; the
    weighted wave's swings out to the left, away from it.'"""
    plans = plans08()
    tips = {k: P1.arm.forward(plans[k][:, 0], plans[k][:, 1])[1] for k in ("wave", "weighted")}
    assert (
        tips["wave"][1, 0] > tips["wave"][0, 0] and tips["weighted"][1, 0] < tips["weighted"][0, 0]
    )
    gap = {k: np.linalg.norm(t[:30] - DISC.center, axis=1) for k, t in tips.items()}
    assert np.all(np.diff(gap["wave"][:15]) < 0) and gap["wave"][15:].max() < 10  # hugs it
    assert np.all(np.diff(gap["weighted"][:12]) > 0)  # away from it first
    assert gap["wave"].mean() < gap["weighted"].mean()


def test_08_the_length_table():
    """'the waves are 5 to 10 % shorter than the descent ..., and the weighted wave is never
    longer than the plain one: equal on the three, a little shorter on `LOCAL_MINIMUM` (285.3°
    against 288.6°). Shortening saves only 3 to 6 % of the joint motion'; 'the waves' tips
    travel 64 to 73 units on the notes' set-ups and 48 to 57 after shortening, a fifth to a
    quarter less, and then less than the descent's on each set-up, planned (59 to 73) or
    shortened (50 to 59). On `LOCAL_MINIMUM` the plain wave's tip travels 176 units and its
    shortened path 69: ... a factor of 2.6'; 'the weighted wave's shortened path keeps a tip
    travel of 101 units against the plain wave's 69'; 'Every planned path passes the dense
    check'."""
    rows = length_rows()
    waves = ("wave", "weighted wave")
    saved = [
        pct_shorter(rows[n, "descent"]["joint_deg"], rows[n, w]["joint_deg"])
        for n in NOTES
        for w in waves
    ]
    assert 5 <= round(min(saved)) and round(max(saved)) <= 10
    for n in NOTES:
        assert rows[n, "weighted wave"]["joint_deg"] == pytest.approx(
            rows[n, "wave"]["joint_deg"], abs=0.05
        )
    lm_w, lm_p = rows["LOCAL_MINIMUM", "weighted wave"], rows["LOCAL_MINIMUM", "wave"]
    assert lm_w["joint_deg"] < lm_p["joint_deg"]
    reached = [r for r in rows.values() if r["status"] == "reached"]
    joint_saved = [pct_shorter(r["joint_deg"], r["joint_deg_short"]) for r in reached]
    assert (round(min(joint_saved)), round(max(joint_saved))) == (3, 6)
    tips = [rows[n, w]["tip"] for n in NOTES for w in waves]
    shorts = [rows[n, w]["tip_short"] for n in NOTES for w in waves]
    assert (round(min(tips)), round(max(tips))) == (64, 73)
    assert (round(min(shorts)), round(max(shorts))) == (48, 57)
    cut = [pct_shorter(rows[n, w]["tip"], rows[n, w]["tip_short"]) for n in NOTES for w in waves]
    assert 20 <= min(cut) and max(cut) <= 25.5
    d_tip = [rows[n, "descent"]["tip"] for n in NOTES]
    d_short = [rows[n, "descent"]["tip_short"] for n in NOTES]
    assert (round(min(d_tip)), round(max(d_tip))) == (59, 73)
    assert (round(min(d_short)), round(max(d_short))) == (50, 59)
    for n in NOTES:
        for w in waves:
            assert (
                rows[n, w]["tip_short"]
                < rows[n, "descent"]["tip_short"]
                <= rows[n, "descent"]["tip"]
            )
    assert (round(lm_p["tip"]), round(lm_p["tip_short"])) == (176, 69)
    assert round(lm_p["tip"] / lm_p["tip_short"], 1) == 2.6
    assert round(lm_w["tip_short"]) == 101
    assert all(r["clear"] for r in rows.values())
    assert rows["LOCAL_MINIMUM", "descent"]["status"] == "local_minimum"


def test_08_summary_shortening_on_the_waves():
    """'on the waves' paths it saves 3 to 6 % of the joint motion and a fifth to three
    fifths of the tip's travel.'"""
    rows = length_rows()
    w = [r for (n, p), r in rows.items() if p in ("wave", "weighted wave")]
    joint = [pct_shorter(r["joint_deg"], r["joint_deg_short"]) for r in w]
    tip = [pct_shorter(r["tip"], r["tip_short"]) for r in w]
    assert (round(min(joint)), round(max(joint))) == (3, 6)
    assert round(min(tip) / 20) == 1 and round(max(tip) / 20) == 3  # fifths


@cache
def three_link():
    arm = arm3.ARM3
    test3 = paths.collision_test(arm, scenarios.WORKSPACE)
    cs3 = arm3.build_cspace3(arm, scenarios.WORKSPACE, resolution_deg=5)
    cells = wave_path(wave_labels(cs3.occupied, cs3.cell_of(arm3.GOAL3)), cs3.cell_of(arm3.START3))
    path = cs3.q_of(cells)
    short = paths.shortcut(path, partial(paths.dense_first_collision, test3))
    return test3, cs3, cells, path, short


def test_08_the_three_link_task():
    """'links of 30, 25 and 20 units on the same base'; 'from the tip at (20, 70) to (60,
    40); ... the task also fixes the direction of the last link (120° at the start, −30° at
    the goal).'"""
    arm = arm3.ARM3
    assert (arm.l1, arm.l2, arm.l3, arm.base) == (30, 25, 20, scenarios.DEFAULT.arm.base)
    for q, tip, last in ((arm3.START3, (20, 70), 120), (arm3.GOAL3, (60, 40), -30)):
        assert np.allclose(arm.forward(q)[-1], tip)
        direction = math.degrees(q[0] - q[1] - q[2])  # each joint clockwise from the last
        assert round((direction - last + 180) % 360 - 180) == 0


def test_08_the_third_joint():
    """'The straight joint-space line between the two poses hits the disc.'; 'At 5°, 72³ =
    373,248 cells'; 'About two thirds of the cube is occupied'; 'shortening hardly changes
    the joint motion but cuts the tip's travel by about a third.'"""
    test3, cs3, cells, path, short = three_link()
    ends = np.stack([arm3.START3, arm3.GOAL3])
    assert paths.dense_first_collision(test3, ends) is not None
    bare = paths.collision_test(arm3.ARM3, Workspace(bounds=scenarios.WORKSPACE.bounds))
    assert paths.dense_first_collision(bare, ends) is None
    assert cs3.occupied.size == 72**3 == 373_248
    assert 0.6 < cs3.occupied.mean() < 0.7
    assert pct_shorter(joint_deg(path), joint_deg(short)) < 5
    assert (
        28 < pct_shorter(paths.tip_travel(arm3.ARM3, path), paths.tip_travel(arm3.ARM3, short)) < 38
    )
    assert paths.dense_first_collision(test3, path) is None


def test_08_the_slices():
    """'The path turns link 1 by only 5° (from the 145° plane to the 140° plane, one grid
    step) and does its work with joints 2 and 3: almost all of it lies in the first slice, a
    long run in q3 and a short diagonal'; 'at 200° link 1 itself points through the floor,
    so the whole plane is occupied.'"""
    _, cs3, cells, _, _ = three_link()
    planes = [round(float(np.degrees(cs3.angles[i]))) for i in cells[:, 0]]
    assert planes[0] == 145 and set(planes) == {145, 140}
    assert planes.count(145) > 0.8 * len(planes)
    in_first = cells[np.array(planes) == 145]
    steps = np.diff(in_first, axis=0)
    q3_only = np.sum((steps[:, 0] == 0) & (steps[:, 1] == 0) & (steps[:, 2] != 0))
    diagonal = np.sum((steps[:, 1] != 0) & (steps[:, 2] != 0))
    assert q3_only > len(steps) / 2 and 0 < diagonal < q3_only
    i200 = cs3.cell_of(np.radians([200, 0, 0]))[0]
    assert cs3.occupied[i200].all()


def test_08_the_growth_of_the_cells():
    """'At 10° the three-link grid already has 36 times the cells of the two-link grid
    (46,656 against 1,296), and at 4° 90 times (729,000 against 8,100)'; 'A six-joint arm
    at 5° would need 72⁶ ≈ 1.4 × 10¹¹ cells — 130 GiB of occupancy alone.'"""
    rows = beyond.growth_table((10, 4), (10, 4), repeat=1)
    cells = {(r["joints"], r["resolution_deg"]): r["cells"] for r in rows}
    assert cells[2, 10] == 1296 and cells[3, 10] == 46_656 and cells[3, 10] // cells[2, 10] == 36
    assert cells[2, 4] == 8100 and cells[3, 4] == 729_000 and cells[3, 4] // cells[2, 4] == 90
    assert round(72**6 / 1e11, 1) == 1.4 and round(72**6 / 2**30, -1) == 130


def test_08_the_roadmap_of_the_set_up():
    """'Edges also cross the 0°/360° borders'; 'no edge crosses the occupied part';
    'shortening it (orange) leaves a few straight segments (... two in the course's
    set-up)'."""
    rm = build_roadmap(paths.collision_test(P1.arm, P1.workspace), 2, samples=200, k=10, seed=0)
    found = rm.query(P1.start_q(), P1.goal_q())
    shorter = paths.shortcut(found.path, partial(first_collision, P1.arm, P1.workspace))
    assert found.reached and len(shorter) - 1 == 2
    i, j = np.asarray(rm.edges).T
    jumps = np.abs(rm.nodes[i] - rm.nodes[j])
    assert np.any(jumps > np.pi)  # an edge taken across the seam, the short way


def test_08_the_roadmap_table():
    """'The roadmap reaches the goal in 19 or 20 of 20 seeds on every set-up, for two joints
    and for three, and every reported path passes the dense check. Its paths are longer than
    the waves' before shortening (on `PATH_1` about 122° against 112°) and still somewhat
    longer after it; on `LOCAL_MINIMUM` it is shorter than the waves (about 267° against
    289°)'; 'its raw paths are longer on the notes' set-ups'; 'Gradient descent ... its paths
    were longer in joint space than the waves' on the notes' set-ups' (07: 'the roadmap
    reached the goal in 19 or 20 of 20 on each set-up, and every path it reported passed the
    dense check')."""
    prm, rows = roadmap_rows(), length_rows()
    assert all(
        r["reached"] in (19, 20) and r["seeds"] == 20 and r["all_clear"] for r in prm.values()
    )
    assert (round(prm["PATH_1"]["joint_deg"]), round(rows["PATH_1", "wave"]["joint_deg"])) == (
        122,
        112,
    )
    for n in NOTES:
        waves = [rows[n, w] for w in ("wave", "weighted wave")]
        assert prm[n]["joint_deg"] > max(w["joint_deg"] for w in waves)
        assert prm[n]["joint_deg_short"] > max(w["joint_deg_short"] for w in waves)
        assert rows[n, "descent"]["joint_deg"] > max(w["joint_deg"] for w in waves)
    lm = prm["LOCAL_MINIMUM"]["joint_deg"]
    assert (round(lm), round(rows["LOCAL_MINIMUM", "wave"]["joint_deg"])) == (267, 289)
    assert lm < min(rows["LOCAL_MINIMUM", w]["joint_deg"] for w in ("wave", "weighted wave"))
