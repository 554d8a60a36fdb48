"""Write the API reference page, ``docs/api.md``, from the docstrings.

The public names of ``course_lib`` are the ``__all__`` of the package and of each public module
(modules whose names start with ``_`` are private and left out; so are modules without an
``__all__``, such as the per-notebook check modules that ``course_lib.checks`` re-exports). The
page lists them grouped by module, one line per name: its signature and the first line of its
docstring; a class also lists its public methods and properties.

Regenerate the page after changing a public name or a docstring's first line::

    python -m course_lib._apidoc            # writes docs/api.md
    python -m course_lib._apidoc --check    # exit 1 if docs/api.md is out of date

``tests/test_apidoc.py`` fails while the committed page differs from what this writes.
"""

from __future__ import annotations

import argparse
import importlib
import inspect
import os
import pkgutil
import re
import sys
import tempfile
import types
from pathlib import Path
from types import ModuleType

__all__: list[str] = []

PACKAGE = "course_lib"
PAGE = Path("docs") / "api.md"

_HEADER = """\
# API reference

Generated from the docstrings by `python -m course_lib._apidoc`; do not edit by hand
(`tests/test_apidoc.py` fails while this page differs from what the command writes).
The public names of each module are its `__all__`; the full documentation, with an example,
is the docstring (`help(name)` in a notebook).
"""

_ADDRESS = re.compile(r" at 0x[0-9a-fA-F]+")


def summary(obj: object) -> str:
    """The first line of an object's own docstring, or "" when it has none.

    Parameters
    ----------
    obj : object
        A function, class, property or module.

    Returns
    -------
    str
        The docstring's first non-blank line, stripped.

    Examples
    --------
    >>> def f():
    ...     '''Add nothing.
    ...
    ...     More text.'''
    >>> summary(f)
    'Add nothing.'
    """
    doc = obj.__doc__ if isinstance(obj, ModuleType) else inspect.getdoc(obj)
    if not isinstance(doc, str):
        return ""
    for line in doc.strip().splitlines():
        if line.strip():
            return line.strip()
    return ""


def _default(value: object) -> str:
    item = getattr(value, "item", None)
    if type(value).__module__ == "numpy" and callable(item):
        value = item()  # the same text under numpy 1 and 2
    return _ADDRESS.sub("", repr(value))


def signature(obj: object) -> str:
    """A callable's signature as written in the source, or "" when it has none.

    Parameters
    ----------
    obj : object
        A function or class.

    Returns
    -------
    str
        ``"(x, y=1, *, z: int = 2) -> float"`` and so on; numpy scalars and object addresses
        are written so the text is the same on every supported numpy and Python.

    Examples
    --------
    >>> def f(x, y: int = 1, *, z=None) -> str: ...
    >>> signature(f)
    '(x, y: int = 1, *, z=None) -> str'
    """
    try:
        sig = inspect.signature(obj)  # type: ignore[arg-type]
    except (TypeError, ValueError):
        return ""

    def plain(ann: object) -> object:
        return ann if ann is inspect.Parameter.empty else _Text(_annotation(ann))

    params = [
        p.replace(
            annotation=plain(p.annotation),
            default=p.default if p.default is p.empty else _Text(_default(p.default)),
        )
        for p in sig.parameters.values()
    ]
    return str(sig.replace(parameters=params, return_annotation=plain(sig.return_annotation)))


class _Text:
    """Shows as the given text in a signature (no quotes, no address)."""

    def __init__(self, text: str) -> None:
        self.text = text

    def __repr__(self) -> str:
        return self.text


def _annotation(ann: object) -> str:
    if isinstance(ann, str):
        return ann
    if isinstance(ann, type):
        return ann.__qualname__ if ann.__module__ == "builtins" else ann.__name__
    return inspect.formatannotation(ann)


def _own_members(cls: type) -> dict[str, object]:
    # the class's own members and those of its private course_lib bases (a shared grid rule
    # in cspace._SampleGrid is part of CSpace's page), the base's first
    members: dict[str, object] = {}
    for base in reversed(cls.__mro__):
        private = base.__name__.startswith("_") and base.__module__.startswith("course_lib")
        if base is cls or private:
            members.update(vars(base))
    return members


def _members(cls: type) -> list[str]:
    lines = []
    for name, member in _own_members(cls).items():
        if name.startswith("_"):
            continue
        if isinstance(member, property):
            lines.append(f"  - `.{name}` (property): {summary(member)}".rstrip())
        elif isinstance(member, (staticmethod, classmethod)):
            fn = member.__func__
            sig = signature(fn)
            if isinstance(member, classmethod):
                sig = re.sub(r"^\(cls(, )?", "(", sig)
            lines.append(f"  - `.{name}{sig}`: {summary(fn)}".rstrip())
        elif inspect.isfunction(member):
            sig = re.sub(r"^\(self(, )?", "(", signature(member))
            lines.append(f"  - `.{name}{sig}`: {summary(member)}".rstrip())
    return [line.removesuffix(":") for line in lines]


