"""The harness catches what it claims to: two small notebooks made here, one good, one broken.

If a JupyterLab or ipywidgets upgrade moved the markup the checks read (stderr outputs,
prompts, noUiSlider handles, images), the course notebooks could pass without being
looked at; these tests fail instead.
"""

import json
import sys

import browser_harness as bh
import pytest

pytestmark = pytest.mark.browser

_SETUP = """\
%matplotlib inline
import sys
import matplotlib.pyplot as plt
import numpy as np
import ipywidgets as widgets
from IPython.display import display
import course_lib
"""

_INTERACT = """\
def show(alpha_deg=30):
    fig, ax = plt.subplots(figsize=(3, 2))
    a = np.radians(alpha_deg)
    ax.plot([0, np.cos(a)], [0, np.sin(a)])
    ax.set(xlim=(-1, 1), ylim=(-1, 1))
    plt.show()

widgets.interact(show, alpha_deg=(0, 360, 5));
"""

# at its maximum (so the harness presses ArrowLeft), redrawn on release, into an Output
_OBSERVE = """\
slider = widgets.FloatSlider(value=2.0, min=0.0, max=2.0, step=0.25, continuous_update=False)
out = widgets.Output()

def redraw(change=None):
    with out:
        out.clear_output(wait=True)
        fig, ax = plt.subplots(figsize=(3, 2))
        ax.plot([0, slider.value], [0, 1])
        ax.set(xlim=(0, 2))
        plt.show()

slider.observe(redraw, "value")
redraw()
display(widgets.VBox([slider, out]))
"""

_NO_REDRAW = """\
frozen = widgets.IntSlider(value=10, min=0, max=90, description="frozen")
out2 = widgets.Output()
with out2:
    plt.plot([0, 1], [0, 1])
    plt.show()
display(widgets.VBox([frozen, out2]))  # the slider is never observed
"""

# what JupyterLab shows when the widget front end is missing
_AS_TEXT = """\
display({"text/plain": "interactive(children=(IntSlider(value=30, description='a'),))"}, raw=True)
"""


def _notebook(path, *sources):
    code = [
        {"cell_type": "code", "execution_count": None, "metadata": {}, "outputs": [], "source": s}
        for s in sources
    ]
    markdown = {"cell_type": "markdown", "metadata": {}, "source": f"# {path.stem}"}
    nb = {"nbformat": 4, "nbformat_minor": 4, "metadata": {}, "cells": [markdown, *code]}
    path.write_text(json.dumps(nb, indent=1), encoding="utf-8")
    return path


@pytest.fixture
def samples(tmp_path):
    kernel_check = f"assert sys.executable == {sys.executable!r}, sys.executable"
    good = _notebook(tmp_path / "good.ipynb", _SETUP, kernel_check, "", _INTERACT, _OBSERVE)
    broken = _notebook(
        tmp_path / "broken.ipynb",
        _SETUP,
        _AS_TEXT,
        _NO_REDRAW,
        "raise ValueError('broken on purpose')",
    )
    return {"good": good, "broken": broken}


def _check(tab, path):
    tab.name = f"selfcheck/{path.stem}"
    tab.opened = bh.stage(path, tab.server.root, f"selfcheck/{path.name}")
    return bh.check_notebook(tab.page, tab.server, tab.opened, tab.shot())


def test_good_notebook_passes_and_both_sliders_move(tab, samples):
    report = _check(tab, samples["good"])
    assert report.problems == []
    assert report.explorer
    assert len(report.sliders_moved) == 2, report.sliders_moved
    assert "2.00 -> 1.75" in report.sliders_moved[1]  # at its maximum: moved left


def test_broken_notebook_reports_each_fault(tab, samples, monkeypatch):
    monkeypatch.setattr(bh, "REDRAW_TIMEOUT", 3.0)
    report = _check(tab, samples["broken"])
    text = "\n".join(report.problems)
    assert "shows a widget as text" in text
    assert "ValueError: broken on purpose" in text
    assert "the figure was not redrawn" in text
    assert len(report.problems) == 3, text
