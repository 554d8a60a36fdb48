"""Fixtures for the browser tests: one JupyterLab server and one Chromium per session.

Both are started by this harness in process groups of their own and stopped by killing
those groups in the fixtures' finalizers, which run also when a test fails or errors.
Without Chromium (or Playwright) every browser test is skipped with the reason, unless
``COURSE_BROWSER_REQUIRED=1`` (as CI sets), which turns the skip into a failure.
"""

from __future__ import annotations

import os
import shutil
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

import browser_harness as bh
import pytest


def _require_browser() -> tuple[str, object]:
    """Chromium's path and Playwright's sync API, or skip (fail when required)."""
    reason = None
    executable = os.environ.get("COURSE_CHROMIUM") or shutil.which("chromium")
    try:
        from playwright.sync_api import sync_playwright
    except ImportError as exc:  # pragma: no cover - depends on the machine
        reason = f"Playwright for Python is not importable ({exc}); pip install playwright"
        sync_playwright = None
    if reason is None and executable is None:
        reason = (
            "Chromium not found on PATH: install Debian's package "
            "(apt-get update && apt-get install -y chromium); never `playwright install`"
        )
    if reason is not None:
        if os.environ.get("COURSE_BROWSER_REQUIRED") == "1":
            pytest.fail(f"COURSE_BROWSER_REQUIRED=1 but {reason}", pytrace=False)
        pytest.skip(reason)
    return executable, sync_playwright


@pytest.fixture(scope="session")
def browser_home():
    """A temporary HOME for JupyterLab's config, runtime and data and Chromium's profile."""
    home = Path(tempfile.mkdtemp(prefix="course-browser-"))
    (home / "root").mkdir()
    yield home
    # after the server's and the browser's finalizers: whatever they left behind
    if killed := bh.kill_leftovers(str(home)):
        print(f"killed leftover processes of the browser tests: {killed}")
    if os.environ.get("COURSE_BROWSER_KEEP_TMP") != "1":
        shutil.rmtree(home, ignore_errors=True)


@pytest.fixture(scope="session")
def lab_server(browser_home):
    """JupyterLab serving ``browser_home/root``; stopped by its process group at the end."""
    _require_browser()
    server = bh.start_lab(browser_home, browser_home / "root")
    bh.TIMINGS.append(("JupyterLab server start", server.started_in))
    try:
        yield server
    finally:
        bh.stop_group(server.proc)


@pytest.fixture(scope="session")
def browser(browser_home):
    """Headless Chromium (Debian's) driven by Playwright over CDP."""
    executable, sync_playwright = _require_browser()
    t0 = time.monotonic()
    chromium = bh.start_chromium(executable, browser_home)
    pw = None
    try:
        pw = sync_playwright().start()
        connected = pw.chromium.connect_over_cdp(chromium.cdp_url)
        bh.TIMINGS.append(("Chromium start + connect", time.monotonic() - t0))
        yield connected
        connected.close()
    finally:
        try:
            if pw is not None:
                pw.stop()
        finally:
            bh.stop_group(chromium.proc, grace=5)


@dataclass
class Tab:
    """A page in a fresh browser context, for one notebook.

    ``name`` names its screenshots, relative to the artifacts folder (a test may change it).
    """

    page: object
    server: bh.LabServer
    name: str
    opened: str | None = None  # the notebook path, whose kernel is shut down afterwards

    def shot(self) -> Path:
        return bh.ARTIFACTS_DIR / f"{self.name}.png"


@pytest.hookimpl(wrapper=True, tryfirst=True)
def pytest_runtest_makereport(item, call):
    report = yield
    setattr(item, f"_report_{report.when}", report)
    return report


@pytest.fixture
def tab(request, browser, lab_server):
    """A page for one test; on failure it saves ``<name>-FAILED.png`` of what it showed."""
    context = browser.new_context(viewport={"width": 1280, "height": 1000})
    page = context.new_page()
    page.set_default_timeout(30_000)
    node = request.node
    t = Tab(page, lab_server, node.callspec.id if hasattr(node, "callspec") else node.name)
    try:
        yield t
    finally:
        report = getattr(request.node, "_report_call", None)
        try:
            if report is not None and report.failed:
                try:
                    bh.screenshot(page, bh.ARTIFACTS_DIR / f"{t.name}-FAILED.png")
                except Exception as exc:  # the page may be gone; the failure is reported anyway
                    print(f"could not save the failure screenshot: {exc}")
        finally:
            context.close()
            if t.opened:
                try:
                    lab_server.shutdown_kernels(t.opened)
                except OSError:
                    pass


def pytest_terminal_summary(terminalreporter):
    if bh.TIMINGS:
        terminalreporter.section("browser test timings")
        for label, seconds in bh.TIMINGS:
            terminalreporter.write_line(f"{seconds:7.1f} s  {label}")
