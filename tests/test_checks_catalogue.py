"""The catalogue of the exercise checks (issue 9): for every exercise the notebook's model
answer passes, and at least five distinct wrong answers a student would really write fail,
each with the hint that names its slip: copies of the notebooks' worked code, the library
calls an exercise forbids, and the slips the exercise texts and the issue name. Then: no code
of a student version outside its answer cells passes any check, and every "think" question
has a model answer that the release tool removes.
"""

from __future__ import annotations

import ast
import math
from collections import deque
from pathlib import Path

import nbformat
import numpy as np
import pytest
import test_checks_nb08_beyond as nb08_wrong
from oracles import FOUR, bfs_labels
from scipy import ndimage

from course_lib import checks, scenarios
from course_lib.checks import EXERCISES
from course_lib.cspace import build_cspace, collides
from course_lib.descent import gradient_descent
from course_lib.geometry import Workspace, segment_point_distance
from course_lib.release import release_notebook
from course_lib.wavefront import wave_labels, wave_path, wavefront_path

NOTEBOOKS = Path(__file__).resolve().parents[1] / "notebooks"
TWO_PI = 2 * np.pi

# ---------------------------------------------------------------------------------------
# The model answers, taken from the instructor notebooks themselves
# ---------------------------------------------------------------------------------------


def _namespace() -> dict:
    """What the notebooks' import cells give an answer cell."""
    return {
        "math": math,
        "np": np,
        "deque": deque,
        "scenarios": scenarios,
        "wavefront_path": wavefront_path,
        "checks": checks,
    }


def _solution_cells(nb: nbformat.NotebookNode) -> list[nbformat.NotebookNode]:
    return [
        c
        for c in nb.cells
        if c.cell_type == "code" and c.metadata.get("nbgrader", {}).get("solution")
    ]


#: Each exercise's model answer cell, as the notebook has it.
SOURCES: dict[str, str] = {}


def _model_answers() -> dict[str, object]:
    """The answers as the notebooks run them: answer cells, with the set-up they rely on."""
    import sys

    sys.path.insert(0, str(NOTEBOOKS.parent))
    from tools.mutation import load_models

    models = {}
    for name, model in load_models(NOTEBOOKS).items():
        SOURCES[name] = model.source
        models[name] = model.compile()
    return models


MODELS = _model_answers()

# ---------------------------------------------------------------------------------------
# Wrong answers, per exercise: what a student would really write
# ---------------------------------------------------------------------------------------


def _rows(x, y):
    return np.stack([x, y], axis=-1)


def _forward(arm, alpha, beta, *, sign=-1, base=True, l2x=None, l2y=None, conv=None):
    if conv:
        alpha, beta = conv(alpha), conv(beta)
    xb, yb = arm.base if base else (0.0, 0.0)
    l2x = arm.l2 if l2x is None else l2x
    l2y = arm.l2 if l2y is None else l2y
    ex, ey = xb + arm.l1 * np.cos(alpha), yb + arm.l1 * np.sin(alpha)
    ab = alpha + sign * beta
    return _rows(ex, ey), _rows(ex + l2x * np.cos(ab), ey + l2y * np.sin(ab))


def forward_plus(arm, alpha, beta):
    return _forward(arm, alpha, beta, sign=1)


def forward_notes_y_row(arm, alpha, beta):  # the notes' L1 in the y row
    return _forward(arm, alpha, beta, l2y=arm.l1)


def forward_l1_for_l2(arm, alpha, beta):
    return _forward(arm, alpha, beta, l2x=arm.l1, l2y=arm.l1)


def forward_no_base(arm, alpha, beta):
    return _forward(arm, alpha, beta, base=False)


def forward_degrees(arm, alpha, beta):
    return _forward(arm, alpha, beta, conv=np.radians)


def forward_library(arm, alpha, beta):
    return arm.forward(alpha, beta)


def forward_like_tip_by_hand(arm, alpha, beta):  # the worked example, stacked as it does
    x = arm.base[0] + arm.l1 * np.cos(alpha) + arm.l2 * np.cos(alpha - beta)
    y = arm.base[1] + arm.l1 * np.sin(alpha) + arm.l2 * np.sin(alpha - beta)
    elbow = np.array([arm.base[0] + arm.l1 * np.cos(alpha), arm.base[1] + arm.l1 * np.sin(alpha)])
    return elbow, np.array([x, y])


def forward_tip_only(arm, alpha, beta):
    return _forward(arm, alpha, beta)[1]


def forward_no_return(arm, alpha, beta):
    _forward(arm, alpha, beta)


def _d(arm, x, y):
    return math.hypot(x - arm.base[0], y - arm.base[1])


def reachable_outer_only(arm, x, y):
    return _d(arm, x, y) <= arm.l1 + arm.l2


def reachable_strict(arm, x, y):
    return abs(arm.l1 - arm.l2) < _d(arm, x, y) < arm.l1 + arm.l2


def reachable_strict_outer(arm, x, y):
    return abs(arm.l1 - arm.l2) <= _d(arm, x, y) < arm.l1 + arm.l2


