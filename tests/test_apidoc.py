"""The API reference page cannot drift from the docstrings (course_lib/_apidoc.py)."""

from __future__ import annotations

import dataclasses
import subprocess
import sys
import types
from pathlib import Path

import numpy as np
import pytest

from course_lib import _apidoc

ROOT = Path(__file__).resolve().parents[1]
PAGE = ROOT / "docs" / "api.md"
HALF, THREE, SENTINEL = np.float64(0.5), np.int64(3), object()


def test_the_committed_page_is_what_the_generator_writes():
    assert PAGE.is_file(), "docs/api.md is missing: run python -m course_lib._apidoc"
    committed = PAGE.read_text(encoding="utf-8")
    assert committed == _apidoc.generate(), (
        "docs/api.md differs from the docstrings: run python -m course_lib._apidoc and commit it"
    )


def test_every_public_name_of_every_public_module_is_on_the_page():
    text = PAGE.read_text(encoding="utf-8")
    modules = _apidoc.public_modules()
    names = {m.__name__ for m in modules}
    assert {"course_lib", "course_lib.cspace", "course_lib.wavefront", "course_lib.checks"} <= names
    assert not [n for n in names if any(p.startswith("_") for p in n.split("."))]
    for module in modules:
        section = text.split(f"## `{module.__name__}`\n", 1)[1].split("\n## ", 1)[0]
        for name in module.__all__:
            assert f"- `{name}" in section, f"{module.__name__}.{name} is not on the page"


def test_the_page_does_not_point_outside_the_repository():
    for path in (PAGE, ROOT / "README.md", ROOT / "course_lib" / "__init__.py"):
        assert "shared/design" not in path.read_text(encoding="utf-8"), path


def test_a_changed_docstring_changes_the_page():
    def area(radius: float, *, scale: float = 1.0) -> float:
        """Area of a disc."""
        return scale * np.pi * radius**2

    mod = types.ModuleType("demo", "Demo module.\n\nLonger text.")
    mod.area, mod.__all__ = area, ["area"]
    before = _apidoc.render([mod])
    assert "- `area(radius: float, *, scale: float = 1.0) -> float`: Area of a disc." in before
    assert "Demo module." in before and "Longer text." not in before
    area.__doc__ = "Area of a closed disc."
    assert _apidoc.render([mod]) != before


def test_classes_list_their_public_methods_and_properties_and_no_private_ones():
    @dataclasses.dataclass(frozen=True)
    class Box:
        """A box."""

        side: float = 1.0

        @property
        def volume(self) -> float:
            """Side cubed."""
            return self.side**3

        def scaled(self, k: float) -> Box:
            """A box k times as wide."""
            return Box(self.side * k)

        @classmethod
        def unit(cls) -> Box:
            """The unit box."""
            return cls()

        def _hidden(self) -> None:
            """Not public."""

    lines = _apidoc._entry("Box", Box)
    assert lines[0] == "- `Box(side: float = 1.0)` (class): A box."
    assert "  - `.volume` (property): Side cubed." in lines
    assert "  - `.scaled(k: float) -> Box`: A box k times as wide." in lines
    assert "  - `.unit() -> Box`: The unit box." in lines
    assert not [line for line in lines if "_hidden" in line]


class _Shared:
    """A private base of the library's (its module is set to one below)."""

    @property
    def n(self) -> int:
        """Samples per joint."""
        return 3


_Shared.__module__ = "course_lib.cspace"


class _OutsideBase:
    @property
    def hidden(self) -> int:
        """From a base outside the library's private ones."""
        return 0


def test_a_class_lists_what_it_takes_from_a_private_base_of_the_library_and_nothing_else():
    class Grid(_Shared, _OutsideBase):
        """A grid."""

        def cell(self) -> int:
            """A cell."""
            return 0

    lines = _apidoc._entry("Grid", Grid)
    assert lines[1:] == ["  - `.n` (property): Samples per joint.", "  - `.cell() -> int`: A cell."]


def test_signatures_read_the_same_on_numpy_1_and_2_and_carry_no_addresses():
    def f(x=HALF, y=THREE, z=SENTINEL):
        """F."""

    sig = _apidoc.signature(f)
    assert sig.startswith("(x=0.5, y=3, z=<object object>")
    assert "0x" not in sig


def test_check_flags_a_stale_page_and_write_refuses_a_link(tmp_path):
    stale = tmp_path / "api.md"
    stale.write_text("# old\n", encoding="utf-8")
    assert _apidoc.main(["--check", "--output", str(stale)]) == 1
    assert _apidoc.main(["--output", str(stale)]) == 0
    assert _apidoc.main(["--check", "--output", str(stale)]) == 0
    link = tmp_path / "link.md"
    link.symlink_to(stale)
    with pytest.raises(SystemExit, match="symbolic link"):
        _apidoc.main(["--output", str(link)])


@pytest.mark.once  # the command's output does not depend on the interpreter: CI runs it once
def test_regeneration_is_one_command():
    out = subprocess.run(
        [sys.executable, "-m", "course_lib._apidoc", "--check"],
        cwd=ROOT,
        capture_output=True,
        text=True,
    )
    assert out.returncode == 0, out.stderr
