"""Checks of notebook 02, the configuration space."""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any

import numpy as np
from numpy.typing import NDArray

from .._constants import TWO_PI
from ..cspace import build_cspace, collides
from ..geometry import Circle, Rectangle, Workspace, segment_in_box, segment_point_distance
from ..kinematics import Arm
from .common import COLLISION_TESTS, _frozen, _graded_alone, _inputs_kept, check, run
from .harness import (
    Fail,
    arm_text,
    as_bool,
    config,
    need_function,
    num,
    returned_none,
    show,
    vec,
)


def _line_distance(p: NDArray, q: NDArray, c: NDArray) -> float:
    d = q - p
    return float(abs(d[0] * (c - p)[1] - d[1] * (c - p)[0]) / math.hypot(*d))


def _segment_cases() -> list[tuple[tuple[float, ...], ...]]:
    cases = [
        ((0, 0), (10, 0), (5, 3), 4),  # crosses the middle
        ((0, 0), (10, 0), (5, 3), 2),  # passes by
        ((0, 0), (10, 0), (15, 1), 3),  # the line crosses the disc, the segment stops short
        ((0, 0), (10, 0), (5, 5), 5),  # tangent: touching counts
        ((1, 1), (30, 30), (0, 0), 2),  # one end inside
        ((2, 2), (3, 3), (0, 0), 10),  # wholly inside
        ((0, 0), (10, 0), (-3, 4), 5),  # the end point touches the circle
    ]
    rng = np.random.default_rng(201)
    while len(cases) < 120:
        p, q, c = (tuple(float(v) for v in rng.integers(0, 101, size=2)) for _ in range(3))
        r = float(rng.integers(1, 31))
        if p == q:
            continue
        dist = float(segment_point_distance(p, q, c))
        if abs(dist - r) > 1e-6:
            cases.append((p, q, c, r))
    return cases


@check("segment_hits_circle")
@_inputs_kept
def check_segment_hits_circle(segment_hits_circle: Callable[..., Any]) -> str:
    """Check ``segment_hits_circle(p, q, center, radius) -> bool``.

    True when the closed segment ``p``-``q`` touches the closed disc: its closest point to
    the centre is at most ``radius`` away. ``p``, ``q``, ``center`` are arrays of shape (2,).

    Parameters
    ----------
    segment_hits_circle : callable
        The student's function.

    Returns
    -------
    CheckResult

    Examples
    --------
    >>> import numpy as np
    >>> def segment_hits_circle(p, q, center, radius):
    ...     d = q - p
    ...     t = np.clip(np.dot(center - p, d) / np.dot(d, d), 0, 1)
    ...     return bool(np.linalg.norm(p + t * d - center) <= radius)
    >>> check_segment_hits_circle(segment_hits_circle).passed
    True
    """
    need_function(segment_hits_circle, "segment_hits_circle")
    cases = _segment_cases()
    for p, q, c, r in cases:
        pa, qa, ca = (np.array(v, dtype=float) for v in (p, q, c))
        dist = float(segment_point_distance(pa, qa, ca))
        expected = dist <= r
        where = f"for p = {vec(pa)}, q = {vec(qa)}, center = {vec(ca)}, radius = {r:g}"
        value = run(
            segment_hits_circle,
            "segment_hits_circle",
            where,
            _frozen(pa),
            _frozen(qa),
            _frozen(ca),
            r,
            forbidden=_SEGMENT_FORBIDDEN,
        )
        got = as_bool(value, "segment_hits_circle", where)
        if got == expected:
            continue
        ends_out = min(math.dist(p, c), math.dist(q, c)) > r
        if expected and math.isclose(dist, r):
            hint = " Touching counts as a hit (the disc is closed): use <=, not <."
        elif expected and math.dist(p, c) <= r and math.dist(q, c) <= r:
            hint = " A segment lying wholly inside the disc hits it too."
        elif expected and ends_out:
            hint = " Both ends are outside the circle, but the middle of the segment crosses it."
        elif not expected and _line_distance(pa, qa, ca) <= r:
            hint = (
                " The line through p and q passes within the radius, but the segment stops "
                "short: clamp the closest point to the segment (t in [0, 1])."
            )
        else:
            hint = ""
        raise Fail(
            f"{where} your segment_hits_circle returned {got}; expected {expected}: the "
            f"segment's closest point is {num(dist)} from the centre." + hint
        )
    return f"your segment_hits_circle is right on all {len(cases)} segments, touching included."


#: The arm and workspace the C-space checks use (no configuration on the 15 deg grid comes
#: within 1e-6 of touching, so any correct implementation agrees cell for cell).
_CS_ARM = Arm(37, 29, base=(50, 12))
_CS_WORKSPACE = Workspace(obstacles=(Circle((38, 40), 6), Rectangle(64, 80, 44, 54)))


