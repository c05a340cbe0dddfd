//! The speed of one robot (`ftc bench --robot NAME [--json]`): nanoseconds per call of the
//! model's dynamics and per control sample of each controller with its observer — what a user
//! asks before choosing a control rate. Wall-clock timing of this process: the median of 7 batches of ~30 ms; then the
//! step-time distribution of the online block (see `latency`).

use std::hint::black_box;
use std::time::{Duration, Instant};

use ftc_core::control::{ComputedTorque, Controller, CtcParams, GfxtsmcParams, NftsmcParams, NonsingularFastTerminalSmc, NonsingularFixedTimeSmc, Reference};
use ftc_core::observer::{FixedTimeSlidingModeObserver, FixedTimeSuperTwistingObserver, FxtsmoParams, FxtsosmoParams, GeneralizedMomentumObserver, MomentumParams, Observer, ObserverInput};
use ftc_core::robot::{visit_joint_count, JointCountVisitor, Puma560Akb, RigidBodyArm, Robot, RobotModel};
use ftc_core::state::JointState;
use nalgebra::SVector;
use serde::Serialize;

mod latency;

pub use latency::{clock_overhead_ns, Latency};

/// Median ns per call of `f`.
fn ns_per_call(mut f: impl FnMut()) -> f64 {
    let start = Instant::now();
    let mut calls = 0u64;
    while start.elapsed() < Duration::from_millis(20) {
        f();
        calls += 1;
    }
    let batch = (calls * 3 / 2).max(1);
    let mut v: Vec<f64> = (0..7)
        .map(|_| {
            let t = Instant::now();
            for _ in 0..batch {
                f();
            }
            t.elapsed().as_nanos() as f64 / batch as f64
        })
        .collect();
    v.sort_by(f64::total_cmp);
    v[3]
}

fn state<const N: usize>() -> (JointState<N>, SVector<f64, N>, Reference<N>) {
    let q = SVector::<f64, N>::from_fn(|i, _| 0.3 + 0.2 * i as f64);
    let qd = SVector::<f64, N>::from_fn(|i, _| 0.5 - 0.15 * i as f64);
    let qdd = SVector::<f64, N>::from_fn(|i, _| -0.4 + 0.1 * i as f64);
    let r = Reference { q: q.map(|v| v - 0.01), qd: qd.map(|v| v + 0.02), qdd };
    (JointState { q, qd }, qdd, r)
}

/// One control sample: nominal model, compensation, torque, nominal acceleration, observer step.
fn sample<R: RobotModel<N>, const N: usize>(robot: &R, ctl: &mut dyn Controller<N>, obs: Option<&mut dyn Observer<N>>) -> f64 {
    let (x, _, r) = state::<N>();
    match obs {
        Some(o) => {
            o.reset(&x.qd);
            ns_per_call(|| {
                let d = robot.dynamics(black_box(&x.q), &x.qd);
                let c = o.compensation(&x.qd);
                let tau = ctl.torque(&x, &r, &d, &c);
                let a = d.nominal_acceleration(&tau).unwrap_or(SVector::zeros());
                let drift = o.needs_momentum_drift().then(|| robot.momentum_drift(&x.q, &x.qd));
                o.advance(1e-3, &ObserverInput { q: &x.q, qd: &x.qd, tau: &tau, dynamics: &d, nominal_acceleration: &a, momentum_drift: drift.as_ref() });
                black_box(tau);
            })
        }
        None => ns_per_call(|| {
            let d = robot.dynamics(black_box(&x.q), &x.qd);
            black_box(ctl.torque(&x, &r, &d, &SVector::zeros()));
        }),
    }
}

fn controllers<R: RobotModel<N>, const N: usize>(robot: &R, out: &mut Vec<(String, f64)>) {
    out.push(("sample_ctc".into(), sample(robot, &mut ComputedTorque { p: CtcParams::default() }, None)));
    out.push(("sample_nftsmc".into(), sample(robot, &mut NonsingularFastTerminalSmc::new(NftsmcParams::default()), None)));
    let mut g = NonsingularFixedTimeSmc::new(GfxtsmcParams::default());
    out.push(("sample_gfxtsmc_fxtsosmo".into(), sample(robot, &mut g, Some(&mut FixedTimeSuperTwistingObserver::<N>::new(FxtsosmoParams::default())))));
    out.push(("sample_gfxtsmc_fxtsmo".into(), sample(robot, &mut g, Some(&mut FixedTimeSlidingModeObserver::<N>::new(FxtsmoParams::default())))));
    out.push(("sample_gfxtsmc_momentum".into(), sample(robot, &mut g, Some(&mut GeneralizedMomentumObserver::<N>::new(MomentumParams::default())))));
}

