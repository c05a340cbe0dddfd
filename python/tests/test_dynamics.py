"""Dynamics from Python equal the Rust engine's bit for bit: against the `ftc dynamics` CLI
(JSON lines, shortest round-trip floats) and batch against single; and the Robotics
Toolbox reference within its tolerance."""

import json

import numpy as np
import pytest

import ftc

RNG = np.random.default_rng(7)


def states(dof, n=8):
    # Six decimals: the CLI's JSON reader (serde_json) parses such numbers exactly, which it
    # does not promise for every shortest-repr float.
    return tuple(np.round(RNG.uniform(-a, a, (n, dof)), 6) for a in (2, 1, 3))


@pytest.mark.parametrize("name,dof", [("puma560-akb", 3), ("puma560", 6), ("puma560-akb-links", 6), ("panda", 7)])
def test_builtins_equal_the_cli_bit_for_bit(cli, name, dof):
    robot = ftc.Robot.builtin(name)
    assert robot.dof == dof
    q, qd, qdd = states(dof)
    lines = "".join(json.dumps({"q": a.tolist(), "qd": b.tolist(), "qdd": c.tolist()}) + "\n" for a, b, c in zip(q, qd, qdd))
    answers = [json.loads(l) for l in cli("dynamics", "--robot", name, stdin=lines).splitlines()]
    for i, ans in enumerate(answers):
        assert np.array_equal(robot.mass_matrix(q[i]), np.array(ans["M"]))
        assert np.array_equal(robot.gravity(q[i]), np.array(ans["G"]))
        assert np.array_equal(robot.rnea(q[i], qd[i], qdd[i]), np.array(ans["tau"]))
        # the CLI's cqd comes from the engine's own coriolis; bias = cqd + G up to rounding
        assert np.allclose(robot.bias(q[i], qd[i]), np.array(ans["cqd"]) + np.array(ans["G"]), rtol=1e-13, atol=1e-12)


