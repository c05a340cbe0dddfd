#!/usr/bin/env python3
"""The tables of `ftc robustness` in the book, from its study.json.

    ftc robustness --out DIR --no-figures
    python3 scripts/book/robustness_tables.py DIR [--book docs/src]

Rewrites blocks `robustness-limits`, `robustness-sensor`, `robustness-accommodation` and
`robustness-degradation` of
results/robustness.md.
"""
from __future__ import annotations

import argparse
from pathlib import Path

from _common import book_dir, g, load_json, table, write

PAGE = "results/robustness.md"
LETTER = {"actuator": "a", "sensor": "s", None: None}


def joints(xs, fmt):
    return " / ".join(fmt(x) for x in xs)


def detection(d: dict) -> str:
    out = []
    for t, k in zip(d["time"], d["kind"]):
        cell = "-" if t is None else f"{t:.2f}"
        if k is not None:
            cell += f" {LETTER[k]}"
        out.append(cell)
    return " / ".join(out)


def completed(c: dict) -> str:
    return "yes" if c["completed"] else f"no, {c['t_end']:.1f} s"


def find(cases: list[dict], controller: str, case: str) -> dict:
    for c in cases:
        if c["controller"] == controller and c["case"] == case:
            return c
    raise KeyError(f"study.json has no case {controller} {case}")


LIMIT_CASES = [("unlimited-applied", "none", "-"), ("limit-100-applied", "100 %", "applied"), ("limit-50-applied", "50 %", "applied"), ("limit-50-commanded", "50 %", "commanded"), ("limit-25-applied", "25 %", "applied"), ("limit-25-commanded", "25 %", "commanded")]


def controllers(study: dict) -> list[str]:
    seen = []
    for c in study["cases"]:
        if c["controller"] not in seen:
            seen.append(c["controller"])
    return seen


def limits_table(study: dict) -> str:
    rows = []
    w = [f"{a:g}-{b:g} s" for a, b in study["windows"]]
    for ctl in controllers(study):
        for case, limit, fed in LIMIT_CASES:
            c = find(study["cases"], ctl, case)
            rms = c["tracking_rms"]
            rows.append([ctl, limit, fed, completed(c), joints([j[0] for j in rms], lambda v: g(v, 1e3)), joints([j[1] for j in rms], lambda v: g(v, 1e3)),
                         joints(c["torque_max"], lambda v: f"{v:.0f}"), detection(c["detection"]), joints(c["detection"]["false_alarms"], str)])
    head = ["controller", "torque limit", "observers fed", "completed", f"e RMS {w[0]} (mrad)", f"e RMS {w[1]} (mrad)", "max abs tau (N m)", "FxTSOSMO detection (s, a/s = actuator/sensor label)", "false alarms"]
    return f"GFxTSMC's peak |tau| on unlimited `paper-fault`: {' / '.join(f'{v:.1f}' for v in study['peak_torque'])} N m.\n\n" + table(head, rows)


def labels(d: dict) -> str:
    return " / ".join(LETTER[k] or "-" for k in d["kind"])


def sensor_table(study: dict) -> str:
    kinds = []
    for c in study["cases"]:
        if c["group"] == "sensor" and c["sensor_fault"] not in kinds:
            kinds.append(c["sensor_fault"])
    last = f"{study['windows'][-1][0]:g}-{study['windows'][-1][1]:g} s"
    rows = []
    for k in kinds:
        for ctl in controllers(study):
            alone, both = find(study["cases"], ctl, f"sensor-{k}"), find(study["cases"], ctl, f"sensor-{k}+actuator")
            t = alone["sensor_alarm"][1]
            rows.append([k, ctl, "-" if t is None else f"{t:.3f}", labels(alone["detection"]), g(alone["tracking_rms"][1][-1], 1e3), f"{alone['torque_max'][1]:.0f}",
                         labels(both["detection"]), g(both["tracking_rms"][1][-1], 1e3)])
    head = ["kind (joint 2, 15 s)", "controller", "sensor alarm j2 (s)", "labels alone", f"e2 RMS {last} alone (mrad)", "max abs tau2 alone (N m)", "labels with the actuator faults", f"e2 RMS {last} with them (mrad)"]
    return table(head, rows)


def rms_all(c: dict) -> float:
    """Tracking RMS in the last window over all joints, rad."""
    v = [j[-1] for j in c["tracking_rms"]]
    return (sum(x * x for x in v) / len(v)) ** 0.5


