"""Checks of notebook 05, local minima: grid_local_minima, find_trap."""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..wavefront import wavefront_path
from .common import MOORE, _as_cells, _frozen, _inputs_kept, check, run, scenarios
from .harness import (
    Fail,
    clean,
    config,
    need_function,
    num,
    returned_none,
    show,
    vec,
)
from .nb04_gradient_descent import _descend_fields


def _grid_minima(pot: NDArray) -> list[tuple[int, int]]:
    from scipy import ndimage

    low = ndimage.minimum_filter(pot, size=3, mode="constant", cval=np.inf)
    return [(int(i), int(j)) for i, j in np.argwhere(np.isfinite(pot) & (pot <= low))]


def _strict_minima(pot: NDArray) -> set[tuple[int, int]]:
    """The cells strictly lower than every in-grid Moore neighbour: the minima without ties."""
    from scipy import ndimage

    ring = np.ones((3, 3), dtype=bool)
    ring[1, 1] = False
    low = ndimage.minimum_filter(pot, footprint=ring, mode="constant", cval=np.inf)
    return {(int(i), int(j)) for i, j in np.argwhere(np.isfinite(pot) & (pot < low))}


def _minima_grids() -> list[tuple[str, NDArray]]:
    n = 24
    x, y = np.meshgrid(np.arange(n), np.arange(n), indexing="ij")
    rng = np.random.default_rng(501)
    bumps = np.zeros((n, n))
    for cx, cy, w, h in zip(
        *rng.uniform(0, n, size=(2, 7)), rng.uniform(2, 5, 7), rng.uniform(-1, 1, 7)
    ):
        bumps += h * np.exp(-((x - cx) ** 2 + (y - cy) ** 2) / (2 * w * w))
    bumps += 0.002 * ((x - 3.3) ** 2 + (y - 17.1) ** 2)
    field = _descend_fields()[0][1]
    pot = field.grid()[0]
    i, j = np.meshgrid(np.arange(6), np.arange(6), indexing="ij")
    crafted = 9.0 + 0.01 * (i + j)
    crafted[1, 1], crafted[2, 2] = 2.0, 3.0  # [2, 2] is lower than its 4 neighbours only
    crafted[1, 2] = crafted[2, 1] = 5.0
    crafted[3:, 3:] = np.inf  # an occupied block
    flat = np.full((5, 7), 4.0) + 0.1 * np.arange(7)
    flat[1:3, 1:3] = 1.0  # a 2 x 2 plateau: all four are minima (ties count)
    flat[4, 6] = flat[3, 6] = 0.5  # two tied minima at the edge
    grids = [
        ("a 6 x 6 test potential with a block of occupied (inf) cells", crafted),
        ("a 5 x 7 test potential with a flat 2 x 2 valley floor", flat),
        ("a smooth 24 x 24 test potential", bumps),
        ("the 36 x 36 field of a wall at alpha = 200° (occupied cells are inf)", pot),
    ]
    # seeded small grids of a few levels (many ties) with occupied cells, 1 x 1 to 5 x 6
    for k in range(6):
        shape = (int(rng.integers(1, 6)), int(rng.integers(1, 7)))
        small = rng.integers(0, 4, shape).astype(float)
        small[rng.random(shape) < 0.2] = np.inf
        grids.append((f"random test grid {k + 1} of shape {shape[0]} x {shape[1]}", small))
    return grids


def _lowest_neighbour(pot: NDArray, i: int, j: int) -> tuple[tuple[int, int], float]:
    best, where = np.inf, (i, j)
    for di, dj in MOORE:
        a, b = i + di, j + dj
        if 0 <= a < pot.shape[0] and 0 <= b < pot.shape[1] and pot[a, b] < best:
            best, where = float(pot[a, b]), (a, b)
    return where, best


