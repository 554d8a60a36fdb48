"""The C-space against a slow, obviously correct loop; hand-made cases; symmetry; limits."""

import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from course_lib import Arm, Circle, CSpace, Rectangle, Workspace, build_cspace
from course_lib._constants import CONTACT_RTOL
from course_lib.cspace import MAX_CELLS, collides

# ---- an independent, scalar implementation of the collision test -------------------------


def _orient(a, b, c):
    return (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])


def _on_segment(a, b, c):
    return min(a[0], b[0]) <= c[0] <= max(a[0], b[0]) and min(a[1], b[1]) <= c[1] <= max(a[1], b[1])


def _segments_cross(p1, p2, p3, p4):
    d1, d2 = _orient(p3, p4, p1), _orient(p3, p4, p2)
    d3, d4 = _orient(p1, p2, p3), _orient(p1, p2, p4)
    if ((d1 > 0 and d2 < 0) or (d1 < 0 and d2 > 0)) and (
        (d3 > 0 and d4 < 0) or (d3 < 0 and d4 > 0)
    ):
        return True
    return (
        (d1 == 0 and _on_segment(p3, p4, p1))
        or (d2 == 0 and _on_segment(p3, p4, p2))
        or (d3 == 0 and _on_segment(p1, p2, p3))
        or (d4 == 0 and _on_segment(p1, p2, p4))
    )


def slow_hits_rect(p, q, r):
    inside = lambda z: r.xmin <= z[0] <= r.xmax and r.ymin <= z[1] <= r.ymax  # noqa: E731
    if inside(p) or inside(q):
        return True
    corners = [(r.xmin, r.ymin), (r.xmax, r.ymin), (r.xmax, r.ymax), (r.xmin, r.ymax)]
    return any(_segments_cross(p, q, corners[k], corners[(k + 1) % 4]) for k in range(4))


def slow_hits_circle(p, q, c):
    dx, dy = q[0] - p[0], q[1] - p[1]
    L2 = dx * dx + dy * dy
    t = (
        0.0
        if L2 == 0
        else max(0.0, min(1.0, ((c.center[0] - p[0]) * dx + (c.center[1] - p[1]) * dy) / L2))
    )
    x, y = p[0] + t * dx, p[1] + t * dy
    return math.hypot(x - c.center[0], y - c.center[1]) <= c.radius


def _widened(*coordinates):
    """The documented contact rule (course_lib.geometry): a shape, and the box, widened by
    CONTACT_RTOL times its scale, so that an exact contact is not decided by round-off."""
    return CONTACT_RTOL * max([1.0] + [abs(c) for c in coordinates])


def slow_collides(arm, ws, a, b):
    base = arm.base
    elbow = (base[0] + arm.l1 * math.cos(a), base[1] + arm.l1 * math.sin(a))
    tip = (elbow[0] + arm.l2 * math.cos(a - b), elbow[1] + arm.l2 * math.sin(a - b))
    xmin, xmax, ymin, ymax = ws.bounds
    t = _widened(*ws.bounds)
    for z in (base, elbow, tip):
        if not (xmin - t <= z[0] <= xmax + t and ymin - t <= z[1] <= ymax + t):
            return True
    for ob in ws.obstacles:
        if isinstance(ob, Circle):
            ob = Circle(ob.center, ob.radius + _widened(*ob.center, ob.radius))
        else:
            t = _widened(ob.xmin, ob.xmax, ob.ymin, ob.ymax)
            ob = Rectangle(ob.xmin - t, ob.xmax + t, ob.ymin - t, ob.ymax + t)
        for p, q in ((base, elbow), (elbow, tip)):
            hit = slow_hits_circle(p, q, ob) if isinstance(ob, Circle) else slow_hits_rect(p, q, ob)
            if hit:
                return True
    return False


def slow_cspace(arm, ws, n):
    occ = np.zeros((n, n), dtype=bool)
    for i in range(n):
        for j in range(n):
            occ[i, j] = slow_collides(arm, ws, 2 * math.pi * i / n, 2 * math.pi * j / n)
    return occ


def assert_same_up_to_rounding(occ, expected, arm, ws, n):
    """Equal cell for cell, except where the configuration sits on a collision boundary
    (a tiny perturbation of the angles flips the slow test), as when a folded arm returns
    exactly onto a base that stands on a wall."""
    for i, j in zip(*np.nonzero(occ != expected)):
        a, b = 2 * math.pi * i / n, 2 * math.pi * j / n
        eps = 1e-9
        near = {slow_collides(arm, ws, a + da, b + db) for da in (-eps, eps) for db in (-eps, eps)}
        assert len(near) == 2, f"cell {(i, j)} disagrees away from a collision boundary"


