"""Checks of notebook 07, comparing the planners."""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..kinematics import Arm
from ..wavefront import wavefront_path
from .harness import (
    TWO_PI,
    Fail,
    arm_text,
    as_number,
    call,
    check,
    close,
    need_function,
    num,
    returned_none,
    show,
)
from .nb04_gradient_descent import _line
from .nb05_local_minima import _scenarios


def _joint_length(path: NDArray) -> float:
    d = np.diff(np.asarray(path, dtype=float), axis=0)
    d = (d + np.pi) % TWO_PI - np.pi
    return float(np.hypot(d[:, 0], d[:, 1]).sum())


def _joint_paths() -> list[tuple[str, NDArray]]:
    rng = np.random.default_rng(701)
    walk = np.cumsum(rng.normal(scale=0.05, size=(60, 2)), axis=0) + [6.1, 0.2]
    return [
        ("[(0, 0), (0.3, 0.4)]", np.array([[0.0, 0.0], [0.3, 0.4]])),
        ("of 10 steps of 0.1 along alpha", _line((1.0, 2.0), (1, 0), 10, 0.1)),
        ("of a single point", np.array([[1.0, 2.0]])),
        ("crossing alpha = 0 (from 6.2 to 0.05 rad)", np.array([[6.2, 1.0], [0.05, 1.0]])),
        (
            "crossing beta = 0 twice",
            np.array([[1.0, 0.1], [1.05, 6.25], [1.1, 6.2], [1.12, 0.02]]),
        ),
        ("of a 60-step random walk, angles taken modulo 2*pi", np.mod(walk, TWO_PI)),
    ]


@check("path_length_joint")
def check_path_length_joint(path_length_joint: Callable[..., Any]) -> str:
    """Check ``path_length_joint(path) -> float``, a path's length in joint space.

    The sum of the Euclidean lengths of its steps in ``(alpha, beta)`` radians, each step
    taken the short way round: angles are periodic, so each difference is wrapped into
    ``[-pi, pi)`` first (a wave-front path with ``wrap=True`` jumps from near ``2*pi`` to
    near 0). ``path`` is an array of shape (M, 2); one point has length 0.

    Parameters
    ----------
    path_length_joint : callable
        The student's function.

    Returns
    -------
    CheckResult

    Examples
    --------
    >>> def path_length_joint(path):
    ...     return float(np.linalg.norm(np.diff(path, axis=0), axis=1).sum())  # no wrap
    >>> r = check_path_length_joint(path_length_joint)
    >>> r.state, "[-pi, pi)" in r.message
    ('failed', True)
    """
    need_function(path_length_joint, "path_length_joint")
    cases = _joint_paths()
    for text, path in cases:
        where = f"for the path {text}"
        value = call(path_length_joint, "path_length_joint", where, path.copy())
        got = as_number(value, "path_length_joint", where, "a length (a number)")
        expected = _joint_length(path)
        if close(got, expected):
            continue
        d = np.diff(path, axis=0)
        hint = ""
        if close(got, float(np.hypot(d[:, 0], d[:, 1]).sum())):
            hint = (
                " You counted a jump across 0/360° as a long step: wrap each difference into "
                "[-pi, pi) first, e.g. (d + pi) % (2 * pi) - pi."
            )
        elif close(got, float(np.abs((d + np.pi) % TWO_PI - np.pi).sum())):
            hint = " Use each step's Euclidean length, sqrt(dalpha^2 + dbeta^2)."
        elif close(got, math.degrees(expected)):
            hint = " Stay in radians."
        raise Fail(
            f"{where} your path_length_joint returned {num(got)}; expected {num(expected)} rad."
            + hint
        )
    return f"your path_length_joint is right for all {len(cases)} test paths, across 0/360° too."


def _tip_length(arm: Arm, path: NDArray) -> float:
    path = np.asarray(path, dtype=float)
    tips = arm.forward(path[:, 0], path[:, 1])[1]
    d = np.diff(tips, axis=0)
    return float(np.hypot(d[:, 0], d[:, 1]).sum())


