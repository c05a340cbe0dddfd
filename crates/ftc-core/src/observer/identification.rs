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
//! model is local: an additive fault need only be constant over a window), restarted at the
//! joint's first alarm (fault-free samples would pull theta to 0; a later alarm of the same
//! joint, |Omega_hat| dipping under the threshold while a loss acts on a torque crossing
//! zero, is the same fault). Before the fits, r is cleared of the joint's nuisance terms
//! (constant, viscous and dry friction) fitted on its healthy window and held from the
//! alarm ([`super::nuisance`]), so that friction and an offset are not read as a fault.
//!
//! **The kind, by a sequential test** (Wald's thresholds on a generalized likelihood ratio):
//! each alarmed sample is predicted by the two fits of the window before it; the test sums
//! the squared one-step prediction errors of each model, `P_L` and `P_A`, over the same
//! exponential window as the fits, and weighs them as Gaussian errors of unknown variance per
//! model over the window's `n = w h / correlation_time` independent samples (samples of a
//! sampled observer are not independent: one per correlation time):
//!
//! ```text
//! lambda = n / 2 ln(P_A / P_L)
//! ```
//!
//! The test decides "loss" at `ln((1 - p) / p)` and "additive" at `ln(p / (1 - p))`, p =
//! `error_probability` for both errors, and its decision stands. Until then the kind is
//! undecided. A "loss" outside [0, 1) is not a loss. The ratio of summed errors, not a sum of
//! per-sample ratios under each fit's own in-window variance: a fit that is nearly exact
//! over its window (a loss on a steady torque) would otherwise pay for its next small
//! prediction error with the inverse of that tiny variance, and lose to the additive model
//! whose looser fit forgives it.
//! Both fits and the test see y and z through the same first-order low-pass, one correlation
//! time long, restarted with the window: the residual is the observer's smoothed view of the
//! fault and z is not, so under measurement noise the torque's chatter, which a loss scales
//! and the observer smooths, counted against the loss model (losses right in 7-14 % of the
//! decided noisy runs of `paper-identification` without it, 42-57 % with it).
//! The error probabilities hold for independent Gaussian errors; those of an observer's
//! residual are neither, so they are a design value, not a measured rate.
//! Under compensation the loss model's errors are the observer's own, amplified by the loop
//! the loss closes: a residual error eps gives `y = -beta z + eps / (1 - theta)`, while an
//! additive fault's residual carries eps once. Both are counted in y, the quantity both models
//! predict; counting the loss model's in the fault torque instead (`y + theta tau`, its error
//! divided by 1 + beta) drops the Jacobian 1 / (1 - theta) of that change of variable, and
//! was measured to call additive ramps and sines losses (ramps right in 59-67 % of the decided
//! runs, sines in 51-89 %, against 91-95 % in the same trial without it).
//! Uncertainty of the loss: the standard error of beta, `sqrt(s^2 / sum z^2)`, carried to
//! theta by the delta method; it understates the real one for the same reason.

use nalgebra::{SMatrix, SVector, Vector3};
use serde::{Deserialize, Serialize};

use super::nuisance::{features, NuisanceFit};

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
    /// None until the sequential test first decides, after the joint's first alarm.
    pub kind: Option<IdentifiedKind>,
    /// theta = c gamma, the fraction of torque lost (meaningful when `kind` is a loss).
    pub loss: f64,
    /// Standard error of `loss` by the delta method (an understatement, see the module doc);
    /// `f64::MAX` when no finite fit exists yet.
    pub loss_std: f64,
}

/// How the identification weighs its data (`[detection]`'s `identification_*`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct IdentificationParams {
    /// Time constant of the fits' exponential window after the alarm, s.
    pub window: f64,
    /// Time constant of the healthy window's nuisance fit, s.
    pub nuisance_window: f64,
    /// Probability of each wrong decision of the sequential test (loss for additive and
    /// additive for loss), in (0, 0.5).
    pub error_probability: f64,
    /// Time over which the residual's errors count as one independent sample, s.
    pub correlation_time: f64,
    /// Time after the first alarm that the fits and the test leave to the fault's onset and
    /// the observer's convergence, s.
    pub settle: f64,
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

