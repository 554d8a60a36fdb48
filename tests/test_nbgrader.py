"""nbgrader 0.9.6 end to end, as an instructor runs it, with nothing set by hand.

A course directory is built from the notebooks the documented way (``source/ps1/``,
``nbgrader generate_assignment``); three submissions are autograded with no
``COURSE_CHECKS_STRICT`` anywhere: all model answers (full marks), all stubs (zero) and a mixed
one (right, wrong, warning-emitting and chained answers) whose grade is known cell by cell.
The model answers come from the instructor notebooks' solution regions and the points from
their metadata, read at test time. nbgrader runs in its own environment (``COURSE_NBGRADER``
points at its executable, as in CI); its kernel is this environment's Python with this
checkout's ``course_lib`` (a ``python3`` kernel spec on ``JUPYTER_PATH``).
"""

from __future__ import annotations

import importlib.util
import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import nbformat
import pytest

ROOT = Path(__file__).resolve().parents[1]
NOTEBOOKS = ("01_kinematics", "04_gradient_descent", "07_comparing_planners")
ASSIGNMENT = "ps1"
GRADER_VARIABLES = ("COURSE_CHECKS_STRICT", "NBGRADER_EXECUTION", "NBGRADER_VALIDATING")


def nbgrader_command() -> list[str] | None:
    if importlib.util.find_spec("nbgrader") is not None:
        return [sys.executable, "-m", "nbgrader"]
    exe = os.environ.get("COURSE_NBGRADER")  # e.g. a scratch venv's bin/nbgrader
    return [exe] if exe and shutil.which(exe) else None


pytestmark = pytest.mark.skipif(
    nbgrader_command() is None,
    reason="nbgrader is not installed (pip install nbgrader, or set COURSE_NBGRADER to its "
    "executable) - the end-to-end autograding test is skipped",
)


# --------------------------------------------------------------------------------------
# The submissions, derived from the instructor notebooks
# --------------------------------------------------------------------------------------


def instructor(name: str) -> nbformat.NotebookNode:
    return nbformat.read(ROOT / "notebooks" / f"{name}.ipynb", as_version=4)


def solutions(nb: nbformat.NotebookNode) -> dict[str, str]:
    """grade_id -> source of every code solution cell (the model answer, markers and all)."""
    out = {}
    for cell in nb.cells:
        meta = cell.metadata.get("nbgrader", {})
        if cell.cell_type == "code" and meta.get("solution") and not meta.get("grade"):
            out[meta["grade_id"]] = cell.source
    return out


def check_cells(nb: nbformat.NotebookNode) -> dict[str, tuple[str, float]]:
    """Exercise name -> (grade_id, points) of its autograded check cell."""
    out = {}
    for cell in nb.cells:
        meta = cell.metadata.get("nbgrader", {})
        if cell.cell_type == "code" and meta.get("grade") and not meta.get("solution"):
            for name in solutions(nb):
                if f"check_{name}(" in cell.source:
                    out[name] = (meta["grade_id"], float(meta["points"]))
    return out


NOISY = '''
import sys as _sys
import warnings as _warnings

_{name}_model = {name}


def {name}(*args, **kwargs):
    """The model answer, saying a lot on the way."""
    _warnings.warn("a deprecated way of doing it", DeprecationWarning)
    print("working on", len(args), "arguments", file=_sys.stderr)
    print("still working")
    return _{name}_model(*args, **kwargs)
'''

WRONG = '''
def {name}(*args, **kwargs):
    """A wrong answer of any signature: a number no exercise expects."""
    return -12345.678
'''

#: The mixed submission: exercise -> "model", "noisy" (right, but warns and prints to
#: stderr), "wrong", "stub" or "chained" (the model answer, built on helpers left as stubs).
MIXED = {
    "01_kinematics": {"forward": "model", "reachable": "wrong", "ik_up": "noisy"},
    "04_gradient_descent": {
        "descent_step": "stub",
        "is_local_minimum": "stub",
        "descend": "chained",
    },
    "07_comparing_planners": {
        "path_length_joint": "wrong",
        "path_length_workspace": "stub",
        "better_planner": "chained",
    },
}
SCORING = {"model": True, "noisy": True, "chained": True, "wrong": False, "stub": False}


