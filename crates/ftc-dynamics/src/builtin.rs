//! Built-in models, with the parameters of the Robotics Toolbox's models, so
//! that the paper's arms need no file and their numbers can be compared with
//! RTB's own (tests/reference_rtb.rs).

use std::f64::consts::PI;

use crate::dh::{DhConvention, DhLink, DhTable, InertiaSpec, Placement};
use crate::model::Model;

/// Names accepted by [`builtin`].
pub const BUILTIN_NAMES: &[&str] = &["puma560", "puma560-akb", "panda"];

/// A built-in model by name (see [`BUILTIN_NAMES`]).
pub fn builtin(name: &str) -> Option<Model> {
    let table = builtin_table(name)?;
    Some(Model::from_dh(&table).expect("built-in tables are valid"))
}

/// The DH table of a built-in model.
pub fn builtin_table(name: &str) -> Option<DhTable> {
    match name {
        "puma560" => Some(puma560()),
        "puma560-akb" => Some(puma560_akb()),
        "panda" => Some(panda()),
        _ => None,
    }
}

const DEG: f64 = PI / 180.0;

fn diag(x: f64, y: f64, z: f64) -> InertiaSpec {
    InertiaSpec::diagonal(x, y, z)
}

/// RTB `models.DH.Puma560` (roboticstoolbox-python 1.5): standard DH, shoulder
/// 26.45 in above the mounting surface, armature `Jm G²`, friction omitted.
pub fn puma560() -> DhTable {
    let links = vec![
        DhLink::revolute(26.45 * 0.0254, 0.0, PI / 2.0).mass(0.0, [0.0; 3]).inertia(diag(0.0, 0.35, 0.0)).motor(200e-6, -62.6111).qlim(-160.0 * DEG, 160.0 * DEG),
        DhLink::revolute(0.0, 0.4318, 0.0).mass(17.4, [-0.3638, 0.006, 0.2275]).inertia(diag(0.13, 0.524, 0.539)).motor(200e-6, 107.815).qlim(-45.0 * DEG, 225.0 * DEG),
        DhLink::revolute(0.15005, 0.0203, -PI / 2.0).mass(4.8, [-0.0203, -0.0141, 0.070]).inertia(diag(0.066, 0.086, 0.0125)).motor(200e-6, -53.7063).qlim(-225.0 * DEG, 45.0 * DEG),
        DhLink::revolute(0.4318, 0.0, PI / 2.0).mass(0.82, [0.0, 0.019, 0.0]).inertia(diag(1.8e-3, 1.3e-3, 1.8e-3)).motor(33e-6, 76.0364).qlim(-110.0 * DEG, 170.0 * DEG),
        DhLink::revolute(0.0, 0.0, -PI / 2.0).mass(0.34, [0.0; 3]).inertia(diag(0.3e-3, 0.4e-3, 0.3e-3)).motor(33e-6, 71.923).qlim(-100.0 * DEG, 100.0 * DEG),
        DhLink::revolute(0.0, 0.0, 0.0).mass(0.09, [0.0, 0.0, 0.032]).inertia(diag(0.15e-3, 0.15e-3, 0.04e-3)).motor(33e-6, 76.686).qlim(-266.0 * DEG, 266.0 * DEG),
    ];
    DhTable::new("puma560", DhConvention::Standard, links)
}

/// RTB `mdl_puma560akb`: Armstrong, Khatib & Burdick (1986) link parameters,
/// modified DH, base frame at the shoulder. Row i holds α_{i-1}, a_{i-1}, d_i.
/// RTB gives no joint limits for this model.
pub fn puma560_akb() -> DhTable {
    let row = |alpha: f64, a: f64, d: f64| DhLink::revolute(d, a, alpha);
    let links = vec![
        row(0.0, 0.0, 0.0).mass(0.0, [0.0; 3]).inertia(diag(0.0, 0.0, 0.35)).motor(291e-6, -62.6111),
        row(-PI / 2.0, 0.0, 0.2435).mass(17.4, [0.068, 0.006, -0.016]).inertia(diag(0.13, 0.524, 0.539)).motor(409e-6, 107.815),
        row(0.0, 0.4318, -0.0934).mass(4.8, [0.0, -0.070, 0.014]).inertia(diag(0.066, 0.0125, 0.066)).motor(299e-6, -53.7063),
        row(PI / 2.0, -0.0203, 0.4331).mass(0.82, [0.0, 0.0, -0.019]).inertia(diag(1.8e-3, 1.8e-3, 1.3e-3)).motor(35e-6, 76.0364),
        row(-PI / 2.0, 0.0, 0.0).mass(0.34, [0.0; 3]).inertia(diag(0.3e-3, 0.3e-3, 0.4e-3)).motor(35e-6, 71.923),
        row(PI / 2.0, 0.0, 0.0).mass(0.09, [0.0, 0.0, 0.032]).inertia(diag(0.15e-3, 0.15e-3, 0.04e-3)).motor(35e-6, 76.686),
    ];
    DhTable::new("puma560-akb", DhConvention::Modified, links)
}

/// RTB `models.DH.Panda`: Franka Emika Panda, modified DH, masses and
/// inertias as RTB gives them (centres of mass at the link origins, no motor
/// inertia), flange 107 mm, tool 103 mm rotated by -45° about z.
pub fn panda() -> DhTable {
    let row = |alpha: f64, a: f64, d: f64, lo: f64, hi: f64, m: f64, i: [f64; 6]| DhLink::revolute(d, a, alpha).mass(m, [0.0; 3]).inertia(InertiaSpec::Values(i.to_vec())).qlim(lo, hi);
    let links = vec![
        row(0.0, 0.0, 0.333, -2.8973, 2.8973, 4.970684, [7.03370e-01, 7.06610e-01, 9.11700e-03, -1.39000e-04, 1.91690e-02, 6.77200e-03]),
        row(-PI / 2.0, 0.0, 0.0, -1.7628, 1.7628, 0.646926, [7.96200e-03, 2.81100e-02, 2.59950e-02, -3.92500e-03, 7.04000e-04, 1.02540e-02]),
        row(PI / 2.0, 0.0, 0.316, -2.8973, 2.8973, 3.228604, [3.72420e-02, 3.61550e-02, 1.08300e-02, -4.76100e-03, -1.28050e-02, -1.13960e-02]),
        row(PI / 2.0, 0.0825, 0.0, -3.0718, -0.0698, 3.587895, [2.58530e-02, 1.95520e-02, 2.83230e-02, 7.79600e-03, 8.64100e-03, -1.33200e-03]),
        row(-PI / 2.0, -0.0825, 0.384, -2.8973, 2.8973, 1.225946, [3.55490e-02, 2.94740e-02, 8.62700e-03, -2.11700e-03, 2.29000e-04, -4.03700e-03]),
        row(PI / 2.0, 0.0, 0.0, -0.0175, 3.7525, 1.666555, [1.96400e-03, 4.35400e-03, 5.43300e-03, 1.09000e-04, 3.41000e-04, -1.15800e-03]),
        row(PI / 2.0, 0.088, 0.107, -2.8973, 2.8973, 7.35522e-01, [1.25160e-02, 1.00270e-02, 4.81500e-03, -4.28000e-04, -7.41000e-04, -1.19600e-03]),
    ];
    let mut t = DhTable::new("panda", DhConvention::Modified, links);
    t.tool = Some(Placement { xyz: [0.0, 0.0, 0.103], rpy: [0.0, 0.0, -PI / 4.0] });
    t
}