def ratio(a: float, b: float) -> str:
    return f"{a / b:.2f}" if b > 0 else "-"


def accommodation_table(study: dict) -> str:
    """Per kind and law, the sensor case without and with the accommodation against the run
    without a sensor fault: tracking RMS over all joints in the last window and the peak
    torque (the targets: at most 2x and 1.5x), alone and with the actuator faults."""
    kinds = []
    for c in study["cases"]:
        if c["group"] == "accommodation" and c["sensor_fault"] is not None and c["sensor_fault"] not in kinds:
            kinds.append(c["sensor_fault"])
    last = f"{study['windows'][-1][0]:g}-{study['windows'][-1][1]:g} s"
    rows = []
    for k in kinds:
        for ctl in controllers(study):
            row = [k, ctl]
            for suffix in ["", "+actuator"]:
                base = find(study["cases"], ctl, f"accommodated-none{suffix}")
                off, on = find(study["cases"], ctl, f"sensor-{k}{suffix}"), find(study["cases"], ctl, f"accommodated-{k}{suffix}")
                peak = max(base["torque_max"])
                row += [ratio(rms_all(off), rms_all(base)), ratio(rms_all(on), rms_all(base)), ratio(max(off["torque_max"]), peak), ratio(max(on["torque_max"]), peak)]
            on = find(study["cases"], ctl, f"accommodated-{k}+actuator")
            off = find(study["cases"], ctl, f"sensor-{k}+actuator")
            row += [labels(off["detection"]), labels(on["detection"]), on["reconstructed"][1] or "-"]
            rows.append(row)
    head = ["kind (joint 2, 15 s)", "controller",
            f"alone: e RMS {last} / fault-free, off", "on", "peak tau / fault-free, off", "on",
            f"with the actuator faults: e RMS {last} / fault-free, off", "on", "peak tau / fault-free, off", "on",
            "labels with the actuator faults, off", "on", "joint 2 reconstructed"]
    base = [f"{ctl} {g(rms_all(find(study['cases'], ctl, 'accommodated-none')), 1e3)} / {g(rms_all(find(study['cases'], ctl, 'accommodated-none+actuator')), 1e3)}" for ctl in controllers(study)]
    return f"Fault-free e RMS {last} over all joints (mrad), alone / with the actuator faults: {'; '.join(base)}.\n\n" + table(head, rows)


def degradation_table(study: dict) -> str:
    """Per limit and law, the limited run (the reference on the clock) against the same with the
    reference time-scaled: whether it completed, how far along the path it got, when it stopped,
    whether the hold fitted, and the largest error over the last window (against the scaled
    reference)."""
    last = f"{study['windows'][-1][0]:g}-{study['windows'][-1][1]:g} s"
    rows = []
    for c in study["cases"]:
        if c["group"] != "degradation":
            continue
        frac = c["limit_fraction"]
        before = find(study["cases"], c["controller"], f"limit-{100 * frac:.0f}-applied")
        s = c["scaling"]

        def done(r):
            return "yes" if r["completed"] else f"no ({r['t_end']:.2f} s)"

        def worst(r):
            e = [j[-1] for j in r["tracking_rms"] if j[-1] is not None]
            return g(max(e), 1e3) if e and r["completed"] else "-"
        stop = "-" if s["stopped_at"] is None else f"{s['stopped_at']:.2f}"
        rows.append([f"{100 * frac:.0f} %", c["controller"], done(before), worst(before), done(c), f"{s['path_time']:.2f}", stop, "yes" if s["hold_fits"] else "no", worst(c)])
    head = ["limit (of the peak)", "controller", "clock: completed", f"e RMS {last}, worst joint (mrad)",
            "scaled: completed", "path reached (s of 40)", "stopped at (s)", "hold within the limits", f"e RMS {last}, worst joint (mrad)"]
    return table(head, rows)


def main(argv=None) -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("dir", type=Path, help="output folder of `ftc robustness --out DIR`")
    p.add_argument("--book")
    a = p.parse_args(argv)
    study = load_json(a.dir / "study.json")
    book = book_dir(a.book)
    write(book, PAGE, "robustness-limits", limits_table(study))
    write(book, PAGE, "robustness-sensor", sensor_table(study))
    write(book, PAGE, "robustness-accommodation", accommodation_table(study))
    if any(c["group"] == "degradation" for c in study["cases"]):
        write(book, PAGE, "robustness-degradation", degradation_table(study))


if __name__ == "__main__":
    main()