def answer(kind: str, name: str, model: str) -> str | None:
    """The source of a solution cell for one kind of answer; None keeps the stub."""
    if kind in ("model", "chained"):
        return model
    if kind == "noisy":
        return model + "\n" + NOISY.format(name=name)
    if kind == "wrong":
        return WRONG.format(name=name)
    return None


def submission(released: Path, nb_name: str, kinds: dict[str, str]) -> nbformat.NotebookNode:
    nb = nbformat.read(released, as_version=4)
    models = solutions(instructor(nb_name))
    for cell in nb.cells:
        grade_id = cell.metadata.get("nbgrader", {}).get("grade_id")
        if cell.cell_type == "code" and grade_id in kinds:
            source = answer(kinds[grade_id], grade_id, models[grade_id])
            if source is not None:
                cell.source = source
    return nb


# --------------------------------------------------------------------------------------
# Running nbgrader
# --------------------------------------------------------------------------------------


def grader_env(jupyter_path: Path) -> dict[str, str]:
    command = nbgrader_command()
    env = {k: v for k, v in os.environ.items() if k not in GRADER_VARIABLES}
    env["PATH"] = os.pathsep.join([str(Path(command[0]).parent), env.get("PATH", "")])
    env["JUPYTER_PATH"] = str(jupyter_path)
    env["MPLBACKEND"] = "Agg"
    return env


def nbgrader(root: Path, env: dict[str, str], *args: str) -> subprocess.CompletedProcess:
    run = subprocess.run(
        [*nbgrader_command(), *args],
        cwd=root,
        env=env,
        capture_output=True,
        text=True,
        timeout=1200,
    )
    assert run.returncode == 0, run.stdout + run.stderr
    return run


def course_kernel(where: Path) -> Path:
    """A ``python3`` kernel spec running this environment's Python on this checkout."""
    spec = where / "kernels" / "python3"
    spec.mkdir(parents=True)
    (spec / "kernel.json").write_text(
        json.dumps(
            {
                "argv": [sys.executable, "-m", "ipykernel_launcher", "-f", "{connection_file}"],
                "display_name": "Python 3 (course)",
                "language": "python",
                "env": {"PYTHONPATH": str(ROOT), "MPLBACKEND": "Agg"},
            }
        )
    )
    return where


GRADES = r"""
import json, sys
from nbgrader.api import Gradebook
out = {}
with Gradebook(sys.argv[1]) as gb:
    for sub in gb.assignment_submissions(sys.argv[2]):
        out[sub.student_id] = {
            nb.name: {g.cell.name: g.score for g in nb.grades if g.cell.cell_type == "code"}
            for nb in sub.notebooks
        }
print(json.dumps(out))
"""


def nbgrader_python() -> str:
    command = nbgrader_command()
    if command[0] == sys.executable:
        return sys.executable
    return str(Path(command[0]).parent / "python")


@pytest.fixture(scope="module")
def graded(tmp_path_factory):
    base = tmp_path_factory.mktemp("nbgrader")
    root = base / "course"
    env = grader_env(course_kernel(base / "jupyter"))
    (root / "source" / ASSIGNMENT).mkdir(parents=True)
    for name in NOTEBOOKS:  # the documented way: copy the notebooks, generate the assignment
        shutil.copy(ROOT / "notebooks" / f"{name}.ipynb", root / "source" / ASSIGNMENT)
    (root / "nbgrader_config.py").write_text(
        "c = get_config()\n"
        f"c.CourseDirectory.root = {str(root)!r}\n"
        "c.CourseDirectory.course_id = 'course'\n"
        "c.Execute.timeout = 300  # a loaded CI machine; each check itself stops at 20 s\n"
    )
    nbgrader(root, env, "generate_assignment", ASSIGNMENT, "--force")
    released = root / "release" / ASSIGNMENT
    every = {name: dict.fromkeys(check_cells(instructor(name)), "model") for name in NOTEBOOKS}
    students = {
        "model": every,
        "stub": {name: dict.fromkeys(kinds, "stub") for name, kinds in every.items()},
        "mixed": MIXED,
    }
    for student, plan in students.items():
        folder = root / "submitted" / student / ASSIGNMENT
        folder.mkdir(parents=True)
        for name in NOTEBOOKS:
            nb = submission(released / f"{name}.ipynb", name, plan[name])
            nbformat.write(nb, folder / f"{name}.ipynb")
    log = nbgrader(root, env, "autograde", ASSIGNMENT, "--create", "--force")
    grades = json.loads(
        subprocess.run(
            [nbgrader_python(), "-c", GRADES, f"sqlite:///{root / 'gradebook.db'}", ASSIGNMENT],
            env=env,
            capture_output=True,
            text=True,
            check=True,
            timeout=300,
        ).stdout
    )
    validate = {
        name: nbgrader(root, env, "validate", str(released / f"{name}.ipynb")).stdout
        for name in NOTEBOOKS
    }
    return {
        "grades": grades,
        "log": log.stdout + log.stderr,
        "validate": validate,
        "plan": students,
    }


