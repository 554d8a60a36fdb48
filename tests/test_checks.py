"""Exercise checks: each passes on a model solution, says "not attempted yet" on the stub, and
fails with a helpful message on plausible wrong answers, without ever raising."""

from __future__ import annotations

import math
import re
from collections import deque

import numpy as np
import pytest
from scipy import ndimage

from course_lib import checks
from course_lib.checks import EXERCISES, CheckFailed, CheckResult
from course_lib.checks import nb02_configuration_space as nb02
from course_lib.checks import nb03_potential_fields as nb03
from course_lib.checks import nb04_gradient_descent as nb04
from course_lib.checks import nb06_wavefront as nb06
from course_lib.cspace import CSpace, build_cspace, collides
from course_lib.descent import gradient_descent
from course_lib.geometry import Circle, Rectangle, Workspace
from course_lib.potential import PotentialField
from course_lib.wavefront import wavefront, wavefront_path

try:
    from course_lib import scenarios
except ImportError:  # written in parallel; the two checks that need it are skipped until then
    scenarios = None

needs_scenarios = pytest.mark.skipif(scenarios is None, reason="course_lib.scenarios not there yet")
TWO_PI = 2 * np.pi

# --------------------------------------------------------------------------------------
# Model solutions (what a notebook author pastes between the solution markers) and
# plausible wrong answers, per exercise.
# --------------------------------------------------------------------------------------


def forward(arm, alpha, beta):
    xb, yb = arm.base
    x = xb + arm.l1 * math.cos(alpha) + arm.l2 * math.cos(alpha - beta)
    y = yb + arm.l1 * math.sin(alpha) + arm.l2 * math.sin(alpha - beta)
    return x, y


def forward_plus(arm, alpha, beta):
    xb, yb = arm.base
    x = xb + arm.l1 * math.cos(alpha) + arm.l2 * math.cos(alpha + beta)
    y = yb + arm.l1 * math.sin(alpha) + arm.l2 * math.sin(alpha + beta)
    return x, y


def forward_no_base(arm, alpha, beta):
    x = arm.l1 * math.cos(alpha) + arm.l2 * math.cos(alpha - beta)
    y = arm.l1 * math.sin(alpha) + arm.l2 * math.sin(alpha - beta)
    return x, y


def forward_both(arm, alpha, beta):
    return arm.forward(alpha, beta)


def forward_no_return(arm, alpha, beta):
    arm.forward(alpha, beta)


def reachable(arm, x, y):
    d = math.hypot(x - arm.base[0], y - arm.base[1])
    return abs(arm.l1 - arm.l2) <= d <= arm.l1 + arm.l2


def reachable_outer_only(arm, x, y):
    return math.hypot(x - arm.base[0], y - arm.base[1]) <= arm.l1 + arm.l2


def reachable_strict(arm, x, y):
    d = math.hypot(x - arm.base[0], y - arm.base[1])
    return abs(arm.l1 - arm.l2) < d < arm.l1 + arm.l2


def reachable_from_origin(arm, x, y):
    return abs(arm.l1 - arm.l2) <= math.hypot(x, y) <= arm.l1 + arm.l2


def ik_up(arm, x, y):
    dx, dy = x - arm.base[0], y - arm.base[1]
    c = (dx * dx + dy * dy - arm.l1**2 - arm.l2**2) / (2 * arm.l1 * arm.l2)
    c = min(1.0, max(-1.0, c))
    beta = math.atan2(math.sqrt(1 - c * c), c)  # sin(beta) >= 0: elbow up
    alpha = math.atan2(dy, dx) + math.atan2(arm.l2 * math.sin(beta), arm.l1 + arm.l2 * c)
    return alpha, beta


def ik_down(arm, x, y):
    return arm.inverse(x, y, elbow="down")


def ik_textbook(arm, x, y):  # the usual convention, beta counter-clockwise
    dx, dy = x - arm.base[0], y - arm.base[1]
    c = (dx * dx + dy * dy - arm.l1**2 - arm.l2**2) / (2 * arm.l1 * arm.l2)
    beta = math.atan2(math.sqrt(1 - c * c), c)
    alpha = math.atan2(dy, dx) - math.atan2(arm.l2 * math.sin(beta), arm.l1 + arm.l2 * c)
    return alpha, beta


