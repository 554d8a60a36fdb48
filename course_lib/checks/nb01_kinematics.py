"""Checks of notebook 01, kinematics: forward, reachable, ik_up."""

from __future__ import annotations

import functools
import math
from collections.abc import Callable
from typing import Any

import numpy as np
from numpy.typing import NDArray

from .._constants import TWO_PI
from ..kinematics import Arm
from .common import FORWARD_INVERSE, _frozen, _inputs_kept, check, collect, matching_slip, run
from .harness import (
    Fail,
    arm_text,
    as_bool,
    as_point,
    close,
    config,
    deg,
    need_function,
    num,
    returned_none,
    show,
    vec,
)


def _tip(arm: Arm, alpha: Any, beta: Any) -> NDArray:
    return arm.forward(alpha, beta)[1]


def _pose(arm: Arm, a: NDArray, b: NDArray, l2_y: float | None = None) -> tuple[NDArray, NDArray]:
    """Elbow and tip rows, written out (``l2_y`` replaces l2 in the y row: the notes' typo)."""
    base = np.asarray(arm.base, dtype=float)
    elbow = base + arm.l1 * np.stack([np.cos(a), np.sin(a)], axis=-1)
    l2y = arm.l2 if l2_y is None else l2_y
    tip = elbow + np.stack([arm.l2 * np.cos(a - b), l2y * np.sin(a - b)], axis=-1)
    return elbow, tip


def _forward_cases() -> list[tuple[Arm, NDArray, NDArray]]:
    cases = [
        (Arm(1, 1), np.array([0.0]), np.array([0.0])),
        (Arm(35, 35, base=(50, 10)), np.radians([90.0, 30.0]), np.radians([0.0, 60.0])),
        (Arm(40, 25, base=(50, 10)), np.radians([120.0, 0.0, 300.0]), np.radians([45.0, 90, 200])),
    ]
    rng = np.random.default_rng(101)
    for m in (1, 4, 7, 8, 5):
        l1, l2 = (float(v) for v in rng.integers(10, 51, size=2))
        if l1 == l2:
            l2 += 3.0
        base = tuple(float(v) for v in rng.integers(5, 101, size=2))
        a, b = rng.uniform(0, TWO_PI, size=(2, m)).round(4)
        cases.append((Arm(l1, l2, base=base), a, b))
    return cases


def _forward_slips(arm: Arm) -> list[tuple[Callable[[Any], Any], str]]:
    swapped = Arm(arm.l2, arm.l1, base=arm.base)
    same = Arm(arm.l1, arm.l1, base=arm.base)
    return [
        (
            lambda ab: _pose(arm, ab[0], -ab[1]),
            "Link 2 points along alpha - beta in this course (beta turns it clockwise from "
            "link 1), not alpha + beta.",
        ),
        (
            lambda ab: _pose(arm, ab[0], ab[1], l2_y=arm.l1),
            "The y row has l1 where link 2's length l2 belongs (the course notes' `L1` in "
            "the y row is a typo): link 2 contributes l2 * sin(alpha - beta).",
        ),
        (
            lambda ab: _pose(same, ab[0], ab[1]),
            "Link 2's terms use l1; link 2 has length l2.",
        ),
        (
            lambda ab: _pose(swapped, ab[0], ab[1]),
            "l1 is the link at the base (turned by alpha), l2 the outer one.",
        ),
        (
            lambda ab: tuple(p - np.asarray(arm.base) for p in _pose(arm, ab[0], ab[1])),
            "You left out the base position: add (xb, yb) to both points.",
        ),
        (
            lambda ab: _pose(arm, np.radians(ab[0]), np.radians(ab[1])),
            "The angles are already radians: do not convert them.",
        ),
        (
            lambda ab: _pose(arm, ab[0], ab[1])[::-1],
            "You returned (tip, elbow); return (elbow, tip).",
        ),
        (
            lambda ab: tuple(p[:, ::-1] for p in _pose(arm, ab[0], ab[1])),
            "Each row must be (x, y); yours are (y, x).",
        ),
        (
            lambda ab: (
                _pose(arm, ab[0], ab[1])[0],
                np.asarray(arm.base)
                + arm.l2 * np.stack([np.cos(ab[0] - ab[1]), np.sin(ab[0] - ab[1])], axis=-1),
            ),
            "The tip is the elbow plus link 2, not the base plus link 2.",
        ),
    ]


