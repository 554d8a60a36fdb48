"""One switch, proven: notebooks 04 to 08 re-targeted at other set-ups run clean.

Every notebook from 01 on takes its set-up from one cell at the top. This test rewrites
that cell's assignments, as an instructor would, with two set-ups the course does not
show, runs each notebook top to bottom in a fresh kernel, and asserts that no cell fails
and that every check cell passes the notebook's model answer under the new set-up (outside
a grader a check never raises, so a verdict "Not right yet" would go unnoticed otherwise).

The two set-ups: another arm on which gradient descent reaches the goal, and another
obstacle position on which it is trapped. Notebook 04 gets both at once, one as its set-up
``s`` and the other as its trapped example ``trap``, then the other way round; notebook
07, whose set-up cell is a mapping ``SETUPS``, gets each as its only set-up.

The ten runs take about two and a half minutes on two cores, so the test is marked
``once``: CI runs it in one environment only (it proves nothing that depends on the
interpreter).
"""

from __future__ import annotations

import asyncio
import json
import os
import re
from pathlib import Path

import aio
import nbformat
import pytest

from course_lib import Arm, Circle, Workspace, checks, scenarios

pytestmark = pytest.mark.once

NOTEBOOKS = Path(__file__).resolve().parents[1] / "notebooks"

#: The set-ups, as the expressions written into the set-up cells.
SETUPS = {
    "arm 38/32, reached": "scenarios.PATH_1.with_(arm=Arm(38, 32, base=(50, 10)))",
    "disc at (35, 55), trapped": (
        "scenarios.PATH_1.with_(workspace=Workspace(obstacles=(Circle((35, 55), 8),)))"
    ),
}
OTHER = dict(zip(SETUPS, reversed(list(SETUPS))))

#: Per notebook: the id of its set-up cell and the names that cell assigns a set-up to.
SWITCH = {
    "04_gradient_descent": ("c03", ("s", "trap")),
    "05_local_minima": ("c03", ("s",)),
    "06_wavefront": ("c08", ("s",)),
    "07_comparing_planners": ("c03", ("SETUPS",)),
    "08_beyond_the_grid": ("5e7a0c08", ("s",)),
}

#: Names that hold a name -> Scenario mapping, not one set-up: the new one goes in as
#: ``{"re-targeted": <set-up>}``.
MAPPINGS = {"SETUPS"}


def test_the_set_ups_are_what_their_names_say():
    env = {"scenarios": scenarios, "Arm": Arm, "Circle": Circle, "Workspace": Workspace}
    built = {name: eval(expr, env) for name, expr in SETUPS.items()}  # noqa: S307
    reached, trapped = built.values()
    assert reached.arm != scenarios.DEFAULT.arm and reached.workspace == scenarios.WORKSPACE
    assert trapped.workspace != scenarios.WORKSPACE and trapped.arm == scenarios.PATH_1.arm
    assert reached.descend().status == "reached"
    assert trapped.descend().status == "local_minimum"
    assert wavefront_reaches(trapped)


def wavefront_reaches(s: scenarios.Scenario) -> bool:
    from course_lib import wavefront_path

    return wavefront_path(s.cspace(), s.start_q(), s.goal_q()).reached


def retarget(stem: str, setup: str) -> nbformat.NotebookNode:
    """The notebook with its set-up cell switched to ``setup`` (and 04's trap to the other)."""
    nb = nbformat.read(NOTEBOOKS / f"{stem}.ipynb", as_version=4)
    cell_id, names = SWITCH[stem]
    (cell,) = [c for c in nb.cells if c.get("id") == cell_id]
    source = cell.source
    for name, chosen in zip(names, (setup, OTHER[setup])):
        pattern = re.compile(rf"^{name} = [^\n]*$", re.MULTILINE)
        assert len(pattern.findall(source)) == 1, f"{stem}: no single `{name} = ...` to switch"
        expr = SETUPS[chosen]
        if name in MAPPINGS:
            expr = f'{{"re-targeted": {expr}}}'
        source = pattern.sub(f"{name} = {expr}  # re-targeted", source)
    cell.source = "from course_lib import Arm, Circle, Workspace, scenarios\n" + source
    return nb


