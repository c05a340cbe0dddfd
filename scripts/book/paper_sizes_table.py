#!/usr/bin/env python3
"""The robust-diagnosis targets at the paper's own fault sizes, from campaigns/paper-sizes.toml.

    ftc evaluate campaigns/paper-sizes.toml --out DIR
    python3 scripts/book/paper_sizes_table.py DIR [--book docs/src]

Rewrites block `detection-paper-sizes` of results/detection.md from DIR/report.json.
"""
from __future__ import annotations

from _common import f, g, output_table_main, table

PAGE = "results/detection.md"


def ci(x: dict) -> str:
    return f"{x['estimate']:.2f} [{x['lower']:.2f}, {x['upper']:.2f}]"


def median(x) -> str:
    return "-" if x is None else f(x["median"])


def sizes_table(r: dict) -> str:
    rows = []
    for d in r["detectors"]:
        for p in d["populations"]:
            cl = {c["class"]: c for c in p["classes"]}
            a, l = cl["paper additive"], cl["paper loss"]
            ident = l["identification"]
            settle = "-" if ident["settle"] is None else f"{ident['settle']['median']:.2f} / {ident['settle']['p90']:.2f}"
            rows.append([
                d["observer"], d.get("threshold_mode", "fixed"), p["condition"], g(p["calibration"]["threshold"]),
                ci(a["detection"]), median(a["delay"]), ci(a["identification"]["kind_right"]),
                ci(l["detection"]), median(l["delay"]), ci(ident["kind_right"]), median(ident["loss_error"]), settle,
            ])
    head = ["observer", "threshold", "population", "calibrated threshold",
            "additive: P(detect)", "median delay, s", "kind right",
            "loss: P(detect)", "median delay, s", "kind right", "median loss error", "loss within 10 % from onset + (median / p90, s)"]
    configured = [[c["observer"], c["condition"], ci(c["actuator_detection"]), median(c["actuator_delay"]), ci(c["false_alarms_per_hour"])] for c in r["configured_detector"]]
    return (table(head, rows)
            + "\n\nKind right: among the runs whose faulty joint got a kind. The paper's detector itself (each observer at the scenario's 2 rad/s^2 and 20 ms dwell, fixed, alarms from t = 0), both classes together:\n\n"
            + table(["observer", "population", "P(detect)", "median delay, s", "false alarms / h"], configured))


def main(argv=None) -> None:
    output_table_main(__doc__, "output folder of `ftc evaluate campaigns/paper-sizes.toml`", PAGE, "detection-paper-sizes", sizes_table, argv, file="report.json")


if __name__ == "__main__":
    main()
