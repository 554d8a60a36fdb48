"""Run course notebooks in JupyterLab inside headless Chromium, as a student would.

Everything here imports without Playwright or Chromium: the Playwright-driving functions
take a ``page`` that the fixtures in ``conftest.py`` make, so the module can be imported
(and its doctests run) on any machine.

Processes: JupyterLab and Chromium are each started with ``subprocess.Popen`` in a
process group of their own and stopped by killing that group; a last sweep kills what
still names the session's temporary HOME on its command line. Nothing is killed by name.
"""

from __future__ import annotations

import contextlib
import json
import os
import re
import secrets
import shutil
import signal
import socket
import subprocess
import sys
import time
import urllib.error
import urllib.request
from collections.abc import Iterator
from dataclasses import dataclass, field
from pathlib import Path

HERE = Path(__file__).resolve().parent
REPO = HERE.parents[1]

#: the folder whose ``*.ipynb`` files are tested; ``COURSE_NOTEBOOKS_DIR`` overrides it
NOTEBOOKS_DIR = Path(os.environ.get("COURSE_NOTEBOOKS_DIR", REPO / "notebooks")).resolve()
#: where screenshots go; ``COURSE_BROWSER_ARTIFACTS`` overrides it (gitignored by default)
ARTIFACTS_DIR = Path(os.environ.get("COURSE_BROWSER_ARTIFACTS", HERE / "artifacts")).resolve()


def _seconds(name: str, default: float) -> float:
    return float(os.environ.get(name, default))


#: bounded waits, in seconds (environment variables raise them on a slow machine)
SERVER_START_TIMEOUT = _seconds("COURSE_BROWSER_SERVER_TIMEOUT", 60)
KERNEL_TIMEOUT = _seconds("COURSE_BROWSER_KERNEL_TIMEOUT", 60)
RUN_TIMEOUT = _seconds("COURSE_BROWSER_RUN_TIMEOUT", 300)
REDRAW_TIMEOUT = _seconds("COURSE_BROWSER_REDRAW_TIMEOUT", 15)

#: (label, seconds) for the summary that conftest prints at the end of the run
TIMINGS: list[tuple[str, float]] = []

CHROMIUM_ARGS = [
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--disable-dev-shm-usage",
    "--remote-debugging-address=127.0.0.1",
    "--remote-debugging-port=0",
]

#: the kernelspec every copy is opened with: the Python running the tests, which has
#: ``course_lib`` installed (editable) beside JupyterLab and ipywidgets
KERNEL_NAME = "python3"
KERNELSPEC = {
    "name": KERNEL_NAME,
    "display_name": "Python 3 (ipykernel)",
    "language": "python",
}

_WIDGET_SOURCE = re.compile(
    r"^\s*(?:import\s+ipywidgets|from\s+ipywidgets\b"
    r"|from\s+course_lib\s+import\s+(?:[^\n#]*[\s,(])?widgets\b"
    r"|from\s+course_lib\s+import\s*\([^)]*\bwidgets\b)"
    r"|\bcourse_lib\.widgets\b",
    re.MULTILINE,
)


# ---------------------------------------------------------------- notebooks on disk
def notebook_paths(directory: Path = NOTEBOOKS_DIR) -> list[Path]:
    """The notebooks to test: ``directory/*.ipynb``, sorted by name."""
    return sorted(directory.glob("*.ipynb"))


def has_explorer(nb: dict) -> bool:
    """Whether a notebook shows an explorer, judged from its code cells' source.

    A notebook has an explorer when a code cell imports ``ipywidgets`` or names
    ``course_lib.widgets`` (where the course's explorers live). The source, not the page,
    decides, so a notebook whose widget front end is missing still counts.

    >>> cell = lambda src: {"cells": [{"cell_type": "code", "source": src}]}
    >>> has_explorer(cell("from course_lib.widgets import arm_explorer\\narm_explorer()"))
    True
    >>> has_explorer(cell("from course_lib import plotting, widgets"))
    True
    >>> has_explorer(cell(["import numpy as np\\n", "from ipywidgets import interact"]))
    True
    >>> has_explorer(cell("import course_lib.widgets as cw"))
    True
    >>> has_explorer(cell("from course_lib import (\\n    plotting,\\n    widgets,\\n)"))
    True
    >>> has_explorer(cell("import numpy as np\\nfrom course_lib import plotting"))
    False
    """
    return any(
        cell.get("cell_type") == "code" and _WIDGET_SOURCE.search(_source(cell))
        for cell in nb.get("cells", [])
    )


