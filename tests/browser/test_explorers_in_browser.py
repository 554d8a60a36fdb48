"""The explorers' hands-on features as a student uses them: the mouse in the figures and a
slider dragged with the button held, in JupyterLab in headless Chromium; and a course
notebook with an explorer under Notebook 7 (``jupyter notebook``).

The notebook is made here. Where to click is computed from the same explorer built
headless in this process (same code, same figure, same layout): the pixel of a data
point from the figure's transforms, scaled to the image as the page shows it.
"""

from __future__ import annotations

import re

import browser_harness as bh
import matplotlib
import notebook7
import numpy as np
import pytest

matplotlib.use("Agg")

from course_lib import scenarios, widgets  # noqa: E402

pytestmark = pytest.mark.browser

SC = scenarios.DEFAULT

_CELLS = [
    "from course_lib import widgets",
    "cs = widgets.cspace_explorer()\ncs",
    "d = widgets.descent_explorer()\nd",
    "wf = widgets.wavefront_explorer()\nwf",
    "print(cs.scenario.workspace.obstacles[0])",
]
CSPACE, DESCENT, WAVE = 2, 3, 4  # cell indices (a markdown cell comes first)


def _notebook() -> dict:
    code = [
        {"cell_type": "code", "execution_count": None, "metadata": {}, "outputs": [], "source": s}
        for s in _CELLS
    ]
    markdown = {"cell_type": "markdown", "metadata": {}, "source": "# explorers"}
    return {
        "nbformat": 4,
        "nbformat_minor": 5,
        "metadata": {"kernelspec": dict(bh.KERNELSPEC)},
        "cells": [markdown, *code],
    }


@pytest.fixture(scope="module")
def opened(browser, lab_server):
    """The notebook, run once in one page for the whole module (the tests share its state
    in order: each leaves the explorers usable for the next)."""
    with bh.scratch_notebook(
        browser,
        lab_server,
        "explorers/hands_on.ipynb",
        _notebook(),
        images=3,
        shot="explorers-hands-on.png",
    ) as page:
        yield page


def _cell(page, index: int):
    return page.locator(".jp-NotebookPanel .jp-Notebook .jp-Cell").nth(index)


def _status(page, index: int) -> str:
    return _cell(page, index).locator(".widget-html-content").first.inner_text().strip()


def _readout(page, index: int, description: str) -> float:
    slider = (
        _cell(page, index)
        .locator(".widget-slider")
        .filter(has=page.locator(".widget-label", has_text=description))
    )
    for k in range(slider.count()):
        if slider.nth(k).locator(".widget-label").inner_text().strip() == description:
            return float(slider.nth(k).locator(".widget-readout").inner_text())
    raise AssertionError(f"no slider {description!r} in cell {index}")


def _figure(page, index: int) -> str | None:
    """The hash of a cell's figure once decoded (None if it never is)."""
    return bh.figure(page, _cell(page, index))


def _to_page(page, index: int, ax):
    """The map from a data point of ``ax`` to where in the page it is drawn.

    The figure is an image that the explorer replaces on every change; while a new frame is
    decoding, the browser may report its size as 0 x 0, so the size is read once it is known
    (the layout does not change while a figure is dragged or clicked, so one map serves a
    whole drag)."""
    img = _cell(page, index).locator("img.widget-image")
    img.scroll_into_view_if_needed()
    size = list(ax.figure.canvas.get_width_height())
    natural = bh.until(
        page,
        lambda: (n := img.evaluate("e => [e.naturalWidth, e.naturalHeight]")) == size and n,
    )
    assert natural == size, f"the figure's image is {natural}, the figure {size}"
    box = img.bounding_box()

    def to_page(x: float, y: float) -> tuple[float, float]:
        px, py = widgets.data_to_pixel(ax, x, y)
        return box["x"] + px * box["width"] / size[0], box["y"] + py * box["height"] / size[1]

    return to_page


def _pose(text: str) -> tuple[float, float]:
    m = re.search(r"the pose \((\d+), (\d+)\) deg", text)
    assert m, text
    return float(m.group(1)), float(m.group(2))


def _occupied(text: str) -> float:
    m = re.search(r"([\d.]+)% occupied", text)
    assert m, text
    return float(m.group(1))


def test_click_in_the_cspace_gives_that_pose(opened):
    page = opened
    ref = widgets.cspace_explorer()
    step = ref.cs.resolution_deg
    for target in ((120.0, 45.0), (250.0, 300.0)):
        before = _status(page, CSPACE)
        page.mouse.click(*_to_page(page, CSPACE, ref.ax_cs)(*target))
        assert bh.until(page, lambda b=before: _status(page, CSPACE) != b), before
        text = _status(page, CSPACE)
        got = _pose(text)
        assert abs(got[0] - target[0]) <= step and abs(got[1] - target[1]) <= step, text
        assert abs(_readout(page, CSPACE, "pose alpha (deg)") - target[0]) <= step
        q = np.radians(got)
        ref.set_values(alpha_deg=got[0], beta_deg=got[1])
        assert ("free" in text) == bool(ref.cs.is_free(q)), text


