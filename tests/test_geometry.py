"""Segment tests against obstacles and walls, checked by dense sampling along each segment."""

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from course_lib import Circle, Rectangle, Workspace
from course_lib.geometry import contact_tolerance, segment_in_box, segment_point_distance

pt = st.tuples(st.floats(-20, 120), st.floats(-20, 120))


def sampled_distance(p, q, c, n=20001):
    t = np.linspace(0, 1, n)[:, None]
    pts = np.asarray(p) + t * (np.asarray(q) - np.asarray(p))
    return np.min(np.hypot(pts[:, 0] - c[0], pts[:, 1] - c[1]))


@given(pt, pt, pt)
def test_point_distance_matches_dense_sampling(p, q, c):
    exact = float(segment_point_distance(p, q, c))
    sampled = sampled_distance(p, q, c)
    seg_len = np.hypot(q[0] - p[0], q[1] - p[1])
    assert exact <= sampled + 1e-9
    assert sampled - exact <= seg_len / 20000 + 1e-9


@given(pt, pt, pt, st.floats(0.5, 30))
def test_circle_hit_agrees_with_sampling_away_from_tangency(p, q, c, r):
    d = sampled_distance(p, q, c)
    seg_len = np.hypot(q[0] - p[0], q[1] - p[1])
    if abs(d - r) > seg_len / 10000 + 1e-6:  # not within sampling error of tangent
        assert bool(Circle(c, r).segment_hits(p, q)) == (d <= r)


@given(pt, pt, st.floats(0, 100), st.floats(0, 40), st.floats(0, 100), st.floats(0, 40))
def test_rectangle_hit_agrees_with_sampling(p, q, x0, w, y0, h):
    rect = Rectangle(x0, x0 + w, y0, y0 + h)
    t = np.linspace(0, 1, 20001)[:, None]
    pts = np.asarray(p) + t * (np.asarray(q) - np.asarray(p))
    sampled = bool(np.any(rect.contains(pts)))
    exact = bool(rect.segment_hits(p, q))
    if sampled:
        assert exact  # sampling can only miss a hit, never invent one
    elif exact:
        # a hit sampling missed must be a graze: the segment passes within one sample step
        step = np.hypot(q[0] - p[0], q[1] - p[1]) / 20000
        gx = np.maximum(np.maximum(rect.xmin - pts[:, 0], pts[:, 0] - rect.xmax), 0)
        gy = np.maximum(np.maximum(rect.ymin - pts[:, 1], pts[:, 1] - rect.ymax), 0)
        assert np.min(np.hypot(gx, gy)) <= step + 1e-9


def test_touching_is_a_collision():
    assert Circle((50, 50), 10).segment_hits([0, 60], [100, 60])  # tangent
    assert Rectangle(10, 20, 10, 20).segment_hits([20, 0], [20, 5]) == np.False_
    assert Rectangle(10, 20, 10, 20).segment_hits([20, 0], [20, 10])  # ends on a corner
    assert Rectangle(10, 20, 10, 20).segment_hits([0, 20], [30, 20])  # runs along an edge
    assert not Circle((50, 50), 10).segment_hits([0, 60.001], [100, 60.001])


def test_degenerate_segments_and_shapes():
    assert Circle((0, 0), 0).segment_hits([-1, 0], [1, 0])  # a point obstacle on the segment
    assert Rectangle(1, 1, 1, 1).segment_hits([0, 0], [2, 2])  # a point rectangle on it
    assert Circle((5, 5), 1).segment_hits([5, 5], [5, 5])  # a point segment inside
    assert not Rectangle(1, 2, 1, 2).segment_hits([3, 3], [3, 3])


def test_box_is_closed():
    box = (0, 100, 0, 100)
    assert segment_in_box([0, 0], [100, 100], box)
    assert segment_in_box([0, 0], [0, 100], box)  # along a wall
    assert not segment_in_box([50, 50], [100.0001, 50], box)
    assert not segment_in_box([-1e-9, 50], [50, 50], box)


def test_broadcasting_shapes():
    ws = Workspace(obstacles=[Circle((40, 55), 8), Rectangle(70, 80, 70, 80)])
    p = np.zeros((4, 1, 2)) + 50
    q = np.random.default_rng(0).uniform(0, 100, (4, 5, 2))
    assert ws.segment_collides(p, q).shape == (4, 5)


@pytest.mark.parametrize(
    "make, match",
    [
        (lambda: Circle((0, 0), -1), "radius"),
        (lambda: Circle((0, float("nan")), 1), "center"),
        (lambda: Circle((0, 0, 0), 1), "center"),
        (lambda: Rectangle(5, 4, 0, 1), "xmin"),
        (lambda: Rectangle(0, 1, 5, 4), "ymin"),
        (lambda: Rectangle(0, float("inf"), 0, 1), "xmax"),
        (lambda: Workspace(bounds=(0, 0, 0, 1)), "bounds"),
        (lambda: Workspace(bounds=(0, 1, 0)), "bounds"),
        (lambda: Circle((0, 0), 1e154), "radius"),
        (lambda: Circle((1e10, 0), 1), "center x"),
        (lambda: Rectangle(0, 1e300, 0, 1), "xmax"),
        (lambda: Workspace(bounds=(0, 1e12, 0, 1)), "bounds"),
    ],
)
def test_invalid_shapes_name_the_value(make, match):
    with pytest.raises(ValueError, match=match):
        make()


