"""Run every benchmark and print one table per topic.

    python benchmarks/run.py            # everything
    python benchmarks/run.py cspace     # only modules whose name contains "cspace"

Each ``benchmarks/bench_*.py`` module has a ``run() -> (title, rows)`` function. Speed goals
are judged against a naive baseline measured in the same run, never by a timed unit test.
"""

from __future__ import annotations

import importlib
import pathlib
import platform
import sys

HERE = pathlib.Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))

from _timing import print_table  # noqa: E402


def main(argv: list[str]) -> None:
    import numpy as np

    print(f"python {platform.python_version()}, numpy {np.__version__}, {platform.machine()}")
    for path in sorted(HERE.glob("bench_*.py")):
        if argv and not any(a in path.stem for a in argv):
            continue
        mod = importlib.import_module(path.stem)
        title, rows = mod.run()
        print_table(title, rows)


if __name__ == "__main__":
    main(sys.argv[1:])
