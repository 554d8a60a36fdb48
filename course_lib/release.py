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
import errno
import os
import re
import shutil
import sys
import tempfile
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path

import nbformat
from nbformat import NotebookNode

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
        real = _real(folder)
        if real in seen:
            notes.append(f"skipped {folder}: a link to a folder already searched ({real})")
            return
        seen.add(real)
        if rel.parts and (_inside(real, out) or _inside(out, real)):
            where = "is inside" if _inside(real, out) else "contains"
            problems.append(f"{folder} -> {real}, which {where} OUT_DIR")
            return
        for entry in sorted(folder.iterdir(), key=lambda e: e.name):
            if entry.name.startswith("."):
                continue
            if entry.is_dir():  # follows a link to a folder
                walk(entry, rel / entry.name)
            elif entry.name.endswith(".ipynb") and entry.is_file():
                if entry.is_symlink() and _inside(_real(entry), out):
                    problems.append(f"{entry} -> {_real(entry)}, which is inside OUT_DIR")
                else:
                    found.append((entry, rel / entry.name))
            elif entry.name.endswith(".ipynb"):
                notes.append(f"skipped {entry}: not a file (a broken link?)")

    walk(source, Path())
    return found, notes, problems


def _error(message: str) -> int:
    print(f"course-release: error: {message}", file=sys.stderr)
    return 1


def _real(path: Path) -> Path:
    """``path`` with every link resolved; a link loop is left as it is (not an error here)."""
    try:
        return path.resolve()
    except (OSError, RuntimeError):  # RuntimeError: Python < 3.13 on a symlink loop
        return Path(os.path.abspath(path))


def _file_key(path: Path) -> tuple[int, int] | None:
    """The device and inode of what ``path`` leads to, or None if it leads nowhere."""
    try:
        st = os.stat(path)
    except (OSError, ValueError):
        return None
    return st.st_dev, st.st_ino


def _inside(path: Path, folder: Path) -> bool:
    """Whether ``path`` is ``folder`` or lies inside it.

    Folders are compared as files (device and inode), not by name, where they exist: on a
    case-insensitive file system ``Notes`` is ``notes``, and a folder mounted twice is one
    folder. ``path`` should be resolved, so that its parents are the folders above it.
    """
    if path == folder or path.is_relative_to(folder):
        return True
    key = _file_key(folder)
    return key is not None and any(_file_key(p) == key for p in (path, *path.parents))


def _first_folder(out: Path, target: Path, test: Callable[[Path], bool]) -> Path | None:
    """The outermost folder between ``out`` and ``target`` (both left out) that passes ``test``."""
    rel = target.relative_to(out)
    folders = (out.joinpath(*rel.parts[:k]) for k in range(1, len(rel.parts)))
    return next((folder for folder in folders if test(folder)), None)


def _links_in_out(out: Path, targets: list[Path]) -> list[str]:
    """The links to folders under ``out`` that a target would be written through."""
    problems = []
    for target in targets:
        link = _first_folder(out, target, Path.is_symlink)
        if link is not None:
            broken = "" if link.exists() else " (a broken link)"
            problems.append(f"{link} -> {os.readlink(link)}{broken}")
    return list(dict.fromkeys(problems))


def _conflicts(out: Path, targets: list[Path]) -> list[str]:
    """Paths under ``out`` that are in the way of a target (a file where a folder must go...)."""
    problems = []
    for target in targets:
        file = _first_folder(out, target, lambda p: p.exists() and not p.is_dir())
        if file is not None:
            problems.append(f"{file} is a file, but {target} needs it to be a folder")
        elif target.is_dir():
            problems.append(f"{target} is a folder, not a notebook")
    return list(dict.fromkeys(problems))


def _unwritable(out: Path, targets: list[Path]) -> list[str]:
    """The existing folders a target (or its new folders) would be made in but cannot be."""
    folders = set()
    for target in targets:
        folder = target.parent
        while not folder.exists() and folder != folder.parent:
            folder = folder.parent
        folders.add(folder)
    return [str(f) for f in sorted(folders) if not os.access(f, os.W_OK | os.X_OK)]


_TMP_MARK = ".course-release-incomplete"


