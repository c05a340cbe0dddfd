"""paper-fault (and its fault-free twin) under torque limits at a fraction of the peak torque
GFxTSMC demands there, observers fed the applied or the commanded torque, the adaptive gain (26)
with or without conditional integration; prints the README's Markdown table.

    python3 scripts/limits_cases.py target/release/ftc DIR
"""
import csv
import glob
import json
import os
import subprocess
import sys

ftc, out = sys.argv[1], sys.argv[2]
os.makedirs(out, exist_ok=True)
base = subprocess.run([ftc, "scenario", "show", "paper-fault"], check=True, capture_output=True, text=True).stdout


def run(name, text):
    path = os.path.join(out, name + ".toml")
    open(path, "w").write(text)
    subprocess.run([ftc, "run", path, "--out", os.path.join(out, name), "--no-figures"], check=True, capture_output=True)
    d = os.path.join(out, name)
    m = json.load(open(os.path.join(d, "metrics.json")))["runs"][0]
    rows = list(csv.reader(open(glob.glob(os.path.join(d, "runs", "*.csv"))[0])))
    head = [h.split(" [")[0] for h in rows[0]]
    return m, lambda n: [float(r[head.index(n)]) for r in rows[1:]]


peak = run("unlimited", base)[0]["torque_max"]
print(f"peak GFxTSMC torque on paper-fault: {[round(p, 2) for p in peak]} N m\n")
print("| case | completed | FxTSOSMO estimation RMS, worst joint and window (rad/s^2) | max k (rad/s^3) | alarm samples | false alarms | detection (s) |")
print("|---|---|---|---|---|---|---|")
for frac, faults in [(0.25, False), (0.25, True), (0.5, True)]:
    for torque in ("applied", "commanded"):
        for aw in ("conditional", "none"):
            name = f"{'fault' if faults else 'free'}-{round(100 * frac)}-{torque}-{aw}"
            s = base if faults else base[: base.index("[[faults]]")] + base[base.index("[observers.fxtsmo]"):]
            lim = ", ".join(f"{frac * p:.4f}" for p in peak)
            s = s.replace("windows = ", f"torque_limit = [{lim}]\nwindows = ", 1).replace('name = "paper-fault"', f'name = "{name}"')
            s = s.replace('observer_torque = "applied"', f'observer_torque = "{torque}"').replace('anti_windup = "conditional"', f'anti_windup = "{aw}"')
            m, col = run(name, s)
            k = max(max(abs(v) for v in col(f"fxtsosmo.k{i}")) for i in (1, 2, 3))
            alarms = sum(sum(1 for v in col(f"fxtsosmo.alarm{i}") if v) for i in (1, 2, 3))
            est = max(v for j in m["estimation_rms"]["fxtsosmo"] for v in j if v is not None)
            det = m["detection"]["fxtsosmo"]
            done = "yes" if m["completed"] else f"no, stopped at {m['t_end']:.2f} s"
            times = ", ".join("-" if t is None else f"{t:.3f}" for t in det["time"])
            print(f"| {name} | {done} | {est:.3g} | {k:.3g} | {alarms} | {det['false_alarms']} | {times} |")
