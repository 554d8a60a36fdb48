"""The release tool: student versions keep no solution, no hidden test and no output, never
overwrite a student's work by accident, and run top to bottom with every check "not
attempted yet"."""

from __future__ import annotations

import asyncio
import ctypes
import importlib.util
import json
import os
import re
import shutil
import signal
import subprocess
import sys
import tempfile
from pathlib import Path

import aio
import nbformat
import pytest
from nbformat.v4 import new_code_cell, new_markdown_cell, new_notebook, new_output

from course_lib import checks
from course_lib.release import CODE_STUB, TEXT_STUB, ReleaseError, main, release_notebook

REPO = Path(__file__).resolve().parents[1]
NOTEBOOKS = REPO / "notebooks"
MARKERS = ("BEGIN SOLUTION", "END SOLUTION", "BEGIN HIDDEN TESTS", "END HIDDEN TESTS")

# Lines of the fixture's solutions and hidden tests: none may survive a release.
SECRET_LINES = [
    "e = np.stack([xb + arm.l1 * np.cos(alpha), yb + arm.l1 * np.sin(alpha)], axis=-1)",
    "t = e + arm.l2 * np.stack([np.cos(alpha - beta), np.sin(alpha - beta)], axis=-1)",
    "d = math.hypot(x - arm.base[0], y - arm.base[1])",
    "return abs(arm.l1 - arm.l2) <= d <= arm.l1 + arm.l2",
    "assert checks.check_forward(forward).passed  # hidden",
    "The tip moves on a circle of radius l2 around the elbow.",
]
IMPORTS = "import math\n\nimport numpy as np\n\nfrom course_lib import checks"
SECRET_OUTPUT = "tip at (85.0, 10.0) -- SECRET OUTPUT"


def solution_meta(grade_id, *, grade=False, points=None):
    meta = {
        "grade": grade,
        "grade_id": grade_id,
        "locked": False,
        "schema_version": 3,
        "solution": True,
        "task": False,
    }
    if grade:
        meta["points"] = points
    return {"nbgrader": meta}


def check_meta(grade_id, points=1):
    return {
        "nbgrader": {
            "grade": True,
            "grade_id": grade_id,
            "locked": True,
            "points": points,
            "schema_version": 3,
            "solution": False,
            "task": False,
        }
    }


def fixture_notebook() -> nbformat.NotebookNode:
    """A small exercise notebook as the course writes them: two exercises with checks."""
    nb = new_notebook()
    nb.metadata["kernelspec"] = {
        "name": "python3",
        "display_name": "Python 3",
        "language": "python",
    }
    nb.metadata["language_info"] = {"name": "python"}
    nb.metadata["widgets"] = {
        "application/vnd.jupyter.widget-state+json": {
            "state": {"abc": {"model_name": "IntSliderModel", "state": {"value": 42}}},
            "version_major": 2,
            "version_minor": 0,
        }
    }
    nb.metadata["celltoolbar"] = "Create Assignment"
    forward = new_code_cell(
        "def forward(arm, alpha, beta):\n"
        '    """The elbow and tip positions, each (M, 2)."""\n'
        "    ### BEGIN SOLUTION\n"
        "    xb, yb = arm.base\n"
        f"    {SECRET_LINES[0]}\n"
        f"    {SECRET_LINES[1]}\n"
        "    return e, t\n"
        "    ### END SOLUTION",
        metadata=solution_meta("forward"),
        execution_count=3,
        outputs=[new_output("stream", name="stdout", text=SECRET_OUTPUT + "\n")],
    )
    check_forward = new_code_cell(
        "### BEGIN HIDDEN TESTS\n"
        f"{SECRET_LINES[4]}\n"
        "### END HIDDEN TESTS\n"
        "checks.check_forward(forward)",
        metadata=check_meta("check_forward"),
        execution_count=4,
        outputs=[
            new_output(
                "execute_result",
                data={"text/plain": "[forward] Correct: ..."},
                execution_count=4,
            )
        ],
    )
    reachable = new_code_cell(
        "def reachable(arm, x, y):\n"
        "    ### BEGIN SOLUTION\n"
        f"    {SECRET_LINES[2]}\n"
        f"    {SECRET_LINES[3]}\n"
        "    ### END SOLUTION",
        metadata=solution_meta("reachable"),
    )
    slider = new_code_cell(
        "import ipywidgets\nipywidgets.IntSlider(42)",
        execution_count=6,
        outputs=[
            new_output(
                "display_data",
                data={
                    "text/plain": "IntSlider(value=42)",
                    "application/vnd.jupyter.widget-view+json": {
                        "model_id": "abc",
                        "version_major": 2,
                        "version_minor": 0,
                    },
                },
            )
        ],
    )
    slider.metadata["scrolled"] = True
    nb.cells = [
        new_markdown_cell("# Fixture\nTwo exercises, easy to hard."),
        new_code_cell(
            "import math\n\nimport numpy as np\n\nfrom course_lib import checks", execution_count=1
        ),
        forward,
        check_forward,
        reachable,
        new_code_cell("checks.check_reachable(reachable)", metadata=check_meta("check_reachable")),
        new_markdown_cell(
            "Why is the tip's path a circle when only beta turns?\n\n"
            "### BEGIN SOLUTION\n"
            f"{SECRET_LINES[5]}\n"
            "### END SOLUTION",
            metadata=solution_meta("why_circle", grade=True, points=1),
        ),
        slider,
    ]
    return nb


def write(nb, path: Path) -> Path:
    path.parent.mkdir(parents=True, exist_ok=True)
    nbformat.write(nb, path)
    return path


def cell_sources(nb) -> str:
    return "\n".join(c.source for c in nb.cells)


# --------------------------------------------------------------------------------------
# release_notebook
# --------------------------------------------------------------------------------------


