//! ftc's own plant: robot dynamics with faults, friction and disturbance, (1).

use nalgebra::{SVector, Vector3};

use super::{JointState, Plant};
use crate::fault::{FaultKind, TimeInputs, Uncertainty};
use crate::robot::RobotModel;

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
        self.acceleration_with(&self.uncertainty.time_inputs(t), x, tau)
    }

    /// q'' of (1) given the time-dependent inputs at the current time.
    #[inline(always)]
    pub fn acceleration_with(&self, u: &TimeInputs<N>, x: &JointState<N>, tau: &SVector<f64, N>) -> SVector<f64, N> {
        let d = self.robot.dynamics(&x.q, &x.qd);
        let rhs = tau.component_mul(&u.torque_scale) - d.bias - self.uncertainty.friction_torque(&x.q, &x.qd) - u.disturbance;
        match d.solve_mass(&rhs) {
            Some(a) => a + u.acceleration - u.literal_gain.component_mul(tau),
            None => SVector::repeat(f64::NAN),
        }
    }

    /// Integrates one sample of `substeps` classical RK4 steps of length dt with tau held
    /// (SPEC section 3). Returns the new state and q'' at the start (the first RK4 stage),
    /// from which the loop records the true Omega. Time inputs are evaluated once per distinct
    /// stage time: 2 substeps + 1 per sample instead of 4 substeps.
    #[inline]
    pub fn integrate_sample(&self, t: f64, x: &JointState<N>, tau: &SVector<f64, N>, dt: f64, substeps: usize) -> (JointState<N>, SVector<f64, N>) {
        let half = 0.5 * dt;
        let at = |j: usize| self.uncertainty.time_inputs(t + j as f64 * half);
        let mut u0 = at(0);
        let mut x = *x;
        let mut first = SVector::zeros();
        for m in 0..substeps {
            let (um, u1) = (at(2 * m + 1), at(2 * m + 2));
            let f = |u: &TimeInputs<N>, s: &JointState<N>| (s.qd, self.acceleration_with(u, s, tau));
            let shift = |k: &(SVector<f64, N>, SVector<f64, N>), a: f64| JointState { q: x.q + k.0 * a, qd: x.qd + k.1 * a };
            let k1 = f(&u0, &x);
            if m == 0 {
                first = k1.1;
            }
            let k2 = f(&um, &shift(&k1, half));
            let k3 = f(&um, &shift(&k2, half));
            let k4 = f(&u1, &shift(&k3, dt));
            let w = dt / 6.0;
            x = JointState {
                q: x.q + (k1.0 + (k2.0 + k3.0) * 2.0 + k4.0) * w,
                qd: x.qd + (k1.1 + (k2.1 + k3.1) * 2.0 + k4.1) * w,
            };
            u0 = u1;
        }
        (x, first)
    }
}

impl<R: RobotModel<N>, const N: usize> Plant<N> for FaultyPlant<R, N> {
    #[inline]
    fn advance(&mut self, t: f64, x: &JointState<N>, tau: &SVector<f64, N>, h: f64, substeps: usize) -> (JointState<N>, SVector<f64, N>) {
        self.integrate_sample(t, x, tau, h / substeps as f64, substeps)
    }

    fn acceleration(&self, t: f64, x: &JointState<N>, tau: &SVector<f64, N>) -> SVector<f64, N> {
        FaultyPlant::acceleration(self, t, x, tau)
    }

    fn tool_position(&self, q: &SVector<f64, N>) -> Vector3<f64> {
        self.robot.tool_position(q)
    }
}
