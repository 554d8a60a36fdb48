"""Checks of notebook 07, comparing the planners."""

from __future__ import annotations

from collections.abc import Callable, Iterable, Mapping
from typing import Any

import numpy as np
from numpy.typing import NDArray

from .._constants import TWO_PI
from ..kinematics import Arm
from ..wavefront import wavefront_path
from .common import (
    _apart,
    _frozen,
    _graded_alone,
    _inputs_kept,
    as_number,
    check,
    line,
    matching_slip,
    run,
    scenarios,
)
from .harness import (
    Fail,
    arm_text,
    close,
    need_function,
    num,
    returned_none,
    show,
    vec,
)


def _joint_paths() -> list[tuple[str, NDArray]]:
    rng = np.random.default_rng(701)
    walk = np.cumsum(rng.normal(scale=0.05, size=(60, 2)), axis=0) + [6.1, 0.2]
    return [
        ("[(0, 0), (0.3, 0.4)]", np.array([[0.0, 0.0], [0.3, 0.4]])),
        ("of 10 steps of 0.1 along alpha", line((1.0, 2.0), (1, 0), 10, 0.1)),
        ("of a single point", np.array([[1.0, 2.0]])),
        ("crossing alpha = 0 (from 6.2 to 0.05 rad)", np.array([[6.2, 1.0], [0.05, 1.0]])),
        (
            "crossing beta = 0 twice",
            np.array([[1.0, 0.1], [1.05, 6.25], [1.1, 6.2], [1.12, 0.02]]),
        ),
        ("of a 60-step random walk, angles taken modulo 2*pi", np.mod(walk, TWO_PI)),
    ]


def _wrapped_steps(path: NDArray) -> NDArray:
    d = np.diff(np.asarray(path, dtype=float), axis=0)
    return (d + np.pi) % TWO_PI - np.pi


def _joint_travel(path: NDArray) -> NDArray:
    return np.abs(_wrapped_steps(path)).sum(axis=0)


_JOINT_SLIPS: list[tuple[Callable[[Any], Any], str]] = [
    (
        lambda p: np.abs(np.diff(p, axis=0)).sum(axis=0),
        "You counted a jump across 0/360° as a long turn: wrap each step's difference into "
        "[-pi, pi) first.",
    ),
    (
        lambda p: _wrapped_steps(p).sum(axis=0),
        "A joint that turns back and forth travels both ways: add up the sizes (absolute "
        "values) of its steps, not the signed steps.",
    ),
    (
        lambda p: np.abs(np.diff(p, axis=0) % TWO_PI).sum(axis=0),
        "Wrap into [-pi, pi), not [0, 2*pi): a small turn backwards is a small step, not "
        "almost a full turn.",
    ),
    (
        lambda p: np.degrees(_joint_travel(p)),
        "Stay in radians.",
    ),
]


def _as_travel(value: Any, where: str) -> NDArray:
    if isinstance(value, (float, int, np.floating, np.integer)) and not isinstance(value, bool):
        raise Fail(
            f"your path_length_joint returned one number, {show(value)}, {where}; expected "
            "two, how far alpha turns and how far beta turns. (The Euclidean length in "
            "joint space mixes the two motors' work into one number.)"
        )
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        arr = np.asarray(None)
    if arr.shape != (2,) or not np.all(np.isfinite(arr)):
        raise Fail(
            f"your path_length_joint returned {show(value)} {where}; expected a pair "
            "(alpha's travel, beta's travel) in radians." + returned_none(value)
        )
    return arr