@check("grid_local_minima")
@_inputs_kept
def check_grid_local_minima(grid_local_minima: Callable[..., Any]) -> str:
    """Check ``grid_local_minima(potential) -> list of (i, j)``.

    The cells of a sampled potential (shape ``(N, M)``, ``inf`` in occupied cells) whose value
    is finite and no lower than any of their Moore neighbours inside the grid (the grid does
    not wrap). Any order; compared as a set.

    Parameters
    ----------
    grid_local_minima : callable
        The student's function.

    Returns
    -------
    CheckResult

    Examples
    --------
    >>> from scipy import ndimage
    >>> def grid_local_minima(potential):
    ...     low = ndimage.minimum_filter(potential, size=3, mode="constant", cval=np.inf)
    ...     return [tuple(c) for c in np.argwhere(np.isfinite(potential) & (potential <= low))]
    >>> check_grid_local_minima(grid_local_minima).passed
    True
    """
    need_function(grid_local_minima, "grid_local_minima")
    grids = _minima_grids()
    for text, pot in grids:
        where = f"for {text}"
        value = run(grid_local_minima, "grid_local_minima", where, _frozen(pot))
        listed = _as_cells(value, "grid_local_minima", where, "a list of cells (i, j)")
        got = set(listed)
        if len(got) != len(listed):
            twice = next(c for c in listed if listed.count(c) > 1)
            raise Fail(
                f"{where} your grid_local_minima lists cell [{twice[0]}, {twice[1]}] "
                f"{listed.count(twice)} times; list each local minimum once."
            )
        expected = set(_grid_minima(pot))
        extra = sorted(got - expected)
        missing = sorted(expected - got)
        if not extra and not missing:
            continue
        if extra:
            i, j = extra[0]
            if not (0 <= i < pot.shape[0] and 0 <= j < pot.shape[1]):
                why = "it is not a cell of the grid"
            elif not np.isfinite(pot[i, j]):
                why = "it is occupied (potential inf), so it is no minimum"
            else:
                (a, b), low = _lowest_neighbour(pot, i, j)
                kind = "diagonal " if a != i and b != j else ""
                why = (
                    f"its {kind}neighbour [{a}, {b}] is lower "
                    f"({num(low)} < {num(float(pot[i, j]))})"
                    + (": all 8 Moore neighbours count" if kind else "")
                )
            lead = f"cell [{i}, {j}] is in your list, but {why}"
        else:
            i, j = missing[0]
            (a, b), low = _lowest_neighbour(pot, i, j)
            edge = i in (0, pot.shape[0] - 1) or j in (0, pot.shape[1] - 1)
            tie = (
                " It ties with that neighbour, and ties count: a minimum is no higher than "
                "its neighbours."
                if low == pot[i, j] and got == _strict_minima(pot)
                else ""
            )
            lead = (
                f"cell [{i}, {j}] (value {num(float(pot[i, j]))}) is a local minimum, no "
                f"neighbour is lower (the lowest is {num(low)}), but it is not in your list"
                + ("; the grid does not wrap, so an edge cell has fewer neighbours" if edge else "")
            )
        raise Fail(
            f"{where}, {lead} ({len(got)} cells listed, {len(expected)} expected)."
            + ("" if extra else tie)
        )
    return f"your grid_local_minima finds exactly the local minima of all {len(grids)} test grids."


def _rebuilt(value: Any) -> Any:
    """A course value rebuilt from its stored fields as the exact course type, numbers and
    strings as exact built-ins, so that a subclass's overridden methods (a ``descend`` that
    lies, an ``__eq__`` that is always true) play no part in the verdict.

    >>> from course_lib import scenarios
    >>> class Lying(type(scenarios.PATH_1)):
    ...     def descend(self, *args, **kwargs):
    ...         return None
    >>> sc = _rebuilt(Lying(**vars(scenarios.PATH_1)))
    >>> type(sc).__name__, sc == scenarios.PATH_1
    ('Scenario', True)
    """
    from ..geometry import Circle, Rectangle, Workspace
    from ..kinematics import Arm

    for cls in (scenarios().Scenario, Arm, Workspace, Circle, Rectangle):
        if isinstance(value, cls):
            stored = object.__getattribute__(value, "__dict__")
            fields = [f.name for f in dataclasses.fields(cls) if f.init]
            return cls(**{name: _rebuilt(stored[name]) for name in fields})
    if isinstance(value, (tuple, list)):
        return tuple(_rebuilt(v) for v in value)
    if isinstance(value, str):
        return str.__str__(value)
    if isinstance(value, (bool, np.bool_)):
        return bool(value) if isinstance(value, np.bool_) else value is True
    if isinstance(value, (int, np.integer)):
        return int(value) if isinstance(value, np.integer) else int.__int__(value)
    if isinstance(value, (float, np.floating)):
        return float.__float__(value)
    return value


#: Scenario fields that tune the planner without changing the task.
_TUNING = ("zeta", "eta", "rho0", "step", "resolution_deg", "aggregate")
#: How far (workspace units) a point or a length must move to make a different task.
_MOVE = 0.5


def _task_changes(sc: Any, given: Any) -> list[str]:
    """What in arm, start, goal and elbows differs from ``given`` by a real amount."""
    out = []
    for name in ("start", "goal"):
        if math.dist(getattr(sc, name), getattr(given, name)) >= _MOVE:
            out.append(name)
    a, b = sc.arm, given.arm
    if max(abs(a.l1 - b.l1), abs(a.l2 - b.l2), math.dist(a.base, b.base)) >= _MOVE:
        out.append("arm")
    for name in ("start_elbow", "goal_elbow"):
        if getattr(sc, name) != getattr(given, name):
            out.append(name)
    return out