def _source(cell: dict) -> str:
    src = cell.get("source", "")
    return "".join(src) if isinstance(src, list) else src


def stripped(nb: dict) -> dict:
    """A copy with every output, execution count and stored widget state removed.

    Stored widget views would let a "slider rendered" check pass without running anything.
    The copy also names the test kernel, so JupyterLab starts it without asking.

    >>> nb = {"metadata": {"widgets": {"state": 1}, "kernelspec": {"name": "x"}},
    ...       "cells": [{"cell_type": "code", "source": "1", "execution_count": 3,
    ...                  "outputs": [{"output_type": "stream"}], "metadata": {}}]}
    >>> out = stripped(nb)
    >>> out["cells"][0]["outputs"], out["cells"][0]["execution_count"], "widgets" in out["metadata"]
    ([], None, False)
    >>> out["metadata"]["kernelspec"]["name"], nb["cells"][0]["execution_count"]
    ('python3', 3)
    """
    nb = json.loads(json.dumps(nb))
    nb.setdefault("metadata", {}).pop("widgets", None)
    nb["metadata"]["kernelspec"] = dict(KERNELSPEC)
    for cell in nb.get("cells", []):
        if cell.get("cell_type") == "code":
            cell["outputs"] = []
            cell["execution_count"] = None
        cell.get("metadata", {}).pop("execution", None)
    return nb


# ---------------------------------------------------------------- processes
def free_port() -> int:
    """A TCP port on 127.0.0.1 that was free a moment ago."""
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def stop_group(proc: subprocess.Popen | None, grace: float = 10.0) -> None:
    """Stop ``proc`` and its process group: SIGTERM, then SIGKILL after ``grace`` seconds."""
    if proc is None:
        return
    for sig, wait in ((signal.SIGTERM, grace), (signal.SIGKILL, 5.0)):
        try:
            os.killpg(proc.pid, sig)
        except ProcessLookupError:
            pass
        try:
            proc.wait(wait)
            break
        except subprocess.TimeoutExpired:
            continue
    # the leader may be gone while children of its group linger
    try:
        os.killpg(proc.pid, signal.SIGKILL)
    except ProcessLookupError:
        pass


def kill_leftovers(marker: str) -> list[int]:
    """SIGKILL the processes whose command line contains ``marker`` (a unique temp dir).

    Everything the harness starts names its temporary HOME on its command line (the
    Chromium profile and crash database, the kernels' connection files), so this finds only
    them: e.g. a crash handler Chromium detached from its process group, or a kernel the
    server did not shut down. Returns the pids it killed.
    """
    killed = []
    for proc_dir in Path("/proc").glob("[0-9]*"):
        try:
            cmdline = (proc_dir / "cmdline").read_bytes().decode(errors="replace")
        except OSError:
            continue
        pid = int(proc_dir.name)
        if marker in cmdline.replace("\0", " ") and pid != os.getpid():
            try:
                os.kill(pid, signal.SIGKILL)
                killed.append(pid)
            except ProcessLookupError:
                pass
    return killed


def isolated_env(home: Path) -> dict[str, str]:
    """The environment for JupyterLab, its kernels and Chromium: everything under ``home``."""
    env = dict(os.environ)
    for key in ("JUPYTER_PATH", "JUPYTER_CONFIG_PATH", "JUPYTER_PREFER_ENV_PATH", "MPLBACKEND"):
        env.pop(key, None)
    env.update(
        HOME=str(home),
        JUPYTER_CONFIG_DIR=str(home / ".jupyter"),
        JUPYTER_RUNTIME_DIR=str(home / ".local/share/jupyter/runtime"),
        JUPYTER_DATA_DIR=str(home / ".local/share/jupyter"),
        IPYTHONDIR=str(home / ".ipython"),
        XDG_CONFIG_HOME=str(home / ".config"),
        XDG_CACHE_HOME=str(home / ".cache"),
        PYDEVD_DISABLE_FILE_VALIDATION="1",
    )
    return env