def _close_pair(got: Any, expected: Any, scale: float) -> bool:
    try:
        return (
            all(
                close(np.asarray(g, float), np.asarray(e, float), scale)
                for g, e in zip(got, expected)
            )
            and len(got) == 2
        )
    except (TypeError, ValueError):
        return False


def _as_pose_rows(value: Any, m: int, where: str) -> tuple[NDArray, NDArray]:
    if not (isinstance(value, (tuple, list)) and len(value) == 2):
        hint = ""
        arr = np.asarray(value, dtype=object) if value is not None else None
        if arr is not None and arr.shape[:1] in ((m,), (2,)):
            hint = " Return both points, the elbow first: (elbow, tip)."
        raise Fail(
            f"your forward returned {show(value)} {where}; expected a pair (elbow, tip) of "
            f"arrays of shape ({m}, 2)." + (hint or returned_none(value))
        )
    out = []
    for part, what in zip(value, ("elbow", "tip")):
        try:
            arr = np.asarray(part, dtype=float)
        except (TypeError, ValueError):
            arr = np.asarray(None)
        if arr.shape != (m, 2):
            hint = ""
            if arr.shape == (2, m):
                hint = (
                    " Yours is (2, M), one row for x and one for y; stack the coordinates "
                    "along the last axis (np.stack([x, y], axis=-1)) so row k is pose k."
                )
            raise Fail(
                f"the {what} your forward returned {where} has shape {arr.shape}; expected "
                f"({m}, 2), one row (x, y) per pose." + hint
            )
        if not np.all(np.isfinite(arr)):
            raise Fail(f"the {what} your forward returned {where} holds non-finite numbers.")
        out.append(arr)
    return out[0], out[1]


@check("forward")
@_inputs_kept
def check_forward(forward: Callable[[Arm, Any, Any], Any]) -> str:
    """Check ``forward(arm, alpha, beta) -> (elbow, tip)`` for many poses at once.

    ``alpha`` and ``beta`` are arrays of shape ``(M,)``, radians; ``elbow`` and ``tip`` must
    be arrays of shape ``(M, 2)``, row ``k`` the point of pose ``k``, equal to
    :meth:`Arm.forward`'s, which the answer may not call (nor :meth:`Arm.inverse`). Arms of
    unequal links with base offsets are drawn at random (seeded), so the visible cases
    cannot be tuned to.

    Parameters
    ----------
    forward : callable
        The student's function.

    Returns
    -------
    CheckResult

    Examples
    --------
    >>> import numpy as np
    >>> def forward(arm, alpha, beta):
    ...     elbow = np.asarray(arm.base) + arm.l1 * np.stack([np.cos(alpha), np.sin(alpha)], -1)
    ...     ab = alpha + beta
    ...     return elbow, elbow + arm.l2 * np.stack([np.cos(ab), np.sin(ab)], -1)
    >>> r = check_forward(forward)
    >>> r.state, "alpha - beta" in r.message
    ('failed', True)
    """
    need_function(forward, "forward")
    cases = _forward_cases()
    for arm, a, b in cases:
        where = (
            f"for {arm_text(arm)} at alpha = {vec(a)}, beta = {vec(b)} rad"
            f" ({', '.join(f'({deg(x)}, {deg(y)})' for x, y in zip(a, b))})"
        )
        value = run(
            forward, "forward", where, arm, _frozen(a), _frozen(b), forbidden=FORWARD_INVERSE
        )
        got = _as_pose_rows(value, len(a), where)
        expected = _pose(arm, a, b)
        scale = arm.l1 + arm.l2 + max(abs(arm.base[0]), abs(arm.base[1]))
        if _close_pair(got, expected, scale):
            continue
        hint = matching_slip(
            [((a, b), got)], _forward_slips(arm), functools.partial(_close_pair, scale=scale)
        )
        bad = "elbow" if not close(got[0], expected[0], scale) else "tip"
        k = int(
            np.argmax(
                np.any(
                    ~np.isclose(
                        got[bad == "tip"], expected[bad == "tip"], rtol=1e-7, atol=1e-9 * scale
                    ),
                    axis=1,
                )
            )
        )
        raise Fail(
            f"{where} your forward puts the {bad} of pose {k} at "
            f"{vec(got[bad == 'tip'][k])}; it is at {vec(expected[bad == 'tip'][k])}." + hint
        )
    poses = sum(len(a) for _, a, _ in cases)
    return f"your forward agrees with Arm.forward for all {poses} poses of {len(cases)} arms."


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

    def where(case: tuple[Arm, float, float]) -> str:
        arm, x, y = case
        d = _reach(arm, x, y)[0]
        return f"for {arm_text(arm)} and the point ({x:g}, {y:g}), {num(d)} from the base"

    answers = collect(
        reachable,
        "reachable",
        cases,
        where,
        lambda case: case,
        lambda value, w: as_bool(value, "reachable", w),
        forbidden=FORWARD_INVERSE,
    )
    for case, got in answers:
        arm, x, y = case
        d, expected = _reach(arm, x, y)
        if got == expected:
            continue
        inner, outer = arm.reach
        raise Fail(
            f"{where(case)}, your reachable returned {got}; expected {expected} (this arm "
            f"reaches distances from {inner:g} to {outer:g})."
            + matching_slip(answers, _REACH_SLIPS)
        )
    return (
        f"your reachable gives the right answer for all {len(cases)} points, boundaries included."
    )


