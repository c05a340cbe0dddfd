//! Time-delay control (Hsia and Gao, ICRA 1990; Youcef-Toumi and Ito, ASME JDSMC 112(1),
//! 1990; for robot arms Jin, Lee, Chang and Choi, IEEE TIE 56(9), 2009): the arm written as
//! `tau = M_bar q'' + H` with a constant diagonal M_bar and everything else in H, and H taken
//! from one sample ago: `tau = M_bar (q_d'' - Kd e' - Kp e) + H_hat`,
//! `H_hat = tau(t - h) - M_bar q''(t - h)`, e = q - q_d as in the CTC.
//!
//! q''(t - h) is the backward difference `(q'(t) - q'(t - h)) / h` of the measured velocities,
//! h being the interval since the previous sample (the online block's measured one): the mean
//! acceleration over the period the held tau(t - h) drove, so on a unit-mass double
//! integrator with M_bar = 1 and a constant disturbance H_hat is exact from the second sample
//! on and the error obeys `e'' + Kd e' + Kp e = 0` (sampled). Stable while
//! `|| I - M^-1 M_bar || < 1` (the TDC condition, e.g. Jin et al.). At the first sample after a reset there is
//! no delayed sample: H_hat is the nominal model's `C q' + G + (M - M_bar) v`, so that torque
//! is the CTC's. The stored tau(t - h) is the law's own; with torque limits biting, the
//! applied torque differs and H_hat carries the difference. No observer compensation: H_hat
//! is the law's own fault estimate.

use nalgebra::{SMatrix, SVector};
use serde::{Deserialize, Serialize};

use super::{Controller, Reference};
use crate::robot::DynamicsTerms;
use crate::state::JointState;

/// The TDC's gains. Defaults: Kp = 200 1/s^2 and Kd = 10 1/s, the CTC's, so the error
/// dynamics have the CTC's poles; M_bar empty: the diagonal of the nominal M at the first
/// measured state after a reset (on `paper-fault`'s PUMA 560 run `|| I - M^-1 M_bar ||` then
/// stays at most 0.48, Frobenius norm, checked in the tests), times `m_bar_scale` (1). The
/// scale is the TDC's stability knob: `I - s M^-1 D` has eigenvalues `1 - s lambda_i(M^-1 D)`,
/// so an arm whose M is far from diagonal (no motor inertia, e.g. the Panda) needs s < 1.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TdeParams {
    /// Kp, 1/s^2.
    pub kp: f64,
    /// Kd, 1/s.
    pub kd: f64,
    /// Diagonal of M_bar per joint, kg m^2; empty: M's diagonal at the first sample.
    pub m_bar: Vec<f64>,
    /// Factor on M_bar (given or taken from M), > 0.
    #[serde(default = "default_m_bar_scale")]
    pub m_bar_scale: f64,
}

fn default_m_bar_scale() -> f64 {
    1.0
}

impl Default for TdeParams {
    fn default() -> Self {
        Self { kp: 200.0, kd: 10.0, m_bar: Vec::new(), m_bar_scale: 1.0 }
    }
}

/// The TDC with its delayed sample (q', tau) and M_bar.
#[derive(Clone, Debug)]
pub struct TimeDelayControl<const N: usize> {
    kp: f64,
    kd: f64,
    dt: f64,
    given: Option<SVector<f64, N>>,
    scale: f64,
    m_bar: Option<SVector<f64, N>>,
    previous: Option<(SVector<f64, N>, SVector<f64, N>)>,
}

impl<const N: usize> TimeDelayControl<N> {
    /// The law over the sample period `h`, s, until told otherwise; `p.m_bar` has N entries
    /// or none.
    pub fn new(p: &TdeParams, h: f64) -> Self {
        let given = (p.m_bar.len() == N).then(|| SVector::from_fn(|i, _| p.m_bar_scale * p.m_bar[i]));
        Self { kp: p.kp, kd: p.kd, dt: h, given, scale: p.m_bar_scale, m_bar: given, previous: None }
    }

    /// M_bar's diagonal, kg m^2; None before the first sample when taken from M.
    pub fn m_bar(&self) -> Option<&SVector<f64, N>> {
        self.m_bar.as_ref()
    }
}

impl<const N: usize> Controller<N> for TimeDelayControl<N> {
    fn fork(&self) -> Option<Box<dyn Controller<N>>> {
        Some(Box::new(self.clone()))
    }

    fn name(&self) -> &'static str {
        "tde"
    }

    fn uses_compensation(&self) -> bool {
        false
    }

    fn reset(&mut self) {
        self.m_bar = self.given;
        self.previous = None;
    }

    fn set_interval(&mut self, dt: f64) {
        self.dt = dt;
    }

    fn torque(&mut self, x: &JointState<N>, r: &Reference<N>, d: &DynamicsTerms<N>, _c: &SVector<f64, N>) -> SVector<f64, N> {
        let scale = self.scale;
        let m_bar = *self.m_bar.get_or_insert_with(|| d.m.diagonal() * scale);
        let v = r.qdd - (x.qd - r.qd) * self.kd - (x.q - r.q) * self.kp;
        let h_hat = match &self.previous {
            Some((qd, tau)) => tau - m_bar.component_mul(&((x.qd - qd) / self.dt)),
            None => d.bias + (d.m - SMatrix::from_diagonal(&m_bar)) * v,
        };
        let tau = m_bar.component_mul(&v) + h_hat;
        self.previous = Some((x.qd, tau));
        tau
    }
}
