"""The time-optimal anchor: TOPP-RA on the path's torque as ftc's plant computes it. Checked
against the path's own timing (always feasible at its own peak demand, so the optimum is no
longer), against the model's inverse dynamics (the optimal motion's torque, recomputed by
RNEA, stays within the limits), and against the fault's envelope in closed form."""

import logging
import math

import numpy as np
import pytest

import ftc
import ftc.topp as topp

pytest.importorskip("toppra")
logging.getLogger("toppra").setLevel(logging.ERROR)

DURATION = 10.0


@pytest.fixture(scope="module")
def paper():
    return ftc.Scenario.builtin("paper-fault")


def nominal_peak(scenario, faults="none"):
    """The torque the path takes at its own timing (s' = 1, s'' = 0): b + c at each point."""
    s = np.linspace(0.0, DURATION, int(topp.POINTS_PER_SECOND * DURATION) + 1)
    variants = topp.fault_variants(scenario, faults)
    return max((np.abs(t["b"] + t["c"]).max(axis=0) for t in (topp.path_terms(v, s, np.full_like(s, 1e6)) for v in variants)), key=lambda p: p.sum())


def test_the_paths_own_timing_bounds_the_least_time(paper):
    peak = nominal_peak(paper)
    at_peak = topp.least_time(paper, 1.0001 * peak, faults="none", duration=DURATION)
    assert at_peak["time"] is not None and at_peak["time"] <= DURATION + 1e-6
    # More torque never takes longer; far less than the path's own need cannot keep s' = 1.
    more = topp.least_time(paper, 2.0 * peak, faults="none", duration=DURATION)
    assert more["time"] <= at_peak["time"] + 1e-9
    starved = topp.least_time(paper, 0.2 * peak, faults="none", duration=DURATION)
    assert starved["time"] is None and starved["reachable_until"] < DURATION


@pytest.mark.parametrize("faults", ["none", "losses"])
def test_the_optimal_motion_stays_within_the_limits_by_the_models_inverse_dynamics(paper, faults):
    limits = nominal_peak(paper, faults)
    r = topp.least_time(paper, limits, faults=faults, duration=DURATION, start_speed=0.0, end_speed=0.0, profile=True)
    assert r["time"] is not None, r
    s, sd, sdd = np.array(r["s"]), np.array(r["speed"]), np.array(r["acceleration"])
    terms = topp.path_terms(paper, s)
    robot = ftc.Robot.builtin("puma560-akb")
    # Collocation: each interval's s'' at its start point.
    qd = terms["qs"][:-1] * sd[:-1, None]
    qdd = terms["qs"][:-1] * sdd[:, None] + terms["qss"][:-1] * (sd[:-1, None] ** 2)
    applied = robot.rnea(terms["q"][:-1], qd, qdd)
    kept = np.ones(3)
    if faults == "losses":
        for f in paper["faults"]:
            if f["kind"] == "loss_of_effectiveness":
                kept[f["joint"] - 1] *= 1.0 - f["c"]
    commanded = applied / kept
    assert np.all(np.abs(commanded) <= limits * (1 + 1e-6) + 1e-6), np.abs(commanded).max(axis=0) / limits
    # And it uses them: some joint is at its limit somewhere (the motion is time-optimal).
    assert np.isclose(np.abs(commanded).max(axis=0) / limits, 1.0, atol=1e-3).any()


def test_the_worst_phase_is_the_envelope_of_the_signal(paper):
    additive = [f for f in paper["faults"] if f["kind"] == "additive"][0]
    amplitude = math.hypot(sum(t["sin"] for t in additive["signal"]["terms"]), sum(t["cos"] for t in additive["signal"]["terms"]))
    variants = topp.fault_variants(paper, "worst")
    offsets = sorted(f["signal"]["offset"] for v in variants for f in v["faults"] if f["kind"] == "additive")
    assert offsets == pytest.approx([-amplitude, amplitude], rel=1e-15)
    assert all(len(v["faults"]) == len(paper["faults"]) for v in variants)
    assert [f["kind"] for f in topp.fault_variants(paper, "losses")[0]["faults"]] == ["loss_of_effectiveness"] * 2
    assert topp.fault_variants(paper, "none")[0]["faults"] == []
    # The worst phase takes at least as long as the losses alone.
    limits = 1.5 * nominal_peak(paper, "worst")
    worst = topp.least_time(paper, limits, faults="worst", duration=DURATION)
    losses = topp.least_time(paper, limits, faults="losses", duration=DURATION)
    assert worst["time"] is not None and worst["time"] >= losses["time"] - 1e-9


def test_bad_input_is_named(paper):
    with pytest.raises(ValueError, match="limits"):
        topp.least_time(paper, [1.0, 2.0], duration=DURATION)
    with pytest.raises(ValueError, match="limits"):
        topp.least_time(paper, [1.0, -2.0, 3.0], duration=DURATION)
    with pytest.raises(ValueError, match="faults: 'some'"):
        topp.least_time(paper, [100.0, 100.0, 100.0], faults="some", duration=DURATION)
    with pytest.raises(ValueError, match="fault_time"):
        topp.path_terms(paper, [0.0, 1.0], [0.0])
    rough = paper.copy()
    rough["plant.damping"] = [2.0, 2.0, 2.0]
    with pytest.raises(ValueError, match="friction"):
        topp.path_terms(rough, [0.0, 1.0])


def test_the_hold_is_gravity_on_the_healthy_arm(paper):
    robot = ftc.Robot.builtin("puma560-akb")
    limits = np.array([5.0, 40.0, 8.0])
    s = np.linspace(0.0, DURATION, int(topp.POINTS_PER_SECOND * DURATION) + 1)
    gravity = np.abs(robot.gravity(topp.path_terms(paper, s)["q"]))
    assert topp.hold_use(paper, limits, 3.0, faults="none") == pytest.approx(np.max(gravity[150] / limits), rel=1e-12)
    fits = np.mean(np.all(gravity <= limits, axis=1))
    assert 0.0 < fits < 1.0
    assert topp.least_time(paper, limits, faults="none", duration=DURATION)["hold_fits"] == pytest.approx(fits, abs=1e-12)
