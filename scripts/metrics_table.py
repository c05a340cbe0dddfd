#!/usr/bin/env python3
"""Markdown tables from an `ftc paper` metrics.json (standard library only).

Usage: python3 scripts/metrics_table.py out/paper/metrics.json
"""
import json
import sys


def fmt(v, scale=1.0, digits=3):
    return "-" if v is None else f"{v * scale:.{digits}g}"


def main(path):
    runs = json.load(open(path))["runs"]
    wins = runs[0]["windows"]
    heads = [f"{a:g}-{b:g} s" for a, b in wins]
    print("RMS tracking error, mrad (max in parentheses)\n")
    print("| run | joint | " + " | ".join(heads) + " |")
    print("|---|---|" + "---|" * len(heads))
    for r in runs:
        for j, (rms, mx) in enumerate(zip(r["tracking_rms"], r["tracking_max"])):
            cells = [f"{fmt(a, 1e3)} ({fmt(b, 1e3)})" for a, b in zip(rms, mx)]
            print(f"| {r['id'] if j == 0 else ''} | {j + 1} | " + " | ".join(cells) + " |")
    print("\nCartesian RMS error of the wrist centre, mm\n")
    print("| run | " + " | ".join(heads) + " | completed | t_end [s] |")
    print("|---|" + "---|" * (len(heads) + 2))
    for r in runs:
        print(f"| {r['id']} | " + " | ".join(fmt(v, 1e3) for v in r["cartesian_rms"]) + f" | {r['completed']} | {r['t_end']:g} |")
    print("\nTorque, N m per joint: RMS / max / chatter (RMS of sample-to-sample change) whole run; chatter 20-40 s\n")
    print("| run | RMS | max | chatter | chatter 20-40 s |")
    print("|---|---|---|---|---|")
    for r in runs:
        j = lambda xs, s=1.0: ", ".join(fmt(x, s) for x in xs)
        late = [w[-1] for w in r["torque_chatter_windows"]]
        print(f"| {r['id']} | {j(r['torque_rms'])} | {j(r['torque_max'])} | {j(r['torque_chatter'])} | {j(late)} |")
    print("\nEstimation RMS of Omega, rad/s^2, per joint, windows " + " / ".join(heads) + "\n")
    print("| run | observer | joint 1 | joint 2 | joint 3 |")
    print("|---|---|---|---|---|")
    for r in runs:
        for o, e in r["estimation_rms"].items():
            print(f"| {r['id']} | {o} | " + " | ".join(" / ".join(fmt(v) for v in jw) for jw in e) + " |")
    print("\nDetection time [s] per joint (false alarms)\n")
    print("| run | observer | joint 1 | joint 2 | joint 3 |")
    print("|---|---|---|---|---|")
    for r in runs:
        for o, d in r["detection"].items():
            cells = [f"{fmt(t, 1, 5)} ({n})" for t, n in zip(d["time"], d["false_alarms"])]
            print(f"| {r['id']} | {o} | " + " | ".join(cells) + " |")


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    main(sys.argv[1])