def test_released_notebook_keeps_no_solution_hidden_test_or_output():
    source = fixture_notebook()
    before = json.dumps(source, sort_keys=True)
    student = release_notebook(source)
    assert json.dumps(source, sort_keys=True) == before  # the input is not changed
    text = cell_sources(student)
    for line in SECRET_LINES:
        assert line not in text
    for marker in MARKERS:
        assert marker not in text
    for cell in student.cells:
        if cell.cell_type == "code":
            assert cell.outputs == []
            assert cell.execution_count is None
        assert "scrolled" not in cell.metadata
    assert SECRET_OUTPUT not in json.dumps(student)
    assert "widgets" not in student.metadata
    assert "widget-state" not in json.dumps(student)
    assert "celltoolbar" not in student.metadata
    nbformat.validate(student)


def test_solution_regions_become_nbgrader_stubs_at_their_indentation():
    student = release_notebook(fixture_notebook())
    forward = student.cells[2].source
    assert forward == (
        'def forward(arm, alpha, beta):\n    """The elbow and tip positions, each (M, 2)."""\n'
        "    # YOUR CODE HERE\n    raise NotImplementedError()"
    )
    assert student.cells[3].source == "checks.check_forward(forward)"
    assert student.cells[6].source == (
        "Why is the tip's path a circle when only beta turns?\n\n" + TEXT_STUB
    )
    # code outside the regions is untouched
    assert (
        student.cells[1].source
        == "import math\n\nimport numpy as np\n\nfrom course_lib import checks"
    )


def test_check_cells_are_locked_and_nbgrader_metadata_kept():
    student = release_notebook(fixture_notebook())
    check = student.cells[3].metadata
    assert check["editable"] is False and check["deletable"] is False
    assert check["nbgrader"]["grade_id"] == "check_forward"
    assert student.cells[2].metadata["deletable"] is False
    assert "editable" not in student.cells[2].metadata  # the student must edit solutions


def test_a_solution_cell_without_markers_becomes_the_stub():
    nb = new_notebook()
    nb.cells = [
        new_code_cell("answer = 42", metadata=solution_meta("answer")),
        new_markdown_cell("Because.", metadata=solution_meta("why", grade=True, points=1)),
    ]
    student = release_notebook(nb)
    assert student.cells[0].source == CODE_STUB
    assert student.cells[1].source == TEXT_STUB


@pytest.mark.parametrize(
    ("source", "meta", "words"),
    [
        ("### BEGIN SOLUTION\nx = 1", solution_meta("a"), "never closed"),
        ("x = 1\n### END SOLUTION", solution_meta("a"), "without 'BEGIN SOLUTION'"),
        (
            "### BEGIN SOLUTION\n### BEGIN SOLUTION\n### END SOLUTION",
            solution_meta("a"),
            "inside another",
        ),
        ("### BEGIN HIDDEN TESTS\nassert True", check_meta("a"), "never closed"),
        ("### BEGIN SOLUTION\nx = 1\n### END SOLUTION", {}, "not a solution cell"),
        ("### BEGIN HIDDEN TESTS\nassert 1\n### END HIDDEN TESTS", {}, "not a grade cell"),
    ],
)
def test_bad_markers_are_clear_errors_naming_notebook_and_cell(source, meta, words):
    nb = new_notebook()
    nb.cells = [new_markdown_cell("intro"), new_code_cell(source, metadata=meta)]
    with pytest.raises(ReleaseError, match=words) as info:
        release_notebook(nb, name="03_potential_fields.ipynb")
    assert "03_potential_fields.ipynb, cell 2 (code" in str(info.value)


# --------------------------------------------------------------------------------------
# The command line
# --------------------------------------------------------------------------------------


@pytest.fixture
def course(tmp_path):
    src = tmp_path / "source"
    write(fixture_notebook(), src / "01_fixture.ipynb")
    write(fixture_notebook(), src / "part2" / "02_fixture.ipynb")
    write(fixture_notebook(), src / ".ipynb_checkpoints" / "01_fixture-checkpoint.ipynb")
    (src / "answers.py").write_text("SECRET = 1\n")
    return src


def test_main_writes_student_notebooks_and_reports_them(course, tmp_path, capsys):
    out = tmp_path / "student"
    assert main([str(course), str(out)]) == 0
    printed = capsys.readouterr().out.splitlines()
    written = sorted(p.relative_to(out).as_posix() for p in out.rglob("*") if p.is_file())
    assert written == ["01_fixture.ipynb", "part2/02_fixture.ipynb"]  # notebooks only
    assert printed[0] == (
        f"wrote {out / '01_fixture.ipynb'} (3 solutions replaced, 1 hidden-test region "
        "removed, 3 outputs cleared)"
    )
    assert printed[1].startswith(f"wrote {out / 'part2' / '02_fixture.ipynb'} (")
    assert printed[2] == f"2 student notebooks in {out}"
    for path in out.rglob("*.ipynb"):
        text = path.read_text()
        assert all(line not in text for line in SECRET_LINES)
        assert SECRET_OUTPUT not in text
        nbformat.validate(nbformat.read(path, as_version=4))


def test_main_refuses_to_overwrite_and_writes_nothing_without_force(course, tmp_path, capsys):
    out = tmp_path / "student"
    (out / "part2").mkdir(parents=True)
    work = out / "part2" / "02_fixture.ipynb"
    work.write_text("a student's work")
    assert main([str(course), str(out)]) == 1
    err = capsys.readouterr().err
    assert "refusing to overwrite 1 existing file(s)" in err
    assert str(work) in err and "--force" in err and "nothing was written" in err
    assert work.read_text() == "a student's work"
    assert not (out / "01_fixture.ipynb").exists()  # checked before writing anything

    assert main([str(course), str(out), "--force"]) == 0
    assert "wrote" in capsys.readouterr().out
    assert "raise NotImplementedError()" in work.read_text()


