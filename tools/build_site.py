"""Build the course's reading copy, an HTML site, from the notebooks and their stored outputs.

    python tools/build_site.py [OUT]            # default OUT: build/site

Nothing is executed: the site shows the outputs stored in ``notebooks/*.ipynb``. Sphinx with
myst-nb and the book theme (Jupyter Book 1's stack, installed by the test install) builds it
offline, with warnings as errors. The sources are staged in a temporary folder:

- ``index.md`` (the front page) from ``docs/site/``, ``instructors.md`` from README.md's
  *For instructors* section, ``api.md`` from ``docs/api.md``;
- each notebook, as stored but for what a static page cannot show:

  - every image output takes its alt text from its cell's ``metadata["alt"]`` (a cell with
    an image and no alt text is an error: see ``tools/apply_alt_text.py``);
  - every explorer (an ipywidgets view, which needs a kernel) becomes a still of its first
    frame, drawn here by constructing the explorer headless from the expression given for
    its cell in ``docs/site/explorers.json``, with a caption naming its controls and saying
    that it runs in a notebook;
  - every JavaScript animation (``Animation.to_jshtml``) gets a labelled frame slider, text
    on its buttons, no stylesheet fetched from the web, and its cell's alt text as a text
    alternative below it;
  - a "Download this notebook" link at the top, to the notebook exactly as stored.

The site's tools (Sphinx, myst-nb, sphinx-book-theme) belong to the test install, never to
the student install.
"""

from __future__ import annotations

import argparse
import base64
import copy
import html
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import nbformat

REPO = Path(__file__).resolve().parents[1]
CONF_DIR = REPO / "docs" / "site"
EXPLORERS = CONF_DIR / "explorers.json"
WIDGET_MIME = "application/vnd.jupyter.widget-view+json"
IMAGE_MIMES = ("image/png", "image/jpeg", "image/svg+xml", "image/gif")


class SiteError(ValueError):
    """A notebook the site cannot show as it should (a sentence says which cell and why)."""


def notebooks_dir() -> Path:
    """The notebooks to build from: ``notebooks/``, or ``COURSE_NOTEBOOKS_DIR``."""
    return Path(os.environ.get("COURSE_NOTEBOOKS_DIR", REPO / "notebooks")).resolve()


# ------------------------------------------------------------------ pages from README
def instructors_page(readme: str) -> str:
    """README's *For instructors* section as a page of its own.

    Examples
    --------
    >>> instructors_page("# T\\n\\n## For instructors\\n\\nHand out.\\n\\n## Next\\n\\nx\\n")
    '# For instructors\\n\\nHand out.\\n'
    """
    if not isinstance(readme, str):
        raise TypeError(f"readme must be a str, not {type(readme).__name__}")
    match = re.search(r"^## For instructors\n(.*?)(?=^## |\Z)", readme, re.S | re.M)
    if match is None:
        raise ValueError("readme has no '## For instructors' section")
    return "# For instructors\n" + match.group(1).rstrip() + "\n"


# ------------------------------------------------------------------ explorers
def explorer_namespace() -> dict[str, object]:
    """The names an explorer expression of ``docs/site/explorers.json`` may use."""
    import matplotlib

    matplotlib.use("Agg")
    import numpy as np

    import course_lib
    from course_lib import scenarios, widgets
    from course_lib.geometry import Workspace

    return {"np": np, "course_lib": course_lib, "scenarios": scenarios, "widgets": widgets,
            "Workspace": Workspace}  # fmt: skip


def explorer_still(expression: str, namespace: dict[str, object]) -> tuple[bytes, str, str]:
    """Construct an explorer headless: its first frame (JPEG, as a notebook shows it), the
    names of its controls, and its status line."""
    w = eval(expression, dict(namespace))  # noqa: S307 - our own expressions, not input
    labels = []
    for name, control in w.controls.items():
        label = (getattr(control, "description", "") or name).strip().rstrip(":")
        if label and label not in labels:
            labels.append(label)
    frame = bytes(w.out.value)
    message = w.message
    import matplotlib.pyplot as plt

    plt.close(w.fig)
    return frame, ", ".join(labels), message


def explorer_caption(controls: str, message: str) -> str:
    """The caption of an explorer's still.

    Examples
    --------
    >>> print(explorer_caption("l1, l2", "Free."))  # doctest: +NORMALIZE_WHITESPACE
    **Explorer (runs in a notebook).** A still of its first frame. In a running notebook you
    can change l1, l2 and the figure follows. Its status line here: Free.
    """
    text = (
        "**Explorer (runs in a notebook).** A still of its first frame. In a running "
        f"notebook you can change {controls} and the figure follows."
    )
    if message:
        text += f" Its status line here: {message}"
    return text


