#!/usr/bin/env python3
"""`paper-fault` carried to other arms (`panda-fault`, `puma560-ranged-fault`), the paper's
three laws on each: the table of results/other-arms.md.

    python3 scripts/book/other_arms_table.py FTC_BINARY DIR [--book docs/src] [--print]

Runs `ftc run --scenario ARM --controller LAW` (GFxTSMC driven by the FxTSOSMO with the FxTSMO
watching, as `ftc paper` runs it) into DIR; rewrites block `other-arms`.
"""
from __future__ import annotations

import subprocess
from pathlib import Path

from _common import load_json, table, table_main

ARMS = ["panda-fault", "puma560-ranged-fault"]
# (law, driving observer, monitors): `ftc paper`'s three runs of paper-fault.
LAWS = [("ctc", None, []), ("nftsmc", None, []), ("gfxtsmc", "fxtsosmo", ["fxtsmo"])]


def run(binary: str, out: Path, arm: str, law: str, observer: str | None, monitors: list[str]) -> dict:
    folder = out / f"{arm}-{law}"
    args = [binary, "run", "--scenario", arm, "--controller", law, "--out", str(folder), "--no-figures"]
    if observer:
        args += ["--observer", observer]
    for m in monitors:
        args += ["--monitor", m]
    subprocess.run(args, check=True, capture_output=True)
    return load_json(folder / "metrics.json")["runs"][0]


def text(binary: str, out: Path) -> str:
    out.mkdir(parents=True, exist_ok=True)
    rows = []
    for arm in ARMS:
        for law, observer, monitors in LAWS:
            m = run(binary, out, arm, law, observer, monitors)
            done = "yes" if m["completed"] else f"no ({m['t_end']:.2f} s)"
            rms = [" / ".join("-" if j[w] is None else f"{1e3 * j[w]:.3g}" for j in m["tracking_rms"]) for w in range(len(m["windows"]))]
            rows.append([arm, law, done] + rms + [" / ".join(f"{v:.3g}" for v in m["torque_max"])])
    head = ["scenario", "law", "completed", "e RMS 0-10 s per joint (mrad)", "e RMS 10-20 s per joint (mrad)", "e RMS 20-40 s per joint (mrad)", "max abs tau per joint (N m)"]
    return table(head, rows)


def main(argv=None) -> None:
    table_main(__doc__, "results/other-arms.md", "other-arms", text, argv)


if __name__ == "__main__":
    main()
