"""Make the student version of the course: solutions out, hidden tests out, outputs out.

Usage::

    python -m course_lib.release SOURCE_DIR OUT_DIR [--force]
    course-release SOURCE_DIR OUT_DIR [--force]

Every notebook under ``SOURCE_DIR`` (searched recursively, following links to folders once
each, and saying so when a link leads back to a folder already searched; hidden folders such
as ``.ipynb_checkpoints`` are skipped) is written to the same relative path under
``OUT_DIR``, changed as nbgrader's ``generate_assignment`` changes it:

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
as a solution or grade cell, markers that do not pair up, or an nbgrader flag (``solution``,
``grade``, ``locked``, ``task``) that is not a JSON boolean (nbgrader's schema refuses it
too; the string ``"false"`` is not read as true or false but refused) stop the run with an
error that names the notebook and the cell, as does a missing or empty ``SOURCE_DIR``, one
with no notebooks or with a folder that cannot be listed, and two notebooks whose paths differ
only in case (one file on macOS and Windows). The images attached to a Markdown solution go
with the solution; those the rest of the cell still shows stay.

Nothing is lost and nothing is half-written, and nothing is written outside ``OUT_DIR``:

- ``OUT_DIR`` may not be empty (``""`` would mean the current folder), be, contain or lie
  inside ``SOURCE_DIR``, nor lie under a file; folders and notebooks are compared as files,
  not names, so a case-insensitive file system or a second mount of the same folder does not
  hide an overlap. A folder or notebook of ``SOURCE_DIR`` reached through a link may not lie
  inside ``OUT_DIR`` either (the student versions would be released again);
- a target that leads through a link into ``SOURCE_DIR`` is refused, even with
  ``--force``; with ``--force`` a link elsewhere is replaced by the file, never written
  through;
- a link to a folder inside ``OUT_DIR`` (wherever it leads) is refused, even with
  ``--force``: the student versions are written into real folders only;
- a path in the way (a file where a folder must go, a folder where a notebook must go) or a
  folder that cannot be written to is reported before anything is written;
- nothing is overwritten without ``--force``: if any target exists, the run stops before
  writing anything and names those files (a student's work is never lost by accident);
- every notebook is processed in memory, then written into a private temporary folder beside
  ``OUT_DIR`` (never through a link, not even one that appears there meanwhile) and moved
  into place (one rename per notebook, or of the whole folder when ``OUT_DIR`` is new) only
  when all of them were written. If a rename fails, those already made are undone. A run
  that fails leaves ``OUT_DIR`` as it was and removes its temporary folder; a run killed
  before the renames leaves ``OUT_DIR`` as it was, and its leftover temporary folder is
  removed by the next run.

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
import os
import re
import shutil
import sys
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import nbformat
from nbformat import NotebookNode

from ._files import (
    PublishError,
    file_key,
    inside,
    links_in_out,
    nearest_existing,
    paths_in_the_way,
    publish,
    real_path,
    scratch,
    unwritable_folders,
    write_new_file,
)
from ._validate import instance, integer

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
    """What :func:`release_notebook` changed in one notebook.

    Each count is an ``int >= 0``; anything else is a ``TypeError`` or ``ValueError``
    naming the field.

    Examples
    --------
    >>> print(ReleaseStats(solutions=1, outputs=3))
    1 solution replaced, 0 hidden-test regions removed, 3 outputs cleared
    >>> ReleaseStats(outputs=None)
    Traceback (most recent call last):
    ...
    TypeError: outputs must be an integer >= 0, got NoneType None
    """

    solutions: int = 0
    hidden_tests: int = 0
    outputs: int = 0

    def __post_init__(self) -> None:
        for field in ("solutions", "hidden_tests", "outputs"):
            setattr(self, field, integer(field, getattr(self, field), low=0))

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


#: nbgrader's cell metadata schema (v3) makes these JSON booleans.
_FLAGS = ("solution", "grade", "locked", "task")


def _checked_nbgrader(cell: NotebookNode, where: str) -> dict:
    """The cell's nbgrader metadata, after checking its flags are real booleans.

    nbgrader validates the metadata against its JSON schema and refuses a notebook whose
    ``solution``, ``grade``, ``locked`` or ``task`` is not ``true``/``false``; so does this
    tool, rather than guess (``bool("false")`` is True).
    """
    raw = cell.get("metadata", {}).get("nbgrader")
    if raw is None:
        return {}
    if not isinstance(raw, dict):
        raise ReleaseError(f"{where}: metadata.nbgrader must be an object, got {raw!r}")
    for key in _FLAGS:
        if key in raw and not isinstance(raw[key], bool):
            raise ReleaseError(
                f"{where}: nbgrader {key!r} is {raw[key]!r}, not true or false; nbgrader's "
                "metadata schema allows only a JSON boolean there (nbgrader refuses the "
                "notebook too), so fix the metadata rather than have it guessed"
            )
    return raw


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


def _drop_unused_attachments(cell: NotebookNode) -> None:
    """Remove the attachments (pasted images) that the cell's new source no longer shows.

    A Markdown answer's images go with the answer; those the question still refers to
    (``attachment:NAME``) stay.
    """
    attachments = cell.get("attachments")
    if not isinstance(attachments, dict):
        cell.pop("attachments", None)
        return
    kept = {k: v for k, v in attachments.items() if f"attachment:{k}" in cell.source}
    if kept:
        cell["attachments"] = kept
    else:
        del cell["attachments"]


def _unmarked(where: str, region: str, kind: str) -> ReleaseError:
    """The error for a ``region`` region in a cell that nbgrader's metadata does not mark as a
    ``kind`` cell (nbgrader refuses such a notebook too)."""
    return ReleaseError(
        f"{where} has a {region} region but is not a {kind} cell; mark it with metadata "
        f'{{"nbgrader": {{"{kind}": true, ...}}}} (nbgrader refuses it too)'
    )


def _release(nb: NotebookNode, name: str) -> tuple[NotebookNode, ReleaseStats]:
    nb = copy.deepcopy(nb)
    stats = ReleaseStats()
    for index, cell in enumerate(nb.cells):
        where = _where(name, index, cell)
        meta = _checked_nbgrader(cell, where)
        is_solution = bool(meta.get("solution"))
        is_grade = bool(meta.get("grade"))
        source = cell.source
        if cell.cell_type in ("code", "markdown"):
            stub = CODE_STUB if cell.cell_type == "code" else TEXT_STUB
            source, solutions = _strip_regions(source, BEGIN_SOLUTION, END_SOLUTION, stub, where)
            if solutions and not is_solution:
                raise _unmarked(where, "solution", "solution")
            if is_solution and not solutions:
                source, solutions = stub, 1
            source, hidden = _strip_regions(source, BEGIN_HIDDEN, END_HIDDEN, None, where)
            if hidden and not is_grade:
                raise _unmarked(where, "hidden-test", "grade")
            stats.solutions += solutions
            stats.hidden_tests += hidden
            cell.source = source
            if is_solution:
                _drop_unused_attachments(cell)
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
    instance("nb", nb, NotebookNode, "a notebook (nbformat.read(..., as_version=4))")
    instance("name", name, str, "a non-empty string")
    if not name:
        raise ValueError("name must be a non-empty string, got ''")
    return _release(nb, name)[0]


def _notebooks(source: Path, out: Path) -> tuple[list[tuple[Path, Path]], list[str], list[str]]:
    """Every notebook under ``source`` as ``(path, relative path)``, notes and problems.

    Hidden files and folders (``.ipynb_checkpoints``) are skipped. Symbolic links to folders
    are followed (an instructor may link a shared folder in), once per real folder: a link
    back to a folder already searched is skipped, and said so in the notes. A folder or
    notebook that is (through a link) inside the real output folder ``out``, or a folder that
    contains it, is a problem: the student versions would be released again.
    """
    found: list[tuple[Path, Path]] = []
    notes: list[str] = []
    problems: list[str] = []
    seen: set[Path] = set()

    def walk(folder: Path, rel: Path) -> None:
        real = real_path(folder)
        if real in seen:
            notes.append(f"skipped {folder}: a link to a folder already searched ({real})")
            return
        seen.add(real)
        if rel.parts and (inside(real, out) or inside(out, real)):
            where = "is inside" if inside(real, out) else "contains"
            problems.append(f"{folder} -> {real}, which {where} OUT_DIR")
            return
        for entry in sorted(folder.iterdir(), key=lambda e: e.name):
            if entry.name.startswith("."):
                continue
            if entry.is_dir():  # follows a link to a folder
                walk(entry, rel / entry.name)
            elif entry.name.endswith(".ipynb") and entry.is_file():
                if entry.is_symlink() and inside(real_path(entry), out):
                    problems.append(f"{entry} -> {real_path(entry)}, which is inside OUT_DIR")
                else:
                    found.append((entry, rel / entry.name))
            elif entry.name.endswith(".ipynb"):
                notes.append(f"skipped {entry}: not a file (a broken link?)")

    walk(source, Path())
    return found, notes, problems


def _error(message: str) -> int:
    print(f"course-release: error: {message}", file=sys.stderr)
    return 1


def _write_notebook(root: Path, rel: Path, nb: NotebookNode) -> None:
    """Write one notebook to the new file ``root / rel``, in real folders only."""
    text = nbformat.writes(nb)
    write_new_file(root, rel, text if text.endswith("\n") else text + "\n")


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
        marker, an empty ``OUT_DIR``, ``OUT_DIR`` overlapping ``SOURCE_DIR`` or under a file,
        a link, path conflict or unwritable folder in ``OUT_DIR``, or targets that exist
        without ``--force``); argparse exits with 2 on bad usage.

    Examples
    --------
    An empty ``OUT_DIR`` is refused, with a sentence on standard error:

    >>> main(["notebooks", ""])
    1
    """
    parser = argparse.ArgumentParser(
        prog="course-release",
        description=(
            "Write student versions of the course notebooks: solution regions replaced by "
            "'# YOUR CODE HERE' / 'raise NotImplementedError()', hidden tests removed, all "
            "outputs and widget state cleared. Only notebooks are written, all or none, and "
            "only inside OUT_DIR."
        ),
    )
    parser.add_argument("source_dir", metavar="SOURCE_DIR", help="folder of source notebooks")
    parser.add_argument("out_dir", metavar="OUT_DIR", help="folder for the student notebooks")
    parser.add_argument(
        "--force", action="store_true", help="overwrite notebooks that already exist in OUT_DIR"
    )
    args = parser.parse_args(argv)
    if not args.source_dir.strip():
        return _error(
            f"SOURCE_DIR is empty ({args.source_dir!r}); an empty path would mean the current "
            "folder. Give the folder by name, e.g. 'notebooks' (or '.' for the current folder)."
        )
    if not args.out_dir.strip():
        return _error(
            f"OUT_DIR is empty ({args.out_dir!r}); an empty path would mean the current folder, "
            "and the student versions would be written among whatever is there. Give the "
            "folder by name, e.g. 'student'."
        )
    source = Path(args.source_dir)
    out = Path(os.path.abspath(args.out_dir))  # what is checked is what is written
    if not source.exists():
        return _error(f"SOURCE_DIR {str(source)!r} does not exist")
    if not source.is_dir():
        return _error(f"SOURCE_DIR {str(source)!r} is not a folder")
    if out.exists() and not out.is_dir():
        return _error(f"OUT_DIR {str(out)!r} exists and is not a folder")
    if out.is_symlink() and not out.exists():
        return _error(f"OUT_DIR {str(out)!r} is a broken link; remove it or give a folder")
    above = nearest_existing(out)
    if not above.is_dir():
        what = "a broken link" if above.is_symlink() and not above.exists() else "a file"
        return _error(
            f"OUT_DIR {str(out)!r} cannot be made: {str(above)!r} is {what}, not a folder. "
            "Give a folder that exists or can be made."
        )
    src_real, out_real = real_path(source), real_path(out)
    if inside(out_real, src_real) and inside(src_real, out_real):
        return _error(
            "OUT_DIR is SOURCE_DIR; the student versions would overwrite the solutions. "
            "Give another folder."
        )
    if inside(src_real, out_real):
        return _error(
            f"OUT_DIR {str(out)!r} contains SOURCE_DIR {str(source)!r}: the student versions "
            "would be written among the instructor's files. Give a folder outside it, e.g. "
            f"{str(out / 'student')!r}."
        )
    if inside(out_real, src_real):
        return _error(
            f"OUT_DIR {str(out)!r} is inside SOURCE_DIR {str(source)!r}: the student versions "
            "would sit beside the solutions (and be released again next time). Give a folder "
            "outside it."
        )
    try:
        found, notes, problems = _notebooks(source, out_real)
    except OSError as exc:  # a folder that cannot be listed: no release with notebooks missing
        return _error(f"cannot search SOURCE_DIR {str(source)!r} ({exc}); nothing was written")
    for note in notes:
        print(f"course-release: {note}", file=sys.stderr)
    if problems:
        listed = "\n  ".join(problems)
        return _error(
            f"{len(problems)} link(s) in SOURCE_DIR lead into OUT_DIR (or to a folder holding "
            "it): the student versions would be released again as sources. Nothing was "
            f"written. Remove the links:\n  {listed}"
        )
    if not found:
        return _error(f"no notebooks (*.ipynb) in SOURCE_DIR {str(source)!r}")

    released = []
    for path, rel in found:
        try:
            nb = nbformat.read(path, as_version=4)
        except Exception as exc:  # unreadable JSON or not a notebook
            return _error(f"cannot read {path}: {exc}; nothing was written")
        try:
            student, stats = _release(nb, str(path))
        except ReleaseError as exc:
            return _error(f"{exc}; nothing was written")
        released.append((rel, student, stats))

    rels = [rel for rel, _, _ in released]
    by_case: dict[str, list[str]] = {}
    for rel in rels:
        by_case.setdefault(rel.as_posix().casefold(), []).append(rel.as_posix())
    clashes = [" and ".join(names) for names in by_case.values() if len(names) > 1]
    if clashes:
        listed = "\n  ".join(clashes)
        return _error(
            f"{len(clashes)} set(s) of notebooks differ only in upper and lower case; on a "
            "case-insensitive file system (macOS, Windows) each set would be one file, and "
            f"all but one notebook lost. Nothing was written. Rename them:\n  {listed}"
        )
    targets = [out / rel for rel in rels]
    sources = {file_key(path) for path, _ in found}
    into_source = [
        f"{t} -> {real_path(t)}"
        for t in targets
        if inside(real_path(t), src_real) or (os.path.lexists(t) and file_key(t) in sources)
    ]
    if into_source:
        listed = "\n  ".join(into_source)
        return _error(
            f"{len(into_source)} target(s) in OUT_DIR lead, through a link, into SOURCE_DIR "
            f"or onto a source notebook; writing there would destroy the solutions. Nothing "
            f"was written (not even with --force). Remove the links:\n  {listed}"
        )
    links = links_in_out(out, targets)
    if links:
        listed = "\n  ".join(links)
        return _error(
            f"{len(links)} folder(s) in OUT_DIR are links; the student versions are written "
            "into real folders only, never through a link, so nothing was "
            f"written (not even with --force). Remove the links (the folders will be made):"
            f"\n  {listed}"
        )
    conflicts = paths_in_the_way(out, targets)
    if conflicts:
        listed = "\n  ".join(conflicts)
        return _error(f"paths in OUT_DIR are in the way; nothing was written:\n  {listed}")
    unwritable = unwritable_folders(out, targets)
    if unwritable:
        listed = "\n  ".join(unwritable)
        return _error(
            f"cannot write into {len(unwritable)} folder(s) (permission denied or read-only); "
            f"nothing was written:\n  {listed}"
        )
    existing = [str(t) for t in targets if os.path.lexists(t)]
    if existing and not args.force:
        listed = "\n  ".join(existing)
        return _error(
            f"refusing to overwrite {len(existing)} existing file(s) (a student's work may be "
            f"in them); nothing was written. Use --force to overwrite:\n  {listed}"
        )

    try:
        tmp = scratch(out)
    except OSError as exc:
        return _error(f"cannot make a temporary folder beside OUT_DIR {str(out)!r}: {exc}")
    try:  # whatever happens, the temporary folder goes (after a whole rename it is OUT)
        try:
            for rel, student, _ in released:
                _write_notebook(tmp, rel, student)
        except (OSError, ValueError) as exc:
            return _error(f"writing the student versions failed ({exc}); OUT_DIR was not changed")
        try:
            publish(tmp, out, rels)
        except PublishError as exc:
            return _error(
                f"moving the student versions into {out} failed ({exc}); "
                + (
                    "the renames already made were undone, so OUT_DIR is as it was"
                    if exc.undone
                    else "some could not be undone: every file there is whole, but some may be "
                    "the new versions"
                )
            )
        except OSError as exc:
            return _error(f"making OUT_DIR {out} failed ({exc}); nothing was written")
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    for rel, _, stats in released:
        print(f"wrote {out / rel} ({stats})")
    print(f"{len(released)} student notebook{'s' if len(released) != 1 else ''} in {out}")
    return 0


if __name__ == "__main__":  # pragma: no cover - exercised through a subprocess in the tests
    sys.exit(main())