# ------------------------------------------------------------------ animations
# glyphs every font has (the media-control symbols of U+23E9-23FA are missing from many)
_ICONS = {
    "fa-minus": "−", "fa-plus": "+", "fa-fast-backward": "|◀◀", "fa-step-backward": "◀|",
    "fa-play fa-flip-horizontal": "◀", "fa-pause": "||", "fa-play": "▶",
    "fa-step-forward": "|▶", "fa-fast-forward": "▶▶|",
}  # fmt: skip


def accessible_animation(page: str, description: str) -> str:
    """An ``Animation.to_jshtml`` page made readable without sight or a mouse: the frame
    slider labelled, text glyphs for the icon buttons (they keep their ``aria-label``), no
    stylesheet from the web, the image described, and ``description`` shown below it.

    Examples
    --------
    >>> page = '<img id="_anim_imgab">\\n<input id="_anim_sliderab" type="range">'
    >>> out = accessible_animation(page, "The arm moves.")
    >>> '<label for="_anim_sliderab">' in out and 'alt="' in out and "The arm moves." in out
    True
    """
    if "_anim_img" not in page or "_anim_slider" not in page:
        raise ValueError("page is not an Animation.to_jshtml page (no _anim_img/_anim_slider)")
    if not description.strip():
        raise ValueError("description must say what the animation shows")
    page = re.sub(r"<link[^>]*font-awesome[^>]*>", "", page)
    page = re.sub(
        r'<img id="(_anim_img\w+)">',
        r'<img id="\1" alt="One frame of the animation; the text alternative below '
        r'describes the whole motion.">',
        page,
    )
    page = re.sub(
        r'(<input id="(_anim_slider\w+)")',
        r'<label for="\2">Frame of the animation</label><br>\1',
        page,
    )
    for icon, glyph in _ICONS.items():
        page = page.replace(
            f'<i class="fa {icon}"></i>', f'<span aria-hidden="true">{glyph}</span>'
        )
    return (
        page
        + '\n<p class="course-text-alternative"><strong>Text alternative:</strong> '
        + html.escape(description)
        + "</p>\n"
    )


# ------------------------------------------------------------------ notebooks
def model_answer_markers(source: str) -> str:
    """A Markdown answer cell's ``### BEGIN SOLUTION`` / ``### END SOLUTION`` markers (for
    nbgrader and the release tool) as the reader should see them: a label, not headings
    in the page's table of contents.

    Examples
    --------
    >>> print(model_answer_markers("Answer:\\n### BEGIN SOLUTION\\nBecause.\\n### END SOLUTION"))
    Answer:
    *Model answer (the instructor's copy):*
    <BLANKLINE>
    Because.
    <BLANKLINE>
    """
    source = re.sub(
        r"^[ \t]*#*[ \t]*BEGIN SOLUTION[ \t]*$",
        "*Model answer (the instructor's copy):*\n",
        source,
        flags=re.M,
    )
    return re.sub(r"^[ \t]*#*[ \t]*END SOLUTION[ \t]*(\n|$)", "", source, flags=re.M)


def _is_animation(output: dict) -> bool:
    page = output.get("data", {}).get("text/html", "")
    page = "".join(page) if isinstance(page, list) else page
    return "_anim_img" in page and "Animation" in page


def stage_notebook(
    nb: nbformat.NotebookNode,
    name: str,
    explorers: dict[str, str],
    namespace: dict[str, object] | None,
) -> tuple[nbformat.NotebookNode, list[str]]:
    """The notebook as the site shows it, and the problems found (one sentence each).

    ``explorers`` maps cell ids to the expression that constructs that cell's explorer;
    ``namespace`` is what those expressions see (None: :func:`explorer_namespace`).
    """
    nb = copy.deepcopy(nb)
    nb.metadata.pop("widgets", None)  # widget state: a static page has no kernel for it
    problems: list[str] = []
    for cell in nb.cells:
        if cell.cell_type == "markdown":
            cell.source = model_answer_markers(cell.source)
        if cell.cell_type != "code":
            continue
        cid = cell.get("id", "?")
        alt = str(cell.metadata.get("alt", "")).strip()
        outputs = cell.get("outputs", [])
        if any(WIDGET_MIME in o.get("data", {}) for o in outputs):
            expression = explorers.get(cid)
            if expression is None:
                problems.append(
                    f"{name} cell {cid}: an explorer with no expression in "
                    f"docs/site/explorers.json to draw its still"
                )
                continue
            if not alt:
                problems.append(f"{name} cell {cid}: the explorer has no metadata['alt']")
            if namespace is None:
                namespace = explorer_namespace()
            frame, controls, message = explorer_still(expression, namespace)
            mime = "image/png" if frame.startswith(b"\x89PNG") else "image/jpeg"
            cell.outputs = [
                nbformat.v4.new_output(
                    "display_data",
                    data={mime: base64.b64encode(frame).decode(), "text/plain": "<explorer>"},
                )
            ]
            cell.metadata["mystnb"] = {
                "image": {"alt": alt or "explorer"},
                "figure": {
                    "caption": explorer_caption(controls, message),
                    "classes": "course-explorer-still",
                },
            }
            continue
        for output in outputs:
            data = output.get("data", {})
            if _is_animation(output):
                if not alt:
                    problems.append(f"{name} cell {cid}: the animation has no metadata['alt']")
                    continue
                page = data["text/html"]
                page = "".join(page) if isinstance(page, list) else page
                data["text/html"] = accessible_animation(page, alt)
        if any(m in o.get("data", {}) for o in outputs for m in IMAGE_MIMES):
            if not alt:
                problems.append(
                    f"{name} cell {cid}: an image output with no metadata['alt'] "
                    "(a sentence saying what the figure shows)"
                )
            else:
                cell.metadata["mystnb"] = {"image": {"alt": alt}}
    stem = Path(name).stem
    link = nbformat.v4.new_markdown_cell(
        f"{{download}}`Download this notebook ({name}) <_originals/{name}>`"
    )
    link.id = f"download-{stem}"[:64]
    title = 1 if nb.cells and nb.cells[0].cell_type == "markdown" else 0
    nb.cells.insert(title, link)
    return nb, problems


