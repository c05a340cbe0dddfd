#!/usr/bin/env python3
"""One sensor fault of each kind on joint 2 at 15 s, `paper-fault` without its actuator faults,
20 s, GFxTSMC driven by the FxTSOSMO with the FxTSMO as monitor: the table of
results/sensor-faults.md (what the ignored Rust test `readme_table` used to print).

    python3 scripts/book/sensor_table.py FTC_BINARY DIR [--book docs/src] [--print]

Each case is a scenario file under DIR (`ftc scenario show paper-fault`, its `[[faults]]`
removed, duration 20 s, windows 0-10 / 10-15 / 15-20 s, one `[[sensor_faults]]` table) run by
`ftc run FILE --out DIR/NAME --no-figures`.
"""
from __future__ import annotations

import subprocess
from pathlib import Path

from _common import ftc, load_json, scenario_without_faults, set_key, table, table_main

#: The six kinds with the parameters of the file example in the guide.
KINDS = [
    ("bias", "value = 0.01"),
    ("stuck", ""),
    ("drift", "rate = 0.01"),
    ("scale", "factor = 0.05"),
    ("dropout", "duration = 0.5"),
    ("velocity_noise", "std = 0.5\nduration = 1.0\nseed = 7"),
]


def scenario(base: str, name: str, kind: str | None, params: str) -> str:
    s = scenario_without_faults(base)
    s = set_key(s, None, "name", f'"{name}"')
    s = set_key(s, None, "windows", "[[0.0, 10.0], [10.0, 15.0], [15.0, 20.0]]")
    s = set_key(s, "timing", "duration", "20.0")
    s = set_key(s, "outputs", "csv", "false")
    s = set_key(s, "outputs", "figures", "false")
    if kind:
        s += f'\n[[sensor_faults]]\nkind = "{kind}"\njoint = 2\nonset = 15.0\n' + (params + "\n" if params else "")
    return s


def measure(binary: str, out: Path, base: str, name: str, kind: str | None, params: str) -> dict:
    path = out / f"{name}.toml"
    path.write_text(scenario(base, name, kind, params))
    subprocess.run([binary, "run", str(path), "--out", str(out / name), "--no-figures"], check=True, capture_output=True)
    return load_json(out / name / "metrics.json")["runs"][0]


def label(k):
    return k or "-"


def rows(binary: str, out: Path) -> list[list[str]]:
    out.mkdir(parents=True, exist_ok=True)
    base = ftc(binary, "scenario", "show", "paper-fault")
    m = measure(binary, out, base, "sensor-none", None, "")
    result = [["none", "-", "-", "-", f"{m['tracking_rms'][1][2] * 1e3:.4f}"]]
    for kind, params in KINDS:
        m = measure(binary, out, base, f"sensor-{kind}", kind, params)
        t = m["sensor_detection"]["time"][1]
        dt = "-" if t is None else f"{(t - 15.0) * 1e3:.0f}"
        a, b = m["detection"]["fxtsosmo"]["kind"], m["detection"]["fxtsmo"]["kind"]
        others = [f"{label(a[i])}/{label(b[i])}" for i in (0, 2)]
        result.append([kind, dt, f"{label(a[1])} / {label(b[1])}", f"j1 {others[0]}, j3 {others[1]}", f"{m['tracking_rms'][1][2] * 1e3:.4f}"])
    return result


HEAD = ["kind (joint 2, 15 s)", "sensor alarm - onset (ms)", "label of joint 2 (fxtsosmo / fxtsmo)", "other joints' labels", "RMS e2, 15-20 s (mrad)"]


def main(argv=None) -> None:
    table_main(__doc__, "results/sensor-faults.md", "sensor-kinds", lambda ftc, d: table(HEAD, rows(ftc, d)), argv)


if __name__ == "__main__":
    main()
