"""Co-simulation against MuJoCo (`ftc.cosim`, `python -m ftc.cosim`).

* Matched model: MuJoCo as the plant and ftc's own plant give the same CTC run on paper-fault
  (AKB's link table, wrist locked) to 1e-5 rad RMS in every joint error over 40 s, and the
  metrics agree within 1 %. What limits the agreement: the faults are held per MuJoCo step (at
  the sub-step's midpoint, M at a predicted midpoint state) where ftc's RK4 evaluates them at
  each stage; the two engines' M and bias agree to ~1e-12 (test_robot_files).
* The mismatched plant MuJoCo loads is the one ftc simulates: its M and bias equal ftc's
  plant (armature +20 %, 2 kg payload) to 1e-9, and its damping/frictionloss are [plant]'s.
* Errors: the closed-form robot and (61)'s friction are refused before any step.
"""

import json
import os
import pathlib
import subprocess
import sys

import mujoco  # required, never skipped
import numpy as np
import pytest

import ftc
from ftc._cosim import MujocoPlant
from ftc._cosim_cli import case_scenario, study_base


@pytest.fixture(scope="module")
def ctc_pair():
    s = study_base()
    return ftc.run(s, controller="ctc"), ftc.cosim(s, controller="ctc")


def test_matched_ctc_agrees_with_ftc_plant(ctc_pair):
    own, muj = ctc_pair
    assert muj.id.endswith("-mujoco") and muj.metrics["completed"] and own.metrics["completed"]
    assert len(own) == len(muj) == 40001
    worst = 0.0
    for j in (1, 2, 3):
        d = own[f"e{j}"] - muj[f"e{j}"]
        rms = float(np.sqrt(np.mean(d * d)))
        worst = max(worst, rms)
        assert rms < 1e-5, f"joint {j}: RMS difference {rms:.3e} rad"
    print(f"largest RMS difference of joint errors, CTC, 40 s: {worst:.3e} rad")
    for key in ("tracking_rms", "tracking_max", "torque_rms", "torque_max"):
        a, b = np.asarray(own.metrics[key], float), np.asarray(muj.metrics[key], float)
        rel = np.abs(a - b) / np.abs(a)
        assert rel.max() < 0.01, f"{key}: {a} vs {b}"


def test_one_mujoco_step_per_sample_still_agrees(ctc_pair):
    """MuJoCo's RK4 at h (plant_substeps=1) against ftc's at h/10: the torque is held over the
    sample, so the plant is smooth there and RK4's error at 1 ms stays far under the
    tracking errors (measured 2.6e-8 rad RMS)."""
    own, _ = ctc_pair
    coarse = ftc.cosim(study_base(), controller="ctc", plant_substeps=1)
    assert coarse.metrics["completed"] and len(coarse) == len(own)
    for j in (1, 2, 3):
        d = own[f"e{j}"] - coarse[f"e{j}"]
        assert float(np.sqrt(np.mean(d * d))) < 1e-6, f"joint {j}"
    from ftc._cosim import with_plant_substeps

    assert MujocoPlant(ftc._native.plant_mjcf(with_plant_substeps(study_base(), 1))).dt == pytest.approx(1e-3)
    with pytest.raises(ValueError, match=r"plant_substeps 0: .*at least 1"):
        ftc.cosim(study_base(), plant_substeps=0)


def test_mismatched_plant_is_the_same_in_both_engines():
    s = case_scenario("inertia")
    plant = MujocoPlant(ftc._native.plant_mjcf(s))
    m, d = plant.model, plant.data
    rng = np.random.default_rng(3)
    for _ in range(20):
        q, qd = rng.uniform(-1.5, 1.5, 3), rng.uniform(-1, 1, 3)
        d.qpos[:], d.qvel[:] = q, qd
        mujoco.mj_forward(m, d)
        M = np.zeros((3, 3))
        if hasattr(d, "qM"):
            mujoco.mj_fullM(m, M, d.qM)
        else:
            mujoco.mj_fullM(m, d, M)
        ours = ftc._native.plant_terms(s, list(q), list(qd))
        assert np.abs(M - np.asarray(ours["M"])).max() < 1e-9 * np.abs(M).max()
        assert np.abs(d.qfrc_bias - np.asarray(ours["bias"])).max() < 1e-9 * max(1.0, np.abs(d.qfrc_bias).max())
    nominal = ftc._native.plant_terms(study_base(), list(q), list(qd))
    assert np.abs(np.asarray(nominal["M"]) - M).max() > 0.1, "the inertia case must change M"


def test_friction_case_exports_damping_and_frictionloss():
    xml = ftc._native.plant_mjcf(case_scenario("friction"))
    m = mujoco.MjModel.from_xml_string(xml)
    assert np.allclose(m.dof_damping, 2.0) and np.allclose(m.dof_frictionloss, 5.0)
    assert m.opt.integrator == mujoco.mjtIntegrator.mjINT_RK4 and m.opt.timestep == pytest.approx(1e-4)


def test_refusals_name_the_problem():
    with pytest.raises(ValueError, match="closed form.*puma560-akb-links"):
        ftc.cosim("paper-fault")
    s = ftc.Scenario.builtin("paper-lumped")
    s["robot.builtin"] = "puma560-akb-links"
    s["robot.lock"] = [[4, 0.0], [5, 0.0], [6, 0.0]]
    with pytest.raises(ValueError, match=r"friction \(61\)"):
        ftc.cosim(s)


def test_command_line_writes_the_files_of_ftc_run(tmp_path):
    s = study_base()
    s["timing.duration"] = 1.0
    s["outputs.figures"] = True
    f = tmp_path / "s.toml"
    f.write_text(s.to_toml())
    p = subprocess.run([sys.executable, "-m", "ftc.cosim", str(f), "--out", str(tmp_path / "o"), "--controller", "gfxtsmc"], capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    out = tmp_path / "o"
    runs = json.loads((out / "metrics.json").read_text())["runs"]
    assert [r["id"] for r in runs] == ["paper-fault-links-gfxtsmc-mujoco"] and runs[0]["completed"]
    assert (out / "runs" / "paper-fault-links-gfxtsmc-mujoco.csv").exists() and any((out / "figures").iterdir())
    bad = subprocess.run([sys.executable, "-m", "ftc.cosim", "paper-fault", "--out", str(tmp_path / "x")], capture_output=True, text=True)
    assert bad.returncode == 2 and "puma560-akb-links" in bad.stderr


def test_study_writes_its_table_json_and_figures(tmp_path):
    from ftc._cosim_cli import study

    records = study(tmp_path, cases=["matched", "delay"], controllers=["gfxtsmc"], progress=lambda m: None, duration=1.0)
    assert [(r["case"], r["plant"]) for r in records] == [("matched", "ftc"), ("matched", "mujoco"), ("delay", "ftc"), ("delay", "mujoco")]
    saved = json.loads((tmp_path / "study.json").read_text())["records"]
    assert saved == json.loads(json.dumps(records))
    md = (tmp_path / "study.md").read_text()
    assert md.count("\n") == 2 + len(records) and "| delay | gfxtsmc | mujoco |" in md
    assert (tmp_path / "figures" / "tracking_rms.png").exists()
    # The delay changes the run on both plants (a case that did nothing would pass otherwise).
    rms = {(r["case"], r["plant"]): r["tracking_rms"] for r in records}
    assert rms[("delay", "ftc")] != rms[("matched", "ftc")] and rms[("delay", "mujoco")] != rms[("matched", "mujoco")]
