#!/usr/bin/env python3
"""Regenerates every measured table of the book from ftc's own output.

    python3 scripts/book/regenerate.py --ftc target/release/ftc [--only NAME ...] [--python PY] [--keep DIR]

Runs the ftc commands each generator needs into a temporary folder (or DIR with --keep) and
rewrites the blocks between `<!-- generated: BLOCK (COMMAND) -->` and `<!-- end generated -->`
in docs/src. NAME is a generator (below) or one of its blocks. `cosim` needs a Python with the
`ftc` package and `mujoco` (--python; skipped without it), `topp` one with `toppra`. Standard library only.

Generator            ftc commands                                                blocks
paper                ftc paper --out P --no-figures                              paper-rms paper-cartesian paper-chatter paper-estimation paper-detection identification paper-limit-violations
claims               ftc paper, ftc observer-study, ftc run (paper-fault-literal: ctc, nftsmc)   paper-claims observer-study
robustness           ftc robustness --out R --no-figures                         robustness-limits robustness-sensor robustness-accommodation robustness-degradation
topp                 ftc robustness --group degradation; python -m ftc.topp       robustness-topp
baselines            ftc run --scenario paper-fault --controller LAW (11 runs)   baselines-paper-fault
other-arms           ftc run --scenario ARM --controller LAW (6 runs)            other-arms
benchmark            ftc benchmark --out B (about 10 minutes on 2 cores)          benchmark-conditions benchmark-tuning benchmark-tracking benchmark-rankings benchmark-wins benchmark-detection
bounds               ftc settle --out S; ftc bounds --scenario paper-fault --json  bounds-paper-fault settle-comparison settle-closed-loop
limits               ftc scenario show paper-fault; ftc run FILE (13 cases)      limits-cases
sensor               ftc scenario show paper-fault; ftc run FILE (7 cases)       sensor-kinds
identification-window  ftc scenario show paper-fault; ftc run FILE (2 cases)     identification-window
cosim                python -m ftc.cosim --study --out C                         cosim-study
detection            ftc sweep sweeps/fault-1000.toml; ftc evaluate campaigns/paper-robust.toml   detection-configured detection-calibrated detection-classes detection-speed
detection-mujoco     ftc evaluate campaigns/paper-robust-mujoco.toml; ftc.evaluate(plant="mujoco")  detection-mujoco
detection-adaptive   ftc evaluate campaigns/paper-robust-adaptive.toml              detection-adaptive
detection-floor      ftc bounds --scenario paper-fault --json; ftc dynamics (a configuration grid)  detection-fxtsosmo-floor
detection-mujoco-adaptive  ftc evaluate campaigns/paper-robust-mujoco-adaptive.toml; ftc.evaluate(plant="mujoco")  detection-mujoco-adaptive
detection-mujoco-hours  ftc.evaluate(campaigns/mujoco-healthy-hours.toml, plant="mujoco", plant_substeps=1)  detection-mujoco-hours
identification-campaign  ftc evaluate campaigns/paper-identification.toml         identification-campaign
loss-statistic       ftc evaluate campaigns/paper-robust-loss.toml                  detection-loss-statistic
isolation            ftc evaluate campaigns/panda-isolation.toml                    detection-isolation
paper-sizes          ftc evaluate campaigns/paper-sizes.toml; each loss run again alone  detection-paper-sizes detection-loss-margin
"""
from __future__ import annotations

import argparse
import subprocess
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from _common import BOOK, ROOT, ftc  # noqa: E402

GENERATORS: dict[str, list[str]] = {
    "paper": ["paper-rms", "paper-cartesian", "paper-chatter", "paper-estimation", "paper-detection", "identification", "paper-limit-violations"],
    "claims": ["paper-claims", "observer-study"],
    "robustness": ["robustness-limits", "robustness-sensor", "robustness-accommodation", "robustness-degradation"],
    "topp": ["robustness-topp"],
    "baselines": ["baselines-paper-fault"],
    "other-arms": ["other-arms"],
    "benchmark": ["benchmark-conditions", "benchmark-tuning", "benchmark-tracking", "benchmark-rankings", "benchmark-wins", "benchmark-detection"],
    "bounds": ["bounds-paper-fault", "settle-comparison", "settle-closed-loop"],
    "limits": ["limits-cases"],
    "sensor": ["sensor-kinds"],
    "identification-window": ["identification-window"],
    "cosim": ["cosim-study"],
    "detection": ["detection-configured", "detection-calibrated", "detection-classes", "detection-speed"],
    "detection-mujoco": ["detection-mujoco"],
    "detection-mujoco-adaptive": ["detection-mujoco-adaptive"],
    "detection-mujoco-hours": ["detection-mujoco-hours"],
    "detection-adaptive": ["detection-adaptive"],
    "detection-floor": ["detection-fxtsosmo-floor"],
    "identification-campaign": ["identification-campaign"],
    "loss-statistic": ["detection-loss-statistic"],
    "isolation": ["detection-isolation"],
    "paper-sizes": ["detection-paper-sizes", "detection-loss-margin"],
}


