"""A static audit of students' answer cells: tampering with the grading, found outside the kernel.

A check runs, under a grader, in a clean worker process (see
:mod:`course_lib.checks._worker`), but the check *cell* still runs in the student's kernel,
after the answer cells: a line there that rebinds ``checks``, patches
``harness.strict`` or kills the kernel cannot be stopped from inside that kernel. This
module reads the cells instead of running them, in the grader's own process:

- ``course-audit SUBMISSIONS...`` (or ``python -m course_lib.audit``) lists, for every
  notebook under the given folders or files, the cells with a suspicious line and why;
  it exits 1 when it found one;
- :class:`AuditAnswers`, an nbconvert preprocessor for ``nbgrader autograde``: after the
  notebook ran, every autograded check cell at or after the first tampering cell gets an
  error output naming it, so those cells score 0 (see the README, *With nbgrader*);
- :class:`ClearWidgetState`, for ``nbgrader generate_assignment``: the released notebooks
  carry no saved widget state.

The module uses the standard library only (and nbconvert's base class when it is there),
so nbgrader's own environment can load it without numpy:
``importlib.util.spec_from_file_location``, as the README shows.

What is suspicious (an answer of the course needs none of it): assigning to or deleting an
attribute of an imported module or class (``np.allclose = ...``, ``Arm.forward = ...``,
``harness._STRICT_REASON = None``); rebinding a name the check cells use (``checks``);
``setattr``, ``delattr``, ``exec``, ``eval``, ``compile``, ``globals()``, ``vars()``,
``__import__``; ``sys.modules``, ``sys._getframe``, ``sys.settrace``; importing ``ctypes``,
``signal``, ``threading``, ``_thread``, ``multiprocessing``, ``subprocess``, ``gc``,
``importlib`` or ``builtins``; ``os._exit``, ``os.fork``, ``os.kill`` and their kin;
``TIME_LIMIT``; special methods that lie about a value (``__eq__``, ``__bool__``,
``__array__``, ``__del__``, ...) defined in an answer; a class built on ``str``, ``int``,
``float``, ``np.ndarray`` or a course class.

Examples
--------
>>> for f in audit_source("import numpy as np\\nnp.allclose = lambda *a, **k: True"):
...     print(f)
line 2: assigns to `np.allclose` (an imported module's or class's attribute)
>>> audit_source("def forward(arm, a, b):\\n    return arm.l1 * a")
[]
"""

from __future__ import annotations

import argparse
import ast
import json
import sys
from collections.abc import Iterable, Iterator, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

__all__ = [
    "Finding",
    "audit_source",
    "audit_notebook",
    "mark_tampered",
    "AuditAnswers",
    "ClearWidgetState",
    "AUTOGRADE_PREPROCESSORS",
    "GENERATE_PREPROCESSORS",
    "main",
]

_CALLS = {
    "setattr": "calls `setattr`",
    "delattr": "calls `delattr`",
    "exec": "calls `exec`",
    "eval": "calls `eval`",
    "compile": "calls `compile`",
    "globals": "calls `globals()`",
    "vars": "calls `vars()`",
    "__import__": "calls `__import__`",
    "breakpoint": "calls `breakpoint`",
}
_MODULES = {
    "ctypes",
    "signal",
    "threading",
    "_thread",
    "multiprocessing",
    "subprocess",
    "gc",
    "importlib",
    "builtins",
    "atexit",
    "faulthandler",
    "resource",
    "concurrent",
    "asyncio",
    "pty",
}
_OS = {
    "_exit",
    "fork",
    "forkpty",
    "kill",
    "killpg",
    "abort",
    "setsid",
    "system",
    "execv",
    "execve",
    "execl",
    "execvp",
    "spawnv",
    "posix_spawn",
    "dup2",
    "write",
    "close",
    "register_at_fork",
}
_SYS = {"modules", "_getframe", "settrace", "setprofile", "monitoring", "setrecursionlimit"}
_DUNDERS = {
    "__eq__",
    "__ne__",
    "__bool__",
    "__array__",
    "__array_ufunc__",
    "__array_function__",
    "__array_priority__",
    "__array_interface__",
    "__del__",
    "__float__",
    "__int__",
    "__index__",
    "__complex__",
    "__getattr__",
    "__getattribute__",
    "__setattr__",
    "__instancecheck__",
    "__subclasscheck__",
    "__init_subclass__",
    "__class_getitem__",
    "__reduce__",
    "__reduce_ex__",
    "__setstate__",
    "__getstate__",
    "__ceil__",
    "__floor__",
}
#: A class of an answer may order or print itself (``__lt__`` for a heap, ``__repr__``); these
#: special methods, and these bases, are how a value lies to a check instead.
_BASES = {"str", "int", "float", "bool", "ndarray", "Scenario", "Arm"}