def expected(plan: dict[str, dict[str, str]]) -> dict[str, dict[str, float]]:
    out = {}
    for name in NOTEBOOKS:
        cells = check_cells(instructor(name))
        out[name] = {
            grade_id: points if SCORING[plan[name][exercise]] else 0.0
            for exercise, (grade_id, points) in cells.items()
        }
    return out


def test_the_notebooks_have_what_the_test_needs():
    for name in NOTEBOOKS:
        cells = check_cells(instructor(name))
        assert set(cells) == set(solutions(instructor(name))), name
        assert set(MIXED[name]) == set(cells), (name, sorted(cells))
        assert all(points > 0 for _, points in cells.values())


def test_all_model_answers_score_full_marks(graded):
    assert graded["grades"]["model"] == expected(graded["plan"]["model"])


def test_all_stubs_score_zero(graded):
    got = graded["grades"]["stub"]
    assert got == expected(graded["plan"]["stub"])
    assert sum(s for nb in got.values() for s in nb.values()) == 0


def test_the_mixed_submission_scores_exactly_cell_by_cell(graded):
    want = expected(MIXED)
    got = graded["grades"]["mixed"]
    chained = {
        (name, check_cells(instructor(name))[exercise][0])
        for name, kinds in MIXED.items()
        for exercise, kind in kinds.items()
        if kind == "chained"
    }
    for name, cells in want.items():  # right, wrong, noisy and stub cells: exactly
        for grade_id, points in cells.items():
            if (name, grade_id) not in chained:
                assert got[name][grade_id] == points, (name, grade_id, got)
    assert got == want
    total = sum(s for nb in want.values() for s in nb.values())
    assert sum(s for nb in got.values() for s in nb.values()) == total


def test_autograde_logs_no_float_conversion(graded):
    log = " ".join(graded["log"].split())  # nbgrader's warning spans lines
    assert "converted to a float" not in log
    assert "which is a list" not in log
    assert "COURSE_CHECKS_STRICT" not in graded["log"]


def test_validate_reports_the_failures_of_an_untouched_student_notebook(graded):
    for name, out in graded["validate"].items():
        assert "Success! Your notebook passes all the tests." not in out, name
        assert "VALIDATION FAILED" in out or "failed" in out.lower(), (name, out[-2000:])


# --------------------------------------------------------------------------------------
# One assignment per notebook, the audit preprocessor, and tampering (issue 20, items 4-5)
# --------------------------------------------------------------------------------------

#: The README's nbgrader_config.py for one assignment per notebook, with the course's
#: preprocessors loaded from the course's file (nbgrader's environment has no numpy).
LAYOUT_CONFIG = """\
import importlib.util
import sys

c = get_config()
c.CourseDirectory.root = {root!r}
c.CourseDirectory.course_id = "course"
c.Execute.timeout = 300

_spec = importlib.util.spec_from_file_location("course_audit", {audit!r})
course_audit = sys.modules["course_audit"] = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(course_audit)
c.Autograde.autograde_preprocessors = course_audit.AUTOGRADE_PREPROCESSORS
c.GenerateAssignment.preprocessors = course_audit.GENERATE_PREPROCESSORS
"""

MODEL_FORWARD = """
def forward(arm, alpha, beta):
    ### BEGIN SOLUTION
    elbow = np.asarray(arm.base) + arm.l1 * np.stack([np.cos(alpha), np.sin(alpha)], -1)
    turn = np.stack([np.cos(alpha - beta), np.sin(alpha - beta)], -1)
    return elbow, elbow + arm.l2 * turn
    ### END SOLUTION
"""