def _scratch(out: Path) -> Path:
    """A fresh, private temporary folder beside ``out``.

    It is made inside ``out`` instead when ``out`` is a mount point (a rename works only
    within one file system) or when the folder above ``out`` may not be written to.

    Leftovers of a killed earlier run, beside ``out`` or inside it (recognised by their name
    and marker file), are removed first.
    """
    parent = out.parent
    while not parent.is_dir() and parent != parent.parent:  # OUT's folder may not exist yet
        parent = parent.parent
    prefix = f".{out.name}.course-release-"
    leftovers = []
    for folder, start in ((parent, prefix), (out, ".course-release-")):
        try:
            leftovers += [e for e in folder.iterdir() if e.name.startswith(start)]
        except OSError:  # OUT not made yet, or a folder we may not list
            pass
    for old in leftovers:
        if old.is_dir() and not old.is_symlink() and (old / _TMP_MARK).is_file():
            shutil.rmtree(old, ignore_errors=True)
    if out.is_dir() and os.stat(out).st_dev != os.stat(parent).st_dev:
        tmp = Path(tempfile.mkdtemp(prefix=".course-release-", dir=out))  # a mount point
    else:
        try:  # private (0700) until published
            tmp = Path(tempfile.mkdtemp(prefix=prefix, dir=parent))
        except PermissionError:
            if not out.is_dir():
                raise
            # OUT's folder is not ours to write in, OUT is: the same file system, inside it
            tmp = Path(tempfile.mkdtemp(prefix=".course-release-", dir=out))
    try:
        (tmp / _TMP_MARK).write_text("an unfinished course-release; safe to delete\n")
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
    return tmp


def _real_folders(root: Path, rel: Path) -> list[Path]:
    """Make the folders ``root / rel`` one level at a time; returns those it made.

    Raises ``OSError`` where a link (wherever it leads) or a file is on the way: nothing is
    ever written through a link.
    """
    made = []
    folder = root
    for part in rel.parts:
        folder = folder / part
        if folder.is_symlink():
            raise OSError(errno.ELOOP, "a link where a real folder must be", str(folder))
        if not folder.is_dir():
            folder.mkdir()  # FileExistsError for a file
            made.append(folder)
    return made


#: a new file only, never through a link at its name
_NEW_FILE = os.O_WRONLY | os.O_CREAT | os.O_EXCL | getattr(os, "O_NOFOLLOW", 0)
_NEW_FILE |= getattr(
    os, "O_BINARY", 0
)  # Windows: Python translates the newlines, not the C library


def _write_notebook(root: Path, rel: Path, nb: NotebookNode) -> None:
    """Write one notebook to the new file ``root / rel``, in real folders only."""
    text = nbformat.writes(nb)
    _real_folders(root, rel.parent)
    with open(os.open(root / rel, _NEW_FILE, 0o666), "w", encoding="utf-8") as fh:
        fh.write(text if text.endswith("\n") else text + "\n")
        fh.flush()
        os.fsync(fh.fileno())


class _PublishError(OSError):
    """A rename into OUT failed; ``undone`` says whether the earlier ones were undone."""

    def __init__(self, cause: OSError, undone: bool) -> None:
        super().__init__(str(cause))
        self.undone = undone


def _keep(path: Path, copy_at: Path) -> None:
    """Keep what ``path`` is (a file or a link, not followed) at ``copy_at`` too.

    A second name for the same file where the file system allows it, else a copy.
    """
    try:
        os.link(path, copy_at, follow_symlinks=False)
    except (OSError, NotImplementedError):
        shutil.copy2(path, copy_at, follow_symlinks=False)


