"""ftc's robot files against MuJoCo and Pinocchio.

* Every built-in robot, exported by `ftc robot show NAME --mjcf`, loaded by MuJoCo: MuJoCo's
  M (mj_fullM after mj_forward) and qfrc_bias (= C qd + G) equal ftc's (`ftc dynamics --robot
  NAME`) to 1e-9 relative to their norms at random states.
* The URDF fixtures of crates/ftc-dynamics/tests/fixtures (frame-only links, point masses, rods
  and plates, meshes and extension elements), exported to MJCF by ftc: MuJoCo loads them and
  agrees with `ftc dynamics --urdf FILE` to 1e-9; Pinocchio reads the URDF files themselves and
  agrees too (M from crba, nonLinearEffects).
* The MJCF fixture with <include>, nested default classes, degrees and eulerseq: MuJoCo's own
  reading of it agrees with `ftc dynamics --mjcf FILE`.
* The Menagerie patterns: a base fixed to the world with geoms (a mesh among them) and no
  <inertial> (world_fixed.xml); every body's inertia from its geoms (geom_inertia.xml: each
  primitive, mass and density, fromto, offsets and rotations, classes, inertiagrouprange);
  an arm with a two-finger gripper coupled by an <equality> (gripper.xml), read with
  `--tip hand`. MuJoCo keeps the finger DoFs, ftc locks them at qpos0: with the fingers at
  qpos0 and their velocities 0, MuJoCo's arm block of M is exactly the M of the arm carrying
  the fingers as a rigid payload (M of a tree restricted to the arm joints is the arm's
  composite inertia with everything beyond held rigid), and the arm rows of qfrc_bias are the
  locked arm's C qd + G (the fingers move only with the arm). With `--branches drop` the
  comparison is a MuJoCo model of the same file without the finger bodies.

FTC_BIN names the ftc binary (default: <repo>/target/release/ftc). Run with `-s` to see the
largest differences measured.
"""

import json
import os
import pathlib
import subprocess

import mujoco  # required, never skipped
import numpy as np
import pytest

REPO = pathlib.Path(__file__).resolve().parents[2]
FTC = os.environ.get("FTC_BIN", str(REPO / "target" / "release" / "ftc"))
FIXTURES = REPO / "crates" / "ftc-dynamics" / "tests" / "fixtures"
BUILTINS = ["puma560", "puma560-akb-links", "panda"]
URDF_FIXTURES = ["frame_only.urdf", "point_mass.urdf", "rod_plate.urdf", "extensions.urdf"]
TOL = 1e-9


def run(args, stdin=None):
    p = subprocess.run([FTC, *args], input=stdin, capture_output=True, text=True)
    assert p.returncode == 0, f"ftc {' '.join(args)}: {p.stderr}"
    return p.stdout


def states(n, count=50, seed=1):
    rng = np.random.default_rng(seed)
    return [(rng.uniform(-3, 3, n), rng.uniform(-2, 2, n)) for _ in range(count)]


def ftc_terms(model_args, sts):
    """(M, bias) per state from `ftc dynamics`, one process for all states."""
    lines = "".join(json.dumps({"q": q.tolist(), "qd": qd.tolist()}) + "\n" for q, qd in sts)
    out = run(["dynamics", *model_args], stdin=lines).splitlines()
    res = []
    for line in out:
        a = json.loads(line)
        res.append((np.array(a["M"]), np.array(a["cqd"]) + np.array(a["G"])))
    return res


def mujoco_terms(model, sts):
    data = mujoco.MjData(model)
    res = []
    for q, qd in sts:
        data.qpos[:] = q
        data.qvel[:] = qd
        mujoco.mj_forward(model, data)
        m = np.zeros((model.nv, model.nv))
        if hasattr(data, "qM"):  # MuJoCo < 4: mj_fullM(m, dst, qM)
            mujoco.mj_fullM(model, m, data.qM)
        else:  # MuJoCo 4: mj_fullM(m, d, dst)
            mujoco.mj_fullM(model, data, m)
        res.append((m, data.qfrc_bias.copy()))
    return res


def worst(ours, theirs):
    """Largest |ΔM|/|M| and |Δbias|/|bias| (Frobenius / Euclidean norms)."""
    wm = max(np.linalg.norm(a[0] - b[0]) / np.linalg.norm(b[0]) for a, b in zip(ours, theirs))
    wb = max(np.linalg.norm(a[1] - b[1]) / max(np.linalg.norm(b[1]), 1e-300) for a, b in zip(ours, theirs))
    return wm, wb


