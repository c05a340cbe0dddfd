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
    """

    def __init__(self, mjcf: str):
        mujoco = _mujoco()
        self._mj = mujoco
        self.model = mujoco.MjModel.from_xml_string(mjcf)
        if self.model.opt.integrator != mujoco.mjtIntegrator.mjINT_RK4:
            raise ValueError("MujocoPlant: the model must use integrator=\"RK4\" (as plant_mjcf writes it)")
        if self.model.nu != self.model.nv:
            raise ValueError(f"MujocoPlant: {self.model.nu} actuators for {self.model.nv} joints; one motor per joint expected")
        self.data = mujoco.MjData(self.model)
        self.dt = float(self.model.opt.timestep)
        n = self.model.nv
        self._m = np.zeros((n, n))

    def reset(self):
        self._mj.mj_resetData(self.model, self.data)

    def _mass(self, q):
        d = self.data
        d.qpos[:] = q
        self._mj.mj_fwdPosition(self.model, d)
        if hasattr(d, "qM"):  # MuJoCo < 4: mj_fullM(m, dst, qM)
            self._mj.mj_fullM(self.model, self._m, d.qM)
        else:  # MuJoCo 4: mj_fullM(m, d, dst)
            self._mj.mj_fullM(self.model, d, self._m)
        return self._m

    def _apply(self, q_mid, scale, accel, dist):
        self.model.actuator_gainprm[:, 0] = scale
        self.data.qfrc_applied[:] = self._mass(q_mid) @ accel - dist

    def acceleration(self, q, qd, tau, scale, accel, dist):
        """q'' at (q, q') under tau and the inputs of row 0 (MuJoCo's qacc, constraints included)."""
        d = self.data
        self._apply(q, scale[0], accel[0], dist[0])
        d.qpos[:] = q
        d.qvel[:] = qd
        d.ctrl[:] = tau
        self._mj.mj_forward(self.model, d)
        return d.qacc.copy()

    def advance(self, q, qd, tau, scale, accel, dist, scale0, accel0, dist0):
        """One sample: q''(t) under the inputs at t, then one MuJoCo RK4 step per row."""
        qdd0 = self.acceleration(q, qd, tau, scale0, accel0, dist0)
        d = self.data
        d.qpos[:] = q
        d.qvel[:] = qd
        for m in range(scale.shape[0]):
            q_now = d.qpos.copy()
            self._apply(q_now + 0.5 * self.dt * d.qvel, scale[m], accel[m], dist[m])
            d.qpos[:] = q_now
            self._mj.mj_step(self.model, d)
        return d.qpos.copy(), d.qvel.copy(), qdd0


def cosim(scenario, controller: Optional[str] = None, observer: Optional[str] = None, monitors: Optional[Sequence[str]] = None, out: Union[None, str, "os.PathLike[str]"] = None, figures: bool = True):
    """Run ``scenario`` (Scenario, built-in name or path) with MuJoCo as the plant.

    Same arguments and Result as ``ftc.run`` (``controller`` by name); with ``out``, writes the
    files of ``ftc run --out`` (metrics.json, timing.json, runs/<id>.csv, figures). The run's id
    ends in ``-mujoco``. The scenario's robot must be a rigid-body model (not the closed-form
    ``puma560-akb``: use ``puma560-akb-links`` with the wrist locked).
    """
    from . import Result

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