def ik_degrees(arm, x, y):
    a, b = ik_up(arm, x, y)
    return math.degrees(a), math.degrees(b)


def segment_hits_circle(p, q, center, radius):
    d = q - p
    t = np.clip(np.dot(center - p, d) / np.dot(d, d), 0.0, 1.0)
    return bool(np.linalg.norm(p + t * d - center) <= radius)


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


def arm_collides(arm, workspace, alpha, beta):
    elbow, tip = arm.forward(alpha, beta)
    base = np.array(arm.base)
    return bool(workspace.segment_collides(base, elbow) or workspace.segment_collides(elbow, tip))


def arm_collides_link2(arm, workspace, alpha, beta):
    elbow, tip = arm.forward(alpha, beta)
    return bool(workspace.segment_collides(elbow, tip))


def arm_collides_no_walls(arm, workspace, alpha, beta):
    elbow, tip = arm.forward(alpha, beta)
    base = np.array(arm.base)
    return any(
        bool(ob.segment_hits(base, elbow) or ob.segment_hits(elbow, tip))
        for ob in workspace.obstacles
    )


def coarse_cspace(arm, workspace, resolution_deg):
    n = round(360 / resolution_deg)
    grid = np.zeros((n, n), dtype=bool)
    for i in range(n):
        for j in range(n):
            alpha, beta = np.radians(i * resolution_deg), np.radians(j * resolution_deg)
            grid[i, j] = arm_collides(arm, workspace, alpha, beta)
    return grid


def coarse_cspace_transposed(arm, workspace, resolution_deg):
    return coarse_cspace(arm, workspace, resolution_deg).T


def coarse_cspace_linspace(arm, workspace, resolution_deg):
    n = round(360 / resolution_deg) + 1
    angles = np.radians(np.linspace(0, 360, n))
    return np.array([[arm_collides(arm, workspace, a, b) for b in angles] for a in angles])


def coarse_cspace_link2(arm, workspace, resolution_deg):
    n = round(360 / resolution_deg)
    ang = np.radians(np.arange(n) * resolution_deg)
    return np.array([[arm_collides_link2(arm, workspace, a, b) for b in ang] for a in ang])


def attractive_force(q, goal, zeta):
    return -zeta * (q - goal)


def attractive_away(q, goal, zeta):
    return zeta * (q - goal)


def attractive_half(q, goal, zeta):
    return -0.5 * zeta * (q - goal)


def repulsive_potential(q, qk, eta, rho0):
    rho = np.linalg.norm(q - qk)
    if rho >= rho0:
        return 0.0
    return 0.5 * eta * (1 / rho - 1 / rho0) ** 2


def repulsive_potential_no_cutoff(q, qk, eta, rho0):
    rho = np.linalg.norm(q - qk)
    return 0.5 * eta * (1 / rho - 1 / rho0) ** 2


def repulsive_potential_no_half(q, qk, eta, rho0):
    return 2 * repulsive_potential(q, qk, eta, rho0)


def repulsive_force(q, qk, eta, rho0):
    rho = np.linalg.norm(q - qk)
    if rho >= rho0:
        return np.zeros(2)
    return eta * (1 / rho - 1 / rho0) / rho**2 * (q - qk) / rho


def repulsive_force_notes(q, qk, eta, rho0):  # the stray 1/2 of the course notes
    return 0.5 * repulsive_force(q, qk, eta, rho0)


def repulsive_force_towards(q, qk, eta, rho0):
    return -repulsive_force(q, qk, eta, rho0)


def repulsive_force_unnormalised(q, qk, eta, rho0):
    rho = np.linalg.norm(q - qk)
    if rho >= rho0:
        return np.zeros(2)
    return eta * (1 / rho - 1 / rho0) / rho**2 * (q - qk)


def descent_step(q, force, step):
    return q + step * force / np.linalg.norm(force)


def descent_step_raw(q, force, step):
    return q + step * force


def descent_step_against(q, force, step):
    return q - step * force / np.linalg.norm(force)