def test_main_errors_are_clear_and_write_nothing(tmp_path, capsys):
    out = tmp_path / "out"
    assert main([str(tmp_path / "nowhere"), str(out)]) == 1
    assert "does not exist" in capsys.readouterr().err
    empty = tmp_path / "empty"
    empty.mkdir()
    assert main([str(empty), str(out)]) == 1
    assert "no notebooks (*.ipynb)" in capsys.readouterr().err
    assert main([str(empty), str(empty)]) == 1
    assert "would overwrite the solutions" in capsys.readouterr().err

    bad = fixture_notebook()
    bad.cells[4].source = bad.cells[4].source.replace("### END SOLUTION", "")
    src = tmp_path / "src"
    write(fixture_notebook(), src / "01_ok.ipynb")
    write(bad, src / "02_bad.ipynb")
    assert main([str(src), str(out)]) == 1
    err = capsys.readouterr().err
    assert "02_bad.ipynb, cell 5 (code, grade_id 'reachable'" in err
    assert "never closed" in err and "nothing was written" in err
    assert not out.exists()
    assert not list(empty.iterdir())
    with pytest.raises(SystemExit) as info:
        main([])
    assert info.value.code == 2


def test_module_runs_as_a_script(course, tmp_path):
    out = tmp_path / "student"
    run = subprocess.run(
        [sys.executable, "-m", "course_lib.release", str(course), str(out)],
        capture_output=True,
        text=True,
        check=False,
    )
    assert run.returncode == 0, run.stderr
    assert "2 student notebooks in" in run.stdout
    assert (out / "01_fixture.ipynb").exists()


# --------------------------------------------------------------------------------------
# The student version runs top to bottom; in strict mode the checks fail their cells
# --------------------------------------------------------------------------------------


async def execute(nb, cwd: Path, env: dict[str, str]) -> nbformat.NotebookNode:
    """``nb`` run in a fresh python3 kernel started with the environment ``env``."""
    from nbclient import NotebookClient

    nb = nbformat.from_dict(json.loads(json.dumps(nb)))
    nb.cells.insert(0, new_code_cell("import sys\nprint(sys.executable)"))
    client = NotebookClient(
        nb,
        kernel_name="python3",
        timeout=120,
        allow_errors=True,
        resources={"metadata": {"path": str(cwd)}},
    )
    await client.async_execute(env=env)
    printed = nb.cells.pop(0).outputs[0]["text"].strip()
    assert Path(printed).resolve() == Path(sys.executable).resolve(), (
        f"the python3 kernel runs {printed}, not this venv's {sys.executable}"
    )
    return nb


@pytest.fixture(scope="module")
def executed(tmp_path_factory) -> dict[str, nbformat.NotebookNode]:
    """The fixture notebook and its student version (also in strict mode), run to the end.

    The three kernels run side by side (each waits for its kernel most of the time), each in
    a fresh process with its own environment, as three separate runs would.
    """
    cwd = tmp_path_factory.mktemp("kernels")
    source = fixture_notebook()
    student = release_notebook(source)
    lax = {k: v for k, v in os.environ.items() if k != checks.STRICT_ENV}
    runs = {
        "source": (source, lax),
        "student": (student, lax),
        "strict": (student, {**lax, checks.STRICT_ENV: "1"}),
    }

    async def side_by_side():
        return await asyncio.gather(*(execute(nb, cwd, env) for nb, env in runs.values()))

    return dict(zip(runs, aio.run(side_by_side())))


def errors(nb):
    return [
        o for c in nb.cells if c.cell_type == "code" for o in c.outputs if o.output_type == "error"
    ]


def check_outputs(nb):
    texts = []
    for cell in nb.cells:
        if cell.metadata.get("nbgrader", {}).get("grade") and cell.cell_type == "code":
            # a verdict is display_data: nbgrader reads an execute_result as a score
            assert not [o for o in cell.outputs if o.output_type == "execute_result"]
            (result,) = [o for o in cell.outputs if o.output_type == "display_data"]
            assert "text/html" in result.data
            texts.append(result.data["text/plain"])
    return texts


def test_student_version_runs_top_to_bottom_with_every_check_not_attempted(executed):
    ran = executed["source"]
    assert errors(ran) == []
    assert [t.split(":")[0] for t in check_outputs(ran)] == [
        "[forward] Correct",
        "[reachable] Correct",
    ]

    student = executed["student"]
    assert errors(student) == []
    texts = check_outputs(student)
    assert len(texts) == 2
    assert all("not attempted yet" in t.lower() for t in texts), texts


def test_in_strict_mode_a_check_fails_its_cell_without_a_library_traceback(executed):
    student = executed["strict"]
    failed = errors(student)
    assert len(failed) == 2  # the two check cells; nbgrader gives them no points
    for err in failed:
        assert err.ename == "CheckFailed"
        assert "Not attempted yet" in err.evalue
        assert not any("checks.py" in line for line in err.traceback)


# --------------------------------------------------------------------------------------
# The course's own notebooks, once they exist
# --------------------------------------------------------------------------------------

COURSE = sorted(NOTEBOOKS.glob("[0-9][0-9]_*.ipynb")) if NOTEBOOKS.is_dir() else []


@pytest.mark.skipif(not COURSE, reason="no course notebooks yet")
def test_course_notebooks_release_cleanly_and_carry_their_exercises(tmp_path, capsys):
    out = tmp_path / "student"
    assert main([str(NOTEBOOKS), str(out)]) == 0, capsys.readouterr().err
    for path in COURSE:
        stem = path.stem
        student = nbformat.read(out / path.relative_to(NOTEBOOKS), as_version=4)
        for cell in student.cells:
            assert not any(m in cell.source for m in MARKERS), path.name
            if cell.cell_type == "code":
                assert cell.outputs == [] and cell.execution_count is None
        if stem not in checks.EXERCISES:
            continue
        source = nbformat.read(path, as_version=4)
        cells = source.cells
        for name in checks.EXERCISES[stem]:
            where = [
                k
                for k, c in enumerate(cells)
                if c.metadata.get("nbgrader", {}).get("grade")
                and re.search(rf"checks\.check_{name}\({name}[,)]", c.source)
            ]
            assert where, f"{path.name} has no check cell calling checks.check_{name}({name}...)"
            before = cells[where[0] - 1].metadata.get("nbgrader", {})
            assert before.get("solution"), (
                f"{path.name}: check_{name}'s cell must follow its solution cell"
            )


# --------------------------------------------------------------------------------------
# nbgrader removes what we remove
# --------------------------------------------------------------------------------------


