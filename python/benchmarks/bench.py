"""Speed of the Python front, as a table (the README's numbers).

    target/venv/bin/python python/benchmarks/bench.py [--ftc-bin target/release/ftc]

* 6-joint `puma560` rnea on one state from Python (target <= 1.25 us per call), and on a
  batch of 10^4 states (target <= 0.3 us per state);
* `ftc.run(paper-fault)` against the CLI's simulation time of the same run (timing.json's
  simulation_seconds; target within 10 %);
* the per-sample cost of a controller written in Python (CTC) over the built-in CTC;
* `OnlineController.step` from Python (target <= 3 us per call).
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import tempfile
import timeit
from pathlib import Path
from types import SimpleNamespace

import numpy as np

import ftc

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "python" / "examples"))
from ctc_in_python import make_ctc  # noqa: E402


def best(stmt, number, repeat=7):
    """Best time per call over `repeat` rounds of `number` calls, s."""
    return min(timeit.repeat(stmt, number=number, repeat=repeat)) / number


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--ftc-bin", default=str(ROOT / "target" / "release" / "ftc"))
    p.add_argument("--runs", type=int, default=7, help="repetitions of each 40 s run (best is kept)")
    a = p.parse_args()
    rows = []

    robot = ftc.Robot.builtin("puma560")
    rng = np.random.default_rng(1)
    q, qd, qdd = (rng.uniform(-1, 1, 6) for _ in range(3))
    single = best(lambda: robot.rnea(q, qd, qdd), 20000)
    rows.append(("puma560 rnea, one state", f"{single * 1e6:.3f} us / call", "<= 1.25 us"))
    Q, QD, QDD = (rng.uniform(-1, 1, (10_000, 6)) for _ in range(3))
    batch = best(lambda: robot.rnea(Q, QD, QDD), 20)
    rows.append(("puma560 rnea, batch of 10^4", f"{batch / 1e4 * 1e6:.3f} us / state", "<= 0.3 us"))
    mbatch = best(lambda: robot.mass_matrix(Q), 20)
    rows.append(("puma560 mass_matrix, batch of 10^4", f"{mbatch / 1e4 * 1e6:.3f} us / state", "-"))

    online = ftc.OnlineController("paper-fault")
    q0, qd0 = np.array([-0.1, 1.0, 0.1]), np.zeros(3)
    clock = iter(range(10**9))
    step = best(lambda: online.step(next(clock) * 1e-3, q0, qd0), 20000)
    rows.append(("OnlineController.step (GFxTSMC + FxTSOSMO + FxTSMO monitor)", f"{step * 1e6:.3f} us / call", "<= 3 us"))

    s = ftc.Scenario.builtin("paper-fault")
    py_runs, cli_sim = [], []
    with tempfile.TemporaryDirectory() as d:
        for _ in range(a.runs):  # alternated, so that a change of load on the machine hits both
            py_runs.append(ftc.run(s).wall_seconds)
            subprocess.run([a.ftc_bin, "run", "--scenario", "paper-fault", "--out", d, "--no-figures"], check=True, capture_output=True)
            cli_sim.append(json.loads((Path(d) / "timing.json").read_text())["runs"][0]["simulation_seconds"])
    py_sim = min(py_runs)
    ratio = py_sim / min(cli_sim)
    rows.append(("ftc.run(paper-fault) simulation", f"{py_sim * 1e3:.1f} ms (CLI {min(cli_sim) * 1e3:.1f} ms, x{ratio:.3f})", "within 10 %"))

    def per_sample(controller):
        """Best wall time per recorded sample of a run, s."""
        return min(r.wall_seconds / len(r) for r in (ftc.run(s, controller=controller) for _ in range(a.runs)))

    builtin = per_sample("ctc")
    ctc = make_ctc(s["controllers.ctc.kp"], s["controllers.ctc.kd"])
    python = per_sample(ctc)
    rows.append(("Python CTC in the loop, overhead", f"{(python - builtin) * 1e6:.2f} us / sample ({python * 1e6:.2f} vs built-in {builtin * 1e6:.2f} us)", "-"))
    # the controller's own numpy work, called directly: the rest is the loop's call and arguments
    v = np.full(3, 0.1)
    ref, nom = SimpleNamespace(q=v, qd=v, qdd=v), SimpleNamespace(M=np.eye(3), bias=v)
    body = best(lambda: ctc(0.0, v, v, ref, nom), 20000)
    rows.append(("  of which the CTC body (numpy)", f"{body * 1e6:.2f} us; call, GIL and arguments {(python - builtin - body) * 1e6:.2f} us", "-"))

    w = [max(len(r[i]) for r in rows + [("what", "measured", "target")]) for i in range(3)]
    line = lambda r: "| " + " | ".join(c.ljust(w[i]) for i, c in enumerate(r)) + " |"  # noqa: E731
    print(line(("what", "measured", "target")))
    print("|" + "|".join("-" * (x + 2) for x in w) + "|")
    for r in rows:
        print(line(r))


if __name__ == "__main__":
    main()