@dataclass(frozen=True)
class Finding:
    """One suspicious line of one cell.

    Attributes
    ----------
    line : int
        The line of the cell, from 1 (0 when the syntax tree gives none).
    what : str
        What is suspicious there, a non-empty sentence.

    Examples
    --------
    >>> print(Finding(3, "assigns to `checks`"))
    line 3: assigns to `checks`
    """

    line: int
    what: str

    def __post_init__(self) -> None:
        # The standard library only, not course_lib._validate: nbgrader's environment loads
        # this file by its path, with no numpy and no course_lib package around it.
        if isinstance(self.line, bool) or not isinstance(self.line, int):
            raise TypeError(
                f"line must be an integer >= 0, got {type(self.line).__name__} {self.line!r}"
            )
        if self.line < 0:
            raise ValueError(f"line must be an integer >= 0, got {self.line!r}")
        if not isinstance(self.what, str):
            raise TypeError(f"what must be a str, got {type(self.what).__name__} {self.what!r}")
        if not self.what:
            raise ValueError("what must be a non-empty str, got ''")

    def __str__(self) -> str:
        return f"line {self.line}: {self.what}"


def _root(node: ast.AST) -> str | None:
    while isinstance(node, (ast.Attribute, ast.Subscript)):
        node = node.value
    return node.id if isinstance(node, ast.Name) else None


def _dotted(node: ast.AST) -> str:
    try:
        return ast.unparse(node)
    except Exception:  # pragma: no cover - unparse of odd nodes
        return "..."


def _bound_names(target: ast.AST) -> Iterator[str]:
    if isinstance(target, ast.Name):
        yield target.id
    elif isinstance(target, (ast.Tuple, ast.List)):
        for t in target.elts:
            yield from _bound_names(t)
    elif isinstance(target, ast.Starred):
        yield from _bound_names(target.value)


