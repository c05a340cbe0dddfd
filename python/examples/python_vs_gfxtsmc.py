"""From `import ftc` to a figure: a controller written in Python against the built-in GFxTSMC
under the paper's faults (`paper-fault`).

    python python/examples/python_vs_gfxtsmc.py [OUT.png]     (default target/python_vs_gfxtsmc.png)

The Python controller is computed torque with a fault estimate: the FxTSMO observer is
attached as a monitor, but a Python controller receives no compensation, so it estimates
the lumped fault itself from the last two samples (a one-step disturbance observer:
Omega ~ (qd_k - qd_{k-1}) / h - nominal acceleration of the previous torque) and subtracts
it. With the scenario's noise-free measurements this tracks far better than plain CTC after
the faults and about as well as GFxTSMC (RMS 20-40 s, mrad: 0.19 / 0.07 / 0.04 against
GFxTSMC's 0.07 / 0.51 / 0.04 and CTC's 78 / 24 / 14); a differentiated velocity would not
survive sensor noise, which the sliding-mode observers are built for.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

import ftc

ROOT = Path(__file__).resolve().parents[2]


def ctc_with_fault_estimate(kp: float, kd: float, h: float, smoothing: float = 0.2):
    """CTC plus a low-passed one-step estimate of the lumped term Omega (rad/s^2)."""
    state = {"qd": None, "a_nom": None, "omega": None}

    def controller(t, q, qd, reference, nominal):
        if state["qd"] is not None:
            raw = (qd - state["qd"]) / h - state["a_nom"]
            state["omega"] = raw if state["omega"] is None else state["omega"] + smoothing * (raw - state["omega"])
        omega = state["omega"] if state["omega"] is not None else np.zeros_like(q)
        v = reference.qdd - kd * (qd - reference.qd) - kp * (q - reference.q) - omega
        tau = nominal.M @ v + nominal.bias
        state["qd"] = qd.copy()
        state["a_nom"] = np.linalg.solve(nominal.M, tau - nominal.bias)
        return tau

    return controller


def main(out: str = str(ROOT / "target" / "python_vs_gfxtsmc.png")) -> Path:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    s = ftc.Scenario.builtin("paper-fault")
    kp, kd, h = s["controllers.ctc.kp"], s["controllers.ctc.kd"], s["timing.sample_period"]
    runs = {
        "Python: CTC + one-step fault estimate": ftc.run(s, controller=ctc_with_fault_estimate(kp, kd, h), monitors=["fxtsmo"]),
        "built-in GFxTSMC (FxTSOSMO)": ftc.run(s, controller="gfxtsmc"),
        "built-in CTC": ftc.run(s, controller="ctc"),
    }
    fig, axes = plt.subplots(s.dof, 1, sharex=True, figsize=(9, 7))
    for i, ax in enumerate(axes, start=1):
        for label, r in runs.items():
            ax.plot(r.t, 1e3 * r[f"e{i}"], linewidth=0.9, label=label)
        for t0 in {f["onset"] for f in s["faults"] if f["joint"] == i}:
            ax.axvline(t0, color="0.5", linestyle="--", linewidth=0.8)
        ax.set_ylabel(f"e{i} [mrad]")
        ax.set_ylim(-20, 20)
        ax.grid(True, linewidth=0.3)
    axes[0].legend(loc="upper right", fontsize="small")
    axes[-1].set_xlabel("t [s]")
    fig.suptitle("paper-fault: joint tracking errors (faults dashed)")
    fig.tight_layout()
    path = Path(out)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=120)
    for label, r in runs.items():
        rms = [r.metrics["tracking_rms"][j][2] for j in range(s.dof)]
        print(f"{label:<40} RMS error 20-40 s [mrad]: " + ", ".join(f"{1e3 * x:.3f}" for x in rms))
    print(f"wrote {path}")
    return path


if __name__ == "__main__":
    main(*sys.argv[1:2])
