"""Explorers in the browser: key press to painted figure in Chromium, and the kernel's time.

A notebook made here shows every explorer (built with the notebooks' defaults, so at the
notebooks' grid), each after a *floor* of its own: a trivial explorer on the same
``Explorer`` base whose callback moves one small dot on a blank figure of the largest
explorers' pixel size, so it sends a nearly blank image of the same size through the same
widget path. JupyterLab and headless Chromium are started by the browser tests' harness
(``tests/browser``), in a viewport tall enough to show an explorer and its floor together.

For each measured slider the slider's handle and its floor's are focused in turn and
ArrowRight (ArrowLeft at the maximum) pressed, ``CHANGES`` times each, one change at a
time, alternating: this machine's speed drifts by tens of per cent within minutes, so each
explorer is judged against a floor measured under the same conditions (the floor row pools
every floor's changes). In the page, a capturing
``keydown`` listener notes the time of the key press; a ``MutationObserver`` on the cell's
output sees the new figure arrive, waits for it to decode and for two animation frames
(the second runs after the frame that shows it was painted) and notes the time again. In
the kernel every ``update`` of the explorer is timed (``perf_counter``, the whole update:
computation, drawing, image encoding and handing the image to the widget), with the CPU
time of the kernel's main thread in it (``thread_time``) and the time in it that the thread
was ready to run but waited for a core (on two cores shared with Chromium and the server,
the wall time is about the sum of the two), and written to a log file beside the notebook.
p50 and p90 of both, per slider, and of its floor's changes.

    python benchmarks/run.py widgets_browser
    python benchmarks/bench_widgets_browser.py [CHANGES] [--own-core]

With ``--own-core`` the kernel runs on a core of its own and everything else (JupyterLab's
server, Chromium, Playwright, this script) on the others, as on a JupyterHub, where the
kernel runs on a server and the browser on the student's machine. Without it the kernel
shares this machine's cores with a browser that paints in software; the phase table then
shows how much of each update the kernel spent waiting for a core. Under ``run.py``,
``COURSE_BENCH_OWN_CORE=1`` does the same (and ``COURSE_BENCH_CHANGES`` sets ``CHANGES``).

Bounds (issue 13): every explorer's p90 paint time at most ``FLOOR_MARGIN_S`` above its
floor's p90, and at most ``KERNEL_GOAL_S`` in the kernel per change (p50). The table also
gives the floor's own kernel time: what sending a blank figure costs at that moment.
"""

from __future__ import annotations

import json
import os
import sys
from pathlib import Path

import numpy as np
from _timing import Row

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent / "tests" / "browser"))

import browser_harness as bh  # noqa: E402

CHANGES = 24
FLOOR_MARGIN_S = 0.050
KERNEL_GOAL_S = 0.030
LOG = "bench_kernel.jsonl"
PID = "bench_kernel.pid"
PHASES = ("compute", "draw", "encode")
#: what the log gives of each update besides its wall time ``"s"``
MEASURES = ("cpu", "wait", *PHASES)

_SETUP = f"""\
import json, os, time
import ipywidgets as W
import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from course_lib import widgets

LOG = open({LOG!r}, "a", buffering=1)
with open({PID!r}, "w") as f:
    f.write(str(os.getpid()))


def waited():
    # seconds this thread has spent ready to run, waiting for a core (Linux)
    try:
        with open("/proc/thread-self/schedstat") as f:
            return int(f.read().split()[1]) / 1e9
    except (OSError, IndexError, ValueError):
        return float("nan")


def timed(w, name):
    update = w.update
    phases = {{}}

    def clocked(phase, f):
        def run(*args, **kwargs):
            t0 = time.perf_counter()
            try:
                return f(*args, **kwargs)
            finally:
                phases[phase] = phases.get(phase, 0.0) + time.perf_counter() - t0

        return run

    w._compute = clocked("compute", w._compute)
    w.draw = clocked("draw", w.draw)
    w.encoded = clocked("encode", w.encoded)

    def timed_update(*args, **kwargs):
        phases.clear()
        t0, c0, w0 = time.perf_counter(), time.thread_time(), waited()
        update(*args, **kwargs)
        rec = {{"name": name, "s": time.perf_counter() - t0, "cpu": time.thread_time() - c0,
                "wait": waited() - w0, **phases}}
        LOG.write(json.dumps(rec) + "\\n")

    w.update = timed_update
    return w


class Floor(widgets.Explorer):
    def __init__(self):
        fig = Figure(figsize=(10.5, 4.6), dpi=widgets.DPI)
        FigureCanvasAgg(fig)
        ax = fig.add_axes((0, 0, 1, 1))
        ax.set_axis_off()
        ax.set(xlim=(0, 100), ylim=(0, 1))
        (self.dot,) = ax.plot([50], [0.5], ".", color="0.5")
        slider = W.FloatSlider(value=50, min=0, max=100, step=1, description="floor",
                               continuous_update=False)
        super().__init__({{"floor": slider}}, fig, dynamic=[self.dot])
        self.update()

    def _compute(self):
        self.dot.set_data([self.value("floor")], [0.5])
        return "floor"
"""