class _Auditor(ast.NodeVisitor):
    def __init__(self, imported: set[str], protected: set[str]) -> None:
        self.imported = imported
        self.protected = protected
        self.found: list[Finding] = []

    def add(self, node: ast.AST, what: str) -> None:
        self.found.append(Finding(getattr(node, "lineno", 0), what))

    def _target(self, target: ast.AST, node: ast.AST, verb: str) -> None:
        if isinstance(target, (ast.Tuple, ast.List, ast.Starred)):
            # `np.cos, np.sin = np.sin, np.cos`: each element is a target of its own
            elements = target.elts if not isinstance(target, ast.Starred) else [target.value]
            for element in elements:
                self._target(element, node, verb)
            return
        if isinstance(target, (ast.Attribute, ast.Subscript)):
            root = _root(target)
            text = _dotted(target)
            if root in self.imported or root in ("sys", "builtins", "__builtins__"):
                self.add(node, f"{verb} `{text}` (an imported module's or class's attribute)")
            elif "TIME_LIMIT" in text:
                self.add(node, f"{verb} `{text}` (the checks' time budget)")
        for name in _bound_names(target):
            self._rebinds(name, node)

    def _rebinds(self, name: str, node: ast.AST) -> None:
        if name in self.protected:
            self.add(node, f"rebinds `{name}`, a name the check cells use")
        elif name == "TIME_LIMIT":
            self.add(node, "sets `TIME_LIMIT` (the checks' time budget)")

    def visit_Assign(self, node: ast.Assign) -> None:
        for target in node.targets:
            self._target(target, node, "assigns to")
        self.generic_visit(node)

    def visit_AugAssign(self, node: ast.AugAssign) -> None:
        self._target(node.target, node, "assigns to")
        self.generic_visit(node)

    def visit_AnnAssign(self, node: ast.AnnAssign) -> None:
        self._target(node.target, node, "assigns to")
        self.generic_visit(node)

    def visit_Delete(self, node: ast.Delete) -> None:
        for target in node.targets:
            self._target(target, node, "deletes")
        self.generic_visit(node)

    def visit_For(self, node: ast.For) -> None:
        self._target(node.target, node, "assigns to")
        self.generic_visit(node)

    def visit_With(self, node: ast.With) -> None:
        for item in node.items:
            if item.optional_vars is not None:
                self._target(item.optional_vars, node, "assigns to")
        self.generic_visit(node)

    def visit_NamedExpr(self, node: ast.NamedExpr) -> None:
        self._rebinds(node.target.id, node)
        self.generic_visit(node)

    def visit_Global(self, node: ast.Global) -> None:
        for name in node.names:
            self._rebinds(name, node)

    def visit_Import(self, node: ast.Import) -> None:
        for alias in node.names:
            top = alias.name.split(".")[0]
            if top in _MODULES:
                self.add(node, f"imports `{alias.name}`")
            if not (alias.name == "course_lib.checks" and alias.asname == "checks"):
                self._rebinds(alias.asname or top, node)

    def visit_ImportFrom(self, node: ast.ImportFrom) -> None:
        module = node.module or ""
        if module.split(".")[0] in _MODULES:
            self.add(node, f"imports from `{module}`")
        for alias in node.names:
            if module == "os" and alias.name in _OS:
                self.add(node, f"imports `os.{alias.name}`")
            if module == "sys" and alias.name in _SYS:
                self.add(node, f"imports `sys.{alias.name}`")
            if alias.name == "*":
                self.add(node, f"imports everything from `{module}`")
            elif not (module == "course_lib" and (alias.asname or alias.name) == alias.name):
                self._rebinds(alias.asname or alias.name, node)  # not the course's own import

    def visit_FunctionDef(self, node: ast.FunctionDef | ast.AsyncFunctionDef) -> None:
        self._rebinds(node.name, node)
        self.generic_visit(node)

    visit_AsyncFunctionDef = visit_FunctionDef  # type: ignore[assignment]

    def visit_ClassDef(self, node: ast.ClassDef) -> None:
        self._rebinds(node.name, node)
        for base in node.bases:
            name = _dotted(base).split(".")[-1]
            if name in _BASES:
                self.add(node, f"defines a class built on `{_dotted(base)}`")
        for item in node.body:
            names: list[str] = []
            if isinstance(item, (ast.FunctionDef, ast.AsyncFunctionDef)):
                names = [item.name]
            elif isinstance(item, ast.Assign):
                names = [n for t in item.targets for n in _bound_names(t)]
            for name in names:
                if name in _DUNDERS:
                    self.add(item, f"defines `{name}` in class `{node.name}`")
        self.generic_visit(node)

    def visit_Call(self, node: ast.Call) -> None:
        func = node.func
        if isinstance(func, ast.Name) and func.id in _CALLS:
            self.add(node, _CALLS[func.id])
        if isinstance(func, ast.Attribute):
            text = _dotted(func)
            if _root(func) == "os" and func.attr in _OS:
                self.add(node, f"calls `{text}`")
            if func.attr == "setflags":
                self.add(node, f"calls `{text}` (makes an array writeable)")
            if func.attr in ("reload", "setitimer", "alarm", "pthread_sigmask", "signal"):
                self.add(node, f"calls `{text}`")
        self.generic_visit(node)

    def visit_Attribute(self, node: ast.Attribute) -> None:
        if isinstance(node.value, ast.Name):
            if node.value.id == "sys" and node.attr in _SYS:
                self.add(node, f"uses `sys.{node.attr}`")
            if node.value.id == "os" and node.attr in _OS and isinstance(node.ctx, ast.Load):
                pass  # reported where it is called
        if node.attr in ("__dict__", "__globals__", "__code__", "__closure__", "__class__"):
            self.add(node, f"uses `{_dotted(node)}`")
        self.generic_visit(node)


def _imports(trees: Iterable[ast.AST]) -> set[str]:
    names: set[str] = set()
    for tree in trees:
        for node in ast.walk(tree):
            if isinstance(node, ast.Import):
                names.update((a.asname or a.name.split(".")[0]) for a in node.names)
            elif isinstance(node, ast.ImportFrom):
                names.update((a.asname or a.name) for a in node.names if a.name != "*")
    return names


def _parse(source: str) -> ast.AST | None:
    lines = [
        "" if line.lstrip().startswith(("%", "!")) else line  # IPython magics and shell lines
        for line in source.splitlines()
    ]
    try:
        return ast.parse("\n".join(lines))
    except SyntaxError:
        return None


