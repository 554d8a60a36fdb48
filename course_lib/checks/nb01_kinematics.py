"""Checks of notebook 01, kinematics: forward, reachable, ik_up."""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..kinematics import Arm
from .harness import (
    TWO_PI,
    Fail,
    arm_text,
    as_bool,
    as_point,
    call,
    check,
    close,
    config,
    deg,
    need_function,
    num,
    vec,
)


def _tip(arm: Arm, alpha: float, beta: float) -> NDArray:
    return arm.forward(alpha, beta)[1]


def _forward_cases() -> list[tuple[Arm, float, float]]:
    cases = [
        (Arm(1, 1), 0.0, 0.0),
        (Arm(35, 35, base=(50, 10)), 90.0, 0.0),
        (Arm(35, 35, base=(50, 10)), 30.0, 60.0),
        (Arm(40, 25, base=(50, 10)), 120.0, 45.0),
    ]
    rng = np.random.default_rng(101)
    for _ in range(5):
        l1, l2 = (float(v) for v in rng.integers(10, 51, size=2))
        base = tuple(float(v) for v in rng.integers(0, 101, size=2))
        arm = Arm(l1, l2, base=base)
        for a, b in rng.integers(0, 360, size=(8, 2)):
            cases.append((arm, float(a), float(b)))
    return cases


def _forward_hint(arm: Arm, a: float, b: float, got: NDArray) -> str:
    base = np.asarray(arm.base)
    elbow, tip = arm.forward(a, b)
    sc = arm.l1 + arm.l2 + float(np.abs(base).max())
    swapped = Arm(arm.l2, arm.l1, base=arm.base)
    candidates = [
        (
            _tip(arm, a, -b),
            "Link 2 points along alpha - beta in this course (beta turns it clockwise from "
            "link 1), not alpha + beta.",
        ),
        (
            elbow + arm.l2 * np.array([math.cos(b), math.sin(b)]),
            "beta is measured from link 1, so link 2 points along alpha - beta, not beta.",
        ),
        (elbow, "That is the elbow; add link 2, l2 * (cos(alpha - beta), sin(alpha - beta))."),
        (tip - base, "You left out the base position: add (xb, yb)."),
        (
            _tip(arm, math.radians(a), math.radians(b)),
            "The angles are already radians: do not convert them.",
        ),
        (_tip(swapped, a, b), "l1 is the link at the base (turned by alpha), l2 the outer one."),
        (tip[::-1], "You returned (y, x); return (x, y)."),
    ]
    for point, hint in candidates:
        if close(got, point, sc):
            return " " + hint
    return ""


@check("forward")
def check_forward(forward: Callable[[Arm, float, float], Any]) -> str:
    """Check ``forward(arm, alpha, beta) -> (x, y)``, the tip position.

    Compares with :meth:`Arm.forward` on chosen and random arms and angles (radians).

    Parameters
    ----------
    forward : callable
        The student's function; ``alpha``, ``beta`` are floats in radians.

    Returns
    -------
    CheckResult

    Examples
    --------
    >>> import math
    >>> def forward(arm, alpha, beta):
    ...     x = arm.base[0] + arm.l1 * math.cos(alpha) + arm.l2 * math.cos(alpha + beta)
    ...     y = arm.base[1] + arm.l1 * math.sin(alpha) + arm.l2 * math.sin(alpha + beta)
    ...     return x, y
    >>> r = check_forward(forward)
    >>> r.state, "alpha - beta" in r.message
    ('failed', True)
    """
    need_function(forward, "forward")
    cases = _forward_cases()
    for arm, a_deg, b_deg in cases:
        a, b = math.radians(a_deg), math.radians(b_deg)
        where = f"for {arm_text(arm)} at alpha = {deg(a)}, beta = {deg(b)} ({num(a)}, {num(b)} rad)"
        value = call(forward, "forward", where, arm, a, b)
        arr = np.asarray(value, dtype=object)
        if (
            arr.shape[:1] == (2,)
            and arr.ndim == 2
            or (isinstance(value, tuple) and len(value) == 2 and np.ndim(value[0]) == 1)
        ):
            raise Fail(
                f"your forward returned two points {where}; return only the tip (x, y), "
                "not (elbow, tip)."
            )
        got = as_point(value, "forward", where, "the tip as a pair (x, y)")
        expected = _tip(arm, a, b)
        scale = arm.l1 + arm.l2 + max(abs(arm.base[0]), abs(arm.base[1]))
        if not close(got, expected, scale):
            raise Fail(
                f"{where} your forward returned {vec(got)}; the tip is at {vec(expected)}."
                + _forward_hint(arm, a, b, got)
            )
    arms = len({arm for arm, _, _ in cases})
    return (
        f"your forward agrees with Arm.forward at all {len(cases)} test configurations "
        f"of {arms} arms."
    )