def is_local_minimum(path, step, window=10, min_progress=0.3):
    if len(path) - 1 < window:
        return False
    return bool(np.linalg.norm(path[-1] - path[-1 - window]) < min_progress * window * step)


def is_local_minimum_from_start(path, step, window=10, min_progress=0.3):
    if len(path) - 1 < window:
        return False
    return bool(np.linalg.norm(path[-1] - path[0]) < min_progress * window * step)


def is_local_minimum_travelled(path, step, window=10, min_progress=0.3):
    if len(path) - 1 < window:
        return False
    travelled = np.linalg.norm(np.diff(path[-1 - window :], axis=0), axis=1).sum()
    return bool(travelled < min_progress * window * step)


def is_local_minimum_off_by_one(path, step, window=10, min_progress=0.3):
    if len(path) < window:
        return False
    return bool(np.linalg.norm(path[-1] - path[-window]) < min_progress * window * step)


def is_local_minimum_fixed_window(path, step, window=10, min_progress=0.3):
    return is_local_minimum(path, step, 10, min_progress)


def is_local_minimum_fixed_progress(path, step, window=10, min_progress=0.3):
    return is_local_minimum(path, step, window, 0.3)


def make_descend(check_collision=True, check_minimum=True, precheck=True, step_fn=descent_step):
    def descend(field, start, step, max_iters):
        q = np.array(start, dtype=float)
        path = [q]
        if precheck and np.linalg.norm(q - field.goal) <= step:
            return "reached", np.array(path)
        for _ in range(max_iters):
            f = field.force(q)
            if not np.any(f):
                return "local_minimum", np.array(path)
            q = step_fn(q, f, step)
            path.append(q)
            if check_collision and not field.cspace.is_free(q):
                return "collision", np.array(path)
            if np.linalg.norm(q - field.goal) <= step:
                return "reached", np.array(path)
            if check_minimum and is_local_minimum(np.array(path), step):
                return "local_minimum", np.array(path)
        return "max_iterations", np.array(path)

    return descend


def grid_local_minima(potential):
    minima = []
    n, m = potential.shape
    for i in range(n):
        for j in range(m):
            if not np.isfinite(potential[i, j]):
                continue
            neighbours = [
                potential[a, b]
                for a in range(max(i - 1, 0), min(i + 2, n))
                for b in range(max(j - 1, 0), min(j + 2, m))
                if (a, b) != (i, j)
            ]
            if potential[i, j] <= min(neighbours):
                minima.append((i, j))
    return minima


def grid_local_minima_four(potential):
    low = ndimage.minimum_filter(
        potential,
        footprint=np.array([[0, 1, 0], [1, 1, 1], [0, 1, 0]]),
        mode="constant",
        cval=np.inf,
    )
    return [tuple(c) for c in np.argwhere(np.isfinite(potential) & (potential <= low))]


def grid_local_minima_wrap(potential):
    low = ndimage.minimum_filter(potential, size=3, mode="wrap")
    return [tuple(c) for c in np.argwhere(np.isfinite(potential) & (potential <= low))]


def grid_local_minima_with_inf(potential):
    low = ndimage.minimum_filter(potential, size=3, mode="constant", cval=np.inf)
    return [tuple(c) for c in np.argwhere(potential <= low)]


def bfs_labels(occupied, goal_cell, moves):
    grid = np.where(occupied, 1, 0)
    grid[goal_cell] = 2
    todo = deque([tuple(goal_cell)])
    while todo:
        i, j = todo.popleft()
        for di, dj in moves:
            a, b = i + di, j + dj
            if 0 <= a < grid.shape[0] and 0 <= b < grid.shape[1] and grid[a, b] == 0:
                grid[a, b] = grid[i, j] + 1
                todo.append((a, b))
    return grid


MOORE = [(di, dj) for di in (-1, 0, 1) for dj in (-1, 0, 1) if (di, dj) != (0, 0)]
FOUR = [(-1, 0), (1, 0), (0, -1), (0, 1)]


def label_wavefront(occupied, goal_cell):
    return bfs_labels(occupied, goal_cell, MOORE)


