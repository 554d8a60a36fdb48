"""A small AST mutator for the model answers of the course's exercises.

:func:`mutants` takes the source of one answer cell, the name of the exercise's function and
the lines of its ``### BEGIN SOLUTION`` ... ``### END SOLUTION`` region, and yields every
first-order mutant of that region (and of the function's default argument values) as a
:class:`Mutant`: an identity that survives edits elsewhere in the notebook (the operator,
the code before and after, and an occurrence number) and the mutated cell source.

The operators (what a student's slip looks like):

- ``compare``: ``<`` <-> ``<=``, ``>`` <-> ``>=``, ``==`` <-> ``!=``, ``in`` <-> ``not in``,
  ``is`` <-> ``is not``;
- ``arith``: ``+`` <-> ``-``, ``*`` <-> ``/``, ``//`` -> ``/``, ``**`` -> ``*``, operands of
  ``-`` and ``/`` swapped;
- ``const``: a number ``c`` becomes ``c + 1``, ``c - 1``, ``0``, ``1``, ``2 * c``;
  ``True`` <-> ``False``;
- ``default``: the same changes of a default argument value;
- ``unwrap``: a wrapper dropped (``np.radians(x)`` -> ``x``, ``abs``, ``np.ceil``, ``int``,
  ``bool``, ``np.array``/``np.asarray``/``.copy()`` (so the input is used, and may be
  changed, in place), ``min``/``max``/``np.clip`` clamps, ``x % n`` -> ``x``, ``-x`` -> ``x``,
  ``not x`` -> ``x``);
- ``rounding``: ``ceil``, ``floor``, ``round``, ``int`` for one another;
- ``drop``: a statement removed (an early return, an update, the final return);
- ``swap``: two neighbouring arguments of a call swapped;
- ``bound``: a slice end or a ``range`` argument moved by one;
- ``boolop``: ``and`` <-> ``or``;
- ``inplace``: the function changes an input array in place just before it returns (its
  result unchanged), so a check that never looks at its inputs afterwards lets it through.

Examples
--------
>>> src = "def f(x, k=2):\\n    ### BEGIN SOLUTION\\n    return abs(x) < k\\n    ### END SOLUTION"
>>> found = {m.ident for m in mutants(src, "f")}
>>> "compare: abs(x) < k -> abs(x) <= k" in found, "unwrap: abs(x) -> x" in found
(True, True)
>>> "default: k=2 -> k=3" in found
True
"""

from __future__ import annotations

import ast
import copy
from collections.abc import Callable, Iterator
from dataclasses import dataclass

__all__ = ["Mutant", "mutants", "solution_lines", "SPOIL"]

#: The name of the helper an ``inplace`` mutant calls (the runner puts it in the namespace).
SPOIL = "__mutation_spoil__"


@dataclass(frozen=True)
class Mutant:
    """One mutant of an answer cell: ``ident`` names it, ``source`` is the mutated cell."""

    ident: str
    operator: str
    source: str


def solution_lines(source: str) -> tuple[int, int]:
    """The first and last line (1-based) strictly between BEGIN and END SOLUTION.

    >>> solution_lines("def f():\\n    ### BEGIN SOLUTION\\n    return 1\\n    ### END SOLUTION")
    (3, 3)
    """
    lines = source.splitlines()
    begin = next(k for k, s in enumerate(lines, 1) if "### BEGIN SOLUTION" in s)
    end = next(k for k, s in enumerate(lines, 1) if "### END SOLUTION" in s)
    if end <= begin + 1:
        raise ValueError("source has an empty solution region")
    return begin + 1, end - 1


