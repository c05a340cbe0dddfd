#!/usr/bin/env python3
"""Which of paper-sizes' losses a threshold that covers the declared uncertainty can see at all.

    ftc evaluate campaigns/paper-sizes.toml --out DIR
    python3 scripts/book/loss_margin_table.py FTC DIR [--book docs/src] [--print]

Every `paper loss` run of DIR/runs.csv is drawn again (`ftc evaluate --show-run`) and run alone
(`ftc run`). Its margin is the most the loss's torque c gamma(t) |tau_j| rises above the declared
friction envelope `frictionloss_j + damping_j |q'_j|` of the campaign's `[uncertainty]` after the
onset. A loss with a negative margin never leaves a torque the model admits as friction, so a
threshold that covers the declared uncertainty (the adaptive ones, which add more: inertia and
delay too) cannot tell it from a healthy arm. Per detector at its calibrated threshold and
population, the table splits the losses by the sign of the margin and counts the detected.
A second table gives, per population, the largest margin at which the momentum observer's
adaptive detector still misses a loss, beside the controller's torque change per sample.
Rewrites block `detection-loss-margin` of results/detection.md. Standard library only.
"""
from __future__ import annotations

import csv
import math
import shutil
import statistics
import tempfile
import tomllib
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

from _common import ROOT, ftc, load_json, nearest, table, table_main

PAGE = "results/detection.md"
CAMPAIGN = ROOT / "campaigns" / "paper-sizes.toml"
CLASS = "paper loss"


def clopper_pearson(k: int, n: int, level: float = 0.95) -> tuple[float, float]:
    """The exact binomial interval, by bisection on the binomial tails (the report's own is in
    Rust; these counts are made here, and the scripts keep to the standard library)."""
    a = (1 - level) / 2

    def tail_ge(p: float) -> float:
        return sum(math.comb(n, i) * p**i * (1 - p) ** (n - i) for i in range(k, n + 1))

    def solve(f, want: float) -> float:
        lo, hi = 0.0, 1.0
        for _ in range(80):
            mid = (lo + hi) / 2
            if f(mid) < want:
                lo = mid
            else:
                hi = mid
        return (lo + hi) / 2

    lower = 0.0 if k == 0 else solve(tail_ge, a)
    # P(X >= k + 1) rises with p; the upper end is where it reaches 1 - a.
    upper = 1.0 if k == n else solve(lambda p: tail_ge(p) - math.comb(n, k) * p**k * (1 - p) ** (n - k), 1 - a)
    return lower, upper


def share(k: int, n: int) -> str:
    if n == 0:
        return "-"
    lo, hi = clopper_pearson(k, n)
    return f"{k} of {n} ({k / n:.2f} [{lo:.2f}, {hi:.2f}])"


def margin(binary: str, index: int, envelope: tuple[list[float], list[float]], work: Path) -> float:
    """The largest c gamma(t) |tau_j| - (frictionloss_j + damping_j |q'_j|) after the onset."""
    text = ftc(binary, "evaluate", str(CAMPAIGN), "--show-run", str(index))
    fault = next(x for x in tomllib.loads(text)["faults"] if x["kind"] == "loss_of_effectiveness")
    j, c, onset, rate = fault["joint"], fault["c"], fault["onset"], fault.get("rate", 0.0)
    run = work / f"run{index}"
    run.mkdir()
    (run / "run.toml").write_text(text)
    ftc(binary, "run", str(run / "run.toml"), "--no-figures", "--out", str(run / "out"))
    # Only the first columns are needed: split each line no further than the last of them.
    lines = next((run / "out" / "runs").glob("*.csv")).read_text().splitlines()
    head = [h.split(" [")[0] for h in lines[0].split(",")]
    it, itau, iqd = head.index("t"), head.index(f"tau{j}"), head.index(f"qd{j}")
    last = max(it, itau, iqd) + 1
    dry, viscous = envelope[0][j - 1], envelope[1][j - 1]
    best = -math.inf
    for line in lines[1:]:
        v = line.split(",", last)
        t = float(v[it])
        if t >= onset:
            gamma = 1 - math.exp(-rate * (t - onset)) if rate > 0 else 1.0
            best = max(best, c * gamma * abs(float(v[itau])) - (dry + viscous * abs(float(v[iqd]))))
    shutil.rmtree(run)
    return best


