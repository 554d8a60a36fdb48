"""Make the student version of the course: solutions out, hidden tests out, outputs out.

Usage::

    python -m course_lib.release SOURCE_DIR OUT_DIR [--force]
    course-release SOURCE_DIR OUT_DIR [--force]

Every notebook under ``SOURCE_DIR`` (searched recursively; hidden folders such as
``.ipynb_checkpoints`` are skipped, and so is ``OUT_DIR`` if it lies inside) is written to
the same relative path under ``OUT_DIR``, changed as nbgrader's ``generate_assignment``
changes it:

- every region from a line containing ``BEGIN SOLUTION`` to a line containing
  ``END SOLUTION`` (both lines included) becomes the stub, indented like the ``BEGIN`` line:
  ``# YOUR CODE HERE`` and ``raise NotImplementedError()`` in a code cell, ``YOUR ANSWER
  HERE`` in a Markdown cell. A solution cell (``metadata.nbgrader.solution``) without
  markers becomes the stub as a whole;
- every region from ``BEGIN HIDDEN TESTS`` to ``END HIDDEN TESTS`` is removed;
- all outputs and execution counts are cleared, and so is the saved widget state
  (``metadata.widgets``): stored outputs would give the answers away;
- grade cells (the checks) and read-only cells become non-editable and non-deletable, and
  solution cells non-deletable, as nbgrader's ``LockCells`` does. The nbgrader metadata is
  kept, so the released notebooks can still be autograded.

Only notebooks are written: other files under ``SOURCE_DIR`` are not copied (they might hold
solutions). A solution or hidden-test region in a cell that nbgrader's metadata does not mark
as a solution or grade cell, or markers that do not pair up, stop the run with an error that
names the notebook and the cell, as does a missing ``SOURCE_DIR`` or one with no notebooks.

Nothing is overwritten without ``--force``: if any target file exists, the run stops before
writing anything and names those files (a student's work is never lost by accident). All
notebooks are processed in memory first, so an error in one leaves no half-written release.
One line is printed for every notebook written.

Examples
--------
>>> import nbformat
>>> nb = nbformat.v4.new_notebook()
>>> cell = nbformat.v4.new_code_cell(
...     "def double(x):\\n    ### BEGIN SOLUTION\\n    return 2 * x\\n    ### END SOLUTION",
...     metadata={"nbgrader": {"solution": True, "grade": False, "locked": False,
...                            "grade_id": "double", "schema_version": 3}},
... )
>>> nb.cells.append(cell)
>>> print(release_notebook(nb).cells[0].source)
def double(x):
    # YOUR CODE HERE
    raise NotImplementedError()
"""

from __future__ import annotations

import argparse
import copy
import re
import sys
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import nbformat
from nbformat import NotebookNode

__all__ = ["release_notebook", "ReleaseError", "ReleaseStats", "main", "CODE_STUB", "TEXT_STUB"]

#: What replaces a solution region in a code cell (nbgrader's stub for Python).
CODE_STUB = "# YOUR CODE HERE\nraise NotImplementedError()"
#: What replaces a solution region in a Markdown cell (nbgrader's stub).
TEXT_STUB = "YOUR ANSWER HERE"

BEGIN_SOLUTION, END_SOLUTION = "BEGIN SOLUTION", "END SOLUTION"
BEGIN_HIDDEN, END_HIDDEN = "BEGIN HIDDEN TESTS", "END HIDDEN TESTS"

# cell metadata that belongs to outputs or to a run, not to the exercise
_RUN_METADATA = ("collapsed", "scrolled", "execution", "ExecuteTime")


class ReleaseError(ValueError):
    """A notebook cannot be released as it is (the message names the notebook and cell)."""


@dataclass
class ReleaseStats:
    """What :func:`release_notebook` changed in one notebook."""

    solutions: int = 0
    hidden_tests: int = 0
    outputs: int = 0

    def __str__(self) -> str:
        def n(k: int, what: str) -> str:
            return f"{k} {what}{'' if k == 1 else 's'}"

        return (
            f"{n(self.solutions, 'solution')} replaced, "
            f"{n(self.hidden_tests, 'hidden-test region')} removed, "
            f"{n(self.outputs, 'output')} cleared"
        )


def _nbgrader(cell: NotebookNode) -> dict:
    meta = cell.get("metadata", {}).get("nbgrader", {})
    return meta if isinstance(meta, dict) else {}


