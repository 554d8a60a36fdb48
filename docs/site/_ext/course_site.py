"""Sphinx extension of the course site: every image must say what it shows.

An image with no alt text (myst-nb would write the file name) is reported as a warning,
which ``tools/build_site.py`` (``sphinx-build -W``) turns into an error. The notebooks keep
each figure's alt text with the cell that draws it, as ``metadata["alt"]``.
"""

from __future__ import annotations

from docutils import nodes
from sphinx.application import Sphinx
from sphinx.util import logging

logger = logging.getLogger(__name__)


def _check_alt(app: Sphinx, doctree: nodes.document, docname: str) -> None:
    for image in doctree.findall(nodes.image):
        if not str(image.get("alt", "")).strip():
            logger.warning(
                "image without alt text in %s: give its cell metadata['alt'] (a sentence "
                "saying what the figure shows)",
                docname,
                location=image,
            )


def setup(app: Sphinx) -> dict[str, object]:
    app.connect("doctree-resolved", _check_alt)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
