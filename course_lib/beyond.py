"""The measurements of notebook 08 as functions, so its tables are one call each.

* :func:`length_table`: joint-space length and tip travel of descent, the plain wave and the
  weighted wave, each as planned and shortened, on the course's set-ups or a notebook's.
* :func:`growth_table`: cells, memory and build time of the C-space against resolution, for
  two and three joints.
* :func:`roadmap_table`: the roadmap's success over seeds, its path lengths before and after
  shortening, and its time, on the two- and three-link arms.
* :func:`format_table`: any of them as aligned text.

Every planned path is re-checked densely (``first_collision`` or the any-arm dense check);
the rows say so. Maths only: nothing here draws.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Iterable, Mapping, Sequence
from functools import partial
from typing import Any

import numpy as np

from . import scenarios
from ._validate import function, integer
from .arm3 import ARM3, GOAL3, START3, build_cspace3
from .cspace import build_cspace
from .paths import collision_test, dense_first_collision, joint_length, shortcut, tip_travel
from .result import PlanResult
from .roadmap import build_roadmap
from .wavefront import first_collision, wavefront_path
from .weighted import weighted_wavefront_path

__all__ = [
    "SETUPS",
    "GRID_PLANNERS",
    "length_table",
    "growth_table",
    "roadmap_table",
    "format_table",
    "best_time",
    "LENGTH_COLUMNS",
    "GROWTH_COLUMNS",
    "ROADMAP_COLUMNS",
]

#: The set-ups of the comparison: the three of the course notes and the trapped one.
SETUPS: tuple[str, ...] = ("PATH_1", "PATH_2", "PATH_3", "LOCAL_MINIMUM")

Row = dict[str, Any]

#: What :func:`length_table` and :func:`roadmap_table` compare: names of the course's
#: set-ups (keys of ``scenarios.ALL``) and Scenario objects, or a mapping name -> Scenario.
Setups = Iterable[str | scenarios.Scenario] | Mapping[str, scenarios.Scenario]

_SETUPS_RULE = (
    "setups must be names of the course's set-ups (keys of scenarios.ALL) or Scenario "
    "objects, or a mapping of names to Scenario objects"
)


def _course_name(s: scenarios.Scenario) -> str | None:
    """The course's name of a set-up equal to ``s`` (``PATH_1`` before its alias ``DEFAULT``)."""
    for name in (*SETUPS, *scenarios.ALL):
        if scenarios.ALL[name] == s:
            return name
    return None


def _named_setups(setups: Setups) -> list[tuple[str, scenarios.Scenario]]:
    """``setups`` as ``(name, Scenario)`` pairs, the names the tables print.

    A name is looked up in ``scenarios.ALL``; a Scenario is named by the course's name of an
    equal set-up, else ``"set-up k"`` (``k`` its place, from 1); a mapping's keys are its
    names.

    Parameters
    ----------
    setups : iterable of str or Scenario, or mapping of str to Scenario
        What to compare, in order.

    Returns
    -------
    list of (str, Scenario)

    Raises
    ------
    TypeError
        For ``setups`` that is a single string or not iterable, an item that is neither a
        name nor a Scenario, a mapping key that is not a string or a value that is not a
        Scenario.
    ValueError
        For a name that is not one of the course's set-ups.

    Examples
    --------
    >>> from course_lib import Arm
    >>> mine = scenarios.PATH_1.with_(arm=Arm(38, 32, base=(50, 10)))
    >>> [name for name, _ in _named_setups([scenarios.PATH_1, "PATH_2", mine])]
    ['PATH_1', 'PATH_2', 'set-up 3']
    >>> [name for name, _ in _named_setups({"mine": mine})]
    ['mine']
    >>> _named_setups(["PATH_9"])  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    ValueError: setups must be names of the course's set-ups ...; 'PATH_9' is not one of [...]
    """
    if isinstance(setups, Mapping):
        out = []
        for key, s in setups.items():
            if not isinstance(key, str) or not isinstance(s, scenarios.Scenario):
                raise TypeError(
                    f"{_SETUPS_RULE}; got {type(key).__name__} {key!r} -> {type(s).__name__}"
                )
            out.append((key, s))
        return out
    if isinstance(setups, (str, bytes)) or not isinstance(setups, Iterable):
        raise TypeError(f"{_SETUPS_RULE}; got {type(setups).__name__} {setups!r}")
    out = []
    for k, item in enumerate(setups):
        if isinstance(item, scenarios.Scenario):
            out.append((_course_name(item) or f"set-up {k + 1}", item))
        elif isinstance(item, str):
            if item not in scenarios.ALL:
                raise ValueError(f"{_SETUPS_RULE}; {item!r} is not one of {sorted(scenarios.ALL)}")
            out.append((item, scenarios.ALL[item]))
        else:
            raise TypeError(f"{_SETUPS_RULE}; got {type(item).__name__} {item!r}")
    return out


