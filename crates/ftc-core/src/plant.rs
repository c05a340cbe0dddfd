//! The plant of Fig. 1: robot dynamics with faults, friction and disturbance, (1).

use nalgebra::SVector;

use crate::fault::{FaultKind, Uncertainty};
use crate::robot::RobotModel;

/// Joint positions and velocities.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct JointState<const N: usize> {
    pub q: SVector<f64, N>,
    pub qd: SVector<f64, N>,
}

/// True system `q'' = M^-1 (s(t) o tau - C q' - G - F - tau_d) + a_f(t, tau)` (1), where the
/// loss-of-effectiveness scale s and the additive acceleration a_f come from the faults.
#[derive(Clone, Debug)]
pub struct FaultyPlant<R, const N: usize> {
    pub robot: R,
    uncertainty: Uncertainty<N>,
}

impl<R: RobotModel<N>, const N: usize> FaultyPlant<R, N> {
    /// Signals are merged per frequency once here, so the right-hand side pays one `sin_cos`
    /// per distinct frequency.
    pub fn new(robot: R, mut uncertainty: Uncertainty<N>) -> Self {
        for f in &mut uncertainty.faults {
            if let FaultKind::Additive { signal } = &mut f.kind {
                *signal = signal.merged();
            }
        }
        if let Some(d) = &mut uncertainty.disturbance {
            for s in d.iter_mut() {
                *s = s.merged();
            }
        }
        Self { robot, uncertainty }
    }

    pub fn uncertainty(&self) -> &Uncertainty<N> {
        &self.uncertainty
    }

    /// q'' of (1) with the held torque tau. Non-finite if M is not positive definite.
    #[inline]
    pub fn acceleration(&self, t: f64, x: &JointState<N>, tau: &SVector<f64, N>) -> SVector<f64, N> {
        let d = self.robot.dynamics(&x.q, &x.qd);
        let fx = self.uncertainty.fault_effect(t, tau);
        let rhs = tau.component_mul(&fx.torque_scale) - d.cqd - d.g - self.uncertainty.resisting_torque(t, &x.q, &x.qd);
        match d.solve_mass(&rhs) {
            Some(a) => a + fx.acceleration,
            None => SVector::repeat(f64::NAN),
        }
    }

    /// One classical RK4 step of length dt with tau held (SPEC section 3).
    #[inline]
    pub fn rk4_step(&self, t: f64, x: &JointState<N>, tau: &SVector<f64, N>, dt: f64) -> JointState<N> {
        let f = |t: f64, s: &JointState<N>| (s.qd, self.acceleration(t, s, tau));
        let shift = |k: &(SVector<f64, N>, SVector<f64, N>), a: f64| JointState { q: x.q + k.0 * a, qd: x.qd + k.1 * a };
        let k1 = f(t, x);
        let k2 = f(t + 0.5 * dt, &shift(&k1, 0.5 * dt));
        let k3 = f(t + 0.5 * dt, &shift(&k2, 0.5 * dt));
        let k4 = f(t + dt, &shift(&k3, dt));
        let w = dt / 6.0;
        JointState {
            q: x.q + (k1.0 + (k2.0 + k3.0) * 2.0 + k4.0) * w,
            qd: x.qd + (k1.1 + (k2.1 + k3.1) * 2.0 + k4.1) * w,
        }
    }
}
