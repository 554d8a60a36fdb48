"""How the suite is split across cores: every file's tests together, the browser tests together.

The root ``conftest.py`` gives every test an ``xdist_group`` marker; with ``--dist loadgroup``
pytest-xdist hands each group to one worker whole. A notebook's cells must stay together
(nbval runs them in one kernel, in order), and the browser tests share one JupyterLab and one
Chromium per worker.
"""

from __future__ import annotations

import importlib.util
from pathlib import Path
from types import SimpleNamespace

import pytest

ROOT = Path(__file__).resolve().parents[1]


def _root_conftest():
    spec = importlib.util.spec_from_file_location("root_conftest", ROOT / "conftest.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_a_notebook_cell_is_grouped_by_its_notebook_and_a_browser_test_with_the_browser():
    group = _root_conftest().xdist_group
    cell = SimpleNamespace(path=ROOT / "notebooks" / "04_gradient_descent.ipynb", keywords={})
    assert group(cell, ROOT) == "notebooks/04_gradient_descent.ipynb"
    page = SimpleNamespace(
        path=ROOT / "tests" / "browser" / "test_site.py", keywords={"browser": 1}
    )
    assert group(page, ROOT) == "browser"
    outside = SimpleNamespace(path=Path("/elsewhere/test_x.py"), keywords={})
    assert group(outside, ROOT) == "/elsewhere/test_x.py"


def test_this_test_carries_its_files_group(request: pytest.FixtureRequest):
    if not request.config.pluginmanager.hasplugin("xdist"):
        pytest.skip("pytest-xdist is not installed: no groups are given")
    marks = [m.args[0] for m in request.node.iter_markers("xdist_group")]
    assert marks == ["tests/test_suite_groups.py"]