@dataclass
class LabServer:
    """A JupyterLab server this harness started; ``url(path)`` adds the token."""

    proc: subprocess.Popen
    port: int
    token: str
    root: Path
    log: Path
    started_in: float = 0.0

    def url(self, path: str = "") -> str:
        sep = "&" if "?" in path else "?"
        return f"http://127.0.0.1:{self.port}/{path.lstrip('/')}{sep}token={self.token}"

    def api(self, method: str, path: str) -> object:
        req = urllib.request.Request(
            f"http://127.0.0.1:{self.port}/api/{path}",
            method=method,
            headers={"Authorization": f"token {self.token}"},
        )
        with urllib.request.urlopen(req, timeout=10) as resp:
            body = resp.read()
        return json.loads(body) if body else None

    def shutdown_kernels(self, path: str | None = None) -> None:
        """Shut down the sessions (and so the kernels) of ``path``, or all of them."""
        for session in self.api("GET", "sessions"):
            if path is None or session.get("path") == path:
                self.api("DELETE", f"sessions/{session['id']}")

    def log_tail(self, n: int = 40) -> str:
        lines = self.log.read_text(encoding="utf-8", errors="replace").splitlines()
        return "\n".join(lines[-n:])


def start_lab(home: Path, root: Path, *, notebook7: bool = False) -> LabServer:
    """Start JupyterLab on a free port with a random token; return once /api/status answers.

    Its config, runtime and data dirs live in ``home``; the kernel it starts is
    ``sys.executable``; settings overrides (no news, every cell rendered) come from
    ``overrides.json`` beside this file, through ``--LabApp.app_settings_dir``. With
    ``notebook7=True`` the server is Notebook 7 (``jupyter notebook``) instead, with the
    same options.
    """
    t0 = time.monotonic()
    env = isolated_env(home)
    kernel_dir = Path(env["JUPYTER_DATA_DIR"]) / "kernels" / KERNEL_NAME
    kernel_dir.mkdir(parents=True, exist_ok=True)
    spec = {
        "argv": [sys.executable, "-m", "ipykernel_launcher", "-f", "{connection_file}"],
        "display_name": KERNELSPEC["display_name"],
        "language": "python",
    }
    (kernel_dir / "kernel.json").write_text(json.dumps(spec, indent=1))
    settings_dir = home / "lab-settings"
    settings_dir.mkdir(parents=True, exist_ok=True)
    shutil.copy(HERE / "overrides.json", settings_dir / "overrides.json")

    port, token = free_port(), secrets.token_hex(24)
    log = home / "jupyterlab.log"
    app = "JupyterNotebookApp" if notebook7 else "LabApp"
    cmd = [
        sys.executable, "-m", "notebook" if notebook7 else "jupyterlab",
        "--allow-root", "--no-browser",
        "--ServerApp.ip=127.0.0.1", f"--ServerApp.port={port}",
        "--ServerApp.port_retries=0",
        f"--IdentityProvider.token={token}",
        f"--ServerApp.root_dir={root}",
        "--ServerApp.open_browser=False",
        f"--{app}.app_settings_dir={settings_dir}",
        f"--{app}.expose_app_in_browser=True",
    ]  # fmt: skip
    if not notebook7:
        cmd += [
            "--LabApp.news_url=None",
            "--LabApp.check_for_updates_class="
            "jupyterlab.handlers.announcements.NeverCheckForUpdate",
            "--LabApp.extension_manager=readonly",
        ]
    with open(log, "wb") as out:
        proc = subprocess.Popen(
            cmd, env=env, cwd=root, stdin=subprocess.DEVNULL, stdout=out,
            stderr=subprocess.STDOUT, start_new_session=True,
        )  # fmt: skip
    server = LabServer(proc, port, token, root, log)
    deadline = t0 + SERVER_START_TIMEOUT
    while True:
        if proc.poll() is not None:
            raise RuntimeError(f"JupyterLab exited with {proc.returncode}:\n{server.log_tail()}")
        try:
            server.api("GET", "status")
            break
        except (OSError, urllib.error.URLError):
            if time.monotonic() > deadline:
                stop_group(proc)
                raise RuntimeError(
                    f"JupyterLab did not answer in {SERVER_START_TIMEOUT:.0f} s:\n"
                    + server.log_tail()
                ) from None
            time.sleep(0.2)
    server.started_in = time.monotonic() - t0
    return server


@dataclass
class Chromium:
    proc: subprocess.Popen
    cdp_url: str
    started_in: float = 0.0