def check(label, ours, theirs):
    wm, wb = worst(ours, theirs)
    print(f"\n{label}: max |dM|/|M| = {wm:.2e}, max |dbias|/|bias| = {wb:.2e}")
    assert wm <= TOL and wb <= TOL, f"{label}: {wm:.3e} {wb:.3e}"


@pytest.mark.parametrize("name", BUILTINS)
def test_mujoco_agrees_with_ftc_on_every_builtin(name):
    xml = run(["robot", "show", name, "--mjcf", "--integrator", "rk4"])
    model = mujoco.MjModel.from_xml_string(xml)
    sts = states(model.nv)
    assert model.nv == len(sts[0][0])
    check(f"MuJoCo {mujoco.__version__} vs ftc, {name}", mujoco_terms(model, sts), ftc_terms(["--robot", name], sts))


@pytest.mark.parametrize("fixture", URDF_FIXTURES)
def test_mujoco_loads_exported_degenerate_links(fixture):
    path = str(FIXTURES / fixture)
    model = mujoco.MjModel.from_xml_string(run(["robot", "show", "--urdf-file", path, "--mjcf"]))
    sts = states(model.nv, seed=2)
    check(f"MuJoCo vs ftc, {fixture} exported to MJCF", mujoco_terms(model, sts), ftc_terms(["--urdf", path], sts))


def test_mujoco_reads_the_classes_fixture_as_ftc_does():
    path = FIXTURES / "arm_classes.xml"
    model = mujoco.MjModel.from_xml_path(str(path))
    sts = states(model.nv, seed=3)
    check("MuJoCo vs ftc, arm_classes.xml (include, nested defaults, degrees)", mujoco_terms(model, sts), ftc_terms(["--mjcf", str(path)], sts))


@pytest.mark.parametrize("fixture", ["world_fixed.xml", "geom_inertia.xml"])
def test_mujoco_agrees_on_menagerie_patterns(fixture):
    path = FIXTURES / fixture
    model = mujoco.MjModel.from_xml_path(str(path))
    sts = states(model.nv, seed=5)
    check(f"MuJoCo vs ftc, {fixture}", mujoco_terms(model, sts), ftc_terms(["--mjcf", str(path)], sts))


def test_gripper_fingers_locked_at_qpos0_are_the_arm_block_of_mujoco():
    path = FIXTURES / "gripper.xml"
    model = mujoco.MjModel.from_xml_path(str(path))
    arm = [model.jnt_dofadr[model.joint(j).id] for j in ("j1", "j2", "j3")]
    fingers = [model.joint(j).id for j in ("finger_l", "finger_r")]
    assert model.nv == 5 and model.qpos0[model.jnt_qposadr[fingers[1]]] == 0.01
    sts = states(3, seed=6)
    theirs = []
    for q, qd in sts:
        qpos, qvel = model.qpos0.copy(), np.zeros(model.nv)
        qpos[arm], qvel[arm] = q, qd
        m, bias = mujoco_terms(model, [(qpos, qvel)])[0]
        theirs.append((m[np.ix_(arm, arm)], bias[arm]))
    check("MuJoCo (fingers at qpos0) vs ftc --tip hand, gripper.xml", theirs, ftc_terms(["--mjcf", str(path), "--tip", "hand"], sts))


def test_gripper_fingers_dropped_are_mujoco_without_them():
    import xml.etree.ElementTree as ET

    path = FIXTURES / "gripper.xml"
    root = ET.parse(path).getroot()
    hand = root.find(".//body[@name='hand']")
    for f in hand.findall("body"):
        hand.remove(f)
    root.remove(root.find("equality"))
    model = mujoco.MjModel.from_xml_string(ET.tostring(root, encoding="unicode"))
    assert model.nv == 3
    sts = states(3, seed=7)
    check("MuJoCo without fingers vs ftc --tip hand --branches drop", mujoco_terms(model, sts), ftc_terms(["--mjcf", str(path), "--tip", "hand", "--branches", "drop"], sts))


@pytest.mark.parametrize("fixture", URDF_FIXTURES)
def test_pinocchio_agrees_on_urdf_fixtures(fixture):
    pin = pytest.importorskip("pinocchio")
    path = str(FIXTURES / fixture)
    model = pin.buildModelFromUrdf(path)
    data = model.createData()
    assert model.nq == model.nv
    sts = states(model.nv, seed=4)
    theirs = []
    for q, qd in sts:
        m = pin.crba(model, data, q)
        m = np.triu(m) + np.triu(m, 1).T
        theirs.append((m, pin.nonLinearEffects(model, data, q, qd).copy()))
    check(f"Pinocchio {pin.__version__} vs ftc, {fixture}", ftc_terms(["--urdf", path], sts), theirs)
