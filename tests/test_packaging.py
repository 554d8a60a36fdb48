"""The install is what the README and pyproject.toml say: declared imports, honest pins, a lean
runtime file, a non-editable install that carries every module."""

from __future__ import annotations

import ast
import re
import subprocess
import sys
import zipfile
from functools import cache
from importlib.metadata import distributions
from pathlib import Path

import nbformat
import pytest
from packaging.requirements import Requirement
from packaging.utils import canonicalize_name
from packaging.version import Version

try:
    import tomllib
except ModuleNotFoundError:  # Python 3.10
    import tomli as tomllib

ROOT = Path(__file__).resolve().parents[1]
PYPROJECT = tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))
RUNTIME = [Requirement(r) for r in PYPROJECT["project"]["dependencies"]]
TEST = [Requirement(r) for r in PYPROJECT["project"]["optional-dependencies"]["test"]]


def _names(reqs: list[Requirement]) -> set[str]:
    return {canonicalize_name(r.name) for r in reqs}


def _pins(name: str) -> tuple[dict[str, list[tuple[str, str]]], list[str]]:
    """{package: [(version, marker)]} and the non-pin lines of a requirements file."""
    pins: dict[str, list[tuple[str, str]]] = {}
    other = []
    for raw in (ROOT / name).read_text(encoding="utf-8").splitlines():
        line = raw.split(" #", 1)[0].strip()
        if not line or line.startswith("#"):
            continue
        if line.startswith("-") or line == ".":
            other.append(line)
            continue
        req = Requirement(line)
        spec = str(req.specifier)
        assert spec.startswith("==") and "," not in spec, f"{name}: {line!r} is not an exact pin"
        pins.setdefault(canonicalize_name(req.name), []).append((spec[2:], str(req.marker or "")))
    return pins, other


def _top_imports(source: str) -> set[str]:
    found = set()
    for node in ast.walk(ast.parse(source)):
        if isinstance(node, ast.Import):
            found |= {alias.name.split(".")[0] for alias in node.names}
        elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
            found.add(node.module.split(".")[0])
    return found


def _third_party(names: set[str], local: set[str]) -> set[str]:
    return {
        n for n in names if n not in sys.stdlib_module_names and n not in local | {"course_lib"}
    }


@cache
def _module_owners() -> dict[str, set[str]]:
    """{top-level import name: distributions providing it}, from each distribution's files.

    (importlib.metadata.packages_distributions on Python 3.10 reads only top_level.txt, which
    wheels built by hatchling or meson do not have.)
    """
    owners: dict[str, set[str]] = {}
    for dist in distributions():
        tops = set((dist.read_text("top_level.txt") or "").split())
        for f in dist.files or []:
            top = f.parts[0]
            if f.suffix == ".py" or len(f.parts) > 1:
                tops.add(top.removesuffix(".py"))
        for top in tops:
            if top and not top.endswith((".dist-info", ".egg-info", ".data")) and top != "..":
                owners.setdefault(top, set()).add(canonicalize_name(dist.metadata["Name"]))
    return owners


def _declared_dists(module: str) -> set[str]:
    # A module not installed here (playwright in a minimal venv) is taken by its own name.
    return _module_owners().get(module) or {canonicalize_name(module)}


def _imports_of(*folders: str) -> set[str]:
    # a module of any of the folders is local to all of them (benchmarks import the browser
    # harness of tests/browser)
    files = [f for folder in folders for f in (ROOT / folder).rglob("*.py")]
    dirs = [d for folder in folders for d in (ROOT / folder).rglob("*") if d.is_dir()]
    # (and the folders themselves: tests import tools.mutation)
    local = {f.stem for f in files} | {d.name for d in dirs} | set(folders)
    names: set[str] = set()
    for f in files:
        names |= _top_imports(f.read_text(encoding="utf-8"))
    return _third_party(names, local)


def _notebook_imports() -> set[str]:
    names: set[str] = set()
    for path in sorted((ROOT / "notebooks").glob("*.ipynb")):
        for cell in nbformat.read(path, as_version=4).cells:
            if cell.cell_type == "code":
                code = "\n".join(
                    line for line in cell.source.splitlines() if line.lstrip()[:1] not in "%!"
                )
                names |= _top_imports(code)
    return _third_party(names, set())