def test_dragging_the_obstacle_changes_the_cspace(opened):
    page = opened
    ref = widgets.cspace_explorer()
    (disc,) = SC.workspace.obstacles
    cx, cy = disc.center
    text0, fig0 = _status(page, CSPACE), _figure(page, CSPACE)
    assert fig0, "the C-space explorer shows no figure"
    to_page = _to_page(page, CSPACE, ref.ax_ws)
    page.mouse.move(*to_page(cx, cy))
    page.mouse.down()
    for k in range(1, 11):
        page.mouse.move(*to_page(cx + 2 * k, cy - k))
        page.wait_for_timeout(30)
    page.mouse.up()
    moved = bh.until(page, lambda: abs(_readout(page, CSPACE, "obstacle x") - (cx + 20)) <= 1)
    assert moved, _readout(page, CSPACE, "obstacle x")
    assert abs(_readout(page, CSPACE, "obstacle y") - (cy - 10)) <= 1
    assert bh.until(page, lambda: _occupied(_status(page, CSPACE)) != _occupied(text0))
    assert bh.until(page, lambda: _figure(page, CSPACE) != fig0)
    # the readback names the moved disc
    ref.set_values(obstacle_x=_readout(page, CSPACE, "obstacle x"))
    assert not re.search(r"error", _status(page, CSPACE), re.I)


@pytest.mark.parametrize("index", [DESCENT, WAVE], ids=["descent", "wavefront"])
def test_start_and_goal_by_clicks_replan(opened, index):
    page = opened
    ref = (widgets.descent_explorer if index == DESCENT else widgets.wavefront_explorer)()
    # the start: a click in the workspace
    fig0, text0 = _figure(page, index), _status(page, index)
    assert fig0, "the explorer shows no figure"
    page.mouse.click(*_to_page(page, index, ref.ax_ws)(25.0, 65.0))
    assert bh.until(page, lambda: abs(_readout(page, index, "start x") - 25.0) <= 1.0)
    assert abs(_readout(page, index, "start y") - 65.0) <= 1.0
    assert bh.until(page, lambda: _figure(page, index) != fig0)
    # the goal: choose "goal", then a click at a free configuration in the C-space
    _cell(page, index).locator("button.widget-toggle-button", has_text=re.compile("^goal$")).click()
    free = np.argwhere(~ref.cs.occupied)
    i, j = free[len(free) // 2]
    q = np.degrees([ref.cs.alphas[i], ref.cs.betas[j]])
    gx0 = _readout(page, index, "goal x")
    fig1 = _figure(page, index)
    assert fig1, "the explorer shows no figure after the start was set"
    page.mouse.click(*_to_page(page, index, ref.ax_cs)(*q))
    assert bh.until(page, lambda: _readout(page, index, "goal x") != gx0)
    _, tip = SC.arm.forward(*np.radians(q))
    assert abs(_readout(page, index, "goal x") - tip[0]) <= 2.0
    assert abs(_readout(page, index, "goal y") - tip[1]) <= 2.0
    assert bh.until(page, lambda: _figure(page, index) != fig1)
    text = _status(page, index)
    assert text != text0 or _figure(page, index) != fig0
    assert text.startswith(("descent:", "wave-front:", "The ")), text  # a plan or a sentence
    assert "Unexpected" not in text, text


def test_a_dragged_slider_redraws_before_release(opened):
    page = opened
    cell = _cell(page, CSPACE)
    slider = cell.locator(".widget-slider").filter(
        has=page.locator(".widget-label", has_text=re.compile("^radius$"))
    )
    handle = slider.locator(".noUi-handle")
    handle.scroll_into_view_if_needed()
    box = handle.bounding_box()
    track = slider.locator(".noUi-base").bounding_box()
    x0, y0 = box["x"] + box["width"] / 2, box["y"] + box["height"] / 2
    text0, fig0 = _status(page, CSPACE), _figure(page, CSPACE)
    assert fig0, "the C-space explorer shows no figure"
    page.mouse.move(x0, y0)
    page.mouse.down()
    try:
        for k in range(1, 9):
            page.mouse.move(x0 + k * track["width"] / 40, y0)
            page.wait_for_timeout(40)
        redrawn = bh.until(
            page,
            lambda: (
                _figure(page, CSPACE) != fig0
                and _occupied(_status(page, CSPACE)) != _occupied(text0)
            ),
        )
        assert redrawn, "the C-space was not redrawn while the slider was held"
        held = _readout(page, CSPACE, "radius")
    finally:
        page.mouse.up()
    # after the release, the last value is the one drawn: the status matches a headless
    # explorer with the values the page shows (readouts have one decimal: a cell's slack)
    page.wait_for_timeout(500)
    final = _readout(page, CSPACE, "radius")
    assert final >= held
    ref = widgets.cspace_explorer()
    ref.set_values(
        obstacle_x=_readout(page, CSPACE, "obstacle x"),
        obstacle_y=_readout(page, CSPACE, "obstacle y"),
        radius=final,
    )
    shown = bh.until(page, lambda: _status(page, CSPACE))
    assert _occupied(shown) == pytest.approx(_occupied(ref.message), abs=0.3), shown


# ---------------------------------------------------------------- Notebook 7


@pytest.fixture(scope="module")
def notebook7_server(browser_home):
    home = browser_home / "nb7"
    (home / "root").mkdir(parents=True, exist_ok=True)
    server = bh.start_lab(home, home / "root", notebook7=True)
    try:
        yield server
    finally:
        bh.stop_group(server.proc)


def test_notebook7_opens_a_course_notebook_with_a_working_explorer(browser, notebook7_server):
    source = bh.NOTEBOOKS_DIR / "01_kinematics.ipynb"
    if not source.exists():
        pytest.skip(f"no {source.name} in {bh.NOTEBOOKS_DIR}")
    rel = bh.stage(source, notebook7_server.root, f"notebooks/{source.name}")
    context = browser.new_context(viewport={"width": 1280, "height": 1000})
    page = context.new_page()
    page.set_default_timeout(30_000)
    try:
        report = notebook7.check_notebook7(page, notebook7_server, rel)
        bh.screenshot(page, bh.ARTIFACTS_DIR / "notebook7-01_kinematics.png")
    finally:
        context.close()
    assert not report.problems, bh.format_problems(report)
    assert report.sliders_moved, "no slider moved under Notebook 7"