/// One window's two fits.
struct Fit {
    beta: f64,
    /// Variance of beta.
    var: f64,
    /// The additive model's constant.
    b: f64,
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

    /// beta of the loss fit and its residual sum of squares.
    #[inline]
    fn loss_fit(&self) -> Option<(f64, f64)> {
        if !(self.zz > 0.0 && self.w > 1.0) {
            return None;
        }
        let beta = -self.zy / self.zz;
        Some((beta, (self.yy - self.zy * self.zy / self.zz).max(0.0)))
    }

    /// The t statistic of the loss fit's beta, `beta / se(beta)`: how many standard errors
    /// the window's loss stands from none (bounded to +-1e9; beta = 0 is theta = 0 with or
    /// without compensation).
    #[inline]
    fn loss_significance(&self) -> Option<f64> {
        let (beta, rss) = self.loss_fit()?;
        let t = beta / ((rss / (self.w - 1.0) / self.zz).sqrt() + f64::MIN_POSITIVE);
        t.is_finite().then(|| t.clamp(-1e9, 1e9))
    }

    fn fit(&self) -> Option<Fit> {
        let (beta, rss_loss) = self.loss_fit()?;
        let var = rss_loss / (self.w - 1.0) / self.zz;
        Some(Fit { beta, var, b: self.y / self.w })
    }
}

/// The variance floor of the test, relative to the window's mean square of y: a fit that
/// is exact (noise-free data) is not infinitely sure.
const RELATIVE_VARIANCE_FLOOR: f64 = 1e-12;

/// The test's evidence: exponentially weighted sums of the two models' squared one-step
/// prediction errors.
#[derive(Clone, Copy, Debug, Default)]
struct Evidence {
    w: f64,
    loss: f64,
    add: f64,
}

impl Evidence {
    #[inline]
    fn add(&mut self, l: f64, e_loss: f64, e_add: f64) {
        self.w = l * self.w + 1.0;
        self.loss = l * self.loss + e_loss * e_loss;
        self.add = l * self.add + e_add * e_add;
    }

    /// The generalized log-likelihood ratio, loss over additive, of Gaussian prediction errors
    /// of unknown variance per model, over `w * weight` independent samples.
    #[inline]
    fn llr(&self, weight: f64, floor: f64) -> f64 {
        let v = 0.5 * self.w * weight * ((self.add / self.w).max(floor) / (self.loss / self.w).max(floor)).ln();
        if v.is_finite() { v } else { 0.0 }
    }
}

/// One joint's state.
#[derive(Clone, Copy, Debug)]
struct Joint {
    started: bool,
    /// The loss statistic's fit, never restarted.
    running: Sums,
    /// Samples since the first alarm.
    since: u64,
    window: Sums,
    nuisance: NuisanceFit,
    /// The sequential test's evidence and its log-likelihood ratio.
    evidence: Evidence,
    llr: f64,
    /// y and z through the low-pass of time constant `correlation_time`, restarted with the
    /// window (None: at the next sample).
    smoothed: Option<(f64, f64)>,
    state: JointIdentification,
}

impl Joint {
    /// A new window: the fits, their smoothing and the test's evidence start over.
    fn restart(&mut self) {
        (self.window, self.smoothed) = (Sums::default(), None);
        (self.evidence, self.llr) = (Evidence::default(), 0.0);
    }
}

/// Fault identifier of all joints; no allocation, O(N^2) per sample.
#[derive(Clone, Debug)]
pub struct FaultIdentifier<const N: usize> {
    decay: f64,
    /// Effective number of samples before an estimate is reported.
    min_weight: f64,
    compensated: bool,
    /// h / correlation_time.
    evidence_weight: f64,
    /// Samples after the first alarm at which the fits restart and the test begins.
    settle_samples: u64,
    /// The test's thresholds: decide a loss at or above, additive at or below minus it.
    decide: f64,
    fresh: Joint,
    joints: [Joint; N],
    statistic: [f64; N],
}

