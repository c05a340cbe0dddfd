//! Every bound of SPEC section 6 for one scenario's gains, with the premises its faults,
//! disturbances and state decide.

use nalgebra::SVector;
use serde::Serialize;

use super::comparison::reaching_g_error;
use super::lipschitz::{joint_rates, JointRate};
use super::phases::{fxtsmo_observer, fxtsosmo_best_k, fxtsosmo_observer, fxtsosmo_rate_limit, reaching_g_threshold, reaching_phase, sliding_phase, total};
use super::travel::TravelTable;
use super::{secs, Bound, Condition, GainError};
use crate::scenario::{RunSpec, Scenario, ScenarioError, PAPER_JOINTS};

/// Why a scenario's bounds cannot be formed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum BoundsError {
    /// A gain outside the range a proof needs.
    #[error(transparent)]
    Gain(#[from] GainError),
    /// The scenario is invalid or cannot be built on the closed-form PUMA 560.
    #[error(transparent)]
    Scenario(#[from] ScenarioError),
}

/// The bounds of the paper's closed loop (GFxTSMC driven by the FxTSOSMO, Theorem 4) for a
/// scenario, plus the FxTSMO's for comparison.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ScenarioBounds {
    /// The scenario's name.
    pub scenario: String,
    /// What the scenario's data say about L per joint.
    pub rates: Vec<JointRate>,
    /// Omega(0) per joint, rad/s^2: the observers start from xi(0) = 0.
    pub omega0: Vec<f64>,
    /// T_o of the FxTSMO (15), for comparison.
    pub t_o_fxtsmo: Bound,
    /// T_o of the FxTSOSMO, (23) as corrected by SPEC section 6, the worst joint's.
    pub t_o_fxtsosmo: Bound,
    /// T_r, reaching phase (40) as corrected by SPEC section 6.
    pub t_r: Bound,
    /// T_s, sliding phase (46).
    pub t_s: Bound,
    /// T_max = T_o + T_r + T_s, (54) without its margin epsilon(tau), with the FxTSOSMO's T_o.
    pub t_max: Bound,
    /// How soon the FxTSOSMO's xi can move by each level from 0.05 to 10 rad/s^2 (step 0.05):
    /// a floor on the delay of any alarm on xi.
    pub fxtsosmo_travel: TravelTable,
}

/// Omega at t = 0 from the plant's first acceleration (every fault profile is 0 at t = 0, so
/// the torque enters only through a `[plant]` mismatch of M; with one, this is Omega(0) at
/// zero torque).
fn omega_at_start(s: &Scenario) -> Result<SVector<f64, PAPER_JOINTS>, ScenarioError> {
    let run = RunSpec { id: "bounds".into(), scenario: s.name.clone(), controller: "ctc".into(), observer: None, monitors: vec![] };
    let p = crate::run::BuiltRun::akb(s, &run)?;
    let tau = SVector::<f64, PAPER_JOINTS>::zeros();
    let a = p.plant.acceleration(0.0, &p.x0, &tau);
    let nominal = crate::robot::RobotModel::dynamics(p.online.nominal(), &p.x0.q, &p.x0.qd).nominal_acceleration(&tau);
    Ok(nominal.map_or(SVector::repeat(f64::NAN), |n| a - n))
}

/// Until when Omega is known to be exactly 0: no friction, no disturbance, no fault yet.
fn quiet_until(s: &Scenario) -> f64 {
    if s.friction.is_some() || s.disturbance.is_some() {
        return 0.0;
    }
    s.faults.iter().map(|f| f.profile.onset).fold(s.timing.duration, f64::min)
}

fn fmt_vec(v: &[f64]) -> String {
    format!("[{}]", v.iter().map(|x| format!("{x:.3}")).collect::<Vec<_>>().join(", "))
}

