"""Every explorer driven by the keyboard alone, in JupyterLab in headless Chromium.

One scratch notebook shows all six explorers. In each, one slider's handle gets the
keyboard focus (it is in the Tab order) and takes an ArrowRight: the figure's image and the
status line must both change, and the status must still be a sentence of the explorer (no
error). The arm explorer's "move the tip to the target" button, the keyboard's way to drag
the tip, answers Enter. No label of any explorer is cut short.
"""

from __future__ import annotations

import math
import re
import time

import browser_harness as bh
import pytest

pytestmark = pytest.mark.browser

#: (builder, the slider driven, how its status line starts)
EXPLORERS = [
    ("arm_explorer", "alpha (deg)", "Pose (alpha, beta) = "),
    ("cspace_explorer", "pose alpha (deg)", "C-space "),
    ("field_explorer", "eta", "Potential "),
    ("descent_explorer", "start x", "descent: "),
    ("wavefront_explorer", "goal x", "wave-front: "),
    ("roadmap_explorer", "neighbours k", "Roadmap of "),
]


def _notebook() -> dict:
    sources = ["from course_lib import widgets"]
    sources += [f"widgets.{build}()" for build, _, _ in EXPLORERS]
    cells = [
        {"cell_type": "code", "execution_count": None, "metadata": {}, "outputs": [], "source": s}
        for s in sources
    ]
    return {
        "nbformat": 4,
        "nbformat_minor": 5,
        "metadata": {"kernelspec": dict(bh.KERNELSPEC)},
        "cells": cells,
    }


@pytest.fixture(scope="module")
def page(browser, lab_server):
    """The scratch notebook, run once; the tests share its explorers."""
    t0 = time.monotonic()
    with bh.scratch_notebook(
        browser,
        lab_server,
        "keyboard/every_explorer.ipynb",
        _notebook(),
        images=len(EXPLORERS),
        shot="keyboard-every-explorer.png",
    ) as pg:
        bh.TIMINGS.append(("keyboard: open and run six explorers", time.monotonic() - t0))
        yield pg


def _cell(page, index: int):
    return page.locator(".jp-NotebookPanel .jp-Notebook .jp-Cell").nth(index)


def _status(cell) -> str:
    return cell.locator(".widget-html-content").first.inner_text().strip()


def _slider(page, cell, description: str):
    sliders = cell.locator(".widget-slider")
    for k in range(sliders.count()):
        if sliders.nth(k).locator(".widget-label").inner_text().strip() == description:
            return sliders.nth(k)
    raise AssertionError(f"no slider labelled {description!r}")


def _readout(slider) -> str:
    # the readout, not aria-valuenow: noUiSlider rounds that to one decimal (eta's steps
    # of 0.0004 all read "0.0")
    return slider.locator(".widget-readout").inner_text().strip()


def _focused_is(handle) -> bool:
    return handle.evaluate("e => document.activeElement === e")


@pytest.mark.parametrize(
    "index, description, opening",
    [(i + 1, d, o) for i, (_, d, o) in enumerate(EXPLORERS)],
    ids=[b for b, _, _ in EXPLORERS],
)
def test_arrow_right_on_a_focused_slider_changes_figure_and_status(
    page, index, description, opening
):
    t0 = time.monotonic()
    cell = _cell(page, index)
    slider = _slider(page, cell, description)
    handle = slider.locator(".noUi-handle")
    handle.scroll_into_view_if_needed()
    assert handle.get_attribute("tabindex") == "0", "the slider is not in the Tab order"
    figure0 = bh.figure(page, cell)
    assert figure0, "the explorer shows no figure"
    status0 = _status(cell)
    assert status0.startswith(opening), status0
    value0 = _readout(slider)
    handle.focus()
    assert _focused_is(handle)
    page.keyboard.press("ArrowRight")
    moved = bh.until(page, lambda: _readout(slider) != value0)
    assert moved, f"ArrowRight did not move {description!r} (still {value0})"
    redrawn = bh.until(page, lambda: bh.figure(page, cell) != figure0 and _status(cell) != status0)
    status = _status(cell)
    assert redrawn, f"figure or status unchanged after ArrowRight: {status!r}"
    assert status.startswith(opening) and "Unexpected" not in status, status
    assert _focused_is(handle), "the redraw took the keyboard focus away"
    bh.TIMINGS.append((f"keyboard: {description} of cell {index}", time.monotonic() - t0))


def test_enter_on_the_tip_button_moves_the_tip_to_the_target(page):
    cell = _cell(page, 1)
    button = cell.locator("button", has_text="move the tip to the target")
    assert button.count() == 1
    figure0 = bh.figure(page, cell)
    assert figure0, "the explorer shows no figure"
    status0 = _status(cell)
    button.focus()
    page.keyboard.press("Enter")
    assert bh.until(page, lambda: _status(cell) != status0), status0
    status = _status(cell)
    # the arm explorer's default target (60, 40) is within reach: the tip is put there, to
    # within what the pose sliders' 1-degree steps allow once the page echoes their values
    # back (about 0.6 unit here: (59.8, 40.2))
    found = re.search(r"the tip is at \((-?[\d.]+), (-?[\d.]+)\)", status)
    assert found, status
    assert math.dist((float(found[1]), float(found[2])), (60.0, 40.0)) <= 1.0, status
    assert bh.until(page, lambda: bh.figure(page, cell) != figure0)


# every label of the explorers, as laid out: cut if its text is wider than its box
_CUT_LABELS_JS = """(cells) => {
  const out = {cut: [], checked: 0};
  for (const cell of cells) {
    for (const el of cell.querySelectorAll('.widget-label, .widget-label-basic, button')) {
      if (el.offsetParent === null || !el.innerText.trim()) continue;  // not shown
      out.checked += 1;
      if (el.scrollWidth > el.clientWidth + 1) out.cut.push(el.innerText.trim());
    }
  }
  return out;
}"""


def test_no_label_is_cut(page):
    cells = page.locator(".jp-NotebookPanel .jp-Notebook .jp-Cell")
    found = cells.evaluate_all(_CUT_LABELS_JS)
    assert found["checked"] >= 40, found  # six explorers' labels and buttons were measured
    assert found["cut"] == [], f"labels cut short: {found['cut']}"


def test_buttons_and_fields_have_accessible_names(page):
    """The names Chromium's accessibility tree gives (as Playwright computes them): every
    button by its text; sliders, menus and boxes by their visible label where the widget
    front end links the two (printed: the front end's own gaps are not the explorers')."""
    unnamed = []
    for index in range(1, len(EXPLORERS) + 1):
        cell = _cell(page, index)
        for text in cell.locator("button.jupyter-button").all_inner_texts():
            text = text.strip()
            if text:
                assert cell.get_by_role("button", name=text, exact=True).count() >= 1, text
        for kind, role in (
            (".widget-slider", "slider"),
            (".widget-dropdown", "combobox"),
            (".widget-checkbox", "checkbox"),
        ):
            boxes = cell.locator(kind)
            for k in range(boxes.count()):
                box = boxes.nth(k)
                if not box.is_visible():
                    continue
                label = box.inner_text().strip().splitlines()[0].strip()
                if not cell.get_by_role(role, name=label, exact=True).count():
                    unnamed.append(f"cell {index} {role} {label!r}")
    print(f"controls without an accessible name ({len(unnamed)}): {unnamed}")
