"""The browser benchmark's ``--own-core`` set-up: which processes it finds and where it puts
them (Linux, two cores or more)."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "benchmarks"))

import bench_widgets_browser as bench  # noqa: E402

pytestmark = pytest.mark.skipif(
    not hasattr(os, "sched_setaffinity") or len(os.sched_getaffinity(0)) < 2,
    reason="needs Linux CPU affinity and two cores",
)

# a child that starts a grandchild, both sleeping until killed
_TREE = (
    "import subprocess, sys, time; subprocess.Popen([sys.executable, '-c', "
    "'import time; time.sleep(60)']); time.sleep(60)"
)


def _tree() -> subprocess.Popen:
    child = subprocess.Popen([sys.executable, "-c", _TREE])
    for _ in range(1000):  # until the grandchild exists (20 s at most)
        if len(bench._descendants(child.pid)) == 2:
            return child
        time.sleep(0.02)
    _kill(child)
    pytest.fail("the grandchild did not start")


def _kill(root: subprocess.Popen) -> None:
    for pid in bench._descendants(root.pid)[1:]:
        try:
            os.kill(pid, signal.SIGKILL)
        except ProcessLookupError:
            pass
    root.kill()
    root.wait()


def test_descendants_are_the_process_and_everything_under_it():
    child = _tree()
    try:
        mine = bench._descendants(os.getpid())
        theirs = bench._descendants(child.pid)
        assert theirs[0] == child.pid and len(theirs) == 2
        assert set(theirs) <= set(mine) and os.getpid() in mine
        assert os.getppid() not in mine
    finally:
        _kill(child)


def _affinities() -> dict[int, set[int]]:
    """The CPU affinity of every thread of this process and of everything under it (the
    browser tests' server and Chromium may still be running)."""
    out = {}
    for pid in bench._descendants(os.getpid()):
        for task in Path(f"/proc/{pid}/task").glob("*"):
            try:
                out[int(task.name)] = os.sched_getaffinity(int(task.name))
            except OSError:
                pass
    return out


def test_own_core_puts_the_kernel_tree_alone_on_the_last_core():
    before = _affinities()
    cpus = sorted(os.sched_getaffinity(0))
    kernel, other = _tree(), subprocess.Popen([sys.executable, "-c", "import time; time.sleep(60)"])
    try:
        said = bench.own_core(kernel.pid)
        assert str(cpus[-1]) in said
        for pid in bench._descendants(kernel.pid):
            assert os.sched_getaffinity(pid) == {cpus[-1]}
        assert os.sched_getaffinity(other.pid) == set(cpus[:-1])
        assert os.sched_getaffinity(0) == set(cpus[:-1])
    finally:
        for tid, cpus_before in before.items():  # every thread as it was
            try:
                os.sched_setaffinity(tid, cpus_before)
            except OSError:
                pass  # ended meanwhile
        for p in (kernel, other):
            _kill(p)