def loss_margin(binary: str, out: Path) -> str:
    spec = tomllib.loads(CAMPAIGN.read_text())
    u = spec["uncertainty"]
    envelope = (u["frictionloss"], u["damping"])
    label = str(float(1 + [f["name"] for f in spec["faults"]].index(CLASS)))
    with open(out / "runs.csv", newline="") as fh:
        rows = [r for r in csv.DictReader(fh) if r["class"] == label]
    with tempfile.TemporaryDirectory() as tmp, ProcessPoolExecutor(max_workers=2) as pool:
        n = len(rows)
        margins = list(pool.map(margin, [binary] * n, [int(r["case"]) for r in rows], [envelope] * n, [Path(tmp)] * n, chunksize=16))
    report = load_json(out / "report.json")
    conditions = [c["name"] for c in spec["conditions"]]
    lines = []
    for d in report["detectors"]:
        name = d["observer"] + ("_adaptive" if d.get("threshold_mode") == "adaptive" else "")
        for p in d["populations"]:
            th = p["calibration"]["threshold"]
            k = 1 + nearest(d["thresholds"], th)
            mine = [(m, r[f"grid_detection_{name}_t{k}"] != "") for m, r in zip(margins, rows) if conditions[int(float(r["condition"]))] == p["condition"]]
            inside = [hit for m, hit in mine if m <= 0]
            outside = [hit for m, hit in mine if m > 0]
            lines.append([d["observer"], d.get("threshold_mode", "fixed"), p["condition"], f"{th:.3g}", share(sum(inside), len(inside)), share(sum(outside), len(outside))])
    neg = [m for m in margins if m <= 0]
    head = ["observer", "threshold", "population", "calibrated threshold", "detected, losses inside the envelope", "detected, losses outside it"]
    return (
        table(head, lines)
        + f"\n\n{len(neg)} of {len(margins)} losses never leave the declared friction envelope (the largest margin among them {max(neg):.3g} N m; the smallest outside {min(m for m in margins if m > 0):.3g} N m).\n\n"
        + missed_outside(report, spec, rows, margins, out)
    )


def missed_outside(report: dict, spec: dict, rows: list[dict], margins: list[float], out: Path) -> str:
    """Per population, how far outside the envelope the momentum observer's adaptive detector
    still misses a loss, beside the controller's sample-to-sample torque change (which the
    declared delay's term |tau_k - tau_(k-D)| carries into every adaptive threshold)."""
    conditions = [c["name"] for c in spec["conditions"]]
    d = next(d for d in report["detectors"] if d["observer"] == "momentum" and d.get("threshold_mode") == "adaptive")
    with open(out / "runs.csv", newline="") as fh:
        every = list(csv.DictReader(fh))
    lines = []
    for p in d["populations"]:
        k = 1 + nearest(d["thresholds"], p["calibration"]["threshold"])
        mine = [(m, r[f"grid_detection_momentum_adaptive_t{k}"] != "") for m, r in zip(margins, rows) if conditions[int(float(r["condition"]))] == p["condition"]]
        missed = [m for m, hit in mine if m > 0 and not hit]
        edge = max(missed, default=0.0)
        beyond = [hit for m, hit in mine if m > edge]
        runs = [r for r in every if conditions[int(float(r["condition"]))] == p["condition"]]
        chatter = [statistics.median(float(r[f"torque_chatter_j{j}"]) for r in runs) for j in range(1, 4)]
        lines.append([p["condition"], f"{edge:.3g}" if missed else "none missed", share(sum(beyond), len(beyond)), " / ".join(f"{c:.3g}" for c in chatter)])
    head = ["population", "momentum, adaptive: largest margin of a missed loss, N m", "detected beyond it", "RMS torque change per sample, median over the runs, joints 1 / 2 / 3, N m"]
    return table(head, lines)


def main(argv=None) -> None:
    table_main(__doc__, PAGE, "detection-loss-margin", loss_margin, argv)


if __name__ == "__main__":
    main()