def label_wavefront_four(occupied, goal_cell):
    return bfs_labels(occupied, goal_cell, FOUR)


def label_wavefront_zero_obstacles(occupied, goal_cell):
    grid = bfs_labels(occupied, goal_cell, MOORE)
    grid[np.asarray(occupied)] = 0
    return grid


def label_wavefront_wrap(occupied, goal_cell):
    grid = np.where(occupied, 1, 0)
    grid[goal_cell] = 2
    n, m = grid.shape
    todo = deque([tuple(goal_cell)])
    while todo:
        i, j = todo.popleft()
        for di, dj in MOORE:
            a, b = (i + di) % n, (j + dj) % m
            if grid[a, b] == 0:
                grid[a, b] = grid[i, j] + 1
                todo.append((a, b))
    return grid


def label_wavefront_in_place(occupied, goal_cell):
    labels = bfs_labels(occupied, goal_cell, MOORE)
    occupied[...] = False
    return labels


def hand_wave():
    return [
        [5, 5, 6, 7, 8, 8],
        [4, 1, 1, 1, 7, 7],
        [4, 3, 2, 1, 6, 6],
        [1, 1, 3, 1, 5, 6],
        [6, 1, 4, 4, 1, 1],
        [1, 5, 5, 5, 1, 0],
    ]


def hand_wave_four():
    return bfs_labels(checks.HAND_WAVE_OCCUPIED, checks.HAND_WAVE_GOAL, FOUR).tolist()


def hand_wave_pocket():
    grid = hand_wave()
    grid[5][5] = 7
    return grid


def descend_wave(grid, start_cell):
    i, j = start_cell
    if grid[i, j] < 2:
        return []
    path = [(i, j)]
    while grid[i, j] != 2:
        for di, dj in MOORE:
            a, b = i + di, j + dj
            if 0 <= a < grid.shape[0] and 0 <= b < grid.shape[1] and grid[a, b] == grid[i, j] - 1:
                i, j = a, b
                break
        path.append((i, j))
    return path


def descend_wave_four_stops(grid, start_cell):
    i, j = start_cell
    if grid[i, j] < 2:
        return []
    path = [(i, j)]
    moved = True
    while grid[i, j] != 2 and moved:
        moved = False
        for di, dj in FOUR:
            a, b = i + di, j + dj
            if 0 <= a < grid.shape[0] and 0 <= b < grid.shape[1] and grid[a, b] == grid[i, j] - 1:
                i, j, moved = a, b, True
                path.append((i, j))
                break
    return path


def descend_wave_four_loops(grid, start_cell):  # never ends where only a diagonal goes down
    i, j = start_cell
    path = [(i, j)]
    while grid[i, j] != 2:
        for di, dj in FOUR:
            a, b = i + di, j + dj
            if 0 <= a < grid.shape[0] and 0 <= b < grid.shape[1] and grid[a, b] == grid[i, j] - 1:
                i, j = a, b
                path.append((i, j))
                break
    return path


def descend_wave_no_empty(grid, start_cell):
    return descend_wave(grid, start_cell) or [tuple(start_cell)]


def path_length_joint(path):
    d = np.diff(path, axis=0)
    d = (d + np.pi) % (2 * np.pi) - np.pi
    return float(np.sum(np.hypot(d[:, 0], d[:, 1])))


def path_length_joint_no_wrap(path):
    return float(np.linalg.norm(np.diff(path, axis=0), axis=1).sum())


def path_length_joint_manhattan(path):
    d = (np.diff(path, axis=0) + np.pi) % (2 * np.pi) - np.pi
    return float(np.abs(d).sum())


def path_length_workspace(arm, path):
    tips = arm.forward(path[:, 0], path[:, 1])[1]
    return float(np.linalg.norm(np.diff(tips, axis=0), axis=1).sum())


def path_length_workspace_elbow(arm, path):
    elbows = arm.forward(path[:, 0], path[:, 1])[0]
    return float(np.linalg.norm(np.diff(elbows, axis=0), axis=1).sum())


def path_length_workspace_joint(arm, path):
    return path_length_joint(path)


