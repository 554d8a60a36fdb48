"""The differential oracles of the mutation tool: one per exercise, independent of its check.

Each oracle is a seeded input set drawn from the domain the exercise's text defines (random
inputs, exact boundary cases, degenerate ones, documented defaults left out) and a rule
saying whether two answers agree. The runner calls the model answer and a mutant on every
input (each call gets fresh copies of the arrays, and an input changed in place counts as a
different answer); the first input on which they disagree tells the mutant apart. The
checks' own cases are never used here.

Where the exercise allows several right answers (any descent path down the wave, any trap)
the oracle judges the mutant by the exercise's properties instead of by equality.

Examples
--------
>>> oracle = ORACLES["attractive_force"]
>>> cases = oracle.cases(np.random.default_rng(0), 1.0)
>>> len(cases) > 100
True
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from course_lib import scenarios
from course_lib.geometry import Circle, Rectangle, Workspace
from course_lib.kinematics import Arm

__all__ = ["Case", "Oracle", "ORACLES", "same"]

TWO_PI = 2 * math.pi


@dataclass
class Case:
    """One input: positional and keyword arguments."""

    args: tuple
    kwargs: dict = field(default_factory=dict)


@dataclass
class Oracle:
    """An exercise's input set (``cases(rng, scale)``) and its agreement rule.

    ``agree(model_answer, mutant_answer, case)`` is True when the mutant's answer is as right
    as the model's there; by default :func:`same` (equal to rounding).
    """

    cases: Callable[[np.random.Generator, float], list[Case]]
    agree: Callable[[Any, Any, Case], bool] | None = None


def _plain(x: Any) -> Any:
    if isinstance(x, (bool, np.bool_)):
        return bool(x)
    if isinstance(x, (int, np.integer)) and not isinstance(x, bool):
        return int(x)
    if isinstance(x, (float, np.floating)):
        return float(x)
    return x


def same(a: Any, b: Any) -> bool:
    """True when two answers are equal to rounding (lists, tuples and arrays alike).

    >>> same([(1, 2)], np.array([[1, 2]])), same(True, 1), same(0.1 + 0.2, 0.3)
    (True, False, True)
    """
    a, b = _plain(a), _plain(b)
    if isinstance(a, bool) or isinstance(b, bool):
        return type(a) is type(b) and a == b
    if a is None or b is None or isinstance(a, str) or isinstance(b, str):
        return type(a) is type(b) and a == b
    if isinstance(a, (int, float)) and isinstance(b, (int, float)):
        if math.isnan(a) or math.isnan(b):
            return math.isnan(a) and math.isnan(b)
        return a == b or math.isclose(a, b, rel_tol=1e-9, abs_tol=1e-12)
    if isinstance(a, (list, tuple, np.ndarray)) and isinstance(b, (list, tuple, np.ndarray)):
        try:
            x, y = np.asarray(a), np.asarray(b)
        except ValueError:
            x = y = None
        if x is not None and x.dtype != object and y.dtype != object:
            if x.shape != y.shape or (x.dtype == bool) != (y.dtype == bool):
                return False
            if x.size == 0:
                return True
            if x.dtype.kind in "biuf" and y.dtype.kind in "biuf":
                return bool(np.allclose(x, y, rtol=1e-9, atol=1e-12, equal_nan=True))
            return bool(np.array_equal(x, y))
        return len(a) == len(b) and all(same(u, v) for u, v in zip(a, b))
    return False


def _arm(rng: np.random.Generator) -> Arm:
    l1, l2 = rng.integers(5, 60, 2)
    if rng.random() < 0.2:
        l2 = l1
    return Arm(float(l1), float(l2), base=tuple(float(v) for v in rng.integers(0, 100, 2)))


def _n(k: int, scale: float) -> int:
    return max(4, int(k * scale))


# ------------------------------------------------------------------------------------ 01


def _forward(rng: np.random.Generator, scale: float) -> list[Case]:
    out = []
    for _ in range(_n(300, scale)):
        m = int(rng.integers(1, 6))
        a = rng.uniform(-TWO_PI, TWO_PI, m)
        b = rng.uniform(-TWO_PI, TWO_PI, m)
        if rng.random() < 0.3:
            a[0], b[0] = rng.choice([0.0, math.pi / 2, math.pi, -math.pi / 2], 2)
        out.append(Case((_arm(rng), a, b)))
    return out


def _reachable(rng: np.random.Generator, scale: float) -> list[Case]:
    out = []
    for _ in range(_n(250, scale)):
        arm = _arm(rng)
        (xb, yb), lo, hi = arm.base, abs(arm.l1 - arm.l2), arm.l1 + arm.l2
        for r in (hi, lo, hi + 1, lo - 1, (lo + hi) / 2, hi - 1e-9, lo + 1e-9, 0.0):
            if r < 0:
                continue
            sx, sy = rng.choice([(1, 0), (-1, 0), (0, 1), (0, -1)])
            out.append(Case((arm, xb + sx * r, yb + sy * r)))
        theta, r = rng.uniform(0, TWO_PI), rng.uniform(0, hi * 1.3)
        out.append(Case((arm, xb + r * math.cos(theta), yb + r * math.sin(theta))))
    return out


def _ik_up(rng: np.random.Generator, scale: float) -> list[Case]:
    out = []
    for _ in range(_n(400, scale)):
        arm = _arm(rng)
        (xb, yb), lo, hi = arm.base, abs(arm.l1 - arm.l2), arm.l1 + arm.l2
        theta = rng.uniform(-math.pi, math.pi)
        r = float(rng.choice([hi, max(lo, 1e-3), rng.uniform(max(lo, 1e-3), hi)]))
        out.append(Case((arm, xb + r * math.cos(theta), yb + r * math.sin(theta))))
    return out


def _angles_agree(model: Any, got: Any, case: Case) -> bool:
    try:
        a = np.asarray(model, dtype=float)
        b = np.asarray(got, dtype=float)
    except (TypeError, ValueError):
        return False
    if a.shape != b.shape or b.shape != (2,) or not np.all(np.isfinite(b)):
        return False
    return bool(np.all(np.abs((b - a + math.pi) % TWO_PI - math.pi) < 1e-7))


# ------------------------------------------------------------------------------------ 02


def _segment_hits_circle(rng: np.random.Generator, scale: float) -> list[Case]:
    out = []
    for _ in range(_n(500, scale)):
        p = rng.integers(-10, 11, 2).astype(float)
        q = rng.integers(-10, 11, 2).astype(float)
        if np.array_equal(p, q):
            q = q + 1.0
        c = rng.integers(-12, 13, 2).astype(float)
        r = float(rng.integers(1, 8))
        out.append(Case((p, q, c, r)))
        # tangency, and each end exactly on the circle (integer geometry, exact)
        x0, x1 = sorted(rng.integers(-10, 11, 2))
        x1 = x1 + (x0 == x1)
        y, r = float(rng.integers(-5, 6)), float(rng.integers(1, 5))
        for cx in (float(rng.integers(x0, x1 + 1)), x0 - r, x1 + r, x0 - r - 1, x1 + r + 1):
            for sign in (1, -1):
                for dr in (0.0, 1.0, -1.0):
                    p, q = np.array([x0, y], float), np.array([x1, y], float)
                    if rng.random() < 0.5:
                        p, q = q, p
                    out.append(Case((p, q, np.array([cx, y + sign * (r + dr)]), r)))
            out.append(Case((p, q, np.array([cx, y]), r)))
    return out


def _arm_collides(rng: np.random.Generator, scale: float) -> list[Case]:
    spaces = [
        scenarios.WORKSPACE,
        Workspace(obstacles=[Rectangle(20, 60, 40, 55)]),
        Workspace(bounds=(10, 90, 0, 80), obstacles=[Circle((70, 50), 10), Circle((30, 30), 5)]),
        Workspace(),
    ]
    out = []
    for _ in range(_n(600, scale)):
        arm = Arm(*(float(v) for v in rng.integers(15, 50, 2)), base=(50.0, 10.0))
        a, b = rng.uniform(0, TWO_PI, 2)
        out.append(Case((arm, spaces[int(rng.integers(len(spaces)))], float(a), float(b))))
    return out


def _coarse_cspace(rng: np.random.Generator, scale: float) -> list[Case]:
    arms = [Arm(35, 35, base=(50, 10)), Arm(40, 25, base=(50, 10))]
    spaces = [scenarios.WORKSPACE, Workspace(obstacles=[Rectangle(20, 60, 40, 55)])]
    out = []
    for res in (30.0, 45.0, 60.0, 24.0, 40.0):
        for arm, ws in zip(arms, spaces):
            out.append(Case((arm, ws, res)))
    return out[: max(3, int(len(out) * min(scale, 1.0)))]


# ------------------------------------------------------------------------------------ 03


def _attractive(rng: np.random.Generator, scale: float) -> list[Case]:
    out = []
    for _ in range(_n(500, scale)):
        q, goal = rng.uniform(-TWO_PI, TWO_PI, (2, 2))
        zeta = float(rng.choice([rng.uniform(0.1, 5), 1.0, 2.0, 0.5]))
        out.append(Case((q, goal, zeta)))
    return out


def _repulsive(rng: np.random.Generator, scale: float) -> list[Case]:
    out = []
    for _ in range(_n(500, scale)):
        qk = rng.uniform(-3, 3, 2)
        rho0 = float(rng.uniform(0.1, 1.5))
        eta = float(rng.uniform(0.001, 2.0))
        d = rng.normal(size=2)
        d /= np.hypot(*d)
        for rho in (rng.uniform(0.05, 1.0) * rho0, rng.uniform(1.0, 2.0) * rho0):
            out.append(Case((qk + rho * d, qk.copy(), eta, rho0)))
        # exactly at rho0 (an axis step and a 3-4-5 step are exact)
        k = float(rng.integers(1, 4))
        for step, r0 in (((k / 4, 0.0), k / 4), ((0.0, -k / 4), k / 4), ((0.3 * k, 0.4 * k), None)):
            s = np.array(step)
            r0 = float(np.linalg.norm(s)) if r0 is None else r0
            out.append(Case((qk + s, qk.copy(), eta, r0)))
    return out


# ------------------------------------------------------------------------------------ 04


def _descent_step(rng: np.random.Generator, scale: float) -> list[Case]:
    out = []
    for _ in range(_n(500, scale)):
        step = float(rng.uniform(0.001, 0.5))
        if rng.random() < 0.5:
            q, f = rng.uniform(-3, 3, 2), rng.normal(size=2) * rng.choice([1e-3, 1, 50])
            if rng.random() < 0.2:
                f = np.zeros(2)
        else:
            m = int(rng.integers(1, 6))
            q, f = rng.uniform(-3, 3, (m, 2)), rng.normal(size=(m, 2))
            f[rng.random(m) < 0.3] = 0.0
        out.append(Case((q, f, step)))
    return out


def _local_min(rng: np.random.Generator, scale: float) -> list[Case]:
    out = []
    for _ in range(_n(300, scale)):
        pass_args = int(rng.integers(0, 4))  # 0: defaults, 1: window, 2: both, 3: keywords
        window = int(rng.integers(1, 25)) if pass_args else 10
        progress = float(rng.choice([0.1, 0.25, 0.5, 0.3])) if pass_args >= 2 else 0.3
        step = float(rng.choice([0.5, 0.25, 1.0, 0.125]))
        m = int(rng.choice([window - 1, window, window + 1, window + 2, 2 * window + 3]))
        m = max(m, 0)
        path = np.cumsum(rng.normal(scale=step, size=(m + 1, 2)), axis=0)
        # the net move of the last window steps: below, at or above the threshold
        if m >= window:
            net = progress * window * step * float(rng.choice([0.5, 1.0, 1.0, 1.5]))
            path[-1] = path[-1 - window] + np.array([net, 0.0])
        if pass_args == 0:
            out.append(Case((path, step)))
        elif pass_args == 1:
            out.append(Case((path, step, window)))
        elif pass_args == 2:
            out.append(Case((path, step, window, progress)))
        else:
            out.append(Case((path, step), {"min_progress": progress, "window": window}))
    return out


class _FakeCSpace:
    def __init__(self, blocked: Callable[[np.ndarray], bool]) -> None:
        self._blocked = blocked

    def is_free(self, q: Any) -> np.bool_:
        return np.bool_(not self._blocked(np.asarray(q, dtype=float)))


class _FakeField:
    """A field with the three things a descent uses: goal, force(q), cspace.is_free(q)."""

    def __init__(self, goal: Any, force: Callable, blocked: Callable) -> None:
        self.goal = np.asarray(goal, dtype=float)
        self._force = force
        self.cspace = _FakeCSpace(blocked)

    def force(self, q: Any) -> np.ndarray:
        return np.asarray(self._force(np.asarray(q, dtype=float)), dtype=float)


def _descend(rng: np.random.Generator, scale: float) -> list[Case]:
    out = []
    for scenario in (scenarios.PATH_1, scenarios.LOCAL_MINIMUM, scenarios.PATH_3):
        fld = scenario.field()
        for iters in (0, 1, 7, 400):
            out.append(Case((fld, scenario.start_q(), scenario.step, iters)))
    for _ in range(_n(150, scale)):
        goal = rng.integers(-4, 5, 2) * 0.25
        step = float(rng.choice([0.25, 0.5, 0.125]))
        kind = int(rng.integers(0, 4))
        disc = rng.uniform(-2, 2, 2), float(rng.uniform(0.2, 0.8))
        plateau = rng.uniform(-2, 2, 2), float(rng.uniform(0.3, 1.0))

        def force(q, goal=goal, kind=kind, plateau=plateau):
            if kind == 1 and np.max(np.abs(q - plateau[0])) < plateau[1]:
                return np.zeros(2)  # exactly zero: stop without stepping
            if kind == 2:  # a basin that is not the goal: the descent stalls there
                return plateau[0] - q
            return goal - q

        def blocked(q, disc=disc, kind=kind):
            return kind == 3 and float(np.hypot(*(q - disc[0]))) <= disc[1]

        start = rng.integers(-12, 13, 2) * 0.25
        if rng.random() < 0.2:  # exactly one step from the goal, along an axis
            start = goal + np.array([step, 0.0])
        iters = int(rng.choice([0, 1, 3, 50, 200]))
        out.append(Case((_FakeField(goal, force, blocked), start, step, iters)))
    return out


def _descend_agree(model: Any, got: Any, case: Case) -> bool:
    if not isinstance(got, tuple) or len(got) != 2 or type(got[0]) is not str:
        return False
    return model[0] == got[0] and same(model[1], got[1])


# ------------------------------------------------------------------------------------ 05


def _grid_local_minima(rng: np.random.Generator, scale: float) -> list[Case]:
    out = []
    for _ in range(_n(500, scale)):
        n, m = (int(v) for v in rng.integers(1, 7, 2))
        grid = rng.integers(0, 4, (n, m)).astype(float)
        if rng.random() < 0.5:
            grid += rng.random((n, m)) * rng.choice([0, 1e-3])
        grid[rng.random((n, m)) < 0.2] = math.inf
        out.append(Case((grid,)))
    return out


def _minima_agree(model: Any, got: Any, case: Case) -> bool:
    try:
        cells = sorted(tuple(int(v) for v in c) for c in got)
    except (TypeError, ValueError):
        return False
    return isinstance(got, (list, tuple)) and cells == sorted(model)


def _find_trap(rng: np.random.Generator, scale: float) -> list[Case]:
    return [Case(())]


def _trap_agree(model: Any, got: Any, case: Case) -> bool:
    """Any trap the exercise allows: a plain Scenario in the course workspace, a task of its
    own (a point or length moved by half a unit, or an elbow changed), start and goal free,
    descent ending "local_minimum" and the wave-front reaching the goal."""
    from course_lib.wavefront import wavefront_path

    if type(got) is type(model) and got == model:
        return True
    given = scenarios.LOCAL_MINIMUM
    if type(got) is not scenarios.Scenario or got.workspace != given.workspace:
        return False
    moved = max(
        math.dist(got.start, given.start),
        math.dist(got.goal, given.goal),
        abs(got.arm.l1 - given.arm.l1),
        abs(got.arm.l2 - given.arm.l2),
        math.dist(got.arm.base, given.arm.base),
    )
    elbows = (got.start_elbow, got.goal_elbow) != (given.start_elbow, given.goal_elbow)
    if moved < 0.5 and not elbows:
        return False
    try:
        start, goal = got.start_q(), got.goal_q()
    except ValueError:
        return False
    cs = got.cspace()
    if not (cs.is_free(start) and cs.is_free(goal)):
        return False
    return got.descend(cs).status == "local_minimum" and wavefront_path(cs, start, goal).reached


# ------------------------------------------------------------------------------------ 06


def _hand_wave(rng: np.random.Generator, scale: float) -> list[Case]:
    return [Case(())]


def _occupancy(rng: np.random.Generator) -> tuple[np.ndarray, tuple[int, int]]:
    n, m = (int(v) for v in rng.integers(1, 9, 2))
    occ = rng.random((n, m)) < rng.uniform(0, 0.45)
    goal = (int(rng.integers(n)), int(rng.integers(m)))
    occ[goal] = False
    return occ, goal


def _label_wavefront(rng: np.random.Generator, scale: float) -> list[Case]:
    out = []
    for _ in range(_n(300, scale)):
        occ, goal = _occupancy(rng)
        out.append(Case((occ, goal, bool(rng.random() < 0.5))))
    return out


def _descend_wave(rng: np.random.Generator, scale: float) -> list[Case]:
    from course_lib.wavefront import wave_labels

    out = []
    for _ in range(_n(300, scale)):
        occ, goal = _occupancy(rng)
        grid = wave_labels(occ, goal)
        start = (int(rng.integers(grid.shape[0])), int(rng.integers(grid.shape[1])))
        out.append(Case((grid, start)))
    return out


def _wave_path_agree(model: Any, got: Any, case: Case) -> bool:
    """Any path down the wave is right: start first, Moore steps exactly one lower."""
    grid, start = case.args
    if not isinstance(got, (list, tuple)):
        return False
    try:
        cells = [tuple(int(v) for v in c) for c in got]
    except (TypeError, ValueError):
        return False
    if not model:
        return cells == []
    if not cells or cells[0] != tuple(start) or grid[cells[-1]] != 2:
        return False
    n, m = grid.shape
    for (i, j), (a, b) in zip(cells, cells[1:]):
        if max(abs(a - i), abs(b - j)) != 1 or not (0 <= a < n and 0 <= b < m):
            return False
        if grid[a, b] != grid[i, j] - 1:
            return False
    return True


# ------------------------------------------------------------------------------------ 07


def _joint_path(rng: np.random.Generator) -> np.ndarray:
    m = int(rng.integers(1, 7))
    path = rng.uniform(0, TWO_PI, (m, 2))
    if m > 1 and rng.random() < 0.3:
        path[1] = path[0] + rng.choice([math.pi, -math.pi, 0.0]) * np.array([1.0, 0.0])
    return path


def _path_length_joint(rng: np.random.Generator, scale: float) -> list[Case]:
    return [Case((_joint_path(rng),)) for _ in range(_n(600, scale))]


def _path_length_workspace(rng: np.random.Generator, scale: float) -> list[Case]:
    out = []
    for _ in range(_n(300, scale)):
        arm, path = _arm(rng), _joint_path(rng)
        k = int(rng.integers(0, 3))
        sub = int(rng.integers(1, 6))
        if k == 0:
            out.append(Case((arm, path)))
        elif k == 1:
            out.append(Case((arm, path, sub)))
        else:
            out.append(Case((arm, path), {"substeps": sub}))
    return out


def _better_planner(rng: np.random.Generator, scale: float) -> list[Case]:
    s = scenarios
    cases = [s.PATH_1, s.LOCAL_MINIMUM, s.PATH_2, s.PATH_3]
    cases += [s.PATH_1.with_(goal=(30.0, 50.0)), s.PATH_3.with_(start=(75.0, 40.0))]
    return [Case((c,)) for c in cases]


def _exact_str(model: Any, got: Any, case: Case) -> bool:
    return type(got) is str and got == model


# ------------------------------------------------------------------------------------ 08


def _reach(rng: np.random.Generator, m: int) -> Callable[[Any, Any], bool]:
    free = {(a, b) for a in range(m) for b in range(a + 1, m) if rng.random() < 0.4}
    honest = rng.random() < 0.7

    def segment_free(p: Any, q: Any) -> bool:
        a, b = sorted(int(round(float(np.asarray(v)[0]))) for v in (p, q))
        return (honest and b == a + 1) or (a, b) in free

    return segment_free


def _shortcut_step(rng: np.random.Generator, scale: float) -> list[Case]:
    out = []
    for _ in range(_n(500, scale)):
        m = int(rng.integers(2, 9))
        path = np.column_stack([np.arange(m, dtype=float), rng.uniform(0, 1, m)])
        out.append(Case((path, int(rng.integers(0, m - 1)), _reach(rng, m))))
    return out


def _band(lo: float, hi: float, axis: int) -> Callable[[np.ndarray], np.ndarray]:
    def collides(q: np.ndarray) -> np.ndarray:
        a = np.mod(np.asarray(q, dtype=float)[..., axis], TWO_PI)
        return (a >= lo) & (a <= hi)

    return collides


def _edge_free(rng: np.random.Generator, scale: float) -> list[Case]:
    out = []
    for _ in range(_n(600, scale)):
        step = float(rng.choice([1.0, 2.0, 5.0, 0.5]))
        width = math.radians(step) * float(rng.uniform(1.0, 1.6))
        lo = float(rng.uniform(0.5, 5.5))
        axis = int(rng.integers(2))
        wall = _band(lo, lo + width, axis)
        p = rng.uniform(0, TWO_PI, 2)
        kind = int(rng.integers(4))
        if kind == 0:
            q = p + rng.normal(scale=1.0, size=2)
        elif kind == 1:  # an end inside the wall
            q = p.copy()
            q[axis] = lo + width * float(rng.uniform(0, 1))
            if rng.random() < 0.5:
                p, q = q, p
        elif kind == 2:  # across 0/2pi
            p[axis] = float(rng.uniform(5.9, 6.28))
            q = p + rng.normal(scale=0.3, size=2)
            q[axis] = float(rng.uniform(0.0, 0.4))
            wall = _band(0.45, 5.85, axis)
        else:  # short, beside the wall
            q = p + rng.normal(scale=math.radians(step) * 3, size=2)
        out.append(Case((wall, p, q, step)))
    return out


def _relax(rng: np.random.Generator, scale: float) -> list[Case]:
    out = []
    for _ in range(_n(400, scale)):
        n, m = (int(v) for v in rng.integers(1, 6, 2))
        cost = np.where(rng.random((n, m)) < 0.5, math.inf, rng.integers(0, 8, (n, m)) * 0.5)
        occ = rng.random((n, m)) < 0.25
        cell = (int(rng.integers(n)), int(rng.integers(m)))
        if rng.random() < 0.3:
            cell = (int(rng.choice([0, n - 1])), int(rng.choice([0, m - 1])))
        cost[cell] = float(rng.integers(0, 4))
        occ[cell] = False
        out.append(Case((cost, cell, occ)))
    return out


ORACLES: dict[str, Oracle] = {
    "forward": Oracle(_forward),
    "reachable": Oracle(_reachable),
    "ik_up": Oracle(_ik_up, _angles_agree),
    "segment_hits_circle": Oracle(_segment_hits_circle),
    "arm_collides": Oracle(_arm_collides),
    "coarse_cspace": Oracle(_coarse_cspace),
    "attractive_force": Oracle(_attractive),
    "repulsive_potential": Oracle(_repulsive),
    "repulsive_force": Oracle(_repulsive),
    "descent_step": Oracle(_descent_step),
    "is_local_minimum": Oracle(_local_min),
    "descend": Oracle(_descend, _descend_agree),
    "grid_local_minima": Oracle(_grid_local_minima, _minima_agree),
    "find_trap": Oracle(_find_trap, _trap_agree),
    "hand_wave": Oracle(_hand_wave),
    "label_wavefront": Oracle(_label_wavefront),
    "descend_wave": Oracle(_descend_wave, _wave_path_agree),
    "path_length_joint": Oracle(_path_length_joint),
    "path_length_workspace": Oracle(_path_length_workspace),
    "better_planner": Oracle(_better_planner, _exact_str),
    "shortcut_step": Oracle(_shortcut_step),
    "edge_free": Oracle(_edge_free),
    "relax": Oracle(_relax),
}
