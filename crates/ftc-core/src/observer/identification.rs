//! Fault identification (beyond the paper, which stops at detection): for a joint whose alarm
//! is raised, is the fault additive or a loss of effectiveness, and how large is the loss?
//!
//! With the faults placed as in SPEC section 1, `Omega = -M^-1 (theta o tau) + a`: a loss of
//! effectiveness theta_i = c_i gamma_i scales the joint's own applied torque, an additive fault
//! a_i adds an acceleration to its own joint. In torque units, `r = M Omega_hat`, a loss stays
//! in its own row: `r_i = -theta_i tau_i + (M a)_i`, and an additive fault a_j leaks into
//! every row through M_ij. The leak of the set A of joints already identified as additive is
//! removed exactly: their rows give `r_A = M_AA a_A`, so `r~_i = r_i - sum_{j in A, j != i}
//! M_ij (M_AA^-1 r_A)_j` (a Schur complement; without it joint 1's additive fault in
//! `paper-fault` reads as part of joint 2's loss).
//!
//! Regressing r~_i on the applied tau_i is biased under a compensating controller: tau then
//! contains `-M Omega_c ~ -r`, so a loss near 1 fits any fault on a joint that needs little
//! nominal torque (the residual of that fit shrinks with 1 - theta; joint 1 of `paper-fault`
//! comes out as a 100 % loss that way). With a driving observer, `r~_i = -theta_i tau_i` is
//! rewritten exactly in the exogenous torque `z_i = tau_i + r~_i` (the joint's torque without
//! its own compensation, which a loss scales as well), `(1 - theta) r~ = -theta z`, so
//!
//! ```text
//! loss:      r~_i = -beta_i z_i,   theta_i = beta_i / (1 + beta_i)
//! additive:  r~_i = b_i            (constant over the window)
//! ```
//!
//! and without compensation z_i = tau_i and theta_i = beta_i. Both are one-parameter least
//! squares fits over exponentially weighted sums with time constant `window` (the additive
//! model is local: an additive fault need only be constant over a window), restarted when the
//! joint's alarm first rises (fault-free samples would pull theta to 0). Each alarmed sample
//! adds the log ratio of the two residuals, `ln(rss_additive / rss_loss)`, to the joint's
//! evidence; the kind is a loss while the evidence is positive and theta lies in [0, 1). The
//! loss estimate is the current window's. A later alarm of the same joint (|Omega_hat| dipping
//! under the threshold while a loss acts on a torque crossing zero) does not restart the fit.
//! Uncertainty: the standard error of beta, `sqrt(s^2 / sum z^2)`, carried to theta by the
//! delta method; residuals of a sampled sliding-mode observer are correlated in time, so this
//! understates the real uncertainty.

use nalgebra::{SMatrix, SVector};
use serde::{Deserialize, Serialize};

/// What the identification says of one joint.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum IdentifiedKind {
    /// An additive fault: an acceleration on the joint's own row.
    Additive,
    /// A loss of effectiveness of the joint's actuator.
    Loss,
}

impl IdentifiedKind {
    /// Recorded code: 1 additive, 2 loss (0 = nothing identified).
    pub fn code(kind: Option<IdentifiedKind>) -> f64 {
        match kind {
            None => 0.0,
            Some(IdentifiedKind::Additive) => 1.0,
            Some(IdentifiedKind::Loss) => 2.0,
        }
    }
}

/// The current identification of one joint.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct JointIdentification {
    /// None until the joint's first alarm has gathered enough samples.
    pub kind: Option<IdentifiedKind>,
    /// theta = c gamma, the fraction of torque lost (meaningful when `kind` is a loss).
    pub loss: f64,
    /// Standard error of `loss` by the delta method (an understatement, see the module doc);
    /// `f64::MAX` when no finite fit exists yet.
    pub loss_std: f64,
}

/// Sums of one joint's two fits: loss `y = -beta z` and additive `y = b`.
#[derive(Clone, Copy, Debug, Default)]
struct Sums {
    w: f64,
    z: f64,
    y: f64,
    zz: f64,
    zy: f64,
    yy: f64,
}