def nbgrader_command() -> list[str] | None:
    if importlib.util.find_spec("nbgrader") is not None:
        return [sys.executable, "-m", "nbgrader"]
    exe = os.environ.get("COURSE_NBGRADER")  # e.g. a scratch venv's bin/nbgrader
    return [exe] if exe and shutil.which(exe) else None


@pytest.mark.skipif(
    nbgrader_command() is None,
    reason="nbgrader is not installed (pip install nbgrader, or set COURSE_NBGRADER to its "
    "executable) - the comparison with nbgrader generate_assignment is skipped",
)
def test_nbgrader_generate_assignment_removes_what_we_remove(tmp_path):
    root = tmp_path / "course"
    write(fixture_notebook(), root / "source" / "ps1" / "01_fixture.ipynb")
    (root / "nbgrader_config.py").write_text(
        "c = get_config()\n"
        f"c.CourseDirectory.root = {str(root)!r}\n"
        "c.CourseDirectory.course_id = 'course'\n"
    )
    command = nbgrader_command()
    env = dict(os.environ)  # nbgrader runs `alembic` from its own bin folder
    env["PATH"] = os.pathsep.join([str(Path(command[0]).parent), env.get("PATH", "")])
    run = subprocess.run(
        [*command, "generate_assignment", "ps1", "--force"],
        cwd=root,
        env=env,
        capture_output=True,
        text=True,
        check=False,
        timeout=300,
    )
    assert run.returncode == 0, run.stdout + run.stderr
    theirs = nbformat.read(root / "release" / "ps1" / "01_fixture.ipynb", as_version=4)
    ours = release_notebook(
        nbformat.read(root / "source" / "ps1" / "01_fixture.ipynb", as_version=4)
    )
    assert len(theirs.cells) == len(ours.cells)
    for mine, their in zip(ours.cells, theirs.cells):
        assert mine.source == their.source
        if mine.cell_type == "code":
            assert mine.outputs == their.outputs == []
            assert mine.execution_count is None and their.execution_count is None
        for key in ("editable", "deletable"):
            assert mine.metadata.get(key, True) == their.metadata.get(key, True), key


# --------------------------------------------------------------------------------------
# Nothing lost, nothing half-written (issue 10)
# --------------------------------------------------------------------------------------


def snapshot(folder: Path) -> dict[str, str]:
    """Every entry under ``folder`` (links not followed): file bytes, link targets, folders."""
    if not folder.exists():
        return {}
    state = {}
    for path in sorted(folder.rglob("*")):
        rel = path.relative_to(folder).as_posix()
        if path.is_symlink():
            state[rel] = "link -> " + os.readlink(path)
        elif path.is_dir():
            state[rel] = "folder"
        else:
            state[rel] = path.read_bytes().hex()
    return state


def test_a_link_in_out_to_a_source_notebook_is_never_written_through(course, tmp_path, capsys):
    out = tmp_path / "student"
    out.mkdir()
    solution = course / "01_fixture.ipynb"
    before = solution.read_bytes()
    (out / "01_fixture.ipynb").symlink_to(solution)
    for force in ([], ["--force"]):
        assert main([str(course), str(out), *force]) == 1
        err = capsys.readouterr().err
        assert "through a link" in err and str(out / "01_fixture.ipynb") in err
        assert "nothing was written" in err.lower()
    assert solution.read_bytes() == before  # the instructor's solution survives --force
    assert SECRET_LINES[0] in solution.read_text()
    assert not (out / "part2").exists()


def test_a_linked_folder_in_out_that_leads_into_the_source_is_refused(course, tmp_path, capsys):
    out = tmp_path / "student"
    out.mkdir()
    (out / "part2").symlink_to(course / "part2", target_is_directory=True)
    before = snapshot(course)
    assert main([str(course), str(out), "--force"]) == 1
    assert "through a link" in capsys.readouterr().err
    assert snapshot(course) == before


def test_force_replaces_a_link_elsewhere_by_the_file_without_writing_through_it(course, tmp_path):
    out = tmp_path / "student"
    out.mkdir()
    elsewhere = tmp_path / "notes.ipynb"
    elsewhere.write_text("the instructor's other file")
    (out / "01_fixture.ipynb").symlink_to(elsewhere)
    assert main([str(course), str(out), "--force"]) == 0
    assert not (out / "01_fixture.ipynb").is_symlink()
    assert "NotImplementedError" in (out / "01_fixture.ipynb").read_text()
    assert elsewhere.read_text() == "the instructor's other file"


def test_out_containing_or_inside_the_source_is_a_clear_error(course, tmp_path, capsys):
    before = snapshot(tmp_path)
    # `course-release notebooks .`: the output folder contains the source folder
    assert main([str(course), str(tmp_path)]) == 1
    err = capsys.readouterr().err
    assert "contains SOURCE_DIR" in err and "no notebooks" not in err
    cwd = os.getcwd()
    try:
        os.chdir(tmp_path)
        assert main([course.name, "."]) == 1
        assert "contains SOURCE_DIR" in capsys.readouterr().err
    finally:
        os.chdir(cwd)
    assert main([str(course), str(course / "student")]) == 1
    assert "inside SOURCE_DIR" in capsys.readouterr().err
    (tmp_path / "dangling").symlink_to(tmp_path / "nowhere")
    assert main([str(course), str(tmp_path / "dangling")]) == 1
    assert "broken link" in capsys.readouterr().err
    (tmp_path / "dangling").unlink()
    assert snapshot(tmp_path) == before


def test_a_path_conflict_in_out_is_a_message_before_anything_is_written(course, tmp_path, capsys):
    out = tmp_path / "student"
    out.mkdir()
    (out / "part2").write_text("a file where the release needs a folder")
    before = snapshot(out)
    for force in ([], ["--force"]):
        assert main([str(course), str(out), *force]) == 1
        err = capsys.readouterr().err
        assert "in the way" in err and str(out / "part2") in err and "Traceback" not in err
        assert snapshot(out) == before  # not even 01_fixture.ipynb was written
    (out / "part2").unlink()
    (out / "part2").symlink_to(tmp_path / "gone")
    assert main([str(course), str(out), "--force"]) == 1
    assert "broken link" in capsys.readouterr().err
    (out / "part2").unlink()
    (out / "01_fixture.ipynb").mkdir()
    assert main([str(course), str(out), "--force"]) == 1
    assert "is a folder, not a notebook" in capsys.readouterr().err


