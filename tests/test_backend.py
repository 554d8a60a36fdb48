"""Notebooks show their figures whatever MPLBACKEND says (course_lib/_backend.py)."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import nbformat
import pytest
from nbformat.v4 import new_code_cell, new_notebook

from course_lib._backend import NON_INTERACTIVE, wants_inline

ROOT = Path(__file__).resolve().parents[1]


def _run_notebook(cells: list[str], env_backend: str | None, monkeypatch, tmp_path) -> list:
    """Run cells in a fresh kernel with MPLBACKEND set as given; return the cells."""
    nbclient = pytest.importorskip("nbclient")
    if env_backend is None:
        monkeypatch.delenv("MPLBACKEND", raising=False)
    else:
        monkeypatch.setenv("MPLBACKEND", env_backend)
    # The kernel must import this checkout's course_lib.
    monkeypatch.setenv("PYTHONPATH", os.pathsep.join([str(ROOT), os.environ.get("PYTHONPATH", "")]))
    nb = new_notebook(cells=[new_code_cell(src) for src in cells])
    nb.metadata["kernelspec"] = {
        "name": "python3",
        "display_name": "Python 3",
        "language": "python",
    }
    client = nbclient.NotebookClient(
        nb, timeout=120, kernel_name="python3", resources={"metadata": {"path": str(tmp_path)}}
    )
    client.execute()
    return nb.cells


def _mime_types(cell) -> set[str]:
    return {key for out in cell.outputs for key in out.get("data", {})}


FIGURE_CELLS = [
    "import matplotlib.pyplot as plt\nimport course_lib",
    "fig, ax = plt.subplots()\nax.plot([0, 1], [0, 1])\nplt.show()",
    "import matplotlib\nprint(matplotlib.get_backend())",
]


@pytest.mark.parametrize("env_backend", ["Agg", "svg"])
def test_a_notebook_cell_shows_its_figure_under_a_non_interactive_mplbackend(
    env_backend, monkeypatch, tmp_path
):
    cells = _run_notebook(FIGURE_CELLS, env_backend, monkeypatch, tmp_path)
    assert "image/png" in _mime_types(cells[1]), cells[1].outputs
    # and no "FigureCanvasAgg is non-interactive, and thus cannot be shown" warning
    assert not [out for out in cells[1].outputs if out.get("name") == "stderr"], cells[1].outputs
    assert "inline" in cells[2].outputs[0]["text"]


def test_without_mplbackend_the_kernel_draws_inline_as_before(monkeypatch, tmp_path):
    cells = _run_notebook(FIGURE_CELLS, None, monkeypatch, tmp_path)
    assert "image/png" in _mime_types(cells[1])


def test_a_backend_the_notebook_chose_itself_is_kept(monkeypatch, tmp_path):
    cells = _run_notebook(
        [
            "import matplotlib\nmatplotlib.use('svg')\nimport course_lib",
            "print(matplotlib.get_backend())",
        ],
        "Agg",
        monkeypatch,
        tmp_path,
    )
    assert cells[1].outputs[0]["text"].strip() == "svg"


def test_outside_a_kernel_importing_course_lib_leaves_matplotlib_alone():
    code = (
        "import sys, course_lib\n"
        "assert 'matplotlib' not in sys.modules, 'course_lib imported matplotlib'\n"
        "import matplotlib\n"
        "print(matplotlib.get_backend())\n"
    )
    env = {**os.environ, "MPLBACKEND": "Agg", "PYTHONPATH": str(ROOT)}
    out = subprocess.run(
        [sys.executable, "-c", code], env=env, capture_output=True, text=True, check=True
    )
    assert out.stdout.strip().lower() == "agg"


@pytest.mark.parametrize("name", sorted(NON_INTERACTIVE))
def test_wants_inline_for_each_non_interactive_backend_left_in_use(name):
    assert wants_inline(name.upper(), name)
    assert wants_inline(f" {name} ", name.upper())


@pytest.mark.parametrize(
    ("env_backend", "current"),
    [
        (None, "agg"),
        ("", "agg"),
        ("module://matplotlib_inline.backend_inline", "module://matplotlib_inline.backend_inline"),
        ("widget", "widget"),
        ("TkAgg", "tkagg"),
        ("Agg", "module://ipympl.backend_nbagg"),
        ("Agg", "svg"),
    ],
)
def test_wants_inline_leaves_every_other_case(env_backend, current):
    assert not wants_inline(env_backend, current)


def test_a_notebook_of_the_course_round_trips_its_figure_cell(monkeypatch, tmp_path):
    """The first figure cell of notebook 00, run under MPLBACKEND=Agg, shows an image."""
    nb = nbformat.read(ROOT / "notebooks" / "00_start_here.ipynb", as_version=4)
    code = [c for c in nb.cells if c.cell_type == "code"]
    figure_at = next(
        i
        for i, c in enumerate(code)
        if any("image/png" in out.get("data", {}) for out in c.get("outputs", []))
    )
    sources = [c.source for c in code[: figure_at + 1]]
    cells = _run_notebook(sources, "Agg", monkeypatch, tmp_path)
    assert "image/png" in _mime_types(cells[-1])
