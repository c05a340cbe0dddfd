#!/usr/bin/env python3
"""`paper-fault` with the identification window of 0.5 s against the default 1 s: the FxTSOSMO's
loss estimates of joints 2 and 3 (results/identification.md, block `identification-window`).

    python3 scripts/book/identification_window.py FTC_BINARY DIR [--book docs/src] [--print]

Each case is `ftc scenario show paper-fault` with `detection.identification_window` set, run by
`ftc run FILE --out DIR/NAME --no-figures`; the numbers come from its runs/*.csv.
"""
from __future__ import annotations

import subprocess
from pathlib import Path

from _common import csv_columns, f, ftc, set_key, table, table_main
from paper_tables import since

TRUTH = {2: 0.5, 3: 0.35}


def rows(binary: str, out: Path) -> list[list[str]]:
    out.mkdir(parents=True, exist_ok=True)
    base = ftc(binary, "scenario", "show", "paper-fault")
    result = []
    for w in (0.5, 1.0):
        name = f"window-{w:g}"
        s = set_key(set_key(base, None, "name", f'"{name}"'), "detection", "identification_window", repr(w))
        s = set_key(s, "outputs", "figures", "false")
        path = out / f"{name}.toml"
        path.write_text(s)
        subprocess.run([binary, "run", str(path), "--out", str(out / name), "--no-figures"], check=True, capture_output=True)
        col = csv_columns(next((out / name / "runs").glob("*.csv")))
        t = col("t")
        k22 = min(range(len(t)), key=lambda k: abs(t[k] - 22.0))
        for j, c in TRUTH.items():
            loss = col(f"fxtsosmo.loss{j}")
            result.append([f"{w:g} s", j, f"{c:g}", f"{loss[k22]:.3f}", f"{loss[-1]:.3f}", f(since(t, [abs(x - c) <= 0.1 * c for x in loss]), 2)])
    return result


HEAD = ["identification_window", "joint", "true loss", "FxTSOSMO loss at 22.0 s", "at 40 s", "within 10 % of truth from (s)"]


def main(argv=None) -> None:
    table_main(__doc__, "results/identification.md", "identification-window", lambda ftc, d: table(HEAD, rows(ftc, d)), argv)


if __name__ == "__main__":
    main()
