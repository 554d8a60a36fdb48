"""Store every notebook's outputs from one clean top-to-bottom run.

    python tools/run_notebooks.py                 # notebooks/*.ipynb, in place
    python tools/run_notebooks.py notebooks/04_gradient_descent.ipynb

Each notebook runs in a fresh kernel of this Python (the one ``course_lib`` is installed in),
from its own folder, with the grading variables removed from the kernel's environment (so
every check shows its interactive verdict) and ``MPLBACKEND`` unset; the widget state is
stored, as Kernel > Restart and Run All and Save do. A notebook whose run fails is left as it
was, and the tool says which cell failed. Cell sources and metadata (nbgrader's, the figures'
alt text) are kept as they are.
"""

from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path

import nbformat
from nbclient import NotebookClient
from nbclient.exceptions import CellExecutionError

ROOT = Path(__file__).resolve().parents[1]
GRADER_VARIABLES = ("COURSE_CHECKS_STRICT", "NBGRADER_EXECUTION", "NBGRADER_VALIDATING")


def run(path: Path, timeout: int = 600) -> None:
    """Execute one notebook in a fresh kernel and write it back with its new outputs."""
    nb = nbformat.read(path, as_version=4)
    env = {k: v for k, v in os.environ.items() if k not in (*GRADER_VARIABLES, "MPLBACKEND")}
    client = NotebookClient(
        nb,
        timeout=timeout,
        kernel_name="python3",
        resources={"metadata": {"path": str(path.parent)}},
        store_widget_state=True,
    )
    client.execute(env=env)
    nbformat.write(nb, path)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("notebooks", nargs="*", type=Path, help="default: notebooks/*.ipynb")
    args = parser.parse_args(argv)
    paths = args.notebooks or sorted((ROOT / "notebooks").glob("*.ipynb"))
    failed = 0
    for path in paths:
        try:
            run(path.resolve())
        except CellExecutionError as exc:
            failed += 1
            print(f"{path}: a cell failed; the notebook is unchanged\n{exc}", file=sys.stderr)
            continue
        print(f"ran {path}")
    return 1 if failed else 0


if __name__ == "__main__":
    raise SystemExit(main())
