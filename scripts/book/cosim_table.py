#!/usr/bin/env python3
"""The table of ftc's controllers against MuJoCo as the plant, from the co-simulation study.

    python -m ftc.cosim --study --out DIR          (needs the ftc package and mujoco)
    python3 scripts/book/cosim_table.py DIR [--book docs/src]

Rewrites block `cosim-study` of results/mujoco.md from DIR/study.json, in the layout of the
study's own DIR/study.md. The records' wall times are left out: they depend on the machine's
load (the page gives a recorded figure).
"""
from __future__ import annotations

import argparse
from pathlib import Path

from _common import book_dir, load_json, table, write


def fmt(x, scale=1.0, digits=3):
    return "—" if x is None else f"{x * scale:.{digits}g}"


def study_table(study: dict) -> str:
    rows = []
    for r in study["records"]:
        rms = " / ".join(fmt(j[-1], 1e3) for j in r["tracking_rms"]) if r["completed"] else f"stopped at {r['t_end']:.2f} s"
        det = " / ".join(fmt(t, digits=4) for t in r["detection_time"]) if r["detection_time"] else "—"
        ident = r["identification"]
        kinds = " / ".join((k or "—") + (f" {l:.3f}" if l is not None else "") for k, l in zip(ident["kind"], ident["loss"])) if ident else "—"
        rows.append([r["case"], r["controller"], r["plant"], rms, fmt(max(r["torque_chatter"])), det, kinds])
    head = ["case", "controller", "plant", "RMS e, 20-40 s (mrad) j1 / j2 / j3", "torque chatter max (N m)", "detection (s)", "identified"]
    cases = "; ".join(f"**{name}**: {what}" for name, what in study["cases"])
    return f"Cases: {cases}.\n\n" + table(head, rows)


def main(argv=None) -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("dir", type=Path, help="output folder of `python -m ftc.cosim --study --out DIR`")
    p.add_argument("--book")
    a = p.parse_args(argv)
    write(book_dir(a.book), "results/mujoco.md", "cosim-study", study_table(load_json(a.dir / "study.json")))


if __name__ == "__main__":
    main()
