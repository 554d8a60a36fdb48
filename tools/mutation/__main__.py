"""``python -m tools.mutation [--check] [--exercise NAME ...] [--scale S] [--verbose]``."""

from __future__ import annotations

import argparse
import sys
import time

from . import read_survivors, run, table


def main(argv: list[str] | None = None) -> int:
    """Print the mutation table; with ``--check``, exit 1 on any unlisted survivor."""
    parser = argparse.ArgumentParser(prog="python -m tools.mutation", description=__doc__)
    parser.add_argument("--check", action="store_true", help="exit 1 on an unlisted survivor")
    parser.add_argument("--exercise", action="append", help="only this exercise (repeatable)")
    parser.add_argument("--scale", type=float, default=1.0, help="input-set size factor")
    parser.add_argument("--verbose", action="store_true", help="list every survivor")
    args = parser.parse_args(argv)
    start, cpu = time.perf_counter(), time.process_time()
    rows = run(args.exercise, scale=args.scale)
    print(table(rows))
    listed = read_survivors()
    bad = []
    for row in rows:
        for v in row.verdicts:
            if v.status == "survived":
                known = (row.name, v.mutant.ident) in listed
                if not known:
                    bad.append(f"{row.name} | {v.mutant.ident}   ({v.detail})")
                elif args.verbose:
                    print(f"listed: {row.name} | {v.mutant.ident}")
    stale = [
        f"{name} | {ident}"
        for name, ident in listed
        if name in {r.name for r in rows}
        and not any(
            v.mutant.ident == ident and v.status == "survived"
            for r in rows
            if r.name == name
            for v in r.verdicts
        )
    ]
    if bad:
        print(f"\n{len(bad)} unlisted surviving mutant(s):")
        print("\n".join(bad))
    if stale:
        print(f"\n{len(stale)} listed survivor(s) no longer survive (remove them):")
        print("\n".join(stale))
    print(
        f"\n{time.perf_counter() - start:.1f} s wall, {time.process_time() - cpu:.1f} s CPU "
        "(the models and the oracles' inputs included)"
    )
    return 1 if args.check and (bad or stale) else 0


if __name__ == "__main__":
    sys.exit(main())
