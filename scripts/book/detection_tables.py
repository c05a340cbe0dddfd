#!/usr/bin/env python3
"""The tables of results/detection.md from `ftc evaluate campaigns/paper-robust.toml` and, for
the speed line, `ftc sweep sweeps/fault-1000.toml` run on the same machine just before.

    python3 scripts/book/detection_tables.py EVALUATE_DIR SWEEP_DIR [--book docs/src] [--print]
    python3 scripts/book/detection_tables.py --mujoco FTC_DIR MUJOCO_DIR [--book docs/src] [--print]
    python3 scripts/book/detection_tables.py --adaptive ADAPTIVE_DIR [--book docs/src] [--print]
    python3 scripts/book/detection_tables.py --identification ID_DIR [--book docs/src] [--print]
    python3 scripts/book/detection_tables.py --loss LOSS_DIR [--book docs/src] [--print]
    python3 scripts/book/detection_tables.py --mujoco-adaptive FTC_DIR MUJOCO_DIR [--book docs/src] [--print]
    python3 scripts/book/detection_tables.py --mujoco-hours MUJOCO_DIR [--book docs/src] [--print]

EVALUATE_DIR holds report.json and timing.json of the campaign, SWEEP_DIR timing.json of the
sweep. With --mujoco: the reports of campaigns/paper-robust-mujoco.toml on ftc's plant and
on MuJoCo's, side by side. With --adaptive: the report of campaigns/paper-robust-adaptive.toml,
each observer at fixed and at adaptive thresholds. With --identification: the report of
campaigns/paper-identification.toml, for results/identification.md. With --loss: the report of
campaigns/paper-robust-loss.toml (each observer on its residual and on its loss statistic), for
the same page. With --mujoco-adaptive: campaigns/paper-robust-mujoco-adaptive.toml on ftc's
plant and on MuJoCo's, fixed against adaptive. With --mujoco-hours: campaigns/mujoco-healthy-hours.toml
on MuJoCo's plant, the false alarms per healthy hour with enough hours to bound them below one.
Standard library only.
"""
from __future__ import annotations

import argparse
from pathlib import Path

from _common import book_dir, f, g, load_json, nearest, table, write

PAGE = "results/detection.md"


def ci(i, digits: int = 3) -> str:
    if i is None:
        return "-"
    return f"{g(i['estimate'], digits=digits)} [{g(i['lower'], digits=digits)}, {g(i['upper'], digits=digits)}]"


def spread(s) -> str:
    return "-" if s is None else f"{f(s['median'])} / {f(s['p90'])} / {f(s['max'])}"


def configured(r: dict) -> str:
    rows = [[v["observer"], v["condition"], ci(v["false_alarms_per_hour"]), ci(v["false_alarm_per_run"]), ci(v["actuator_detection"]), spread(v["actuator_delay"])] for v in r["configured_detector"]]
    return table(["observer", "population", "false alarms per healthy hour", "P(false alarm per run)", "P(detect an actuator fault)", "delay median / p90 / max, s"], rows)


def calibrated(r: dict) -> str:
    rows = []
    for d in r["detectors"]:
        for p in d["populations"]:
            c = p["calibration"]
            th = "none in the grid" if c["threshold"] is None else f"{g(c['threshold'])} {d['unit']}"
            rows.append([d["observer"], p["condition"], f(p["healthy_hours"], 2), th, ci(c["held_out_per_run"]), ci(c["held_out_per_hour"]), f(p["roc_all"]["auc"]), ci(p["isolation"]["accuracy"])])
    return table(["detector", "population", "healthy h", "calibrated threshold", "held-out P(false alarm per run)", "held-out false alarms / h", "AUC (all faults)", "isolation accuracy"], rows)


def classes(r: dict) -> str:
    rows = []
    for d in r["detectors"]:
        for p in d["populations"]:
            for c in p["classes"]:
                unit = "" if c["unit"] == "1" else " " + c["unit"]
                smallest = ", ".join(f"j{j}: {'-' if s is None else g(s) + unit}" for j, s in c["smallest_detected_95"])
                rows.append([d["observer"], p["condition"], c["class"], str(c["runs"]), ci(c["detection"]), spread(c["delay"]), smallest, f(c["roc"]["auc"])])
    return table(["detector", "population", "class", "runs", "P(detect)", "delay median / p90 / max, s", "smallest size detected in 95 %", "AUC"], rows)


