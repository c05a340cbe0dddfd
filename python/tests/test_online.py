"""ftc.OnlineController: the same online block as the simulator, for a user's own loop."""

import numpy as np
import pytest

import ftc


@pytest.fixture(scope="module")
def fault_run():
    return ftc.run("paper-fault")


def states(r, k):
    return np.array([r[f"q{i}"][k] for i in (1, 2, 3)]), np.array([r[f"qd{i}"][k] for i in (1, 2, 3)])


def test_replaying_the_simulated_states_gives_the_simulated_torques_bit_for_bit(fault_run):
    r = fault_run
    c = ftc.OnlineController("paper-fault")
    assert (c.dof, c.sample_period) == (3, 0.001)
    tau = np.array([r[f"tau{i}"] for i in (1, 2, 3)]).T
    for k in range(0, 25_001):
        q, qd = states(r, k)
        out = c.step(r.t[k], q, qd)
        assert c.status == 0
        assert out.tobytes() == tau[k].tobytes(), f"sample {k}: {out} != {tau[k]}"
    # The diagnosis at 25 s is the recorded one.
    d = {o["name"]: o for o in c.diagnosis()}
    assert list(d) == ["fxtsosmo", "fxtsmo"] and d["fxtsosmo"]["role"] == "driver"
    for name, o in d.items():
        for i in (1, 2, 3):
            assert o["omega_hat"][i - 1] == r[f"{name}.omega_hat{i}"][25_000]
            assert o["alarm"][i - 1] == bool(r[f"{name}.alarm{i}"][25_000])
            assert o["loss"][i - 1] == r[f"{name}.loss{i}"][25_000]
        assert o["kind"][0] == "additive"
    # The losses on joints 2 and 3 (from 20 s) stand more than ten standard errors from none
    # in the driver's loss statistic, as in the Rust block's own test.
    assert (d["fxtsosmo"]["loss_statistic"][1:] > 10.0).all(), d["fxtsosmo"]["loss_statistic"]


@pytest.mark.parametrize("law,observer", [("smc", "fxtsosmo"), ("stsmc", "fxtsosmo"), ("asmc", "fxtsosmo"), ("tde", None), ("adrc", None)])
def test_each_baseline_by_name_gives_the_simulated_torques_bit_for_bit(law, observer):
    s = ftc.Scenario.builtin("paper-fault")
    s["timing.duration"] = 12.0
    r = ftc.run(s, controller=law, observer=observer)
    c = ftc.OnlineController(s, controller=law, observer=observer)
    tau = np.array([r[f"tau{i}"] for i in (1, 2, 3)]).T
    for k in range(len(r.t)):
        q, qd = states(r, k)
        out = c.step(r.t[k], q, qd)
        assert c.status == 0
        assert out.tobytes() == tau[k].tobytes(), f"{law} sample {k}: {out} != {tau[k]}"


def test_a_bad_measurement_gets_a_status_and_a_finite_torque(fault_run):
    c = ftc.OnlineController("paper-fault")
    q, qd = states(fault_run, 0)
    good = c.step(0.0, q, qd)
    held = c.step(0.001, np.array([np.nan, 0.0, 0.0]), qd)
    assert c.status == 1 and "not finite" in c.status_message
    assert np.array_equal(held, good)
    far = c.step(0.002, q, np.array([0.0, 1e4, 0.0]))
    assert c.status == 2 and np.isfinite(far).all()
    c.reset()
    assert c.status == 0


def test_a_reference_can_be_passed_per_call(fault_run):
    a, b = ftc.OnlineController("paper-fault"), ftc.OnlineController("paper-fault")
    q, qd = states(fault_run, 0)
    s = ftc.Scenario.builtin("paper-fault")
    # the scenario's own q_d(0): cos(0) - 1, cos(pi/2), sin(pi/2) - 1, and its derivatives
    w = s["trajectory.omega"]
    ref = (np.array([0.0, np.cos(np.pi / 2), 0.0]), np.array([0.0, -w, 0.0]), np.array([-w * w, 0.0, -w * w]))
    assert np.allclose(a.step(0.0, q, qd, reference=ref), b.step(0.0, q, qd), rtol=1e-12, atol=1e-9)