# The MuJoCo generators: campaign, detection_tables flag, MuJoCo's RK4 steps per sample (None:
# the scenario's) and whether the same campaign runs on ftc's plant beside it. The healthy hours
# take one step per sample (1 ms): at the scenario's ten they would take about 1.8 h on 2 cores
# (paper-robust-mujoco ran 5 simulated s per s there); ftc's plant has its own healthy hours in
# paper-robust-adaptive.
MUJOCO: dict[str, tuple[str, str, int | None, bool]] = {
    "detection-mujoco": ("paper-robust-mujoco", "--mujoco", None, True),
    "detection-mujoco-adaptive": ("paper-robust-mujoco-adaptive", "--mujoco-adaptive", None, True),
    "detection-mujoco-hours": ("mujoco-healthy-hours", "--mujoco-hours", 1, False),
}


def block_names() -> set[str]:
    return {b for bs in GENERATORS.values() for b in bs}


def selected(only: list[str] | None) -> list[str]:
    if not only:
        return list(GENERATORS)
    out = []
    for name in only:
        group = name if name in GENERATORS else next((g for g, bs in GENERATORS.items() if name in bs), None)
        if group is None:
            sys.exit(f"regenerate: unknown generator or block '{name}'; generators: {', '.join(GENERATORS)}")
        if group not in out:
            out.append(group)
    return out


class Outputs:
    """Runs each ftc command once, on demand, into TMP."""

    def __init__(self, binary: str, tmp: Path, python: str | None):
        self.binary, self.tmp, self.python = binary, tmp, python
        self.done: dict[str, Path] = {}

    def get(self, key: str, *args: str) -> Path:
        if key not in self.done:
            out = self.tmp / key
            t = time.monotonic()
            print(f"running: ftc {' '.join(args)} --out {out}", flush=True)
            ftc(self.binary, *args, "--out", str(out))
            print(f"  {time.monotonic() - t:.1f} s", flush=True)
            self.done[key] = out
        return self.done[key]

    def paper(self) -> Path:
        return self.get("paper", "paper", "--no-figures")


