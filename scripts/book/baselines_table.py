#!/usr/bin/env python3
"""Every control law on `paper-fault` (the spec's defaults, no noise): the table of
results/baselines.md.

    python3 scripts/book/baselines_table.py FTC_BINARY DIR [--book docs/src] [--print]

Runs `ftc run --scenario paper-fault --controller LAW` for every law, alone and, for the laws
that can subtract an observer's compensation, driven by the FxTSOSMO, into DIR; rewrites block
`baselines-paper-fault`.
"""
from __future__ import annotations

import subprocess
from pathlib import Path

from _common import load_json, table, table_main

# (law, driving observer): the paper's three as `ftc paper` runs them, then the baselines
# alone and, where the law takes a compensation, driven by the FxTSOSMO as GFxTSMC is.
RUNS = [("ctc", None), ("nftsmc", None), ("gfxtsmc", "fxtsosmo"),
        ("smc", None), ("smc", "fxtsosmo"), ("stsmc", None), ("stsmc", "fxtsosmo"),
        ("asmc", None), ("asmc", "fxtsosmo"), ("tde", None), ("adrc", None)]


def run(binary: str, out: Path, law: str, observer: str | None) -> dict:
    name = f"{law}-{observer or 'alone'}"
    args = [binary, "run", "--scenario", "paper-fault", "--controller", law, "--out", str(out / name), "--no-figures"]
    if observer:
        args += ["--observer", observer]
    subprocess.run(args, check=True, capture_output=True)
    return load_json(out / name / "metrics.json")["runs"][0]


def text(binary: str, out: Path) -> str:
    out.mkdir(parents=True, exist_ok=True)
    rows = []
    for law, observer in RUNS:
        m = run(binary, out, law, observer)
        done = "yes" if m["completed"] else f"no ({m['t_end']:.2f} s)"
        rms = [" / ".join("-" if j[w] is None else f"{1e3 * j[w]:.3g}" for j in m["tracking_rms"]) for w in (1, 2)]
        rows.append([law, observer or "-", done, rms[0], rms[1], " / ".join(f"{v:.0f}" for v in m["torque_max"]), " / ".join(f"{v:.2f}" for v in m["torque_chatter"])])
    head = ["law", "driven by", "completed", "e RMS 10-20 s per joint (mrad)", "e RMS 20-40 s per joint (mrad)", "max abs tau (N m)", "chatter (N m)"]
    return table(head, rows)


def main(argv=None) -> None:
    table_main(__doc__, "results/baselines.md", "baselines-paper-fault", text, argv)


if __name__ == "__main__":
    main()