@check("path_length_joint")
@_inputs_kept
def check_path_length_joint(path_length_joint: Callable[..., Any]) -> str:
    """Check ``path_length_joint(path) -> (travel of alpha, travel of beta)``, radians.

    How far each joint turns along a path of shape (M, 2): the sum of the sizes of its
    steps, each taken the short way round (the difference wrapped into ``[-pi, pi)``, so a
    step across 0/360° is short). A joint that turns back and forth travels both ways. One
    point: ``(0, 0)``. Besides small paths, a seeded random walk.

    Parameters
    ----------
    path_length_joint : callable
        The student's function.

    Returns
    -------
    CheckResult

    Examples
    --------
    >>> def path_length_joint(path):  # the Euclidean length, one number
    ...     return float(np.linalg.norm(np.diff(path, axis=0), axis=1).sum())
    >>> r = check_path_length_joint(path_length_joint)
    >>> r.state, "one number" in r.message
    ('failed', True)
    """
    need_function(path_length_joint, "path_length_joint")
    cases = _joint_paths()
    answers = []
    for text, path in cases:
        where = f"for the path {text}"
        value = run(path_length_joint, "path_length_joint", where, _frozen(path))
        answers.append((path, _as_travel(value, where)))
    for (text, path), (_, got) in zip(cases, answers):
        expected = _joint_travel(path)
        if close(got, expected):
            continue
        hint = matching_slip(answers, _JOINT_SLIPS, lambda x, y: close(x, y))
        raise Fail(
            f"for the path {text} your path_length_joint returned {vec(got)}; alpha turns "
            f"{num(expected[0])} rad and beta {num(expected[1])} rad." + hint
        )
    return (
        f"your path_length_joint is right for all {len(cases)} test paths, across 0/360° "
        "and back and forth."
    )


def _tip_length(arm: Arm, path: NDArray, substeps: int = 1) -> float:
    path = np.asarray(path, dtype=float)
    if len(path) > 1 and substeps > 1:
        t = np.arange(substeps)[None, :, None] / substeps
        fine = path[:-1, None, :] + t * _wrapped_steps(path)[:, None, :]
        path = np.concatenate([fine.reshape(-1, 2), path[-1:]])
    tips = arm.forward(path[:, 0], path[:, 1])[1]
    d = np.diff(tips, axis=0)
    return float(np.hypot(d[:, 0], d[:, 1]).sum())


def _tip_length_long_way(arm: Arm, path: NDArray, substeps: int) -> float:
    path = np.asarray(path, dtype=float)
    t = np.linspace(0, 1, substeps + 1)[:-1][None, :, None]
    fine = path[:-1, None, :] + t * np.diff(path, axis=0)[:, None, :]
    fine = np.concatenate([fine.reshape(-1, 2), path[-1:]])
    return _tip_length(arm, fine)


def _workspace_cases() -> list[tuple[str, Arm, NDArray, int]]:
    arm = Arm(35, 35, base=(50, 10))
    rng = np.random.default_rng(702)
    other = Arm(40, 25, base=(30, 20))
    cases = [(text, arm, path, 1) for text, path in _joint_paths()[:3]]
    quarter = line((0.0, 0.0), (1, 0), 9, np.pi / 18)
    cases += [
        ("turning alpha by 90° in 9 steps with beta = 0", arm, quarter, 1),
        ("turning alpha by 90° in 9 steps with beta = 0", arm, quarter, 4),
        ("of one step of 90° in alpha", arm, quarter[[0, -1]], 1),
        ("of one step of 90° in alpha", arm, quarter[[0, -1]], 12),
        ("crossing alpha = 0 (from 6.2 to 0.05 rad)", other, _joint_paths()[3][1], 5),
        ("crossing beta = 0 twice", other, _joint_paths()[4][1], 3),
        ("of a single point", other, np.array([[1.0, 2.0]]), 6),
    ]
    walk = np.mod(np.cumsum(rng.normal(scale=0.3, size=(12, 2)), axis=0) + [6.0, 0.1], TWO_PI)
    cases.append(("of a 12-point random walk of big steps", other, walk, 7))
    # substeps left out: the default is 1, the chord length between the samples
    cases.append(("of a 12-point random walk of big steps", other, walk, None))
    cases.append(("of one step of 90° in alpha", arm, quarter[[0, -1]], None))
    return cases