def better_planner(scenario):
    cs = scenario.cspace()
    start, goal = scenario.start_q(), scenario.goal_q()
    runs = {
        "descent": scenario.descend(cs),
        "wavefront": wavefront_path(cs, start, goal),
    }
    lengths = {
        name: path_length_workspace(scenario.arm, r.path) for name, r in runs.items() if r.reached
    }
    return min(lengths, key=lengths.get) if lengths else "neither"


def better_planner_always_descent(scenario):
    return "descent"


def better_planner_always_wavefront(scenario):
    return "wavefront"


def find_trap():
    # PATH_1 with the goal taken elbow-down: the arm must swing its elbow across
    return scenarios.PATH_1.with_(goal_elbow="down")


def find_trap_path1():
    return scenarios.PATH_1


def find_trap_given():
    return scenarios.PATH_2.with_(goal_elbow="down")  # that is LOCAL_MINIMUM


def find_trap_other_workspace():
    return scenarios.LOCAL_MINIMUM.with_(workspace=Workspace())


# name -> (model solution, [(wrong answer, words its message must contain), ...])
CASES = {
    "forward": (
        forward,
        [
            (forward_plus, "alpha - beta"),
            (forward_no_base, "base"),
            (forward_both, "only the tip"),
            (forward_no_return, "forget `return`"),
        ],
    ),
    "reachable": (
        reachable,
        [
            (reachable_outer_only, "|l1 - l2|"),
            (reachable_strict, "use <="),
            (reachable_from_origin, "from the base"),
        ],
    ),
    "ik_up": (
        ik_up,
        [(ik_down, "elbow-down"), (ik_textbook, "alpha + beta"), (ik_degrees, "radians")],
    ),
    "segment_hits_circle": (
        segment_hits_circle,
        [
            (segment_hits_line, "clamp"),
            (segment_hits_ends, "middle of the segment"),
            (segment_hits_strict, "Touching counts"),
        ],
    ),
    "arm_collides": (
        arm_collides,
        [(arm_collides_link2, "link 1"), (arm_collides_no_walls, "leaves the workspace box")],
    ),
    "coarse_cspace": (
        coarse_cspace,
        [
            (coarse_cspace_transposed, "transposed"),
            (coarse_cspace_linspace, "360 deg is the same"),
            (coarse_cspace_link2, "link 1"),
        ],
    ),
    "attractive_force": (
        attractive_force,
        [(attractive_away, "away from the goal"), (attractive_half, "Drop the 1/2")],
    ),
    "repulsive_potential": (
        repulsive_potential,
        [(repulsive_potential_no_cutoff, "Beyond rho0"), (repulsive_potential_no_half, "1/2")],
    ),
    "repulsive_force": (
        repulsive_force,
        [
            (repulsive_force_notes, "stray factor 1/2"),
            (repulsive_force_towards, "towards the obstacle"),
            (repulsive_force_unnormalised, "unit vector"),
        ],
    ),
    "descent_step": (
        descent_step,
        [(descent_step_raw, "Divide the force by its length"), (descent_step_against, "against")],
    ),
    "is_local_minimum": (
        is_local_minimum,
        [
            (is_local_minimum_from_start, "path[-1 - window]"),
            (is_local_minimum_travelled, "not the distance travelled"),
            (is_local_minimum_off_by_one, "0.35"),
            (is_local_minimum_fixed_window, "window = 5"),
            (is_local_minimum_fixed_progress, "min_progress = 0.5"),
        ],
    ),
    "descend": (
        make_descend(),
        [
            (make_descend(check_minimum=False), "local_minimum"),
            (make_descend(check_collision=False), "collision"),
            (make_descend(precheck=False), "(0 steps, ending 'reached')"),
            (make_descend(step_fn=descent_step_raw), "every step must have length step"),
        ],
    ),
    "grid_local_minima": (
        grid_local_minima,
        [
            (grid_local_minima_four, "diagonal"),
            (grid_local_minima_wrap, "does not wrap"),
            (grid_local_minima_with_inf, "occupied"),
        ],
    ),
    "hand_wave": (
        hand_wave,
        [(hand_wave_four, "diagonal moves count"), (hand_wave_pocket, "walled in")],
    ),
    "label_wavefront": (
        label_wavefront,
        [
            (label_wavefront_four, "diagonal moves count"),
            (label_wavefront_zero_obstacles, "obstacles are labelled 1"),
            (label_wavefront_wrap, "expected"),
            (label_wavefront_in_place, "changed the occupied grid"),
        ],
    ),
    "descend_wave": (
        descend_wave,
        [
            (descend_wave_four_stops, "Diagonal steps are allowed"),
            (descend_wave_no_empty, "expected []"),
        ],
    ),
    "path_length_joint": (
        path_length_joint,
        [(path_length_joint_no_wrap, "[-pi, pi)"), (path_length_joint_manhattan, "Euclidean")],
    ),
    "path_length_workspace": (
        path_length_workspace,
        [(path_length_workspace_elbow, "elbow"), (path_length_workspace_joint, "joint-space")],
    ),
}