def _publish(tmp: Path, out: Path, rels: list[Path]) -> None:
    """Move the finished notebooks from ``tmp`` into ``out``, one atomic rename each.

    When ``out`` does not exist yet, the whole folder is renamed into place at once (after
    taking a folder's usual mode). Otherwise each notebook is renamed into real folders of
    ``out`` (``os.replace`` replaces a link at the target by the file; it never writes
    through it); the file it replaces is first kept in ``tmp``, so that when a rename fails,
    the ones made so far are undone and ``out`` is left as it was.
    """
    if not os.path.lexists(out):
        missing = [p for p in out.parents if not os.path.lexists(p)]
        try:
            out.parent.mkdir(parents=True, exist_ok=True)
            (tmp / _TMP_MARK).unlink()
            umask = os.umask(0)
            os.umask(umask)
            os.chmod(tmp, 0o777 & ~umask)  # mkdtemp made it private; OUT gets the usual mode
            os.replace(tmp, out)
        except OSError:
            for folder in missing:  # innermost first: the folders made for OUT go too
                try:
                    folder.rmdir()
                except OSError:
                    pass
            raise
        return
    replaced = Path(".replaced")  # no notebook's path starts with a dot
    done: list[tuple[Path, Path | None]] = []
    made: list[Path] = []
    try:
        for rel in rels:
            target = out / rel
            made += _real_folders(out, rel.parent)
            old = None
            if os.path.lexists(target):
                _real_folders(tmp, replaced / rel.parent)
                old = tmp / replaced / rel
                _keep(target, old)
            done.append((target, old))
            os.replace(tmp / rel, target)  # the target is never missing, not even killed here
    except OSError as exc:
        undone = True
        for target, old in reversed(done):
            try:
                if old is None:
                    target.unlink(missing_ok=True)
                else:
                    os.replace(old, target)
            except OSError:
                undone = False
        for folder in reversed(made):
            try:
                folder.rmdir()
            except OSError:
                undone = False
        raise _PublishError(exc, undone) from exc


def _nearest_existing(path: Path) -> Path:
    """``path`` or the closest of its parents that exists (as a link or anything else)."""
    while not os.path.lexists(path) and path != path.parent:
        path = path.parent
    return path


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
    above = _nearest_existing(out)
    if not above.is_dir():
        what = "a broken link" if above.is_symlink() and not above.exists() else "a file"
        return _error(
            f"OUT_DIR {str(out)!r} cannot be made: {str(above)!r} is {what}, not a folder. "
            "Give a folder that exists or can be made."
        )
    src_real, out_real = _real(source), _real(out)
    if _inside(out_real, src_real) and _inside(src_real, out_real):
        return _error(
            "OUT_DIR is SOURCE_DIR; the student versions would overwrite the solutions. "
            "Give another folder."
        )
    if _inside(src_real, out_real):
        return _error(
            f"OUT_DIR {str(out)!r} contains SOURCE_DIR {str(source)!r}: the student versions "
            "would be written among the instructor's files. Give a folder outside it, e.g. "
            f"{str(out / 'student')!r}."
        )
    if _inside(out_real, src_real):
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
    sources = {_file_key(path) for path, _ in found}
    into_source = [
        f"{t} -> {_real(t)}"
        for t in targets
        if _inside(_real(t), src_real) or (os.path.lexists(t) and _file_key(t) in sources)
    ]
    if into_source:
        listed = "\n  ".join(into_source)
        return _error(
            f"{len(into_source)} target(s) in OUT_DIR lead, through a link, into SOURCE_DIR "
            f"or onto a source notebook; writing there would destroy the solutions. Nothing "
            f"was written (not even with --force). Remove the links:\n  {listed}"
        )
    links = _links_in_out(out, targets)
    if links:
        listed = "\n  ".join(links)
        return _error(
            f"{len(links)} folder(s) in OUT_DIR are links; the student versions are written "
            "into real folders only, never through a link, so nothing was "
            f"written (not even with --force). Remove the links (the folders will be made):"
            f"\n  {listed}"
        )
    conflicts = _conflicts(out, targets)
    if conflicts:
        listed = "\n  ".join(conflicts)
        return _error(f"paths in OUT_DIR are in the way; nothing was written:\n  {listed}")
    unwritable = _unwritable(out, targets)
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
        tmp = _scratch(out)
    except OSError as exc:
        return _error(f"cannot make a temporary folder beside OUT_DIR {str(out)!r}: {exc}")
    try:  # whatever happens, the temporary folder goes (after a whole rename it is OUT)
        try:
            for rel, student, _ in released:
                _write_notebook(tmp, rel, student)
        except (OSError, ValueError) as exc:
            return _error(f"writing the student versions failed ({exc}); OUT_DIR was not changed")
        try:
            _publish(tmp, out, rels)
        except _PublishError as exc:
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
