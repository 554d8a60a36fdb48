"""The site build's staging (tools/build_site.py), fast: no Sphinx run, no explorer drawn.

The full build, with warnings as errors, is run once by ``tests/browser/test_site.py``,
which also opens every page. Here: every figure of the notebooks has alt text in its cell's
metadata, every explorer has a still, and the staging turns a notebook into what a static
page can show (alt text, stills with captions, accessible animations, a download link).
"""

from __future__ import annotations

import importlib.util
import json
import sys
from pathlib import Path

import nbformat
import pytest

REPO = Path(__file__).resolve().parents[1]


def _load(name: str):
    spec = importlib.util.spec_from_file_location(name, REPO / "tools" / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    sys.modules[name] = module
    spec.loader.exec_module(module)
    return module


build_site = _load("build_site")
apply_alt_text = _load("apply_alt_text")

NOTEBOOKS = sorted(build_site.notebooks_dir().glob("[0-9][0-9]_*.ipynb"))


def _figure_cells(nb: nbformat.NotebookNode) -> list[nbformat.NotebookNode]:
    """Code cells with an image, an explorer or an animation among their stored outputs."""
    cells = []
    for cell in nb.cells:
        if cell.cell_type != "code":
            continue
        text = json.dumps(cell.get("outputs", []))
        if "image/" in text or build_site.WIDGET_MIME in text or "_anim_img" in text:
            cells.append(cell)
    return cells


def test_there_are_notebooks_with_figures():
    assert len(NOTEBOOKS) == 9
    assert sum(len(_figure_cells(nbformat.read(p, 4))) for p in NOTEBOOKS) >= 30


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.stem)
def test_every_figure_has_alt_text_in_its_cell(path):
    nb = nbformat.read(path, 4)
    missing = [c.id for c in _figure_cells(nb) if not str(c.metadata.get("alt", "")).strip()]
    assert not missing, (
        f"{path.name}: cells {missing} draw a figure but have no metadata['alt'] "
        "(python tools/apply_alt_text.py ALT.json writes them)"
    )


def test_every_explorer_has_a_still_and_every_still_an_explorer():
    table = json.loads(build_site.EXPLORERS.read_text(encoding="utf-8"))
    found = {}
    for path in NOTEBOOKS:
        nb = nbformat.read(path, 4)
        for cell in nb.cells:
            if build_site.WIDGET_MIME in json.dumps(cell.get("outputs", [])):
                found.setdefault(path.name, set()).add(cell.id)
    assert sum(map(len, found.values())) == 9
    assert {k: set(v) for k, v in table.items()} == found


# ------------------------------------------------------------------ staging, synthetic
PNG_1PX = (
    "iVBORw0KGgoAAAANSUhEUgAAAAEAAAABCAIAAACQd1PeAAAADElEQVR4nGP4//8/AAX+Av4N70a4AAAAAElFTkSuQmCC"
)


def _nb(*cells: nbformat.NotebookNode) -> nbformat.NotebookNode:
    nb = nbformat.v4.new_notebook(
        cells=[nbformat.v4.new_markdown_cell("# 01 · T\n\nIntro."), *cells]
    )
    nb.cells[0].id = "c00"
    return nb


def _image_cell(cid: str, alt: str | None) -> nbformat.NotebookNode:
    cell = nbformat.v4.new_code_cell("plot()")
    cell.id = cid
    cell.outputs = [nbformat.v4.new_output("display_data", data={"image/png": PNG_1PX})]
    if alt is not None:
        cell.metadata["alt"] = alt
    return cell


def test_an_image_without_alt_text_is_a_problem_naming_the_cell():
    nb = _nb(_image_cell("c01", None), _image_cell("c02", "A rising line."))
    staged, problems = build_site.stage_notebook(nb, "01_t.ipynb", {}, {})
    assert len(problems) == 1 and "c01" in problems[0] and "metadata['alt']" in problems[0]
    c02 = next(c for c in staged.cells if c.get("id") == "c02")
    assert c02.metadata["mystnb"]["image"]["alt"] == "A rising line."


def test_the_download_link_comes_under_the_title_and_points_at_the_original():
    staged, _ = build_site.stage_notebook(_nb(), "01_t.ipynb", {}, {})
    build_site._split_title(staged)
    assert staged.cells[0].source == "# 01 · T"
    assert staged.cells[1].source == (
        "{download}`Download this notebook (01_t.ipynb) <_originals/01_t.ipynb>`"
    )
    assert staged.cells[2].source == "Intro."


class _FakeControl:
    def __init__(self, description: str) -> None:
        self.description = description


class _FakeExplorer:
    """What the build reads of an explorer: controls, the image widget, message, fig."""

    def __init__(self, x: int) -> None:
        import matplotlib.figure

        self.controls = {"x": _FakeControl("start x"), "wrap": _FakeControl("wrap (torus)")}
        self.out = type("Img", (), {"value": b"\xff\xd8\xff\xe0 jpeg " + bytes([x])})()
        self.message = "wave-front: reached the goal in 3 grid steps."
        self.fig = matplotlib.figure.Figure()