def test_wrong_inputs_are_named():
    c = ftc.OnlineController("paper-fault", controller="ctc")
    with pytest.raises(ValueError, match=r"q: got shape \[2\]; expected \(3,\)"):
        c.step(0.0, [0.0, 0.0], [0.0, 0.0, 0.0])
    with pytest.raises(TypeError, match="qd: got an array of complex"):
        c.step(0.0, [0.0] * 3, np.zeros(3, dtype=complex))
    with pytest.raises(ValueError, match="t = NaN: the sample time must be finite"):
        c.step(float("nan"), [0.0] * 3, [0.0] * 3)
    with pytest.raises(ftc.ScenarioError):
        ftc.OnlineController("paper-fault", controller="ctc", observer="fxtsosmo")


def test_a_stuck_encoder_fed_by_the_caller_is_diagnosed_as_a_sensor_fault(fault_run):
    """The caller's own loop with joint 2's measured q frozen from 5 s: the consistency
    residual alarms on joint 2 at once and the label is "sensor"; before it nothing alarms."""
    r = fault_run
    c = ftc.OnlineController("paper-fault")
    for k in range(0, 6_001):
        q, qd = states(r, k)
        if k >= 5_000:
            q[1] = r["q2"][5_000]
        c.step(r.t[k], q, qd)
        s = c.sensor_diagnosis()
        if k == 4_999:
            assert s["alarm"] == [False, False, False] and np.all(np.abs(s["residual"]) < 1e-4)
    assert s["alarm"] == [False, True, False]
    assert s["alarm_time"][1] is not None and 5.0 <= s["alarm_time"][1] < 5.1
    assert all(o["alarm_kind"][1] == "sensor" for o in c.diagnosis())


def test_the_sensor_residual_settings_are_addressable_by_key_path():
    s = ftc.Scenario.builtin("paper-fault")
    assert (s["detection.sensor_window"], s["detection.sensor_threshold"]) == (0.1, 1e-4)
    s["detection.sensor_threshold"] = 2e-4
    assert s["detection.sensor_threshold"] == 2e-4


def test_the_momentum_observer_is_a_monitor_with_its_residual_in_newton_metres(fault_run):
    s = ftc.Scenario.builtin("paper-fault")
    s["run.monitors"] = ["fxtsmo", "momentum"]
    c = ftc.OnlineController(s)
    r = fault_run
    healthy, faulty = 0.0, 0.0
    for k in range(0, 12_001):
        q, qd = states(r, k)
        c.step(r.t[k], q, qd)
        if k % 100 == 0:
            m = {o["name"]: o for o in c.diagnosis()}["momentum"]
            assert m["role"] == "monitor" and m["residual_unit"] == "N m"
            if 2_000 <= k < 10_000:
                healthy = max(healthy, float(np.max(np.abs(m["residual"]))))
            if k >= 11_000:
                faulty = max(faulty, abs(float(m["residual"][0])))
    assert healthy < 0.5, healthy
    assert faulty > 5 * max(healthy, 0.1), (healthy, faulty)