def _describe_obstacle(ob: Circle | Rectangle) -> str:
    if isinstance(ob, Circle):
        return f"the circle at {vec(ob.center)} of radius {ob.radius:g}"
    return f"the rectangle x {ob.xmin:g}..{ob.xmax:g}, y {ob.ymin:g}..{ob.ymax:g}"


def _collision_reason(arm: Arm, ws: Workspace, alpha: float, beta: float) -> str:
    elbow, tip = arm.forward(alpha, beta)
    base = np.asarray(arm.base)
    for link, (p, q) in (("link 1 (base to elbow)", (base, elbow)), ("link 2", (elbow, tip))):
        if not bool(segment_in_box(p, q, ws.bounds)):
            box = ", ".join(f"{b:g}" for b in ws.bounds)
            return f"{link} leaves the workspace box ({box})"
        for ob in ws.obstacles:
            if bool(ob.segment_hits(p, q)):
                return f"{link} touches {_describe_obstacle(ob)}"
    return "both links stay inside the box and clear of the obstacles"


def _describe_workspace(ws: Workspace) -> str:
    obs = " and ".join(_describe_obstacle(ob) for ob in ws.obstacles)
    return f"the box {tuple(round(b) for b in ws.bounds)} with {obs}"


def _collide_configs() -> NDArray:
    return np.random.default_rng(202).uniform(0, TWO_PI, size=(150, 2))


#: What the collision exercises may not call (``arm_collides`` may use
#: ``Workspace.segment_collides``, which the text allows, so only the C-space-level tests).
_SEGMENT_FORBIDDEN = (*COLLISION_TESTS, "Workspace.segment_collides", "Rectangle.segment_hits")
_ARM_FORBIDDEN = ("course_lib.cspace:collides", "course_lib.cspace:build_cspace")


def _set_up(arm: Arm | None, workspace: Workspace | None) -> tuple[Arm, Workspace]:
    """An instructor's arm and workspace, or the check-only ones where none is given."""
    return (_CS_ARM if arm is None else arm, _CS_WORKSPACE if workspace is None else workspace)


def _arm_collides_reference(arm: Arm, workspace: Workspace, alpha: float, beta: float) -> bool:
    return bool(collides(arm, workspace, alpha, beta))


@check("arm_collides")
def check_arm_collides(
    arm_collides: Callable[..., Any], arm: Arm | None = None, workspace: Workspace | None = None
) -> str:
    """Check ``arm_collides(arm, workspace, alpha, beta) -> bool`` for one configuration.

    True when either link (base to elbow, elbow to tip) leaves the workspace box or touches
    an obstacle; compared with the library's exact test on random configurations.

    Parameters
    ----------
    arm_collides : callable
        The student's function.
    arm, workspace : Arm, Workspace, optional
        An instructor's set-up; default a check-only arm and a workspace with a circle and a
        rectangle.

    Returns
    -------
    CheckResult

    Examples
    --------
    >>> def arm_collides(arm, workspace, alpha, beta):
    ...     elbow, tip = arm.forward(alpha, beta)
    ...     return bool(workspace.segment_collides(elbow, tip))  # forgets link 1
    >>> r = check_arm_collides(arm_collides)
    >>> r.state, "link 1" in r.message
    ('failed', True)
    """
    need_function(arm_collides, "arm_collides")
    arm, ws = _set_up(arm, workspace)
    configs = _collide_configs()
    for alpha, beta in configs:
        a, b = float(alpha), float(beta)
        expected = bool(collides(arm, ws, a, b))
        where = f"for {arm_text(arm)} at {config((a, b))} in {_describe_workspace(ws)}"
        value = run(arm_collides, "arm_collides", where, arm, ws, a, b, forbidden=_ARM_FORBIDDEN)
        got = as_bool(value, "arm_collides", where)
        if got != expected:
            raise Fail(
                f"{where}, your arm_collides returned {got}; expected {expected}: "
                f"{_collision_reason(arm, ws, a, b)}."
            )
    return f"your arm_collides agrees with the exact test at {len(configs)} random configurations."