_COMPARE = {
    ast.Lt: ast.LtE,
    ast.LtE: ast.Lt,
    ast.Gt: ast.GtE,
    ast.GtE: ast.Gt,
    ast.Eq: ast.NotEq,
    ast.NotEq: ast.Eq,
    ast.In: ast.NotIn,
    ast.NotIn: ast.In,
    ast.Is: ast.IsNot,
    ast.IsNot: ast.Is,
}
_ARITH = {
    ast.Add: [ast.Sub],
    ast.Sub: [ast.Add],
    ast.Mult: [ast.Div],
    ast.Div: [ast.Mult],
    ast.FloorDiv: [ast.Div],
    ast.Pow: [ast.Mult],
}
#: Calls whose first argument is what they wrap (dropping one is a slip).
_WRAPPERS = {
    "abs", "int", "float", "bool", "round", "tuple", "list",
    "np.radians", "np.degrees", "np.deg2rad", "np.rad2deg", "np.ceil", "np.floor", "np.round",
    "np.abs", "np.array", "np.asarray", "np.copy", "math.ceil", "math.floor", "math.radians",
    "math.degrees", "math.sqrt", "np.sqrt", "np.mod",
}  # fmt: skip
#: Clamps: the call becomes each of its arguments.
_CLAMPS = {"min", "max", "np.minimum", "np.maximum", "np.clip"}
#: Rounding functions, and what each may be replaced by.
_ROUNDING = {
    "np.ceil": ["np.floor", "np.round", "np.trunc"],
    "np.floor": ["np.ceil", "np.round"],
    "np.round": ["np.ceil", "np.floor"],
    "math.ceil": ["math.floor", "int", "round"],
    "math.floor": ["math.ceil", "round"],
    "int": ["math.ceil", "round"],
    "round": ["int", "math.ceil"],
}


def _name(node: ast.AST) -> str:
    try:
        return ast.unparse(node)
    except Exception:  # pragma: no cover - an AST unparse cannot show
        return "?"


def _num(node: ast.AST) -> float | int | None:
    """The value of a numeric literal, ``-1`` included; None otherwise."""
    if isinstance(node, ast.Constant) and type(node.value) in (int, float):
        return node.value
    if (
        isinstance(node, ast.UnaryOp)
        and isinstance(node.op, ast.USub)
        and isinstance(node.operand, ast.Constant)
        and type(node.operand.value) in (int, float)
    ):
        return -node.operand.value
    return None


def _const(value: float | int) -> ast.expr:
    if value < 0:
        return ast.UnaryOp(op=ast.USub(), operand=ast.Constant(-value))
    return ast.Constant(value)


def _variants(value: float | int) -> list[float | int]:
    out: list[float | int] = []
    for v in (value + 1, value - 1, 0, 1, 2 * value):
        v = type(value)(v)
        if v != value and v not in out:
            out.append(v)
    return out


def _plus(node: ast.expr, k: int) -> ast.expr:
    value = _num(node)
    if value is not None and isinstance(value, int):
        return _const(value + k)
    op = ast.Add() if k > 0 else ast.Sub()
    return ast.BinOp(left=copy.deepcopy(node), op=op, right=ast.Constant(abs(k)))


Edit = tuple[str, Callable[[ast.AST], ast.AST]]  # (operator, node -> its replacement)