impl Sums {
    #[inline]
    fn add(&mut self, l: f64, z: f64, y: f64) {
        self.w = l * self.w + 1.0;
        self.z = l * self.z + z;
        self.y = l * self.y + y;
        self.zz = l * self.zz + z * z;
        self.zy = l * self.zy + z * y;
        self.yy = l * self.yy + y * y;
    }

    /// beta, its variance, and the residuals of the loss and the additive model.
    fn fit(&self) -> Option<(f64, f64, f64, f64)> {
        if !(self.zz > 0.0 && self.w > 1.0) {
            return None;
        }
        let beta = -self.zy / self.zz;
        let rss_loss = (self.yy - self.zy * self.zy / self.zz).max(0.0);
        let rss_add = (self.yy - self.y * self.y / self.w).max(0.0);
        let var = rss_loss / (self.w - 1.0) / self.zz;
        Some((beta, var, rss_loss, rss_add))
    }
}

/// Bound on one sample's log residual ratio, so that a window with a residual of exactly 0
/// (noise-free data) cannot outweigh everything before it.
const LOG_RATIO_CAP: f64 = 10.0;

/// Fault identifier of all joints; no allocation, O(N^2) per sample.
#[derive(Clone, Debug)]
pub struct FaultIdentifier<const N: usize> {
    decay: f64,
    /// Effective number of samples before an estimate is reported.
    min_weight: f64,
    compensated: bool,
    window: [Sums; N],
    /// Accumulated log-likelihood ratio, loss over additive, since the first alarm.
    evidence: [f64; N],
    state: [JointIdentification; N],
}

impl<const N: usize> FaultIdentifier<N> {
    /// `window`: time constant of the exponential weighting, s; `h`: sample period, s;
    /// `compensated`: whether the controller subtracts a driving observer's estimate.
    pub fn new(window: f64, h: f64, compensated: bool) -> Self {
        let samples = (window / h).max(1.0);
        Self {
            decay: (-1.0 / samples).exp(),
            min_weight: (0.05 * samples).max(2.0),
            compensated,
            window: [Sums::default(); N],
            evidence: [0.0; N],
            state: [JointIdentification::default(); N],
        }
    }

    /// Nothing identified, fits and evidence cleared.
    pub fn reset(&mut self) {
        self.window = [Sums::default(); N];
        self.evidence = [0.0; N];
        self.state = [JointIdentification::default(); N];
    }

    /// The current identification per joint.
    pub fn joints(&self) -> &[JointIdentification; N] {
        &self.state
    }