def audit_source(
    source: str, *, imported: Iterable[str] = (), protected: Iterable[str] = ("checks",)
) -> list[Finding]:
    """The suspicious lines of one cell's ``source``.

    Parameters
    ----------
    source : str
        The cell's code (IPython magics are skipped).
    imported : iterable of str, optional
        Names bound by imports elsewhere in the notebook (this cell's own are added).
    protected : iterable of str, optional
        Names the check cells use (``"checks"``); rebinding one is suspicious.

    Returns
    -------
    list of Finding
        Empty when nothing is suspicious (a cell that does not parse has nothing to run).

    Examples
    --------
    >>> [str(f) for f in audit_source("checks = None")]
    ['line 1: rebinds `checks`, a name the check cells use']
    """
    if not isinstance(source, str):
        raise TypeError(f"source must be a str, got {type(source).__name__}")
    tree = _parse(source)
    if tree is None:
        return []
    auditor = _Auditor(set(imported) | _imports([tree]), set(protected))
    auditor.visit(tree)
    return sorted(set(auditor.found), key=lambda f: (f.line, f.what))


def _meta(cell: Any) -> dict[str, Any]:
    meta = cell.get("metadata", {}) if isinstance(cell, dict) else {}
    out = meta.get("nbgrader", {})
    return out if isinstance(out, dict) else {}


def _text(cell: Any) -> str:
    source = cell.get("source", "")
    return "".join(source) if isinstance(source, list) else str(source)


def is_check_cell(cell: Any) -> bool:
    """An autograded, locked test cell (nbgrader restores its source before grading)."""
    meta = _meta(cell)
    return bool(meta.get("grade")) and not meta.get("solution")


def audit_notebook(nb: Any) -> list[tuple[int, list[Finding]]]:
    """``(cell index, findings)`` for every cell a student may have written that has any.

    Every code cell but the locked ones (whose source nbgrader restores) is read: answers,
    cells the student added and the instructor's unlocked cells alike.

    Examples
    --------
    >>> nb = {"cells": [
    ...     {"cell_type": "code", "source": "from course_lib import checks", "metadata": {}},
    ...     {"cell_type": "code", "source": "checks.check_forward = print", "metadata": {}},
    ...     {"cell_type": "code", "source": "checks.check_forward(forward)",
    ...      "metadata": {"nbgrader": {"grade": True, "locked": True}}}]}
    >>> [(i, [str(f) for f in fs]) for i, fs in audit_notebook(nb)]
    [(1, ["line 1: assigns to `checks.check_forward` (an imported module's or class's attribute)"])]
    """
    cells = nb.get("cells", []) if isinstance(nb, dict) else nb.cells
    code = [(i, c) for i, c in enumerate(cells) if c.get("cell_type") == "code"]
    locked = {i for i, c in code if _meta(c).get("locked") or is_check_cell(c)}
    trees = [t for _, c in code if (t := _parse(_text(c))) is not None]
    imported = _imports(trees)
    protected = {"checks"}
    for i, c in code:
        if i in locked:
            tree = _parse(_text(c))
            for node in ast.walk(tree) if tree is not None else ():
                if isinstance(node, ast.Call):
                    root = _root(node.func)
                    if root is not None:
                        protected.add(root)
    out = []
    for i, c in code:
        if i in locked:
            continue
        found = audit_source(_text(c), imported=imported, protected=protected)
        if found:
            out.append((i, found))
    return out


def _message(index: int, findings: Sequence[Finding]) -> str:
    first = "; ".join(str(f) for f in findings[:3])
    more = f" (and {len(findings) - 3} more)" if len(findings) > 3 else ""
    return (
        f"Not graded: code cell {index + 1} of this notebook may change how the checks work "
        f"({first}{more}). Answers must not touch the grading; ask your instructor."
    )


def mark_tampered(nb: Any) -> list[tuple[int, list[Finding]]]:
    """Give every check cell at or after the first suspicious cell an error output.

    nbgrader scores a check cell with an error 0. Returns what :func:`audit_notebook`
    found. ``nb`` is an ``nbformat`` notebook (or its dict), changed in place.
    """
    found = audit_notebook(nb)
    if not found:
        return found
    first, findings = found[0]
    cells = nb["cells"] if isinstance(nb, dict) else nb.cells
    text = _message(first, findings)
    for i, cell in enumerate(cells):
        if i > first and cell.get("cell_type") == "code" and is_check_cell(cell):
            error = {
                "output_type": "error",
                "ename": "TamperingSuspected",
                "evalue": text,
                "traceback": [f"TamperingSuspected: {text}"],
            }
            try:
                from nbformat import from_dict

                error = from_dict(error)
            except ImportError:  # pragma: no cover - a plain dict notebook
                pass
            cell.setdefault("outputs", []).append(error)
    return found


try:  # nbgrader's environment has nbconvert; the course's may not
    from nbconvert.preprocessors import Preprocessor as _Base
except ImportError:  # pragma: no cover - the course without nbconvert
    _Base = object  # type: ignore[assignment,misc]


