"""Co-simulation: ftc's online block against MuJoCo as an independent plant.

MuJoCo integrates the scenario's true plant (``ftc._native.plant_mjcf``: the arm changed by
the scenario's ``[plant]``, its damping and frictionloss, RK4 at the scenario's sub-step) with
its own dynamics and integrator. Every sample ftc's online block (the one ``ftc run``, the C ABI
and ``ftc.OnlineController`` drive) computes the torque, held over the sample; the faults act
on MuJoCo's side: a loss of effectiveness as the actuator's gain, an additive fault phi as the
generalized force ``M(q) phi`` with MuJoCo's own M, tau_d as a generalized force. Recording,
metrics and files are ftc's, so ``metrics.json`` compares line for line with ``ftc run``.
"""

from __future__ import annotations

import os
from typing import Optional, Sequence, Union

import numpy as np

from . import _native


def _mujoco():
    try:
        import mujoco
    except ImportError as e:  # pragma: no cover - the test command installs it
        raise ImportError("ftc.cosim needs MuJoCo: pip install mujoco") from e
    return mujoco


class MujocoPlant:
    """A MuJoCo model stepped as ftc's plant block (the object ``_native.cosimulate`` calls).

    Inputs of (1) come per sub-step from ftc's schedule, evaluated at the sub-step's midpoint:
    ``scale`` (actuator gain, loss of effectiveness), ``accel`` (additive faults, rad/s^2, applied
    as ``M(q_mid) accel`` with ``q_mid = q + q' dt / 2``), ``dist`` (tau_d, N m). Held inputs at
    the midpoint keep the sub-step second-order accurate in their time variation.

    Each input comes as an array with one row per MuJoCo step of the sample, or with one row
    when it is the same over the whole sample; ``accel`` and ``dist`` are None when zero. The
    sample's loop runs here, with every buffer allocated once: M(q_mid) accel is MuJoCo's own
    product (``mj_mulM``) on a second MjData, so the stepped state is never touched in between.
    """

    def __init__(self, mjcf: str):
        mujoco = _mujoco()
        self._mj = mujoco
        self.model = mujoco.MjModel.from_xml_string(mjcf)
        m = self.model
        if m.opt.integrator != mujoco.mjtIntegrator.mjINT_RK4:
            raise ValueError("MujocoPlant: the model must use integrator=\"RK4\" (as plant_mjcf writes it)")
        if m.nu != m.nv:
            raise ValueError(f"MujocoPlant: {m.nu} actuators for {m.nv} joints; one motor per joint expected")
        # Stages with nothing to do on ftc's MJCF cost a step time all the same: skip them when
        # they cannot act (the same run to the bit, about 15 % less per step).
        if m.ngeom == 0:  # nothing collides
            m.opt.disableflags |= int(mujoco.mjtDisableBit.mjDSBL_CONTACT)
        if m.ngeom == 0 and m.neq == 0 and m.ntendon == 0 and m.nflex == 0 and not m.jnt_limited.any() and not (m.dof_frictionloss > 0).any():
            m.opt.disableflags |= int(mujoco.mjtDisableBit.mjDSBL_CONSTRAINT)  # no constraint rows
        self.data = mujoco.MjData(m)
        self.dt = float(m.opt.timestep)
        d = self.data
        # Where M(q_mid) is computed: the position stages M needs, on data of its own.
        self._side = mujoco.MjData(m)
        if m.ntendon == 0 and m.nflex == 0:
            self._stages = (mujoco.mj_kinematics, mujoco.mj_comPos, mujoco.mj_crb)
        else:  # tendon armature and flexes enter M after mj_crb
            self._stages = (mujoco.mj_fwdPosition,)
        # Views into MuJoCo's memory (fixed for the life of the model and data) and buffers.
        self._gain = m.actuator_gainprm[:, 0]
        self._qpos, self._qvel, self._ctrl, self._qfrc = d.qpos, d.qvel, d.ctrl, d.qfrc_applied
        self._side_qpos = self._side.qpos
        self._qdd = np.zeros(m.nv)

    def reset(self):
        self._mj.mj_resetData(self.model, self.data)

    def _mass_times(self, q, accel, dist):
        """qfrc_applied = M(q) accel - dist (dist None: zero), M from the side data."""
        m, side = self.model, self._side
        self._side_qpos[:] = q
        for stage in self._stages:
            stage(m, side)
        self._mj.mj_mulM(m, side, self._qfrc, accel)
        if dist is not None:
            np.subtract(self._qfrc, dist, out=self._qfrc)

    def _forces(self, accel, dist):
        """qfrc_applied for inputs without an additive fault: -dist, or zero."""
        if dist is None:
            self._qfrc[:] = 0.0
        else:
            np.negative(dist, out=self._qfrc)

    def acceleration(self, q, qd, tau, scale, accel, dist):
        """q'' at (q, q') under tau and one sample's inputs (MuJoCo's qacc, constraints included).

        The returned array is a buffer of the plant's, overwritten by the next call."""
        self._gain[:] = scale
        if accel is None:
            self._forces(accel, dist)
        else:
            self._mass_times(q, accel, dist)
        self._qpos[:] = q
        self._qvel[:] = qd
        self._ctrl[:] = tau
        self._mj.mj_forward(self.model, self.data)
        np.copyto(self._qdd, self.data.qacc)
        return self._qdd

    def advance(self, q, qd, tau, n, scale, accel, dist, scale0, accel0, dist0):
        """One sample: q''(t) under the inputs at t, then ``n`` MuJoCo RK4 steps (the inputs'
        row m at step m; a one-row input is held over the sample). Returns (q, q', q''(t)),
        views and buffers valid until the next call."""
        qdd0 = self.acceleration(q, qd, tau, scale0, accel0, dist0)
        m, d, step = self.model, self.data, self._mj.mj_step
        gain, held_scale = self._gain, scale.shape[0] == 1
        gain[:] = scale[0]
        if accel is None and (dist is None or dist.shape[0] == 1):
            self._forces(None, None if dist is None else dist[0])
            if held_scale:
                for _ in range(n):
                    step(m, d)
            else:
                for i in range(n):
                    gain[:] = scale[i]
                    step(m, d)
            return self._qpos, self._qvel, qdd0
        half, qpos, qvel, qfrc, side, mid = 0.5 * self.dt, self._qpos, self._qvel, self._qfrc, self._side, self._side_qpos
        mul, stages, multiply, add, subtract = self._mj.mj_mulM, self._stages, np.multiply, np.add, np.subtract
        a_held = accel is not None and accel.shape[0] == 1
        d_held = dist is not None and dist.shape[0] == 1
        for i in range(n):
            if not held_scale:
                gain[:] = scale[i]
            di = None if dist is None else dist[0 if d_held else i]
            if accel is None:
                self._forces(None, di)
            else:
                # qfrc_applied = M(q_mid) accel - dist, q_mid = q + q' dt / 2
                multiply(qvel, half, out=mid)
                add(qpos, mid, out=mid)
                for stage in stages:
                    stage(m, side)
                mul(m, side, qfrc, accel[0 if a_held else i])
                if di is not None:
                    subtract(qfrc, di, out=qfrc)
            step(m, d)
        return qpos, qvel, qdd0


