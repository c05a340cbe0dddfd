#!/usr/bin/env python3
"""How soon the FxTSOSMO can alarm at an adaptive threshold: its travel floor against the margin.

    python3 scripts/book/fxtsosmo_floor_table.py FTC DIR [--book docs/src] [--print]

The FxTSOSMO's estimate is xi' = k sign(e_o), and `ftc bounds --json` gives the least time
(`fxtsosmo_travel`) in which it can move by a level L from a healthy gain state. An adaptive
threshold is the grid value plus the bound of a healthy residual, whose dry-friction part alone
is `sum_j |M^-1(q)|_ij frictionloss_j` on joint i at every state. Its least value over the
configurations (a 5-degree grid of q2 and q3 through `ftc dynamics`; M does not depend on q1)
with the grid's lowest threshold is a level every alarm from xi(t0) = 0 must cross. The table
gives it per joint with the least delay of such an alarm (the travel floor plus the detector's
dwell), for paper-robust-adaptive's uncertainty and detector. DIR holds the intermediate files.
Rewrites block `detection-fxtsosmo-floor` of results/detection.md. Standard library only.
"""
from __future__ import annotations

import json
import math
import subprocess
import tomllib
from pathlib import Path

from _common import ROOT, f, ftc, table, table_main

PAGE = "results/detection.md"
CAMPAIGN = ROOT / "campaigns" / "paper-robust-adaptive.toml"
ROBOT = "puma560-akb"


def inverse(m: list[list[float]]) -> list[list[float]]:
    """Gauss-Jordan with partial pivoting (M is symmetric positive definite, 3 x 3 here)."""
    n = len(m)
    a = [row[:] + [1.0 if i == j else 0.0 for j in range(n)] for i, row in enumerate(m)]
    for c in range(n):
        p = max(range(c, n), key=lambda r: abs(a[r][c]))
        a[c], a[p] = a[p], a[c]
        pivot = a[c][c]
        a[c] = [v / pivot for v in a[c]]
        for r in range(n):
            if r != c:
                factor = a[r][c]
                a[r] = [v - factor * w for v, w in zip(a[r], a[c])]
    return [row[n:] for row in a]


def friction_margin_floor(binary: str, frictionloss: list[float]) -> list[float]:
    """Per joint, the least dry-friction part of the acceleration bound over the grid."""
    grid = [math.radians(d) for d in range(-180, 181, 5)]
    lines = "".join(json.dumps({"q": [0.0, q2, q3], "qd": [0.0] * 3, "qdd": [0.0] * 3}) + "\n" for q2 in grid for q3 in grid)
    p = subprocess.run([binary, "dynamics", "--robot", ROBOT], input=lines, capture_output=True, text=True, check=True)
    floor = [math.inf] * 3
    for line in p.stdout.splitlines():
        inv = inverse(json.loads(line)["M"])
        for i in range(3):
            floor[i] = min(floor[i], sum(abs(inv[i][j]) * frictionloss[j] for j in range(3)))
    return floor


def least_time(rows: list, level: float, column: int) -> float | None:
    """The floor at the largest tabulated level not above `level` (so still a floor)."""
    below = [r for r in rows if r[0] <= level + 1e-12]
    return below[-1][1][column] if below else 0.0


def fxtsosmo_floor(binary: str, out: Path) -> str:
    out.mkdir(parents=True, exist_ok=True)
    spec = tomllib.loads(CAMPAIGN.read_text())
    frictionloss = spec["uncertainty"]["frictionloss"]
    detector = next(d for d in spec["detectors"] if d["observer"] == "fxtsosmo" and d.get("threshold_mode") == "adaptive")
    grid_floor = min(detector["thresholds"])
    scenario = tomllib.loads(ftc(binary, "evaluate", str(CAMPAIGN), "--show-run", "0"))
    dwell = scenario["detection"]["dwell"]
    bounds_path = out / "bounds-paper-fault.json"
    bounds_path.write_text(ftc(binary, "bounds", "--scenario", "paper-fault", "--json"))
    travel = json.loads(bounds_path.read_text())["fxtsosmo_travel"]
    margins = friction_margin_floor(binary, frictionloss)
    rho = travel["rho"]
    rows = []
    for i, m in enumerate(margins):
        level = grid_floor + m
        times = [least_time(travel["rows"], level, c) for c in range(len(rho))]
        rows.append([str(i + 1), f(m, 2), f(level, 2)] + ["-" if t is None else f(t + dwell, 3) for t in times])
    head = ["joint", "dry-friction part of the bound, least over the configurations, rad/s^2", f"level to cross (+ the grid's {grid_floor:g})"] + [f"least alarm delay, s, rho(t0) = {r:g}" for r in rho]
    covered = next((r[0] for r in reversed(travel["rows"]) if r[1][0] is not None and r[1][0] + dwell <= 0.1 + 1e-12), None)
    note = (
        f"\n\nFrom k = {travel['k']:.3f} rad/s^3 and |w_eq| = {travel['w_eq']:g} rad/s^3 (`ftc bounds`; the delay adds the detector's {dwell:g} s dwell). "
        f"To alarm within 100 ms from rho(t0) = 0 the estimate can cover at most {f(covered, 2)} rad/s^2."
    )
    return table(head, rows) + note


def main(argv=None) -> None:
    table_main(__doc__, PAGE, "detection-fxtsosmo-floor", fxtsosmo_floor, argv)


if __name__ == "__main__":
    main()