impl ScenarioBounds {
    /// Every bound of SPEC section 6 for a validated scenario on the closed-form PUMA 560.
    pub fn of(s: &Scenario) -> Result<Self, BoundsError> {
        s.validate()?;
        let rates = joint_rates(s);
        let omega0 = omega_at_start(s)?;
        let quiet = quiet_until(s);
        let g = &s.controllers.gfxtsmc;
        let t_o_fxtsmo = Self::fxtsmo(s, quiet, &omega0)?;
        let t_o_fxtsosmo = Self::fxtsosmo(s, &rates, &omega0)?;

        let threshold = reaching_g_threshold(g);
        let g_cond = Condition::new(
            "g_i >= 1 while s_i != 0 (nonsingular surface: s' = g (...))",
            false,
            format!(
                "needs |T_i| >= (gam k2^(1/gam))^(gam/(1-gam)) = {threshold:.1} rad/s; near s_i = 0, |T_i| = k2 |e_i|^gam, below that unless |e_i| >= {:.1} rad there, so g_i < 1 just before s_i reaches 0 in any run with smaller errors (the paper's have g ~ 0.07-0.3). Not a proven bound; the comparison system's value is {}",
                reaching_g_error(g),
                secs(reaching_phase(g, PAPER_JOINTS)?.value.unwrap_or(f64::NAN)),
            ),
        );
        let sat = Condition::new(
            "reaching law with sign(s)",
            false,
            format!("the controller uses sat_cs(s), c_s = {} (58): s converges only to |s| of about c_s |eps| / (Gamma + a - |eps|), not to 0", g.c_s),
        );
        let t_r = reaching_phase(g, PAPER_JOINTS)?.with(g_cond).with(sat);
        let t_s = sliding_phase(g)?;
        let t_max = total(&t_o_fxtsosmo, &t_r, &t_s);
        let levels: Vec<f64> = (1..=200).map(|i| i as f64 * 0.05).collect();
        let fxtsosmo_travel = TravelTable::new(&s.observers.fxtsosmo, s.timing.sample_period, &levels);
        Ok(Self { scenario: s.name.clone(), rates, omega0: omega0.iter().copied().collect(), t_o_fxtsmo, t_o_fxtsosmo, t_r, t_s, t_max, fxtsosmo_travel })
    }

    /// The FxTSMO's premise `k + eps >= |Omega|` at start-up: known to hold while Omega = 0.
    fn fxtsmo(s: &Scenario, quiet: f64, omega0: &SVector<f64, PAPER_JOINTS>) -> Result<Bound, GainError> {
        let o = &s.observers.fxtsmo;
        let b = fxtsmo_observer(o)?;
        let k0 = o.adaptive.k0 + o.eps;
        let value = b.value.unwrap_or(f64::NAN);
        let cond = if quiet > value {
            Condition::new(
                "k(t) + eps >= |Omega(t)| during the start-up transient",
                true,
                format!("Omega = 0 until {quiet} s (no friction, disturbance or fault before), k(0) + eps = {k0}; each later fault restarts the convergence, which needs k(t) to have adapted above |Omega| first"),
            )
        } else {
            Condition::new(
                "k(t) + eps >= |Omega(t)| during the start-up transient",
                false,
                format!("not checkable in advance: Omega(0) = {} rad/s^2 from terms that depend on the state, k(0) + eps = {k0}", fmt_vec(omega0.as_slice())),
            )
        };
        Ok(b.with(cond))
    }

    /// (23) per joint at the constant gain that minimises it; the worst joint decides.
    fn fxtsosmo(s: &Scenario, rates: &[JointRate], omega0: &SVector<f64, PAPER_JOINTS>) -> Result<Bound, GainError> {
        let o = &s.observers.fxtsosmo;
        let l_max = fxtsosmo_rate_limit(o);
        let mut conditions = Vec::new();
        let mut worst: f64 = 0.0;
        for r in rates {
            let j = r.joint;
            let onset = if r.additive > r.additive_smooth { format!(" (smooth part {:.1}, the rest from the onset term r |phi(T_f)|)", r.additive_smooth) } else { String::new() };
            if r.lower_bound >= l_max {
                let detail = format!("needs L < lam1/(2 h(lam1)) = {l_max:.1} rad/s^3; L >= {:.1} from the additive fault alone{onset}", r.lower_bound);
                conditions.push(Condition::new(format!("joint {j}: some constant k has L < k < lam1/h - L"), false, detail));
                continue;
            }
            let Some(l) = r.l else {
                let why: Vec<&str> = r.state_dependent.iter().map(|t| t.what.as_str()).collect();
                conditions.push(Condition::new(format!("joint {j}: L known in advance"), false, format!("no: {}", why.join("; "))));
                continue;
            };
            let Some(k_star) = fxtsosmo_best_k(o, l) else {
                conditions.push(Condition::new(format!("joint {j}: some constant k has L < k < lam1/h - L"), false, format!("needs L < {l_max:.1}; L = {l:.2}")));
                continue;
            };
            // The adaptive law keeps k >= k_min, so no smaller constant gain stands for it.
            let k = k_star.max(o.adaptive.k_min);
            let b = fxtsosmo_observer(o, k, l)?;
            for c in &b.conditions {
                conditions.push(Condition::new(format!("joint {j}: {}", c.name), c.holds, format!("{}{onset}; (23) is for a constant k and k(t) adapts by (26): k here is the constant gain >= k_min that minimises (23)", c.detail)));
            }
            worst = worst.max(b.value.unwrap_or(f64::NAN));
        }
        let sigma0: f64 = omega0.iter().fold(0.0, |m, v| m.max(v.abs()));
        conditions.push(Condition::new(
            "|Omega(0) - xi(0)| near 0",
            sigma0 <= 1e-9,
            format!("max over joints {sigma0:.3e} rad/s^2 with xi(0) = 0; settling grows like |Omega(0) - xi(0)| / (k - L) otherwise"),
        ));
        Ok(Bound::new(worst, None, conditions))
    }
}
