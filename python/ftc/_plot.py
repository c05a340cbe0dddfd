"""The CLI's single-run figures (``<id>_tracking``, ``_errors``, ``_torques``, ``_estimation``)
drawn with matplotlib, one panel per joint, fault onsets dashed."""

from __future__ import annotations

from typing import Dict


def _pyplot():
    # matplotlib picks a non-interactive backend by itself when there is no display.
    try:
        import matplotlib.pyplot as plt
    except ImportError as e:
        raise ImportError("Result.plot needs matplotlib: pip install matplotlib") from e
    return plt


def _panels(plt, r, title: str):
    fig, axes = plt.subplots(r.dof, 1, sharex=True, figsize=(8, 1.9 * r.dof + 0.8), squeeze=False)
    fig.suptitle(title)
    axes = axes[:, 0]
    for i, ax in enumerate(axes):
        onset = r.fault_onsets[i] if i < len(r.fault_onsets) else None
        if onset is not None:
            ax.axvline(onset, color="0.5", linestyle="--", linewidth=0.8)
        ax.grid(True, linewidth=0.3)
    axes[-1].set_xlabel("t [s]")
    return fig, axes


def run_figures(r, show: bool = False) -> Dict[str, "object"]:
    plt = _pyplot()
    figs = {}
    unit = dict(zip(r.columns, r.units))
    specs = [("tracking", "joint tracking", "q", "q_d"), ("errors", "joint tracking errors", "e", None), ("torques", "control input", "tau", None)]
    for name, title, col, ref in specs:
        fig, axes = _panels(plt, r, f"{r.id}: {title}")
        for i, ax in enumerate(axes, start=1):
            ax.plot(r.t, r[f"{col}{i}"], linewidth=1.0, label=col)
            if ref:
                ax.plot(r.t, r[f"{ref}{i}"], linewidth=0.8, linestyle=":", color="k", label=ref)
            ax.set_ylabel(f"{col}{i} [{unit[f'{col}{i}']}]")
        axes[0].legend(loc="upper right", fontsize="small")
        figs[f"{r.id}_{name}"] = fig
    if r.observers:
        fig, axes = _panels(plt, r, f"{r.id}: estimates of the lumped term")
        for i, ax in enumerate(axes, start=1):
            ax.plot(r.t, r[f"omega{i}"], color="0.5", linewidth=2.0, label="true Omega")
            for o in r.observers:
                ax.plot(r.t, r[f"{o}.omega_hat{i}"], linewidth=0.8, label=o)
            ax.set_ylabel(f"Omega_{i} [rad/s^2]")
        axes[0].legend(loc="upper right", fontsize="small")
        figs[f"{r.id}_estimation"] = fig
    for f in figs.values():
        f.tight_layout()
    if show:
        plt.show()
    return figs