def reachable_from_origin(arm, x, y):
    return abs(arm.l1 - arm.l2) <= math.hypot(x, y) <= arm.l1 + arm.l2


def reachable_squared(arm, x, y):
    d2 = (x - arm.base[0]) ** 2 + (y - arm.base[1]) ** 2
    return abs(arm.l1 - arm.l2) <= d2 <= arm.l1 + arm.l2


def reachable_no_abs(arm, x, y):
    return arm.l1 - arm.l2 <= _d(arm, x, y) <= arm.l1 + arm.l2


def _ik(arm, x, y, *, base=True, sign=1, l2_alpha=None, clamp=True, swap=False):
    l1, l2 = (arm.l2, arm.l1) if swap else (arm.l1, arm.l2)
    dx, dy = (x - arm.base[0], y - arm.base[1]) if base else (x, y)
    c = (dx * dx + dy * dy - l1**2 - l2**2) / (2 * l1 * l2)
    if clamp:
        c = min(1.0, max(-1.0, c))
    beta = math.atan2(math.sqrt(1 - c * c), c)
    la = l2 if l2_alpha is None else l2_alpha
    alpha = math.atan2(dy, dx) + sign * math.atan2(la * math.sin(beta), l1 + la * c)
    return alpha, beta


def ik_elbow_down(arm, x, y):
    dx, dy = x - arm.base[0], y - arm.base[1]
    c = (dx * dx + dy * dy - arm.l1**2 - arm.l2**2) / (2 * arm.l1 * arm.l2)
    beta = -math.acos(min(1.0, max(-1.0, c)))
    return math.atan2(dy, dx) + math.atan2(arm.l2 * math.sin(beta), arm.l1 + arm.l2 * c), beta


def ik_textbook(arm, x, y):  # beta counter-clockwise: alpha - atan2(...)
    return _ik(arm, x, y, sign=-1)


def ik_degrees(arm, x, y):
    return tuple(math.degrees(v) for v in _ik(arm, x, y))


def ik_no_base(arm, x, y):
    return _ik(arm, x, y, base=False, clamp=False)


def ik_l1_for_l2(arm, x, y):
    return _ik(arm, x, y, l2_alpha=arm.l1)


def ik_library(arm, x, y):
    return arm.inverse(x, y, elbow="up")


def segment_hits_line(p, q, center, radius):  # the infinite line, not the segment
    d = q - p
    t = np.dot(center - p, d) / np.dot(d, d)
    return bool(np.linalg.norm(p + t * d - center) <= radius)


def segment_hits_ends(p, q, center, radius):
    return bool(min(np.linalg.norm(p - center), np.linalg.norm(q - center)) <= radius)


def segment_hits_strict(p, q, center, radius):
    d = q - p
    t = np.clip(np.dot(center - p, d) / np.dot(d, d), 0.0, 1.0)
    return bool(np.linalg.norm(p + t * d - center) < radius)


def segment_hits_library(p, q, center, radius):
    from course_lib.geometry import Circle

    return bool(Circle(tuple(center), radius).segment_hits(p, q))


def segment_hits_distance(p, q, center, radius):
    return bool(segment_point_distance(p, q, center) <= radius)


def _links(arm, alpha, beta):
    elbow, tip = arm.forward(alpha, beta)
    return np.array(arm.base, dtype=float), elbow, tip


def arm_collides_link2(arm, workspace, alpha, beta):
    _, elbow, tip = _links(arm, alpha, beta)
    return bool(workspace.segment_collides(elbow, tip))


def arm_collides_link1(arm, workspace, alpha, beta):
    base, elbow, _ = _links(arm, alpha, beta)
    return bool(workspace.segment_collides(base, elbow))


def arm_collides_no_walls(arm, workspace, alpha, beta):
    base, elbow, tip = _links(arm, alpha, beta)
    return any(
        bool(ob.segment_hits(base, elbow) or ob.segment_hits(elbow, tip))
        for ob in workspace.obstacles
    )


def arm_collides_walls_only(arm, workspace, alpha, beta):
    return bool(Workspace(workspace.bounds).segment_collides(*_links(arm, alpha, beta)[1:])) or (
        bool(Workspace(workspace.bounds).segment_collides(*_links(arm, alpha, beta)[:2]))
    )


def arm_collides_library(arm, workspace, alpha, beta):
    return bool(collides(arm, workspace, alpha, beta))


def _grid(arm, workspace, resolution_deg, test, n_extra=0):
    n = round(360 / resolution_deg) + n_extra
    ang = np.radians(np.arange(n) * resolution_deg)
    return np.array([[test(arm, workspace, a, b) for b in ang] for a in ang])


def coarse_cspace_transposed(arm, workspace, resolution_deg):
    return _grid(arm, workspace, resolution_deg, MODELS["arm_collides"]).T


def coarse_cspace_endpoint(arm, workspace, resolution_deg):  # 0..360 deg inclusive
    return _grid(arm, workspace, resolution_deg, MODELS["arm_collides"], n_extra=1)


def coarse_cspace_link2(arm, workspace, resolution_deg):
    return _grid(arm, workspace, resolution_deg, arm_collides_link2)