@pytest.mark.parametrize("key", ["solution", "grade", "locked", "task"])
@pytest.mark.parametrize("value", ["false", "true", 0, 1, None])
def test_nbgrader_flags_must_be_booleans(key, value):
    nb = new_notebook()
    meta = solution_meta("answer")
    meta["nbgrader"][key] = value
    nb.cells = [new_markdown_cell("intro"), new_code_cell("answer = 42", metadata=meta)]
    with pytest.raises(ReleaseError, match=rf"cell 2 .*nbgrader '{key}' is {value!r}.*boolean"):
        release_notebook(nb, name="05.ipynb")


def test_a_string_false_solution_flag_does_not_turn_a_cell_into_a_stub(tmp_path, capsys):
    nb = new_notebook()
    meta = check_meta("show")
    meta["nbgrader"].update(grade=False, locked=False, solution="false")
    nb.cells = [new_code_cell("print('the model answer')", metadata=meta)]
    src = tmp_path / "src"
    write(nb, src / "01.ipynb")
    assert main([str(src), str(tmp_path / "out")]) == 1
    assert "'solution' is 'false'" in capsys.readouterr().err
    assert not (tmp_path / "out").exists()


def test_notebooks_in_a_linked_sub_folder_are_released(course, tmp_path, capsys):
    shared = tmp_path / "shared"
    write(fixture_notebook(), shared / "03_shared.ipynb")
    (course / "linked").symlink_to(shared, target_is_directory=True)
    (course / "part2" / "loop").symlink_to(course, target_is_directory=True)  # a cycle
    out = tmp_path / "student"
    assert main([str(course), str(out)]) == 0
    captured = capsys.readouterr()
    released = sorted(p.relative_to(out).as_posix() for p in out.rglob("*.ipynb"))
    assert released == ["01_fixture.ipynb", "linked/03_shared.ipynb", "part2/02_fixture.ipynb"]
    assert "NotImplementedError" in (out / "linked" / "03_shared.ipynb").read_text()
    assert "already searched" in captured.err and "loop" in captured.err  # said, not silent


def test_a_write_that_fails_midway_leaves_out_unchanged(course, tmp_path, monkeypatch, capsys):
    out = tmp_path / "student"
    assert main([str(course), str(out)]) == 0
    before = snapshot(out)
    real = nbformat.writes
    calls = []

    def failing(nb, *args, **kwargs):
        calls.append(1)
        if len(calls) == 2:
            raise OSError(28, "No space left on device")
        return real(nb, *args, **kwargs)

    monkeypatch.setattr(nbformat, "writes", failing)
    (course / "01_fixture.ipynb").write_text(
        nbformat.writes(release_notebook(fixture_notebook()))  # a changed source
    )
    capsys.readouterr()
    assert main([str(course), str(out), "--force"]) == 1
    assert "No space left" in capsys.readouterr().err
    assert snapshot(out) == before
    assert [p.name for p in tmp_path.iterdir() if "course-release" in p.name] == []


def in_a_child(run, *, mounts: bool = False) -> tuple[int, str]:
    """Run ``run()`` in a forked copy of this process; its exit status and what it printed.

    The child has every module already imported, so it starts in milliseconds, not the
    seconds a new interpreter needs; it never returns into pytest. The status is
    ``os.waitpid``'s (``-signal`` for a killed child). With ``mounts=True`` the child gets
    mounts of its own first (a new mount namespace, a user namespace too when not root), and
    the test is skipped where the system does not allow that.
    """
    read, write_end = os.pipe()
    pid = os.fork()
    if pid == 0:  # pragma: no cover - the child
        code = 70
        try:
            os.close(read)
            os.dup2(write_end, 1)
            os.dup2(write_end, 2)
            sys.stdout = sys.stderr = open(write_end, "w", buffering=1, closefd=False)  # noqa: SIM115
            if mounts and not private_mounts():
                os._exit(77)
            code = run()
            sys.stdout.flush()
        except BaseException as exc:
            print(f"{type(exc).__name__}: {exc}")
            code = 71
        finally:
            os._exit(code)
    os.close(write_end)
    with open(read, encoding="utf-8", errors="replace") as fh:
        text = fh.read()
    _, status = os.waitpid(pid, 0)
    code = -os.WTERMSIG(status) if os.WIFSIGNALED(status) else os.WEXITSTATUS(status)
    if mounts and code == 77:
        pytest.skip("no mount namespace here (unshare refused)")
    return code, text


def private_mounts() -> bool:  # pragma: no cover - runs in a forked child
    """Give this (single-threaded, forked) process mounts of its own; False if not allowed."""
    libc = ctypes.CDLL(None, use_errno=True)
    clone_newns, clone_newuser = 0x00020000, 0x10000000
    flags = clone_newns if os.geteuid() == 0 else clone_newns | clone_newuser
    if libc.unshare(flags) != 0:
        return False
    ms_rec, ms_private = 0x4000, 1 << 18  # nothing mounted here may reach the real system
    return libc.mount(b"none", b"/", None, ms_rec | ms_private, None) == 0


def bind_mount(folder: Path, at: Path) -> None:  # pragma: no cover - runs in a forked child
    libc = ctypes.CDLL(None, use_errno=True)
    ms_bind = 4096
    if libc.mount(str(folder).encode(), str(at).encode(), None, ms_bind, None) != 0:
        raise OSError(ctypes.get_errno(), "mount --bind failed", str(at))


def killed_at_the_second_write(argv: list[str]) -> int:  # pragma: no cover - in a child
    """Run the tool and die by SIGKILL half-way, while the second notebook is written."""
    calls = []
    real = nbformat.writes

    def writes(nb, *args, **kwargs):
        calls.append(1)
        text = real(nb, *args, **kwargs)
        if len(calls) == 2:  # the second notebook: die as a killed process does, no cleanup
            os.kill(os.getpid(), signal.SIGKILL)
        return text

    nbformat.writes = writes
    return main(argv)