#: (cell name, builder expression, slider description, label in the table)
EXPLORERS = [
    ("floor", "Floor()", "floor", "floor (blank image, same size)"),
    ("arm", "widgets.arm_explorer()", "alpha (deg)", "arm (01): alpha"),
    ("cspace", "widgets.cspace_explorer()", "radius", "C-space (02): radius"),
    ("cspace_pose", "widgets.cspace_explorer()", "pose alpha (deg)", "C-space (02): pose alpha"),
    ("field", "widgets.field_explorer()", "eta", "field (03): eta"),
    ("descent", "widgets.descent_explorer()", "start x", "descent (04): start x"),
    ("wavefront", "widgets.wavefront_explorer()", "goal x", "wave-front (06): goal x"),
    ("roadmap_k", "widgets.roadmap_explorer()", "neighbours k", "roadmap (08): k"),
    ("roadmap_samples", "widgets.roadmap_explorer()", "samples", "roadmap (08): samples"),
    (
        "roadmap_radius",
        "widgets.roadmap_explorer(radius_deg=20)",
        "radius (deg)",
        "roadmap (08): radius",
    ),
]

#: sliders walked to and fro between two values instead of from end to end: above 45 degrees
#: a radius step changes no edge of the default roadmap (its 10 neighbours are nearer), so
#: the figure would not change and no paint could be timed
BOUNCE = {"radius (deg)": (20, 40)}

# In the page: watch cell ``index``, timing each key press made while it is the active cell
# (``window.__benchActive``) to the next figure painted in it.
_WATCH_JS = """([index]) => {
  const cell = document.querySelectorAll('.jp-NotebookPanel .jp-Notebook .jp-Cell')[index];
  const area = cell.querySelector('.jp-Cell-outputArea');
  window.__benches = window.__benches || {};
  const old = window.__benches[index];
  if (old && old.observer) old.observer.disconnect();
  const rec = {t0: null, times: [], last: null, observer: null};
  window.__benches[index] = rec;
  if (!window.__benchKeys) {
    window.__benchKeys = true;
    document.addEventListener('keydown', () => {
      const active = window.__benches[window.__benchActive];
      if (active) active.t0 = performance.now();
    }, true);
  }
  const figure = () => {
    const imgs = [...area.querySelectorAll('img')].filter(e => !e.closest('.widget-slider'));
    return imgs.length ? imgs[imgs.length - 1] : null;
  };
  const first = figure();
  rec.last = first ? first.src : null;
  const check = () => {
    const img = figure();
    if (!img || img.src === rec.last) return;
    rec.last = img.src;
    if (rec.t0 === null) return;
    const t0 = rec.t0;
    rec.t0 = null;
    const done = () => requestAnimationFrame(() => requestAnimationFrame(
      () => rec.times.push(performance.now() - t0)));
    img.decode().then(done, done);
  };
  rec.observer = new MutationObserver(check);
  rec.observer.observe(area, {subtree: true, childList: true, attributes: true,
                              attributeFilter: ['src']});
  return rec.last !== null;
}"""


# In the page: resolves true once change ``n`` of cell ``index`` has been painted, false
# after ``ms``.
_WAIT_JS = """([index, n, ms]) => new Promise(resolve => {
  const rec = window.__benches[index];
  const start = performance.now();
  const tick = () => {
    if (rec.times.length > n) resolve(true);
    else if (performance.now() - start > ms) resolve(false);
    else setTimeout(tick, 10);
  };
  tick();
})"""


def _cells() -> list[tuple[str, str, str, str]]:
    """The notebook's explorer cells, in order: each explorer after a floor of its own
    (``floor:<name>``), so the two are on the screen together and measured alternately."""
    floor = EXPLORERS[0]
    out = []
    for name, build, description, label in EXPLORERS[1:]:
        out.append((f"floor:{name}", floor[1], floor[2], floor[3]))
        out.append((name, build, description, label))
    return out


