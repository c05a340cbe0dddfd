//! ftc's own plant: robot dynamics with faults, friction and disturbance, (1).

use std::cell::Cell;

use nalgebra::{SMatrix, SVector, Vector3};

use super::rk4::{rk4_sample, LaneState, Rk4System};
use super::Plant;
use crate::state::JointState;
use crate::fault::{FaultKind, TimeInputs, TrigSeries, Uncertainty};
use crate::lanes::{inverse_times_3, lane, pack, F64x4, LANES};
use crate::robot::{DynamicsTerms, RobotModel};

/// True system `q'' = M^-1 (s(t) o tau - C q' - G - F - tau_d) + a_f(t, tau)` (1), where the
/// loss-of-effectiveness scale s and the additive acceleration a_f come from the faults.
#[derive(Clone, Debug)]
pub struct FaultyPlant<R, const N: usize> {
    /// The true M, C q' and G (the controllers' model, or the scenario's mismatched plant).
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

    /// Faults, friction and disturbance, signals merged.
    pub fn uncertainty(&self) -> &Uncertainty<N> {
        &self.uncertainty
    }

    /// q'' of (1) with the held torque tau, rad/s^2. NaN where [`DynamicsTerms::solve_mass`]
    /// fails: M singular (for N > 4, not positive definite).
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

    /// The commanded torque under which the plant accelerates at `qdd` in state `x` at t: (1)
    /// solved for tau, `(S - M L) tau = M (q'' - a_f) + C q' + G + F + tau_d`. The offline
    /// planners' constraint (what a path costs this faulted arm); None where no torque does it
    /// (a total loss, a singular `S - M L`).
    pub fn commanded_torque(&self, t: f64, x: &JointState<N>, qdd: &SVector<f64, N>) -> Option<SVector<f64, N>> {
        let u = self.uncertainty.time_inputs(t);
        let d = self.robot.dynamics(&x.q, &x.qd);
        let rhs = d.m * (qdd - u.acceleration) + d.bias + self.uncertainty.friction_torque(&x.q, &x.qd) + u.disturbance;
        if u.literal_gain.iter().all(|&l| l == 0.0) {
            // Diagonal S: one division per joint, no rounding from a factorisation.
            let tau = rhs.component_div(&u.torque_scale);
            return tau.iter().all(|v| v.is_finite()).then_some(tau);
        }
        let a = SMatrix::<f64, N, N>::from_diagonal(&u.torque_scale) - d.m * SMatrix::<f64, N, N>::from_diagonal(&u.literal_gain);
        a.try_inverse().map(|inv| inv * rhs).filter(|tau| tau.iter().all(|v| v.is_finite()))
    }

    /// A path point's torque as the time-optimal planners write it: along q(s) with q' = q_s s'
    /// and q'' = q_s s'' + q_ss s'^2, the commanded torque is `a s'' + b s'^2 + c` (TOPP-RA's
    /// canonical second-order form), the faults valued at t. Exact because C q' is quadratic in
    /// q' and (1) is affine in q'' and tau; friction is not (dry friction's sign, a viscous term
    /// linear in s'), so a plant with friction gets None, as does a point no torque can move.
    pub fn path_torque_terms(&self, t: f64, point: &crate::control::Reference<N>) -> Option<[SVector<f64, N>; 3]> {
        if self.uncertainty.has_friction() {
            return None;
        }
        let (zero, q) = (SVector::zeros(), point.q);
        let c = self.commanded_torque(t, &JointState { q, qd: zero }, &zero)?;
        let a = self.commanded_torque(t, &JointState { q, qd: zero }, &point.qd)? - c;
        let b = self.commanded_torque(t, &JointState { q, qd: point.qd }, &point.qdd)? - c;
        Some([a, b, c])
    }

    /// Integrates one sample of `substeps` classical RK4 steps of length dt with tau held
    /// (SPEC section 3). Returns the new state and q'' at the start (the first RK4 stage),
    /// from which the loop records the true Omega.
    #[inline]
    pub fn integrate_sample(&self, t: f64, x: &JointState<N>, tau: &SVector<f64, N>, dt: f64, substeps: usize) -> (JointState<N>, SVector<f64, N>) {
        let (x, first) = rk4_sample(&Alone { plant: self, t, half: 0.5 * dt, tau }, *x, dt, substeps);
        (x, first.map_or(SVector::zeros(), |k| k.qd))
    }