if scenarios is not None:
    CASES["better_planner"] = (
        better_planner,
        [(better_planner_always_descent, "'local_minimum'")],
    )


def stub(*args, **kwargs):
    # YOUR CODE HERE
    raise NotImplementedError()


def check_of(name):
    return getattr(checks, f"check_{name}")


def assert_message_is_plain(result: CheckResult):
    text = result.message
    assert "Traceback" not in text and 'File "' not in text
    assert not re.search(r"0x[0-9a-f]{6,}", text), text
    assert len(text) < 700, text


# --------------------------------------------------------------------------------------
# The exercise set
# --------------------------------------------------------------------------------------


def test_every_notebook_has_two_to_four_exercises_each_with_a_check():
    assert list(EXERCISES) == [
        "01_kinematics",
        "02_configuration_space",
        "03_potential_fields",
        "04_gradient_descent",
        "05_local_minima",
        "06_wavefront",
        "07_comparing_planners",
    ]
    names = [n for ex in EXERCISES.values() for n in ex]
    assert len(names) == len(set(names))
    for notebook, exercises in EXERCISES.items():
        assert 2 <= len(exercises) <= 4, notebook
        for name in exercises:
            assert callable(check_of(name)), name
            assert f"check_{name}" in checks.__all__
    # every exercise is tested below (the two that need scenarios once it exists)
    assert set(names) - set(CASES) <= {"find_trap", "better_planner"}


@pytest.mark.parametrize("name", sorted(CASES))
def test_model_solution_passes(name):
    result = check_of(name)(CASES[name][0])
    assert result.state == "passed", str(result)
    assert result.passed and result.message.startswith("Your ")
    assert str(result).startswith(f"[{name}] Correct: Your ")


ALL = [
    pytest.param(n, marks=needs_scenarios) if n == "better_planner" else n
    for ex in EXERCISES.values()
    for n in ex
]


@pytest.mark.parametrize("name", ALL)
def test_stub_is_not_attempted_yet(name):
    result = check_of(name)(stub)
    assert result.state == "todo", str(result)
    assert not result.passed
    assert "not attempted yet" in str(result).lower()
    assert f"`{name}` still raises NotImplementedError" in result.message


WRONG = [(name, k) for name in sorted(CASES) for k in range(len(CASES[name][1]))]


@pytest.mark.parametrize(("name", "k"), WRONG)
def test_wrong_answer_fails_with_its_message(name, k):
    wrong, words = CASES[name][1][k]
    result = check_of(name)(wrong)
    assert result.state == "failed", f"{wrong.__name__}: {result}"
    assert words in result.message, f"{wrong.__name__}: {result.message}"
    assert "check itself failed" not in result.message
    assert_message_is_plain(result)


@pytest.mark.parametrize("name", ALL)
def test_other_errors_become_a_message_naming_type_and_input(name):
    def broken(*args):
        return {}["missing"]

    result = check_of(name)(broken)
    assert result.state == "failed"
    assert "raised KeyError: 'missing'" in result.message
    assert re.search(r"raised KeyError: 'missing' (for|on|when called)", result.message)
    assert_message_is_plain(result)