def speed(ev: Path, sweep: Path, r: dict) -> str:
    te, ts = load_json(ev / "timing.json"), load_json(sweep / "timing.json")
    per40_campaign = te["cases_per_second"] * r["duration"] / 40.0
    rows = [
        ["ftc evaluate campaigns/paper-robust.toml", str(te["cases_run"]), f(te["seconds"], 1), f"{te['cases_per_second']:.1f} runs of {g(r['duration'])} s", f"{per40_campaign:.1f}"],
        ["ftc sweep sweeps/fault-1000.toml", str(ts["cases_run"]), f(ts["seconds"], 1), f"{ts['cases_per_second']:.1f} cases of 40 s", f"{ts['cases_per_second']:.1f}"],
    ]
    ratio = per40_campaign / ts["cases_per_second"] if ts["cases_per_second"] > 0 else float("nan")
    return table(["command", "runs", "seconds", "rate", "per 40 s of simulated time, /s"], rows) + f"\n\nThe campaign runs {ratio:.2f} times as many 40 s-equivalents per second as the sweep, on {te['threads']} threads, the two run one after the other on the same machine."


def side_by_side(ftc_dir: Path, mujoco_dir: Path):
    """(detector, population, plant) of two reports of one campaign, each detector and
    population on ftc's plant, then on MuJoCo's."""
    reports = [("ftc", load_json(ftc_dir / "report.json")), ("MuJoCo", load_json(mujoco_dir / "report.json"))]
    for d in range(len(reports[0][1]["detectors"])):
        for p in range(len(reports[0][1]["detectors"][d]["populations"])):
            for plant, r in reports:
                det = r["detectors"][d]
                yield det, det["populations"][p], plant


def plants(ftc_dir: Path, mujoco_dir: Path) -> str:
    rows = []
    for det, pop, plant in side_by_side(ftc_dir, mujoco_dir):
        c = pop["calibration"]
        th = "none in the grid" if c["threshold"] is None else f"{g(c['threshold'])} {det['unit']}"
        pd = {k["class"]: ci(k["detection"], 2) for k in pop["classes"]}
        rows.append([det["observer"], pop["condition"], plant, th, ci(c["held_out_per_run"], 2), f(pop["roc_all"]["auc"]), pd.get("additive step", "-"), pd.get("loss", "-"), pd.get("bias", "-")])
    t = table(["detector", "population", "plant", "calibrated threshold", "held-out P(false alarm per run)", "AUC (all faults)", "P(detect) additive step", "P(detect) loss", "P(detect) bias"], rows)
    te = [load_json(x / "timing.json") for x in (ftc_dir, mujoco_dir)]
    return t + f"\n\n{te[0]['cases_run']} runs in {f(te[0]['seconds'], 1)} s on ftc's plant ({te[0]['threads']} threads), {te[1]['cases_run']} in {f(te[1]['seconds'], 1)} s on MuJoCo ({te[1]['threads']} worker threads)."


def fixed_and_adaptive(r: dict) -> str:
    """Per observer and population, its fixed and its adaptive detector on the same runs: at the
    grid threshold nearest the paper's 2 (rad/s^2, or N m for the momentum residual) and at the
    calibrated one."""
    rows = []
    by = {(d["observer"], d.get("threshold_mode", "fixed")): d for d in r["detectors"]}
    for obs in dict.fromkeys(d["observer"] for d in r["detectors"]):
        for p in range(len(by[(obs, "fixed")]["populations"])):
            for mode in ("fixed", "adaptive"):
                det = by.get((obs, mode))
                if det is None:
                    continue
                pop = det["populations"][p]
                k = nearest(det["thresholds"], 2.0)
                fa = pop["false_alarms"][k]
                roc = pop["roc_all"]["points"][k]
                c = pop["calibration"]
                th = "none in the grid" if c["threshold"] is None else f"{g(c['threshold'])}"
                pd = {x["class"]: x for x in pop["classes"]}
                step, loss = pd.get("additive step"), pd.get("loss")
                delay = lambda x: "-" if x is None or x["delay"] is None else f(x["delay"]["median"])
                rows.append([obs, mode, pop["condition"], ci(fa["per_hour"], 3), f(roc["detection"]), th, ci(c["held_out_per_hour"], 3), f(pop["roc_all"]["auc"]), "-" if step is None else f"{ci(step['detection'], 2)}, {delay(step)}", "-" if loss is None else f"{ci(loss['detection'], 2)}, {delay(loss)}"])
    unit = {d["observer"]: d["unit"] for d in r["detectors"]}
    head = ["observer", "threshold", "population", f"false alarms / h at {g(2.0)} (nearest grid value)", "P(detect), all faults, there", "calibrated threshold", "held-out false alarms / h there", "AUC", "additive step: P(detect), median delay s", "loss: P(detect), median delay s"]
    units = ", ".join(f"{o} in {u}" for o, u in unit.items())
    out = table(head, rows) + f"\n\nThresholds in the residual's unit ({units}); an adaptive threshold is the grid value plus the bound of a healthy residual at each sample."
    # The smallest fault detected in 95 % of its runs, per joint, at the calibrated thresholds.
    small = []
    for obs in dict.fromkeys(d["observer"] for d in r["detectors"]):
        for p in range(len(by[(obs, "fixed")]["populations"])):
            cond = by[(obs, "fixed")]["populations"][p]["condition"]
            for cls in ("additive step", "loss"):
                cells = []
                for mode in ("fixed", "adaptive"):
                    det = by.get((obs, mode))
                    c = None if det is None else next((x for x in det["populations"][p]["classes"] if x["class"] == cls), None)
                    unit = "" if c is None or c["unit"] == "1" else f" {c['unit']}"
                    cells.append("-" if c is None else ", ".join(f"j{j}: {'-' if v is None else g(v) + unit}" for j, v in c["smallest_detected_95"]))
                small.append([obs, cond, cls] + cells)
    return out + "\n\nThe smallest fault detected in 95 % of its runs, per joint, at the calibrated threshold (- : no size bin reached 95 %):\n\n" + table(["observer", "population", "class", "fixed", "adaptive"], small)


