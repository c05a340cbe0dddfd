"""Computed-torque control written in Python, in the library's closed loop.

    python python/examples/ctc_in_python.py [SCENARIO]

Runs SCENARIO (default paper-fault) once with the built-in CTC and once with the Python CTC
below (same gains, read from the scenario), then prints the largest relative difference
between their metrics (0 when M v is summed in nalgebra's order, as below; about 1e-11 with
numpy's `@`, whose BLAS rounds differently in the last bit and the loop carries that along) and the time per control sample the Python controller costs.
"""

from __future__ import annotations

import sys
import time

import numpy as np

import ftc


def matvec(m: np.ndarray, v: np.ndarray) -> np.ndarray:
    """M v summed column by column, in the order nalgebra sums it (numpy's `@` goes through
    BLAS, whose fused multiply-adds round differently in the last bit)."""
    out = m[:, 0] * v[0]
    for j in range(1, len(v)):
        out = out + m[:, j] * v[j]
    return out


def make_ctc(kp: float, kd: float):
    """tau = M (q_d'' - kd e' - kp e) + C q' + G, as ftc-core's ComputedTorque."""

    def ctc(t, q, qd, reference, nominal):
        e = q - reference.q
        ed = qd - reference.qd
        return matvec(nominal.M, reference.qdd - ed * kd - e * kp) + nominal.bias

    return ctc


def numbers(m, path=""):
    """(path, value) of every number in a metrics dict, for comparison."""
    if isinstance(m, dict):
        for k in sorted(m):
            yield from numbers(m[k], f"{path}.{k}")
    elif isinstance(m, list):
        for i, v in enumerate(m):
            yield from numbers(v, f"{path}[{i}]")
    elif isinstance(m, (int, float)) and not isinstance(m, bool):
        yield path, float(m)


def largest_difference(a: dict, b: dict) -> float:
    """Largest |a - b| / max(|b|, 1e-300) over the numbers of two metrics dicts of one shape."""
    pa, pb = dict(numbers(a)), dict(numbers(b))
    assert pa.keys() == pb.keys(), "metrics differ in shape"
    return max((abs(pa[k] - pb[k]) / max(abs(pb[k]), 1e-300) if pa[k] != pb[k] else 0.0) for k in pa)


def main(scenario_name: str = "paper-fault") -> float:
    s = ftc.Scenario.builtin(scenario_name)
    builtin = ftc.run(s, controller="ctc")
    start = time.perf_counter()
    mine = ftc.run(s, controller=make_ctc(s["controllers.ctc.kp"], s["controllers.ctc.kd"]))
    python_seconds = time.perf_counter() - start
    diff = largest_difference(mine.metrics, builtin.metrics)
    per_sample = (python_seconds - builtin.wall_seconds) / len(mine) * 1e6
    print(f"{scenario_name}: built-in CTC {builtin.wall_seconds:.3f} s, Python CTC {python_seconds:.3f} s for {len(mine)} samples")
    print(f"Python controller overhead: {per_sample:.2f} us per sample")
    print(f"largest relative difference of the metrics: {diff:.3e}")
    return diff


if __name__ == "__main__":
    main(*sys.argv[1:2])