#: Columns of :func:`length_table` for :func:`format_table`: (key, heading, format).
LENGTH_COLUMNS: tuple[tuple[str, str, str], ...] = (
    ("setup", "set-up", "s"),
    ("planner", "planner", "s"),
    ("status", "status", "s"),
    ("joint_deg", "joint (deg)", ".1f"),
    ("joint_deg_short", "shortened", ".1f"),
    ("tip", "tip (units)", ".1f"),
    ("tip_short", "shortened", ".1f"),
    ("clear", "dense check clear", ""),
)

#: Columns of :func:`growth_table`.
GROWTH_COLUMNS: tuple[tuple[str, str, str], ...] = (
    ("joints", "joints", "d"),
    ("resolution_deg", "grid (deg)", "g"),
    ("cells", "cells", ",d"),
    ("mib", "MiB", ".2f"),
    ("build_ms", "build (ms)", ".1f"),
)

#: Columns of :func:`roadmap_table`.
ROADMAP_COLUMNS: tuple[tuple[str, str, str], ...] = (
    ("setup", "set-up", "s"),
    ("joints", "joints", "d"),
    ("reached", "reached /20", "d"),
    ("joint_deg", "joint (deg)", ".1f"),
    ("joint_deg_short", "shortened", ".1f"),
    ("tip", "tip (units)", ".1f"),
    ("tip_short", "shortened", ".1f"),
    ("ms", "time (ms)", ".0f"),
    ("all_clear", "all clear", ""),
)


def _plain(s: scenarios.Scenario) -> PlanResult:
    return wavefront_path(s.cspace(), s.start_q(), s.goal_q())


def _weighted(s: scenarios.Scenario) -> PlanResult:
    return weighted_wavefront_path(s.cspace(), s.start_q(), s.goal_q())


#: The grid planners by name: each takes a Scenario and returns a PlanResult.
GRID_PLANNERS: dict[str, Callable[[scenarios.Scenario], PlanResult]] = {
    "descent": lambda s: s.descend(s.cspace()),
    "wave": _plain,
    "weighted wave": _weighted,
}


def best_time(fn: Callable[[], object], repeat: int = 3) -> float:
    """The shortest of ``repeat`` wall times of ``fn()``, seconds.

    Parameters
    ----------
    fn : callable
        Called with no argument, ``repeat`` times; what it returns is dropped.
    repeat : int
        How many times to time it, at least 1.

    Returns
    -------
    float
        The shortest wall time, seconds.

    Raises
    ------
    TypeError
        For an ``fn`` that cannot be called, a ``repeat`` that is not an int (a bool is not).
    ValueError
        For ``repeat < 1``.

    Examples
    --------
    >>> best_time(lambda: sum(range(10))) >= 0
    True
    >>> best_time(lambda: None, repeat=True)
    Traceback (most recent call last):
    ...
    TypeError: repeat must be an integer >= 1, got bool True
    """
    function("fn", fn, "a function of no argument")
    repeat = integer("repeat", repeat, low=1)
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return min(times)


def length_table(setups: Setups = SETUPS) -> list[Row]:
    """Joint length and tip travel of every grid planner, as planned and shortened.

    Each row: ``setup``, ``planner``, ``status``, ``joint_deg`` and ``tip`` (workspace
    units) of the planned path, ``joint_deg_short`` and ``tip_short`` after
    :func:`~course_lib.paths.shortcut` with the dense ``first_collision``, and ``clear``:
    whether the planned path passes the dense check. A path that did not reach the goal
    (descent trapped) is not shortened (its ``*_short`` are NaN).

    Parameters
    ----------
    setups : iterable of str or Scenario, or mapping of str to Scenario
        The set-ups (default the course's four, :data:`SETUPS`): a notebook passes its
        own. A name is one of ``scenarios.ALL``; a Scenario is named as the course's equal
        set-up, else ``"set-up k"`` (``k`` its place, from 1); a mapping's keys name its.

    Returns
    -------
    list of dict
        One row per set-up and planner, in that order.

    Examples
    --------
    >>> rows = length_table(["PATH_1"])
    >>> [r["planner"] for r in rows]
    ['descent', 'wave', 'weighted wave']
    >>> all(r["joint_deg_short"] <= r["joint_deg"] for r in rows)
    True
    >>> [r["setup"] for r in length_table({"mine": scenarios.PATH_3})][:1]
    ['mine']
    """
    rows = []
    for name, s in _named_setups(setups):
        check = partial(first_collision, s.arm, s.workspace)
        for planner, plan in GRID_PLANNERS.items():
            r = plan(s)
            row: Row = {
                "setup": name,
                "planner": planner,
                "status": r.status,
                "joint_deg": math.degrees(joint_length(r.path)),
                "tip": tip_travel(s.arm, r.path),
                "clear": check(r.path) is None,
                "joint_deg_short": math.nan,
                "tip_short": math.nan,
            }
            if r.reached:
                short = shortcut(r.path, check)
                row["joint_deg_short"] = math.degrees(joint_length(short))
                row["tip_short"] = tip_travel(s.arm, short)
            rows.append(row)
    return rows