def start_chromium(executable: str, home: Path) -> Chromium:
    """Start headless Chromium with a profile in ``home``; Playwright connects over CDP.

    Starting it ourselves (rather than ``playwright.chromium.launch``) gives the harness the
    browser's own process, so teardown stops exactly that process group.
    """
    t0 = time.monotonic()
    profile = home / "chromium-profile"
    profile.mkdir(parents=True, exist_ok=True)
    log = home / "chromium.log"
    with open(log, "wb") as out:
        proc = subprocess.Popen(
            [executable, *CHROMIUM_ARGS, f"--user-data-dir={profile}", "about:blank"],
            env=isolated_env(home), stdin=subprocess.DEVNULL, stdout=out,
            stderr=subprocess.STDOUT, start_new_session=True,
        )  # fmt: skip
    port_file = profile / "DevToolsActivePort"
    deadline = t0 + 30
    while not (port_file.exists() and port_file.read_text().strip()):
        if proc.poll() is not None or time.monotonic() > deadline:
            stop_group(proc)
            tail = log.read_text(errors="replace")[-3000:]
            raise RuntimeError(f"Chromium did not start ({executable}):\n{tail}")
        time.sleep(0.05)
    port = int(port_file.read_text().split()[0])
    return Chromium(proc, f"http://127.0.0.1:{port}", time.monotonic() - t0)


# ---------------------------------------------------------------- in the browser
# the status bar's kernel item ("Python 3 (ipykernel) | Idle") and any open dialog
_STATUS_JS = """() => {
  const bar = document.querySelector('#jp-main-statusbar');
  const kernel = (bar ? bar.innerText : '').split('\\n').filter(s => s.includes('|'));
  const dialog = document.querySelector('.jp-Dialog');
  return {bar: kernel.join(' '), dialog: dialog ? dialog.innerText : null};
}"""

_NOT_READY = re.compile(r"No Kernel|Connecting|Initializing|Starting|Restarting|Unknown|Busy")


def _idle(status_bar: str) -> bool:
    """The kernel indicator reads "| Idle" with no sign of a kernel still on its way (the
    toolbar's indicator says idle before the kernel exists; the status bar does not)."""
    return bool(re.search(r"\|\s*Idle\b", status_bar)) and not _NOT_READY.search(status_bar)


_STDERR = '.jp-RenderedText[data-mime-type="application/vnd.jupyter.stderr"]'

# One record per cell of the open notebook, in order (windowingMode "none" renders all).
_CELLS_JS = """() => {
  const panel = document.querySelector('.jp-NotebookPanel');
  return [...panel.querySelectorAll('.jp-Notebook .jp-Cell')].map(cell => ({
    prompt: (cell.querySelector('.jp-InputArea-prompt') || {innerText: ''}).innerText.trim(),
    stderr: [...cell.querySelectorAll(
        '.jp-RenderedText[data-mime-type="application/vnd.jupyter.stderr"]')]
      .map(e => e.innerText.slice(0, 1500)),
    plain: [...cell.querySelectorAll('.jp-RenderedText[data-mime-type="text/plain"]')]
      .map(e => e.innerText.slice(0, 300)),
    widgetErrors: [...cell.querySelectorAll('.jupyter-widgets-error-widget')]
      .map(e => e.innerText.slice(0, 300)),
    handles: cell.querySelectorAll('.noUi-handle').length,
  }));
}"""

# What the figure of one cell's output looks like now: a hash over the pixels of every
# <img> and <canvas> in it, or null while an image is still loading.
_FIGURE_JS = """(cell) => {
  const area = cell.querySelector('.jp-Cell-outputArea') || cell;
  const parts = [];
  for (const el of area.querySelectorAll('img, canvas')) {
    if (el.closest('.widget-slider, .widget-readout')) continue;
    let data;
    if (el.tagName === 'IMG') {
      if (!el.complete || el.naturalWidth === 0) return null;
      const c = document.createElement('canvas');
      c.width = el.naturalWidth; c.height = el.naturalHeight;
      c.getContext('2d').drawImage(el, 0, 0);
      data = c.toDataURL();
    } else {
      data = el.toDataURL();
    }
    let h = 2166136261;
    for (let i = 0; i < data.length; i++) { h ^= data.charCodeAt(i); h = Math.imul(h, 16777619); }
    parts.push((h >>> 0).toString(16) + ':' + data.length);
  }
  return parts.join(',');
}"""

