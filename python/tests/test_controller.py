"""A controller written in Python in the library's loop: same observers, faults, metrics;
exceptions and wrong returns stop the run with a clear error and keep the samples before."""

import sys
from pathlib import Path

import numpy as np
import pytest

import ftc

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "examples"))
import ctc_in_python  # noqa: E402


@pytest.mark.parametrize("scenario", ["paper-fault", "paper-lumped", "paper-fault-rtb"])
def test_python_ctc_reproduces_the_builtin_to_1e12(scenario):
    assert ctc_in_python.main(scenario) <= 1e-12


def test_python_controller_with_monitors_records_them():
    s = ftc.Scenario.builtin("paper-fault")
    ctc = ctc_in_python.make_ctc(s["controllers.ctc.kp"], s["controllers.ctc.kd"])
    mine = ftc.run(s, controller=ctc, monitors=["fxtsmo"])
    builtin = ftc.run(s, controller="ctc", monitors=["fxtsmo"])
    assert mine.metrics["controller"] == "python" and mine.id == "paper-fault-python"
    assert ctc_in_python.largest_difference(mine.metrics, builtin.metrics) <= 1e-12
    assert np.allclose(mine["fxtsmo.omega_hat1"], builtin["fxtsmo.omega_hat1"], rtol=1e-9, atol=1e-9)


def test_arguments_seen_by_the_controller():
    seen = []

    def spy(t, q, qd, reference, nominal):
        seen.append((t, q.copy(), reference["q"].copy(), nominal["M"].copy(), nominal.bias.copy()))
        return np.zeros(3)

    s = ftc.Scenario.builtin("paper-fault")
    s["timing.duration"] = 0.005
    r = ftc.run(s, controller=spy)
    assert [x[0] for x in seen] == list(r.t)
    robot = ftc.Robot.builtin("puma560-akb")
    t, q, qref, m, bias = seen[2]
    assert np.array_equal(q, r["q1"][2:3].tolist() + [r["q2"][2], r["q3"][2]])
    assert np.array_equal(qref, [r["q_d1"][2], r["q_d2"][2], r["q_d3"][2]])
    assert np.array_equal(m, robot.mass_matrix(q)) and np.array_equal(m, m.T)
    assert m.shape == (3, 3) and bias.shape == (3,)


class Boom(RuntimeError):
    pass


def test_exception_stops_the_run_and_carries_the_partial_result():
    def bad(t, q, qd, reference, nominal):
        if t > 0.4995:
            raise Boom("deliberate")
        return np.zeros(3)

    with pytest.raises(Boom, match="deliberate") as e:
        ftc.run("paper-fault", controller=bad)
    r = e.value.result
    assert e.value.time == pytest.approx(0.5)
    assert len(r) == 500 and r.t[-1] == pytest.approx(0.499)
    assert "Python controller raised" in r.stop["message"]
    tb = e.value.__traceback__
    frames = []
    while tb:
        frames.append(tb.tb_frame.f_code.co_name)
        tb = tb.tb_next
    assert "bad" in frames  # the controller's own frame is kept


@pytest.mark.parametrize(
    "value,exc,match",
    [
        (np.zeros(2), ValueError, r"shape \[2\]; expected \(3,\)"),
        (np.zeros((3, 1)), ValueError, r"expected \(3,\)"),
        ("abc", TypeError, "strings"),
        (np.zeros(3, dtype=complex), TypeError, "complex"),
        (None, TypeError, "NoneType"),
        ([1, 2, 3], None, None),
        (np.arange(3), None, None),
    ],
)
def test_wrong_returns_are_clear_errors(value, exc, match):
    def f(t, q, qd, reference, nominal):
        return value

    s = ftc.Scenario.builtin("paper-fault")
    s["timing.duration"] = 0.01
    if exc is None:
        assert ftc.run(s, controller=f).stop is None  # lists and int arrays are converted
        return
    with pytest.raises(exc, match=match) as e:
        ftc.run(s, controller=f)
    assert len(e.value.result) == 0


def test_nan_torque_stops_like_a_builtin():
    s = ftc.Scenario.builtin("paper-fault")
    r = ftc.run(s, controller=lambda t, q, qd, ref, nom: np.full(3, np.nan) if t > 0.1 else np.zeros(3))
    assert r.stop["signal"] == "tau1" and len(r) == 101


def test_observer_cannot_drive_a_python_controller():
    with pytest.raises(ValueError, match="monitors"):
        ftc.run("paper-fault", controller=lambda *a: np.zeros(3), observer="fxtsosmo")


def test_python_vs_gfxtsmc_example_writes_its_figure(tmp_path):
    import python_vs_gfxtsmc

    png = python_vs_gfxtsmc.main(str(tmp_path / "cmp.png"))
    assert png.stat().st_size > 20_000 and png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