@pytest.mark.parametrize(
    "make, match",
    [
        (lambda: Workspace(obstacles=["rock"]), r"obstacles\[0\] must be a Circle or a Rectangle"),
        # one obstacle, not a list of them: said so, not a deep "not iterable"
        (lambda: Workspace(obstacles=Circle((40, 55), 8)), r"obstacles=\[Circle"),
        (lambda: Workspace(obstacles=None), "obstacles must be a sequence"),
        (lambda: Workspace(bounds=None), "bounds"),
        (lambda: Workspace(bounds=(0, "100", 0, 100)), "bounds xmax"),
        (lambda: Circle(None, 1), "center"),
        (lambda: Circle((0, 0), "8"), "radius"),
        (lambda: Circle((0, 0), True), "radius"),
        (lambda: Rectangle(0, 1, None, 1), "ymin"),
    ],
)
def test_shapes_of_the_wrong_type_are_a_type_error(make, match):
    with pytest.raises(TypeError, match=match):
        make()


def test_nearly_parallel_segments_give_no_warning():
    import warnings

    rect = Rectangle(10, 20, 10, 20)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        # dy = 1e-310 is not zero, and (ymin - 0) / dy overflows to inf
        assert not rect.segment_hits([0, 0], [30, 1e-310])
        assert Rectangle(10, 20, -5, 5).segment_hits([0, 0], [30, 1e-310])


# Issue 24: a NaN end and a wrong shape were answered (False, True) instead of refused.

SHAPES = [Circle((50, 50), 5), Rectangle(40, 60, 40, 60)]


@pytest.mark.parametrize("shape", SHAPES, ids=["circle", "rectangle"])
@pytest.mark.parametrize("bad", [[np.nan, 0.0], [np.inf, 0.0], [0.0, -np.inf]])
def test_a_non_finite_segment_end_is_refused(shape, bad):
    with pytest.raises(ValueError, match="p must"):  # Circle said False: "no contact"
        shape.segment_hits(bad, [1, 1])
    with pytest.raises(ValueError, match="q must"):
        shape.segment_hits([1, 1], bad)
    with pytest.raises(ValueError, match="p must"):
        Workspace(obstacles=[shape]).segment_collides(bad, [1, 1])


@pytest.mark.parametrize("owner", [*SHAPES, Workspace()], ids=["circle", "rectangle", "box"])
def test_contains_refuses_a_wrong_shape_a_nan_and_a_non_number(owner):
    with pytest.raises(ValueError, match="points must"):  # [0, 0, 0] was read as (0, 0)
        owner.contains([0, 0, 0])
    with pytest.raises(ValueError, match="points must"):
        owner.contains([np.nan, 50])
    with pytest.raises(TypeError, match="points must"):
        owner.contains(None)
    with pytest.raises(TypeError, match="points must"):
        owner.contains("50, 50")


def test_segment_ends_must_broadcast_and_be_points():
    c = Circle((50, 50), 5)
    with pytest.raises(ValueError, match="p and q"):
        c.segment_hits(np.zeros((3, 2)), np.zeros((4, 2)))
    with pytest.raises(ValueError, match="q must"):
        c.segment_hits([0, 0], [1, 1, 1])
    with pytest.raises(TypeError, match="p must"):
        c.segment_hits(None, [1, 1])
    with pytest.raises(TypeError, match="c must"):
        segment_point_distance([0, 0], [1, 1], None)


def test_valid_points_keep_their_answers():
    c = Circle((0, 0), 1)
    assert c.contains([[0, 1], [1, 1], [0.6, 0.8]]).tolist() == [True, False, True]
    assert c.segment_hits([[-2, 0], [-2, 2]], [[2, 0], [2, 2]]).tolist() == [True, False]
    assert Workspace().contains(np.array([[0, 100], [100.5, 0]])).tolist() == [True, False]


@pytest.mark.parametrize(
    ("bad", "error"),
    [
        (np.nan, ValueError),
        (np.inf, ValueError),
        (None, TypeError),
        ("1", TypeError),
        (True, TypeError),
    ],
)
def test_contact_tolerance_takes_finite_numbers(bad, error):
    with pytest.raises(error, match=r"coordinates\[1\]"):  # NaN and True were scales
        contact_tolerance(1.0, bad)
    assert contact_tolerance(-200.0, 3) == pytest.approx(200 * 1e-12)