def _edits(node: ast.AST, parent: ast.AST | None) -> Iterator[Edit]:
    """Every replacement of ``node`` by one operator (the node itself is never changed)."""
    if isinstance(node, ast.Compare):
        for k, op in enumerate(node.ops):
            if type(op) in _COMPARE:

                def swap_cmp(n: ast.AST, k: int = k) -> ast.AST:
                    n = copy.deepcopy(n)
                    n.ops[k] = _COMPARE[type(n.ops[k])]()
                    return n

                yield "compare", swap_cmp
    elif isinstance(node, ast.BinOp):
        for new in _ARITH.get(type(node.op), []):

            def swap_op(n: ast.AST, new: type = new) -> ast.AST:
                n = copy.deepcopy(n)
                n.op = new()
                return n

            yield "arith", swap_op
        if isinstance(node.op, (ast.Sub, ast.Div)) and _name(node.left) != _name(node.right):

            def swap_sides(n: ast.AST) -> ast.AST:
                n = copy.deepcopy(n)
                n.left, n.right = n.right, n.left
                return n

            yield "arith", swap_sides
        if isinstance(node.op, ast.Mod):
            yield "unwrap", lambda n: copy.deepcopy(n.left)
    elif isinstance(node, ast.UnaryOp) and _num(node) is None:
        if isinstance(node.op, (ast.USub, ast.Not)):
            yield "unwrap", lambda n: copy.deepcopy(n.operand)
    elif isinstance(node, ast.BoolOp):
        other = ast.Or if isinstance(node.op, ast.And) else ast.And

        def swap_bool(n: ast.AST, other: type = other) -> ast.AST:
            n = copy.deepcopy(n)
            n.op = other()
            return n

        yield "boolop", swap_bool
    elif isinstance(node, ast.Call):
        fname = _name(node.func)
        if fname in _WRAPPERS and node.args:
            yield "unwrap", lambda n: copy.deepcopy(n.args[0])
        if isinstance(node.func, ast.Attribute) and node.func.attr == "copy" and not node.args:
            yield "unwrap", lambda n: copy.deepcopy(n.func.value)
        if fname in _CLAMPS:
            for k in range(len(node.args)):
                yield "unwrap", lambda n, k=k: copy.deepcopy(n.args[k])
        for new in _ROUNDING.get(fname, []):

            def reround(n: ast.AST, new: str = new) -> ast.AST:
                n = copy.deepcopy(n)
                n.func = ast.parse(new, mode="eval").body
                return n

            yield "rounding", reround
        for k in range(len(node.args) - 1):
            if _name(node.args[k]) != _name(node.args[k + 1]):

                def swap_args(n: ast.AST, k: int = k) -> ast.AST:
                    n = copy.deepcopy(n)
                    n.args[k], n.args[k + 1] = n.args[k + 1], n.args[k]
                    return n

                yield "swap", swap_args
        if fname == "range":
            for k in range(len(node.args)):
                if _num(node.args[k]) is None:  # literal ends are the constants' job
                    for d in (1, -1):

                        def move(n: ast.AST, k: int = k, d: int = d) -> ast.AST:
                            n = copy.deepcopy(n)
                            n.args[k] = _plus(n.args[k], d)
                            return n

                        yield "bound", move
    elif isinstance(node, ast.Slice):
        for part in ("lower", "upper"):
            end = getattr(node, part)
            if end is not None and _num(end) is None:
                for d in (1, -1):

                    def move_end(n: ast.AST, part: str = part, d: int = d) -> ast.AST:
                        n = copy.deepcopy(n)
                        setattr(n, part, _plus(getattr(n, part), d))
                        return n

                    yield "bound", move_end
    value = _num(node)
    if value is not None and not isinstance(parent, ast.UnaryOp):
        for v in _variants(value):
            yield "const", lambda n, v=v: _const(v)
    if isinstance(node, ast.Constant) and isinstance(node.value, bool):
        yield "const", lambda n: ast.Constant(not n.value)


def _statement_lists(tree: ast.AST) -> Iterator[tuple[ast.AST, str]]:
    for node in ast.walk(tree):
        for field in ("body", "orelse", "finalbody"):
            stmts = getattr(node, field, None)
            if isinstance(stmts, list) and stmts and isinstance(stmts[0], ast.stmt):
                yield node, field


def _replace(parent: ast.AST, old: ast.AST, new: ast.AST) -> None:
    for field, value in ast.iter_fields(parent):
        if value is old:
            setattr(parent, field, new)
            return
        if isinstance(value, list):
            for k, item in enumerate(value):
                if item is old:
                    value[k] = new
                    return
    raise LookupError("node not found in its parent")  # pragma: no cover


def _parents(tree: ast.AST) -> dict[int, ast.AST]:
    return {id(c): p for p in ast.walk(tree) for c in ast.iter_child_nodes(p)}