@pytest.mark.parametrize("name", ["puma560-akb", "puma560", "panda"])
def test_batch_equals_single_bit_for_bit(name):
    robot = ftc.Robot.builtin(name)
    n = 300  # above the threshold where batches go parallel
    q, qd, qdd = states(robot.dof, n)
    checks = [
        (robot.rnea, (q, qd, qdd), (n, robot.dof)),
        (robot.mass_matrix, (q,), (n, robot.dof, robot.dof)),
        (robot.bias, (q, qd), (n, robot.dof)),
        (robot.gravity, (q,), (n, robot.dof)),
        (robot.forward_dynamics, (q, qd, qdd), (n, robot.dof)),
        (robot.tool_position, (q,), (n, 3)),
        (robot.jacobian, (q,), (n, 6, robot.dof)),
    ]
    for f, args, shape in checks:
        batch = f(*args)
        assert batch.shape == shape and batch.dtype == np.float64, f.__name__
        for i in (0, 1, n // 2, n - 1):
            assert np.array_equal(batch[i], f(*(a[i] for a in args))), f.__name__


def test_rtb_reference(reference_dir):
    data = json.loads((reference_dir / "puma560_rtb.json").read_text())["samples"]
    six = ftc.Robot.builtin("puma560")
    three = six.lock({4: 0.0, 5: 0.0, 6: 0.0})
    assert three.dof == 3

    def rel(a, b):
        return np.linalg.norm(np.asarray(a) - np.asarray(b)) / max(np.linalg.norm(b), 1e-300)

    worst = 0.0
    for s in data:
        for r, sfx in ((six, ""), (three, "3")):
            q, qd, qdd = (np.array(s[k + sfx]) for k in ("q", "qd", "qdd"))
            worst = max(
                worst,
                rel(r.mass_matrix(q), s["M" + sfx]),
                rel(r.gravity(q), s["G" + sfx]),
                rel(r.bias(q, qd) - r.gravity(q), s["cqd" + sfx]),
                rel(r.rnea(q, qd, qdd), s["tau" + sfx]),
                rel(r.tool_position(q), np.array(s["T_ee" + sfx])[:3, 3]),
            )
    assert worst < 1e-9, worst


def test_batch_of_ref_states_matches_too(reference_dir):
    data = json.loads((reference_dir / "puma560_rtb.json").read_text())["samples"]
    robot = ftc.Robot.builtin("puma560")
    q = np.array([s["q"] for s in data])
    qd = np.array([s["qd"] for s in data])
    qdd = np.array([s["qdd"] for s in data])
    tau = robot.rnea(q, qd, qdd)
    ref = np.array([s["tau"] for s in data])
    assert np.max(np.abs(tau - ref) / np.maximum(np.abs(ref), 1.0)) < 1e-9


def test_forward_dynamics_inverts_rnea_and_jacobian_matches_finite_differences():
    for name in ("puma560-akb", "puma560", "panda"):
        robot = ftc.Robot.builtin(name)
        q, qd, qdd = (x[0] for x in states(robot.dof, 1))
        tau = robot.rnea(q, qd, qdd)
        assert np.allclose(robot.forward_dynamics(q, qd, tau), qdd, atol=1e-9)
        assert np.allclose(robot.mass_matrix(q) @ qdd + robot.bias(q, qd), tau, atol=1e-9)
        j = robot.jacobian(q)
        h = 1e-6
        fd = np.column_stack([(robot.tool_position(q + h * e) - robot.tool_position(q - h * e)) / (2 * h) for e in np.eye(robot.dof)])
        assert np.allclose(j[:3], fd, atol=1e-7), name


def test_locked_models_and_files(cli, tmp_path):
    urdf = tmp_path / "panda.urdf"
    urdf.write_text(cli("robot", "show", "panda", "--urdf"))
    dh = tmp_path / "puma.toml"
    dh.write_text(cli("robot", "show", "puma560"))
    for r, name in ((ftc.Robot.from_urdf(urdf), "panda"), (ftc.Robot.from_dh(dh), "puma560")):
        builtin = ftc.Robot.builtin(name)
        q, qd, qdd = (x[0] for x in states(builtin.dof, 1))
        assert r.dof == builtin.dof
        assert np.allclose(r.rnea(q, qd, qdd), builtin.rnea(q, qd, qdd), rtol=1e-12, atol=1e-12)
        line = json.dumps({"q": q.tolist(), "qd": qd.tolist(), "qdd": qdd.tolist()})
        flag = "--urdf" if name == "panda" else "--dh"
        ans = json.loads(cli("dynamics", flag, urdf if name == "panda" else dh, stdin=line + "\n"))
        assert np.array_equal(r.rnea(q, qd, qdd), np.array(ans["tau"]))
    builtin = ftc.Robot.builtin("puma560")
    q, qd, qdd = (x[0] for x in states(6, 1))
    locked = builtin.lock({4: 0.0, 5: 0.0, 6: 0.0})
    line = json.dumps({"q": q[:3].tolist(), "qd": qd[:3].tolist(), "qdd": qdd[:3].tolist()})
    ans = json.loads(cli("dynamics", "--robot", "puma560", "--lock", "4=0,5=0,6=0", stdin=line + "\n"))
    assert np.array_equal(locked.rnea(q[:3], qd[:3], qdd[:3]), np.array(ans["tau"]))
    with pytest.raises(ValueError, match="joint 9"):
        builtin.lock({9: 0.0})
    with pytest.raises(ValueError, match="3 arm joints"):
        ftc.Robot.builtin("puma560-akb").lock({3: 0.0})
    with pytest.raises(ValueError, match="unknown robot 'nope'"):
        ftc.Robot.builtin("nope")
    with pytest.raises(ValueError, match="cannot read"):
        ftc.Robot.from_urdf(tmp_path / "missing.urdf")


def test_a_gripper_file_with_its_tip_equals_the_cli(cli):
    import pathlib

    gripper = pathlib.Path(__file__).resolve().parents[2] / "crates" / "ftc-dynamics" / "tests" / "fixtures" / "gripper.xml"
    with pytest.raises(ValueError, match="--tip hand"):
        ftc.Robot.from_mjcf(gripper)
    with pytest.raises(ValueError, match="lock.*drop"):
        ftc.Robot.from_mjcf(gripper, tip="hand", branches="sideways")
    q, qd, qdd = (x[0] for x in states(3, 1))
    line = json.dumps({"q": q.tolist(), "qd": qd.tolist(), "qdd": qdd.tolist()}) + "\n"
    for branches in ("lock", "drop"):
        r = ftc.Robot.from_mjcf(gripper, tip="hand", branches=branches)
        assert r.dof == 3
        ans = json.loads(cli("dynamics", "--mjcf", gripper, "--tip", "hand", "--branches", branches, stdin=line))
        assert np.array_equal(r.rnea(q, qd, qdd), np.array(ans["tau"])), branches
