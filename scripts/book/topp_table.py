#!/usr/bin/env python3
"""The time-optimal anchor beside the robustness study's time-scaled runs.

    ftc robustness --group degradation --out R --no-figures
    python -m ftc.topp R/study.json --out R/topp.json      (needs the ftc package and toppra)
    python3 scripts/book/topp_table.py R/topp.json [--book docs/src]

Rewrites block `robustness-topp` of results/robustness.md.
"""
from __future__ import annotations

from _common import output_table_main, table

PAGE = "results/robustness.md"
ARMS = (("none", "healthy"), ("losses", "losses (j2 0.5, j3 0.35)"), ("worst", "every fault, worst phase"))


def least(r: dict) -> str:
    if r["time"] is not None:
        return f"{r['time']:.2f} s"
    where = f"not past s = {r['reachable_until']:.2f}"
    if r["infeasible_from"] is not None:
        where += f"; nothing fits at s = {r['infeasible_from']:.2f}"
    return f"none ({where})"


def ftc_runs(runs: list[dict]) -> str:
    if not runs:
        return "-"
    cells = []
    for c in runs:
        end = "held to the end" if c["completed"] else f"diverged at {c['t_end']:.1f} s"
        use = "" if c.get("hold_use") is None else f" (its hold there needs {100 * c['hold_use']:.0f} %)"
        cells.append(f"{c['controller']}: path {c['path_time']:.2f} s{use}, {end}")
    return "; ".join(cells)


def anchor_table(anchor: dict) -> str:
    head = ["limit (of the peak)"] + [f"least time, {name}" for _, name in ARMS] + ["path points where a hold fits, worst phase", "ftc's time-scaled runs (path reached of 40 s; the worst-phase hold's largest share of a limit)"]
    rows = [[f"{100 * r['limit_fraction']:.0f} %"] + [least(r[k]) for k, _ in ARMS] + [f"{100 * r['worst']['hold_fits']:.0f} %", ftc_runs(r["ftc"])] for r in anchor["rows"]]
    return table(head, rows) + f"\n\nThe path is {anchor['rows'][0]['none']['path_length']:.0f} s of the reference, from and to its own speed (s' = 1); TOPP-RA on {anchor['points_per_second']} points per second of path."


def main(argv=None) -> None:
    output_table_main(__doc__, "what `python -m ftc.topp R/study.json --out FILE` wrote", PAGE, "robustness-topp", anchor_table, argv)


if __name__ == "__main__":
    main()
