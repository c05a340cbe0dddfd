"""How much time a path needs at least: TOPP-RA's time-optimal parameterization of a
scenario's reference under torque limits, the anchor for ftc's online time scaling.

The constraint is ftc's own plant, faults included, through ``path_torque_terms``: at each
path point the commanded torque is ``a s'' + b s'^2 + c``; TOPP-RA (Pham and Pham, IEEE T-RO
2018; the ``toppra`` package) finds the fastest s(t) with ``|tau_i| <= limit_i``. The faults
change with time and TOPP-RA's constraints with the path only, so the anchor takes them fully
developed from the start, each additive signal at whichever sign of its envelope is worse:
the least time of the path on the faulted arm whatever the fault's phase when the arm gets
there.

    python -m ftc.topp STUDY.json --out TOPP.json    # STUDY: `ftc robustness`'s study.json
"""

from __future__ import annotations

import argparse
import json
import math
from pathlib import Path
from typing import Any, Dict, Optional, Sequence, Union

import numpy as np

from . import _native
from ._native import Scenario

#: Path points per second of path: TOPP-RA's grid (0.02 s of path between points).
POINTS_PER_SECOND = 50


def path_terms(scenario: Union[Scenario, str, Path], s: Sequence[float], fault_time: Optional[Sequence[float]] = None) -> Dict[str, np.ndarray]:
    """q, q_s, q_ss and the canonical a, b, c of the scenario's path at ``s``, each (n, dof)."""
    return _native.path_torque_terms(scenario, [float(v) for v in s], None if fault_time is None else [float(v) for v in fault_time])


def _constraint(terms: Dict[str, np.ndarray], limits: np.ndarray):
    import toppra.constraint as tc

    class FaultedTorque(tc.LinearConstraint):
        """|a s'' + b s'^2 + c| <= limit, a, b, c given at TOPP-RA's gridpoints."""

        def __init__(self) -> None:
            super().__init__()
            self.identical = True
            self.set_discretization_type(tc.DiscretizationType.Collocation)

        def compute_constraint_params(self, path, gridpoints, *args, **kwargs):
            if len(gridpoints) != len(terms["a"]):
                raise ValueError(f"gridpoints: {len(gridpoints)}, expected the {len(terms['a'])} path points the terms were computed at")
            dof = limits.size
            F = np.vstack([np.eye(dof), -np.eye(dof)])
            g = np.concatenate([limits, limits])
            return terms["a"], terms["b"], terms["c"], F, g, None, None

    return FaultedTorque()


#: What `least_time` does with the scenario's actuator faults.
FAULTS = ("none", "losses", "worst", "path_time")

#: A time at which every fault's onset profile has reached 1 (gamma = 1 - exp(-rate (t - onset))
#: or a finished ramp), s.
_DEVELOPED = 1.0e6


def fault_variants(scenario: Scenario, faults: str) -> list:
    """The scenarios whose constraints together are the chosen fault case: ``none`` (faults
    removed), ``losses`` (only the losses of effectiveness, fully developed), ``worst`` (every
    fault fully developed, each additive signal held at +- its envelope: the torque is affine in
    it, so the sign combinations bound every phase), ``path_time`` (the faults as given)."""
    if faults not in FAULTS:
        raise ValueError(f"faults: {faults!r}: expected one of {', '.join(FAULTS)}")
    if faults == "path_time":
        return [scenario]
    envelopes = _native.fault_envelopes(scenario)
    kept = [(dict(f), e) for f, e in zip(scenario["faults"], envelopes) if faults != "none" and (faults == "worst" or f["kind"] == "loss_of_effectiveness")]
    additive = [i for i, (_, e) in enumerate(kept) if e is not None]
    variants = []
    for signs in (np.array(np.meshgrid(*[[1.0, -1.0]] * len(additive))).reshape(len(additive), -1).T if additive else [()]):
        table = [dict(f) for f, _ in kept]
        for i, sign in zip(additive, signs):
            table[i]["signal"] = {"offset": float(sign) * kept[i][1], "terms": []}
        v = scenario.copy()
        v["faults"] = table
        variants.append(v)
    return variants