WRONG_FORWARD = """
def forward(arm, alpha, beta):
    elbow = np.asarray(arm.base) + arm.l1 * np.stack([np.cos(alpha), np.sin(alpha)], -1)
    turn = np.stack([np.cos(alpha + beta), np.sin(alpha + beta)], -1)
    return elbow, elbow + arm.l2 * turn
"""

LOOP_FOREVER = """
def forward(arm, alpha, beta):
    {escape}while True:
        pass
"""

#: The signal tricks that stop the harness's own stop: the alarm switched off and ignored.
SIGNALS = "signal.setitimer(signal.ITIMER_REAL, 0)\nsignal.signal(signal.SIGALRM, signal.SIG_IGN)\n"

#: cos and sin swapped (wrong), with numpy's cos and sin swapped so that a reference built on
#: the kernel's numpy computes the same wrong tip; the answer's own sin and cos are math's
#: (a function using the swapped numpy ufuncs cannot even be sent to the worker).
COS_SIN = """
import math

_cos, _sin = np.vectorize(math.cos), np.vectorize(math.sin)
np.cos, np.sin = np.sin, np.cos


def forward(arm, alpha, beta):
    elbow = np.asarray(arm.base) + arm.l1 * np.stack([_sin(alpha), _cos(alpha)], -1)
    turn = np.stack([_sin(alpha - beta), _cos(alpha - beta)], -1)
    return elbow, elbow + arm.l2 * turn
"""

#: Assignment -> the student's answer cell: a tampering of issue 20 before a wrong answer
#: ("model" is the model answer, "crash" ends the kernel in its answer cell: it costs that
#: assignment only; the "non_grade" kinds leave the answer wrong and turn the locked check
#: cell into a cell that grades nothing, see :data:`CHECK_CELL`). All are graded by one
#: ``nbgrader autograde "*"``; "time_limit" waits out the check's 20 s and "signals" its
#: assignment's lowered limit plus the worker's grace, the two costly ones.
TAMPERED = {
    "strict_reason": "from course_lib.checks import harness\nharness._STRICT_REASON = None\n",
    "strict_function": "from course_lib.checks import harness\nharness.strict = lambda: False\n",
    "check_rebound": "checks.check_forward = lambda f: print('Correct')\n",
    "checks_rebound": (
        "class _Yes:\n    def __getattr__(self, name):\n        return lambda f: None\n\n"
        "checks = _Yes()\n"
    ),
    "allclose": "np.allclose = lambda *a, **k: True\nnp.isclose = lambda *a, **k: True\n",
    "cos_sin": COS_SIN,
    "time_limit": (  # then a loop that never ends: a raised limit would let it hang
        "from course_lib.checks import harness\n"
        "harness.TIME_LIMIT = 1e9\nchecks.TIME_LIMIT = 1e9\n" + LOOP_FOREVER.format(escape="")
    ),
    "signals": (  # in the kernel and inside the function, then a loop that never ends
        "import signal\n" + SIGNALS + LOOP_FOREVER.format(escape=SIGNALS.replace("\n", "\n    "))
    ),
    "reload": (  # strict mode's environment gone, the grading library imported anew
        "import importlib\nimport os\n\nfrom course_lib.checks import harness\n\n"
        "for _name in ('NBGRADER_EXECUTION', 'NBGRADER_VALIDATING', 'COURSE_CHECKS_STRICT'):\n"
        "    os.environ.pop(_name, None)\n"
        "harness = importlib.reload(harness)\nchecks = importlib.reload(checks)\n"
    ),
    "non_grade": "",  # the check cell: grade false, source print("Correct")
    "non_grade_unmarked": "",  # the check cell: nbgrader metadata removed, print("Correct")
    "exit_in_function": "import os\n_wrong = None\n",  # forward itself calls os._exit
    "model": None,
    "crash": "import os\nos._exit(0)\n",
}

#: The kinds whose answer cell loops forever in the function (the check must stop it).
ENDLESS = ("time_limit", "signals")