    /// [`FaultyPlant::integrate_sample`] of up to [`LANES`] plants over the same sample (sweep
    /// cases in lockstep), result `l` bit for bit that of plant `l` alone. Plants on one robot
    /// model with a lane form integrate together in SIMD lanes; others one by one.
    pub fn integrate_lanes(plants: &[&Self], t: f64, x: &[JointState<N>], tau: &[SVector<f64, N>], dt: f64, substeps: usize) -> [(JointState<N>, SVector<f64, N>); LANES] {
        let n = plants.len().min(x.len()).min(tau.len());
        if n == 0 || n > LANES {
            let nan = SVector::repeat(f64::NAN);
            return [(JointState { q: nan, qd: nan }, nan); LANES];
        }
        // Unused lanes repeat lane 0, whose results are then dropped.
        let pick = |l: usize| if l < n { l } else { 0 };
        let p: [&Self; LANES] = std::array::from_fn(|l| plants[pick(l)]);
        if n < MIN_LANES || !R::lanes_alike(&p.map(|p| &p.robot)) {
            let mut out = [plants[0].integrate_sample(t, &x[0], &tau[0], dt, substeps); LANES];
            for l in 1..n {
                out[l] = plants[l].integrate_sample(t, &x[l], &tau[l], dt, substeps);
            }
            return out;
        }
        let x0 = LaneState { q: pack(|l| x[pick(l)].q), qd: pack(|l| x[pick(l)].qd) };
        let sys = Lanes { p, t, half: 0.5 * dt, tau: pack(|l| tau[pick(l)]), frictionless: p.iter().all(|p| !p.uncertainty.has_friction()),
            shared_signals: p[0].uncertainty.faults.len() <= SHARED_SIGNALS && p.iter().all(|q| q.uncertainty.same_signals(&p[0].uncertainty)),
        };
        let (xn, first) = rk4_sample(&sys, x0, dt, substeps);
        std::array::from_fn(|l| (JointState { q: lane(&xn.q, l), qd: lane(&xn.qd, l) }, first.map_or(SVector::zeros(), |k| lane(&k.qd, l))))
    }

    /// [`FaultyPlant::acceleration_with`] in lanes, with this plant's robot for every lane.
    #[inline(always)]
    fn acceleration_lanes(&self, u: &LaneInputs<N>, x: &LaneState<N>, tau: &[F64x4; N], friction: &[F64x4; N]) -> [F64x4; N] {
        let (m, bias) = self.robot.dynamics_lanes(&x.q, &x.qd);
        let rhs: [F64x4; N] = std::array::from_fn(|i| tau[i] * u.torque_scale[i] - bias[i] - friction[i] - u.disturbance[i]);
        let a = solve_lanes(&m, &rhs);
        std::array::from_fn(|i| a[i] + u.acceleration[i] - u.literal_gain[i] * tau[i])
    }
}

/// One plant over one sample, tau held.
struct Alone<'a, R, const N: usize> {
    plant: &'a FaultyPlant<R, N>,
    t: f64,
    half: f64,
    tau: &'a SVector<f64, N>,
}

impl<R: RobotModel<N>, const N: usize> Rk4System for Alone<'_, R, N> {
    type State = JointState<N>;
    type Inputs = TimeInputs<N>;

    #[inline(always)]
    fn inputs(&self, j: usize) -> TimeInputs<N> {
        self.plant.uncertainty.time_inputs(self.t + j as f64 * self.half)
    }

    #[inline(always)]
    fn derivative(&self, u: &TimeInputs<N>, x: &JointState<N>) -> JointState<N> {
        JointState { q: x.qd, qd: self.plant.acceleration_with(u, x, self.tau) }
    }
}

/// [`LANES`] plants on one robot model over one sample, in lanes.
struct Lanes<'a, R, const N: usize> {
    p: [&'a FaultyPlant<R, N>; LANES],
    t: f64,
    half: f64,
    tau: [F64x4; N],
    frictionless: bool,
    /// Every lane's fault signals and disturbance are lane 0's (a sweep over profiles and
    /// losses), with at most SHARED_SIGNALS faults.
    shared_signals: bool,
}

/// Fewer plants than this integrate faster one by one: a sample of four in lanes costs about
/// 2.9 samples of one alone (`cargo bench -p ftc-core --bench closed_loop -- plant_sample`).
const MIN_LANES: usize = 3;

