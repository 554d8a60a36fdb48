"""Write figures' alt texts into the notebooks' cell metadata (``metadata["alt"]``).

    python tools/apply_alt_text.py ALT.json [--notebooks notebooks/] [--check]

``ALT.json`` maps notebook file names to ``{cell id: alt text}``. Each text goes into the
metadata of the cell with that id, which is where the site's build
(``tools/build_site.py``) reads it: the alt text stays with the cell that draws the figure.
Only the metadata changes: sources, outputs and the notebook's formatting otherwise are
kept (the file is rewritten with nbformat's usual one-space indent). ``--check`` writes
nothing and exits 1 when a notebook would change. An unknown notebook or cell id, or an
empty text, is an error and nothing is written.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import nbformat

REPO = Path(__file__).resolve().parents[1]


def apply_alt_text(
    nb: nbformat.NotebookNode, texts: dict[str, str], name: str = "notebook"
) -> list[str]:
    """Set ``metadata["alt"]`` of the cells named in ``texts``; return the ids changed.

    Examples
    --------
    >>> nb = nbformat.v4.new_notebook(cells=[nbformat.v4.new_code_cell("plot()")])
    >>> nb.cells[0].id = "c01"
    >>> apply_alt_text(nb, {"c01": "A line rising from left to right."})
    ['c01']
    >>> nb.cells[0].metadata["alt"]
    'A line rising from left to right.'
    >>> apply_alt_text(nb, {"c01": "A line rising from left to right."})
    []
    """
    if not isinstance(texts, dict):
        raise TypeError(f"texts must be a dict of cell id to text, not {type(texts).__name__}")
    cells = {c.get("id"): c for c in nb.cells}
    for cid, text in texts.items():
        if cid not in cells:
            raise ValueError(f"texts names cell {cid!r}, which {name} does not have")
        if not isinstance(text, str) or not text.strip():
            raise ValueError(f"texts[{cid!r}] of {name} must be a non-empty sentence")
    changed = []
    for cid, text in texts.items():
        meta = cells[cid].metadata
        if meta.get("alt") != text.strip():
            meta["alt"] = text.strip()
            changed.append(cid)
    return changed


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("alt_json", help="{notebook file name: {cell id: alt text}}")
    parser.add_argument("--notebooks", default=str(REPO / "notebooks"))
    parser.add_argument("--check", action="store_true", help="write nothing; exit 1 if stale")
    args = parser.parse_args(argv)
    table = json.loads(Path(args.alt_json).read_text(encoding="utf-8"))
    folder = Path(args.notebooks)
    staged = []
    for name, texts in table.items():
        path = folder / name
        if not path.is_file():
            print(f"{args.alt_json} names {name}, which is not in {folder}", file=sys.stderr)
            return 2
        nb = nbformat.read(path, as_version=4)
        try:
            changed = apply_alt_text(nb, texts, name)
        except ValueError as exc:
            print(exc, file=sys.stderr)
            return 2
        staged.append((path, nb, changed))
    stale = False
    for path, nb, changed in staged:
        if not changed:
            continue
        stale = True
        if args.check:
            print(f"{path.name}: {len(changed)} cell(s) would change: {', '.join(changed)}")
        else:
            nbformat.write(nb, path)
            print(f"{path.name}: alt text of {len(changed)} cell(s) written")
    return 1 if (args.check and stale) else 0


if __name__ == "__main__":
    sys.exit(main())
