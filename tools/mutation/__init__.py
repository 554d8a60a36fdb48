"""Mutation testing of the exercise checks: does every check refuse every slip it should?

For every exercise of :data:`course_lib.checks.EXERCISES` the tool takes the model answer
from the instructor notebook (the solution cell, between ``### BEGIN SOLUTION`` and
``### END SOLUTION``), derives its first-order mutants (:mod:`tools.mutation.mutator`), and
judges each one:

1. the exercise's differential oracle (:mod:`tools.mutation.oracles`) runs the model and the
   mutant on a large seeded input set; a mutant it cannot tell apart from the model is
   *equivalent* and not counted (the check is never run on it);
2. every other mutant is handed to the check (``checks.check_<name>``, non-strict): it is
   *killed* when the check does not pass it, and *survives* when it does.

A survivor is a hole in the check, unless it is listed, with a one-line reason, in
``tools/mutation/survivors.txt`` (reviewed like code).

Run ``python -m tools.mutation`` for the table, ``python -m tools.mutation --check`` in CI
(exit 1 on any unlisted survivor, or on a listed one that no longer survives), and
``--exercise NAME`` for one exercise.
"""

from __future__ import annotations

import ast
import math
import time
from collections import deque
from collections.abc import Iterable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import nbformat
import numpy as np

from course_lib.checks._sandbox import time_limit

from .mutator import SPOIL, Mutant, mutants
from .oracles import ORACLES, Case, Oracle, same

__all__ = ["Row", "load_models", "judge", "run", "read_survivors", "SURVIVORS", "NOTEBOOKS"]

ROOT = Path(__file__).resolve().parents[2]
NOTEBOOKS = ROOT / "notebooks"
SURVIVORS = Path(__file__).resolve().with_name("survivors.txt")

#: A mutant may take this many times the model's time (and at least MIN_SECONDS) on the
#: whole input set before it counts as different (a mutant that never ends); the check's
#: time budget while the tool runs is as many times the model's check time.
SLOWER = 10.0
MIN_SECONDS = 1.0


class _Timeout(BaseException):
    pass


def _spoil(value: Any, arg: Any) -> Any:
    """What an ``inplace`` mutant calls before it returns: change ``arg`` in place."""
    if isinstance(arg, np.ndarray) and arg.size:  # a read-only input raises, as it would
        index = (0,) * arg.ndim
        if arg.dtype == bool:
            arg[index] = not arg[index]
        elif np.isfinite(arg[index]):
            arg[index] = arg[index] + 1
        else:
            arg[index] = 0
    elif isinstance(arg, list) and arg:
        arg.pop()
    return value


def _namespace() -> dict[str, Any]:
    """What the notebooks' import cells give an answer cell."""
    from course_lib import checks, scenarios
    from course_lib.wavefront import wavefront_path

    return {
        "math": math,
        "np": np,
        "deque": deque,
        "scenarios": scenarios,
        "wavefront_path": wavefront_path,
        "checks": checks,
        SPOIL: _spoil,
    }


@dataclass
class Model:
    """An exercise's model answer: its cell's source and the namespace it runs in."""

    name: str
    notebook: str
    source: str
    namespace: dict[str, Any]  # the notebook's namespace before this cell ran

    def compile(self, source: str | None = None) -> Any:
        ns = dict(self.namespace)
        exec(compile(self.source if source is None else source, self.name, "exec"), ns)
        return ns[self.name]


def load_models(notebooks: Path = NOTEBOOKS) -> dict[str, Model]:
    """Every exercise's model answer, from the instructor notebooks, in course order."""
    from course_lib.checks import EXERCISES

    models: dict[str, Model] = {}
    for notebook, names in EXERCISES.items():
        nb = nbformat.read(notebooks / f"{notebook}.ipynb", as_version=4)
        ns = _namespace()
        needed = _names_read(nb)
        for cell in nb.cells:
            meta = cell.metadata.get("nbgrader", {})
            if cell.cell_type != "code":
                continue
            if not meta.get("solution"):
                _run_set_up(cell.source, ns, needed)
                continue
            grade_id = meta.get("grade_id")
            if grade_id in names:
                models[grade_id] = Model(grade_id, notebook, cell.source, dict(ns))
            exec(compile(cell.source, f"{notebook}:{grade_id}", "exec"), ns)
        missing = [n for n in names if n not in models]
        if missing:
            raise ValueError(f"{notebook} has no solution cell for {', '.join(missing)}")
    return models