def _split_title(nb: nbformat.NotebookNode) -> None:
    """Put the download link right under the title: split the first cell after its
    heading line, so the link does not come before the page's ``# `` heading."""
    first = nb.cells[0]
    if first.cell_type != "markdown" or not first.source.startswith("# "):
        return
    head, _, rest = first.source.partition("\n")
    first.source = head
    if rest.strip():
        body = nbformat.v4.new_markdown_cell(rest.lstrip("\n"))
        body.id = (first.get("id", "c") + "-body")[:64]
        nb.cells.insert(2, body)


def stage(src: Path, notebooks: Path) -> list[Path]:
    """Write the site's sources into ``src``; return the notebooks staged."""
    explorers = json.loads(EXPLORERS.read_text(encoding="utf-8"))
    shutil.copy(CONF_DIR / "index.md", src / "index.md")
    readme = (REPO / "README.md").read_text(encoding="utf-8")
    (src / "instructors.md").write_text(instructors_page(readme), encoding="utf-8")
    shutil.copy(REPO / "docs" / "api.md", src / "api.md")
    (src / "_originals").mkdir()
    paths = sorted(notebooks.glob("[0-9][0-9]_*.ipynb"))
    if not paths:
        raise SiteError(f"no notebooks (NN_name.ipynb) in {notebooks}")
    problems: list[str] = []
    namespace = None
    for path in paths:
        shutil.copy(path, src / "_originals" / path.name)
        nb = nbformat.read(path, as_version=4)
        if any(WIDGET_MIME in json.dumps(c.get("outputs", [])) for c in nb.cells):
            namespace = namespace or explorer_namespace()
        staged, found = stage_notebook(nb, path.name, explorers.get(path.name, {}), namespace)
        _split_title(staged)
        problems += found
        nbformat.write(staged, src / path.name)
    if problems:
        raise SiteError("the site cannot be built as it should:\n  " + "\n  ".join(problems))
    return paths


def build(out: Path, notebooks: Path | None = None, *, quiet: bool = True) -> float:
    """Build the site into ``out`` (replaced); return the seconds it took.

    Raises
    ------
    SiteError
        When a notebook has an image without alt text or an explorer without a still, or
        when Sphinx reports a warning (warnings are errors).
    """
    t0 = time.monotonic()
    notebooks = notebooks_dir() if notebooks is None else Path(notebooks).resolve()
    out = Path(out).resolve()
    with tempfile.TemporaryDirectory(prefix="course-site-") as tmp:
        src = Path(tmp) / "src"
        src.mkdir()
        stage(src, notebooks)
        if out.exists():
            shutil.rmtree(out)
        cmd = [
            sys.executable, "-m", "sphinx", "-b", "html", "-W", "--keep-going", "-n",
            "-c", str(CONF_DIR), "-d", str(Path(tmp) / "doctrees"), str(src), str(out),
        ]  # fmt: skip
        if quiet:
            cmd.insert(3, "-q")
        env = dict(os.environ, MPLBACKEND="Agg", PYTHONHASHSEED="0")
        done = subprocess.run(cmd, env=env, capture_output=True, text=True)
        if done.returncode != 0:
            raise SiteError(
                f"sphinx-build failed (exit {done.returncode}):\n{done.stderr}{done.stdout}"
            )
    return time.monotonic() - t0


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument(
        "out", nargs="?", default=str(REPO / "build" / "site"),
        help="the folder to write the site into (replaced); default build/site",
    )  # fmt: skip
    parser.add_argument(
        "--notebooks", default=None,
        help="the notebooks' folder (default notebooks/, or COURSE_NOTEBOOKS_DIR)",
    )  # fmt: skip
    args = parser.parse_args(argv)
    try:
        seconds = build(Path(args.out), None if args.notebooks is None else Path(args.notebooks))
    except SiteError as exc:
        print(exc, file=sys.stderr)
        return 1
    print(f"built {Path(args.out).resolve() / 'index.html'} in {seconds:.1f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