@pytest.mark.skipif(not hasattr(os, "fork"), reason="needs fork and SIGKILL")
@pytest.mark.parametrize("first_release", [False, True])
def test_a_release_killed_midway_leaves_out_unchanged_and_a_rerun_works(
    course, tmp_path, first_release, capsys
):
    out = tmp_path / "student"
    if first_release:
        assert main([str(course), str(out)]) == 0
        changed = fixture_notebook()  # the next release changes a notebook and adds one
        changed.cells.insert(1, new_markdown_cell("A new introduction."))
        write(changed, course / "01_fixture.ipynb")
        write(fixture_notebook(), course / "04_new.ipynb")
    nbformat.writes(release_notebook(fixture_notebook()))  # all imports done before the fork
    before = snapshot(out)
    code, text = in_a_child(lambda: killed_at_the_second_write([str(course), str(out), "--force"]))
    assert code == -signal.SIGKILL, text
    assert snapshot(out) == before  # no new, truncated or half-replaced notebook
    scratch = [p for p in tmp_path.iterdir() if "course-release" in p.name]
    assert len(scratch) == 1  # the killed run's folder: nothing could remove it
    assert (scratch[0] / "01_fixture.ipynb").is_file()  # killed after the first write
    args = [str(course), str(out)] + (["--force"] if first_release else [])
    capsys.readouterr()
    assert main(args) == 0, capsys.readouterr().err  # nothing to mistake for a student's work
    released = sorted(p.relative_to(out).as_posix() for p in out.rglob("*.ipynb"))
    assert released == sorted(
        ["01_fixture.ipynb", "part2/02_fixture.ipynb"] + (["04_new.ipynb"] if first_release else [])
    )
    for path in out.rglob("*.ipynb"):
        nbformat.validate(nbformat.read(path, as_version=4))
    assert [p.name for p in tmp_path.iterdir() if "course-release" in p.name] == []


# --------------------------------------------------------------------------------------
# Never a file outside OUT, through any link, with or without --force (issue 24)
# --------------------------------------------------------------------------------------


def leftovers(folder: Path) -> list[str]:
    """Temporary folders of the tool left anywhere under ``folder``."""
    return [p.name for p in folder.rglob("*course-release*")]


@pytest.mark.parametrize("force", [[], ["--force"]])
@pytest.mark.parametrize("occupied", [False, True])
def test_a_folder_link_in_out_that_leads_elsewhere_is_never_written_through(
    course, tmp_path, capsys, force, occupied
):
    out = tmp_path / "student"
    out.mkdir()
    elsewhere = tmp_path / "elsewhere"  # outside both OUT and SOURCE
    elsewhere.mkdir()
    if occupied:
        (elsewhere / "02_fixture.ipynb").write_text("the instructor's other file")
    (out / "part2").symlink_to(elsewhere, target_is_directory=True)
    before = snapshot(tmp_path)
    assert main([str(course), str(out), *force]) == 1
    err = capsys.readouterr().err
    assert "are links" in err and f"{out / 'part2'} -> {elsewhere}" in err
    assert "nothing was written" in err
    assert snapshot(tmp_path) == before  # not a file changed, not even in OUT


@pytest.mark.parametrize("empty", ["", "   "])
def test_an_empty_out_or_source_is_refused_with_a_sentence(course, tmp_path, capsys, empty):
    cwd = os.getcwd()
    before = snapshot(tmp_path)
    try:
        os.chdir(course)  # "" would be this folder
        assert main([str(course), empty]) == 1
        assert f"OUT_DIR is empty ({empty!r})" in capsys.readouterr().err
        os.chdir(tmp_path)
        assert main([empty, str(tmp_path / "student")]) == 1
        assert f"SOURCE_DIR is empty ({empty!r})" in capsys.readouterr().err
    finally:
        os.chdir(cwd)
    assert snapshot(tmp_path) == before


def test_a_markdown_answers_attachments_go_with_the_answer():
    question_png = {"image/png": "iVBORw0KGgo="}
    answer_png = {"image/png": "R0lGODlhAQABAA=="}
    think = new_markdown_cell(
        "Which way does the arm turn? ![arm](attachment:question.png)\n\n"
        "### BEGIN SOLUTION\n"
        "Clockwise, as the sketch shows: ![sketch](attachment:answer.png)\n"
        "### END SOLUTION",
        metadata=solution_meta("think_turn"),
    )
    think["attachments"] = {"question.png": question_png, "answer.png": answer_png}
    whole = new_markdown_cell(
        "![drawn answer](attachment:drawing.png)", metadata=solution_meta("think_draw")
    )
    whole["attachments"] = {"drawing.png": answer_png}
    prose = new_markdown_cell("A figure: ![f](attachment:f.png)")
    prose["attachments"] = {"f.png": question_png}  # not a solution: left alone
    nb = new_notebook()
    nb.cells = [think, whole, prose]
    student = release_notebook(nb)
    assert student.cells[0].attachments == {"question.png": question_png}
    assert "attachments" not in student.cells[1]
    assert student.cells[1].source == TEXT_STUB
    assert student.cells[2].attachments == {"f.png": question_png}
    assert answer_png["image/png"] not in json.dumps(student)
    nbformat.validate(student)


def test_out_under_a_file_is_refused_before_anything_is_made(course, tmp_path, capsys):
    notes = tmp_path / "notes.txt"
    notes.write_text("not a folder")
    before = snapshot(tmp_path)
    for out in (notes / "student", notes / "deeper" / "student"):
        assert main([str(course), str(out), "--force"]) == 1
        err = capsys.readouterr().err
        assert f"OUT_DIR {str(out)!r} cannot be made: {str(notes)!r} is a file" in err
        assert "moving" not in err
        assert snapshot(tmp_path) == before
    assert leftovers(tmp_path) == []