def _names_read(nb: Any) -> set[str]:
    """Every name the notebook's solution cells read."""
    names: set[str] = set()
    for cell in nb.cells:
        if cell.cell_type == "code" and cell.metadata.get("nbgrader", {}).get("solution"):
            tree = ast.parse(cell.source)
            names |= {n.id for n in ast.walk(tree) if isinstance(n, ast.Name)}
    return names


def _run_set_up(source: str, ns: dict[str, Any], needed: set[str]) -> None:
    """Run what an answer cell relies on from another cell: its imports, and the top-level
    assignments of names the solutions read (nothing else: no figures, no explorers)."""
    try:
        tree = ast.parse(source)
    except SyntaxError:  # a cell of IPython magics
        return
    for stmt in tree.body:
        if isinstance(stmt, (ast.Import, ast.ImportFrom)):
            keep = True
        elif isinstance(stmt, (ast.Assign, ast.AnnAssign)):
            targets = stmt.targets if isinstance(stmt, ast.Assign) else [stmt.target]
            bound = {n.id for t in targets for n in ast.walk(t) if isinstance(n, ast.Name)}
            keep = bool(bound & needed)
        else:
            keep = False
        if keep:
            try:
                exec(compile(ast.Module([stmt], []), "<set-up>", "exec"), ns)
            except Exception:  # noqa: BLE001 - a set-up that needs more than this: skip it
                continue


def _fresh(x: Any) -> Any:
    if isinstance(x, np.ndarray):
        return x.copy()
    if isinstance(x, list):
        return [_fresh(v) for v in x]
    if isinstance(x, tuple):
        return tuple(_fresh(v) for v in x)
    if isinstance(x, dict):
        return {k: _fresh(v) for k, v in x.items()}
    return x


def _unchanged(before: Any, after: Any) -> bool:
    if isinstance(before, np.ndarray):
        return (
            isinstance(after, np.ndarray)
            and before.shape == after.shape
            and bool(np.array_equal(before, after, equal_nan=before.dtype.kind == "f"))
        )
    if isinstance(before, (list, tuple)):
        return len(before) == len(after) and all(map(_unchanged, before, after))
    return True


_RAISED = object()


def _outcome(fn: Any, case: Case) -> Any:
    args, kwargs = _fresh(case.args), _fresh(case.kwargs)
    try:
        with np.errstate(all="ignore"):
            value = fn(*args, **kwargs)
    except _Timeout:
        raise
    except BaseException:  # noqa: BLE001 - a mutant may raise anything, SystemExit included
        return _RAISED
    if not (_unchanged(case.args, args) and _unchanged(case.kwargs, kwargs)):
        return _RAISED  # an input changed in place is a different answer
    return value


@dataclass
class Verdict:
    """What became of one mutant: ``"invalid"``, ``"equivalent"``, ``"killed"``, ``"survived"``."""

    mutant: Mutant
    status: str
    detail: str = ""


@dataclass
class Row:
    """One exercise's line of the table."""

    name: str
    mutants: int = 0
    equivalent: int = 0
    killed: int = 0
    survived: int = 0
    listed: int = 0
    seconds: float = 0.0  # CPU time
    verdicts: list[Verdict] = field(default_factory=list)


def _differs(
    oracle: Oracle, cases: list[Case], expected: list[Any], fn: Any, seconds: float
) -> str:
    """Why ``fn`` is told apart from the model ("" when it is not)."""
    agree = oracle.agree or (lambda m, g, c: same(m, g))
    try:
        with time_limit(seconds, _Timeout):
            for k, (case, want) in enumerate(zip(cases, expected)):
                got = _outcome(fn, case)
                if got is _RAISED or not agree(want, got, case):
                    return f"input {k}"
    except _Timeout:
        return "runs too long"
    except Exception as exc:  # noqa: BLE001 - an answer the agreement rule cannot read
        return f"unreadable answer ({type(exc).__name__})"
    return ""