def _reachable_cases() -> list[tuple[Arm, float, float]]:
    a = Arm(40, 25, base=(50, 10))  # reaches 15 to 65
    b = Arm(35, 35, base=(50, 10))  # reaches 0 to 70
    offsets = [(30, 0), (0, 65), (39, 52), (0, 66), (10, 0), (0, 15), (9, 12), (0, 0), (-60, -30)]
    cases = [(a, 50.0 + dx, 10.0 + dy) for dx, dy in offsets]
    cases += [(b, 50.0, 10.0), (b, 50.0 - 70.0, 10.0), (b, 50.0, 81.0)]
    rng = np.random.default_rng(102)
    for arm in (a, b, Arm(20, 45, base=(30, 60))):
        inner, outer = arm.reach
        for x, y in rng.uniform(-90, 90, size=(20, 2)):
            d = math.hypot(x, y)
            if min(abs(d - inner), abs(d - outer)) > 1e-6:
                cases.append(
                    (arm, arm.base[0] + round(float(x), 3), arm.base[1] + round(float(y), 3))
                )
    return cases


def _reach(arm: Arm, x: float, y: float) -> tuple[float, bool]:
    d = math.hypot(x - arm.base[0], y - arm.base[1])
    inner, outer = arm.reach
    return d, inner <= d <= outer


@check("reachable")
def check_reachable(reachable: Callable[[Arm, float, float], Any]) -> str:
    """Check ``reachable(arm, x, y) -> bool``: can the tip get to ``(x, y)``?

    True exactly when the distance ``d`` from the base is in ``|l1 - l2| <= d <= l1 + l2``
    (both circles included: arm fully stretched or fully folded).

    Parameters
    ----------
    reachable : callable
        The student's function.

    Returns
    -------
    CheckResult

    Examples
    --------
    >>> import math
    >>> def reachable(arm, x, y):
    ...     return math.hypot(x - arm.base[0], y - arm.base[1]) <= arm.l1 + arm.l2
    >>> r = check_reachable(reachable)
    >>> r.state, "|l1 - l2|" in r.message
    ('failed', True)
    """
    need_function(reachable, "reachable")
    cases = _reachable_cases()
    for arm, x, y in cases:
        d, expected = _reach(arm, x, y)
        where = f"for {arm_text(arm)} and the point ({x:g}, {y:g}), {num(d)} from the base"
        got = as_bool(call(reachable, "reachable", where, arm, x, y), "reachable", where)
        if got != expected:
            inner, outer = arm.reach
            hint = ""
            if math.isclose(d, inner) or math.isclose(d, outer):
                hint = (
                    " Points on the two circles are reachable (arm stretched out or folded "
                    "back): use <=, not <."
                )
            elif expected is False and d < inner:
                hint = (
                    f" Points closer to the base than |l1 - l2| = {inner:g} are out of reach "
                    "too: the arm cannot fold tighter than that."
                )
            elif (abs(arm.l1 - arm.l2) <= math.hypot(x, y) <= arm.l1 + arm.l2) == got:
                hint = " Measure the distance from the base (xb, yb), not from the origin."
            raise Fail(
                f"{where}, your reachable returned {got}; expected {expected} (this arm reaches "
                f"distances from {inner:g} to {outer:g})." + hint
            )
    return (
        f"your reachable gives the right answer for all {len(cases)} points, boundaries included."
    )