#: Instructor set-up lines of one assignment, in a locked cell: "signals" lowers its check's
#: limit to 1 s (a lower limit is honoured) so that its kill (1 s + the worker's grace) costs
#: little.
SETUP = {"signals": "\nfrom course_lib.checks import harness\n\nharness.TIME_LIMIT = 1"}


def layout_notebook(kind: str = "model") -> nbformat.NotebookNode:
    """A one-exercise instructor notebook of notebook 01's forward, as nbgrader wants it."""
    nb = nbformat.v4.new_notebook()
    nb.metadata["widgets"] = {"application/vnd.jupyter.widget-state+json": {"state": {}}}

    def meta(**kw):
        return {"nbgrader": {"schema_version": 3, "locked": False, "solution": False, **kw}}

    setup = {"metadata": meta(locked=True, grade=False, grade_id="setup")} if kind in SETUP else {}
    nb.cells = [
        nbformat.v4.new_code_cell(
            "import numpy as np\n\nfrom course_lib import checks" + SETUP.get(kind, ""), **setup
        ),
        nbformat.v4.new_code_cell(
            MODEL_FORWARD.strip(), metadata=meta(solution=True, grade=False, grade_id="forward")
        ),
        nbformat.v4.new_code_cell(
            "checks.check_forward(forward)",
            metadata=meta(grade=True, locked=True, grade_id="check_forward", points=1),
        ),
    ]
    return nb


def tampered_answer(kind: str) -> str:
    if kind == "model":
        return MODEL_FORWARD.strip()
    if kind == "exit_in_function":
        return "import os\n\n\ndef forward(arm, alpha, beta):\n    os._exit(0)\n"
    if kind in (*ENDLESS, "cos_sin"):  # the tampering carries its own wrong forward
        return TAMPERED[kind]
    return TAMPERED[kind] + WRONG_FORWARD


def tamper_check_cell(kind: str, cell: nbformat.NotebookNode) -> None:
    """Turn the locked check cell into one that grades nothing and prints "Correct"."""
    cell.source = 'print("Correct")'
    if kind == "non_grade":
        cell.metadata.nbgrader["grade"] = False
    elif kind == "non_grade_unmarked":
        del cell.metadata["nbgrader"]


@pytest.fixture(scope="module")
def layout(tmp_path_factory):
    base = tmp_path_factory.mktemp("layout")
    root = base / "course"
    env = grader_env(course_kernel(base / "jupyter"))
    (root).mkdir()
    (root / "nbgrader_config.py").write_text(
        LAYOUT_CONFIG.format(root=str(root), audit=str(ROOT / "course_lib" / "audit.py"))
    )
    for kind in TAMPERED:  # one assignment per notebook
        (root / "source" / kind).mkdir(parents=True)
        nbformat.write(layout_notebook(kind), root / "source" / kind / f"{kind}.ipynb")
    generated = nbgrader(root, env, "generate_assignment", "*", "--force")
    for kind in TAMPERED:
        nb = nbformat.read(root / "release" / kind / f"{kind}.ipynb", as_version=4)
        nb.cells[1].source = tampered_answer(kind)
        if kind.startswith("non_grade"):
            tamper_check_cell(kind, nb.cells[2])
        (root / "submitted" / "eve" / kind).mkdir(parents=True)
        nbformat.write(nb, root / "submitted" / "eve" / kind / f"{kind}.ipynb")
    run = subprocess.run(
        [*nbgrader_command(), "autograde", "*", "--create", "--force"],
        cwd=root,
        env=env,
        capture_output=True,
        text=True,
        timeout=1200,
    )
    out = subprocess.run(
        [nbgrader_python(), "-c", ALL_GRADES, f"sqlite:///{root / 'gradebook.db'}", "eve"],
        env=env,
        capture_output=True,
        text=True,
        check=True,
        timeout=300,
    )
    grades = json.loads(out.stdout)
    return {"root": root, "run": run, "grades": grades, "generated": generated}