def adaptive_on_plants(ftc_dir: Path, mujoco_dir: Path) -> str:
    """Per observer, threshold mode and population, on both plants: false alarms per healthy
    hour at the grid threshold nearest the paper's 2, the detection probability there, and the
    calibrated threshold's held-out false alarms per hour and AUC."""
    rows = []
    for det, pop, plant in side_by_side(ftc_dir, mujoco_dir):
        k = nearest(det["thresholds"], 2.0)
        c = pop["calibration"]
        rows.append([det["observer"], det.get("threshold_mode", "fixed"), pop["condition"], plant, ci(pop["false_alarms"][k]["per_hour"], 3), f(pop["roc_all"]["points"][k]["detection"]), ci(c["held_out_per_hour"], 3), f(pop["roc_all"]["auc"])])
    return table(["observer", "threshold", "population", "plant", f"false alarms / h at {g(2.0)} (nearest grid value)", "P(detect), all faults, there", "held-out false alarms / h at the calibrated threshold", "AUC"], rows)


def healthy_hours(mujoco_dir: Path) -> str:
    """Per observer, threshold mode and population on MuJoCo's plant: the healthy hours, the
    false alarms at the grid threshold nearest the paper's 2 and at the lowest threshold of the
    grid that none reached, and the paper-size faults' detection at each."""
    r = load_json(mujoco_dir / "report.json")
    rows = []
    for det in r["detectors"]:
        ths = det["thresholds"]
        k = nearest(ths, 2.0)
        for pop in det["populations"]:
            quiet = next((i for i in range(len(ths)) if all(pop["false_alarms"][j]["events"] == 0 for j in range(i, len(ths)))), None)
            pd = lambda i: ", ".join(f(c["roc"]["points"][i]["detection"], 2) for c in pop["classes"])
            fa = pop["false_alarms"][k]
            low = "none" if quiet is None else f"{g(ths[quiet])} {det['unit']}: {ci(pop['false_alarms'][quiet]['per_hour'], 3)}; {pd(quiet)}"
            rows.append([det["observer"], det.get("threshold_mode", "fixed"), pop["condition"], f(pop["healthy_hours"], 2), f"{fa['events']}: {ci(fa['per_hour'], 3)}", pd(k), low])
    classes = " and ".join(c["class"] for c in r["detectors"][0]["populations"][0]["classes"])
    t = table(["observer", "threshold", "population", "healthy h", f"false alarms at {g(2.0)} (nearest grid value): count, per hour", f"P(detect) {classes} there", "lowest threshold none reached: per hour; P(detect) there"], rows)
    te = load_json(mujoco_dir / "timing.json")
    return t + f"\n\n{te['cases_run']} runs in {f(te['seconds'], 1)} s on MuJoCo ({te['threads']} worker processes)."