# widget reprs that mean "the widget front end did not render this"
_WIDGET_TEXT = re.compile(
    r"^\s*(?:interactive|[A-Z]\w*(?:Slider|Box|Output|Widget|Button|Dropdown|Play))"
    r"\((?:children|value|description|layout|outputs)="
)


@dataclass
class NotebookReport:
    """What one run of a notebook showed; ``problems`` empty means it passed."""

    name: str
    explorer: bool
    timings: dict[str, float] = field(default_factory=dict)
    problems: list[str] = field(default_factory=list)
    sliders_moved: list[str] = field(default_factory=list)


def _ran(prompt: str) -> bool:
    """Whether an input prompt shows an execution count, like ``[3]:``."""
    return re.fullmatch(r"\[\d+\]:", prompt) is not None


def _cell_label(nb: dict, index: int) -> str:
    first = _source(nb["cells"][index]).strip().splitlines()
    return f"cell {index + 1} ({first[0][:60]!r})" if first else f"cell {index + 1}"


def wait_kernel_idle(page, timeout: float) -> None:
    """Wait until the status bar says "<kernel> | Idle" and nothing about starting."""
    deadline = time.monotonic() + timeout
    last = {}
    while time.monotonic() < deadline:
        last = page.evaluate(_STATUS_JS)
        if last["dialog"]:
            raise AssertionError(f"JupyterLab shows a dialog: {last['dialog'][:300]!r}")
        if _idle(last["bar"]):
            return
        page.wait_for_timeout(100)
    raise AssertionError(f"kernel not idle after {timeout:.0f} s; status bar: {last.get('bar')!r}")


def open_notebook(page, server: LabServer, rel_path: str, n_cells: int) -> None:
    """Open ``rel_path`` in a fresh workspace and wait for its cells and an idle kernel."""
    page.goto(server.url(f"lab/tree/{rel_path}?reset"))
    page.wait_for_function(
        "([n]) => { const p = document.querySelector('.jp-NotebookPanel');"
        " return p && p.querySelectorAll('.jp-Notebook .jp-Cell').length === n; }",
        arg=[n_cells],
        timeout=KERNEL_TIMEOUT * 1000,
    )
    page.evaluate("() => window.jupyterapp.shell.collapseLeft()")
    wait_kernel_idle(page, KERNEL_TIMEOUT)


def run_all(page, nb: dict, timeout: float) -> list[dict]:
    """Run All, then wait until every non-empty code cell has a count or one shows an error.

    Returns the cell records of ``_CELLS_JS`` at that moment.
    """
    # not awaited: the command's promise settles only when every cell has run
    page.evaluate("() => { window.jupyterapp.commands.execute('runmenu:run-all'); }")
    expect = [
        i for i, c in enumerate(nb["cells"]) if c["cell_type"] == "code" and _source(c).strip()
    ]
    deadline = time.monotonic() + timeout
    while True:
        cells = page.evaluate(_CELLS_JS)
        status = page.evaluate(_STATUS_JS)
        if status["dialog"]:
            raise AssertionError(f"JupyterLab shows a dialog: {status['dialog'][:300]!r}")
        idle = _idle(status["bar"])
        running = any(c["prompt"] == "[*]:" for c in cells)
        done = all(_ran(cells[i]["prompt"]) for i in expect)
        errored = any(c["stderr"] for c in cells)
        if idle and not running and (done or errored):
            return cells
        if time.monotonic() > deadline:
            waiting = [_cell_label(nb, i) for i in expect if not _ran(cells[i]["prompt"])]
            raise AssertionError(
                f"Run All did not finish in {timeout:.0f} s (status bar {status['bar']!r}); "
                f"prompts: {[cells[i]['prompt'] for i in expect]}; cells: {waiting[:5]}"
            )
        page.wait_for_timeout(200)


def output_problems(nb: dict, cells: list[dict]) -> list[str]:
    """Errors, stderr, widgets shown as text, and cells that did not run."""
    problems = []
    for i, cell in enumerate(cells):
        for text in cell["stderr"]:
            problems.append(f"{_cell_label(nb, i)} wrote an error or stderr:\n{text.strip()}")
        for text in cell["plain"]:
            if _WIDGET_TEXT.match(text):
                problems.append(
                    f"{_cell_label(nb, i)} shows a widget as text (front end missing?): "
                    f"{text.strip()[:120]!r}"
                )
        for text in cell["widgetErrors"]:
            problems.append(f"{_cell_label(nb, i)} shows a widget error: {text.strip()!r}")
    if not problems:
        for i, (src, cell) in enumerate(zip(nb["cells"], cells, strict=True)):
            if src["cell_type"] == "code" and _source(src).strip() and not _ran(cell["prompt"]):
                problems.append(f"{_cell_label(nb, i)} did not run (prompt {cell['prompt']!r})")
    return problems