def _where(name: str, index: int, cell: NotebookNode) -> str:
    first = next((ln.strip() for ln in cell.source.splitlines() if ln.strip()), "")
    if len(first) > 50:
        first = first[:47] + "..."
    grade_id = _nbgrader(cell).get("grade_id")
    label = f", grade_id {grade_id!r}" if grade_id else ""
    return f"{name}, cell {index + 1} ({cell.cell_type}{label}, starting {first!r})"


def _strip_regions(
    source: str, begin: str, end: str, stub: str | None, where: str
) -> tuple[str, int]:
    """Replace (``stub``) or drop (``stub=None``) every ``begin``..``end`` region.

    Marker lines are matched by substring, as nbgrader does; the stub takes the indentation
    of the ``begin`` line. Returns the new source and the number of regions.
    """
    out: list[str] = []
    inside = False
    regions = 0
    for number, line in enumerate(source.split("\n"), start=1):
        if begin in line:
            if inside:
                raise ReleaseError(f"{where}: line {number} opens {begin!r} inside another one")
            inside = True
            regions += 1
            if stub is not None:
                indent = re.match(r"\s*", line).group(0)
                out.extend(indent + s for s in stub.split("\n"))
        elif end in line:
            if not inside:
                raise ReleaseError(f"{where}: line {number} has {end!r} without {begin!r}")
            inside = False
        elif not inside:
            out.append(line)
    if inside:
        raise ReleaseError(f"{where}: {begin!r} is never closed by {end!r}")
    return "\n".join(out), regions


def _release(nb: NotebookNode, name: str) -> tuple[NotebookNode, ReleaseStats]:
    nb = copy.deepcopy(nb)
    stats = ReleaseStats()
    for index, cell in enumerate(nb.cells):
        where = _where(name, index, cell)
        meta = _nbgrader(cell)
        is_solution = bool(meta.get("solution"))
        is_grade = bool(meta.get("grade"))
        source = cell.source
        if cell.cell_type in ("code", "markdown"):
            stub = CODE_STUB if cell.cell_type == "code" else TEXT_STUB
            source, solutions = _strip_regions(source, BEGIN_SOLUTION, END_SOLUTION, stub, where)
            if solutions and not is_solution:
                raise ReleaseError(
                    f"{where} has a solution region but is not a solution cell; mark it "
                    'with metadata {"nbgrader": {"solution": true, ...}} (nbgrader refuses '
                    "it too)"
                )
            if is_solution and not solutions:
                source, solutions = stub, 1
            source, hidden = _strip_regions(source, BEGIN_HIDDEN, END_HIDDEN, None, where)
            if hidden and not is_grade:
                raise ReleaseError(
                    f"{where} has a hidden-test region but is not a grade cell; mark it "
                    'with metadata {"nbgrader": {"grade": true, ...}} (nbgrader refuses '
                    "it too)"
                )
            stats.solutions += solutions
            stats.hidden_tests += hidden
            cell.source = source
        if cell.cell_type == "code":
            stats.outputs += len(cell.get("outputs", []))
            cell.outputs = []
            cell.execution_count = None
        cell.get("metadata", {}).pop("widgets", None)
        for key in _RUN_METADATA:
            cell.metadata.pop(key, None)
        # lock as nbgrader's LockCells does
        if is_solution:
            cell.metadata["deletable"] = False
        elif is_grade or meta.get("locked"):
            cell.metadata["deletable"] = False
            cell.metadata["editable"] = False
    nb.metadata.pop("widgets", None)
    nb.metadata.pop("celltoolbar", None)
    for cell in nb.cells:  # belt and braces: nothing of a solution may be left
        for marker in (BEGIN_SOLUTION, END_SOLUTION, BEGIN_HIDDEN, END_HIDDEN):
            if marker in cell.source:  # pragma: no cover - ruled out above
                raise ReleaseError(f"{name}: a {marker!r} marker survived the release")
    return nb, stats


