"""Every exercise's check (checks.EXERCISES, the notebooks folder): the model answer passes,
the stub is "not attempted", errors become sentences, nothing outside the answer cells
passes, and every "think" question has a model answer the release removes."""

from __future__ import annotations

import ast
import re

import nbformat
import pytest
from helpers import (
    ALL,
    MODELS,
    NOTEBOOKS,
    assert_message_is_plain,
    check_of,
    namespace,
    stub,
)

from course_lib import checks
from course_lib.checks import EXERCISES
from course_lib.release import release_notebook


def _student_functions() -> list[tuple[str, object]]:
    """Every function defined by a non-answer code cell of the student versions."""
    found = []
    for notebook in EXERCISES:
        nb = release_notebook(
            nbformat.read(NOTEBOOKS / f"{notebook}.ipynb", as_version=4), name=notebook
        )
        ns = namespace()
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

#: The notebooks with exercises, as the notebooks folder has them (00 has none).
NOTEBOOK_NAMES = sorted(p.stem for p in NOTEBOOKS.glob("0[1-9]_*.ipynb"))
#: Those that ask a "think" question.
THINK = [n for n in NOTEBOOK_NAMES if "(think)" in (NOTEBOOKS / f"{n}.ipynb").read_text()]


def test_every_notebook_has_two_to_four_exercises_each_with_a_check():
    assert list(EXERCISES) == NOTEBOOK_NAMES and THINK
    assert len(ALL) == len(set(ALL))
    for notebook, exercises in EXERCISES.items():
        assert 2 <= len(exercises) <= 4, notebook
        for name in exercises:
            assert callable(check_of(name)), name
            assert f"check_{name}" in checks.__all__


@pytest.mark.parametrize("name", ALL)
def test_model_answer_passes_with_a_plain_message(name):
    result = check_of(name)(MODELS[name])
    assert result.passed and result.message.startswith("Your "), str(result)
    assert str(result).startswith(f"[{name}] Correct: Your ")
    assert_message_is_plain(result)


@pytest.mark.parametrize("name", ALL)
def test_stub_is_not_attempted_yet(name):
    result = check_of(name)(stub)
    assert result.state == "todo", str(result)
    assert f"`{name}` still raises NotImplementedError" in result.message


@pytest.mark.parametrize("name", ALL)
def test_other_errors_become_a_message_naming_type_and_input(name):
    def broken(*args):
        return {}["missing"]

    result = check_of(name)(broken)
    assert result.state == "failed"
    assert re.search(r"raised KeyError: 'missing' (for|on|when called)", result.message)
    assert_message_is_plain(result)


@pytest.mark.parametrize("name", ["forward", "label_wavefront", "path_length_joint"])
def test_passing_a_value_instead_of_the_function_is_explained(name):
    result = check_of(name)(3.5)
    assert result.state == "failed"
    assert f"check_{name}({name})" in result.message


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