impl<const N: usize> FaultIdentifier<N> {
    /// `h`: sample period, s; `compensated`: whether the controller subtracts a driving
    /// observer's estimate.
    pub fn new(p: &IdentificationParams, h: f64, compensated: bool) -> Self {
        let samples = (p.window / h).max(1.0);
        let fresh = Joint { started: false, running: Sums::default(), since: 0, window: Sums::default(), nuisance: NuisanceFit::new(p.nuisance_window, h), evidence: Evidence::default(), llr: 0.0, smoothed: None, state: JointIdentification::default() };
        Self {
            decay: (-1.0 / samples).exp(),
            min_weight: (0.05 * samples).max(2.0),
            compensated,
            evidence_weight: h / p.correlation_time,
            settle_samples: (p.settle / h).round() as u64,
            decide: ((1.0 - p.error_probability) / p.error_probability).ln(),
            fresh,
            joints: [fresh; N],
            statistic: [0.0; N],
        }
    }

    /// Nothing identified, fits, nuisance and evidence cleared.
    pub fn reset(&mut self) {
        self.joints = [self.fresh; N];
        self.statistic = [0.0; N];
    }

    /// Per joint, the loss statistic: the t statistic of the loss fit `r = -beta z` over the
    /// last `window`, on every sample whatever the alarm (before the alarm on the residual
    /// less a nuisance fit that ended a guard or two earlier). A loss shows in the residual in
    /// proportion to the torque the joint carries; the t statistic weighs it against what the
    /// fit leaves unexplained, not against a fixed size, so neither a small torque nor a
    /// residual the nuisance explains hides or fakes it. 0 until the window has its minimum
    /// weight. Samples are correlated: read it as a score, thresholded like the residual.
    pub fn loss_statistic(&self) -> &[f64; N] {
        &self.statistic
    }

    /// The current identification per joint.
    pub fn joints(&self) -> [JointIdentification; N] {
        std::array::from_fn(|i| self.joints[i].state)
    }

