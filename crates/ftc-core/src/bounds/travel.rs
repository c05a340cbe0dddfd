//! How fast the FxTSOSMO's estimate can move (beyond the paper): its estimate is the integral
//! `xi' = k sign(e_o)` of (22), and its gain k grows by (26) no faster than `rho0 + rho`, so
//! a fault of any size shows in xi no sooner than the time `∫ k` needs to cover the
//! threshold. This floor bounds the detection delay of any threshold on xi from below.
//!
//! The bound is a comparison system for the observer's own discretisation (explicit Euler,
//! `substeps` per sample, xi stepped with the gain from the start of each sub-step):
//!
//! `K' = max(K + dt (rho0 + R), k_min)`, `R' = min(R + dt beta max(K, nu1 W + nu0), rho_max)`,
//! `W' = |1 - dt/tau_w| W + (dt/tau_w) K`, `X' = X + dt K`,
//!
//! each side nondecreasing in every state, and each an upper bound of the true step given the
//! true state below it (`|delta| <= max(k, nu1 |w_eq| + nu0)` for k, nu0, nu1 >= 0; the
//! injection is at most k in magnitude; the dead zone and a held gain only slow k and rho).
//! By induction `k <= K`, `rho <= R`, `|w_eq| <= W` and `|xi - xi(t0)| <= X` at every sub-step,
//! whatever e_o does.

use serde::Serialize;

use crate::observer::{AdaptiveGain, FxtsosmoParams};

/// The adaptive gain's state on one joint at the moment the travel is counted from.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GainStart {
    /// k(t0), rad/s^3.
    pub k: f64,
    /// rho(t0), rad/s^4.
    pub rho: f64,
    /// w_eq(t0), rad/s^3 (its sign does not matter).
    pub w_eq: f64,
}

impl GainStart {
    /// Joint i's state of an observer's gain.
    pub fn of<const N: usize>(g: &AdaptiveGain<N>, i: usize) -> Self {
        Self { k: g.k[i], rho: g.rho[i], w_eq: g.w_eq[i] }
    }
}

/// The comparison system: after each sub-step, the most xi can have moved since the start.
struct Travel<'a> {
    o: &'a FxtsosmoParams,
    dt: f64,
    k: f64,
    rho: f64,
    w: f64,
    x: f64,
}

impl<'a> Travel<'a> {
    fn new(o: &'a FxtsosmoParams, start: GainStart, h: f64) -> Self {
        Self { o, dt: h / o.substeps as f64, k: start.k.max(0.0), rho: start.rho.max(0.0), w: start.w_eq.abs(), x: 0.0 }
    }

    fn step(&mut self) {
        let (p, dt) = (&self.o.adaptive, self.dt);
        let a = dt / p.tau_w;
        let delta = self.k.max(p.nu1 * self.w + p.nu0);
        let rho = self.rho + dt * p.beta * delta;
        self.x += dt * self.k;
        self.w = (1.0 - a).abs() * self.w + a * self.k;
        self.k = (self.k + dt * (p.rho0 + self.rho)).max(p.k_min);
        self.rho = p.rho_max.map_or(rho, |m| rho.min(m));
    }
}

/// The most the FxTSOSMO's xi can move on one joint in `samples` samples of `h` s from
/// `start`, rad/s^2.
pub fn fxtsosmo_max_travel(o: &FxtsosmoParams, start: GainStart, h: f64, samples: usize) -> f64 {
    let mut t = Travel::new(o, start, h);
    for _ in 0..samples * o.substeps {
        t.step();
    }
    t.x
}

/// The least time, s, in which the FxTSOSMO's xi can move by `level` rad/s^2 on one joint
/// from `start` (a whole number of sub-steps of `h / substeps`): no threshold `level` above
/// xi(t0) is crossed sooner, whatever the fault. None when not within `horizon` s.
pub fn fxtsosmo_least_travel_time(o: &FxtsosmoParams, start: GainStart, level: f64, h: f64, horizon: f64) -> Option<f64> {
    least_travel_times(o, start, &[level], h, horizon)[0]
}

