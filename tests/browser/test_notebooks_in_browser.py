"""Every course notebook, as a student sees it in JupyterLab (see README.md here).

For each ``notebooks/*.ipynb`` (or ``$COURSE_NOTEBOOKS_DIR``): open a copy with outputs and
widget state stripped, Run All, wait for the kernel, and require no error or stderr output;
in a notebook with an explorer, require a rendered slider that, moved one step from the
keyboard, changes its readout and its figure. Screenshots go to ``artifacts/``.
"""

import browser_harness as bh
import pytest

pytestmark = pytest.mark.browser

_NOTEBOOKS = bh.notebook_paths()
_PARAMS = [pytest.param(p, id=p.stem) for p in _NOTEBOOKS] or [
    pytest.param(
        None,
        id="no-notebooks",
        marks=pytest.mark.skip(reason=f"no notebooks in {bh.NOTEBOOKS_DIR} yet"),
    )
]


@pytest.mark.parametrize("notebook", _PARAMS)
def test_notebook_in_browser(notebook, tab):
    tab.opened = bh.stage(notebook, tab.server.root, f"notebooks/{notebook.name}")
    report = bh.check_notebook(tab.page, tab.server, tab.opened, tab.shot())
    if report.problems:
        pytest.fail(bh.format_problems(report), pytrace=False)
