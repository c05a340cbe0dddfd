"""Speed of the MuJoCo co-simulation against ftc's own plant (the book's results/mujoco numbers).

    nice -n 10 target/venv/bin/python python/benchmarks/cosim_speed.py [--runs 5] [--duration 40]

CTC on the co-simulation study's base (``paper-fault`` on AKB's link table, wrist locked), the
same scenario on both plants, interleaved so that both see the machine in the same state:
per round ftc's plant (``ftc.run``), MuJoCo (``ftc.cosim``), MuJoCo at one RK4 step per 1 ms
sample (``plant_substeps=1``, MuJoCo's timestep 10 times the scenario's sub-step), and MuJoCo's
own cost of the run alone (as many bare ``mj_step`` calls as the run makes, on the
co-simulation's model, from a Python loop: what no co-simulation driving MuJoCo's RK4 at the
scenario's sub-step can beat).
Times are simulation seconds (timing.json's ``simulation_seconds``). Absolute times move
between machines and with their load; the median ratios are what to compare.
"""

from __future__ import annotations

import argparse
import statistics
import time

import numpy as np

import ftc
from ftc._cosim import MujocoPlant
from ftc._cosim_cli import study_base


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--runs", type=int, default=5, help="rounds (ftc, MuJoCo, bare steps); the median is reported")
    p.add_argument("--duration", type=float, default=40.0, help="seconds of simulated time per run")
    a = p.parse_args()
    s = study_base()
    s["timing.duration"] = a.duration
    import mujoco

    bare = MujocoPlant(ftc._native.plant_mjcf(s))
    steps = round(a.duration / float(s["timing.sample_period"])) * int(s["timing.plant_substeps"])
    own_t, muj_t, bare_t, coarse_t = [], [], [], []
    for i in range(a.runs):
        own = ftc.run(s, controller="ctc")
        muj = ftc.cosim(s, controller="ctc")
        coarse = ftc.cosim(s, controller="ctc", plant_substeps=1)
        coarse_t.append(coarse.wall_seconds)
        bare.reset()
        bare.data.qpos[:] = [muj[f"q{j}"][0] for j in (1, 2, 3)]  # then a free swing: the cost does not depend on the state
        m, d, step = bare.model, bare.data, mujoco.mj_step
        t0 = time.perf_counter()
        for _ in range(steps):
            step(m, d)
        bare_t.append(time.perf_counter() - t0)
        own_t.append(own.wall_seconds)
        muj_t.append(muj.wall_seconds)
        print(f"round {i + 1}: ftc plant {own_t[-1]:.3f} s, MuJoCo {muj_t[-1]:.3f} s ({muj_t[-1] / own_t[-1]:.2f}x), at one step per sample {coarse_t[-1]:.3f} s ({coarse_t[-1] / own_t[-1]:.2f}x), {steps} bare mj_step {bare_t[-1]:.3f} s ({bare_t[-1] / own_t[-1]:.2f}x)", flush=True)
    rms = lambda other: max(float(np.sqrt(np.mean((own[f"e{j}"] - other[f"e{j}"]) ** 2))) for j in (1, 2, 3))
    ratio = statistics.median(m / o for m, o in zip(muj_t, own_t))
    coarse_ratio = statistics.median(m / o for m, o in zip(coarse_t, own_t))
    floor = statistics.median(b / o for b, o in zip(bare_t, own_t))
    print(f"median over {a.runs} rounds: ftc plant {statistics.median(own_t):.3f} s, MuJoCo {statistics.median(muj_t):.3f} s; MuJoCo / ftc {ratio:.2f}x, at one RK4 step per sample {coarse_ratio:.2f}x (bare mj_step alone {floor:.2f}x)")
    print(f"largest RMS difference of the joint errors from ftc's plant: {rms(muj):.3e} rad; at one step per sample {rms(coarse):.3e} rad")


if __name__ == "__main__":
    main()