/// The engine's calls and the controllers on a rigid-body model of N joints.
struct EngineRows<'a>(&'a ftc_dynamics::Model);

impl JointCountVisitor for EngineRows<'_> {
    type Output = Vec<(String, f64)>;
    fn visit<const N: usize>(self) -> Vec<(String, f64)> {
        engine::<N>(self.0)
    }
}

fn engine<const N: usize>(m: &ftc_dynamics::Model) -> Vec<(String, f64)> {
    let arm = match RigidBodyArm::<N>::new(m) {
        Ok(a) => a,
        Err(_) => return vec![],
    };
    let f = arm.model();
    let (x, qdd, _) = state::<N>();
    let tau = f.rnea(&x.q, &x.qd, &qdd);
    let mut out = vec![
        ("rnea".to_string(), ns_per_call(|| _ = black_box(f.rnea(black_box(&x.q), &x.qd, &qdd)))),
        ("mass_matrix".into(), ns_per_call(|| _ = black_box(f.mass_matrix(black_box(&x.q))))),
        ("forward_dynamics".into(), ns_per_call(|| _ = black_box(f.forward_dynamics(black_box(&x.q), &x.qd, &tau)))),
        ("bias".into(), ns_per_call(|| _ = black_box(f.bias(black_box(&x.q), &x.qd)))),
    ];
    controllers(&arm, &mut out);
    out
}

/// What `ftc bench` measured on one robot.
pub struct BenchReport {
    /// The robot's name.
    pub robot: String,
    /// Its joint count.
    pub dof: usize,
    /// ns per call, by what was called, in order.
    pub ns_per_call: Vec<(String, f64)>,
    /// The online block's step-time distribution per configuration.
    pub online_step: Vec<Latency>,
}

/// The JSON of `ftc bench --json`: ns per call to 0.1 ns.
#[derive(Serialize)]
struct ReportJson<'a> {
    robot: &'a str,
    dof: usize,
    ns_per_call: serde_json::Map<String, serde_json::Value>,
    online_step: &'a [Latency],
}

/// Measures the robot's calls and, unless `steps` is 0, `steps` online-block steps per
/// configuration.
pub fn measure(robot: &Robot, steps: usize) -> BenchReport {
    let rows = match robot {
        Robot::ClosedFormAkb => {
            let r = Puma560Akb::new();
            let (x, qdd, _) = state::<3>();
            let tau = r.inverse_dynamics(&x.q, &x.qd, &qdd);
            // The closed form computes M, C q' and G in one pass; these are that pass.
            let mut rows = vec![
                ("rnea".to_string(), ns_per_call(|| _ = black_box(r.inverse_dynamics(black_box(&x.q), &x.qd, &qdd)))),
                ("mass_matrix".into(), ns_per_call(|| _ = black_box(r.dynamics(black_box(&x.q), &x.qd).m))),
                ("forward_dynamics".into(), ns_per_call(|| _ = black_box(r.dynamics(black_box(&x.q), &x.qd).nominal_acceleration(&tau)))),
            ];
            controllers(&r, &mut rows);
            rows
        }
        Robot::RigidBody(m) => visit_joint_count(m.dof(), EngineRows(m)).unwrap_or_default(),
    };
    let online_step = if steps == 0 { vec![] } else { latency::of(robot, steps) };
    BenchReport { robot: robot.name().to_string(), dof: robot.dof(), ns_per_call: rows, online_step }
}

impl BenchReport {
    /// The report as one line of JSON.
    pub fn json(&self) -> String {
        let map = self.ns_per_call.iter().map(|(k, v)| (k.clone(), serde_json::json!((v * 10.0).round() / 10.0))).collect();
        serde_json::to_string(&ReportJson { robot: &self.robot, dof: self.dof, ns_per_call: map, online_step: &self.online_step }).unwrap_or_default()
    }

    /// The report as the table `ftc bench` prints.
    pub fn table(&self) -> String {
        let mut out = format!("{}, {} joints, one core (ns per call, median of 7 batches)\n", self.robot, self.dof);
        for (k, v) in &self.ns_per_call {
            out += &format!("  {k:<26} {v:>10.1}\n");
        }
        if !self.online_step.is_empty() {
            out += &format!("online block step, {} steps each (ns, clock read {:.0} ns included): median, p99, p99.9, max\n", self.online_step[0].steps, clock_overhead_ns());
            for l in &self.online_step {
                out += &format!("  {:<34} {:>8.0} {:>8.0} {:>8.0} {:>9.0}\n", l.config, l.median_ns, l.p99_ns, l.p999_ns, l.max_ns);
            }
        }
        out
    }
}