def _dist(c: tuple[Arm, float, float]) -> float:
    arm, x, y = c
    return math.hypot(x - arm.base[0], y - arm.base[1])


_REACH_SLIPS: list[tuple[Callable[[Any], Any], str]] = [
    (
        lambda c: abs(c[0].l1 - c[0].l2) < _dist(c) < c[0].l1 + c[0].l2,
        "Points on the two circles are reachable (arm stretched out or folded back): use "
        "<=, not <.",
    ),
    (
        lambda c: abs(c[0].l1 - c[0].l2) <= _dist(c) < c[0].l1 + c[0].l2,
        "Points on the outer circle are reachable (the arm stretched out): use <= there too.",
    ),
    (
        lambda c: abs(c[0].l1 - c[0].l2) < _dist(c) <= c[0].l1 + c[0].l2,
        "Points on the inner circle are reachable (the arm folded back): use <= there too.",
    ),
    (
        lambda c: _dist(c) <= c[0].l1 + c[0].l2,
        "Points closer to the base than |l1 - l2| are out of reach too: the arm cannot fold "
        "tighter than that.",
    ),
    (
        lambda c: c[0].l1 - c[0].l2 <= _dist(c) <= c[0].l1 + c[0].l2,
        "The inner radius is |l1 - l2|, the absolute value: with l2 > l1, l1 - l2 is "
        "negative and rules nothing out.",
    ),
    (
        lambda c: abs(c[0].l1 - c[0].l2) <= _dist(c) ** 2 <= c[0].l1 + c[0].l2,
        "You compared the squared distance dx^2 + dy^2 with the radii themselves: take its "
        "square root (math.hypot), or compare with the squared radii.",
    ),
    (
        lambda c: abs(c[0].l1 - c[0].l2) <= math.hypot(c[1], c[2]) <= c[0].l1 + c[0].l2,
        "Measure the distance from the base (xb, yb), not from the origin.",
    ),
]