def coarse_cspace_degrees(arm, workspace, resolution_deg):  # i * d in degrees, not radians
    n = round(360 / resolution_deg)
    return np.array(
        [
            [
                MODELS["arm_collides"](arm, workspace, i * resolution_deg, j * resolution_deg)
                for j in range(n)
            ]
            for i in range(n)
        ]
    )


def coarse_cspace_library(arm, workspace, resolution_deg):
    return build_cspace(arm, workspace, resolution_deg).occupied


def coarse_cspace_vectorised_library(arm, workspace, resolution_deg):
    a = np.radians(np.arange(round(360 / resolution_deg)) * resolution_deg)
    return collides(arm, workspace, a[:, None], a[None, :])


def coarse_cspace_no_return(arm, workspace, resolution_deg):
    _grid(arm, workspace, resolution_deg, MODELS["arm_collides"])


def attractive_away(q, goal, zeta):
    return zeta * (q - goal)


def attractive_half(q, goal, zeta):
    return -0.5 * zeta * (q - goal)


def attractive_no_zeta(q, goal, zeta):
    return goal - q


def attractive_potential(q, goal, zeta):  # the potential, not the force
    return 0.5 * zeta * float(np.sum((q - goal) ** 2))


def attractive_no_return(q, goal, zeta):
    -zeta * (q - goal)


def _rho(q, qk):
    return float(np.linalg.norm(q - qk))


def repulsive_potential_no_cutoff(q, qk, eta, rho0):
    return 0.5 * eta * (1 / _rho(q, qk) - 1 / rho0) ** 2


def repulsive_potential_no_half(q, qk, eta, rho0):
    return 2 * MODELS["repulsive_potential"](q, qk, eta, rho0)


def repulsive_potential_not_squared(q, qk, eta, rho0):
    rho = _rho(q, qk)
    return 0.5 * eta * (1 / rho - 1 / rho0) if rho < rho0 else 0.0


def repulsive_potential_rho_squared(q, qk, eta, rho0):
    rho = _rho(q, qk)
    return 0.5 * eta * (1 / rho**2 - 1 / rho0**2) ** 2 if rho < rho0 else 0.0


def repulsive_potential_no_return(q, qk, eta, rho0):
    MODELS["repulsive_potential"](q, qk, eta, rho0)


def _f_rep(q, qk, eta, rho0, *, half=1.0, towards=False, unit=True, cutoff=True):
    rho = _rho(q, qk)
    if cutoff and rho >= rho0:
        return np.zeros(2)
    d = (qk - q) if towards else (q - qk)
    return half * eta * (1 / rho - 1 / rho0) / rho**2 * (d / rho if unit else d)


def repulsive_force_notes(q, qk, eta, rho0):  # the stray 1/2 of the course notes
    return _f_rep(q, qk, eta, rho0, half=0.5)


def repulsive_force_towards(q, qk, eta, rho0):
    return _f_rep(q, qk, eta, rho0, towards=True)


def repulsive_force_unnormalised(q, qk, eta, rho0):
    return _f_rep(q, qk, eta, rho0, unit=False)


def repulsive_force_no_cutoff(q, qk, eta, rho0):
    return _f_rep(q, qk, eta, rho0, cutoff=False)


def repulsive_force_no_return(q, qk, eta, rho0):
    _f_rep(q, qk, eta, rho0)


def descent_step_worked_loop(q, force, step):  # the notebook's worked loop, pasted
    return q + step * force / np.linalg.norm(force)


def descent_step_nan_at_zero(q, force, step):
    return q + step * force / np.linalg.norm(force, axis=-1, keepdims=True)


def descent_step_raw(q, force, step):
    return q + step * force


def descent_step_against(q, force, step):
    norm = np.linalg.norm(force, axis=-1, keepdims=True)
    return q - step * force / np.where(norm > 0, norm, 1.0)


def descent_step_only_the_step(q, force, step):
    norm = np.linalg.norm(force, axis=-1, keepdims=True)
    return step * force / np.where(norm > 0, norm, 1.0)


def descent_step_in_place(q, force, step):
    norm = np.linalg.norm(force, axis=-1, keepdims=True)
    q += step * force / np.where(norm > 0, norm, 1.0)
    return q


def _net(path, back):
    return float(np.linalg.norm(path[-1] - back))


def is_local_minimum_from_start(path, step, window=10, min_progress=0.3):
    if len(path) - 1 < window:
        return False
    return _net(path, path[0]) < min_progress * window * step


def is_local_minimum_travelled(path, step, window=10, min_progress=0.3):
    if len(path) - 1 < window:
        return False
    tail = np.diff(path[-1 - window :], axis=0)
    return bool(np.linalg.norm(tail, axis=1).sum() < min_progress * window * step)


def is_local_minimum_no_window(path, step, window=10, min_progress=0.3):
    if len(path) - 1 < window:
        return False
    return _net(path, path[-1 - window]) < min_progress * step


def is_local_minimum_off_by_one(path, step, window=10, min_progress=0.3):
    if len(path) < window:
        return False
    return _net(path, path[-window]) < min_progress * window * step