def check_plant_substeps(plant_substeps, what: str) -> None:
    """A clear error unless ``plant_substeps`` is a whole number >= 1."""
    if isinstance(plant_substeps, bool) or not isinstance(plant_substeps, int) or plant_substeps < 1:
        raise ValueError(f"{what}: plant_substeps {plant_substeps!r}: expected a whole number of RK4 steps per sample, at least 1")


def with_plant_substeps(scenario, plant_substeps: Optional[int], what: str = "cosim"):
    """``scenario`` (Scenario, built-in name or path), its plant at ``plant_substeps`` RK4
    steps per sample (MuJoCo's timestep h / plant_substeps); unchanged for None."""
    if plant_substeps is None:
        return scenario
    check_plant_substeps(plant_substeps, what)
    if isinstance(scenario, _native.Scenario):
        s = scenario.copy()
    elif os.path.exists(os.fspath(scenario)):
        s = _native.Scenario.load(os.fspath(scenario))
    else:
        s = _native.Scenario.builtin(str(scenario))
    s["timing.plant_substeps"] = plant_substeps
    return s


def cosim(scenario, controller: Optional[str] = None, observer: Optional[str] = None, monitors: Optional[Sequence[str]] = None, out: Union[None, str, "os.PathLike[str]"] = None, figures: bool = True, plant_substeps: Optional[int] = None):
    """Run ``scenario`` (Scenario, built-in name or path) with MuJoCo as the plant.

    Same arguments and Result as ``ftc.run`` (``controller`` by name); with ``out``, writes the
    files of ``ftc run --out`` (metrics.json, timing.json, runs/<id>.csv, figures). The run's id
    ends in ``-mujoco``. The scenario's robot must be a rigid-body model (not the closed-form
    ``puma560-akb``: use ``puma560-akb-links`` with the wrist locked). ``plant_substeps``
    (None: the scenario's ``timing.plant_substeps``) sets MuJoCo's RK4 steps per sample; the
    controller and observers keep the scenario's own timing.
    """
    from . import Result

    scenario = with_plant_substeps(scenario, plant_substeps)
    plant = MujocoPlant(_native.plant_mjcf(scenario))
    d, err, t = _native.cosimulate(scenario, plant, controller, observer, list(monitors) if monitors is not None else None, None if out is None else os.fspath(out), figures)
    r = Result(d)
    if err is not None:
        if hasattr(err, "add_note"):
            err.add_note(f"ftc.cosim: the MuJoCo plant raised at t = {t:.4f} s; the run stopped there ({len(r)} samples kept, the exception's .result)")
        try:
            err.result = r
        except AttributeError:
            pass
        raise err
    return r