@check("path_length_workspace")
@_inputs_kept
def check_path_length_workspace(path_length_workspace: Callable[..., Any]) -> str:
    """Check ``path_length_workspace(arm, path, substeps=1) -> float``, the tip's travel.

    Each joint-space step of ``path`` (shape (M, 2), radians) is split into ``substeps``
    equal parts, taken the short way round (the difference wrapped into ``[-pi, pi)``);
    the answer is the sum of the straight distances between the tip positions of
    consecutive points of that finer path, in workspace units. With ``substeps=1`` it is
    the chord length between the path's own samples; as ``substeps`` grows it tends to the
    length of the arc the tip really traces between samples.

    Parameters
    ----------
    path_length_workspace : callable
        The student's function.

    Returns
    -------
    CheckResult

    Examples
    --------
    >>> def path_length_workspace(arm, path, substeps=1):  # ignores substeps
    ...     tips = arm.forward(path[:, 0], path[:, 1])[1]
    ...     return float(np.linalg.norm(np.diff(tips, axis=0), axis=1).sum())
    >>> r = check_path_length_workspace(path_length_workspace)
    >>> r.state, "substeps" in r.message
    ('failed', True)
    """
    need_function(path_length_workspace, "path_length_workspace")
    cases = _workspace_cases()
    for text, arm_, path, given in cases:
        substeps = 1 if given is None else given
        if given is None:
            where = f"for {arm_text(arm_)}, the path {text} and substeps not passed (default 1)"
            args: tuple[Any, ...] = (arm_, _frozen(path))
        else:
            where = f"for {arm_text(arm_)}, the path {text} and substeps = {substeps}"
            args = (arm_, _frozen(path), substeps)
        value = run(path_length_workspace, "path_length_workspace", where, *args)
        got = as_number(value, "path_length_workspace", where, "a length (a number)")
        expected = _tip_length(arm_, path, substeps)
        if close(got, expected, 100):
            continue
        hint = ""
        elbows = arm_.forward(path[:, 0], path[:, 1])[0]
        if substeps > 1 and close(got, _tip_length(arm_, path), 100):
            hint = (
                " That is the chord length between the path's own samples: split each "
                "joint-space step into substeps equal parts first (the tip moves on an arc "
                "between samples, and the chord is shorter)."
            )
        elif substeps > 1 and close(got, _tip_length_long_way(arm_, path, substeps), 100):
            hint = (
                " You split the steps the long way round across 0/360°: wrap each step's "
                "difference into [-pi, pi) before dividing it into parts."
            )
        elif close(got, float(np.hypot(*np.diff(elbows, axis=0).T).sum()), 100):
            hint = " That is the elbow's path; measure the tip's."
        elif close(got, float(np.hypot(*_wrapped_steps(path).T).sum()), 100) or close(
            got, float(np.hypot(*np.diff(path, axis=0).T).sum()), 100
        ):
            hint = " That is the joint-space length; measure the tip's path in the workspace."
        elif close(got, _tip_length(arm_, path * [1, -1], substeps), 100):
            hint = " Link 2 points along alpha - beta, not alpha + beta."
        if given is None and not hint:
            hint = " Without substeps given, the default substeps=1 applies."
        said, want = _apart(got, expected)
        raise Fail(
            f"{where} your path_length_workspace returned {said}; the tip travels "
            f"{want} units." + hint
        )
    return f"your path_length_workspace is right for all {len(cases)} test paths and substeps."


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


def _reference_tip_length(arm: Arm, path: NDArray, substeps: int = 1) -> float:
    return _tip_length(arm, path, substeps)


def _reference_joint_travel(path: NDArray) -> NDArray:
    return _joint_travel(path)


_PLANNER_HELPERS = {
    "path_length_workspace": _reference_tip_length,
    "path_length_joint": _reference_joint_travel,
}


def _open_room() -> Any:
    """A set-up no obstacle separates, where the descent's smooth path is the shorter."""
    return scenarios().PATH_3


def _walled_in() -> Any:
    """A set-up no planner solves: a post above the base splits the C-space in two."""
    from ..geometry import Circle, Workspace

    ws = Workspace(obstacles=(Circle((50.0, 30.0), 3.0),))
    return scenarios().PATH_1.with_(workspace=ws, start=(20, 40), goal=(80, 40), goal_elbow="down")