def test_the_diagnosis_carries_the_bound_of_a_healthy_residual():
    """[uncertainty] declares 5 N m of dry friction per joint: the momentum residual's bound
    (N m) is exactly that, the sliding-mode observers' bound (rad/s^2) is positive; without it
    both are zero. The adaptive threshold (detection.threshold_mode) adds this bound."""
    base = ftc.Scenario.builtin("paper-fault")
    base["run.monitors"] = ["fxtsmo", "momentum"]
    # Keys of absent sections (and defaults a file leaves out) are written in the text.
    text = base.to_toml().replace("[detection]\n", '[detection]\nthreshold_mode = "adaptive"\n') + "\n[uncertainty]\nfrictionloss = [5.0, 5.0, 5.0]\n"
    declared = ftc.Scenario.from_toml(text)
    assert declared["detection.threshold_mode"] == "adaptive"
    for s, has in ((base, False), (declared, True)):
        c = ftc.OnlineController(s)
        q0 = np.array([0.1, -0.1, 0.1])
        for k in range(50):
            c.step(k * 1e-3, q0, np.zeros(3))
        d = {o["name"]: o for o in c.diagnosis()}
        m, f = d["momentum"]["residual_bound"], d["fxtsosmo"]["residual_bound"]
        if has:
            assert np.all(m == 5.0) and np.all(f > 0.0), (m, f)
        else:
            assert np.all(m == 0.0) and np.all(f == 0.0), (m, f)


def test_a_biased_encoder_fed_by_the_caller_is_reconstructed_as_in_the_simulator():
    """With `[online] sensor_accommodation = "reconstruct"`, the caller's loop with joint 2's
    measured q biased by 10 mrad from 5 s gets the simulator's torques bit for bit (the
    simulator applies the same `[[sensor_faults]]`), and the block reports joint 2's position
    as reconstructed from the bias's first sample."""
    text = ftc.Scenario.builtin("paper-fault").to_toml().replace('sensor_accommodation = "off"', 'sensor_accommodation = "reconstruct"')
    text = text.replace("duration = 40.0", "duration = 6.0", 1) + '\n[[sensor_faults]]\nkind = "bias"\njoint = 2\nonset = 5.0\nvalue = 0.01\n'
    s = ftc.Scenario.from_toml(text)
    r = ftc.run(s)
    tau = np.array([r[f"tau{i}"] for i in (1, 2, 3)]).T
    c = ftc.OnlineController(s)
    assert c.reconstruction() == {"channel": [None] * 3, "since": [None] * 3, "safe_stop": [False] * 3}
    for k in range(0, 6_001):
        q, qd = states(r, k)
        if k >= 5_000:
            q[1] += 0.01
        out = c.step(r.t[k], q, qd)
        assert out.tobytes() == tau[k].tobytes(), f"sample {k}: {out} != {tau[k]}"
        if k == 4_999:
            assert c.reconstruction()["channel"] == [None] * 3
    rec = c.reconstruction()
    assert rec["channel"] == [None, "position", None] and rec["since"][1] == 5.0 and rec["safe_stop"] == [False] * 3
    assert list(r["sensor.reconstructed2"][4_999:5_001]) == [0.0, 1.0]


def test_the_time_scaled_reference_is_the_simulators():
    """With `[online] time_scaling = "dynamic"` under half the peak torque the caller's loop gets
    the simulator's torques bit for bit, and the block reports the path time the simulator
    recorded; it ends stopped with the hold within the limits (the robustness study's
    `scaled-50`). Off, it reports nothing."""
    text = ftc.Scenario.builtin("paper-fault").to_toml().replace('time_scaling = "off"', 'time_scaling = "dynamic"')
    text = "torque_limit = [68.25, 64.25, 21.0]\n" + text.replace("duration = 40.0", "duration = 13.0", 1)
    s = ftc.Scenario.from_toml(text)
    r = ftc.run(s)
    tau = np.array([r[f"tau{i}"] for i in (1, 2, 3)]).T
    c = ftc.OnlineController(s)
    for k in range(0, 13_001):
        q, qd = states(r, k)
        out = c.step(r.t[k], q, qd)
        assert out.tobytes() == tau[k].tobytes(), f"sample {k}: {out} != {tau[k]}"
        assert c.time_scaling()["path_time"] == r["scaling.path_time"][k], f"sample {k}"
    ts = c.time_scaling()
    assert ts["stopping"] and ts["hold_fits"] and ts["speed"] == 0.0 and 12.0 < ts["path_time"] < 13.0, ts
    assert ftc.OnlineController("paper-fault").time_scaling() is None
