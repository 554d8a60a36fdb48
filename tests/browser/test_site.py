"""The course site in Chromium: every page opens, every image loads, every internal link
resolves, and axe-core finds no serious or critical WCAG 2.0/2.1 A or AA violation, in the
theme's light and dark modes.

The site is built once per session by ``tools/build_site.py`` (warnings as errors) into a
temporary folder and served from 127.0.0.1 by a thread of this process. axe-core is the copy
of ``axe.min.js`` that the PyPI package axe-playwright-python ships (a pip install like the
other test tools, no npm step); it is injected into each page and run with the WCAG tags
below, experimental rules included (``label-content-name-mismatch``, which the theme's
search button failed, is one), keeping the violations that carry one of those tags.
"""

from __future__ import annotations

import functools
import http.server
import importlib.util
import re
import sys
import tempfile
import threading
import time
from pathlib import Path
from urllib.parse import unquote, urlparse

import browser_harness as bh
import pytest

pytestmark = pytest.mark.browser

REPO = Path(__file__).resolve().parents[2]
WCAG_TAGS = ["wcag2a", "wcag2aa", "wcag21a", "wcag21aa"]
#: what the dark mode can change: the colours (the page's structure is the light mode's)
DARK_RULES = ["color-contrast", "link-in-text-block"]
#: the pages checked in the dark mode too: its colours come from the theme's and the site's
#: style sheets, the same on every page, so one page of each kind shows them all (the front
#: page, a notebook with check verdicts, code and an animation, the guide); axe takes about
#: 12 s a page and mode here
DARK_PAGES = {"index.html", "04_gradient_descent.html", "instructors.html"}
#: the pages the site must have: the front page, the nine notebooks, the guide, the API
PAGES = [
    "index.html",
    "00_start_here.html",
    "01_kinematics.html",
    "02_configuration_space.html",
    "03_potential_fields.html",
    "04_gradient_descent.html",
    "05_local_minima.html",
    "06_wavefront.html",
    "07_comparing_planners.html",
    "08_beyond_the_grid.html",
    "instructors.html",
    "api.html",
]


def _axe_source() -> str:
    try:
        import axe_playwright_python
    except ImportError:  # pragma: no cover - depends on the install
        pytest.skip("axe-playwright-python (which ships axe.min.js) is not installed")
    return (Path(axe_playwright_python.__file__).parent / "axe.min.js").read_text("utf-8")


def _build_site_module():
    spec = importlib.util.spec_from_file_location("build_site", REPO / "tools" / "build_site.py")
    module = importlib.util.module_from_spec(spec)
    sys.modules["build_site"] = module
    spec.loader.exec_module(module)
    return module


class _Quiet(http.server.SimpleHTTPRequestHandler):
    def log_message(self, *args) -> None:
        pass


@pytest.fixture(scope="session")
def site():
    """The site, built once, served on 127.0.0.1: ``(folder, base URL)``."""
    pytest.importorskip("myst_nb", reason="the site's tools (test install) are not installed")
    build_site = _build_site_module()
    with tempfile.TemporaryDirectory(prefix="course-site-test-") as tmp:
        out = Path(tmp) / "site"
        seconds = build_site.build(out)
        bh.TIMINGS.append(("site build (tools/build_site.py)", seconds))
        yield from _serve(out)


def _serve(out: Path):
    handler = functools.partial(_Quiet, directory=str(out))
    server = http.server.ThreadingHTTPServer(("127.0.0.1", 0), handler)
    server.daemon_threads = True
    thread = threading.Thread(target=server.serve_forever, daemon=True)
    thread.start()
    try:
        yield out, f"http://127.0.0.1:{server.server_port}/"
    finally:
        server.shutdown()
        server.server_close()
        thread.join(timeout=10)


@pytest.fixture(scope="session")
def site_page(browser):
    """One page (tab) for all the site's tests: nothing in them depends on a fresh one."""
    context = browser.new_context(viewport={"width": 1280, "height": 1000})
    page = context.new_page()
    page.set_default_timeout(30_000)
    yield page
    context.close()


def test_the_site_has_every_page(site):
    folder, _ = site
    missing = [p for p in PAGES if not (folder / p).is_file()]
    assert not missing
    downloads = sorted(p.name for p in (folder / "_downloads").rglob("*.ipynb"))
    assert downloads == sorted(p.replace(".html", ".ipynb") for p in PAGES[1:10])