@check("coarse_cspace")
def check_coarse_cspace(
    coarse_cspace: Callable[..., Any], arm: Arm | None = None, workspace: Workspace | None = None
) -> str:
    """Check ``coarse_cspace(arm, workspace, resolution_deg) -> bool array (N, N)``.

    Compared cell for cell with :func:`build_cspace` at 30 and 15 degrees: ``occupied[i, j]``
    is ``(alpha, beta) = (i, j) * resolution_deg`` degrees, ``N = round(360 / resolution_deg)``.

    Parameters
    ----------
    coarse_cspace : callable
        The student's function. Where it calls ``arm_collides``, the course's is lent in place
        of the student's own, so this exercise is graded on its own.
    arm, workspace : Arm, Workspace, optional
        An instructor's set-up; default as :func:`check_arm_collides`.

    Returns
    -------
    CheckResult

    Examples
    --------
    >>> def coarse_cspace(arm, workspace, resolution_deg):
    ...     return build_cspace(arm, workspace, resolution_deg).occupied
    >>> r = check_coarse_cspace(coarse_cspace)
    >>> r.state, "build_cspace" in r.message
    ('failed', True)
    """
    need_function(coarse_cspace, "coarse_cspace")
    arm, ws = _set_up(arm, workspace)
    return _graded_alone(
        coarse_cspace,
        lambda: _coarse_cspace(coarse_cspace, arm, ws),
        {"arm_collides": check_arm_collides},
    )


def _grown(ws: Workspace, e: float) -> Workspace:
    """The workspace with every obstacle grown by ``e`` and the walls moved in by ``e``."""
    obstacles: list[Circle | Rectangle] = []
    for ob in ws.obstacles:
        if isinstance(ob, Circle):
            obstacles.append(Circle(ob.center, max(ob.radius + e, 1e-12)))
        else:
            obstacles.append(Rectangle(ob.xmin - e, ob.xmax + e, ob.ymin - e, ob.ymax + e))
    x0, x1, y0, y1 = ws.bounds
    return Workspace((x0 + e, x1 - e, y0 + e, y1 - e), tuple(obstacles))


def _touching(arm: Arm, ws: Workspace, res: float) -> NDArray[np.bool_]:
    """Cells within 1e-9 of touching (an instructor's set-up may have exact ties): either
    answer is right there, whatever the float rounding of one's own geometry."""
    e = 1e-9 * max(1.0, arm.l1 + arm.l2)
    return (
        build_cspace(arm, _grown(ws, e), res).occupied
        != build_cspace(arm, _grown(ws, -e), res).occupied
    )


def _coarse_cspace(coarse_cspace: Callable[..., Any], arm: Arm, ws: Workspace) -> str:
    for res in (30.0, 15.0):
        expected = build_cspace(arm, ws, res).occupied
        n = expected.shape[0]
        where = f"for {arm_text(arm)} in {_describe_workspace(ws)} at resolution_deg = {res:g}"
        value = run(
            coarse_cspace,
            "coarse_cspace",
            where,
            arm,
            ws,
            res,
            forbidden=_ARM_FORBIDDEN,
            helpers={"arm_collides": _arm_collides_reference},
        )
        try:
            got = np.asarray(value)
        except Exception:  # pragma: no cover - exotic return values
            got = np.asarray(None)
        if got.dtype != bool and got.dtype.kind in "iuf" and np.isin(got, (0, 1)).all():
            got = got.astype(bool)
        if got.shape != expected.shape:
            hint = ""
            if got.ndim == 2 and got.shape[0] == n + 1:
                hint = (
                    f" Use alpha = i * {res:g} deg for i = 0..{n - 1}: 360 deg is the same "
                    "configuration as 0 deg."
                )
            raise Fail(
                f"{where} your coarse_cspace returned {show(value)}; expected a {n} x {n} "
                f"array, N = round(360 / resolution_deg)." + hint + returned_none(value)
            )
        if got.dtype != bool:
            raise Fail(
                f"{where} your coarse_cspace's grid holds {got.dtype} values; expected True/False."
            )
        wrong = np.argwhere((got != expected) & ~_touching(arm, ws, res))
        if len(wrong) == 0:
            continue
        i, j = (int(k) for k in wrong[0])
        a, b = math.radians(i * res), math.radians(j * res)
        marked = "occupied" if got[i, j] else "free"
        truth = _collision_reason(arm, ws, a, b)
        hint = ""
        degrees = np.arange(n) * res  # the angles in degrees, used as if they were radians
        if np.array_equal(got, expected.T):
            hint = " Your grid is transposed: occupied[i, j] must be (alphas[i], betas[j])."
        elif np.array_equal(got, collides(arm, ws, degrees[:, None], degrees[None, :])):
            hint = (
                " Your grid is what the arm does at i * resolution_deg radians: convert the "
                "angles from degrees to radians before testing them."
            )
        raise Fail(
            f"{where}, cell [{i}, {j}], i.e. alpha = {i * res:g}°, beta = {j * res:g}°, is "
            f"{marked} in your grid, but {truth} ({len(wrong)} of {n * n} cells differ)." + hint
        )
    return "your grids match build_cspace cell for cell at 30° and at 15°."