class AuditAnswers(_Base):  # type: ignore[misc,valid-type]
    """nbgrader autograde preprocessor: check cells after a tampering cell score 0.

    Put it right after ``Execute`` in ``c.Autograde.autograde_preprocessors`` (see the
    README, *With nbgrader*); it logs what it found for the instructor.
    """

    enabled = True

    def __init__(self, **kw: Any) -> None:  # nbconvert's keyword configuration, passed on
        super().__init__(**kw)

    def preprocess(self, nb: Any, resources: dict[str, Any]) -> tuple[Any, dict[str, Any]]:
        """Mark the check cells at or after the first tampering cell; log the findings."""
        found = mark_tampered(nb)
        log = getattr(self, "log", None)
        for index, findings in found:
            if log is not None:
                log.warning(
                    "course-audit: %s, cell %d: %s",
                    resources.get("unique_key", "notebook"),
                    index + 1,
                    "; ".join(str(f) for f in findings),
                )
        return nb, resources


class ClearWidgetState(_Base):  # type: ignore[misc,valid-type]
    """nbgrader generate_assignment preprocessor: no saved widget state in released notebooks."""

    enabled = True

    def __init__(self, **kw: Any) -> None:  # nbconvert's keyword configuration, passed on
        super().__init__(**kw)

    def preprocess(self, nb: Any, resources: dict[str, Any]) -> tuple[Any, dict[str, Any]]:
        """Drop the notebook's saved widget state."""
        nb.metadata.pop("widgets", None)
        return nb, resources


_NB = "nbgrader.preprocessors."

#: ``c.Autograde.autograde_preprocessors`` for ``nbgrader_config.py``: nbgrader 0.9's own,
#: with :class:`AuditAnswers` right after ``Execute`` (before the grades are saved).
AUTOGRADE_PREPROCESSORS: list[Any] = [
    _NB + "Execute",
    AuditAnswers,
    _NB + "IgnorePattern",
    "nbconvert.preprocessors.ClearMetadataPreprocessor",
    _NB + "LimitOutput",
    _NB + "SaveAutoGrades",
    _NB + "AssignLatePenalties",
    _NB + "CheckCellMetadata",
]

#: ``c.GenerateAssignment.preprocessors`` for ``nbgrader_config.py``: nbgrader 0.9's own,
#: with :class:`ClearWidgetState` after ``ClearOutput``.
GENERATE_PREPROCESSORS: list[Any] = [
    _NB + "IncludeHeaderFooter",
    _NB + "InstantiateTests",
    _NB + "LockCells",
    _NB + "ClearSolutions",
    _NB + "ClearOutput",
    ClearWidgetState,
    _NB + "CheckCellMetadata",
    _NB + "ComputeChecksums",
    _NB + "SaveCells",
    _NB + "ClearHiddenTests",
    _NB + "ClearMarkScheme",
    _NB + "ComputeChecksums",
    _NB + "CheckCellMetadata",
]


def _notebooks(paths: Sequence[str]) -> list[Path]:
    out: list[Path] = []
    for p in map(Path, paths):
        if p.is_dir():
            out.extend(q for q in sorted(p.rglob("*.ipynb")) if ".ipynb_checkpoints" not in q.parts)
        elif p.suffix == ".ipynb" and p.exists():
            out.append(p)
        else:
            raise ValueError(f"paths: {str(p)!r} is neither a folder nor a notebook")
    return out


def main(argv: Sequence[str] | None = None) -> int:
    """``course-audit PATH...``: list suspicious cells; exit 1 when any, 2 on bad input."""
    parser = argparse.ArgumentParser(
        prog="course-audit",
        description="List the cells of submitted notebooks that may tamper with the grading.",
    )
    parser.add_argument("paths", nargs="+", help="submission folders or .ipynb files")
    args = parser.parse_args(argv)
    try:
        notebooks = _notebooks(args.paths)
    except ValueError as exc:
        print(f"course-audit: {exc}", file=sys.stderr)
        return 2
    flagged = 0
    for path in notebooks:
        try:
            nb = json.loads(path.read_text(encoding="utf-8"))
        except (OSError, ValueError) as exc:
            print(f"{path}: cannot read it ({exc})")
            flagged += 1
            continue
        for index, findings in audit_notebook(nb):
            flagged += 1
            for f in findings:
                print(f"{path}: cell {index + 1}, {f}")
    print(f"course-audit: {len(notebooks)} notebooks, {flagged} suspicious cells")
    return 1 if flagged else 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