def _notebook() -> dict:
    cells = [{"cell_type": "code", "source": _SETUP, "metadata": {}, "outputs": []}]
    for name, build, _, _ in _cells():
        src = f"timed({build}, {name!r})"
        cells.append({"cell_type": "code", "source": src, "metadata": {}, "outputs": []})
    for c in cells:
        c["execution_count"] = None
    return {
        "cells": cells,
        "metadata": {"kernelspec": dict(bh.KERNELSPEC)},
        "nbformat": 4,
        "nbformat_minor": 5,
    }


def _handle(page, index: int, description: str):
    cell = page.locator(".jp-NotebookPanel .jp-Notebook .jp-Cell").nth(index)
    slider = cell.locator(".widget-slider").filter(
        has=page.locator(".widget-label", has_text=description)
    )
    labels = [t.strip() for t in slider.locator(".widget-label").all_inner_texts()]
    k = labels.index(description)
    return slider.nth(k).locator(".noUi-handle").element_handle()


def _press(page, index: int, handle, description: str = "") -> bool:
    """One change of the slider ``handle`` in cell ``index``; False if no figure came."""
    page.evaluate("(i) => { window.__benchActive = i; }", index)
    handle.focus()
    n = page.evaluate("(i) => window.__benches[i].times.length", index)
    page.keyboard.press(_direction(handle, description))
    # wait inside the page (no round trip to it every few ms: the waiting must not load
    # the two cores that the kernel, the server and the browser share)
    ok = page.evaluate(_WAIT_JS, [index, n, 15000])
    if not ok:
        page.evaluate("(i) => { window.__benches[i].t0 = null; }", index)
    page.wait_for_timeout(60)  # let the kernel finish the change before the next
    return ok


_LEFT: set[str] = set()  # the bouncing sliders now walking down


def _direction(handle, description: str) -> str:
    """The key that changes the slider ``handle``: right, but left at its maximum, and for
    a slider of :data:`BOUNCE` to and fro between its two values."""
    value = float(handle.get_attribute("aria-valuenow"))
    low, high = BOUNCE.get(description, (float(handle.get_attribute("aria-valuemin")),
                                   float(handle.get_attribute("aria-valuemax"))))  # fmt: skip
    if value >= high:
        _LEFT.add(description)
    elif value <= low:
        _LEFT.discard(description)
    return "ArrowLeft" if description in _LEFT else "ArrowRight"


def _measure(
    page, explorer: tuple[int, str], floor: tuple[int, str], changes: int
) -> tuple[list[float], int, list[float]]:
    """``changes`` changes of an explorer's slider and as many of its floor's, alternating
    (the machine's speed drifts within minutes: alternating gives each explorer a floor
    measured under the same conditions); each given as ``(cell index, slider description)``.
    The explorer's paint times (s), how many of its changes brought no figure, and the
    floor's paint times."""
    cells = [(i, d, _handle(page, i, d)) for i, d in (floor, explorer)]
    for i, _, handle in cells:
        handle.scroll_into_view_if_needed()
        if not page.evaluate(_WATCH_JS, [i]):
            raise RuntimeError(f"cell {i}: no figure to watch")
    missed = 0
    for _ in range(changes):
        for i, description, handle in cells:
            if not _press(page, i, handle, description) and i == explorer[0]:
                missed += 1
    times = page.evaluate("() => Object.fromEntries(Object.entries(window.__benches)"
                          ".map(([k, r]) => [k, r.times]))")  # fmt: skip
    paint, floor_paint = ([t / 1e3 for t in times[str(i)]] for i in (explorer[0], floor[0]))
    return paint, missed, floor_paint


def _kernel_times(path: Path, name: str, start: int = 0) -> dict[str, list[float]]:
    """The kernel's times of explorer ``name``'s updates, from the ``start``-th on: of the
    whole update (``"s"``), its CPU time on the kernel's main thread (``"cpu"``), the time
    that thread waited, ready to run, for a core (``"wait"``; NaN where the system does not
    say) and each phase (``"compute"``, ``"draw"``, ``"encode"``; what is left is sending
    the image)."""
    out: dict[str, list[float]] = {key: [] for key in ("s", *MEASURES)}
    if path.exists():
        records = [json.loads(line) for line in path.read_text().splitlines()]
        for rec in [r for r in records if r["name"] == name][start:]:
            for key, times in out.items():
                times.append(rec.get(key, float("nan") if key == "wait" else 0.0))
    return out