def release_notebook(nb: NotebookNode, *, name: str = "notebook") -> NotebookNode:
    """The student version of one notebook (the input is not changed).

    Parameters
    ----------
    nb : NotebookNode
        A notebook as read by ``nbformat.read(..., as_version=4)``.
    name : str, keyword-only
        How error messages name the notebook (e.g. its file name).

    Returns
    -------
    NotebookNode
        A new notebook: solution regions replaced by the stub, hidden tests removed,
        outputs, execution counts and widget state cleared, check cells locked.

    Raises
    ------
    ReleaseError
        For markers that do not pair up, or a region in a cell whose nbgrader metadata does
        not mark it as a solution (or, for hidden tests, a grade) cell.

    Examples
    --------
    >>> import nbformat
    >>> nb = nbformat.v4.new_notebook()
    >>> nb.cells.append(nbformat.v4.new_code_cell("x = 1\\n### BEGIN SOLUTION\\nx = 2"))
    >>> try:
    ...     release_notebook(nb, name="demo.ipynb")
    ... except ReleaseError as exc:
    ...     print(exc)  # doctest: +ELLIPSIS
    demo.ipynb, cell 1 (code, starting 'x = 1'): 'BEGIN SOLUTION' is never closed by ...
    """
    return _release(nb, name)[0]


def _notebooks(source: Path, out: Path) -> list[Path]:
    found = []
    for path in sorted(source.rglob("*.ipynb")):
        rel = path.relative_to(source)
        if any(part.startswith(".") for part in rel.parts):
            continue
        if path.resolve().is_relative_to(out):
            continue
        found.append(path)
    return found


def _error(message: str) -> int:
    print(f"course-release: error: {message}", file=sys.stderr)
    return 1


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line tool; returns the exit status (0 when everything was written).

    Parameters
    ----------
    argv : sequence of str, optional
        The arguments, ``SOURCE_DIR OUT_DIR [--force]``; default ``sys.argv[1:]``.

    Returns
    -------
    int
        0 on success; 1 when nothing was written (a missing source, no notebooks, a bad
        marker, or targets that exist without ``--force``); argparse exits with 2 on bad usage.
    """
    parser = argparse.ArgumentParser(
        prog="course-release",
        description=(
            "Write student versions of the course notebooks: solution regions replaced by "
            "'# YOUR CODE HERE' / 'raise NotImplementedError()', hidden tests removed, all "
            "outputs and widget state cleared. Only notebooks are written."
        ),
    )
    parser.add_argument("source_dir", metavar="SOURCE_DIR", help="folder of source notebooks")
    parser.add_argument("out_dir", metavar="OUT_DIR", help="folder for the student notebooks")
    parser.add_argument(
        "--force", action="store_true", help="overwrite notebooks that already exist in OUT_DIR"
    )
    args = parser.parse_args(argv)
    source = Path(args.source_dir)
    out = Path(args.out_dir)
    if not source.exists():
        return _error(f"SOURCE_DIR {str(source)!r} does not exist")
    if not source.is_dir():
        return _error(f"SOURCE_DIR {str(source)!r} is not a folder")
    if out.exists() and not out.is_dir():
        return _error(f"OUT_DIR {str(out)!r} exists and is not a folder")
    if out.resolve() == source.resolve():
        return _error(
            "OUT_DIR is SOURCE_DIR; the student versions would overwrite the solutions. "
            "Give another folder."
        )
    paths = _notebooks(source, out.resolve())
    if not paths:
        return _error(f"no notebooks (*.ipynb) in SOURCE_DIR {str(source)!r}")

    released = []
    for path in paths:
        rel = path.relative_to(source)
        try:
            nb = nbformat.read(path, as_version=4)
        except Exception as exc:  # unreadable JSON or not a notebook
            return _error(f"cannot read {path}: {exc}")
        try:
            student, stats = _release(nb, str(path))
        except ReleaseError as exc:
            return _error(f"{exc}; nothing was written")
        released.append((out / rel, student, stats))

    existing = [str(target) for target, _, _ in released if target.exists()]
    if existing and not args.force:
        listed = "\n  ".join(existing)
        return _error(
            f"refusing to overwrite {len(existing)} existing file(s) (a student's work may be "
            f"in them); nothing was written. Use --force to overwrite:\n  {listed}"
        )
    for target, student, stats in released:
        target.parent.mkdir(parents=True, exist_ok=True)
        text = nbformat.writes(student)
        target.write_text(text if text.endswith("\n") else text + "\n", encoding="utf-8")
        print(f"wrote {target} ({stats})")
    print(f"{len(released)} student notebook{'s' if len(released) != 1 else ''} in {out}")
    return 0


if __name__ == "__main__":  # pragma: no cover - exercised through a subprocess in the tests
    sys.exit(main())
