"""Sphinx configuration of the course's reading copy (built by ``tools/build_site.py``).

The build stages the notebooks with their stored outputs (never executed), the front page,
the instructors' guide (from README.md) and the API reference (docs/api.md) into a temporary
source folder and runs Sphinx with this folder as its configuration directory.
"""

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent / "_ext"))

project = "Motion planning for a two-link arm"
author = "the course's authors"
copyright = "the course's authors"
language = "en"

extensions = ["myst_nb", "course_site"]
myst_enable_extensions = ["dollarmath", "amsmath"]
myst_heading_anchors = 3

# the stored outputs are the site's content: nothing is ever executed
nb_execution_mode = "off"
nb_output_stderr = "show"
exclude_patterns = ["_originals/**", "**/.ipynb_checkpoints"]

html_theme = "sphinx_book_theme"
html_title = project
html_static_path = ["_static"]
html_css_files = ["course-site.css"]
templates_path = ["_templates"]
html_copy_source = False
html_show_sourcelink = False
html_theme_options = {
    # each page has its own "Download this notebook" link (the instructor's copy as it is
    # in notebooks/), so the theme's download menu, which would offer the staged copy, is off
    "use_download_button": False,
    "use_fullscreen_button": False,
    "use_repository_button": False,
    "home_page_in_toc": True,
    "show_toc_level": 2,
}
# MathJax is fetched by the browser only when a page has mathematics; the site builds
# offline either way