@pytest.mark.parametrize("new_out", [False, True])
def test_a_rename_that_fails_undoes_the_others_and_leaves_no_temporary_folder(
    course, tmp_path, monkeypatch, capsys, new_out
):
    out = tmp_path / "student"
    if not new_out:
        assert main([str(course), str(out)]) == 0
        (course / "04_new.ipynb").write_bytes((course / "01_fixture.ipynb").read_bytes())
    before = snapshot(out)
    real = os.replace
    calls = []

    def failing(src, dst, *args, **kwargs):
        calls.append(dst)
        if len(calls) == 3 or new_out:  # the third notebook's move, or the folder's
            raise PermissionError(13, "Permission denied", str(dst))
        return real(src, dst, *args, **kwargs)

    monkeypatch.setattr(os, "replace", failing)
    capsys.readouterr()
    assert main([str(course), str(out), "--force"]) == 1
    err = capsys.readouterr().err
    assert "Permission denied" in err and "Traceback" not in err
    if not new_out:
        assert "were undone, so OUT_DIR is as it was" in err
    assert snapshot(out) == before  # the first notebook's new version was taken back
    assert leftovers(tmp_path) == []


def test_an_interrupted_run_leaves_no_temporary_folder(course, tmp_path, monkeypatch):
    def interrupted(*args, **kwargs):
        raise KeyboardInterrupt

    monkeypatch.setattr(nbformat, "writes", interrupted)
    with pytest.raises(KeyboardInterrupt):
        main([str(course), str(tmp_path / "student")])
    assert leftovers(tmp_path) == []
    assert not (tmp_path / "student").exists()


def test_a_folder_that_cannot_be_written_is_reported_up_front(
    course, tmp_path, monkeypatch, capsys
):
    out = tmp_path / "student"
    assert main([str(course), str(out)]) == 0
    before = snapshot(out)
    real = os.access
    readonly = out / "part2"  # as after chmod a-w (which root would not notice)
    monkeypatch.setattr(
        os, "access", lambda path, mode, **kw: Path(path) != readonly and real(path, mode, **kw)
    )
    capsys.readouterr()
    assert main([str(course), str(out), "--force"]) == 1
    err = capsys.readouterr().err
    assert "cannot write into 1 folder(s)" in err and str(readonly) in err
    assert "nothing was written" in err
    assert snapshot(out) == before
    assert leftovers(tmp_path) == []


def test_a_link_that_appears_in_the_temporary_folder_is_never_written_through(
    course, tmp_path, monkeypatch, capsys
):
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    real = nbformat.writes
    calls = []

    def planting(nb, *args, **kwargs):
        calls.append(1)
        if len(calls) == 2:  # before part2/ is made there: a link in its place
            (scratch,) = [p for p in tmp_path.iterdir() if "course-release" in p.name]
            (scratch / "part2").symlink_to(elsewhere, target_is_directory=True)
        return real(nb, *args, **kwargs)

    monkeypatch.setattr(nbformat, "writes", planting)
    out = tmp_path / "student"
    assert main([str(course), str(out)]) == 1
    assert "a link where a real folder must be" in capsys.readouterr().err
    assert list(elsewhere.iterdir()) == []
    assert not out.exists()
    assert leftovers(tmp_path) == []


def test_a_link_in_source_that_leads_into_out_is_refused(course, tmp_path, capsys):
    out = tmp_path / "student"
    assert main([str(course), str(out)]) == 0
    before = snapshot(tmp_path)
    links = {
        course / "again": out,  # would release the student versions into student/again/
        course / "up": tmp_path,  # holds OUT
        course / "03_old.ipynb": out / "01_fixture.ipynb",
    }
    for link, target in links.items():
        link.symlink_to(target, target_is_directory=target.is_dir())
        capsys.readouterr()
        assert main([str(course), str(out), "--force"]) == 1
        err = capsys.readouterr().err
        assert "lead into OUT_DIR" in err and str(link) in err
        link.unlink()
        assert snapshot(tmp_path) == before


def test_a_leftover_inside_out_is_removed_by_the_next_run(course, tmp_path):
    out = tmp_path / "student"
    assert main([str(course), str(out)]) == 0
    # what a run killed on a mount point leaves: its temporary folder is inside OUT
    leftover = out / ".course-release-abc123"
    (leftover / "part2").mkdir(parents=True)
    (leftover / ".course-release-incomplete").write_text("unfinished\n")
    (leftover / "part2" / "02_fixture.ipynb").write_text("half a notebook")
    assert main([str(course), str(out), "--force"]) == 0
    assert not leftover.exists()


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="needs Linux mounts")
def test_out_that_is_source_under_another_name_is_refused(course, tmp_path):
    # On a case-insensitive file system `Source` is `source`; on Linux a second mount of the
    # same folder is the same: the names differ, the folder is one.
    alias = tmp_path / "Source"
    alias.mkdir()
    before = snapshot(course)

    def run() -> int:
        bind_mount(course, alias)
        return main([str(course), str(alias), "--force"])

    code, text = in_a_child(run, mounts=True)
    assert code == 1, text
    assert "OUT_DIR is SOURCE_DIR" in text
    assert snapshot(course) == before
    assert leftovers(tmp_path) == []


def test_think_answers_in_markdown_become_your_answer_here():
    # a "think" question: a Markdown solution cell (grade false) with a solution region
    nb = new_notebook()
    think = new_markdown_cell(
        "**Think.** Why does the wave need no gradient?\n\n"
        "### BEGIN SOLUTION\n"
        "Because it counts steps from the goal; the model answer.\n"
        "### END SOLUTION\n\n"
        "(Two sentences are enough.)",
        metadata={
            "nbgrader": {
                "grade": False,
                "grade_id": "think_wave",
                "locked": False,
                "schema_version": 3,
                "solution": True,
                "task": False,
            }
        },
    )
    nb.cells = [think]
    student = release_notebook(nb)
    assert student.cells[0].source == (
        "**Think.** Why does the wave need no gradient?\n\n"
        f"{TEXT_STUB}\n\n(Two sentences are enough.)"
    )
    assert TEXT_STUB == "YOUR ANSWER HERE"
    assert student.cells[0].metadata["deletable"] is False
    assert "editable" not in student.cells[0].metadata


