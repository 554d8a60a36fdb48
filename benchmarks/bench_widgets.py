"""Explorers: latency of one control change, recompute plus redraw, headless (Agg).

Each row sets one control of an explorer built with its defaults (the scenario's default
resolution) to a new value; that runs the explorer's update: the library call, the artist
updates and the full redraw of the figure to the JPEG that the notebook shows (which
includes ``fig.canvas.draw()``). Slider values are never repeated, and before a toggle's
change the scenarios module's field cache is cleared, so no cache answers for the control
that changed. (A field that does not depend on it, as for a new start, comes from the cache,
as it does in the notebook.) The goal is under 150 ms per change. The note gives the median
CPU time of a change too (the process's own, less inflated by a loaded machine).

``python benchmarks/bench_widgets.py roadmap`` times only the explorer named.

Baseline, measured in the same run: "new figure per change", building the whole explorer
(figure, artists, first computation and render) again, which is what an explorer that does
not keep its figure and artists pays on every change.
"""

from __future__ import annotations

import itertools
import os
import time

os.environ.setdefault("MPLBACKEND", "Agg")

import matplotlib  # noqa: E402

matplotlib.use("Agg")

import numpy as np  # noqa: E402
from _timing import Row, median_time  # noqa: E402

from course_lib import scenarios, widgets  # noqa: E402

GOAL_S = 0.150

# (explorer, control, what it recomputes, values to step through: none repeats)
CASES = [
    ("arm", "alpha_deg", "forward kinematics", np.arange(100.0, 160.0, 1.0)),
    ("arm", "x", "inverse kinematics, both elbows", np.arange(50.0, 70.0, 0.5)),
    ("cspace", "radius", "C-space rebuild", np.arange(5.0, 15.0, 0.5)),
    ("cspace", "alpha_deg", "pose only", np.arange(100.0, 160.0, 1.0)),
    ("field", "eta", "field grid, surface and contours", None),
    ("field", "aggregate", "field grid (max <-> sum)", ["sum", "max"]),
    ("descent", "start_x", "descent from a new start", np.arange(15.0, 25.0, 0.5)),
    ("descent", "zeta", "new field and descent", None),
    ("wavefront", "goal_x", "wave and path to a new goal", np.arange(45.0, 75.0, 1.5)),
    ("wavefront", "start_x", "path from a new start", np.arange(15.0, 25.0, 0.5)),
    ("roadmap", "samples", "new nodes, edges tested, query", range(210, 600, 10)),
    ("roadmap", "k", "neighbours: edges and query", range(1, 21)),
    ("roadmap", "radius_deg", "radius: edges and query", range(65, 181, 5)),
]

BUILDERS = {
    "arm": widgets.arm_explorer,
    "cspace": widgets.cspace_explorer,
    "field": widgets.field_explorer,
    "descent": widgets.descent_explorer,
    "wavefront": widgets.wavefront_explorer,
    "roadmap": widgets.roadmap_explorer,
}


def _values(w: widgets.Explorer, name: str, values) -> list:
    """Values to step through, each different from the one before (also when cycling)."""
    control = w.controls[name]
    if values is None:  # a gain slider: steps around its default value
        v0 = control.value
        values = [v0 * (1.0 + 0.02 * k) for k in range(1, 40)]
    values = list(values)
    if len(values) == 2:  # a toggle: alternate, starting with the value not shown
        return values if values[0] != control.value else values[::-1]
    return [v for v in values if v != control.value]


def _clear_field_cache() -> None:
    clear = getattr(getattr(scenarios, "_field", None), "cache_clear", None)
    if clear is not None:
        clear()


def _wall_and_cpu(fn, *, repeat: int) -> tuple[float, float]:
    """Median wall time and median CPU time of this process for ``fn()``, seconds, over
    ``repeat`` runs after one warm-up (the CPU time is what a loaded machine inflates
    least: the wall time also counts the waits for a core)."""
    fn()
    wall, cpu = [], []
    for _ in range(repeat):
        w0, c0 = time.perf_counter(), time.process_time()
        fn()
        wall.append(time.perf_counter() - w0)
        cpu.append(time.process_time() - c0)
    return sorted(wall)[repeat // 2], sorted(cpu)[repeat // 2]


def run(only: str = "") -> tuple[str, list[Row]]:
    """Time every case, or only those of the explorer named ``only``."""
    rows = []
    for explorer, name, what, values in CASES:
        if only and explorer != only:
            continue
        w = BUILDERS[explorer]()
        seq = itertools.cycle(_values(w, name, values))

        toggle = values is not None and len(values) == 2

        def change(w=w, name=name, seq=seq, toggle=toggle) -> None:
            if toggle:
                _clear_field_cache()
            w.controls[name].value = next(seq)

        t, cpu = _wall_and_cpu(change, repeat=9)

        def full_redraw(w=w) -> None:
            w.invalidate(frame=True)
            w.render()

        full = median_time(full_redraw, repeat=5)
        base = median_time(BUILDERS[explorer], repeat=3)
        verdict = "ok" if t < GOAL_S else "SLOW"
        rows.append(
            Row(
                f"{explorer}: {name} ({what})",
                t,
                "new figure per change",
                base,
                f"{verdict} (goal < 150 ms); CPU {cpu * 1e3:.0f} ms a change; "
                f"a full redraw alone: {full * 1e3:.0f} ms; {w.message}",
            )
        )
    return "Explorers: one control change (recompute + redraw), default resolution", rows


if __name__ == "__main__":
    import sys

    from _timing import print_table

    print_table(*run(sys.argv[1] if len(sys.argv) > 1 else ""))