def _ik_cases() -> list[tuple[Arm, float, float]]:
    cases = [
        (Arm(35, 35, base=(50, 10)), 60.0, 40.0),
        (Arm(35, 35, base=(50, 10)), 20.0, 70.0),
        (Arm(40, 40, base=(50, 10)), 30.0, 80.0),
        (Arm(40, 25, base=(50, 50)), 20.0, 30.0),
    ]
    rng = np.random.default_rng(103)
    for _ in range(4):
        l1, l2 = (float(v) for v in rng.integers(10, 51, size=2))
        arm = Arm(l1, l2, base=tuple(float(v) for v in rng.integers(20, 81, size=2)))
        inner, outer = arm.reach
        margin = 0.05 * (outer - inner)
        for _ in range(6):
            d = rng.uniform(inner + margin, outer - margin)
            t = rng.uniform(0, TWO_PI)
            x = round(arm.base[0] + d * math.cos(t), 3)
            y = round(arm.base[1] + d * math.sin(t), 3)
            cases.append((arm, x, y))
    return cases


@check("ik_up")
def check_ik_up(ik_up: Callable[[Arm, float, float], Any]) -> str:
    """Check ``ik_up(arm, x, y) -> (alpha, beta)``, the elbow-up inverse kinematics.

    The answer must put the tip on the target (by :meth:`Arm.forward`) with
    ``sin(beta) >= 0``; any angle equal modulo ``2*pi`` is accepted. Targets lie inside the
    reachable annulus.

    Parameters
    ----------
    ik_up : callable
        The student's function, returning radians.

    Returns
    -------
    CheckResult

    Examples
    --------
    >>> def ik_up(arm, x, y):
    ...     return arm.inverse(x, y, elbow="down")
    >>> r = check_ik_up(ik_up)
    >>> r.state, "elbow-down" in r.message
    ('failed', True)
    """
    need_function(ik_up, "ik_up")
    cases = _ik_cases()
    for arm, x, y in cases:
        where = f"for {arm_text(arm)} and the target ({x:g}, {y:g})"
        value = call(ik_up, "ik_up", where, arm, x, y)
        alpha, beta = as_point(value, "ik_up", where, "a pair (alpha, beta) in radians")
        tip = _tip(arm, alpha, beta)
        target = np.array([x, y])
        tol = 1e-6 * (arm.l1 + arm.l2)
        on_target = float(np.hypot(*(tip - target))) <= tol
        if on_target and math.sin(beta) >= -1e-9:
            continue
        said = f"{where} your ik_up returned {config((alpha, beta))}"
        if on_target:
            raise Fail(
                f"{said}, which reaches the target on the elbow-down branch (sin(beta) = "
                f"{num(math.sin(beta))} < 0). Elbow up means sin(beta) >= 0: the elbow on the "
                "counter-clockwise side of the line from the base to the target."
            )
        hint = ""
        if float(np.hypot(*(_tip(arm, alpha, -beta) - target))) <= tol:
            hint = (
                " Those angles would be right if link 2 pointed along alpha + beta; in this "
                "course it points along alpha - beta."
            )
        elif float(np.hypot(*(_tip(arm, math.radians(alpha), math.radians(beta)) - target))) <= tol:
            hint = " Return radians, not degrees."
        elif float(np.hypot(*(Arm(arm.l1, arm.l2).forward(alpha, beta)[1] - target))) <= tol:
            hint = " Subtract the base position from the target first."
        raise Fail(f"{said}, which puts the tip at {vec(tip)}, not on the target." + hint)
    return f"your ik_up reaches all {len(cases)} targets with the elbow up (sin(beta) >= 0)."
