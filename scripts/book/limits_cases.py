#!/usr/bin/env python3
"""paper-fault (and its fault-free twin) under torque limits at a fraction of the peak torque
GFxTSMC demands there, observers fed the applied or the commanded torque, the adaptive gain (26)
with or without conditional integration: the table of results/constraints.md.

    python3 scripts/book/limits_cases.py FTC_BINARY DIR [--book docs/src] [--print]

Writes each case's scenario file and `ftc run` output under DIR, then rewrites block
`limits-cases` (moved here from scripts/limits_cases.py, same cases and columns).
"""
from __future__ import annotations

import os
import subprocess
from pathlib import Path

from _common import csv_columns, ftc, load_json, scenario_without_faults, table, table_main


def run(binary: str, out: Path, name: str, text: str):
    path = out / f"{name}.toml"
    path.write_text(text)
    subprocess.run([binary, "run", str(path), "--out", str(out / name), "--no-figures"], check=True, capture_output=True)
    m = load_json(out / name / "metrics.json")["runs"][0]
    csv = next((out / name / "runs").glob("*.csv"))
    return m, csv_columns(csv)


def cases(binary: str, out: Path) -> tuple[list[float], list[list[str]]]:
    out.mkdir(parents=True, exist_ok=True)
    base = ftc(binary, "scenario", "show", "paper-fault")
    peak = run(binary, out, "unlimited", base)[0]["torque_max"]
    rows = []
    for frac, faults in [(0.25, False), (0.25, True), (0.5, True)]:
        for torque in ("applied", "commanded"):
            for aw in ("conditional", "none"):
                name = f"{'fault' if faults else 'free'}-{round(100 * frac)}-{torque}-{aw}"
                s = base if faults else scenario_without_faults(base)
                lim = ", ".join(f"{frac * p:.4f}" for p in peak)
                s = s.replace("windows = ", f"torque_limit = [{lim}]\nwindows = ", 1).replace('name = "paper-fault"', f'name = "{name}"')
                s = s.replace('observer_torque = "applied"', f'observer_torque = "{torque}"').replace('anti_windup = "conditional"', f'anti_windup = "{aw}"')
                m, col = run(binary, out, name, s)
                k = max(max(abs(v) for v in col(f"fxtsosmo.k{i}")) for i in (1, 2, 3))
                alarms = sum(sum(1 for v in col(f"fxtsosmo.alarm{i}") if v) for i in (1, 2, 3))
                est = max(v for j in m["estimation_rms"]["fxtsosmo"] for v in j if v is not None)
                det = m["detection"]["fxtsosmo"]
                done = "yes" if m["completed"] else f"no, stopped at {m['t_end']:.2f} s"
                times = ", ".join("-" if t is None else f"{t:.3f}" for t in det["time"])
                rows.append([name, done, f"{est:.3g}", f"{k:.3g}", alarms, str(det["false_alarms"]), times])
    return peak, rows


HEAD = ["case", "completed", "FxTSOSMO estimation RMS, worst joint and window (rad/s²)", "max k (rad/s³)", "alarm samples", "false alarms", "detection (s)"]


def text(ftc: str, d: Path) -> str:
    peak, rows = cases(ftc, d)
    return f"Peak GFxTSMC torque on unlimited `paper-fault`: [{', '.join(f'{v:.2f}' for v in peak)}] N m.\n\n" + table(HEAD, rows)


def main(argv=None) -> None:
    table_main(__doc__, "results/constraints.md", "limits-cases", text, argv)


if __name__ == "__main__":
    main()