@check("path_length_workspace")
def check_path_length_workspace(path_length_workspace: Callable[..., Any]) -> str:
    """Check ``path_length_workspace(arm, path) -> float``, the length the tip travels.

    The sum of the distances between the tip positions (by :meth:`Arm.forward`) of
    consecutive configurations of ``path`` (shape (M, 2), radians), in workspace units.

    Parameters
    ----------
    path_length_workspace : callable
        The student's function.

    Returns
    -------
    CheckResult

    Examples
    --------
    >>> def path_length_workspace(arm, path):
    ...     tips = arm.forward(path[:, 0], path[:, 1])[1]
    ...     return float(np.linalg.norm(np.diff(tips, axis=0), axis=1).sum())
    >>> check_path_length_workspace(path_length_workspace).passed
    True
    """
    need_function(path_length_workspace, "path_length_workspace")
    arm = Arm(35, 35, base=(50, 10))
    cases = [(text, arm, path) for text, path in _joint_paths()]
    cases.insert(
        1,
        (
            "turning alpha by 90° in 9 steps with beta = 0",
            arm,
            _line((0.0, 0.0), (1, 0), 9, np.pi / 18),
        ),
    )
    for text, arm_, path in cases:
        where = f"for {arm_text(arm_)} and the path {text}"
        value = call(path_length_workspace, "path_length_workspace", where, arm_, path.copy())
        got = as_number(value, "path_length_workspace", where, "a length (a number)")
        expected = _tip_length(arm_, path)
        if close(got, expected, 100):
            continue
        hint = ""
        elbows = arm_.forward(path[:, 0], path[:, 1])[0]
        if close(got, float(np.hypot(*np.diff(elbows, axis=0).T).sum()), 100):
            hint = " That is the elbow's path; measure the tip's."
        elif close(got, _joint_length(path), 100) or close(
            got, float(np.hypot(*np.diff(path, axis=0).T).sum()), 100
        ):
            hint = " That is the joint-space length; measure the tip's path in the workspace."
        elif close(got, _tip_length(arm_, path * [1, -1]), 100):
            hint = " Link 2 points along alpha - beta, not alpha + beta."
        raise Fail(
            f"{where} your path_length_workspace returned {num(got)}; the tip travels "
            f"{num(expected)} units." + hint
        )
    return f"your path_length_workspace is right for all {len(cases)} test paths."


def _planner_verdict(sc: Any) -> tuple[str, str]:
    """The better planner for a scenario and a sentence saying why."""
    cs = sc.cspace()
    start, goal = sc.start_q(), sc.goal_q()
    descent = sc.descend(cs)
    wave = wavefront_path(cs, start, goal)
    lengths = {}
    if descent.reached:
        lengths["descent"] = _tip_length(sc.arm, descent.path)
    if wave.reached:
        lengths["wavefront"] = _tip_length(sc.arm, wave.path)
    said = [f"gradient descent ends {descent.status!r}"]
    if "descent" in lengths:
        said[0] += f" with a tip path of {num(lengths['descent'])} units"
    said.append(f"the wave-front ends {wave.status!r}")
    if "wavefront" in lengths:
        said[1] += f" with a tip path of {num(lengths['wavefront'])} units"
    why = ", ".join(said)
    if not lengths:
        return "neither", why
    return min(lengths, key=lengths.__getitem__), why


@check("better_planner")
def check_better_planner(better_planner: Callable[[Any], Any]) -> str:
    """Check ``better_planner(scenario) -> "descent" | "wavefront" | "neither"``.

    Run ``scenario.descend(cs)`` (gradient descent with the library's defaults) and
    ``wavefront_path(cs, scenario.start_q(), scenario.goal_q())`` (no wrap, corner cutting
    allowed) on ``cs = scenario.cspace()``; of those that reach the goal, the better is the
    one whose tip travels less (the length of :func:`check_path_length_workspace`);
    ``"neither"`` if none does.
    Judged on ``scenarios.PATH_1`` and ``scenarios.LOCAL_MINIMUM``.

    Parameters
    ----------
    better_planner : callable
        The student's function.

    Returns
    -------
    CheckResult

    Examples
    --------
    >>> def better_planner(scenario):
    ...     raise NotImplementedError()
    >>> check_better_planner(better_planner).state
    'todo'
    """
    need_function(better_planner, "better_planner")
    sc_mod = _scenarios()
    names = ("PATH_1", "LOCAL_MINIMUM")
    for name in names:
        sc = getattr(sc_mod, name)
        where = f"for scenarios.{name}"
        value = call(better_planner, "better_planner", where, sc)
        expected, why = _planner_verdict(sc)
        if value == expected:
            continue
        if value not in ("descent", "wavefront", "neither"):
            raise Fail(
                f"your better_planner returned {show(value)} {where}; expected one of "
                "'descent', 'wavefront', 'neither'." + returned_none(value)
            )
        raise Fail(f"{where} your better_planner returned {value!r}; expected {expected!r}: {why}.")
    return f"your better_planner picks the right planner for {' and '.join(names)}."