def _descendants(root: int) -> list[int]:
    """``root`` and every process under it (Linux ``/proc``)."""
    children: dict[int, list[int]] = {}
    for stat in Path("/proc").glob("[0-9]*/stat"):
        try:
            fields = stat.read_text().rsplit(")", 1)[1].split()
        except (OSError, IndexError):
            continue  # gone meanwhile
        children.setdefault(int(fields[1]), []).append(int(stat.parent.name))
    out, todo = [], [root]
    while todo:
        pid = todo.pop()
        out.append(pid)
        todo.extend(children.get(pid, []))
    return out


def _pin(pids: list[int], cpus: set[int]) -> None:
    """Every thread of ``pids`` onto ``cpus`` (threads and processes started later inherit
    it from the thread that starts them)."""
    for pid in pids:
        for task in Path(f"/proc/{pid}/task").glob("*"):
            try:
                os.sched_setaffinity(int(task.name), cpus)
            except OSError:
                pass  # a thread that ended meanwhile


def own_core(kernel: int) -> str:
    """Give the kernel a core of its own, as on a JupyterHub (the kernel on a server, the
    browser on the student's machine): the kernel's process on the last core this process
    may use, everything else this benchmark started (server, Chromium, Playwright, itself)
    on the others. Returns a sentence saying what was done."""
    cpus = sorted(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else []
    if len(cpus) < 2:
        return "not pinned: one core only"
    kernel_tree = set(_descendants(kernel))
    _pin([p for p in _descendants(os.getpid()) if p not in kernel_tree], set(cpus[:-1]))
    _pin(sorted(kernel_tree), {cpus[-1]})
    return f"the kernel on core {cpus[-1]}, the browser, server and harness on {cpus[:-1]}"


def measure(changes: int = CHANGES, *, pin: bool = False) -> list[dict]:
    """One run: per explorer its paint and kernel times (seconds) and those of its floor,
    measured alternately; first a row of all the floors' changes together. ``pin``: the
    kernel on a core of its own (:func:`own_core`)."""
    results = []
    with bh.Session() as s:
        rel = "bench/widgets_bench.ipynb"
        nb = _notebook()
        dest = s.server.root / rel
        dest.parent.mkdir(parents=True)
        dest.write_text(json.dumps(nb))
        # tall enough to show an explorer and its floor together
        page = s.new_page(height=1600)
        bh.open_notebook(page, s.server, rel, len(nb["cells"]))
        cells = bh.run_all(page, nb, bh.RUN_TIMEOUT)
        problems = bh.output_problems(nb, cells)
        if problems:
            raise RuntimeError("\n".join(problems))
        log = dest.parent / LOG
        if pin:
            print(own_core(int((dest.parent / PID).read_text())))
        page.wait_for_timeout(1000)
        layout = _cells()
        for k in range(1, len(layout), 2):
            name, _, description, label = layout[k]
            floor_name, _, floor_description, _ = layout[k - 1]
            page.locator(".jp-NotebookPanel .jp-Notebook .jp-Cell").nth(k).evaluate(
                "e => e.scrollIntoView({block: 'start'})"
            )  # the floor's cell at the top, the explorer's under it
            before = {n: len(_kernel_times(log, n)["s"]) for n in (name, floor_name)}
            paint, missed, floor_paint = _measure(
                page, (k + 1, description), (k, floor_description), changes
            )
            page.wait_for_timeout(300)
            times = _kernel_times(log, name, before[name])
            floor_times = _kernel_times(log, floor_name, before[floor_name])
            results.append(
                {
                    "name": name,
                    "label": label,
                    "paint": paint,
                    "kernel": times.pop("s"),
                    "phases": times,
                    "missed": missed,
                    "floor_paint": floor_paint,
                    "floor_kernel": floor_times.pop("s"),
                    "floor_phases": floor_times,
                }
            )
        s.server.shutdown_kernels()
    floor = {
        "name": "floor",
        "label": EXPLORERS[0][3],
        "paint": [t for r in results for t in r["floor_paint"]],
        "kernel": [t for r in results for t in r["floor_kernel"]],
        "phases": {p: [t for r in results for t in r["floor_phases"][p]] for p in MEASURES},
        "missed": 0,
    }
    return [floor, *results]


def _p(xs: list[float], q: float) -> float:
    return float(np.percentile(xs, q)) if xs else float("nan")


def table(results: list[dict]) -> str:
    """The bounds' table: each explorer's paint p90 against its own floor's (measured
    alternately with it), and its kernel time; the floor row pools every floor's changes."""
    lines = [
        "| explorer: slider | n | paint p50 / p90 (ms) | its floor's p90 (ms) "
        "| p90 above floor (ms) | kernel p50 / p90 (ms) | its floor's kernel p50 (ms) "
        "| verdict |",
        "| --- | ---: | ---: | ---: | ---: | ---: | ---: | --- |",
    ]
    for r in results:
        p50, p90 = _p(r["paint"], 50), _p(r["paint"], 90)
        k50, k90 = _p(r["kernel"], 50), _p(r["kernel"], 90)
        is_floor = r["name"] == "floor"
        f90 = p90 if is_floor else _p(r["floor_paint"], 90)
        fk50 = k50 if is_floor else _p(r["floor_kernel"], 50)
        above = p90 - f90
        ok = is_floor or (above <= FLOOR_MARGIN_S and k50 <= KERNEL_GOAL_S)
        miss = f", {r['missed']} missed" if r["missed"] else ""
        lines.append(
            f"| {r['label']} | {len(r['paint'])}{miss} | {p50 * 1e3:.0f} / {p90 * 1e3:.0f} "
            f"| {f90 * 1e3:.0f} | {above * 1e3:+.0f} | {k50 * 1e3:.1f} / {k90 * 1e3:.1f} "
            f"| {fk50 * 1e3:.1f} | {'' if is_floor else ('ok' if ok else 'SLOW')} |"
        )
    return "\n".join(lines)


def phase_table(results: list[dict]) -> str:
    """Where the kernel's time goes: p50 of each phase of an update, of the whole, and of
    the kernel's main thread's CPU time in it (``thread_time``: the update's own work) and of
    the time in it that the thread was ready to run but waited for a core that Chromium or
    the server held (the run-queue delay of ``/proc/thread-self/schedstat``). The image
    itself goes out on the kernel's IOPub thread, not counted here."""
    lines = [
        "| explorer: slider | compute | draw | encode | the rest (status, send) | kernel "
        "| of which on the CPU | of which waiting for a core |",
        "| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: |",
    ]
    for r in results:
        parts = [_p(r["phases"][p], 50) * 1e3 for p in PHASES]
        rest = [k - sum(v) for k, v in zip(r["kernel"], zip(*(r["phases"][p] for p in PHASES)))]
        cells = " | ".join(f"{x:.1f}" for x in parts)
        lines.append(
            f"| {r['label']} | {cells} | {_p(rest, 50) * 1e3:.1f} "
            f"| {_p(r['kernel'], 50) * 1e3:.1f} | {_p(r['phases']['cpu'], 50) * 1e3:.1f} "
            f"| {_p(r['phases']['wait'], 50) * 1e3:.1f} |"
        )
    return "\n".join(lines)


def run() -> tuple[str, list[Row]]:
    pin = os.environ.get("COURSE_BENCH_OWN_CORE", "") not in ("", "0")
    title = "Explorers in Chromium: key press to painted figure (p50), floor in the same run"
    title += ", the kernel on a core of its own" if pin else ", all on shared cores"
    try:
        results = measure(int(os.environ.get("COURSE_BENCH_CHANGES", CHANGES)), pin=pin)
    except (RuntimeError, ImportError) as exc:
        return f"{title}: not run ({exc})", []
    print(table(results))
    print()
    print(phase_table(results))
    rows = []
    for r in results:
        f = r if r["name"] == "floor" else {"paint": r["floor_paint"]}
        rows.append(
            Row(
                r["label"],
                _p(r["paint"], 50),
                "its floor",
                _p(f["paint"], 50),
                f"p90 {_p(r['paint'], 90) * 1e3:.0f} ms "
                f"(its floor {_p(f['paint'], 90) * 1e3:.0f}); "
                f"kernel p50 {_p(r['kernel'], 50) * 1e3:.1f} ms",
            )
        )
    return title, rows


if __name__ == "__main__":
    args = [a for a in sys.argv[1:] if a != "--own-core"]
    n = int(args[0]) if args else CHANGES
    res = measure(n, pin="--own-core" in sys.argv[1:])
    print(table(res))
    print()
    print(phase_table(res))