def is_local_minimum_fixed_window(path, step, window=10, min_progress=0.3):
    return MODELS["is_local_minimum"](path, step, 10, min_progress)


def is_local_minimum_fixed_progress(path, step, window=10, min_progress=0.3):
    return MODELS["is_local_minimum"](path, step, window, 0.3)


def make_descend(
    check_collision=True,
    check_minimum=True,
    precheck=True,
    step_fn=None,
    reached_first=False,
    library=False,
):
    def descend(field, start, step, max_iters):
        if library:
            r = gradient_descent(field, start, step, max_iters, window=10, min_progress=0.3)
            return r.status, r.path
        q = np.array(start, dtype=float)
        path = [q]
        if precheck and np.linalg.norm(q - field.goal) <= step:
            return "reached", np.array(path)
        for _ in range(max_iters):
            f = field.force(q)
            if not np.any(f):
                return "local_minimum", np.array(path)
            q = (step_fn or descent_step)(q, f, step)
            path.append(q)
            near = np.linalg.norm(q - field.goal) <= step
            if reached_first and near:
                return "reached", np.array(path)
            if check_collision and not field.cspace.is_free(q):
                return "collision", np.array(path)
            if near:
                return "reached", np.array(path)
            if check_minimum and is_local_minimum(np.array(path), step):
                return "local_minimum", np.array(path)
        return "max_iterations", np.array(path)

    return descend


# the helpers the descend answers call by name, as a notebook's would (lent by the check)
descent_step = MODELS["descent_step"]
is_local_minimum = MODELS["is_local_minimum"]


def _minima(potential, footprint=None, mode="constant", strict=False, finite=True):
    if footprint is None:
        footprint = np.ones((3, 3), dtype=bool)
    if strict:
        footprint = footprint.copy()
        footprint[1, 1] = False
    low = ndimage.minimum_filter(potential, footprint=footprint, mode=mode, cval=np.inf)
    keep = (potential < low) if strict else (potential <= low)
    if finite:
        keep &= np.isfinite(potential)
    return [tuple(int(v) for v in c) for c in np.argwhere(keep)]


def grid_local_minima_four(potential):
    return _minima(potential, footprint=np.array([[0, 1, 0], [1, 1, 1], [0, 1, 0]], bool))


def grid_local_minima_wrap(potential):
    return _minima(potential, mode="wrap")


def grid_local_minima_with_inf(potential):
    return _minima(potential, finite=False)


def grid_local_minima_strict(potential):
    return _minima(potential, strict=True)


def grid_local_minima_interior_only(potential):
    n, m = potential.shape
    return [(i, j) for i, j in _minima(potential) if 0 < i < n - 1 and 0 < j < m - 1]


def _lm():
    return scenarios.LOCAL_MINIMUM


def find_trap_reaches():
    return scenarios.PATH_1


def find_trap_given():
    return scenarios.PATH_2.with_(goal_elbow="down")  # that is LOCAL_MINIMUM


def find_trap_other_workspace():
    return _lm().with_(workspace=Workspace())


def find_trap_gain_only():
    return _lm().with_(eta=0.02)


def find_trap_one_ulp():
    return _lm().with_(start=(30.0, math.nextafter(80.0, 81.0)))


def find_trap_grid_only():
    return _lm().with_(resolution_deg=1.0)


def find_trap_not_a_scenario():
    return (30, 80)


def _hand():
    return [list(r) for r in MODELS["hand_wave"]()]


def hand_wave_four():
    return bfs_labels(checks.HAND_WAVE_OCCUPIED, checks.HAND_WAVE_GOAL, steps=FOUR).tolist()


def hand_wave_pocket():  # the walled-in corner labelled as if reached
    grid = _hand()
    grid[5][5] = 7
    return grid


def hand_wave_obstacles_zero():
    return [[0 if v == 1 else v for v in row] for row in _hand()]


def hand_wave_goal_zero():
    grid = _hand()
    grid[2][2] = 0
    return grid


def hand_wave_library():
    return wave_labels(np.array(checks.HAND_WAVE_OCCUPIED), checks.HAND_WAVE_GOAL).tolist()


def wave_by_hand(occupied, goal):  # the notebook's worked example, verbatim
    labels = np.where(occupied, 1, 0)
    labels[goal] = 2
    queue = deque([goal])
    while queue:
        i, j = queue.popleft()
        for di in (-1, 0, 1):
            for dj in (-1, 0, 1):
                a, b = i + di, j + dj
                if 0 <= a < labels.shape[0] and 0 <= b < labels.shape[1] and labels[a, b] == 0:
                    labels[a, b] = labels[i, j] + 1
                    queue.append((a, b))
    return labels


def hand_wave_by_worked_code():
    return wave_by_hand(np.array(checks.HAND_WAVE_OCCUPIED), checks.HAND_WAVE_GOAL).tolist()