/// Faults whose signal values lanes can share.
const SHARED_SIGNALS: usize = 8;

impl<R: RobotModel<N>, const N: usize> Rk4System for Lanes<'_, R, N> {
    type State = LaneState<N>;
    type Inputs = LaneInputs<N>;

    #[inline(always)]
    fn inputs(&self, j: usize) -> LaneInputs<N> {
        let t = self.t + j as f64 * self.half;
        let u: [TimeInputs<N>; LANES] = if self.shared_signals {
            // One signal value per fault and time for all lanes, taken when first asked for.
            let signals: [Cell<Option<f64>>; SHARED_SIGNALS] = Default::default();
            let disturbance: [Cell<Option<f64>>; N] = std::array::from_fn(|_| Cell::new(None));
            let once = |c: &Cell<Option<f64>>, s: &TrigSeries| c.get().unwrap_or_else(|| {
                let v = s.eval(t);
                c.set(Some(v));
                v
            });
            std::array::from_fn(|l| self.p[l].uncertainty.time_inputs_with(t, |i, s| once(&signals[i], s), |j, s| once(&disturbance[j], s)))
        } else {
            std::array::from_fn(|l| self.p[l].uncertainty.time_inputs(t))
        };
        LaneInputs { torque_scale: pack(|l| u[l].torque_scale), literal_gain: pack(|l| u[l].literal_gain), acceleration: pack(|l| u[l].acceleration), disturbance: pack(|l| u[l].disturbance) }
    }

    #[inline(always)]
    fn derivative(&self, u: &LaneInputs<N>, s: &LaneState<N>) -> LaneState<N> {
        let friction = if self.frictionless { [F64x4::splat(0.0); N] } else { pack(|l| self.p[l].uncertainty.friction_torque(&lane(&s.q, l), &lane(&s.qd, l))) };
        LaneState { q: s.qd, qd: self.p[0].acceleration_lanes(u, s, &self.tau, &friction) }
    }
}

/// [`TimeInputs`] of four plants, one per lane.
struct LaneInputs<const N: usize> {
    torque_scale: [F64x4; N],
    literal_gain: [F64x4; N],
    acceleration: [F64x4; N],
    disturbance: [F64x4; N],
}

/// `M^-1 b` per lane as [`crate::robot::DynamicsTerms::solve_mass`] gives it: NaN where M is
/// singular. 3x3 in lanes, other sizes lane by lane.
#[inline(always)]
fn solve_lanes<const N: usize>(m: &[[F64x4; N]; N], b: &[F64x4; N]) -> [F64x4; N] {
    if N == 3 {
        let (x, det) = inverse_times_3(&std::array::from_fn(|i| std::array::from_fn(|j| m[i][j])), &std::array::from_fn(|i| b[i]));
        let singular = wide::CmpEq::cmp_eq(det, F64x4::splat(0.0));
        return std::array::from_fn(|i| singular.blend(F64x4::splat(f64::NAN), x[i]));
    }
    pack(|l| {
        let d = DynamicsTerms { m: SMatrix::from_fn(|i, j| m[i][j].as_array_ref()[l]), bias: SVector::zeros() };
        d.solve_mass(&lane(b, l)).unwrap_or(SVector::repeat(f64::NAN))
    })
}

impl<R: RobotModel<N>, const N: usize> Plant<N> for FaultyPlant<R, N> {
    #[inline]
    fn advance(&mut self, t: f64, x: &JointState<N>, tau: &SVector<f64, N>, h: f64, substeps: usize) -> (JointState<N>, SVector<f64, N>) {
        self.integrate_sample(t, x, tau, h / substeps as f64, substeps)
    }

    fn advance_lanes(plants: &[&Self], t: f64, x: &[JointState<N>], tau: &[SVector<f64, N>], h: f64, substeps: usize) -> Option<[(JointState<N>, SVector<f64, N>); LANES]> {
        let n = plants.len();
        (n > 0 && n <= LANES && x.len() == n && tau.len() == n).then(|| Self::integrate_lanes(plants, t, x, tau, h / substeps as f64, substeps))
    }

    fn acceleration(&self, t: f64, x: &JointState<N>, tau: &SVector<f64, N>) -> SVector<f64, N> {
        FaultyPlant::acceleration(self, t, x, tau)
    }

    fn tool_position(&self, q: &SVector<f64, N>) -> Vector3<f64> {
        self.robot.tool_position(q)
    }
}
