#!/usr/bin/env python3
"""The tables of `ftc paper` in the book, from its output folder.

    ftc paper --out DIR --no-figures
    python3 scripts/book/paper_tables.py DIR [--book docs/src]

Rewrites, from DIR/metrics.json and DIR/runs/*.csv:
  results/paper.md        paper-rms, paper-cartesian, paper-chatter, paper-estimation, paper-detection
  results/identification.md  identification (from the runs' NAME.kind / NAME.loss columns)
  results/constraints.md  paper-limit-violations
"""
from __future__ import annotations

import argparse
import math
from pathlib import Path

from _common import book_dir, csv_columns, f, g, load_json, table, write

PAGE = "results/paper.md"
JOINTS = (1, 2, 3)


def runs(d: Path) -> list[dict]:
    return load_json(d / "metrics.json")["runs"]


def heads(r: dict) -> list[str]:
    return [f"{a:g}-{b:g} s" for a, b in r["windows"]]


def rms_table(rs: list[dict]) -> str:
    rows = []
    for r in rs:
        for j, (rms, mx) in enumerate(zip(r["tracking_rms"], r["tracking_max"])):
            rows.append([f"`{r['id']}`" if j == 0 else "", j + 1] + [f"{g(a, 1e3)} ({g(b, 1e3)})" for a, b in zip(rms, mx)])
    return table(["run", "joint"] + heads(rs[0]), rows)


def cartesian_table(rs: list[dict]) -> str:
    rows = [[f"`{r['id']}`"] + [g(v, 1e3) for v in r["cartesian_rms"]] + ["yes" if r["completed"] else f"no, stopped at {r['t_end']:.3f} s"] for r in rs]
    return table(["run"] + [f"{h} (mm)" for h in heads(rs[0])] + ["completed"], rows)


def chatter_table(rs: list[dict]) -> str:
    rows = []
    for r in rs:
        late = [w[-1] for w in r["torque_chatter_windows"]]
        j = lambda xs: " / ".join(g(x) for x in xs)
        rows.append([f"`{r['id']}`", j(r["torque_rms"]), j(r["torque_max"]), j(r["torque_chatter"]), j(late)])
    last = heads(rs[0])[-1]
    return table(["run", "torque RMS (N m), j1 / j2 / j3", "max abs torque (N m)", "chatter, whole run (N m)", f"chatter, {last} (N m)"], rows)


NAMES = {"fxtsosmo": "FxTSOSMO", "fxtsmo": "FxTSMO + LPF"}


def estimation_table(rs: list[dict]) -> str:
    rows = []
    for r in rs:
        for o, e in sorted(r["estimation_rms"].items(), key=lambda kv: kv[0] != "fxtsosmo"):
            rows.append([f"`{r['id']}`", NAMES.get(o, o)] + [" / ".join(g(v) for v in jw) for jw in e])
    return table(["run", "observer"] + [f"joint {j} (" + " / ".join(heads(rs[0])) + ")" for j in JOINTS], rows)


def detection_table(rs: list[dict]) -> str:
    rows = []
    for r in rs:
        for o, d in sorted(r["detection"].items(), key=lambda kv: kv[0] != "fxtsosmo"):
            cells = [f"{f(t)} ({n})" + (f" {k}" if k else "") for t, n, k in zip(d["time"], d["false_alarms"], d["kind"])]
            rows.append([f"`{r['id']}`", NAMES.get(o, o)] + cells)
    return table(["run", "observer"] + [f"joint {j}: time s (false alarms) label" for j in JOINTS], rows)


def limit_table(rs: list[dict]) -> str:
    rows = []
    for r in rs:
        cells = []
        for v in r["limit_violations"]:
            if v["qlim"] is None:
                cells.append("no qlim")
            else:
                lo, hi = v["qlim"]
                cells.append(f"[{math.degrees(lo):.0f}°, {math.degrees(hi):.0f}°]: {v['samples']} samples, worst {g(v['worst_excess'])} rad")
        rows.append([f"`{r['id']}`"] + cells)
    return table(["run"] + [f"joint {j}: qlim, samples outside, worst excess" for j in JOINTS], rows)


# --- identification -------------------------------------------------------------------------

TRUTH = {  # what the scenarios' faults are (scenarios/*.toml): kind and loss c per joint
    "paper-fault": [("additive", None), ("loss", 0.5), ("loss", 0.35)],
    "paper-lumped": [("loss", 0.7), ("loss", 0.7), ("loss", 0.7)],
}
KIND = {1.0: "additive", 2.0: "loss"}


def since(t: list[float], ok: list[bool]) -> float | None:
    """First time from which `ok` holds to the end of the run (None if it fails at the end)."""
    if not ok or not ok[-1]:
        return None
    k = len(ok) - 1
    while k > 0 and ok[k - 1]:
        k -= 1
    return t[k]


def identification_rows(d: Path, rs: list[dict]) -> list[list[str]]:
    rows = []
    for r in rs:
        if r["scenario"] not in TRUTH or r["observer"] is None:
            continue
        col = csv_columns(d / "runs" / f"{r['id']}.csv")
        t = col("t")
        for o in [r["observer"]] + r["monitors"]:
            ident = r["identification"][o]
            for i, (kind, c) in enumerate(TRUTH[r["scenario"]]):
                kc, loss = col(f"{o}.kind{i + 1}"), col(f"{o}.loss{i + 1}")
                final = ident["kind"][i]
                first = next((t[k] for k, v in enumerate(kc) if v != 0.0), None)
                kind_from = since(t, [v == kc[-1] and v != 0.0 for v in kc])
                within = since(t, [abs(l - c) <= 0.1 * c for l in loss]) if c else None
                right = final == kind and (c is None or (ident["loss"][i] is not None and abs(ident["loss"][i] - c) <= 0.1 * c))
                truth = kind if c is None else f"{kind} {c:g}"
                got = "-" if final is None else final + (f" {ident['loss'][i]:.4f} (std {g(ident['loss_std'][i], digits=2)})" if ident["loss"][i] is not None else "")
                rows.append([f"`{r['id']}`" if (o, i) == (r["observer"], 0) else "", NAMES.get(o, o).split(" ")[0], i + 1, truth, got, "yes" if right else "**no**", f(first), f(kind_from, 2), f(within, 2)])
    return rows


def identification_table(d: Path, rs: list[dict]) -> str:
    head = ["run", "observer", "joint", "truth", "identified at the end", "right?", "first identified (s)", "final kind from (s)", "loss estimate within 10 % of truth from (s)"]
    return table(head, identification_rows(d, rs))


def main(argv=None) -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("dir", type=Path, help="output folder of `ftc paper --out DIR`")
    p.add_argument("--book", help="the book's src folder (default docs/src)")
    a = p.parse_args(argv)
    book = book_dir(a.book)
    rs = runs(a.dir)
    write(book, PAGE, "paper-rms", rms_table(rs))
    write(book, PAGE, "paper-cartesian", cartesian_table(rs))
    write(book, PAGE, "paper-chatter", chatter_table(rs))
    write(book, PAGE, "paper-estimation", estimation_table(rs))
    write(book, PAGE, "paper-detection", detection_table(rs))
    write(book, "results/identification.md", "identification", identification_table(a.dir, rs))
    write(book, "results/constraints.md", "paper-limit-violations", limit_table(rs))


if __name__ == "__main__":
    main()