def _bfs(occupied, goal, wrap, moves, lower_bound=True):
    grid = np.where(occupied, 1, 0)
    grid[goal] = 2
    n, m = grid.shape
    todo = deque([tuple(goal)])
    while todo:
        i, j = todo.popleft()
        for di, dj in moves:
            a, b = i + di, j + dj
            if wrap:
                a, b = a % n, b % m
            elif not (
                (not lower_bound or 0 <= a) and a < n and (not lower_bound or 0 <= b) and b < m
            ):
                continue
            if grid[a, b] == 0:
                grid[a, b] = grid[i, j] + 1
                todo.append((a % n, b % m))
    return grid


MOORE = [(di, dj) for di in (-1, 0, 1) for dj in (-1, 0, 1) if (di, dj) != (0, 0)]


def label_wavefront_worked_code(occupied, goal_cell, wrap):  # wave_by_hand, wrap ignored
    return _bfs(occupied, goal_cell, False, MOORE)


def label_wavefront_four(occupied, goal_cell, wrap):
    return _bfs(occupied, goal_cell, wrap, FOUR)


def label_wavefront_zero_obstacles(occupied, goal_cell, wrap):
    grid = _bfs(occupied, goal_cell, wrap, MOORE)
    grid[np.asarray(occupied)] = 0
    return grid


def label_wavefront_in_place(occupied, goal_cell, wrap):
    labels = _bfs(occupied, goal_cell, wrap, MOORE)
    occupied[...] = False
    return labels


def label_wavefront_no_lower_bound(occupied, goal_cell, wrap):
    return _bfs(occupied, goal_cell, wrap, MOORE, lower_bound=False)


def label_wavefront_library(occupied, goal_cell, wrap):
    return wave_labels(occupied, tuple(goal_cell), wrap=wrap)


def label_wavefront_calls_worked_code(occupied, goal_cell, wrap):
    if not wrap:
        return wave_by_hand(occupied, tuple(goal_cell))
    return _bfs(occupied, goal_cell, True, MOORE)


def _walk(grid, start_cell, moves=MOORE, lower_bound=True, one_lower=True):
    i, j = start_cell
    if grid[i, j] < 2:
        return []
    path = [(i, j)]
    while grid[i, j] != 2:
        for di, dj in moves:
            a, b = i + di, j + dj
            inside = (
                (not lower_bound or (0 <= a and 0 <= b)) and a < grid.shape[0] and b < grid.shape[1]
            )
            if inside and (grid[a, b] == grid[i, j] - 1 if one_lower else grid[a, b] < grid[i, j]):
                i, j = a, b
                break
        else:
            break
        path.append((i, j))
    return path


def descend_wave_four_stops(grid, start_cell):
    return _walk(grid, start_cell, moves=FOUR)


def descend_wave_no_empty(grid, start_cell):
    return _walk(grid, start_cell) or [tuple(start_cell)]


def descend_wave_no_lower_bound(grid, start_cell):
    return _walk(grid, start_cell, lower_bound=False)


def descend_wave_library(grid, start_cell):
    cells = wave_path(grid, tuple(start_cell))
    return [] if cells is None else [tuple(c) for c in cells]


def descend_wave_without_start(grid, start_cell):
    return _walk(grid, start_cell)[1:]


def descend_wave_any_lower(grid, start_cell):  # any lower label, obstacles (1) included
    return _walk(grid, start_cell, one_lower=False)


def _wrapped(path):
    return (np.diff(path, axis=0) + np.pi) % TWO_PI - np.pi


def joint_length_deg(path):  # the notebook's worked example, verbatim
    d = np.degrees(np.diff(path, axis=0))
    d = (d + 180) % 360 - 180
    return float(np.hypot(d[:, 0], d[:, 1]).sum())


def path_length_joint_euclidean(path):
    return float(np.hypot(*_wrapped(path).T).sum())


def path_length_joint_no_wrap(path):
    return np.abs(np.diff(path, axis=0)).sum(axis=0)


def path_length_joint_signed(path):
    return _wrapped(path).sum(axis=0)


def path_length_joint_positive_wrap(path):
    return (np.diff(path, axis=0) % TWO_PI).sum(axis=0)


def path_length_joint_degrees(path):
    return np.degrees(np.abs(_wrapped(path)).sum(axis=0))


def tip_travel(arm, path, substeps=1):  # the notebook's worked example (substeps ignored)
    tips = arm.forward(path[:, 0], path[:, 1])[1]
    return float(np.linalg.norm(np.diff(tips, axis=0), axis=1).sum())


def _fine(path, substeps, wrap=True):
    d = _wrapped(path) if wrap else np.diff(path, axis=0)
    t = np.arange(substeps) / substeps
    fine = (path[:-1, None, :] + t[None, :, None] * d[:, None, :]).reshape(-1, 2)
    return np.concatenate([fine, path[-1:]])


def path_length_workspace_long_way(arm, path, substeps=1):
    return tip_travel(arm, _fine(path, substeps, wrap=False))


def path_length_workspace_elbow(arm, path, substeps=1):
    fine = _fine(path, substeps)
    elbows = arm.forward(fine[:, 0], fine[:, 1])[0]
    return float(np.linalg.norm(np.diff(elbows, axis=0), axis=1).sum())


def path_length_workspace_joint(arm, path, substeps=1):
    return path_length_joint_euclidean(path)