# ---- strategies ---------------------------------------------------------------------------

circles = st.builds(Circle, st.tuples(st.floats(5, 95), st.floats(5, 95)), st.floats(1, 20))


@st.composite
def rectangles(draw):
    x0, y0 = draw(st.floats(0, 90)), draw(st.floats(0, 90))
    return Rectangle(x0, x0 + draw(st.floats(0.5, 25)), y0, y0 + draw(st.floats(0.5, 25)))


arms = st.builds(
    Arm,
    st.floats(5, 60),
    st.floats(5, 60),
    base=st.tuples(st.floats(10, 90), st.floats(0, 90)),
)


@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(arms, st.lists(st.one_of(circles, rectangles()), max_size=3))
def test_cspace_agrees_with_a_slow_loop(arm, obstacles):
    ws = Workspace(obstacles=obstacles)
    cs = build_cspace(arm, ws, resolution_deg=12)  # 30 x 30
    assert cs.occupied.shape == (30, 30)
    assert_same_up_to_rounding(cs.occupied, slow_cspace(arm, ws, 30), arm, ws, 30)


def test_cspace_agrees_with_a_slow_loop_on_the_course_set_up():
    arm, ws = Arm(35, 35, base=(50, 10)), Workspace(obstacles=[Circle((40, 55), 8)])
    cs = build_cspace(arm, ws, resolution_deg=5)
    np.testing.assert_array_equal(cs.occupied, slow_cspace(arm, ws, 72))
    assert cs.occupied.any() and not cs.occupied.all()


def test_samples_and_attributes():
    cs = build_cspace(Arm(35, 35, base=(50, 10)), Workspace(), resolution_deg=4)
    assert cs.alphas == pytest.approx(np.arange(90) * np.radians(4))
    assert cs.betas == pytest.approx(cs.alphas)
    assert cs.resolution_deg == 4 and cs.n == 90
    with pytest.raises(ValueError):
        cs.occupied[0, 0] = True  # read-only: planners cannot write into it


def test_non_dividing_resolution_uses_a_closed_grid():
    cs = build_cspace(Arm(35, 35, base=(50, 10)), Workspace(), resolution_deg=7)
    n = round(360 / 7)
    assert cs.n == n and cs.resolution_deg == pytest.approx(360 / n)
    assert cs.alphas[-1] + np.radians(cs.resolution_deg) == pytest.approx(2 * np.pi)


def test_link_through_a_wall_is_occupied():
    arm = Arm(35, 60, base=(50, 10))
    ws = Workspace()
    # link 1 straight down through the floor
    assert collides(arm, ws, -np.pi / 2, 0.0)
    # link 1 up to (50, 45), link 2 to the right reaches x = 110 > 100
    assert collides(arm, ws, np.pi / 2, np.pi / 2)
    # link 2 to the left reaches x = -10 < 0; turned up-left (120 deg) it ends at (20, 97), free
    assert collides(arm, ws, np.pi / 2, -np.pi / 2)
    assert not collides(arm, ws, np.pi / 2, np.radians(-30))
    cs = build_cspace(arm, ws, resolution_deg=1)
    assert not cs.is_free([-np.pi / 2, 0.0]) and not cs.is_free([np.pi / 2, np.pi / 2])
    assert cs.is_free([np.pi / 2, np.radians(-30)])


def test_touching_the_obstacle_is_occupied():
    arm = Arm(35, 35, base=(50, 10))
    # link 2 lies on y = 45 from x = 50 to 85; the circle touches it at (70, 45)
    touching = Workspace(obstacles=[Circle((70, 50), 5)])
    clear = Workspace(obstacles=[Circle((70, 50.01), 5)])
    assert collides(arm, touching, np.pi / 2, np.pi / 2)
    assert not collides(arm, clear, np.pi / 2, np.pi / 2)
    # a rectangle whose corner is exactly the tip
    corner = Workspace(obstacles=[Rectangle(85, 95, 45, 60)])
    assert collides(arm, corner, np.pi / 2, np.pi / 2)


def test_walls_make_the_outer_occupied_region():
    # the course's figure: with the base near the floor, every alpha pointing down collides
    cs = build_cspace(Arm(35, 35, base=(50, 10)), Workspace(), resolution_deg=2)
    down = (cs.alphas > np.pi + 0.3) & (cs.alphas < 2 * np.pi - 0.3)
    assert cs.occupied[down].all()
    assert not cs.occupied[~down].all()


