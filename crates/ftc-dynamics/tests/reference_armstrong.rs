//! The generic engine on `puma560-akb` (RTB `mdl_puma560akb`, AKB's own link
//! parameters, wrist locked at 0) against Armstrong, Khatib & Burdick's
//! explicit closed form (reference file `puma560_armstrong.json`, AKB angles).
//!
//! The two cannot agree exactly: AKB's closed form uses constants I1..I23,
//! Im1..Im3, g1..g5 rounded to 2-3 significant digits and lumped by hand,
//! while the link parameters are the paper's separate table. Each quantity
//! is asserted within a tolerance a little above the measured difference
//! (printed by the test, `--nocapture`), so a regression in the engine shows.
//!
//! Measure: per sample ‖engine − AKB‖ / ‖AKB‖ (Frobenius for matrices),
//! maximum over the 100 samples; plus the entrywise max |a−b|/max(1,|b|).


use crate::common::{col, load, matrix, rel_err, vector};
use ftc_dynamics::{builtin, Data, Model};
use nalgebra::{DMatrix, DVector};

struct Stat {
    name: &'static str,
    /// Tolerances on the median and on max‖Δ‖ / max‖AKB‖.
    tol_median: f64,
    tol_scaled: f64,
    per_sample: Vec<f64>,
    entry_rel: f64,
    max_diff: f64,
    max_ref: f64,
}

impl Stat {
    fn new(name: &'static str, tol_median: f64, tol_scaled: f64) -> Stat {
        Stat { name, tol_median, tol_scaled, per_sample: vec![], entry_rel: 0.0, max_diff: 0.0, max_ref: 0.0 }
    }

    fn scaled(&self) -> f64 {
        self.max_diff / self.max_ref
    }

    fn max(&self) -> f64 {
        self.per_sample.iter().copied().fold(0.0, f64::max)
    }

    fn median(&self) -> f64 {
        let mut v = self.per_sample.clone();
        v.sort_by(f64::total_cmp);
        v[v.len() / 2]
    }
}

fn upd(st: &mut Stat, a: &DMatrix<f64>, b: &DMatrix<f64>) {
    st.per_sample.push((a - b).norm() / b.norm().max(1e-300));
    st.entry_rel = st.entry_rel.max(rel_err(a, b));
    st.max_diff = st.max_diff.max((a - b).norm());
    st.max_ref = st.max_ref.max(b.norm());
}

#[test]
fn puma560_akb_engine_vs_armstrong_closed_form() {
    let reference = load("puma560_armstrong.json");
    let samples = reference["samples"].as_array().unwrap();
    let full = builtin("puma560-akb").unwrap();
    let model: Model = full.lock(&[(3, 0.0), (4, 0.0), (5, 0.0)]).unwrap();
    let rigid = model.without_armature();
    let mut data = Data::new(&model);
    let mut stats = [
        // Measured (median, scaled): 3.6 %, 4.0 % (Jm G² = 1.141, 4.754, 0.862
        // against AKB's Im = 1.14, 4.71, 0.827).
        Stat::new("M (with motor inertia)", 0.045, 0.05),
        // 8.8 %, 7.8 %: e.g. AKB's table gives M33 = 0.3162 (checked by hand in
        // `akb_m33_from_link_table`), the closed form I6 + 2 I15 = 0.3355.
        Stat::new("M_rigid", 0.10, 0.09),
        // 11 %, 13.6 %; per-sample maxima blow up where cqd is near 0.
        Stat::new("cqd", 0.13, 0.15),
        // 0.10 %, 0.11 %: gravity needs only m and r, which agree best.
        Stat::new("G", 0.002, 0.0015),
        // 1.2 %, 2.2 %: dominated by G.
        Stat::new("tau", 0.015, 0.03),
        // Same kinematics: exact.
        Stat::new("T_ee (wrist centre)", 1e-14, 1e-14),
    ];
    for s in samples {
        let (q, qd, qdd) = (vector(&s["q"]), vector(&s["qd"]), vector(&s["qdd"]));
        upd(&mut stats[0], &model.mass_matrix(&mut data, &q).clone(), &matrix(&s["M"]));
        upd(&mut stats[1], &rigid.mass_matrix(&mut data, &q).clone(), &matrix(&s["M_rigid"]));
        upd(&mut stats[2], &col(model.coriolis(&mut data, &q, &qd)), &col(&vector(&s["cqd"])));
        upd(&mut stats[3], &col(model.gravity(&mut data, &q)), &col(&vector(&s["G"])));
        upd(&mut stats[4], &col(model.rnea(&mut data, &q, &qd, &qdd)), &col(&vector(&s["tau"])));
        let t = model.end_effector_pose(&q);
        upd(&mut stats[5], &DMatrix::from_column_slice(4, 4, t.as_slice()), &matrix(&s["T_ee"]));
    }
    println!("puma560-akb engine vs AKB closed form, {} samples:", samples.len());
    println!("  {:<24} {:>15} {:>13} {:>17} {:>14}   tolerances (median, scaled)", "quantity", "median ‖Δ‖/‖·‖", "max ‖Δ‖/‖·‖", "max‖Δ‖/max‖AKB‖", "max entry rel");
    for st in &stats {
        println!("  {:<24} {:>15.3e} {:>13.3e} {:>17.3e} {:>14.3e}   {:.1e}, {:.1e}", st.name, st.median(), st.max(), st.scaled(), st.entry_rel, st.tol_median, st.tol_scaled);
    }
    for st in &stats {
        assert!(st.median() <= st.tol_median, "{}: median {:e} > {:e}", st.name, st.median(), st.tol_median);
        assert!(st.scaled() <= st.tol_scaled, "{}: max‖Δ‖/max‖AKB‖ {:e} > {:e}", st.name, st.scaled(), st.tol_scaled);
    }
}

/// M33 of the locked-wrist AKB arm is constant; summed by hand from the link
/// table (Steiner's theorem about z3, wrist links at the wrist centre
/// (-0.0203, -0.4331, 0) of frame 3) it is 0.31625 kg m², which the engine
/// reproduces; AKB's closed form has I6 + 2 I15 = 0.3355.
#[test]
fn akb_m33_from_link_table() {
    let link3 = 0.066 + 4.8 * (0.0f64.powi(2) + 0.070f64.powi(2));
    let wc = (0.0203f64.powi(2), 0.4331f64);
    let link4 = 1.8e-3 + 0.82 * (wc.0 + (wc.1 - 0.019).powi(2));
    let link5 = 0.4e-3 + 0.34 * (wc.0 + wc.1.powi(2));
    let link6 = 0.15e-3 + 0.09 * (wc.0 + (wc.1 + 0.032).powi(2));
    let by_hand = link3 + link4 + link5 + link6;
    let model = builtin("puma560-akb").unwrap().lock(&[(3, 0.0), (4, 0.0), (5, 0.0)]).unwrap().without_armature();
    let mut data = Data::new(&model);
    for q in [[0.0, 0.0, 0.0], [0.3, -1.2, 2.0]] {
        let m = model.mass_matrix(&mut data, &DVector::from_column_slice(&q));
        assert!((m[(2, 2)] - by_hand).abs() < 1e-12, "{} vs {by_hand}", m[(2, 2)]);
    }
    println!("M33 by hand {by_hand:.6}, AKB closed form 0.3355");
}