def least_time(scenario: Union[Scenario, str, Path], limits: Sequence[float], *, faults: str = "worst", duration: Optional[float] = None, start_speed: float = 1.0, end_speed: float = 1.0, points_per_second: int = POINTS_PER_SECOND, profile: bool = False) -> Dict[str, Any]:
    """TOPP-RA on ``scenario``'s path from s = 0 to ``duration`` (None: the scenario's) under
    ``|tau_i| <= limits_i`` on the arm ``faults`` makes of it (see `fault_variants`; ``path_time``
    values each fault at the path point's own time, which is the clock's only at the
    reference's speed), starting and ending at path speed ``start_speed``/``end_speed`` (1: the
    reference's own timing). Returns

    - ``time``: the least time for the whole path, s (None: no parameterization exists);
    - ``infeasible_from``: the first path point where no path speed and acceleration fit the
      limits (None: none);
    - ``reachable_until``: how far along the path a motion from ``start_speed`` can get at all;
    - ``slowest_speed``: the optimal profile's smallest path speed (None when infeasible);
    - ``hold_fits``: the fraction of path points where holding still (s' = s'' = 0) fits;
    - with ``profile``, ``s``, ``speed`` (s' at each point) and ``acceleration`` (s'' on each
      interval) of the optimal motion, lists (None when infeasible).
    """
    import toppra

    sc = scenario if isinstance(scenario, Scenario) else Scenario.load(Path(scenario))
    limit = np.asarray(limits, dtype=float)
    if limit.shape != (sc.dof,) or not np.all(np.isfinite(limit)) or np.any(limit <= 0):
        raise ValueError(f"limits: {list(limits)}: expected {sc.dof} finite positive torques, N m")
    if start_speed < 0 or end_speed < 0 or not (math.isfinite(start_speed) and math.isfinite(end_speed)):
        raise ValueError(f"start_speed, end_speed: {start_speed}, {end_speed}: expected finite path speeds >= 0")
    length = float(sc["timing.duration"]) if duration is None else float(duration)
    if not (math.isfinite(length) and length > 0):
        raise ValueError(f"duration: {duration}: expected a positive path length, s")
    s = np.linspace(0.0, length, int(round(points_per_second * length)) + 1)
    at = None if faults == "path_time" else np.full_like(s, _DEVELOPED)
    variants = [path_terms(v, s, at) for v in fault_variants(sc, faults)]
    geometry = toppra.SplineInterpolator(s, variants[0]["q"])
    instance = toppra.algorithm.TOPPRA([_constraint(t, limit) for t in variants], geometry, gridpoints=s, solver_wrapper="seidel")
    feasible = instance.compute_feasible_sets()
    empty = np.flatnonzero(np.isnan(feasible).any(axis=1))
    reachable = instance.compute_reachable_sets(start_speed, start_speed)
    unreachable = np.flatnonzero(np.isnan(reachable).any(axis=1))
    result: Dict[str, Any] = {
        "faults": faults,
        "path_length": length,
        "limits": limit.tolist(),
        "start_speed": start_speed,
        "end_speed": end_speed,
        "points": int(s.size),
        "infeasible_from": float(s[empty[0]]) if empty.size else None,
        "reachable_until": length if not unreachable.size else float(s[max(unreachable[0] - 1, 0)]),
        "time": None,
        "slowest_speed": None,
        "hold_fits": float(np.mean(np.all([np.all(np.abs(t["c"]) <= limit, axis=1) for t in variants], axis=0))),
    }
    sdd, sd, _ = instance.compute_parameterization(start_speed, end_speed)
    solved = sd is not None and np.all(np.isfinite(sd)) and np.all(0.5 * (sd[1:] + sd[:-1]) > 0)
    if solved:
        result["time"] = float(np.sum(np.diff(s) / (0.5 * (sd[1:] + sd[:-1]))))
        result["slowest_speed"] = float(sd.min())
    if profile:
        result.update(s=s.tolist(), speed=sd.tolist() if solved else None, acceleration=sdd.tolist() if solved else None)
    return result


def hold_use(scenario: Scenario, limits: Sequence[float], s: float, faults: str = "worst") -> float:
    """The largest share of its limit a joint needs to hold still at path point ``s`` on the arm
    ``faults`` makes: above 1 no hold fits, near 1 a law has nothing left for feedback."""
    limit = np.asarray(limits, dtype=float)
    return float(max(np.max(np.abs(path_terms(v, [s], [_DEVELOPED])["c"][0]) / limit) for v in fault_variants(scenario, faults)))


def study_anchor(study: Dict[str, Any], scenario: Optional[Union[Scenario, str, Path]] = None) -> Dict[str, Any]:
    """TOPP-RA beside `ftc robustness`'s degradation cases: per limit fraction the least time of
    the path on the healthy arm, with the losses and with every fault at its worst, and what
    each law's time-scaled run reached."""
    sc = scenario if scenario is not None else Scenario.builtin(study["scenario"])
    sc = sc if isinstance(sc, Scenario) else Scenario.load(Path(sc))
    peak = np.asarray(study["peak_torque"], dtype=float)
    scaled = [c for c in study["cases"] if c.get("time_scaling")]
    fractions = sorted({c["limit_fraction"] for c in scaled}, reverse=True)
    rows = []
    for f in [1.0] + [f for f in fractions if f != 1.0]:
        limits = (f * peak).tolist()
        row: Dict[str, Any] = {"limit_fraction": f, "limits": limits}
        for faults in ("none", "losses", "worst"):
            row[faults] = least_time(sc, limits, faults=faults)
        row["ftc"] = [
            {"controller": c["controller"], "completed": c["completed"], "t_end": c["t_end"], **(c.get("scaling") or {}), "hold_use": hold_use(sc, limits, c["scaling"]["path_time"]) if c.get("scaling") else None}
            for c in scaled if c["limit_fraction"] == f
        ]
        rows.append(row)
    return {"schema": 1, "scenario": study["scenario"], "peak_torque": peak.tolist(), "points_per_second": POINTS_PER_SECOND, "rows": rows}


def main(argv: Optional[Sequence[str]] = None) -> int:
    p = argparse.ArgumentParser(prog="python -m ftc.topp", description="TOPP-RA's least time for the robustness study's path under its torque limits")
    p.add_argument("study", type=Path, help="`ftc robustness --out R` wrote R/study.json")
    p.add_argument("--out", type=Path, required=True, help="where to write the anchor (JSON)")
    a = p.parse_args(argv)
    import logging

    # TOPP-RA logs every unreachable path point; the result says where it stopped.
    logging.getLogger("toppra").setLevel(logging.ERROR)
    try:
        study = json.loads(a.study.read_text())
    except (OSError, ValueError) as e:
        p.error(f"{a.study}: {e}")
    anchor = study_anchor(study)
    a.out.parent.mkdir(parents=True, exist_ok=True)
    a.out.write_text(json.dumps(anchor, indent=1) + "\n")
    print(f"wrote {a.out}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
