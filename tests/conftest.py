"""Suite-wide test settings.

Tests in the files named by :data:`ONCE` prove something that does not depend on the
Python interpreter or on the versions of the libraries: nbgrader end to end (in its own
environment), the claims of the notebooks' prose, and the notebooks re-run under other
set-ups. They get the ``once`` marker, so CI runs them in its main run only
(``-m "not once"`` in the minimum-versions and other-Python runs, see ``.ci/run``); a plain
``pytest`` runs them like any other test.
"""

from __future__ import annotations

import pytest

ONCE = frozenset({"test_nbgrader.py", "test_claims.py", "test_retarget.py"})


def pytest_collection_modifyitems(config: pytest.Config, items: list[pytest.Item]) -> None:
    for item in items:
        if item.path.name in ONCE:
            item.add_marker(pytest.mark.once)