@pytest.mark.parametrize("name", ["forward", "label_wavefront", "path_length_joint"])
def test_passing_a_value_instead_of_the_function_is_explained(name):
    result = check_of(name)(3.5)
    assert result.state == "failed"
    assert f"check_{name}({name})" in result.message


def test_failure_names_the_input_and_the_expected_value():
    r = checks.check_forward(forward_plus)
    assert "alpha = 30°, beta = 60°" in r.message
    assert "Arm(35, 35, base=(50, 10))" in r.message
    assert "the tip is at (" in r.message
    r = checks.check_coarse_cspace(coarse_cspace_link2)
    assert re.search(r"cell \[\d+, \d+\], i\.e\. alpha = \d+°, beta = \d+°", r.message)


def test_a_loop_that_never_ends_is_stopped_and_reported(monkeypatch):
    monkeypatch.setattr(checks.harness, "TIME_LIMIT", 0.3)
    r = checks.check_descend_wave(descend_wave_four_loops)
    assert r.state == "failed"
    assert "did not finish within 0.3 s" in r.message
    # the alarm is disarmed afterwards
    import signal

    assert signal.getitimer(signal.ITIMER_REAL)[0] == 0


def test_checks_are_deterministic_and_render_as_text_and_html():
    a, b = checks.check_ik_up(ik_down), checks.check_ik_up(ik_down)
    assert str(a) == str(b) == repr(a)
    assert a._repr_html_() == b._repr_html_()
    html = a._repr_html_()
    assert "course-check-failed" in html and "Not right yet" in html
    todo = checks.check_ik_up(stub)._repr_html_()
    assert "course-check-todo" in todo and "<code>ik_up</code>" in todo
    tricky = CheckResult("x", "failed", "a < b & `c`")
    assert "a &lt; b &amp; <code>c</code>" in tricky._repr_html_()
    with pytest.raises(ValueError, match="state"):
        CheckResult("x", "maybe", "")


# --------------------------------------------------------------------------------------
# Strict mode, for nbgrader's autograder
# --------------------------------------------------------------------------------------


def test_default_mode_never_raises(monkeypatch):
    monkeypatch.delenv(checks.STRICT_ENV, raising=False)
    assert checks.check_forward(stub).state == "todo"
    assert checks.check_forward(forward_plus).state == "failed"


def test_strict_mode_raises_unless_passed(monkeypatch):
    monkeypatch.setenv(checks.STRICT_ENV, "1")
    with pytest.raises(CheckFailed, match="(?i)not attempted yet"):
        checks.check_forward(stub)
    with pytest.raises(AssertionError, match="alpha - beta") as info:
        checks.check_forward(forward_plus)
    assert info.value.result.state == "failed"
    # IPython renders only the message, not a traceback into course_lib
    assert info.value._render_traceback_() == [f"CheckFailed: {info.value.result}"]
    assert checks.check_forward(forward).passed


def test_assert_passed():
    assert checks.check_forward(forward).assert_passed().passed
    with pytest.raises(CheckFailed, match=r"\[forward\] Not attempted yet"):
        checks.check_forward(stub).assert_passed()


# --------------------------------------------------------------------------------------
# The checks' own references agree with the library, and the test inputs are sound
# --------------------------------------------------------------------------------------


def test_wave_reference_is_the_library_wavefront_on_square_grids():
    for _, occ, goal in nb06._wave_grids():
        mine = nb06._wave_labels(occ, goal)
        assert np.array_equal(mine, label_wavefront(occ, goal))
        if occ.shape[0] == occ.shape[1]:
            cs = CSpace.from_occupancy(occ)
            assert np.array_equal(mine, wavefront(cs, cs.q_of(*goal)))
    # the test grids exercise what they are meant to: a sealed pocket, a diagonal-only gap
    labels = [nb06._wave_labels(occ, goal) for _, occ, goal in nb06._wave_grids()]
    assert (labels[0] == 0).any() and (labels[2] == 0).any()
    four = bfs_labels(nb06._wave_grids()[1][1], (0, 0), FOUR)
    assert four[6, 0] == 0 and labels[1][6, 0] > 2


