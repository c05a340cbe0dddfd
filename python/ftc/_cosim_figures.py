"""Figures of the MuJoCo study: tracking RMS (last window) and torque chatter per case,
controller and plant (ftc's plant hatched beside MuJoCo's)."""

from __future__ import annotations

import pathlib
from typing import Dict, List

import numpy as np


def _num(x) -> float:
    return np.nan if x is None else float(x)


def study_figures(records: List[Dict], out: pathlib.Path) -> List[pathlib.Path]:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    out.mkdir(parents=True, exist_ok=True)
    cases = list(dict.fromkeys(r["case"] for r in records))
    ctrls = list(dict.fromkeys(r["controller"] for r in records))
    get = {(r["case"], r["controller"], r["plant"]): r for r in records}
    written = []
    for name, ylabel, value in [
        ("tracking_rms", "RMS tracking error, 20-40 s (rad)", lambda r, j: _num(r["tracking_rms"][j][-1]) if r["completed"] else np.nan),
        ("torque_chatter", "torque chatter (N m)", lambda r, j: _num(r["torque_chatter"][j])),
    ]:
        n_j = len(records[0]["tracking_rms"])
        fig, axes = plt.subplots(1, n_j, figsize=(4.2 * n_j, 3.6), sharey=True)
        width = 0.8 / (2 * len(ctrls))
        for j, ax in enumerate(np.atleast_1d(axes)):
            for k, c in enumerate(ctrls):
                for p, plant in enumerate(["ftc", "mujoco"]):
                    x = np.arange(len(cases)) + (2 * k + p - len(ctrls)) * width + width / 2
                    y = [value(get[(cs, c, plant)], j) if (cs, c, plant) in get else np.nan for cs in cases]
                    ax.bar(x, y, width, color=f"C{k}", hatch="//" if plant == "ftc" else None, alpha=0.6 if plant == "ftc" else 1.0, label=f"{c} ({plant})" if j == 0 else None)
            ax.set_xticks(np.arange(len(cases)), cases)
            if any(np.isfinite(b.get_height()) and b.get_height() > 0 for b in ax.patches):
                ax.set_yscale("log")
            ax.set_title(f"joint {j + 1}")
            ax.grid(True, axis="y", alpha=0.3)
        np.atleast_1d(axes)[0].set_ylabel(ylabel)
        fig.legend(loc="upper center", ncol=2 * len(ctrls), fontsize=7, frameon=False)
        fig.tight_layout(rect=(0, 0, 1, 0.88))
        for ext in ("png", "svg"):
            path = out / f"{name}.{ext}"
            fig.savefig(path, dpi=150)
            written.append(path)
        plt.close(fig)
    return written