@check("find_trap")
def check_find_trap(
    find_trap: Callable[[], Any], scenario: Any = None, workspace: Any = None
) -> str:
    """Check ``find_trap() -> Scenario``: a set-up of one's own that traps gradient descent.

    The scenario must keep the workspace (default ``scenarios.DEFAULT.workspace``), set a
    different task from ``scenario`` (default ``scenarios.LOCAL_MINIMUM``): a start or goal
    moved, or an arm changed, by at least 0.5 units, or another elbow; changing only gains,
    the step, the grid or the aggregate, or moving a point by a rounding error, does not
    count. Start and goal must be free, gradient descent from the start must end
    ``"local_minimum"``, and the wave-front must still find a path.

    Parameters
    ----------
    find_trap : callable
        The student's function, called with no arguments.
    scenario : Scenario, optional
        The trap the course shows (default ``scenarios.LOCAL_MINIMUM``).
    workspace : Workspace, optional
        The workspace to keep (default ``scenarios.DEFAULT.workspace``).

    Returns
    -------
    CheckResult

    Examples
    --------
    >>> from course_lib import scenarios
    >>> check_find_trap(lambda: scenarios.LOCAL_MINIMUM.with_(eta=0.02)).message[:40]
    'Your scenario is scenarios.LOCAL_MINIMUM'
    """
    need_function(find_trap, "find_trap")
    sc_mod = scenarios()
    given = sc_mod.LOCAL_MINIMUM if scenario is None else scenario
    ws = sc_mod.DEFAULT.workspace if workspace is None else workspace
    named = "scenarios.LOCAL_MINIMUM" if scenario is None else "the set-up you were given"
    sc = run(find_trap, "find_trap", "when called")
    if not isinstance(sc, sc_mod.Scenario):
        raise Fail(
            f"your find_trap returned {show(sc)}; expected a Scenario, e.g. "
            "scenarios.DEFAULT.with_(start=..., goal=...)." + returned_none(sc)
        )
    try:
        sc = _rebuilt(sc)  # judged by its fields only: a subclass's own methods do not count
    except (TypeError, ValueError, KeyError) as exc:
        raise Fail(
            f"your find_trap returned a Scenario that cannot be rebuilt from its fields "
            f"({clean(str(exc), 100)}); return a plain Scenario, e.g. from "
            "scenarios.DEFAULT.with_(...)."
        ) from None
    if sc.workspace != ws:
        kept = (
            "the course's (scenarios.DEFAULT.workspace)"
            if workspace is None
            else f"the one you were given ({clean(repr(ws), 200)})"
        )
        raise Fail(
            f"your scenario changes the workspace; keep {kept} and change the arm, the start, "
            "the goal or an elbow."
        )
    if not _task_changes(sc, given):
        tuned = [name for name in _TUNING if getattr(sc, name) != getattr(given, name)]
        moved = [
            name for name in ("start", "goal") if getattr(sc, name) != getattr(given, name)
        ] + (["arm"] if sc.arm != given.arm else [])
        if tuned:
            what = ", ".join(tuned)
            raise Fail(
                f"your scenario is {named} with only {what} changed: that "
                "tunes the planner on the same task. Set a task of your own: change the arm, "
                "the start, the goal or an elbow."
            )
        if moved:
            raise Fail(
                f"your scenario moves the {' and '.join(moved)} of {named} by "
                f"less than {_MOVE:g} units, which is the same task; a trap of your own "
                "needs a real change of the arm, the start, the goal or an elbow."
            )
        raise Fail(f"that is {named} itself; find a trap of your own.")
    if sc.resolution_deg < 0.5:
        raise Fail(
            f"your scenario's resolution_deg = {sc.resolution_deg:g} makes a very large grid; "
            "use 0.5 or coarser so the check runs quickly."
        )
    try:
        start, goal = sc.start_q(), sc.goal_q()
    except ValueError as exc:
        raise Fail(
            f"your scenario's start or goal cannot be reached by its arm: {clean(str(exc))}."
        ) from None
    cs = sc.cspace()
    for name, q, p in (("start", start, sc.start), ("goal", goal, sc.goal)):
        if not cs.is_free(q):
            raise Fail(
                f"your scenario's {name} {vec(p)} puts the arm in collision at {config(q)}; "
                "pick a free configuration."
            )
    result = sc.descend(cs)
    if result.status != "local_minimum":
        raise Fail(
            f"gradient descent from your start {vec(sc.start)} to your goal {vec(sc.goal)} "
            f"ends {result.status!r} after {result.iterations} steps; a trap ends "
            "'local_minimum'."
        )
    wave = wavefront_path(cs, start, goal)
    if not wave.reached:
        raise Fail(
            "descent gets stuck, but no path joins your start and goal at all (the wave-front "
            "finds none); a trap is a set-up where a path exists and descent still misses it."
        )
    return (
        f"your scenario traps gradient descent: it stops in a local minimum at "
        f"{config(result.path[-1])} after "
        f"{result.iterations} steps, although the wave-front finds a path of "
        f"{wave.iterations} steps."
    )