def growth_table(
    resolutions2: Sequence[float] = (10, 5, 4, 2, 1),
    resolutions3: Sequence[float] = (10, 5, 4),
    repeat: int = 3,
) -> list[Row]:
    """Cells, occupancy memory and build time of the C-space for two and three joints.

    Each row: ``joints``, ``resolution_deg``, ``cells``, ``mib`` (the occupancy grid, one
    byte a cell) and ``build_ms`` (best of ``repeat``), for ``PATH_1``'s arm and for
    :data:`~course_lib.arm3.ARM3`, both in the course's room.

    Examples
    --------
    >>> [(r["joints"], r["cells"]) for r in growth_table([10], [10], repeat=1)]
    [(2, 1296), (3, 46656)]
    """
    rows = []
    s = scenarios.PATH_1
    for joints, resolutions, build in (
        (2, resolutions2, lambda r: build_cspace(s.arm, s.workspace, r)),
        (3, resolutions3, lambda r: build_cspace3(ARM3, s.workspace, r)),
    ):
        for res in resolutions:
            cs = build(res)
            rows.append(
                {
                    "joints": joints,
                    "resolution_deg": float(res),
                    "cells": int(cs.occupied.size),
                    "mib": cs.occupied.nbytes / 2**20,
                    "build_ms": 1000 * best_time(partial(build, res), repeat),
                }
            )
    return rows


def roadmap_table(
    setups: Setups = SETUPS,
    seeds: int = 20,
    samples2: int = 200,
    samples3: int = 300,
) -> list[Row]:
    """The roadmap over ``seeds`` seeds on each two-link set-up and on the three-link task.

    Each row: ``setup``, ``joints``, ``samples``, ``reached`` (seeds out of ``seeds``),
    ``joint_deg`` and ``joint_deg_short`` (mean over the seeds that reached, before and
    after shortening), ``tip`` and ``tip_short`` likewise, ``ms`` (median build plus
    query time) and ``all_clear``: every reported path passed the dense re-check. The
    three-link task's row, ``"3-link"``, comes last.

    Parameters
    ----------
    setups : iterable of str or Scenario, or mapping of str to Scenario
        The two-link set-ups, named as in :func:`length_table` (default the course's
        four, :data:`SETUPS`): a notebook passes its own.
    seeds : int
        Roadmaps per set-up, seeds ``0`` to ``seeds - 1``.
    samples2, samples3 : int
        Samples of the two- and the three-link roadmaps.

    Returns
    -------
    list of dict

    Examples
    --------
    >>> row = roadmap_table(["PATH_1"], seeds=2)[0]
    >>> row["reached"], row["all_clear"]
    (2, True)
    >>> [r["setup"] for r in roadmap_table([scenarios.PATH_1], seeds=1)]
    ['PATH_1', '3-link']
    """
    tasks = []
    for name, s in _named_setups(setups):
        check = partial(first_collision, s.arm, s.workspace)
        tasks.append((name, s.arm, s.workspace, s.start_q(), s.goal_q(), samples2, check))
    test3 = collision_test(ARM3, scenarios.WORKSPACE)
    check3 = partial(dense_first_collision, test3)
    tasks.append(("3-link", ARM3, scenarios.WORKSPACE, START3, GOAL3, samples3, check3))
    rows = []
    for name, arm, ws, start, goal, samples, check in tasks:
        test = collision_test(arm, ws)
        ndim = len(start)
        lengths, times, clear = [], [], True
        for seed in range(seeds):
            t0 = time.perf_counter()
            r = build_roadmap(test, ndim, samples=samples, seed=seed).query(start, goal)
            times.append(time.perf_counter() - t0)
            if r.reached:
                clear &= check(r.path) is None
                short = shortcut(r.path, check)
                lengths.append(
                    (
                        joint_length(r.path),
                        joint_length(short),
                        tip_travel(arm, r.path),
                        tip_travel(arm, short),
                    )
                )
        mean = np.degrees(np.mean(lengths, axis=0)[:2]) if lengths else [math.nan] * 2
        tips = np.mean(lengths, axis=0)[2:] if lengths else [math.nan] * 2
        rows.append(
            {
                "setup": name,
                "joints": ndim,
                "samples": samples,
                "reached": len(lengths),
                "seeds": seeds,
                "joint_deg": float(mean[0]),
                "joint_deg_short": float(mean[1]),
                "tip": float(tips[0]),
                "tip_short": float(tips[1]),
                "ms": 1000 * float(np.median(times)),
                "all_clear": bool(clear),
            }
        )
    return rows


def format_table(rows: Sequence[Row], columns: Sequence[tuple[str, str, str]]) -> str:
    """Rows as aligned text: ``columns`` are ``(key, heading, format)`` triples.

    Examples
    --------
    >>> print(format_table([{"a": 1.234, "b": "x"}], [("b", "name", "s"), ("a", "value", ".1f")]))
    name  value
    x       1.2
    """
    cells = [[h for _, h, _ in columns]]
    for r in rows:
        cells.append([format(r[k], f) for k, _, f in columns])
    widths = [max(len(c[i]) for c in cells) for i in range(len(columns))]
    lines = []
    for c in cells:
        parts = [
            c[i].ljust(widths[i]) if columns[i][2] == "s" else c[i].rjust(widths[i])
            for i in range(len(columns))
        ]
        lines.append("  ".join(parts).rstrip())
    return "\n".join(lines)