    /// One sample: the nominal M, `Omega_hat`, the applied torque, the alarms after this
    /// sample and where they rose in it.
    pub fn update(&mut self, m: &SMatrix<f64, N, N>, estimate: &SVector<f64, N>, tau: &SVector<f64, N>, alarm: &[bool; N], raised: &[bool; N]) {
        let additive: [bool; N] = std::array::from_fn(|j| self.state[j].kind == Some(IdentifiedKind::Additive));
        let r = m * estimate;
        let mut leak_free = r;
        if additive.iter().any(|&a| a) {
            // M_AA (positive definite, as M) embedded in the identity: one fixed-size solve gives a_A.
            let p = SMatrix::<f64, N, N>::from_fn(|i, j| if additive[i] && additive[j] { m[(i, j)] } else if i == j { 1.0 } else { 0.0 });
            let r_a = SVector::<f64, N>::from_fn(|i, _| if additive[i] { r[i] } else { 0.0 });
            if let Some(a) = p.cholesky().map(|c| c.solve(&r_a)) {
                for i in 0..N {
                    for j in (0..N).filter(|&j| j != i && additive[j]) {
                        leak_free[i] -= m[(i, j)] * a[j];
                    }
                }
            }
        }
        for i in 0..N {
            let r = leak_free[i];
            // Only the first alarm restarts the fit: a fault that persists while |Omega_hat|
            // dips under the threshold (a loss on a torque crossing zero) is the same fault.
            if raised[i] && self.state[i].kind.is_none() {
                self.window[i] = Sums::default();
                self.evidence[i] = 0.0;
            }
            let z = if self.compensated { tau[i] + r } else { tau[i] };
            self.window[i].add(self.decay, z, r);
            if !alarm[i] || self.window[i].w < self.min_weight {
                continue;
            }
            let Some((beta, var, loss_rss, add_rss)) = self.window[i].fit() else { continue };
            let (theta, std) = if self.compensated { (beta / (1.0 + beta), var.sqrt() / ((1.0 + beta) * (1.0 + beta))) } else { (beta, var.sqrt()) };
            let tiny = f64::MIN_POSITIVE;
            self.evidence[i] += ((add_rss + tiny) / (loss_rss + tiny)).ln().clamp(-LOG_RATIO_CAP, LOG_RATIO_CAP);
            let st = &mut self.state[i];
            if theta.is_finite() && std.is_finite() || st.kind.is_none() {
                (st.loss, st.loss_std) = if theta.is_finite() && std.is_finite() { (theta, std) } else { (0.0, f64::MAX) };
            }
            let loss = self.evidence[i] > 0.0 && (0.0..1.0).contains(&st.loss);
            st.kind = Some(if loss { IdentifiedKind::Loss } else { IdentifiedKind::Additive });
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Matrix2, Vector2};

    /// Data of the model `r = -theta o tau + M a` (plus noise), the applied torque tau being
    /// tau_n, or with a converged compensation tau_n - M Omega.
    fn run(theta: Vector2<f64>, a: impl Fn(f64) -> Vector2<f64>, compensated: bool) -> [JointIdentification; 2] {
        let h = 1e-3;
        let mut id = FaultIdentifier::<2>::new(1.0, h, compensated);
        for k in 0..3000 {
            let t = k as f64 * h;
            let m = Matrix2::new(3.0 + 0.5 * t.cos(), 0.6 * (0.7 * t).sin(), 0.6 * (0.7 * t).sin(), 1.5);
            let tau_n = Vector2::new(20.0 + 10.0 * (2.0 * t).sin(), 5.0 + 3.0 * (1.3 * t).cos());
            // Omega = -M^-1 theta o tau + a and, compensated, tau = tau_n - M Omega.
            let (tau, omega) = if compensated {
                // (I - Theta) M Omega = -Theta tau_n + M a.
                let lhs = Matrix2::from_diagonal(&theta.map(|v| 1.0 - v)) * m;
                let omega = lhs.try_inverse().unwrap() * (-theta.component_mul(&tau_n) + m * a(t));
                (tau_n - m * omega, omega)
            } else {
                (tau_n, m.try_inverse().unwrap() * (-theta.component_mul(&tau_n)) + a(t))
            };
            // Measurement-like noise, so that the fit has a residual to weigh the causes by.
            let r = m * omega + Vector2::new(0.05 * (91.0 * t).sin(), 0.05 * (73.0 * t + 1.0).cos());
            id.update(&m, &(m.try_inverse().unwrap() * r), &tau, &[true, true], &[k == 0, k == 0]);
        }
        *id.joints()
    }

    #[test]
    fn separates_a_loss_from_an_additive_fault() {
        for compensated in [false, true] {
            let j = run(Vector2::new(0.4, 0.0), |_| Vector2::new(0.0, 7.0), compensated);
            assert_eq!(j[0].kind, Some(IdentifiedKind::Loss), "compensated {compensated}: {j:?}");
            assert!((j[0].loss - 0.4).abs() < 2e-3, "{j:?}");
            assert!(j[0].loss_std > 0.0 && j[0].loss_std < 2e-3, "{j:?}");
            assert_eq!(j[1].kind, Some(IdentifiedKind::Additive), "compensated {compensated}: {j:?}");
        }
    }

    #[test]
    fn an_additive_fault_does_not_leak_into_the_other_joints_loss() {
        let j = run(Vector2::new(0.0, 0.35), |_| Vector2::new(12.0, 0.0), true);
        assert_eq!(j[0].kind, Some(IdentifiedKind::Additive), "{j:?}");
        assert_eq!(j[1].kind, Some(IdentifiedKind::Loss), "{j:?}");
        assert!((j[1].loss - 0.35).abs() < 2e-3, "{j:?}");
    }
}