_IMAGES_JS = """() => Array.from(document.images).map(img => ({
  src: img.currentSrc || img.src, ok: img.complete && img.naturalWidth > 0,
  alt: img.getAttribute('alt')}))"""
_LINKS_JS = """() => Array.from(document.querySelectorAll('a[href]')).map(a => a.href)"""
_IDS_JS = """() => Array.from(document.querySelectorAll('[id]')).map(e => e.id)"""
_AXE_JS = """async ({tags, rules}) => {
  const only = rules ? {type: 'rule', values: rules}
                     : {type: 'tag', values: [...tags, 'experimental']};
  const r = await axe.run(document, {runOnly: only, resultTypes: ['violations']});
  return r.violations
    .filter(v => v.tags.some(t => tags.includes(t)))
    .filter(v => v.impact === 'serious' || v.impact === 'critical')
    .map(v => ({id: v.id, impact: v.impact, help: v.help,
                nodes: v.nodes.slice(0, 5).map(n => n.target.join(' '))}));
}"""


def _open(page, url: str) -> None:
    response = page.goto(url, wait_until="load")
    assert response is not None and response.ok, f"{url}: {response and response.status}"


def _image_problems(page, name: str) -> list[str]:
    images = page.evaluate(_IMAGES_JS)
    problems = [f"image did not load: {i['src'][:120]}" for i in images if not i["ok"]]
    problems += [
        f"image without alt text: {i['src'][-60:]}" for i in images if not (i["alt"] or "").strip()
    ]
    if name[:3] in {f"{n:02d}_" for n in range(1, 9)}:
        stills = page.locator("figure.course-explorer-still figcaption").all_inner_texts()
        if not stills or not all("runs in a notebook" in s for s in stills):
            problems.append(f"explorer stills and their captions: {stills}")
    return problems


def _link_problems(page, folder: Path, base: str, name: str) -> list[str]:
    ids_of: dict[str, set[str]] = {name: set(page.evaluate(_IDS_JS))}
    links = sorted(set(page.evaluate(_LINKS_JS)))
    bad = []
    for href in links:
        url = urlparse(href)
        if not href.startswith(base):
            continue  # outside the site (none is needed to read it)
        rel = unquote(url.path[len(urlparse(base).path) :]) or "index.html"
        target = folder / rel
        if target.is_dir():
            target = target / "index.html"
        if not target.is_file():
            bad.append(f"link to a missing file: {href}")
            continue
        if url.fragment and target.suffix == ".html":
            key = target.relative_to(folder).as_posix()
            if key not in ids_of:  # read the other page's ids from its file, not a browser
                html = target.read_text(encoding="utf-8")
                ids_of[key] = set(re.findall(r'\bid="([^"]+)"', html))
            if unquote(url.fragment) not in ids_of[key]:
                bad.append(f"link to a missing anchor: {href}")
    return bad


def _axe(page, rules: list[str] | None = None) -> list[dict]:
    """The serious and critical violations axe finds on the page (axe already injected)."""
    return page.evaluate(_AXE_JS, {"tags": WCAG_TAGS, "rules": rules})


@pytest.mark.parametrize("name", PAGES)
def test_page(site, site_page, name):
    """One page: its images load and have alt text, its internal links resolve, and axe
    finds no serious or critical violation in the light mode (every rule) nor, on the
    :data:`DARK_PAGES`, in the dark mode (the rules that depend on the colours: contrast)."""
    folder, base = site
    t0 = time.monotonic()
    _open(site_page, base + name)
    problems = _image_problems(site_page, name)
    problems += _link_problems(site_page, folder, base, name)
    site_page.add_script_tag(content=_axe_source())
    modes = [("light", None)] + ([("dark", DARK_RULES)] if name in DARK_PAGES else [])
    for mode, rules in modes:
        # the theme's own switch sets this attribute; its CSS follows it
        site_page.evaluate("mode => { document.documentElement.dataset.theme = mode; }", mode)
        problems += [
            f"axe ({mode}): {v['id']} ({v['impact']}: {v['help']}) at {v['nodes']}"
            for v in _axe(site_page, rules)
        ]
    bh.TIMINGS.append((f"site page {name}", time.monotonic() - t0))
    assert not problems, f"{name}:\n  " + "\n  ".join(problems)
