"""Shared timing helpers for the benchmark scripts (not part of course_lib)."""

from __future__ import annotations

import time
import tracemalloc
from collections.abc import Callable
from dataclasses import dataclass


def median_time(fn: Callable[[], object], *, repeat: int = 7, min_time: float = 0.0) -> float:
    """Median wall time of ``fn()`` in seconds over ``repeat`` runs (after one warm-up)."""
    fn()
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
        if min_time and sum(times) > min_time and len(times) >= 3:
            break
    times.sort()
    return times[len(times) // 2]


def paired_ratio(
    fn: Callable[[], object], baseline: Callable[[], object], *, repeat: int = 15
) -> tuple[float, float, float]:
    """Time ``fn`` and ``baseline`` alternately, ``repeat`` pairs (after one warm-up each).

    Returns the median time of each and the median of the per-pair ratios ``fn / baseline``:
    a pair runs within milliseconds, so a busy machine slows both of it alike, and the ratio
    holds where two separate medians drift apart.
    """
    fn()
    baseline()
    mine, theirs, ratios = [], [], []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        t1 = time.perf_counter()
        baseline()
        t2 = time.perf_counter()
        mine.append(t1 - t0)
        theirs.append(t2 - t1)
        ratios.append((t1 - t0) / (t2 - t1))
    for xs in (mine, theirs, ratios):
        xs.sort()
    mid = repeat // 2
    return mine[mid], theirs[mid], ratios[mid]


def peak_memory(fn: Callable[[], object]) -> tuple[object, int]:
    """Run ``fn`` once under tracemalloc; return its result and the peak bytes allocated."""
    tracemalloc.start()
    try:
        out = fn()
        _, peak = tracemalloc.get_traced_memory()
    finally:
        tracemalloc.stop()
    return out, peak


@dataclass
class Row:
    """One line of the benchmark table."""

    workload: str
    median_s: float
    baseline: str = ""
    baseline_s: float | None = None
    note: str = ""

    @property
    def ratio(self) -> str:
        if self.baseline_s is None:
            return ""
        return f"{self.baseline_s / self.median_s:,.1f}x"


def print_table(title: str, rows: list[Row]) -> None:
    """Print rows as a Markdown table (medians in milliseconds)."""
    print(f"\n### {title}\n")
    print("| workload | median (ms) | baseline | baseline (ms) | speed-up | note |")
    print("| --- | ---: | --- | ---: | ---: | --- |")
    for r in rows:
        b = "" if r.baseline_s is None else f"{r.baseline_s * 1e3:,.2f}"
        cells = [r.workload, f"{r.median_s * 1e3:,.2f}", r.baseline, b, r.ratio, r.note]
        print("| " + " | ".join(cells) + " |")