def judge(model: Model, *, scale: float = 1.0, limit: int | None = None, seed: int = 2020) -> Row:
    """Derive the mutants of ``model`` and judge its check by them (see the module notes).

    ``scale`` shrinks or grows the oracle's input set; ``limit`` keeps a seeded sample of
    at most that many mutants.
    """
    from course_lib import checks
    from course_lib.checks import harness

    start = time.process_time()
    oracle = ORACLES[model.name]
    cases = oracle.cases(np.random.default_rng(seed), scale)
    reference = model.compile()
    began = time.perf_counter()
    expected = [_outcome(reference, c) for c in cases]
    oracle_seconds = max(MIN_SECONDS, SLOWER * (time.perf_counter() - began))
    keep = [k for k, v in enumerate(expected) if v is not _RAISED]
    cases, expected = [cases[k] for k in keep], [expected[k] for k in keep]
    found = mutants(model.source, model.name)
    if limit is not None and len(found) > limit:
        pick = np.random.default_rng(seed).choice(len(found), limit, replace=False)
        found = [found[k] for k in sorted(pick)]
    check = getattr(checks, f"check_{model.name}")
    row = Row(model.name)
    began = time.perf_counter()
    try:
        result = check(reference)
    except checks.CheckFailed as exc:
        result = exc.result
    if not result.passed:
        raise RuntimeError(f"the model answer of {model.name} does not pass its check: {result}")
    saved = harness.TIME_LIMIT
    harness.TIME_LIMIT = max(MIN_SECONDS, SLOWER * (time.perf_counter() - began))
    try:
        for mutant in found:
            try:
                fn = model.compile(mutant.source)
            except Exception:  # noqa: BLE001 - a mutant whose cell cannot even run
                row.verdicts.append(Verdict(mutant, "invalid"))
                continue
            why = _differs(oracle, cases, expected, fn, oracle_seconds)
            if not why:
                row.verdicts.append(Verdict(mutant, "equivalent"))
                continue
            try:
                result = check(fn)
            except checks.CheckFailed as exc:  # strict mode: the same verdict, raised
                result = exc.result
            status = "survived" if result.passed else "killed"
            row.verdicts.append(Verdict(mutant, status, why))
    finally:
        harness.TIME_LIMIT = saved
    for v in row.verdicts:
        if v.status != "invalid":
            row.mutants += 1
            setattr(row, v.status, getattr(row, v.status) + 1)
    row.seconds = time.process_time() - start  # CPU seconds: the budget is one core's
    return row


def read_survivors(path: Path = SURVIVORS) -> dict[tuple[str, str], str]:
    """The reviewed survivors: ``(exercise, mutant ident) -> reason``.

    One per line, ``exercise | mutant ident | reason``; ``#`` starts a comment line.
    """
    listed: dict[tuple[str, str], str] = {}
    if not path.exists():
        return listed
    for number, text in enumerate(path.read_text(encoding="utf-8").splitlines(), 1):
        if not text.strip() or text.lstrip().startswith("#"):
            continue
        parts = [p.strip() for p in text.split(" | ")]
        if len(parts) != 3 or not all(parts):
            raise ValueError(f"{path.name}:{number}: expected 'exercise | mutant | reason'")
        listed[(parts[0], parts[1])] = parts[2]
    return listed


#: Per exercise, at most this many mutants (a seeded sample) and this input-set scale, so
#: that the whole run stays within about three minutes on one core.
BUDGET: dict[str, tuple[int | None, float]] = {}


def run(names: Iterable[str] | None = None, *, scale: float = 1.0) -> list[Row]:
    """Judge every exercise (or those named); one :class:`Row` each, in course order."""
    models = load_models()
    chosen = list(models) if names is None else list(names)
    unknown = [n for n in chosen if n not in models]
    if unknown:
        raise ValueError(f"names has unknown exercises: {', '.join(unknown)}")
    listed = read_survivors()
    rows = []
    for name in chosen:
        limit, own_scale = BUDGET.get(name, (None, 1.0))
        row = judge(models[name], scale=scale * own_scale, limit=limit)
        row.listed = sum(
            1 for v in row.verdicts if v.status == "survived" and (name, v.mutant.ident) in listed
        )
        rows.append(row)
    return rows


def table(rows: list[Row]) -> str:
    """The table: one line per exercise, and the totals."""
    head = f"{'exercise':24s} {'mutants':>7s} {'equiv':>6s} {'killed':>6s} {'survived':>8s} "
    head += f"{'listed':>6s} {'cpu s':>7s}"
    lines = [head, "-" * len(head)]
    for r in rows:
        lines.append(
            f"{r.name:24s} {r.mutants:7d} {r.equivalent:6d} {r.killed:6d} {r.survived:8d} "
            f"{r.listed:6d} {r.seconds:7.1f}"
        )
    tot = [sum(getattr(r, k) for r in rows) for k in ("mutants", "equivalent", "killed")]
    surv = sum(r.survived for r in rows)
    lines.append("-" * len(head))
    lines.append(
        f"{'total':24s} {tot[0]:7d} {tot[1]:6d} {tot[2]:6d} {surv:8d} "
        f"{sum(r.listed for r in rows):6d} {sum(r.seconds for r in rows):7.1f}"
    )
    return "\n".join(lines)