@contextlib.contextmanager
def scratch_notebook(
    browser, server: LabServer, rel_path: str, nb: dict, *, images: int, shot: str
) -> Iterator[object]:
    """Run a notebook made by a test in a fresh page, once, and hand the page out.

    ``nb`` is written to ``rel_path`` in the server's folder, opened and run to the end with
    no error or stderr output, and the page waits until ``images`` explorer images show.
    Afterwards the page is saved as ``ARTIFACTS_DIR / shot``, closed, and its kernel shut down.
    """
    dest = server.root / rel_path
    dest.parent.mkdir(parents=True, exist_ok=True)
    dest.write_text(json.dumps(nb), encoding="utf-8")
    context = browser.new_context(viewport={"width": 1400, "height": 1000})
    page = context.new_page()
    page.set_default_timeout(30_000)
    try:
        open_notebook(page, server, rel_path, len(nb["cells"]))
        cells = run_all(page, nb, RUN_TIMEOUT)
        problems = output_problems(nb, cells)
        assert not problems, problems
        page.wait_for_function(
            "([n]) => document.querySelectorAll('img.widget-image').length >= n",
            arg=[images],
            timeout=60_000,
        )
        yield page
        screenshot(page, ARTIFACTS_DIR / shot)
    finally:
        context.close()
        with contextlib.suppress(OSError):
            server.shutdown_kernels(rel_path)


def until(page, predicate, timeout: float = REDRAW_TIMEOUT):
    """``predicate()``'s first true value within ``timeout`` seconds, else its last value
    (tried every 100 ms)."""
    deadline = time.monotonic() + timeout
    while True:
        value = predicate()
        if value or time.monotonic() > deadline:
            return value
        page.wait_for_timeout(100)


def figure(page, cell, timeout: float = REDRAW_TIMEOUT) -> str | None:
    """The hash of ``cell``'s figure (``_FIGURE_JS``) once every image in it is decoded,
    or None after ``timeout`` seconds: between two frames an explorer's image may read as
    not loaded, and a hash taken then would compare unequal to everything."""
    return until(page, lambda: cell.evaluate(_FIGURE_JS), timeout)


def move_sliders(page, nb: dict, report: NotebookReport, *, mouse: bool = False) -> None:
    """In each cell whose output holds a slider, move its first slider one step from the
    keyboard (or, with ``mouse=True``, drag it a little) and require that both its readout
    and the cell's figure change."""
    cells = page.locator(".jp-NotebookPanel .jp-Notebook .jp-Cell")
    for i in range(cells.count()):
        handles = cells.nth(i).locator(".jp-Cell-outputArea .noUi-handle")
        if handles.count():
            _move_slider(page, cells.nth(i), handles.first, _cell_label(nb, i), report, mouse)


#: What is under the page point (x, y): "handle" for a slider's handle (or inside it), else
#: the element's tag and classes, for the report.
_HIT_JS = """([x, y]) => {
  const e = document.elementFromPoint(x, y);
  if (!e) return 'nothing';
  if (e.closest('.noUi-handle')) return 'handle';
  return (e.tagName + '.' + String(e.className)).slice(0, 80);
}"""


def _steady_box(page, handle, tries: int = 20) -> dict | None:
    """The handle's bounding box once it stops moving (two reads 100 ms apart agree): a
    notebook that is still laying out its cells moves it between the read and the press."""
    last = None
    for _ in range(tries):
        box = handle.bounding_box()
        if box and last and all(abs(box[k] - last[k]) < 0.5 for k in ("x", "y")):
            return box
        last = box
        page.wait_for_timeout(100)
    return last


