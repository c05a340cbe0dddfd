"""The command line of ``python -m ftc.cosim``: one co-simulated run, or the study of
ftc's controllers against MuJoCo under model mismatch (README "Against MuJoCo")."""

from __future__ import annotations

import argparse
import json
import os
import pathlib
import sys
from typing import Dict, List

import ftc

from ._cosim import cosim

#: The study's mismatch cases: name, description, the ``[plant]`` keys set.
CASES = [
    ("matched", "matched model", {}),
    ("friction", "damping 2 N m s/rad + frictionloss 5 N m per joint", {"plant.damping": [2.0, 2.0, 2.0], "plant.frictionloss": [5.0, 5.0, 5.0]}),
    ("inertia", "armature +20 % + 2 kg payload at the wrist centre", {"plant.armature_error": 0.2, "plant.payload": 2.0}),
    ("delay", "1-sample actuation delay", {"plant.actuation_delay": 1}),
]
CONTROLLERS = ["ctc", "nftsmc", "gfxtsmc"]


def study_base() -> "ftc.Scenario":
    """``paper-fault`` on AKB's link table with the wrist locked: the paper's arm as a
    rigid-body model MuJoCo can load (the closed form's constants differ from the link table by
    up to 4 % in M, so this is the same experiment on a slightly different arm)."""
    s = ftc.Scenario.builtin("paper-fault")
    s["name"] = "paper-fault-links"
    s["description"] = "paper-fault on puma560-akb-links, wrist locked (MuJoCo study)"
    s["robot.builtin"] = "puma560-akb-links"
    s["robot.lock"] = [[4, 0.0], [5, 0.0], [6, 0.0]]
    s["outputs.figures"] = False
    return s


def case_scenario(case: str) -> "ftc.Scenario":
    """The study's base with the case's ``[plant]`` keys."""
    for name, _, keys in CASES:
        if name == case:
            s = study_base()
            s["name"] = f"paper-fault-links-{case}"
            for k, v in keys.items():
                s[k] = v
            return s
    raise ValueError(f"case: '{case}'; must be one of {', '.join(c[0] for c in CASES)}")


def _record(case: str, plant: str, controller: str, r) -> Dict:
    m = r.metrics
    drv = m.get("observer")
    det = m["detection"].get(drv) if drv else None
    ident = m["identification"].get(drv) if drv else None
    return {
        "case": case,
        "plant": plant,
        "controller": controller,
        "completed": m["completed"],
        "t_end": m["t_end"],
        "windows": m["windows"],
        "tracking_rms": m["tracking_rms"],
        "torque_max": m["torque_max"],
        "torque_chatter": m["torque_chatter"],
        "detection_time": det["time"] if det else None,
        "false_alarms": det["false_alarms"] if det else None,
        "identification": ident,
        "wall_seconds": r.wall_seconds,
    }


def study(out: pathlib.Path, cases: List[str] = None, controllers: List[str] = None, progress=print, duration: float = None) -> List[Dict]:
    """Every case x controller on both plants (ftc's and MuJoCo); writes ``study.json``,
    ``study.md`` (the README table), MuJoCo's run files under ``runs/<case>/<controller>``, and
    figures. ``duration`` shortens the runs (tests); the study itself is 40 s."""
    out = pathlib.Path(out)
    out.mkdir(parents=True, exist_ok=True)
    records = []
    for case in cases or [c[0] for c in CASES]:
        s = case_scenario(case)
        if duration is not None:
            s["timing.duration"] = duration
        for c in controllers or CONTROLLERS:
            progress(f"{case:9s} {c:7s} ftc plant ...")
            records.append(_record(case, "ftc", c, ftc.run(s, controller=c)))
            progress(f"{case:9s} {c:7s} MuJoCo ...")
            records.append(_record(case, "mujoco", c, cosim(s, controller=c, out=out / "runs" / case / c, figures=False)))
            (out / "study.json").write_text(json.dumps({"schema": 1, "cases": [list(x[:2]) for x in CASES], "records": records}, indent=1))
    (out / "study.md").write_text(table(records))
    try:
        from ._cosim_figures import study_figures

        study_figures(records, out / "figures")
    except ImportError as e:  # matplotlib is optional for the package
        progress(f"figures skipped: {e}")
    return records


def _fmt(x, scale=1.0, digits=3):
    return "—" if x is None else f"{x * scale:.{digits}g}"


def table(records: List[Dict]) -> str:
    """Markdown: per case and controller, both plants side by side: tracking RMS per joint in
    the last window (after the losses), the largest torque chatter, detection times of the
    driving observer, and the identified kinds."""
    lines = [
        "| case | controller | plant | RMS e, 20-40 s (mrad) j1 / j2 / j3 | torque chatter max (N m) | detection (s) | identified |",
        "|---|---|---|---|---|---|---|",
    ]
    for r in records:
        rms = " / ".join(_fmt(j[-1], 1e3) for j in r["tracking_rms"]) if r["completed"] else f"stopped at {r['t_end']:.2f} s"
        det = " / ".join(_fmt(t, digits=4) for t in r["detection_time"]) if r["detection_time"] else "—"
        ident = r["identification"]
        kinds = " / ".join((k or "—") + (f" {l:.3f}" if l is not None else "") for k, l in zip(ident["kind"], ident["loss"])) if ident else "—"
        lines.append(f"| {r['case']} | {r['controller']} | {r['plant']} | {rms} | {_fmt(max(r['torque_chatter']))} | {det} | {kinds} |")
    return "\n".join(lines) + "\n"


def main(argv=None) -> int:
    p = argparse.ArgumentParser(prog="python -m ftc.cosim", description="ftc's online block against MuJoCo as the plant (same metrics.json, CSV and figures as `ftc run`)")
    p.add_argument("scenario", nargs="?", help="scenario file (.toml) or built-in name; its robot must be a rigid-body model")
    p.add_argument("--out", required=True, help="output folder")
    p.add_argument("--controller", choices=CONTROLLERS)
    p.add_argument("--observer", choices=["fxtsmo", "fxtsosmo"])
    p.add_argument("--monitor", action="append", choices=["fxtsmo", "fxtsosmo"])
    p.add_argument("--no-figures", action="store_true")
    p.add_argument("--study", action="store_true", help="CTC, NFTSMC, GFxTSMC on paper-fault (link table) under the four mismatch cases, ftc's plant beside MuJoCo")
    p.add_argument("--case", action="append", choices=[c[0] for c in CASES], help="study only these cases (repeatable)")
    a = p.parse_args(argv)
    try:
        if a.study:
            if a.scenario:
                p.error("--study runs its own scenarios; give no SCENARIO")
            study(pathlib.Path(a.out), cases=a.case, progress=lambda m: print(m, file=sys.stderr))
            print((pathlib.Path(a.out) / "study.md").read_text())
            return 0
        if not a.scenario:
            p.error("give a SCENARIO (file or built-in name), or --study")
        r = cosim(a.scenario, controller=a.controller, observer=a.observer, monitors=a.monitor, out=a.out, figures=not a.no_figures)
    except (ValueError, OSError) as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    m = r.metrics
    status = "completed" if m["completed"] else f"stopped at {m['t_end']:.3f} s: {m['stop']['message']}"
    print(f"{r.id}: {status}; files in {os.fspath(a.out)}")
    return 0 if m["completed"] else 1
