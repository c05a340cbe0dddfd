#!/usr/bin/env python3
"""The settling-time tables of results/bounds.md, from `ftc settle` and `ftc bounds`.

    ftc settle --out DIR
    ftc bounds --scenario paper-fault --json > BOUNDS.json
    python3 scripts/book/settle_tables.py DIR BOUNDS.json [--book docs/src]

Rewrites blocks `bounds-paper-fault`, `settle-comparison` and `settle-closed-loop`.
"""
from __future__ import annotations

import argparse
from pathlib import Path

from _common import book_dir, f, g, load_json, table, write

PAGE = "results/bounds.md"


def bounds_table(b: dict) -> str:
    rows = []
    for name, v in b["bounds"].items():
        failing = [c["name"] for c in v["conditions"] if not c["holds"]]
        rows.append([f"`{name}`", f(v["value"]) + (" s" if v["value"] is not None else ""), f(v["exact_worst_case"]) + (" s" if v["exact_worst_case"] is not None else ""),
                     "yes" if v["applicable"] else "no", "; ".join(failing) if failing else "-"])
    return table(["bound", "value", "exact worst case", "applicable", "conditions that fail"], rows)


def comparison_table(s: dict) -> str:
    rows_by = {}
    for r in s["comparison"]["rows"]:
        rows_by.setdefault(r["system"], []).append(r)
    out = []
    for sysrec in s["comparison"]["systems"]:
        sy = sysrec["system"]
        rs = sorted(rows_by[sy["name"]], key=lambda r: r["z0"])
        worst = sysrec["worst_measured"]
        growing = rs[-1]["measured"] > rs[len(rs) // 2]["measured"] * 1.01 and sy["bound"] is None
        span = f"{rs[0]['z0']:g} .. {rs[-1]['z0']:g}"
        big = [r["measured"] for r in rs if r["z0"] >= 1e4]
        change = (max(big) - min(big)) / max(big) if big and max(big) > 0 else None
        out.append([sy["description"], f"{worst:.3f} s" + (", growing" if growing else ""), f(sy["bound"]) + (" s" if sy["bound"] is not None else ""),
                    f(sy["exact_worst_case"]) + (" s" if sy["exact_worst_case"] is not None else ""), f(sysrec["worst_ratio"], 2), span, f"{100 * change:.2g} %" if change is not None else "-"])
    head = ["system", "worst measured", "bound", "exact worst case", "measured / bound", "initial errors z0", "change of settling time, z0 = 1e4 .. 1e8"]
    return table(head, out)


def closed_loop_table(s: dict) -> str:
    rows = []
    for gr in s["closed_loop"]["groups"]:
        rec = "; ".join(f"{t:g} s: {n}/{gr['runs']}" + (f", worst {w:.2f} s" if w is not None else "") for t, n, w in gr["recovery"]) or "-"
        rows.append([gr["setting"], gr["controller"], f"{gr['settled']}/{gr['runs']}", f(gr["min"], 2), f(gr["median"], 2), f(gr["max"], 2), f(gr["slope_per_decade"], 2), rec])
    cl = s["closed_loop"]
    lo, hi = cl["initial_error_range"]
    note = (f"{cl['cases']} seeded random initial errors (seed {cl['seed']}), |e0| from {lo:g} to {hi:g} rad; settled = every |e_i| < {cl['epsilon']:g} rad for good. "
            f"T_o + T_r + T_s = {cl['t_max_formula']:.2f} s as formulas ({cl['t_max_note']}).\n\n")
    head = ["setting", "controller", "settled", "min (s)", "median (s)", "max (s)", "growth (s per decade of e0)", "after the faults at 10 s and 20 s"]
    return note + table(head, rows)


def main(argv=None) -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("settle", type=Path, help="output folder of `ftc settle --out DIR`")
    p.add_argument("bounds", type=Path, help="the stdout of `ftc bounds --scenario paper-fault --json`")
    p.add_argument("--book")
    a = p.parse_args(argv)
    book = book_dir(a.book)
    s = load_json(a.settle / "settle.json")
    write(book, PAGE, "bounds-paper-fault", bounds_table(load_json(a.bounds)))
    write(book, PAGE, "settle-comparison", comparison_table(s))
    write(book, PAGE, "settle-closed-loop", closed_loop_table(s))


if __name__ == "__main__":
    main()
