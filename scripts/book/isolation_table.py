#!/usr/bin/env python3
"""The isolation table of the Panda campaign: which joint alarms first, per detector.

    ftc evaluate campaigns/panda-isolation.toml --out DIR
    python3 scripts/book/isolation_table.py DIR [--book docs/src]

Rewrites block `detection-isolation` of results/detection.md from DIR/report.json.
"""
from __future__ import annotations

from _common import output_table_main, table

PAGE = "results/detection.md"


def ci(x: dict) -> str:
    return f"{x['estimate']:.2f} [{x['lower']:.2f}, {x['upper']:.2f}]"


def per_joint(iso: dict) -> str:
    labels, counts = iso["labels"], iso["counts"]
    cells = []
    for i, label in enumerate(labels[:-1]):
        if not label.endswith("actuator"):
            continue
        row = counts[i]
        detected = sum(row) - row[-1]
        if sum(row):
            cells.append(f"{label.split()[0]} {row[i]}/{detected}")
    return ", ".join(cells)


def isolation_table(report: dict) -> str:
    rows = []
    for d in report["detectors"]:
        for p in d["populations"]:
            cal = p["calibration"]
            rows.append([
                f"{d['observer']} ({d['unit']})",
                p["condition"],
                f"{cal['threshold']:.3g}",
                ci(cal["held_out_per_run"]),
                ci(p["isolation"]["accuracy"]),
                per_joint(p["isolation"]),
            ])
    head = ["detector (unit)", "population", "calibrated threshold", "held-out P(false alarm per run)", "first alarm on the faulty joint, of all faulty runs [95 % CI]", "per faulty joint: first alarm there / runs detected"]
    return table(head, rows)


def main(argv=None) -> None:
    output_table_main(__doc__, "output folder of `ftc evaluate campaigns/panda-isolation.toml`", PAGE, "detection-isolation", isolation_table, argv, file="report.json")


if __name__ == "__main__":
    main()