def test_a_new_out_folder_gets_the_usual_permissions(course, tmp_path):
    out = tmp_path / "student"
    assert main([str(course), str(out)]) == 0
    usual = tmp_path / "made-by-mkdir"
    usual.mkdir()
    assert (out.stat().st_mode & 0o777) == (usual.stat().st_mode & 0o777)
    assert ((out / "part2").stat().st_mode & 0o777) == (usual.stat().st_mode & 0o777)


def test_a_link_loop_in_out_is_a_message_or_replaced_with_force(course, tmp_path, capsys):
    out = tmp_path / "student"
    out.mkdir()
    loop = out / "01_fixture.ipynb"
    loop.symlink_to(loop)  # leads to itself
    assert main([str(course), str(out)]) == 1
    err = capsys.readouterr().err
    assert "refusing to overwrite 1 existing file(s)" in err and str(loop) in err
    assert main([str(course), str(out), "--force"]) == 0
    assert not loop.is_symlink() and "NotImplementedError" in loop.read_text()


def test_a_source_folder_that_cannot_be_read_stops_the_run(course, tmp_path, monkeypatch, capsys):
    real = Path.iterdir

    def iterdir(self):
        if self.name == "part2":  # as after chmod a-r (which root would not notice)
            raise PermissionError(13, "Permission denied", str(self))
        return real(self)

    monkeypatch.setattr(Path, "iterdir", iterdir)
    out = tmp_path / "student"
    assert main([str(course), str(out)]) == 1
    err = capsys.readouterr().err
    assert "cannot search SOURCE_DIR" in err and "Permission denied" in err
    assert "nothing was written" in err and "Traceback" not in err
    assert not out.exists() and leftovers(tmp_path) == []


def test_out_that_is_a_link_gets_the_notebooks_in_the_folder_it_leads_to(course, tmp_path):
    shared = tmp_path / "hub" / "student"
    shared.mkdir(parents=True)
    out = tmp_path / "student"
    out.symlink_to(shared, target_is_directory=True)
    before = snapshot(tmp_path / "hub")
    assert main([str(course), str(out)]) == 0
    assert out.is_symlink()  # OUT itself stays the link the instructor made
    written = sorted(p.relative_to(shared).as_posix() for p in shared.rglob("*.ipynb"))
    assert written == ["01_fixture.ipynb", "part2/02_fixture.ipynb"]
    changed = set(snapshot(tmp_path / "hub")) - set(before)
    assert changed == {
        "student/01_fixture.ipynb",
        "student/part2",
        "student/part2/02_fixture.ipynb",
    }
    assert leftovers(tmp_path) == []


def test_notebooks_that_differ_only_in_case_are_refused(course, tmp_path, capsys):
    if (course / "PART2").exists():
        pytest.skip("this file system ignores case: the two notebooks cannot both exist")
    write(fixture_notebook(), course / "Part2" / "02_fixture.ipynb")  # and part2/02_fixture
    out = tmp_path / "student"
    assert main([str(course), str(out)]) == 1
    err = capsys.readouterr().err
    assert "Part2/02_fixture.ipynb and part2/02_fixture.ipynb" in err
    assert "case-insensitive" in err and "Nothing was written" in err
    assert not out.exists() and leftovers(tmp_path) == []


def test_the_folders_made_for_a_new_out_go_when_its_rename_fails(
    course, tmp_path, monkeypatch, capsys
):
    def failing(src, dst, *args, **kwargs):
        raise OSError(18, "Invalid cross-device link", str(dst))

    monkeypatch.setattr(os, "replace", failing)
    before = snapshot(tmp_path)
    assert main([str(course), str(tmp_path / "term" / "week1" / "student")]) == 1
    assert "Invalid cross-device link" in capsys.readouterr().err
    assert snapshot(tmp_path) == before  # no term/, no term/week1/, no temporary folder


def test_out_in_a_folder_that_is_not_ours_to_write_in_still_works(
    course, tmp_path, monkeypatch, capsys
):
    out = tmp_path / "student"
    out.mkdir()  # e.g. /srv/course/student: the instructor's, in a folder that is not
    real = tempfile.mkdtemp

    def mkdtemp(*args, dir=None, **kwargs):  # noqa: A002 - tempfile's own name
        if Path(dir) == tmp_path:
            raise PermissionError(13, "Permission denied", str(dir))
        return real(*args, dir=dir, **kwargs)

    monkeypatch.setattr(tempfile, "mkdtemp", mkdtemp)
    assert main([str(course), str(out)]) == 0, capsys.readouterr().err
    written = sorted(p.relative_to(out).as_posix() for p in out.rglob("*"))
    assert written == ["01_fixture.ipynb", "part2", "part2/02_fixture.ipynb"]  # no leftover


@pytest.mark.skipif(not hasattr(os, "fork"), reason="needs fork and SIGKILL")
def test_a_release_killed_between_two_renames_leaves_every_notebook_whole(course, tmp_path):
    out = tmp_path / "student"
    assert main([str(course), str(out)]) == 0
    old = {p: p.read_bytes() for p in out.rglob("*.ipynb")}
    changed = fixture_notebook()
    changed.cells.insert(1, new_markdown_cell("A new introduction."))
    write(changed, course / "01_fixture.ipynb")
    write(changed, course / "part2" / "02_fixture.ipynb")

    def killed_after_the_first_rename() -> int:  # pragma: no cover - in a child
        real = os.replace

        def replace(src, dst, *args, **kwargs):
            real(src, dst, *args, **kwargs)
            os.kill(os.getpid(), signal.SIGKILL)

        os.replace = replace
        return main([str(course), str(out), "--force"])

    code, text = in_a_child(killed_after_the_first_rename)
    assert code == -signal.SIGKILL, text
    now = {p: p.read_bytes() for p in out.rglob("*.ipynb")}
    assert set(now) == set(old)  # none missing, none extra
    first = nbformat.reads(now[out / "01_fixture.ipynb"].decode(), as_version=4)
    assert first.cells[1].source == "A new introduction."  # the new version, whole
    assert now[out / "part2" / "02_fixture.ipynb"] == old[out / "part2" / "02_fixture.ipynb"]
    assert main([str(course), str(out), "--force"]) == 0  # and the next run finishes it
    assert leftovers(tmp_path) == []