async def execute(nb: nbformat.NotebookNode, cwd: Path) -> nbformat.NotebookNode:
    from nbclient import NotebookClient

    env = {k: v for k, v in os.environ.items() if k != checks.STRICT_ENV}
    nb = nbformat.from_dict(json.loads(json.dumps(nb)))
    client = NotebookClient(
        nb,
        kernel_name="python3",
        timeout=300,
        allow_errors=True,
        resources={"metadata": {"path": str(cwd)}},
    )
    await client.async_execute(env=env)
    return nb


RUNS = [(stem, setup) for stem in SWITCH for setup in SETUPS]


@pytest.fixture(scope="module")
def executed() -> dict[tuple[str, str], nbformat.NotebookNode]:
    """Every re-targeted notebook run to the end, two kernels at a time (two cores)."""
    pytest.importorskip("nbclient")
    gate = asyncio.Semaphore(2)

    async def one(stem: str, setup: str) -> nbformat.NotebookNode:
        async with gate:
            return await execute(retarget(stem, setup), NOTEBOOKS)

    async def all_runs():
        return await asyncio.gather(*(one(*run) for run in RUNS))

    return dict(zip(RUNS, aio.run(all_runs())))


def text_of(cell) -> str:
    parts = []
    for out in cell.get("outputs", []):
        if out.get("output_type") == "stream":
            parts.append(out.get("text", ""))
        for kind in ("text/html", "text/plain"):
            parts.append(str(out.get("data", {}).get(kind, "")))
    return "".join(parts)


@pytest.mark.parametrize(("stem", "setup"), RUNS, ids=[f"{s}-{t}" for s, t in RUNS])
def test_a_retargeted_notebook_runs_clean_and_its_model_answers_pass(executed, stem, setup):
    nb = executed[stem, setup]
    errors = [
        f"cell {c.get('id')}: {o.get('ename')}: {o.get('evalue')}"
        for c in nb.cells
        if c.cell_type == "code"
        for o in c.outputs
        if o.get("output_type") == "error"
    ]
    assert not errors, f"{stem} with {setup}: " + "; ".join(errors)
    graded = [
        c for c in nb.cells if c.metadata.get("nbgrader", {}).get("grade") and c.cell_type == "code"
    ]
    assert graded, stem
    for cell in graded:
        shown = text_of(cell)
        assert "Not right yet" not in shown, f"{stem} with {setup}, {cell.get('id')}: {shown}"
        assert "course-check-passed" in shown, f"{stem} with {setup}, {cell.get('id')}: {shown}"


@pytest.mark.parametrize("setup", SETUPS)
def test_notebook_05_follows_its_set_up(executed, setup):
    """The set-up cell's first line is the descent's result: reached on one, trapped on the
    other, so the notebook really ran on the new set-up."""
    (first,) = [c for c in executed["05_local_minima", setup].cells if c.get("id") == "c03"]
    expected = "reached" if setup.endswith("reached") else "local_minimum"
    assert f"status='{expected}'" in text_of(first)


@pytest.mark.parametrize("setup", SETUPS)
def test_notebook_08s_tables_follow_its_set_up(executed, setup):
    """08's length and roadmap tables start with the set-up ``s`` (they compared the course's
    four named set-ups whatever ``s`` was): the re-targeted one is not a course set-up, so
    its rows are "set-up 1", and ``PATH_1`` is gone."""
    cells = {c.get("id"): c for c in executed["08_beyond_the_grid", setup].cells}
    for cell_id in ("d6494dc1", "551c288a"):  # the length table, the roadmap table
        rows = text_of(cells[cell_id]).splitlines()[1:]
        assert rows[0].startswith("set-up 1 "), f"{cell_id}: {rows[:2]}"
        assert not any(row.startswith("PATH_1 ") for row in rows), f"{cell_id}: {rows}"
        assert any(row.startswith("LOCAL_MINIMUM ") for row in rows), f"{cell_id}: {rows}"


@pytest.mark.parametrize("setup", SETUPS)
def test_notebook_07s_check_judges_its_set_ups(executed, setup):
    """07's better_planner check takes ``SETUPS``: the re-targeted set-up and the check's
    two unseen ones (it judged PATH_1 and LOCAL_MINIMUM whatever ``SETUPS`` held)."""
    (cell,) = [c for c in executed["07_comparing_planners", setup].cells if c.get("id") == "c29"]
    assert "for all 3 set-ups" in text_of(cell), text_of(cell)
