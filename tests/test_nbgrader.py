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