def test_every_import_of_course_lib_and_the_notebooks_is_a_declared_runtime_dependency():
    imported = _imports_of("course_lib") | _notebook_imports()
    assert {"numpy", "matplotlib", "nbformat", "PIL", "IPython"} <= imported
    declared = _names(RUNTIME)
    missing = {m for m in imported if not _declared_dists(m) & declared}
    assert not missing, f"imported but not in pyproject's dependencies: {sorted(missing)}"


def test_every_import_of_the_tests_benchmarks_and_tools_is_declared_runtime_or_test():
    imported = _imports_of("tests", "benchmarks", "tools")
    declared = _names(RUNTIME) | _names(TEST)
    # packaging comes with pip, pytest and jupyterlab; tomli is the Python 3.10 tomllib.
    others = imported - {"packaging", "tomli", "tomllib"}
    missing = {m for m in others if not _declared_dists(m) & declared}
    assert not missing, f"imported but not declared: {sorted(missing)}"


def test_the_runtime_file_is_lean_and_not_editable():
    pins, other = _pins("requirements.txt")
    assert other == ["."], "requirements.txt must end with '.' (course_lib, non-editable)"
    # nbclient is also a runtime package (nbconvert, under jupyter_server, needs it).
    tools = {"playwright", "greenlet", "pytest", "pluggy", "hypothesis", "ruff", "nbval"}
    assert tools <= _names(TEST) | {"greenlet", "pluggy"}
    assert not tools & set(pins), f"test tools in the runtime: {sorted(tools & set(pins))}"


def test_the_test_file_is_the_runtime_plus_the_test_tools_editable():
    runtime, _ = _pins("requirements.txt")
    test, other = _pins("requirements-test.txt")
    assert other == ["-e ."]
    assert _names(TEST) <= set(test)
    differ = {n: (v, test.get(n)) for n, v in runtime.items() if test.get(n) != v}
    assert not differ, f"runtime pins differ from the tested ones: {differ}"


@pytest.mark.parametrize("name", ["requirements.txt", "requirements-test.txt"])
def test_every_declared_dependency_is_pinned_inside_its_range_for_both_pythons(name):
    pins, _ = _pins(name)
    reqs = RUNTIME + (TEST if name == "requirements-test.txt" else [])
    for req in reqs:
        key = canonicalize_name(req.name)
        assert key in pins, f"{req.name} is declared but not pinned in {name}"
        for python in ("3.10", "3.11", "3.12", "3.13"):
            env = {"python_version": python, "python_full_version": f"{python}.0"}
            chosen = [
                v
                for v, marker in pins[key]
                if not marker or Requirement(f"x; {marker}").marker.evaluate(env)
            ]
            assert len(chosen) == 1, f"{name}: {req.name} has {len(chosen)} pins on {python}"
            assert Version(chosen[0]) in req.specifier, (
                f"{name}: {req.name}=={chosen[0]} is outside pyproject's {req.specifier}"
            )


def test_the_minimum_constraints_are_the_floors_of_pyproject():
    pins, other = _pins("requirements-min.txt")
    assert not other
    floors = {}
    for req in RUNTIME:
        lows = [s.version for s in req.specifier if s.operator == ">="]
        assert len(lows) == 1, f"{req} needs one '>=' floor"
        floors[canonicalize_name(req.name)] = [(lows[0], "")]
    assert pins == floors


def test_the_readme_has_exactly_two_set_up_commands():
    readme = (ROOT / "README.md").read_text(encoding="utf-8")
    setup = readme.split("## Set up and run", 1)[1].split("\n## ", 1)[0]
    blocks = re.findall(r"```bash\n(.*?)```", setup, flags=re.S)
    assert [b.strip() for b in blocks] == [
        "pip install -r requirements.txt && jupyter lab notebooks/",
        "pip install -r requirements-test.txt && pytest",
    ]


@pytest.mark.once  # setuptools' wheel, not the interpreter: CI builds it once
def test_a_non_editable_install_carries_every_module(tmp_path):
    """Build the wheel as `pip install .` does and look for every module of course_lib."""
    out = subprocess.run(
        [sys.executable, "-m", "pip", "wheel", "--no-deps", "-q", "-w", str(tmp_path), str(ROOT)],
        capture_output=True,
        text=True,
    )
    assert out.returncode == 0, out.stderr
    (wheel,) = tmp_path.glob("course_lib-*.whl")
    inside = set(zipfile.ZipFile(wheel).namelist())
    modules = {p.relative_to(ROOT).as_posix() for p in (ROOT / "course_lib").rglob("*.py")}
    assert modules - inside == set(), f"missing from the wheel: {sorted(modules - inside)}"