def test_an_explorer_becomes_its_first_frame_with_a_caption_and_its_alt_text():
    cell = nbformat.v4.new_code_cell("widgets.wavefront_explorer(s)")
    cell.id = "c26"
    cell.metadata["alt"] = "The wave-front explorer's first frame."
    cell.outputs = [
        nbformat.v4.new_output(
            "execute_result", data={build_site.WIDGET_MIME: {"model_id": "m"}, "text/plain": "E"}
        )
    ]
    nb = _nb(cell)
    nb.metadata["widgets"] = {"state": {}}
    staged, problems = build_site.stage_notebook(
        nb, "06_w.ipynb", {"c26": "Fake(7)"}, {"Fake": _FakeExplorer}
    )
    assert problems == []
    assert "widgets" not in staged.metadata
    out = next(c for c in staged.cells if c.get("id") == "c26")
    (output,) = out.outputs
    assert build_site.WIDGET_MIME not in output.data
    import base64

    assert base64.b64decode(output.data["image/jpeg"]) == b"\xff\xd8\xff\xe0 jpeg \x07"
    caption = out.metadata["mystnb"]["figure"]["caption"]
    assert "runs in a notebook" in caption and "start x, wrap (torus)" in caption
    assert "reached the goal in 3 grid steps" in caption
    assert out.metadata["mystnb"]["image"]["alt"] == "The wave-front explorer's first frame."


def test_an_explorer_without_an_expression_is_a_problem():
    cell = nbformat.v4.new_code_cell("widgets.arm_explorer()")
    cell.id = "c17"
    cell.metadata["alt"] = "x"
    cell.outputs = [
        nbformat.v4.new_output("execute_result", data={build_site.WIDGET_MIME: {"model_id": "m"}})
    ]
    _, problems = build_site.stage_notebook(_nb(cell), "01_t.ipynb", {}, {})
    assert len(problems) == 1 and "c17" in problems[0] and "explorers.json" in problems[0]


def test_a_stored_animation_gets_a_labelled_slider_and_a_text_alternative():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.animation import FuncAnimation

    fig, ax = plt.subplots()
    (line,) = ax.plot([0, 1], [0, 1])
    anim = FuncAnimation(fig, lambda i: line.set_ydata([0, i]), frames=2)
    page = anim.to_jshtml()
    plt.close(fig)
    out = build_site.accessible_animation(page, "The line tips up.")
    assert "font-awesome" not in out and "fa fa-" not in out
    slider = out[out.index('<input id="_anim_slider') :].split('"')[1]
    assert f'<label for="{slider}">' in out
    assert 'alt="One frame of the animation' in out
    assert out.rstrip().endswith(
        '<p class="course-text-alternative"><strong>Text alternative:</strong> '
        "The line tips up.</p>"
    )
    with pytest.raises(ValueError, match="description"):
        build_site.accessible_animation(page, " ")
    with pytest.raises(ValueError, match="page"):
        build_site.accessible_animation("<p>no animation</p>", "x")


def test_answer_markers_are_not_headings_on_the_site():
    text = "**Your answer:**\n\n### BEGIN SOLUTION\nBecause.\n### END SOLUTION\n"
    out = build_site.model_answer_markers(text)
    assert "SOLUTION" not in out and "Because." in out and "#" not in out


def test_the_instructors_page_is_the_readme_section():
    readme = (REPO / "README.md").read_text(encoding="utf-8")
    page = build_site.instructors_page(readme)
    assert page.startswith("# For instructors\n")
    assert "course-release notebooks student" in page and "nbgrader" in page
    assert "## Conventions" not in page and "## Dependencies" not in page
    with pytest.raises(ValueError, match="readme"):
        build_site.instructors_page("# nothing here\n")
    with pytest.raises(TypeError, match="readme"):
        build_site.instructors_page(b"x")


# ------------------------------------------------------------------ apply_alt_text
def test_apply_alt_text_refuses_unknown_cells_and_empty_texts(tmp_path):
    nb = _nb(_image_cell("c01", None))
    with pytest.raises(ValueError, match="c99"):
        apply_alt_text.apply_alt_text(nb, {"c99": "x"}, "01_t.ipynb")
    with pytest.raises(ValueError, match="c01"):
        apply_alt_text.apply_alt_text(nb, {"c01": "  "}, "01_t.ipynb")
    assert "alt" not in nb.cells[1].metadata


def test_apply_alt_text_writes_only_the_metadata(tmp_path):
    nb = _nb(_image_cell("c01", None))
    path = tmp_path / "01_t.ipynb"
    nbformat.write(nb, path)
    table = tmp_path / "alt.json"
    table.write_text(json.dumps({"01_t.ipynb": {"c01": "A rising line."}}))
    args = [str(table), "--notebooks", str(tmp_path)]
    assert apply_alt_text.main([*args, "--check"]) == 1
    assert apply_alt_text.main(args) == 0
    after = nbformat.read(path, 4)
    assert after.cells[1].metadata["alt"] == "A rising line."
    assert after.cells[1].outputs == nb.cells[1].outputs
    assert after.cells[1].source == nb.cells[1].source
    assert apply_alt_text.main([*args, "--check"]) == 0
