#!/usr/bin/env python3
"""The tables of `ftc benchmark` in the book, from its benchmark.md.

    ftc benchmark --out DIR
    python3 scripts/book/benchmark_tables.py DIR [--book docs/src]

benchmark.md is written by ftc from the same report as benchmark.json; each of its `## `
sections becomes a block of results/benchmark.md: `benchmark-conditions`, `benchmark-tuning`,
`benchmark-tracking`, `benchmark-rankings`, `benchmark-wins` and `benchmark-detection`.
"""
from __future__ import annotations

import argparse
from pathlib import Path

from _common import book_dir, write

PAGE = "results/benchmark.md"
# Section heading of benchmark.md (its start) -> block.
SECTIONS = {"Conditions": "benchmark-conditions", "Tuning": "benchmark-tuning", "Tracking": "benchmark-tracking", "Rankings by cost": "benchmark-rankings", "Wins": "benchmark-wins", "Detection": "benchmark-detection"}


def sections(text: str) -> dict[str, str]:
    """Block name -> the section's body (without its heading)."""
    out: dict[str, str] = {}
    name, body = None, []
    for line in text.splitlines() + ["## end"]:
        if line.startswith("## "):
            if name:
                out[name] = "\n".join(body).strip("\n")
            head = line[3:]
            name = next((b for s, b in SECTIONS.items() if head.startswith(s)), None)
            body = []
        elif name:
            body.append(line)
    return out


def main(argv=None) -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("dir", type=Path, help="the folder `ftc benchmark --out` wrote")
    p.add_argument("--book", type=Path, default=None)
    a = p.parse_args(argv)
    found = sections((a.dir / "benchmark.md").read_text())
    missing = [b for b in SECTIONS.values() if b not in found]
    if missing:
        raise SystemExit(f"{a.dir}/benchmark.md lacks the sections of {', '.join(missing)} (was it run with --budget 0?)")
    for block, body in found.items():
        write(book_dir(a.book), PAGE, block, body)


if __name__ == "__main__":
    main()
