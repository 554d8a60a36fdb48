"""Suite-wide test settings.

Tests under ``tests/`` in the files named by :data:`ONCE` prove something that does not
depend on the Python interpreter or on the versions of the libraries: nbgrader end to end
(in its own environment), the claims of the notebooks' prose, the notebooks re-run under
other set-ups, the reading-copy site's build (pinned Sphinx) and the figures' colours. They
get the ``once`` marker, so CI runs them in its main run only (``-m "not once"`` in the
minimum-versions and other-Python runs, see ``.ci/run``); a plain ``pytest`` runs them like
any other test.

The suite runs on every core (``-n auto --dist loadgroup`` in ``pyproject.toml``, pytest-xdist):
:func:`pytest_collection_modifyitems` puts each file's tests in one group, so a notebook's
cells share one kernel and a module's fixtures are built once, and every browser test in
one group of their own, so one JupyterLab and one Chromium serve them all. ``pytest -n 0``
runs everything in one process (``--pdb`` does so by itself), and so does a run that names only
files or test ids (``pytest tests/test_descent.py``): starting the workers would cost it more
than it gains (:func:`pytest_xdist_auto_num_workers`).
"""

from __future__ import annotations

from pathlib import Path

import pytest

ONCE = frozenset(
    {
        "test_nbgrader.py",
        "test_claims.py",
        "test_retarget.py",
        "test_site_build.py",
        "test_colours.py",
    }
)


@pytest.hookimpl(tryfirst=True)  # before xdist reads the groups
def pytest_collection_modifyitems(config: pytest.Config, items: list[pytest.Item]) -> None:
    grouped = config.pluginmanager.hasplugin("xdist")
    for item in items:
        if item.path.name in ONCE:
            item.add_marker(pytest.mark.once)
        if grouped:
            item.add_marker(pytest.mark.xdist_group(xdist_group(item, config.rootpath)))


def xdist_group(item: pytest.Item, root: Path) -> str:
    """The group of tests one xdist worker runs together: ``"browser"`` or the test's file.

    (Tested in ``tests/test_suite_groups.py``: the root conftest is not collected.)
    """
    if "browser" in item.keywords:
        return "browser"
    try:
        return item.path.relative_to(root).as_posix()
    except ValueError:  # a file outside the checkout, named on the command line
        return item.path.as_posix()


def pytest_ignore_collect(collection_path, config: pytest.Config) -> bool | None:
    """Never collect a ``conftest.py`` as a module of doctests.

    They hold fixtures, not examples, and ``--doctest-modules`` would import each one as a
    module named ``conftest``, so the second (``tests/browser/``, ``tests/checks/``) clashes
    with the first. pytest still loads them as conftest files.
    """
    if collection_path.name == "conftest.py":
        return True
    return None


def pytest_xdist_auto_num_workers(config: pytest.Config) -> int | None:
    """``-n auto``: no workers for a run of named files, else xdist's own count of cores."""
    named = [Path(arg.split("::")[0]) for arg in config.args]
    if named and all(path.is_file() for path in named):
        return 0
    return None