def _move_slider(page, cell, handle, label: str, report: NotebookReport, mouse=False) -> None:
    handle.scroll_into_view_if_needed()
    # to the middle of the view: at its top edge a sticky toolbar (Notebook 7's) would take
    # the mouse press meant for the handle
    handle.evaluate("e => e.scrollIntoView({block: 'center', inline: 'nearest'})")
    if not handle.is_visible():
        report.problems.append(f"{label}: its slider is not visible")
        return
    readout = handle.locator(
        "xpath=ancestor::*[contains(concat(' ', normalize-space(@class), ' '), "
        "' widget-slider ')][1]//*[contains(@class, 'widget-readout')]"
    )

    def value():
        if readout.count() and readout.first.is_visible():
            return readout.first.inner_text().strip()
        return handle.get_attribute("aria-valuetext") or handle.get_attribute("aria-valuenow")

    shown = figure(page, cell)
    if not shown:
        report.problems.append(f"{label}: the explorer shows no figure (no img or canvas)")
        return
    before = value()
    at_max = handle.get_attribute("aria-valuenow") == handle.get_attribute("aria-valuemax")
    key = "ArrowLeft" if at_max else "ArrowRight"
    if mouse:
        key = "a mouse drag"
        after = None
        hits = []
        for _ in range(4):  # a drag that lands while the page still settles is tried again
            page.wait_for_timeout(300)
            handle.evaluate("e => e.scrollIntoView({block: 'center', inline: 'nearest'})")
            box = _steady_box(page, handle)
            if box is None:
                hits.append("no box")
                continue
            x, y = box["x"] + box["width"] / 2, box["y"] + box["height"] / 2
            hit = page.evaluate(_HIT_JS, [x, y])
            hits.append(hit)
            if hit != "handle":  # something else (a toolbar, a tooltip) is on top of it
                continue
            page.mouse.move(x, y)
            page.wait_for_timeout(100)
            page.mouse.down()
            page.wait_for_timeout(100)
            # in small steps with time between them, so that a loaded page sees every move
            page.mouse.move(x + (-30 if at_max else 30), y, steps=15)
            page.wait_for_timeout(100)
            page.mouse.up()
            after = until(page, lambda: (v := value()) != before and v, REDRAW_TIMEOUT / 3)
            if after:
                break
    else:
        handle.focus()
        page.keyboard.press(key)
        after = until(page, lambda: (v := value()) != before and v, REDRAW_TIMEOUT)
    if not after:
        seen = f" (under the pointer: {', '.join(hits)})" if mouse else ""
        report.problems.append(f"{label}: {key} on its slider did not change the readout{seen}")
        return
    report.sliders_moved.append(f"{label}: {before} -> {after}")
    # stop waiting early when the callback raised: its traceback is reported afterwards
    raised = cell.locator(_STDERR)
    redrawn = until(page, lambda: raised.count() or figure(page, cell) != shown, REDRAW_TIMEOUT)
    if not redrawn:
        report.problems.append(
            f"{label}: the slider moved ({before} -> {after}) but the figure was not "
            f"redrawn within {REDRAW_TIMEOUT:.0f} s"
        )


def screenshot(page, path: Path) -> None:
    """A screenshot of the whole notebook: the viewport is made as tall as its content."""
    path.parent.mkdir(parents=True, exist_ok=True)
    height = page.evaluate(
        """() => {
          const p = document.querySelector('.jp-NotebookPanel .jp-WindowedPanel-outer')
                 || document.querySelector('.jp-NotebookPanel .jp-Notebook');
          const chrome = window.innerHeight - (p ? p.clientHeight : 0);
          return Math.ceil((p ? p.scrollHeight : window.innerHeight) + chrome + 20);
        }"""
    )
    width = page.viewport_size["width"] if page.viewport_size else 1280
    page.set_viewport_size({"width": width, "height": max(600, min(int(height), 16000))})
    page.wait_for_timeout(300)
    page.screenshot(path=str(path))


def check_notebook(page, server: LabServer, rel_path: str, shot: Path | None) -> NotebookReport:
    """Open ``rel_path`` (a stripped copy under the server root), Run All and check it.

    Every problem found is listed in the returned report (the caller fails on any);
    ``shot`` receives a screenshot after Run All and again after the sliders moved.
    """
    nb = json.loads((server.root / rel_path).read_text(encoding="utf-8"))
    report = NotebookReport(rel_path, has_explorer(nb))
    try:
        return _check(page, server, rel_path, shot, nb, report)
    finally:
        _record(report)