@settings(max_examples=15, deadline=None)
@given(
    st.floats(10, 45),
    st.floats(10, 45),
    st.floats(0, 40),
    st.lists(st.tuples(st.floats(-40, 40), st.floats(20, 90), st.floats(2, 12)), max_size=2),
)
def test_mirroring_the_set_up_mirrors_the_cspace(l1, l2, yb, circles_rel):
    """Mirror about the base's vertical line x = 50: alpha -> pi - alpha, beta -> -beta."""
    arm = Arm(l1, l2, base=(50, yb))
    ws = Workspace(obstacles=[Circle((50 + dx, y), r) for dx, y, r in circles_rel])
    wm = Workspace(obstacles=[Circle((50 - dx, y), r) for dx, y, r in circles_rel])
    n = 60
    occ = build_cspace(arm, ws, resolution_deg=360 / n).occupied
    occ_m = build_cspace(arm, wm, resolution_deg=360 / n).occupied
    i = (n // 2 - np.arange(n)) % n
    j = (-np.arange(n)) % n
    mirrored = occ[np.ix_(i, j)]
    disagree = mirrored != occ_m
    # only cells within rounding of a boundary may disagree
    if disagree.any():
        a, b = np.nonzero(disagree)
        for ii, jj in zip(a, b):
            q = np.array([ii, jj]) * 2 * np.pi / n
            eps = 1e-9
            near = {
                bool(collides(arm, wm, q[0] + da, q[1] + db))
                for da in (-eps, eps)
                for db in (-eps, eps)
            }
            assert len(near) == 2, f"cell {(ii, jj)} disagrees away from a boundary"


def test_cell_of_wraps_and_rounds():
    cs = CSpace.from_occupancy(np.zeros((36, 36), dtype=bool))
    i, j = cs.cell_of(np.radians([[359.0, 4.9], [-10.0, 734.0], [5.01, 15.1]]))
    assert i.tolist() == [0, 35, 1]
    assert j.tolist() == [0, 1, 2]
    assert cs.q_of(3, 35) == pytest.approx(np.radians([30, 350]))


def test_a_grid_too_fine_is_refused_before_allocating():
    with pytest.raises(ValueError) as info:
        build_cspace(Arm(35, 35, base=(50, 10)), Workspace(), resolution_deg=0.001)
    msg = str(info.value)
    assert "360000 x 360000" in msg and "cells" in msg and "MiB" in msg
    n = int(math.isqrt(MAX_CELLS))
    assert build_cspace is not None and n == 8192


@pytest.mark.parametrize("bad", [0, -1, float("nan"), float("inf"), 200, 1e-300, 5e-324])
def test_bad_resolutions_are_refused(bad):
    # 1e-300 overflowed the guard's own message (OverflowError), 5e-324 its int(round(inf))
    with pytest.raises(ValueError, match="resolution_deg"):
        build_cspace(Arm(35, 35), Workspace(), resolution_deg=bad)


@pytest.mark.parametrize("bad", ["fine", None, True])
def test_resolutions_of_the_wrong_type_are_a_type_error(bad):
    with pytest.raises(TypeError, match="resolution_deg"):
        build_cspace(Arm(35, 35), Workspace(), resolution_deg=bad)


def test_bad_arguments_are_refused():
    with pytest.raises(TypeError, match="arm must be an Arm"):
        build_cspace("arm", Workspace())
    with pytest.raises(TypeError, match="workspace must be a Workspace"):
        build_cspace(Arm(1, 1), None)
    with pytest.raises(ValueError, match="square"):
        CSpace.from_occupancy(np.zeros((3, 4), dtype=bool))


@pytest.mark.parametrize("grid", [np.full((4, 4), 2), np.array([[0, 1], [-1, 0]]), np.eye(3) * 7])
def test_from_occupancy_takes_only_bools_or_zeros_and_ones(grid):
    # np.full((4, 4), 2) was taken as "all occupied"
    if grid.dtype.kind == "f":
        with pytest.raises(TypeError, match="occupied must be a grid of bools"):
            CSpace.from_occupancy(grid)
        return
    with pytest.raises(ValueError, match=r"occupied must be a grid of bools \(or 0/1\), it holds"):
        CSpace.from_occupancy(grid)
    assert (
        CSpace.from_occupancy(np.eye(4, dtype=int)).occupied.tolist()
        == np.eye(4, dtype=bool).tolist()
    )


@pytest.mark.parametrize("resolution", [1.0, 45.0, 90.0 * (1 + 1e-6)])
def test_a_cspace_refuses_a_resolution_that_is_not_its_grids(resolution):
    # CSpace(occupied 4 x 4, resolution_deg=1.0) was accepted: a 90-degree grid said 1 degree
    cs = CSpace.from_occupancy(np.eye(4, dtype=bool))
    with pytest.raises(ValueError, match=r"resolution_deg must be the spacing of the 4 x 4 grid"):
        CSpace(cs.occupied, cs.alphas, cs.betas, resolution, cs.arm, cs.workspace)
    same = CSpace(cs.occupied, cs.alphas, cs.betas, 90.0 * (1 + 1e-12), cs.arm, cs.workspace)
    assert same.n == 4


# ---- one rule for exact contact (issue 10) --------------------------------------------------


def _integer_set_ups(seed, count):
    """Random set-ups with integer lengths, base, circles and rectangles: exact contacts
    (a link tangent to a disc, a tip on a corner or a wall) are common in such data."""
    rng = np.random.default_rng(seed)
    for _ in range(count):
        l1, l2 = (int(v) for v in rng.integers(5, 40, 2))
        base = tuple(int(v) for v in rng.integers(20, 80, 2))
        obstacles = []
        for _ in range(int(rng.integers(1, 3))):
            if rng.random() < 0.5:
                c = tuple(int(v) for v in rng.integers(0, 100, 2))
                obstacles.append(Circle(c, int(rng.integers(1, 15))))
            else:
                x0, y0 = (int(v) for v in rng.integers(0, 90, 2))
                w, h = (int(v) for v in rng.integers(1, 20, 2))
                obstacles.append(Rectangle(x0, x0 + w, y0, y0 + h))
        yield Arm(l1, l2, base=base), Workspace(obstacles=obstacles)


def test_build_cspace_and_collides_agree_exactly_on_integer_set_ups():
    # Before one contact rule, 18 of these 400 set-ups differed in one or two cells.
    resolutions = [90, 45, 30, 15, 10]
    differing = []
    for k, (arm, ws) in enumerate(_integer_set_ups(0, 400)):
        cs = build_cspace(arm, ws, resolution_deg=resolutions[k % 5])
        a, b = np.meshgrid(cs.alphas, cs.betas, indexing="ij")
        if np.any(collides(arm, ws, a, b) != cs.occupied):
            differing.append(k)
    assert differing == []


# An exact reference: on the 90 deg grid every link is axis-parallel and, with integer data,
# every coordinate is an integer, so the contact question is answered in exact arithmetic.
_UNIT = {0: (1, 0), 1: (0, 1), 2: (-1, 0), 3: (0, -1)}


def _exact_hits_circle(p, q, c, strict):
    from fractions import Fraction

    (px, py), (qx, qy) = p, q
    cx, cy, r = int(c.center[0]), int(c.center[1]), int(c.radius)
    dx, dy = qx - px, qy - py
    dd = dx * dx + dy * dy
    t = Fraction(0) if dd == 0 else Fraction((cx - px) * dx + (cy - py) * dy, dd)
    t = min(Fraction(1), max(Fraction(0), t))
    ex, ey = px + t * dx - cx, py + t * dy - cy
    return ex * ex + ey * ey < r * r if strict else ex * ex + ey * ey <= r * r


def _exact_hits_rect(p, q, r, strict):
    # an axis-parallel segment meets the rectangle when their x and y ranges overlap
    le = (lambda u, v: u < v) if strict else (lambda u, v: u <= v)  # noqa: E731
    return (
        le(min(p[0], q[0]), r.xmax)
        and le(r.xmin, max(p[0], q[0]))
        and le(min(p[1], q[1]), r.ymax)
        and le(r.ymin, max(p[1], q[1]))
    )


def _exact_collides(arm, ws, i, j, strict=False):
    """Exact test at (i, j) on the 90 deg grid; ``strict`` counts touching as free (and a
    link on a wall as outside), so the two differ exactly at contacts."""
    bx, by = (int(v) for v in arm.base)
    ux, uy = _UNIT[i % 4]
    vx, vy = _UNIT[(i - j) % 4]
    elbow = (bx + int(arm.l1) * ux, by + int(arm.l1) * uy)
    tip = (elbow[0] + int(arm.l2) * vx, elbow[1] + int(arm.l2) * vy)
    xmin, xmax, ymin, ymax = ws.bounds
    if strict:
        inside = all(xmin < z[0] < xmax and ymin < z[1] < ymax for z in (elbow, tip))
    else:
        inside = all(xmin <= z[0] <= xmax and ymin <= z[1] <= ymax for z in (elbow, tip))
    if not inside:
        return True
    for ob in ws.obstacles:
        hits = _exact_hits_circle if isinstance(ob, Circle) else _exact_hits_rect
        if hits((bx, by), elbow, ob, strict) or hits(elbow, tip, ob, strict):
            return True
    return False


def test_touching_collides_on_the_exact_integer_reference():
    occupied_mismatch, contacts = [], 0
    for k, (arm, ws) in enumerate(_integer_set_ups(1, 400)):
        cs = build_cspace(arm, ws, resolution_deg=90)
        a, b = np.meshgrid(cs.alphas, cs.betas, indexing="ij")
        pointwise = collides(arm, ws, a, b)
        for i in range(4):
            for j in range(4):
                expected = _exact_collides(arm, ws, i, j)
                contacts += expected != _exact_collides(arm, ws, i, j, strict=True)
                if cs.occupied[i, j] != expected or pointwise[i, j] != expected:
                    occupied_mismatch.append((k, i, j))
    assert occupied_mismatch == []
    assert contacts > 50  # the data really exercise exact contact


# ---- shared, read-only for good; finite input ------------------------------------------------


@pytest.mark.parametrize("name", ["alphas", "betas", "occupied"])
def test_cspace_arrays_cannot_be_written_or_unlocked(name):
    cs = build_cspace(Arm(35, 35, base=(50, 10)), Workspace(), resolution_deg=10)
    before = getattr(cs, name).copy()
    arr = getattr(cs, name)
    with pytest.raises(ValueError, match="read-only"):
        if name == "occupied":
            arr |= True
        else:
            arr *= 180 / np.pi  # a student converting to degrees for a plot
    with pytest.raises(ValueError, match="WRITEABLE"):
        arr.flags.writeable = True
    with pytest.raises(ValueError):
        arr.base.flags.writeable = True if isinstance(arr.base, np.ndarray) else False
        np.asarray(arr.base)[...] = 0  # nor through the memory behind it
    np.testing.assert_array_equal(getattr(cs, name), before)


def test_the_caller_keeps_its_own_arrays():
    occ = np.zeros((6, 6), dtype=bool)
    cs = CSpace.from_occupancy(occ)
    occ[0, 0] = True  # the caller's array is still writeable, and the C-space a copy
    assert not cs.occupied[0, 0]


def test_is_free_always_returns_a_bool_ndarray():
    cs = CSpace.from_occupancy(np.eye(4, dtype=bool))
    one = cs.is_free([0.0, 0.0])
    assert isinstance(one, np.ndarray) and one.shape == () and one.dtype == bool
    assert not one
    many = cs.is_free(np.zeros((2, 3, 2)))
    assert isinstance(many, np.ndarray) and many.shape == (2, 3) and many.dtype == bool


@pytest.mark.parametrize("bad", [[np.nan, 0.0], [0.0, np.inf], [[0.0, 0.0], [-np.inf, 1.0]]])
def test_cell_of_and_is_free_refuse_nan_and_inf(bad):
    # before: an arbitrary cell (NaN cast to an integer index)
    cs = CSpace.from_occupancy(np.zeros((8, 8), dtype=bool))
    with pytest.raises(ValueError, match="q must be"):
        cs.cell_of(bad)
    with pytest.raises(ValueError, match="q must be"):
        cs.is_free(bad)


@pytest.mark.parametrize("bad", [None, "ab", [0.0, None]])
def test_cell_of_refuses_what_is_not_numbers(bad):
    cs = CSpace.from_occupancy(np.zeros((8, 8), dtype=bool))
    with pytest.raises(TypeError, match="q must be"):
        cs.cell_of(bad)


def test_q_of_wants_integer_cells():
    cs = CSpace.from_occupancy(np.zeros((8, 8), dtype=bool))
    with pytest.raises(TypeError, match="i must be an integer"):
        cs.q_of(1.5, 2)


def test_collides_names_a_wrong_arm_or_workspace():
    ws = Workspace(obstacles=[Circle((40, 60), 8)])
    arm = Arm(35, 35, base=(50, 10))
    with pytest.raises(TypeError, match="^arm must be an Arm, got NoneType None"):
        collides(None, ws, 0.5, 0.5)  # was an AttributeError from arm.forward
    with pytest.raises(TypeError, match="^workspace must be a Workspace, got str"):
        collides(arm, "ws", 0.5, 0.5)


def test_q_of_names_i_and_j_when_they_do_not_broadcast():
    cs = CSpace.from_occupancy(np.zeros((4, 4), dtype=bool))
    with pytest.raises(ValueError, match=r"^i and j must broadcast together, got shapes \(2,\)"):
        cs.q_of(np.array([1, 2]), np.zeros(0, dtype=int))  # was numpy's shape mismatch