def path_length_workspace_plus(arm, path, substeps=1):  # own kinematics, alpha + beta
    fine = _fine(path, substeps)
    tips = forward_plus(arm, fine[:, 0], fine[:, 1])[1]
    return float(np.linalg.norm(np.diff(tips, axis=0), axis=1).sum())


def _runs(scenario):
    cs = scenario.cspace()
    return {
        "descent": scenario.descend(cs),
        "wavefront": wavefront_path(cs, scenario.start_q(), scenario.goal_q()),
    }


def better_planner_always_descent(scenario):
    return "descent"


def better_planner_always_wavefront(scenario):
    return "wavefront"


def better_planner_never_neither(scenario):
    runs = _runs(scenario)
    lengths = {k: tip_travel(scenario.arm, r.path) for k, r in runs.items() if r.reached}
    return min(lengths, key=lengths.get) if lengths else "wavefront"


def better_planner_longer(scenario):
    runs = _runs(scenario)
    lengths = {k: tip_travel(scenario.arm, r.path) for k, r in runs.items() if r.reached}
    return max(lengths, key=lengths.get) if lengths else "neither"


def better_planner_array(scenario):
    return np.array(["descent"])


def better_planner_typo(scenario):
    return "wave-front"


# name -> [(wrong answer, words its message must contain), ...]
WRONG: dict[str, list[tuple[object, str]]] = {
    "forward": [
        (forward_plus, "alpha - beta"),
        (forward_notes_y_row, "`L1` in the y row"),
        (forward_l1_for_l2, "Link 2's terms use l1"),
        (forward_no_base, "left out the base"),
        (forward_degrees, "already radians"),
        (forward_library, "calls `Arm.forward`"),
        (forward_like_tip_by_hand, "Yours is (2, M)"),
        (forward_tip_only, "Return both points"),
        (forward_no_return, "forget `return`"),
    ],
    "reachable": [
        (reachable_outer_only, "|l1 - l2|"),
        (reachable_strict, "on the two circles"),
        (reachable_strict_outer, "on the outer circle"),
        (reachable_from_origin, "from the base"),
        (reachable_squared, "squared distance"),
        (reachable_no_abs, "absolute value"),
    ],
    "ik_up": [
        (ik_elbow_down, "elbow-down"),
        (ik_textbook, "alpha + beta"),
        (ik_degrees, "radians, not degrees"),
        (ik_no_base, "subtract the base"),
        (ik_l1_for_l2, "both lengths"),
        (ik_library, "calls `Arm.inverse`"),
    ],
    "segment_hits_circle": [
        (segment_hits_line, "clamp"),
        (segment_hits_ends, "middle of the segment"),
        (segment_hits_strict, "Touching counts"),
        (segment_hits_library, "calls `Circle.segment_hits`"),
        (segment_hits_distance, "calls `segment_point_distance`"),
    ],
    "arm_collides": [
        (arm_collides_link2, "link 1 (base to elbow)"),
        (arm_collides_link1, "link 2"),
        (arm_collides_no_walls, "leaves the workspace box"),
        (arm_collides_walls_only, "touches the"),
        (arm_collides_library, "calls `collides`"),
    ],
    "coarse_cspace": [
        (coarse_cspace_transposed, "transposed"),
        (coarse_cspace_endpoint, "360 deg is the same"),
        (coarse_cspace_link2, "link 1"),
        (coarse_cspace_degrees, "from degrees to radians"),
        (coarse_cspace_library, "calls `build_cspace`"),
        (coarse_cspace_vectorised_library, "calls `collides`"),
        (coarse_cspace_no_return, "forget `return`"),
    ],
    "attractive_force": [
        (attractive_away, "away from the goal"),
        (attractive_half, "Drop the 1/2"),
        (attractive_no_zeta, "Multiply by zeta"),
        (attractive_potential, "force vector"),
        (attractive_no_return, "forget `return`"),
    ],
    "repulsive_potential": [
        (repulsive_potential_no_cutoff, "Beyond rho0"),
        (repulsive_potential_no_half, "factor 1/2"),
        (repulsive_potential_not_squared, "Square the bracket"),
        (repulsive_potential_rho_squared, "not its square"),
        (repulsive_potential_no_return, "forget `return`"),
    ],
    "repulsive_force": [
        (repulsive_force_notes, "stray factor 1/2"),
        (repulsive_force_towards, "towards the obstacle"),
        (repulsive_force_unnormalised, "unit vector"),
        (repulsive_force_no_cutoff, "Beyond rho0"),
        (repulsive_force_no_return, "forget `return`"),
    ],
    "descent_step": [
        (descent_step_worked_loop, "its own length"),
        (descent_step_nan_at_zero, "no direction to step in"),
        (descent_step_raw, "Divide each force by its length"),
        (descent_step_against, "against the force"),
        (descent_step_only_the_step, "the step itself"),
        (descent_step_in_place, "changed the q or force"),
    ],
    "is_local_minimum": [
        (is_local_minimum_from_start, "not with the start"),
        (is_local_minimum_travelled, "not the distance travelled"),
        (is_local_minimum_no_window, "left window out"),
        (is_local_minimum_off_by_one, "path[-window] is only window - 1 steps back"),
        (is_local_minimum_fixed_window, "not a fixed 10"),
        (is_local_minimum_fixed_progress, "not a fixed 0.3"),
    ],
    "descend": [
        (make_descend(check_minimum=False), "is_local_minimum(path, step"),
        (make_descend(check_collision=False), "not field.cspace.is_free(q)"),
        (make_descend(precheck=False), "(0 steps, ending 'reached')"),
        (make_descend(step_fn=descent_step_raw), "every step must have length step"),
        (make_descend(reached_first=True), 'Test "collision" before "reached"'),
        (make_descend(library=True), "calls `gradient_descent`"),
    ],
    "grid_local_minima": [
        (grid_local_minima_four, "all 8 Moore neighbours count"),
        (grid_local_minima_wrap, "does not wrap"),
        (grid_local_minima_with_inf, "occupied (potential inf)"),
        (grid_local_minima_strict, "ties count"),
        (grid_local_minima_interior_only, "an edge cell has fewer neighbours"),
    ],
    "find_trap": [
        (find_trap_reaches, "ends 'reached'"),
        (find_trap_given, "LOCAL_MINIMUM itself"),
        (find_trap_other_workspace, "changes the workspace"),
        (find_trap_gain_only, "with only eta changed"),
        (find_trap_grid_only, "with only resolution_deg changed"),
        (find_trap_one_ulp, "by less than 0.5 units"),
        (find_trap_not_a_scenario, "expected a Scenario"),
    ],
    "hand_wave": [
        (hand_wave_four, "diagonal moves count"),
        (hand_wave_pocket, "walled in"),
        (hand_wave_obstacles_zero, "obstacles are labelled 1"),
        (hand_wave_goal_zero, "the goal cell is labelled 2"),
        (hand_wave_library, "calls `wave_labels`"),
        (hand_wave_by_worked_code, "calls `wave_by_hand`"),
    ],
    "label_wavefront": [
        (label_wavefront_worked_code, "modulo the grid's shape"),
        (label_wavefront_four, "diagonal moves count"),
        (label_wavefront_zero_obstacles, "obstacles are labelled 1"),
        (label_wavefront_in_place, "changed the occupied grid"),
        (label_wavefront_no_lower_bound, "negative indices wrap round"),
        (label_wavefront_library, "calls `wave_labels`"),
        (label_wavefront_calls_worked_code, "calls `wave_by_hand`"),
    ],
    "descend_wave": [
        (descend_wave_four_stops, "Diagonal steps are allowed"),
        (descend_wave_no_empty, "expected []"),
        (descend_wave_no_lower_bound, "Negative indices wrap round"),
        (descend_wave_library, "calls `wave_path`"),
        (descend_wave_without_start, "must start at the start cell"),
        (descend_wave_any_lower, "exactly one lower"),
    ],
    "path_length_joint": [
        (joint_length_deg, "one number"),
        (path_length_joint_euclidean, "one number"),
        (path_length_joint_no_wrap, "jump across 0/360°"),
        (path_length_joint_signed, "back and forth"),
        (path_length_joint_positive_wrap, "not [0, 2*pi)"),
        (path_length_joint_degrees, "Stay in radians"),
    ],
    "path_length_workspace": [
        (tip_travel, "chord length"),
        (path_length_workspace_long_way, "the long way round"),
        (path_length_workspace_elbow, "the elbow's path"),
        (path_length_workspace_joint, "joint-space length"),
        (path_length_workspace_plus, "alpha - beta"),
    ],
    "better_planner": [
        (better_planner_always_descent, "'local_minimum'"),
        (better_planner_always_wavefront, "expected 'descent'"),
        (better_planner_never_neither, "expected 'neither'"),
        (better_planner_longer, "expected 'descent'"),
        (better_planner_array, "expected one of the strings"),
        (better_planner_typo, "expected one of the strings"),
    ],
}