def _check(page, server, rel_path, shot, nb, report) -> NotebookReport:
    t0 = time.monotonic()
    open_notebook(page, server, rel_path, len(nb["cells"]))
    report.timings["open"] = time.monotonic() - t0
    t1 = time.monotonic()
    cells = run_all(page, nb, RUN_TIMEOUT)
    report.timings["run_all"] = time.monotonic() - t1
    if report.explorer:
        # widget views render after the kernel's reply: give them a bounded moment
        until(page, lambda: page.locator(".jp-Cell-outputArea .noUi-handle").count(), 10)
        cells = page.evaluate(_CELLS_JS)
    report.problems += output_problems(nb, cells)
    if shot is not None:
        screenshot(page, shot)
    if not report.explorer:
        return report
    t2 = time.monotonic()
    if not any(c["handles"] for c in cells):
        if not report.problems:
            report.problems.append(
                "the notebook imports ipywidgets or course_lib.widgets, "
                "but no slider (.noUi-handle) rendered"
            )
        return report
    move_sliders(page, nb, report)
    # a callback that raised shows its traceback in the explorer's output
    report.problems += [
        p for p in output_problems(nb, page.evaluate(_CELLS_JS)) if p not in report.problems
    ]
    report.timings["sliders"] = time.monotonic() - t2
    if shot is not None:
        screenshot(page, shot)
    return report


def _record(report: NotebookReport) -> None:
    parts = ", ".join(f"{k} {v:.1f}" for k, v in report.timings.items())
    TIMINGS.append((f"{report.name} ({parts})", sum(report.timings.values())))


def stage(source: Path, root: Path, rel_path: str) -> str:
    """Write a stripped copy of ``source`` to ``root/rel_path``, beside copies of the other
    files of its folder (so relative paths work); return ``rel_path``."""
    dest = root / rel_path
    dest.parent.mkdir(parents=True, exist_ok=True)
    for other in source.parent.iterdir():
        if other.suffix == ".ipynb" or other.name in (".ipynb_checkpoints", "__pycache__"):
            continue
        if other.is_dir():
            shutil.copytree(other, dest.parent / other.name, dirs_exist_ok=True)
        else:
            shutil.copy2(other, dest.parent / other.name)
    nb = json.loads(source.read_text(encoding="utf-8"))
    dest.write_text(json.dumps(stripped(nb), indent=1), encoding="utf-8")
    return rel_path


def format_problems(report: NotebookReport) -> str:
    lines = [f"{report.name}: {len(report.problems)} problem(s) a student would see:"]
    lines += [f"  - {p}" for p in report.problems]
    return "\n".join(lines)


# ---------------------------------------------------------------- outside pytest
class Session:
    """JupyterLab, Chromium and Playwright for a script (the browser benchmarks), stopped
    by their process groups on exit, as the fixtures in ``conftest.py`` do::

        with Session() as s:
            page = s.new_page()
            ...
    """

    def __init__(self, executable: str | None = None, *, notebook7: bool = False) -> None:
        import tempfile

        self.executable = (
            executable or os.environ.get("COURSE_CHROMIUM") or shutil.which("chromium")
        )
        if self.executable is None:
            raise RuntimeError("Chromium not found on PATH (apt-get install -y chromium)")
        self.home = Path(tempfile.mkdtemp(prefix="course-browser-"))
        (self.home / "root").mkdir()
        self.notebook7 = notebook7
        self.server: LabServer | None = None
        self.chromium: Chromium | None = None
        self._pw = None
        self._browser = None

    def __enter__(self) -> Session:
        from playwright.sync_api import sync_playwright

        try:
            self.server = start_lab(self.home, self.home / "root", notebook7=self.notebook7)
            self.chromium = start_chromium(self.executable, self.home)
            self._pw = sync_playwright().start()
            self._browser = self._pw.chromium.connect_over_cdp(self.chromium.cdp_url)
        except BaseException:
            self.__exit__(None, None, None)
            raise
        return self

    def new_page(self, width: int = 1280, height: int = 1000):
        context = self._browser.new_context(viewport={"width": width, "height": height})
        page = context.new_page()
        page.set_default_timeout(30_000)
        return page

    def __exit__(self, *exc) -> None:
        try:
            if self._browser is not None:
                self._browser.close()
            if self._pw is not None:
                self._pw.stop()
        finally:
            if self.chromium is not None:
                stop_group(self.chromium.proc, grace=5)
            if self.server is not None:
                stop_group(self.server.proc)
            kill_leftovers(str(self.home))
            if os.environ.get("COURSE_BROWSER_KEEP_TMP") != "1":
                shutil.rmtree(self.home, ignore_errors=True)
