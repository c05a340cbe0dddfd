//! Shared helpers for the integration tests.
#![allow(dead_code)]

pub use ftc_test_support::reference::{load as load_json, numbers as vec_of, rows as mat_of};

/// Largest |a - b| / max(1, |b|) — the metric the reference README uses.
pub fn max_rel_err(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len());
    a.iter().zip(b).map(|(x, y)| (x - y).abs() / y.abs().max(1.0)).fold(0.0, f64::max)
}

/// A run of `s` under `controller` and its metrics. CTC and NFTSMC take no driving observer;
/// with `study_monitors` they carry both sliding-mode observers as monitors, as the
/// robustness study does (else the scenario's monitors).
pub fn run_law(s: &ftc_core::scenario::Scenario, controller: &str, study_monitors: bool) -> (ftc_core::sim::SimResult<3>, ftc_core::metrics::RunMetrics) {
    let mut spec = ftc_core::scenario::RunSpec::of(s);
    spec.controller = controller.into();
    if controller != "gfxtsmc" {
        spec.observer = None;
        if study_monitors {
            spec.monitors = vec!["fxtsosmo".into(), "fxtsmo".into()];
        }
    }
    let r = ftc_core::run::BuiltRun::akb(s, &spec).unwrap().simulate();
    let m = ftc_core::metrics::compute(&spec, s, &r);
    (r, m)
}