def _given_runs(given: Any, sc_mod: Any) -> list[tuple[str, Any]]:
    """(label, scenario) for an instructor's set-ups: a name -> Scenario mapping or a sequence.

    A course set-up is labelled ``scenarios.NAME``; another by its key in a mapping, or by its
    place in a sequence.
    """
    names = {id(v): k for k, v in sc_mod.ALL.items()}
    if isinstance(given, Mapping):
        items = [(f"the set-up {str(key)!r}", sc) for key, sc in given.items()]
    elif isinstance(given, (str, bytes)) or not isinstance(given, Iterable):
        raise TypeError(
            "scenarios must be a sequence of Scenario or a mapping of names to Scenario, got "
            f"{type(given).__name__}"
        )
    else:
        items = [(f"the set-up {k + 1}", sc) for k, sc in enumerate(given)]
    runs = []
    for label, sc in items:
        if not isinstance(sc, sc_mod.Scenario):
            raise TypeError(
                f"scenarios must hold Scenario objects, got {type(sc).__name__} for {label}"
            )
        runs.append((f"scenarios.{names[id(sc)]}" if id(sc) in names else label, sc))
    return runs


@check("better_planner")
def check_better_planner(better_planner: Callable[[Any], Any], scenarios: Any = None) -> str:
    """Check ``better_planner(scenario) -> "descent" | "wavefront" | "neither"``.

    Run ``scenario.descend(cs)`` (gradient descent with the library's defaults) and
    ``wavefront_path(cs, scenario.start_q(), scenario.goal_q())`` (no wrap, corner cutting
    allowed) on ``cs = scenario.cspace()``; of those that reach the goal, the better is the
    one whose tip travels less (:func:`check_path_length_workspace`'s length with
    ``substeps=1``); ``"neither"`` if none does. Judged on ``scenarios`` (default
    ``scenarios.PATH_1`` and ``scenarios.LOCAL_MINIMUM``, as the notebook says) and always
    on two set-ups the notebook does not show (one the descent wins, one neither planner
    solves; one already among ``scenarios`` is not judged twice), so that no constant
    answer passes. Where the answer calls
    ``path_length_workspace`` or ``path_length_joint``, the course's are lent in place of
    the student's own.

    Parameters
    ----------
    better_planner : callable
        The student's function.
    scenarios : sequence of Scenario or mapping of str to Scenario, optional
        An instructor's set-ups (a notebook's ``SETUPS``) in place of ``PATH_1`` and
        ``LOCAL_MINIMUM``; a mapping's keys name them in the messages.

    Returns
    -------
    CheckResult

    Examples
    --------
    >>> def better_planner(scenario):
    ...     return "wavefront"
    >>> check_better_planner(better_planner).state
    'failed'
    >>> from course_lib import scenarios
    >>> mine = {"LOCAL_MINIMUM": scenarios.LOCAL_MINIMUM}  # the wave-front wins there, but
    >>> check_better_planner(better_planner, scenarios=mine).state  # the unseen set-ups stay
    'failed'
    """
    need_function(better_planner, "better_planner")
    return _graded_alone(
        better_planner,
        lambda: _better_planner(better_planner, scenarios),
        {
            "path_length_workspace": check_path_length_workspace,
            "path_length_joint": check_path_length_joint,
        },
    )


def _better_planner(better_planner: Callable[[Any], Any], given: Any) -> str:
    sc_mod = scenarios()
    unseen = [
        ("a set-up the notebook does not show (PATH_3)", _open_room()),
        ("a set-up the notebook does not show (a post splits the C-space)", _walled_in()),
    ]
    if given is None:
        runs = [
            ("scenarios.PATH_1", sc_mod.PATH_1),
            ("scenarios.LOCAL_MINIMUM", sc_mod.LOCAL_MINIMUM),
            *unseen,
        ]
    else:
        runs = _given_runs(given, sc_mod)
        judged = [sc for _, sc in runs]
        runs += [(name, sc) for name, sc in unseen if sc not in judged]
    for name, sc in runs:
        where = f"for {name}"
        value = run(better_planner, "better_planner", where, sc, helpers=_PLANNER_HELPERS)
        if isinstance(value, str):
            value = str.__str__(value)  # a str subclass's own __eq__ plays no part
        if not isinstance(value, str) or value not in ("descent", "wavefront", "neither"):
            raise Fail(
                f"your better_planner returned {show(value)} {where}; expected one of the "
                "strings 'descent', 'wavefront', 'neither'." + returned_none(value)
            )
        expected, why = _planner_verdict(sc)
        if value != expected:
            raise Fail(
                f"{where} your better_planner returned {value!r}; expected {expected!r}: {why}."
            )
    return "your better_planner picks the right planner for " + (
        f"all {len(runs)} set-ups." if len(runs) > 1 else "the set-up."
    )