def mutants(source: str, function: str, region: tuple[int, int] | None = None) -> list[Mutant]:
    """Every first-order mutant of ``function``'s solution region in the cell ``source``.

    Parameters
    ----------
    source : str
        The answer cell's source.
    function : str
        The exercise's function, defined at the cell's top level.
    region : (int, int), optional
        The first and last line mutated; by default the lines between the cell's
        ``### BEGIN SOLUTION`` and ``### END SOLUTION``.

    Returns
    -------
    list of Mutant
        In source order; no two with the same ``ident`` or the same mutated source.
    """
    if not isinstance(source, str):
        raise TypeError(f"source must be a str, got {type(source).__name__}")
    lo, hi = solution_lines(source) if region is None else region
    tree = ast.parse(source)
    defs = [n for n in tree.body if isinstance(n, ast.FunctionDef) and n.name == function]
    if not defs:
        raise ValueError(f"function {function!r} is not defined at the top level of source")
    fdef = defs[0]
    base = ast.unparse(tree)
    order = list(ast.walk(tree))
    index = {id(n): k for k, n in enumerate(order)}
    parents = _parents(tree)

    def inside(n: ast.AST) -> bool:
        line = getattr(n, "lineno", None)
        return line is not None and lo <= line <= hi

    found: list[Mutant] = []
    seen_src: set[str] = {base}
    seen_id: dict[str, int] = {}

    def emit(operator: str, before: str, after: str, new_tree: ast.AST) -> None:
        try:
            src = ast.unparse(ast.fix_missing_locations(new_tree))
            compile(src, "<mutant>", "exec")
        except (SyntaxError, ValueError, TypeError):
            return
        if src in seen_src:
            return
        seen_src.add(src)
        ident = f"{operator}: {before} -> {after}"
        seen_id[ident] = seen_id.get(ident, 0) + 1
        if seen_id[ident] > 1:
            ident += f" #{seen_id[ident]}"
        found.append(Mutant(ident, operator, src))

    def at(tree_copy: ast.AST, k: int) -> ast.AST:
        return list(ast.walk(tree_copy))[k]

    # expressions (and slices) inside the region
    for node in order:
        if not inside(node) and not isinstance(node, ast.Slice):
            continue
        if isinstance(node, ast.Slice) and not inside(parents.get(id(node), node)):
            continue
        for operator, edit in _edits(node, parents.get(id(node))):
            new_tree = copy.deepcopy(tree)
            target = at(new_tree, index[id(node)])
            replacement = edit(target)
            _replace(_parents(new_tree)[id(target)], target, replacement)
            emit(operator, _name(node), _name(replacement), new_tree)
    # default argument values
    args = fdef.args
    positional = args.posonlyargs + args.args
    pairs = list(zip(positional[len(positional) - len(args.defaults) :], args.defaults))
    pairs += [(a, d) for a, d in zip(args.kwonlyargs, args.kw_defaults) if d is not None]
    for arg, default in pairs:
        value = _num(default)
        if value is None:
            continue
        for v in _variants(value):
            new_tree = copy.deepcopy(tree)
            target = at(new_tree, index[id(default)])
            _replace(_parents(new_tree)[id(target)], target, _const(v))
            before, after = f"{arg.arg}={_name(default)}", f"{arg.arg}={_name(_const(v))}"
            emit("default", before, after, new_tree)
    # statements removed
    for owner, field in _statement_lists(tree):
        stmts = getattr(owner, field)
        for k, stmt in enumerate(stmts):
            if not inside(stmt):
                continue
            if k == 0 and isinstance(stmt, ast.Expr) and isinstance(stmt.value, ast.Constant):
                continue  # a docstring
            new_tree = copy.deepcopy(tree)
            new_owner = at(new_tree, index[id(owner)])
            new_stmts = getattr(new_owner, field)
            del new_stmts[k]
            if not new_stmts:
                new_stmts.append(ast.Pass())
            text = _name(stmt).splitlines()[0]
            emit("drop", text, "(removed)", new_tree)
    # an input changed in place just before each return
    params = [a.arg for a in positional + args.kwonlyargs]
    returns = [n for n in ast.walk(fdef) if isinstance(n, ast.Return) and inside(n)]
    for param in params:
        if not returns:
            break
        new_tree = copy.deepcopy(tree)
        for ret in returns:
            target = at(new_tree, index[id(ret)])
            value = target.value if target.value is not None else ast.Constant(None)
            target.value = ast.Call(
                func=ast.Name(SPOIL, ast.Load()),
                args=[value, ast.Name(param, ast.Load())],
                keywords=[],
            )
        emit("inplace", param, f"{param} changed in place", new_tree)
    return found