def run(group: str, o: Outputs, book: Path) -> None:
    b = ["--book", str(book)]
    if group == "paper":
        import paper_tables

        paper_tables.main([str(o.paper())] + b)
    elif group == "claims":
        import claims

        obs = o.get("observer-study", "observer-study")
        lc = o.get("literal-ctc", "run", "--scenario", "paper-fault-literal", "--controller", "ctc", "--no-figures")
        ln = o.get("literal-nftsmc", "run", "--scenario", "paper-fault-literal", "--controller", "nftsmc", "--no-figures")
        claims.main([str(o.paper()), str(obs), str(lc), str(ln)] + b)
    elif group == "robustness":
        import robustness_tables

        robustness_tables.main([str(o.get("robustness", "robustness", "--no-figures"))] + b)
    elif group == "topp":
        if not o.python:
            print("skipped: topp (give --python PY, a Python with the ftc package and toppra)")
            return
        import topp_table

        study = o.get("robustness-degradation", "robustness", "--group", "degradation", "--no-figures")
        anchor = o.tmp / "topp.json"
        print(f"running: {o.python} -m ftc.topp {study / 'study.json'} --out {anchor}", flush=True)
        subprocess.run([o.python, "-m", "ftc.topp", str(study / "study.json"), "--out", str(anchor)], check=True, stdout=subprocess.DEVNULL)
        topp_table.main([str(anchor)] + b)
    elif group == "baselines":
        import baselines_table

        baselines_table.main([o.binary, str(o.tmp / "baselines")] + b)
    elif group == "other-arms":
        import other_arms_table

        other_arms_table.main([o.binary, str(o.tmp / "other-arms")] + b)
    elif group == "benchmark":
        import benchmark_tables

        benchmark_tables.main([str(o.get("benchmark", "benchmark"))] + b)
    elif group == "bounds":
        import settle_tables

        settle = o.get("settle", "settle")
        bounds = o.tmp / "bounds-paper-fault.json"
        bounds.write_text(ftc(o.binary, "bounds", "--scenario", "paper-fault", "--json"))
        settle_tables.main([str(settle), str(bounds)] + b)
    elif group == "limits":
        import limits_cases

        limits_cases.main([o.binary, str(o.tmp / "limits")] + b)
    elif group == "sensor":
        import sensor_table

        sensor_table.main([o.binary, str(o.tmp / "sensor")] + b)
    elif group == "identification-window":
        import identification_window

        identification_window.main([o.binary, str(o.tmp / "identification-window")] + b)
    elif group == "cosim":
        if not o.python:
            print("skipped: cosim (give --python PY, a Python with the ftc package and mujoco)")
            return
        import cosim_table

        out = o.tmp / "cosim"
        print(f"running: {o.python} -m ftc.cosim --study --out {out}", flush=True)
        subprocess.run([o.python, "-m", "ftc.cosim", "--study", "--out", str(out)], check=True, stdout=subprocess.DEVNULL)
        cosim_table.main([str(out)] + b)
    elif group == "detection":
        import detection_tables

        # The sweep just before the campaign, on the same machine: their speeds compare.
        sweep = o.get("fault-1000", "sweep", str(ROOT / "sweeps" / "fault-1000.toml"))
        campaign = o.get("paper-robust", "evaluate", str(ROOT / "campaigns" / "paper-robust.toml"))
        detection_tables.main([str(campaign), str(sweep)] + b)
    elif group in MUJOCO:
        if not o.python:
            print(f"skipped: {group} (give --python PY, a Python with the ftc package, mujoco and dask)")
            return
        import detection_tables

        name, flag, substeps, with_ftc = MUJOCO[group]
        spec = ROOT / "campaigns" / f"{name}.toml"
        on_ftc = o.get(f"{name}-ftc", "evaluate", str(spec)) if with_ftc else None
        on_mujoco = o.tmp / f"{name}-mujoco"
        # Two worker processes: MuJoCo's runs go through Python, one per process at a time.
        script = (
            "import sys, distributed, ftc\n"
            "substeps = None if sys.argv[3] == 'None' else int(sys.argv[3])\n"
            "with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=':0') as c, distributed.Client(c) as client:\n"
            "    ftc.evaluate(sys.argv[1], sys.argv[2], client=client, plant='mujoco', plant_substeps=substeps, progress=False)\n"
        )
        print(f"running: {o.python} ftc.evaluate({spec.name}, plant='mujoco') into {on_mujoco}", flush=True)
        subprocess.run([o.python, "-c", script, str(spec), str(on_mujoco), str(substeps)], check=True)
        detection_tables.main([flag] + ([] if on_ftc is None else [str(on_ftc)]) + [str(on_mujoco)] + b)
    elif group == "detection-adaptive":
        import detection_tables

        out = o.get("paper-robust-adaptive", "evaluate", str(ROOT / "campaigns" / "paper-robust-adaptive.toml"))
        detection_tables.main(["--adaptive", str(out)] + b)
    elif group == "detection-floor":
        import fxtsosmo_floor_table

        fxtsosmo_floor_table.main([o.binary, str(o.tmp / "detection-floor")] + b)
    elif group == "identification-campaign":
        import detection_tables

        out = o.get("paper-identification", "evaluate", str(ROOT / "campaigns" / "paper-identification.toml"))
        detection_tables.main(["--identification", str(out)] + b)
    elif group == "loss-statistic":
        import detection_tables

        out = o.get("paper-robust-loss", "evaluate", str(ROOT / "campaigns" / "paper-robust-loss.toml"))
        detection_tables.main(["--loss", str(out)] + b)
    elif group == "isolation":
        import isolation_table

        out = o.get("panda-isolation", "evaluate", str(ROOT / "campaigns" / "panda-isolation.toml"))
        isolation_table.main([str(out)] + b)
    elif group == "paper-sizes":
        import loss_margin_table
        import paper_sizes_table

        out = o.get("paper-sizes", "evaluate", str(ROOT / "campaigns" / "paper-sizes.toml"))
        paper_sizes_table.main([str(out)] + b)
        loss_margin_table.main([o.binary, str(out)] + b)


def main(argv=None) -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0], formatter_class=argparse.RawDescriptionHelpFormatter, epilog=__doc__.split("\n\n", 2)[2])
    p.add_argument("--ftc", required=True, help="the ftc binary (e.g. target/release/ftc)")
    p.add_argument("--only", nargs="+", metavar="NAME", help="only these generators or blocks")
    p.add_argument("--python", help="a Python with the ftc package and mujoco, for `cosim`")
    p.add_argument("--keep", type=Path, help="write the ftc outputs here instead of a temporary folder")
    p.add_argument("--book", type=Path, default=BOOK, help="the book's src folder (default docs/src)")
    a = p.parse_args(argv)
    groups = selected(a.only)
    if a.keep:
        a.keep.mkdir(parents=True, exist_ok=True)
        o = Outputs(a.ftc, a.keep, a.python)
        for gname in groups:
            run(gname, o, a.book)
    else:
        with tempfile.TemporaryDirectory(prefix="ftc-book-") as tmp:
            o = Outputs(a.ftc, Path(tmp), a.python)
            for gname in groups:
                run(gname, o, a.book)


if __name__ == "__main__":
    main()
