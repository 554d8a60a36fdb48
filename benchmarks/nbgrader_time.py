"""A whole student (notebooks 01-08, model answers) under ``nbgrader autograde``: the checks
in the kernel (as before the grading worker) against the checks in the grading worker.

Both runs grade the same submission in the same course directory, one after the other, each
twice (the order alternated), and the table gives each run's wall time and the ratio of the
medians. The in-kernel run sets ``COURSE_CHECKS_WORKER=1`` in its kernel spec, which makes
strict checks run where they are called (what the kernel did before the worker); a
student's cell cannot set it, since the mode is read from the environment the kernel
started with.

Run: ``COURSE_NBGRADER=/path/to/bin/nbgrader python benchmarks/nbgrader_time.py``.
"""

from __future__ import annotations

import json
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import nbformat

ROOT = Path(__file__).resolve().parents[1]
NOTEBOOKS = sorted(p.stem for p in (ROOT / "notebooks").glob("0[1-8]_*.ipynb"))


def kernel(where: Path, worker: bool) -> Path:
    spec = where / "kernels" / "python3"
    spec.mkdir(parents=True)
    env = {"PYTHONPATH": str(ROOT), "MPLBACKEND": "Agg"}
    if not worker:
        env["COURSE_CHECKS_WORKER"] = "1"
    argv = [sys.executable, "-m", "ipykernel_launcher", "-f", "{connection_file}"]
    (spec / "kernel.json").write_text(
        json.dumps({"argv": argv, "display_name": "course", "language": "python", "env": env})
    )
    return where


def main() -> int:
    exe = os.environ.get("COURSE_NBGRADER")
    if not exe or not shutil.which(exe):
        print("set COURSE_NBGRADER to nbgrader's executable", file=sys.stderr)
        return 2
    base = Path(tempfile.mkdtemp(prefix="nbgrader-time-"))
    root = base / "course"
    for name in NOTEBOOKS:
        (root / "source" / name).mkdir(parents=True)
        shutil.copy(ROOT / "notebooks" / f"{name}.ipynb", root / "source" / name)
        sub = root / "submitted" / "model" / name
        sub.mkdir(parents=True)
        nb = nbformat.read(ROOT / "notebooks" / f"{name}.ipynb", as_version=4)
        nbformat.write(nb, sub / f"{name}.ipynb")  # the model answers, solution markers kept
    (root / "nbgrader_config.py").write_text(
        "c = get_config()\n"
        f"c.CourseDirectory.root = {str(root)!r}\n"
        "c.CourseDirectory.course_id = 'course'\n"
        "c.Execute.timeout = 600\n"
    )
    paths = {w: kernel(base / ("worker" if w else "kernel"), w) for w in (False, True)}
    env = {k: v for k, v in os.environ.items() if not k.startswith(("NBGRADER", "COURSE_CH"))}
    env["PATH"] = os.pathsep.join([str(Path(exe).parent), env.get("PATH", "")])
    env["MPLBACKEND"] = "Agg"

    def nbgrader(*args: str, worker: bool) -> float:
        start = time.perf_counter()
        run = subprocess.run(
            [exe, *args],
            cwd=root,
            env={**env, "JUPYTER_PATH": str(paths[worker])},
            capture_output=True,
            text=True,
        )
        took = time.perf_counter() - start
        if run.returncode != 0:
            print(run.stdout[-3000:], run.stderr[-3000:], file=sys.stderr)
            raise SystemExit(f"nbgrader {' '.join(args)} failed")
        return took

    nbgrader("generate_assignment", "*", "--force", worker=False)
    times: dict[bool, list[float]] = {False: [], True: []}
    for worker in (False, True, True, False):
        times[worker].append(nbgrader("autograde", "*", "--create", "--force", worker=worker))
    print(f"nbgrader autograde of notebooks 01-08 (model answers), {len(NOTEBOOKS)} assignments")
    for worker, label in ((False, "checks in the kernel"), (True, "checks in the worker")):
        print(f"  {label:22s} " + "  ".join(f"{t:6.1f} s" for t in times[worker]))
    ratio = statistics.median(times[True]) / statistics.median(times[False])
    print(f"  worker / kernel (medians): {ratio:.2f}x")
    shutil.rmtree(base, ignore_errors=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
