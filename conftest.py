"""Suite-wide test settings.

Tests under ``tests/`` in the files named by :data:`ONCE` prove something that does not
depend on the Python interpreter or on the versions of the libraries: nbgrader end to end
(in its own environment), the claims of the notebooks' prose, the notebooks re-run under
other set-ups, the reading-copy site's build (pinned Sphinx) and the figures' colours. They
get the ``once`` marker, so CI runs them in its main run only (``-m "not once"`` in the
minimum-versions and other-Python runs, see ``.ci/run``); a plain ``pytest`` runs them like
any other test.
"""

from __future__ import annotations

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


def pytest_collection_modifyitems(config: pytest.Config, items: list[pytest.Item]) -> None:
    for item in items:
        if item.path.name in ONCE:
            item.add_marker(pytest.mark.once)


def pytest_ignore_collect(collection_path, config: pytest.Config) -> bool | None:
    """Never collect a ``conftest.py`` as a module of doctests.

    They hold fixtures, not examples, and ``--doctest-modules`` would import each one as a
    module named ``conftest``, so the second (``tests/browser/``, ``tests/checks/``) clashes
    with the first. pytest still loads them as conftest files.
    """
    if collection_path.name == "conftest.py":
        return True
    return None