def _is_alias(obj: object) -> bool:
    # tuple[...] and Union[...] aliases; on Python 3.10 inspect.isclass(tuple[int]) is True
    generic = (types.GenericAlias, getattr(types, "UnionType", types.GenericAlias))
    return isinstance(obj, generic) or (
        type(obj).__module__ == "typing" and getattr(obj, "__origin__", None) is not None
    )


def _entry(name: str, obj: object) -> list[str]:
    if _is_alias(obj):
        text = re.sub(r"\b(?:[A-Za-z_]\w*\.)+([A-Za-z_]\w*)", r"\1", repr(obj))
        return [f"- `{name}` (type alias): `{text}`"]
    if inspect.isclass(obj):
        kind = "exception" if issubclass(obj, BaseException) else "class"
        sig = "" if issubclass(obj, BaseException) else signature(obj).removesuffix(" -> None")
        head = f"- `{name}{sig}` ({kind}): {summary(obj)}".rstrip()
        return [head.removesuffix(":"), *_members(obj)]
    if callable(obj):
        return [f"- `{name}{signature(obj)}`: {summary(obj)}".rstrip().removesuffix(":")]
    if isinstance(obj, ModuleType):
        return [f"- `{name}` (module): {summary(obj)}".rstrip().removesuffix(":")]
    kind = type(obj).__name__
    return [f"- `{name}` ({kind} constant)"]


def public_modules(package: str = PACKAGE) -> list[ModuleType]:
    """The package and its public modules that declare ``__all__``, in name order.

    Parameters
    ----------
    package : str
        The importable package name.

    Returns
    -------
    list of module
        The package first, then its sub-modules (recursively), skipping private ones.

    Examples
    --------
    >>> names = [m.__name__ for m in public_modules()]
    >>> names[0], "course_lib.checks" in names, "course_lib._validate" in names
    ('course_lib', True, False)
    """
    root = importlib.import_module(package)
    found = [root]
    for info in pkgutil.walk_packages(root.__path__, prefix=f"{package}."):
        if any(part.startswith("_") for part in info.name.split(".")[1:]):
            continue
        module = importlib.import_module(info.name)
        if hasattr(module, "__all__"):
            found.append(module)
    return [found[0], *sorted(found[1:], key=lambda m: m.__name__)]


def render(modules: list[ModuleType]) -> str:
    """The reference page for the given modules.

    Parameters
    ----------
    modules : list of module
        Each with an ``__all__``.

    Returns
    -------
    str
        Markdown: a section per module with one bullet per public name.

    Examples
    --------
    >>> import types
    >>> m = types.ModuleType("demo", "A demo module.")
    >>> def twice(x: float) -> float:
    ...     '''Return 2 x.'''
    ...     return 2 * x
    >>> m.twice, m.__all__ = twice, ["twice"]
    >>> print(render([m]).split("## ")[1])
    `demo`
    <BLANKLINE>
    A demo module.
    <BLANKLINE>
    - `twice(x: float) -> float`: Return 2 x.
    <BLANKLINE>
    """
    out = [_HEADER]
    for module in modules:
        out.append(f"## `{module.__name__}`\n")
        if summary(module):
            out.append(f"{summary(module)}\n")
        lines: list[str] = []
        for name in module.__all__:
            lines.extend(_entry(name, getattr(module, name)))
        out.append("\n".join(lines) + "\n")
    return "\n".join(out)


def generate() -> str:
    """The page for ``course_lib`` as it is now (what ``docs/api.md`` must hold).

    Returns
    -------
    str
        The Markdown text.

    Examples
    --------
    >>> generate().startswith("# API reference")
    True
    """
    return render(public_modules())


def _repo_root() -> Path:
    root = Path(__file__).resolve().parents[1]
    if not (root / "pyproject.toml").is_file():
        raise SystemExit(
            f"course_lib is installed at {root}, not in a checkout of the course; "
            "run this from the repository (an editable install) or pass --output."
        )
    return root


def _write(path: Path, text: str) -> None:
    """Write all or nothing, never through a link."""
    if path.is_symlink():
        raise SystemExit(f"{path} is a symbolic link; refusing to write through it.")
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "w", encoding="utf-8", newline="\n") as fh:
            fh.write(text)
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def main(argv: list[str] | None = None) -> int:
    """Write (or with ``--check`` compare) the API page; the command line entry point.

    Parameters
    ----------
    argv : list of str, optional
        The arguments (default: ``sys.argv[1:]``).

    Returns
    -------
    int
        0 when written or up to date, 1 when ``--check`` finds the page out of date.

    Examples
    --------
    >>> main(["--check"])  # the committed page is up to date
    0
    """
    parser = argparse.ArgumentParser(prog="python -m course_lib._apidoc", description=__doc__)
    parser.add_argument("--output", type=Path, help="the page to write (default: docs/api.md)")
    parser.add_argument("--check", action="store_true", help="only compare; exit 1 if stale")
    args = parser.parse_args(argv)
    path = args.output if args.output is not None else _repo_root() / PAGE
    text = generate()
    if args.check:
        current = path.read_text(encoding="utf-8") if path.is_file() else None
        if current != text:
            print(f"{path} is out of date: run python -m course_lib._apidoc", file=sys.stderr)
            return 1
        return 0
    _write(path, text)
    print(f"wrote {path}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