def _ik_cases() -> list[tuple[Arm, float, float]]:
    cases = [
        (Arm(35, 35, base=(50, 10)), 60.0, 40.0),
        (Arm(35, 35, base=(50, 10)), 20.0, 70.0),
        (Arm(40, 40, base=(50, 10)), 30.0, 80.0),
        (Arm(40, 25, base=(50, 50)), 20.0, 30.0),
        (Arm(30, 25, base=(8, 6)), 20.0, 40.0),  # in reach from the origin too
        (Arm(20, 35, base=(5, 9)), -10.0, 35.0),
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
    # on the edge of the reach (the outer circle, and the inner one), where rounding puts
    # the cosine of beta just past 1 or -1 unless it is clamped
    for l1, l2, base, radius, k in _IK_EDGES:
        arm = Arm(l1, l2, base=base)
        d = arm.reach[0] if radius == "inner" else arm.reach[1]
        t = k * math.pi / 12
        cases.append((arm, arm.base[0] + d * math.cos(t), arm.base[1] + d * math.sin(t)))
    return cases


#: Targets on the edge of the reach: arm, which circle, and the direction in 15° steps.
_IK_EDGES = [
    (35.0, 35.0, (50.0, 10.0), "outer", 2),
    (40.0, 25.0, (50.0, 50.0), "outer", 10),
    (40.0, 25.0, (50.0, 50.0), "inner", 5),
    (30.0, 45.0, (20.0, 30.0), "outer", 11),
]


def _ik_hits(arm: Arm, alpha: float, beta: float, target: NDArray, tol: float) -> bool:
    return float(np.hypot(*(_tip(arm, alpha, beta) - target))) <= tol


def _ik_variant(arm: Arm, x: float, y: float, slip: str) -> tuple[float, float]:
    """The model answer with l1 written for l2 in the formula for ``c`` or for alpha."""
    dx, dy = x - arm.base[0], y - arm.base[1]
    l2c = arm.l1 if slip == "c" else arm.l2
    l2a = arm.l1 if slip == "alpha" else arm.l2
    c = (dx * dx + dy * dy - arm.l1**2 - l2c**2) / (2 * arm.l1 * l2c)
    c = min(1.0, max(-1.0, c))
    beta = math.atan2(math.sqrt(1 - c * c), c)
    return math.atan2(dy, dx) + math.atan2(l2a * math.sin(beta), arm.l1 + l2a * c), beta


def _same_angles(got: tuple[float, float], other: tuple[float, float]) -> bool:
    d = (np.subtract(got, other) + np.pi) % TWO_PI - np.pi
    return bool(np.all(np.abs(d) < 1e-7))


def _ik_raised_hint(arm: Arm, x: float, y: float, text: str) -> str:
    inner, outer = arm.reach
    d = math.hypot(x - arm.base[0], y - arm.base[1])
    if "raised" in text and min(abs(d - outer), abs(d - inner)) <= 1e-9 * outer:
        return (
            " The target is on the edge of the reach, where rounding can put the cosine of "
            "beta just past 1 or -1: clamp it into [-1, 1] before taking a square root."
        )
    if "raised" in text and not inner <= math.hypot(x, y) <= outer:
        return (
            " The target is in reach of the base but not of the origin: subtract the base "
            "position (xb, yb) from the target first."
        )
    return ""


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
    ...     return arm.inverse(x, y, elbow="up")
    >>> r = check_ik_up(ik_up)
    >>> r.state, "calls `Arm.inverse`" in r.message
    ('failed', True)
    """
    need_function(ik_up, "ik_up")
    cases = _ik_cases()
    for arm, x, y in cases:
        where = f"for {arm_text(arm)} and the target ({x:g}, {y:g})"
        try:
            value = run(ik_up, "ik_up", where, arm, x, y, forbidden=FORWARD_INVERSE)
        except Fail as exc:
            raise Fail(str(exc) + _ik_raised_hint(arm, x, y, str(exc))) from None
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
            hint = " Subtract the base position (xb, yb) from the target first."
        elif any(
            _same_angles((alpha, beta), _ik_variant(arm, x, y, k)) for k in ("c", "alpha")
        ) or _ik_hits(Arm(arm.l1, arm.l1, base=arm.base), alpha, beta, target, tol):
            hint = (
                " The formulas use both lengths: l1 for link 1 and l2 for link 2, not one for both."
            )
        elif _ik_hits(Arm(arm.l2, arm.l1, base=arm.base), alpha, beta, target, tol):
            hint = " You swapped l1 and l2: l1 is the link at the base."
        raise Fail(f"{said}, which puts the tip at {vec(tip)}, not on the target." + hint)
    return f"your ik_up reaches all {len(cases)} targets with the elbow up (sin(beta) >= 0)."