/// [`fxtsosmo_least_travel_time`] for each of `levels` (ascending) in one pass of the system.
fn least_travel_times(o: &FxtsosmoParams, start: GainStart, levels: &[f64], h: f64, horizon: f64) -> Vec<Option<f64>> {
    let mut t = Travel::new(o, start, h);
    let steps = (horizon / t.dt).ceil() as usize;
    let mut times = Vec::with_capacity(levels.len());
    for n in 1..=steps {
        if times.len() == levels.len() {
            break;
        }
        t.step();
        while times.len() < levels.len() && t.x >= levels[times.len()] {
            times.push(Some(n as f64 * t.dt));
        }
    }
    times.resize(levels.len(), None);
    times
}

/// The floor at a list of levels from a healthy gain state, for a few values of rho(t0). The
/// travel grows with each of the start's k, rho and |w_eq| (the map is monotone), so each
/// column's times are floors from every state with k, |w_eq| and rho at most the table's.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct TravelTable {
    /// k(t0), rad/s^3: `nu0 + delta0 + nu1 w_eq`, the top of the dead zone a healthy gain sits
    /// in at that w_eq.
    pub k: f64,
    /// |w_eq(t0)|, rad/s^3: [`TravelTable::W_EQ`].
    pub w_eq: f64,
    /// The rho(t0) of each column, rad/s^4.
    pub rho: Vec<f64>,
    /// Per level: the level, rad/s^2, and the least time per rho(t0), s (None beyond 10 s).
    pub rows: Vec<(f64, Vec<Option<f64>>)>,
}

impl TravelTable {
    /// The rho(t0) columns.
    pub const RHO: [f64; 3] = [0.0, 5.0, 20.0];
    /// |w_eq(t0)|: a healthy observer's filtered injection stays below it without noise
    /// (0.05-0.08 rad/s^3 on paper-fault just before its fault, `tests/bounds.rs`).
    pub const W_EQ: f64 = 0.1;

    /// The floor of `o` sampled every `h` s at each of `levels` (ascending).
    pub fn new(o: &FxtsosmoParams, h: f64, levels: &[f64]) -> Self {
        let a = &o.adaptive;
        let w_eq = Self::W_EQ;
        let k = a.nu0 + a.delta0 + a.nu1 * w_eq;
        let columns: Vec<Vec<Option<f64>>> = Self::RHO.iter().map(|&rho| least_travel_times(o, GainStart { k, rho, w_eq }, levels, h, 10.0)).collect();
        let rows = levels.iter().enumerate().map(|(i, &l)| (l, columns.iter().map(|c| c[i]).collect())).collect();
        Self { k, w_eq, rho: Self::RHO.to_vec(), rows }
    }
}

#[cfg(test)]
mod tests {
    use nalgebra::SVector;
    use proptest::prelude::*;

    use super::*;
    use crate::observer::{FixedTimeSuperTwistingObserver, Observer, ObserverInput};
    use crate::robot::DynamicsTerms;

    const H: f64 = 1e-3;

    /// Feeds the observer one sample of a measured velocity and nominal acceleration.
    fn advance(obs: &mut FixedTimeSuperTwistingObserver<1>, qd: f64, a: f64) {
        let (qd, a) = (SVector::<f64, 1>::new(qd), SVector::<f64, 1>::new(a));
        let (q, tau) = (SVector::zeros(), SVector::zeros());
        let d = DynamicsTerms::<1> { m: nalgebra::SMatrix::identity(), bias: SVector::zeros() };
        obs.advance(H, &ObserverInput { q: &q, qd: &qd, tau: &tau, dynamics: &d, nominal_acceleration: &a, momentum_drift: None });
    }