def test_repulsive_reference_is_the_library_force_and_minus_the_gradient():
    occ = np.zeros((36, 36), dtype=bool)
    occ[18, 18] = True
    cs = CSpace.from_occupancy(occ)
    qk = cs.q_of(18, 18)
    field = PotentialField(cs, goal=(0.5, 0.5), zeta=0.0, eta=0.7, rho0=0.6)
    rng = np.random.default_rng(0)
    for _ in range(20):
        q = qk + rng.uniform(-0.5, 0.5, size=2)
        assert np.allclose(nb03._f_rep(q, qk, 0.7, 0.6), field.force(q), rtol=1e-9, atol=1e-12)
        assert math.isclose(nb03._u_rep(q, qk, 0.7, 0.6), float(field.potential(q)), rel_tol=1e-9)
        numeric = nb03._minus_numeric_gradient(lambda x: nb03._u_rep(x, qk, 0.7, 0.6), q, 1e-6)
        assert np.allclose(nb03._f_rep(q, qk, 0.7, 0.6), numeric, rtol=1e-5, atol=1e-8)


def test_cspace_check_has_no_near_ties():
    """No configuration of the 30/15 deg grids is within 1e-6 of touching anything, so any
    correct implementation (own geometry, other float order) agrees cell for cell."""
    arm, ws = nb02._CS_ARM, nb02._CS_WORKSPACE
    eps = 1e-6

    def grown(e):
        obstacles = []
        for ob in ws.obstacles:
            if isinstance(ob, Circle):
                obstacles.append(Circle(ob.center, ob.radius + e))
            else:
                obstacles.append(Rectangle(ob.xmin - e, ob.xmax + e, ob.ymin - e, ob.ymax + e))
        x0, x1, y0, y1 = ws.bounds
        return Workspace((x0 + e, x1 - e, y0 + e, y1 - e), obstacles)

    for res in (30, 15):
        plain = build_cspace(arm, ws, res).occupied
        assert np.array_equal(plain, build_cspace(arm, grown(eps), res).occupied)
        assert np.array_equal(plain, build_cspace(arm, grown(-eps), res).occupied)


def test_collision_configs_cover_every_kind_of_collision():
    arm, ws = nb02._CS_ARM, nb02._CS_WORKSPACE
    reasons = {nb02._collision_reason(arm, ws, a, b) for a, b in nb02._collide_configs()}
    for words in ("link 1 (base to elbow) touches the circle", "link 2 touches", "link 2 leaves"):
        assert any(words in r for r in reasons), reasons
    assert "both links stay inside the box and clear of the obstacles" in reasons
    for a, b in nb02._collide_configs()[:20]:
        expected = bool(collides(arm, ws, a, b))
        assert (nb02._collision_reason(arm, ws, a, b).startswith("both")) == (not expected)


def test_descend_cases_cover_every_status():
    statuses = {
        gradient_descent(field, start, step, n, window=10, min_progress=0.3).status
        for _, field, start, step, n in nb04._descend_fields()
    }
    assert statuses == {"reached", "local_minimum", "collision", "max_iterations"}


def test_local_minimum_cases_have_both_verdicts_and_no_threshold_ties():
    verdicts = set()
    for _, path, step, window, progress in nb04._local_minimum_cases():
        verdict, net = nb04._is_local_minimum(path, step, window, progress)
        verdicts.add(verdict)
        if net is not None:
            assert abs(net - progress * window * step) > 1e-6
    assert verdicts == {True, False}


# --------------------------------------------------------------------------------------
# Checks that need the course's scenarios
# --------------------------------------------------------------------------------------


@needs_scenarios
def test_find_trap():
    result = checks.check_find_trap(find_trap)
    assert result.passed, str(result)
    assert "local minimum" in result.message
    r = checks.check_find_trap(find_trap_path1)
    assert r.state == "failed" and "'reached'" in r.message, r.message
    r = checks.check_find_trap(find_trap_given)
    assert r.state == "failed" and "LOCAL_MINIMUM itself" in r.message
    r = checks.check_find_trap(find_trap_other_workspace)
    assert r.state == "failed" and "workspace" in r.message
    r = checks.check_find_trap(lambda: 42)
    assert r.state == "failed" and "expected a Scenario" in r.message