# notebook 08 (beyond the grid): the slips its tests name, as named functions
def shortcut_returns_none(path, i, segment_free):
    return None


def shortcut_returns_the_point(path, i, segment_free):
    return nb08_wrong.shortcut_step(path, i, segment_free) and path[i]


def edge_free_says_yes(collides, p, q, max_step_deg):
    return "yes"


def edge_free_as_int(collides, p, q, max_step_deg):
    return int(nb08_wrong.edge_free(collides, p, q, max_step_deg))


def relax_returns_none(cost, cell, occupied):
    return None


def relax_returns_two_values(cost, cell, occupied):
    return cost[:2]


WRONG.update(
    {
        "shortcut_step": [
            (nb08_wrong.nearest, "furthest"),
            (nb08_wrong.furthest_ignoring_freedom, "is not free"),
            (nb08_wrong.first_free_from_end_no_fallback, "return i + 1"),
            (shortcut_returns_none, "return"),
            (shortcut_returns_the_point, "expected"),
        ],
        "edge_free": [
            (nb08_wrong.endpoints_only, "Both endpoints are free"),
            (nb08_wrong.ten_points, "no more than max_step_deg apart"),
            (nb08_wrong.no_wrap, "wrap each difference"),
            (edge_free_says_yes, "True or False"),
            (edge_free_as_int, "True or False"),
        ],
        "relax": [
            (nb08_wrong.diagonal_one, "sqrt(2) long"),
            (nb08_wrong.no_min, "already had a lower cost"),
            (nb08_wrong.into_obstacles, "occupied"),
            (nb08_wrong.negative_wrap, "negative index"),
            (relax_returns_none, "return"),
            (relax_returns_two_values, "shape"),
        ],
    }
)