    /// A double integrator with a step of Omega from 0: the observer's xi against the floor.
    fn step_response(o: FxtsosmoParams, omega: f64, warm: usize, samples: usize) -> (Vec<f64>, GainStart) {
        let mut obs = FixedTimeSuperTwistingObserver::<1>::new(o);
        obs.reset(&SVector::zeros());
        let mut qd = 0.0;
        for _ in 0..warm {
            advance(&mut obs, qd, 0.0);
        }
        let start = GainStart::of(obs.adaptive_gain().unwrap(), 0);
        let xi0 = obs.estimate()[0];
        let mut xi = Vec::with_capacity(samples);
        for _ in 0..samples {
            qd += H * omega;
            advance(&mut obs, qd, 0.0);
            xi.push((obs.estimate()[0] - xi0).abs());
        }
        (xi, start)
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]

        /// Whatever the measured velocity does, after a warm-up that leaves any gain state,
        /// xi never moves farther than the floor allows.
        #[test]
        fn no_input_moves_xi_faster_than_the_floor(
            warm in prop::collection::vec((-5.0f64..5.0, -50.0f64..50.0), 0..400),
            drive in prop::collection::vec((-5.0f64..5.0, -50.0f64..50.0), 1..400),
            rho_max in prop::option::of(0.0f64..30.0),
        ) {
            let mut o = FxtsosmoParams::default();
            o.adaptive.rho_max = rho_max;
            let mut obs = FixedTimeSuperTwistingObserver::<1>::new(o);
            obs.reset(&SVector::zeros());
            for &(qd, a) in &warm {
                advance(&mut obs, qd, a);
            }
            let start = GainStart::of(obs.adaptive_gain().unwrap(), 0);
            let xi0 = obs.estimate()[0];
            for (n, &(qd, a)) in drive.iter().enumerate() {
                advance(&mut obs, qd, a);
                let moved = (obs.estimate()[0] - xi0).abs();
                let most = fxtsosmo_max_travel(&o, start, H, n + 1);
                prop_assert!(moved <= most * (1.0 + 1e-12), "sample {}: xi moved {moved}, floor allows {most}", n + 1);
            }
        }
    }

    /// Against a large step the observer's gain grows nearly as fast as the comparison system
    /// lets it: the floor is not loose by more than the ratio measured here.
    #[test]
    fn a_large_step_comes_close_to_the_floor() {
        let o = FxtsosmoParams::default();
        let (xi, start) = step_response(o, 50.0, 3000, 3000);
        for level in [0.25, 1.0, 2.0, 5.0] {
            let floor = fxtsosmo_least_travel_time(&o, start, level, H, 10.0).unwrap();
            let actual = (xi.iter().position(|&x| x >= level).unwrap() + 1) as f64 * H;
            assert!(actual >= floor, "level {level}: reached in {actual} s, floor {floor} s");
            assert!(actual <= 1.25 * floor, "level {level}: reached in {actual} s, floor {floor} s: the floor is loose");
        }
    }

    /// The floor grows with the level and falls with a larger gain state to start from.
    #[test]
    fn the_floor_orders_levels_and_start_states() {
        let o = FxtsosmoParams::default();
        let at = |k, rho, level| fxtsosmo_least_travel_time(&o, GainStart { k, rho, w_eq: 0.0 }, level, H, 10.0).unwrap();
        assert!(at(3.0, 0.0, 0.5) < at(3.0, 0.0, 1.0));
        assert!(at(3.0, 10.0, 1.0) < at(3.0, 0.0, 1.0));
        assert!(at(10.0, 0.0, 1.0) < at(3.0, 0.0, 1.0));
        // From k = 3 rad/s^3 and no rho: 0.05 rad/s^2 needs about 0.05 / 3 s.
        assert!((at(3.0, 0.0, 0.05) - 0.05 / 3.0).abs() < 2e-4, "{}", at(3.0, 0.0, 0.05));
        assert_eq!(fxtsosmo_least_travel_time(&o, GainStart { k: 3.0, rho: 0.0, w_eq: 0.0 }, 1e6, H, 1.0), None);
    }
}
