"""Writing a folder of files all or nothing, never through a link (private to course_lib).

The file machinery of :mod:`course_lib.release` (``course-release``), apart from what it
writes: comparing paths as files (device and inode), the checks made before anything is
written (links, paths in the way, folders that cannot be written to), a private scratch
folder beside the output, new files made in real folders only, and the atomic renames into
place that are undone when one fails. Every function takes and returns :class:`pathlib.Path`
values; nothing here prints.
"""

from __future__ import annotations

import errno
import os
import shutil
import tempfile
from collections.abc import Callable
from pathlib import Path

__all__ = [
    "real_path",
    "file_key",
    "inside",
    "links_in_out",
    "paths_in_the_way",
    "unwritable_folders",
    "scratch",
    "real_folders",
    "write_new_file",
    "PublishError",
    "publish",
    "nearest_existing",
]


def real_path(path: Path) -> Path:
    """``path`` with every link resolved; a link loop is left as it is (not an error here)."""
    try:
        return path.resolve()
    except (OSError, RuntimeError):  # RuntimeError: Python < 3.13 on a symlink loop
        return Path(os.path.abspath(path))


def file_key(path: Path) -> tuple[int, int] | None:
    """The device and inode of what ``path`` leads to, or None if it leads nowhere."""
    try:
        st = os.stat(path)
    except (OSError, ValueError):
        return None
    return st.st_dev, st.st_ino


def inside(path: Path, folder: Path) -> bool:
    """Whether ``path`` is ``folder`` or lies inside it.

    Folders are compared as files (device and inode), not by name, where they exist: on a
    case-insensitive file system ``Notes`` is ``notes``, and a folder mounted twice is one
    folder. ``path`` should be resolved, so that its parents are the folders above it.
    """
    if path == folder or path.is_relative_to(folder):
        return True
    key = file_key(folder)
    return key is not None and any(file_key(p) == key for p in (path, *path.parents))


def _first_folder(out: Path, target: Path, test: Callable[[Path], bool]) -> Path | None:
    """The outermost folder between ``out`` and ``target`` (both left out) that passes ``test``."""
    rel = target.relative_to(out)
    folders = (out.joinpath(*rel.parts[:k]) for k in range(1, len(rel.parts)))
    return next((folder for folder in folders if test(folder)), None)


def links_in_out(out: Path, targets: list[Path]) -> list[str]:
    """The links to folders under ``out`` that a target would be written through."""
    problems = []
    for target in targets:
        link = _first_folder(out, target, Path.is_symlink)
        if link is not None:
            broken = "" if link.exists() else " (a broken link)"
            problems.append(f"{link} -> {os.readlink(link)}{broken}")
    return list(dict.fromkeys(problems))


def paths_in_the_way(out: Path, targets: list[Path]) -> list[str]:
    """Paths under ``out`` that are in the way of a target (a file where a folder must go...)."""
    problems = []
    for target in targets:
        file = _first_folder(out, target, lambda p: p.exists() and not p.is_dir())
        if file is not None:
            problems.append(f"{file} is a file, but {target} needs it to be a folder")
        elif target.is_dir():
            problems.append(f"{target} is a folder, not a notebook")
    return list(dict.fromkeys(problems))


def unwritable_folders(out: Path, targets: list[Path]) -> list[str]:
    """The existing folders a target (or its new folders) would be made in but cannot be."""
    folders = set()
    for target in targets:
        folder = target.parent
        while not folder.exists() and folder != folder.parent:
            folder = folder.parent
        folders.add(folder)
    return [str(f) for f in sorted(folders) if not os.access(f, os.W_OK | os.X_OK)]


_TMP_MARK = ".course-release-incomplete"


def scratch(out: Path) -> Path:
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


def real_folders(root: Path, rel: Path) -> list[Path]:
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


def write_new_file(root: Path, rel: Path, text: str) -> None:
    """Write ``text`` to the new file ``root / rel`` (UTF-8, flushed to disk), in real folders only.

    The file must not exist, and neither its name nor a folder on the way may be a link.
    """
    real_folders(root, rel.parent)
    with open(os.open(root / rel, _NEW_FILE, 0o666), "w", encoding="utf-8") as fh:
        fh.write(text)
        fh.flush()
        os.fsync(fh.fileno())


class PublishError(OSError):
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


def publish(tmp: Path, out: Path, rels: list[Path]) -> None:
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
            made += real_folders(out, rel.parent)
            old = None
            if os.path.lexists(target):
                real_folders(tmp, replaced / rel.parent)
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
        raise PublishError(exc, undone) from exc


def nearest_existing(path: Path) -> Path:
    """``path`` or the closest of its parents that exists (as a link or anything else)."""
    while not os.path.lexists(path) and path != path.parent:
        path = path.parent
    return path