CATALOGUE = [(name, k) for name in WRONG for k in range(len(WRONG[name]))]


def check_of(name):
    return getattr(checks, f"check_{name}")


def test_the_catalogue_covers_every_exercise_with_five_distinct_wrong_answers():
    names = [n for ex in EXERCISES.values() for n in ex]
    assert sorted(WRONG) == sorted(names) == sorted(MODELS)
    for name, wrongs in WRONG.items():
        assert len({fn for fn, _ in wrongs}) == len(wrongs) >= 5, name
    assert len(CATALOGUE) >= 5 * len(names)


@pytest.mark.parametrize("name", [n for ex in EXERCISES.values() for n in ex])
def test_the_notebooks_model_answer_passes(name):
    result = check_of(name)(MODELS[name])
    assert result.state == "passed", str(result)


@pytest.mark.parametrize(("name", "k"), CATALOGUE)
def test_a_wrong_answer_fails_with_the_hint_naming_its_slip(name, k):
    wrong, words = WRONG[name][k]
    result = check_of(name)(wrong)
    assert result.state == "failed", f"{wrong.__name__}: {result}"
    assert words in result.message, f"{wrong.__name__}: {result.message}"
    assert "check itself failed" not in result.message, result.message


# ---------------------------------------------------------------------------------------
# No free points: nothing of a student version outside the answer cells passes a check
# ---------------------------------------------------------------------------------------


def _student_functions() -> list[tuple[str, object]]:
    """Every function defined by a non-answer code cell of the student versions."""
    found = []
    for notebook in EXERCISES:
        nb = release_notebook(
            nbformat.read(NOTEBOOKS / f"{notebook}.ipynb", as_version=4), name=notebook
        )
        ns = _namespace()
        for cell in nb.cells:
            meta = cell.metadata.get("nbgrader", {})
            if cell.cell_type != "code" or meta.get("solution") or meta.get("grade"):
                continue
            tree = ast.parse(cell.source)
            defs = [node for node in tree.body if isinstance(node, ast.FunctionDef)]
            if defs:
                module = ast.Module(body=defs, type_ignores=[])
                exec(compile(module, notebook, "exec"), ns)
                found += [(f"{notebook}:{d.name}", ns[d.name]) for d in defs]
    return found


STUDENT_FUNCTIONS = _student_functions()


def test_the_student_versions_define_functions_to_try():
    # the worked examples move between cells as the notes change; those the issue names
    # are also in the catalogue verbatim (wave_by_hand, joint_length_deg, tip_travel, the
    # worked descent loop, tip_by_hand's stacking), so they stay refused either way
    assert STUDENT_FUNCTIONS
    assert all(name.split(":")[1] not in MODELS for name, _ in STUDENT_FUNCTIONS)


@pytest.mark.parametrize("name", [n for ex in EXERCISES.values() for n in ex])
def test_no_code_outside_the_answer_cells_passes_a_check(name):
    for where, fn in STUDENT_FUNCTIONS:
        result = check_of(name)(fn)
        assert not result.passed, f"{where} passes check_{name}: {result}"


# ---------------------------------------------------------------------------------------
# "Think" questions have a model answer in the instructor copy only
# ---------------------------------------------------------------------------------------

THINK = ["01_kinematics", "02_configuration_space", "05_local_minima", "06_wavefront"]
THINK += ["07_comparing_planners", "08_beyond_the_grid"]


@pytest.mark.parametrize("notebook", THINK)
def test_every_think_question_has_a_model_answer_that_the_release_removes(notebook):
    nb = nbformat.read(NOTEBOOKS / f"{notebook}.ipynb", as_version=4)
    questions = [
        k for k, c in enumerate(nb.cells) if c.cell_type == "markdown" and "(think)" in c.source
    ]
    assert questions, notebook
    for k in questions:
        answer = nb.cells[k + 1]
        meta = answer.metadata.get("nbgrader", {})
        assert answer.cell_type == "markdown"
        # nbgrader 0.9.6 refuses a Markdown solution cell that is not a grade cell, so the
        # model answer is a manually graded answer worth no points: it changes no total
        assert meta.get("solution") is True and meta.get("grade") is True
        assert meta.get("points") == 0
        assert "### BEGIN SOLUTION" in answer.source and "### END SOLUTION" in answer.source
        body = answer.source.split("### BEGIN SOLUTION")[1].split("### END SOLUTION")[0]
        assert len(body.split()) > 40  # an answer, not a placeholder
    student = release_notebook(nb, name=notebook)
    for k in questions:
        released = student.cells[k + 1].source
        assert "YOUR ANSWER HERE" in released
        assert body.strip()[:40] not in released