    /// One sample: the nominal M, `Omega_hat`, the measured velocity, the applied torque, the
    /// alarms after this sample and where they rose in it.
    #[allow(clippy::too_many_arguments)]
    pub fn update(&mut self, m: &SMatrix<f64, N, N>, estimate: &SVector<f64, N>, qd: &SVector<f64, N>, tau: &SVector<f64, N>, alarm: &[bool; N], raised: &[bool; N]) {
        for (j, _) in self.joints.iter_mut().zip(raised).filter(|(j, &up)| up && !j.started) {
            j.started = true;
            j.restart();
            j.nuisance.hold();
        }
        let additive: [bool; N] = std::array::from_fn(|j| self.joints[j].state.kind == Some(IdentifiedKind::Additive));
        let x: [Vector3<f64>; N] = std::array::from_fn(|i| features(qd[i]));
        let r = m * estimate - SVector::<f64, N>::from_fn(|i, _| self.joints[i].nuisance.at(&x[i]));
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
        // An additive fault leaks into the other rows until it is decided: the joint that
        // leans most towards additive decides first, and its decision restarts the tests of
        // the undecided joints on data without its leak.
        let leaning = self.joints.iter().filter(|j| j.started && j.state.kind.is_none()).map(|j| j.llr).fold(f64::INFINITY, f64::min);
        let mut decided_additive = false;
        for i in 0..N {
            let y = leak_free[i];
            let j = &mut self.joints[i];
            // The loss statistic runs on every sample, healthy or not: before the alarm on
            // the residual less the nuisance of a fit that ended a guard or two ago.
            let y_stat = if j.started { y } else { y - j.nuisance.lagged_at(&x[i]) };
            j.running.add(self.decay, if self.compensated { tau[i] + y_stat } else { tau[i] }, y_stat);
            self.statistic[i] = if j.running.w >= self.min_weight { j.running.loss_significance().unwrap_or(0.0) } else { 0.0 };
            if !j.started {
                j.nuisance.add(&x[i], y);
                continue;
            }
            let z = if self.compensated { tau[i] + y } else { tau[i] };
            j.since += 1;
            if j.since == self.settle_samples {
                j.restart();
            }
            // The residual is the observer's smoothed view of the fault, z is not: the torque's
            // chatter, which a loss scales and the observer smooths, would count against the
            // loss model. Both pass the same low-pass, one correlation time long, restarted
            // with the window so that no sample from before a restart leaks into it.
            let a = self.evidence_weight.min(1.0);
            let (y, z) = match j.smoothed {
                Some((ys, zs)) => (ys + a * (y - ys), zs + a * (z - zs)),
                None => (y, z),
            };
            j.smoothed = Some((y, z));
            let testing = j.state.kind.is_none() && j.since > self.settle_samples && alarm[i] && j.window.w >= self.min_weight;
            let before = if testing { j.window.fit() } else { None };
            j.window.add(self.decay, z, y);
            if let Some(f) = before {
                let floor = RELATIVE_VARIANCE_FLOOR * (j.window.yy / j.window.w) + f64::MIN_POSITIVE;
                j.evidence.add(self.decay, y + f.beta * z, y - f.b);
                j.llr = j.evidence.llr(self.evidence_weight, floor);
            }
            if !alarm[i] || j.window.w < self.min_weight {
                continue;
            }
            let Some(f) = j.window.fit() else { continue };
            let (theta, std) = if self.compensated { (f.beta / (1.0 + f.beta), f.var.sqrt() / ((1.0 + f.beta) * (1.0 + f.beta))) } else { (f.beta, f.var.sqrt()) };
            let st = &mut j.state;
            if theta.is_finite() && std.is_finite() {
                (st.loss, st.loss_std) = (theta, std);
            } else if st.kind.is_none() {
                (st.loss, st.loss_std) = (0.0, f64::MAX);
            }
            if st.kind.is_none() && j.llr >= self.decide {
                st.kind = Some(if (0.0..1.0).contains(&st.loss) { IdentifiedKind::Loss } else { IdentifiedKind::Additive });
            } else if st.kind.is_none() && j.llr <= -self.decide && j.llr <= leaning {
                st.kind = Some(IdentifiedKind::Additive);
                decided_additive = true;
            }
        }
        if decided_additive {
            for j in self.joints.iter_mut().filter(|j| j.started && j.state.kind.is_none()) {
                j.restart();
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Matrix2, Vector2};

    const H: f64 = 1e-3;

    fn params() -> IdentificationParams {
        IdentificationParams { window: 1.0, nuisance_window: 5.0, error_probability: 1e-3, correlation_time: 0.02, settle: 0.5 }
    }

    /// The identification's data from the model `r = -theta o tau - F(q') + M a` (plus noise),
    /// F a friction with an offset, the applied torque tau being tau_n, or with a converged
    /// compensation tau_n - r. The fault acts and the alarm is raised from `onset`; returns
    /// the identification at `end` and the identifier.
    struct Case {
        theta: Vector2<f64>,
        a: Vector2<f64>,
        /// Viscous, dry and offset terms of F per joint.
        friction: [[f64; 3]; 2],
        compensated: bool,
        onset: f64,
        end: f64,
    }

    impl Case {
        fn clean(theta: Vector2<f64>, a: Vector2<f64>, compensated: bool) -> Self {
            Self { theta, a, friction: [[0.0; 3]; 2], compensated, onset: 0.0, end: 3.5 }
        }

        fn run(&self) -> FaultIdentifier<2> {
            let mut id = FaultIdentifier::<2>::new(&params(), H, self.compensated);
            let steps = (self.end / H).round() as usize;
            let first = (self.onset / H).round() as usize;
            for k in 0..steps {
                let t = k as f64 * H;
                let m = Matrix2::new(3.0 + 0.5 * t.cos(), 0.6 * (0.7 * t).sin(), 0.6 * (0.7 * t).sin(), 1.5);
                let tau_n = Vector2::new(20.0 + 10.0 * (2.0 * t).sin(), 5.0 + 3.0 * (1.3 * t).cos());
                let qd = Vector2::new(1.2 * (1.1 * t).sin(), 0.9 * (0.8 * t + 0.3).cos());
                let f = Vector2::from_fn(|i, _| {
                    let [d, c, o] = self.friction[i];
                    d * qd[i] + c * (qd[i] / 0.01).tanh() + o
                });
                let faulty = k >= first;
                let (theta, a) = if faulty { (self.theta, self.a) } else { (Vector2::zeros(), Vector2::zeros()) };
                let exo = -f + m * a;
                // With tau = tau_n - r, row i gives r_i (1 - theta_i) = -theta_i tau_n,i + exo_i.
                let (tau, r) = if self.compensated {
                    let r = Vector2::from_fn(|i, _| (-theta[i] * tau_n[i] + exo[i]) / (1.0 - theta[i]));
                    (tau_n - r, r)
                } else {
                    (tau_n, -theta.component_mul(&tau_n) + exo)
                };
                // Measurement-like noise, so that the fits have residuals to weigh the causes by.
                let r = r + Vector2::new(0.05 * (91.0 * t).sin(), 0.05 * (73.0 * t + 1.0).cos());
                let up = [k == first; 2];
                id.update(&m, &(m.try_inverse().unwrap() * r), &qd, &tau, &[faulty; 2], &up);
            }
            id
        }
    }

    #[test]
    fn separates_a_loss_from_an_additive_fault() {
        for compensated in [false, true] {
            let j = Case::clean(Vector2::new(0.4, 0.0), Vector2::new(0.0, 7.0), compensated).run().joints();
            assert_eq!(j[0].kind, Some(IdentifiedKind::Loss), "compensated {compensated}: {j:?}");
            assert!((j[0].loss - 0.4).abs() < 2e-3, "{j:?}");
            assert!(j[0].loss_std > 0.0 && j[0].loss_std < 2e-3, "{j:?}");
            assert_eq!(j[1].kind, Some(IdentifiedKind::Additive), "compensated {compensated}: {j:?}");
        }
    }

    #[test]
    fn an_additive_fault_does_not_leak_into_the_other_joints_loss() {
        let j = Case::clean(Vector2::new(0.0, 0.35), Vector2::new(12.0, 0.0), true).run().joints();
        assert_eq!(j[0].kind, Some(IdentifiedKind::Additive), "{j:?}");
        assert_eq!(j[1].kind, Some(IdentifiedKind::Loss), "{j:?}");
        assert!((j[1].loss - 0.35).abs() < 2e-3, "{j:?}");
    }

    #[test]
    fn the_test_waits_for_the_settling_time_then_decides() {
        let mut case = Case::clean(Vector2::new(0.4, 0.0), Vector2::new(0.0, 7.0), true);
        case.end = 0.5;
        let j = case.run().joints();
        assert_eq!(j.map(|j| j.kind), [None, None], "undecided before the settling time: {j:?}");
        // After it, joint 2 decides first (additive), which restarts joint 1's test on data
        // without joint 2's leak; each decision takes the window's minimum weight (50 ms) plus
        // Wald's threshold's worth of evidence.
        case.end = 0.5 + 0.5;
        let j = case.run().joints();
        assert_eq!(j.map(|j| j.kind), [Some(IdentifiedKind::Loss), Some(IdentifiedKind::Additive)], "{j:?}");
    }

    #[test]
    fn friction_and_an_offset_of_the_healthy_window_are_not_read_as_the_fault() {
        // Friction (2 N m s/rad, 5 N m) and a 1.5 N m offset on a joint carrying 10-30 N m:
        // read as part of the fault, they move the loss by tens of percent.
        for compensated in [false, true] {
            let mut case = Case::clean(Vector2::new(0.3, 0.0), Vector2::new(0.0, 4.0), compensated);
            case.friction = [[2.0, 5.0, 1.5], [1.0, 3.0, -0.5]];
            case.onset = 8.0;
            case.end = 11.5;
            let id = case.run();
            let j = id.joints();
            let n = id.joints[0].nuisance.coefficients().expect("an 8 s healthy window holds a fit");
            for (got, want) in n.iter().zip([-1.5, -2.0, -5.0]) {
                assert!((got - want).abs() < 0.05, "compensated {compensated}: {n:?}");
            }
            assert_eq!(j[0].kind, Some(IdentifiedKind::Loss), "compensated {compensated}: {j:?}");
            assert!((j[0].loss - 0.3).abs() < 0.01, "compensated {compensated}: {j:?}");
            assert_eq!(j[1].kind, Some(IdentifiedKind::Additive), "compensated {compensated}: {j:?}");
        }
    }
}