def identification(r: dict) -> str:
    """Per actuator class and population, each observer's identification on the faulty joint:
    the share of runs with a kind decided, the share of those decided right, and for losses
    the error of the final loss and when the estimate settled within 10 %."""
    rows = []
    observers = [d["observer"] for d in r["detectors"]]
    by = {(d["observer"], p["condition"], c["class"]): c for d in r["detectors"] for p in d["populations"] for c in p["classes"] if c.get("identification")}
    keys = sorted({(cond, cls) for (_, cond, cls) in by}, key=lambda k: ([p["condition"] for p in r["detectors"][0]["populations"]].index(k[0]), k[1]))
    for cond, cls in keys:
        row = [cond, cls, str(by[(observers[0], cond, cls)]["runs"])]
        for o in observers:
            i = by[(o, cond, cls)]["identification"]
            cell = f"{g(i['identified']['estimate'], digits=2)} · {ci(i['kind_right'], digits=2)}"
            if i["loss_error"] is not None:
                cell += f" · {f(i['loss_error']['median'])} / {f(i['settle']['median'], 2) if i['settle'] else '-'} s"
            row.append(cell)
        rows.append(row)
    return table(["population", "class", "runs"] + observers, rows) + "\n\nEach cell: share of the runs with a kind decided on the faulty joint · share of those decided right [95 % CI]; for losses also the median \\|final loss - true loss\\| / the median time from the onset to the loss estimate's settling within 10 % of its final value."


def loss_statistic(r: dict) -> str:
    """Per observer and population, the residual's and the loss statistic's detector on the
    same runs: the threshold calibrated on the healthy runs, its held-out false-alarm
    probability, and the loss class's detection probability and AUC."""
    rows = []
    for det in r["detectors"]:
        name = det["observer"] + ("_loss" if det.get("statistic") == "loss" else "")
        for p in det["populations"]:
            c = p["calibration"]
            loss = next(k for k in p["classes"] if k["class"] == "loss")
            unit = "" if det["unit"] == "1" else " " + det["unit"]
            th = "none in the grid" if c["threshold"] is None else f"{g(c['threshold'])}{unit}"
            rows.append([name, p["condition"], th, ci(c["held_out_per_run"], 2), ci(loss["detection"], 2), f(loss["roc"]["auc"]), spread(loss["delay"])])
    return table(["detector", "population", "calibrated threshold", "held-out P(false alarm per run)", "P(detect a loss)", "AUC", "delay median / p90 / max, s"], rows)


def main(argv=None) -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("evaluate", type=Path)
    p.add_argument("sweep", type=Path, nargs="?")
    p.add_argument("--mujoco", action="store_true", help="the two arguments are the ftc-plant and MuJoCo outputs of paper-robust-mujoco")
    p.add_argument("--adaptive", action="store_true", help="the argument is the output of paper-robust-adaptive")
    p.add_argument("--identification", action="store_true", help="the argument is the output of paper-identification")
    p.add_argument("--loss", action="store_true", help="the argument is the output of paper-robust-loss")
    p.add_argument("--mujoco-adaptive", action="store_true", help="the two arguments are the ftc-plant and MuJoCo outputs of paper-robust-mujoco-adaptive")
    p.add_argument("--mujoco-hours", action="store_true", help="the argument is the MuJoCo output of mujoco-healthy-hours")
    p.add_argument("--book")
    p.add_argument("--print", action="store_true")
    a = p.parse_args(argv)
    if a.identification or a.loss:
        r = load_json(a.evaluate / "report.json")
        blocks = {"identification-campaign": identification(r)} if a.identification else {"detection-loss-statistic": loss_statistic(r)}
        for name, text in blocks.items():
            if a.print:
                print(f"[{name}]\n{text}\n")
            else:
                write(book_dir(a.book), "results/identification.md", name, text)
        return
    if a.mujoco_hours:
        blocks = {"detection-mujoco-hours": healthy_hours(a.evaluate)}
    elif a.mujoco_adaptive:
        blocks = {"detection-mujoco-adaptive": adaptive_on_plants(a.evaluate, a.sweep)}
    elif a.adaptive:
        blocks = {"detection-adaptive": fixed_and_adaptive(load_json(a.evaluate / "report.json"))}
    elif a.mujoco:
        blocks = {"detection-mujoco": plants(a.evaluate, a.sweep)}
    else:
        r = load_json(a.evaluate / "report.json")
        blocks = {"detection-configured": configured(r), "detection-calibrated": calibrated(r), "detection-classes": classes(r), "detection-speed": speed(a.evaluate, a.sweep, r)}
    for name, text in blocks.items():
        if a.print:
            print(f"[{name}]\n{text}\n")
        else:
            write(book_dir(a.book), PAGE, name, text)


if __name__ == "__main__":
    main()
