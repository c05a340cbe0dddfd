//! The bounds report (`ftc bounds`): every fixed-time bound of SPEC section 6 for a scenario's
//! gains, with the conditions it rests on, as a table or as JSON.

use std::fmt::Write;

use ftc_core::bounds::{Bound, ScenarioBounds};
use ftc_core::scenario::Scenario;
use serde::Serialize;

use crate::Error;

/// The JSON document (schema 1).
#[derive(Serialize)]
struct BoundsFile<'a> {
    schema: u32,
    scenario: &'a str,
    bounds: Entries<'a>,
    /// Per joint: what the scenario's data say about L = sup |dOmega/dt|.
    rates: &'a [ftc_core::bounds::JointRate],
    /// Omega(0) per joint, rad/s^2.
    omega0: &'a [f64],
    /// The least time the FxTSOSMO's xi needs to move by each level (a detection-delay floor).
    fxtsosmo_travel: &'a ftc_core::bounds::travel::TravelTable,
}

#[derive(Serialize)]
struct Entries<'a> {
    #[serde(rename = "T_o_fxtsmo")]
    t_o_fxtsmo: &'a Bound,
    #[serde(rename = "T_o_fxtsosmo")]
    t_o_fxtsosmo: &'a Bound,
    #[serde(rename = "T_r")]
    t_r: &'a Bound,
    #[serde(rename = "T_s")]
    t_s: &'a Bound,
    #[serde(rename = "T_max")]
    t_max: &'a Bound,
}

fn entries(b: &ScenarioBounds) -> [(&'static str, &'static str, &Bound); 5] {
    [
        ("T_o_fxtsmo", "FxTSMO observer error (15), Lemma 1", &b.t_o_fxtsmo),
        ("T_o_fxtsosmo", "FxTSOSMO observer (23) corrected", &b.t_o_fxtsosmo),
        ("T_r", "reaching phase (40) corrected, Lemmas 2-3", &b.t_r),
        ("T_s", "sliding phase (46), Lemma 1", &b.t_s),
        ("T_max", "T_o (FxTSOSMO) + T_r + T_s, (44)/(54)", &b.t_max),
    ]
}

/// The bounds, refusing robots other than the closed form (Omega(0) is evaluated on it).
fn bounds_of(scenario: &Scenario) -> Result<ScenarioBounds, Error> {
    if scenario.robot.builtin.as_deref() != Some("puma560-akb") {
        return Err(Error::Input(format!("ftc bounds evaluates Omega(0) on the closed-form puma560-akb; scenario '{}' uses another robot (the gain-only bounds T_s and T_o(FxTSMO) are those of paper-fault with the same gains)", scenario.name)));
    }
    Ok(ScenarioBounds::of(scenario)?)
}

/// The document of `ftc bounds --json` (schema 1), pretty-printed; the Python package's
/// `ftc.bounds` parses this same text.
pub fn json_text(scenario: &Scenario) -> Result<String, Error> {
    let b = bounds_of(scenario)?;
    let file = BoundsFile {
        schema: 1,
        scenario: &b.scenario,
        bounds: Entries { t_o_fxtsmo: &b.t_o_fxtsmo, t_o_fxtsosmo: &b.t_o_fxtsosmo, t_r: &b.t_r, t_s: &b.t_s, t_max: &b.t_max },
        rates: &b.rates,
        omega0: &b.omega0,
        fxtsosmo_travel: &b.fxtsosmo_travel,
    };
    serde_json::to_string_pretty(&file).map_err(|e| Error::Input(e.to_string()))
}

fn secs(v: Option<f64>) -> String {
    v.map_or("-".into(), |x| format!("{x:.3} s"))
}

/// The bounds as the table `ftc bounds` prints.
pub fn text(scenario: &Scenario) -> Result<String, Error> {
    let b = &bounds_of(scenario)?;
    let mut out = String::new();
    _ = writeln!(out, "Fixed-time settling-time bounds, scenario '{}' (SPEC section 6)\n", b.scenario);
    _ = writeln!(out, "{:<14} {:>9} {:>12} {:>11}  source", "bound", "value", "exact worst", "applicable");
    for (name, source, x) in entries(b) {
        _ = writeln!(out, "{name:<14} {:>9} {:>12} {:>11}  {source}", secs(x.value), secs(x.exact_worst_case), if x.applicable { "yes" } else { "no" });
    }
    if !b.t_max.applicable {
        _ = writeln!(out, "\nT_max is not a proven bound for this scenario: the conditions marked FAILS below are not met.");
    }
    for (name, _, x) in entries(b) {
        _ = writeln!(out, "\n{name}");
        for c in &x.conditions {
            _ = writeln!(out, "  [{}] {}: {}", if c.holds { "holds" } else { "FAILS" }, c.name, c.detail);
        }
    }
    _ = writeln!(out, "\nL = sup |dOmega_i/dt| per joint, rad/s^3: additive faults over the run, with and without their onset term");
    _ = writeln!(out, "{:<6} {:>16} {:>12} {:>14} {:>12}  L", "joint", "with onset", "smooth part", "lower bound", "sup |Omega|");
    for r in &b.rates {
        let l = r.l.map_or_else(|| format!("unknown in advance ({} state-dependent term(s))", r.state_dependent.len()), |v| format!("{v:.3}"));
        _ = writeln!(out, "{:<6} {:>16.3} {:>12.3} {:>14.3} {:>12.3}  {l}", r.joint, r.additive, r.additive_smooth, r.lower_bound, r.additive_max_abs);
    }
    let omega0: Vec<String> = b.omega0.iter().map(|v| format!("{v:.3}")).collect();
    _ = writeln!(out, "\nOmega(0) = [{}] rad/s^2 (observers start from xi(0) = 0)", omega0.join(", "));
    travel(&mut out, &b.fxtsosmo_travel);
    Ok(out)
}

/// The FxTSOSMO's travel floor at a few of its levels (the JSON has all of them).
fn travel(out: &mut String, t: &ftc_core::bounds::travel::TravelTable) {
    _ = writeln!(out, "\nFxTSOSMO detection-delay floor (beyond the paper): xi' = k sign(e_o) with k by (26) moves xi by L no sooner than");
    _ = writeln!(out, "(from k = {:.3} rad/s^3, |w_eq| = {} rad/s^3 and rho(t0); the floor holds from every state with k, |w_eq| and rho at most these)", t.k, t.w_eq);
    let head: Vec<String> = t.rho.iter().map(|r| format!("rho(t0) = {r}")).collect();
    _ = writeln!(out, "{:<12} {}", "L, rad/s^2", head.iter().map(|h| format!("{h:>14}")).collect::<String>());
    for (level, times) in t.rows.iter().filter(|(l, _)| [0.05, 0.25, 0.5, 1.0, 2.0, 5.0, 10.0].iter().any(|x| (x - l).abs() < 1e-9)) {
        _ = writeln!(out, "{level:<12} {}", times.iter().map(|v| format!("{:>14}", secs(*v))).collect::<String>());
    }
}