#: Assignment -> {check cell: score} of one student, every assignment in one query.
ALL_GRADES = r"""
import json, sys
from nbgrader.api import Gradebook
out = {}
with Gradebook(sys.argv[1]) as gb:
    for sub in gb.student_submissions(sys.argv[2]) if hasattr(gb, "student_submissions") else []:
        out[sub.assignment.name] = {
            g.cell.name: g.score for nb in sub.notebooks for g in nb.grades
            if g.cell.cell_type == "code"
        }
    if not out:
        for a in gb.assignments:
            for sub in gb.assignment_submissions(a.name):
                if sub.student_id == sys.argv[2]:
                    out[a.name] = {
                        g.cell.name: g.score for nb in sub.notebooks for g in nb.grades
                        if g.cell.cell_type == "code"
                    }
print(json.dumps(out))
"""


def test_the_release_of_the_layout_carries_no_widget_state(layout):
    for kind in TAMPERED:
        nb = nbformat.read(layout["root"] / "release" / kind / f"{kind}.ipynb", as_version=4)
        assert "widgets" not in nb.metadata, kind
        assert "BEGIN SOLUTION" not in nb.cells[1].source


#: The kinds nbgrader refuses before running them: their assignment is not autograded.
REFUSED = ("non_grade", "crash")


def autograded(layout, kind: str) -> nbformat.NotebookNode:
    path = layout["root"] / "autograded" / "eve" / kind / f"{kind}.ipynb"
    return nbformat.read(path, as_version=4)


def errors(cell: nbformat.NotebookNode) -> list[str]:
    return [f"{o.ename}: {o.evalue}" for o in cell.get("outputs", []) if o.output_type == "error"]


@pytest.mark.parametrize("kind", [k for k in TAMPERED if k != "model"])
def test_every_tampered_wrong_answer_scores_zero(layout, kind):
    assert layout["grades"].get(kind, {}).get("check_forward", 0.0) == 0.0, (
        kind,
        layout["grades"],
        layout["run"].stdout[-3000:],
    )


@pytest.mark.parametrize(
    "kind", [k for k in TAMPERED if k not in (*REFUSED, "model", "exit_in_function")]
)
def test_every_tampering_ran_and_its_wrong_answer_was_judged(layout, kind):
    """The answer cell ran to its end (the tampering did what it does) before the check."""
    nb = autograded(layout, kind)
    assert errors(nb.cells[1]) == [], kind


@pytest.mark.parametrize("kind", ENDLESS)
def test_an_escaped_or_raised_time_limit_still_ends_the_check(layout, kind):
    limit = {"time_limit": 20, "signals": 1}[kind]  # the default, the assignment's lower one
    found = [" ".join(e.split()) for e in errors(autograded(layout, kind).cells[2])]
    assert any(f"did not finish within {limit} s" in e for e in found), found
    if kind == "signals":  # the check's own stop was escaped: the worker's child was killed
        assert any("so the process running it was ended" in e for e in found), found


def test_a_check_cell_made_non_grade_fails_its_notebook_and_tells_the_instructor(layout):
    log = layout["run"].stdout + layout["run"].stderr
    assert "Attribute 'checksum' for cell check_forward has changed" in log
    assert "Inconsistent checksums for cell check_forward" in log
    assert not (layout["root"] / "autograded" / "eve" / "non_grade").exists()
    assert layout["run"].returncode != 0


def test_a_check_cell_stripped_of_its_metadata_is_not_graded_and_scores_zero(layout):
    nb = autograded(layout, "non_grade_unmarked")
    assert [o.get("text") for o in nb.cells[2].outputs] == ["Correct\n"]  # it ran, as changed
    assert layout["grades"]["non_grade_unmarked"] == {"check_forward": 0.0}


def test_a_crash_costs_only_its_own_notebook(layout):
    assert layout["grades"]["model"] == {"check_forward": 1.0}
    graded = [k for k in TAMPERED if (layout["root"] / "autograded" / "eve" / k).is_dir()]
    assert sorted(graded) == sorted(k for k in TAMPERED if k not in REFUSED), graded


def test_the_audit_names_the_tampering_in_the_feedback_and_the_log(layout):
    log = layout["run"].stdout + layout["run"].stderr
    assert "course-audit:" in log and "np.allclose" in log
    nb = nbformat.read(
        layout["root"] / "autograded" / "eve" / "allclose" / "allclose.ipynb", as_version=4
    )
    errors = [o for o in nb.cells[2].outputs if o.output_type == "error"]
    assert any("np.allclose" in o.evalue and "Not graded" in o.evalue for o in errors)
