//! Step-time distribution of the online block, as a real-time control thread sees it: each
//! configuration steps through the true states of one closed-loop `paper-fault`-style run
//! (faults included, so alarms and identification are active in part of it), replayed until
//! `steps` steps are timed, each step timed on its own (the clock read costs ~20 ns and is
//! included).

use std::time::Instant;

use ftc_core::robot::{Arm, ArmVisitorRef, Models, Robot};
use ftc_core::run::BuiltRun;
use ftc_core::scenario::{RunSpec, Scenario, TrajectorySpec};
use ftc_core::state::JointState;
use nalgebra::SVector;
use serde::Serialize;

/// Controller, driving observer, monitors.
const CONFIGS: [(&str, Option<&str>, &[&str]); 5] =
    [("ctc", None, &[]), ("nftsmc", None, &[]), ("gfxtsmc", Some("fxtsosmo"), &[]), ("gfxtsmc", Some("fxtsmo"), &[]), ("gfxtsmc", Some("fxtsosmo"), &["fxtsmo"])];

/// The step-time distribution of one configuration, ns.
#[derive(Serialize)]
pub struct Latency {
    /// Controller, driving observer and monitors.
    pub config: String,
    /// Steps timed.
    pub steps: usize,
    /// Median.
    pub median_ns: f64,
    /// 99th percentile.
    pub p99_ns: f64,
    /// 99.9th percentile.
    pub p999_ns: f64,
    /// The slowest step.
    pub max_ns: f64,
}

fn label(c: &(&str, Option<&str>, &[&str])) -> String {
    let mut s = c.0.to_string();
    if let Some(o) = c.1 {
        s += &format!("+{o}");
    }
    for m in c.2 {
        s += &format!(" (monitor {m})");
    }
    s
}

/// The paper's scenario for 3 joints; for another arm the 6-joint PUMA scenario's faults on
/// the first joints and per-joint values repeated to the arm's joint count.
fn scenario_for(dof: usize) -> Scenario {
    if dof == 3 {
        return Scenario::paper_fault();
    }
    let mut s = Scenario::builtin("puma560-6dof-fault").expect("built-in scenario");
    let cycle = |v: &[f64]| (0..dof).map(|i| v[i % v.len()]).collect::<Vec<f64>>();
    s.robot = ftc_core::scenario::RobotSpec { builtin: None, dh: Some("bench".into()), urdf: None, mjcf: None, tip_link: None, branches: None, lock: vec![] };
    s.initial.position_offset = cycle(&s.initial.position_offset);
    s.initial.velocity = cycle(&s.initial.velocity);
    s.detection.threshold = cycle(&s.detection.threshold);
    if let TrajectorySpec::Harmonic { joints, .. } = &mut s.trajectory {
        *joints = (0..dof).map(|i| joints[i % joints.len()]).collect();
    }
    s.faults.retain(|f| f.joint <= dof);
    s
}

/// Median cost of the clock read pair that brackets each timed step, ns.
pub fn clock_overhead_ns() -> f64 {
    let mut v: Vec<f64> = (0..100_000)
        .map(|_| {
            let t0 = Instant::now();
            t0.elapsed().as_nanos() as f64
        })
        .collect();
    v.sort_by(f64::total_cmp);
    percentile(&v, 0.5)
}

fn percentile(sorted: &[f64], p: f64) -> f64 {
    sorted[((sorted.len() as f64 - 1.0) * p).round() as usize]
}

fn measure<R: Arm<N>, const N: usize>(robot: &R, steps: usize) -> Vec<Latency> {
    let s = scenario_for(N);
    let mut out = Vec::new();
    for c in CONFIGS {
        let run = RunSpec { id: "bench".into(), scenario: s.name.clone(), controller: c.0.into(), observer: c.1.map(Into::into), monitors: c.2.iter().map(|m| m.to_string()).collect() };
        let Ok(mut p) = BuiltRun::new(&s, &run, robot.clone()) else { continue };
        let rec = p.simulate().recording;
        let col = |name: String| rec.column(&name).unwrap_or_default();
        let (q, qd): (Vec<Vec<f64>>, Vec<Vec<f64>>) = ((1..=N).map(|i| col(format!("q{i}"))).collect(), (1..=N).map(|i| col(format!("qd{i}"))).collect());
        let states: Vec<JointState<N>> = (0..rec.rows()).map(|k| JointState { q: SVector::from_fn(|i, _| q[i][k]), qd: SVector::from_fn(|i, _| qd[i][k]) }).collect();
        if states.is_empty() {
            continue;
        }
        let h = p.timing.sample_period;
        let mut times = Vec::with_capacity(steps);
        while times.len() < steps {
            p.online.reset();
            for (k, x) in states.iter().enumerate().take(steps - times.len()) {
                let t0 = Instant::now();
                let r = p.online.step(k as f64 * h, x);
                let dt = t0.elapsed();
                std::hint::black_box(r.ok());
                times.push(dt.as_nanos() as f64);
            }
        }
        times.sort_by(f64::total_cmp);
        out.push(Latency { config: label(&c), steps, median_ns: percentile(&times, 0.5), p99_ns: percentile(&times, 0.99), p999_ns: percentile(&times, 0.999), max_ns: times[times.len() - 1] });
    }
    out
}

struct Measure {
    steps: usize,
}

impl ArmVisitorRef<Models> for Measure {
    type Output = Vec<Latency>;
    fn visit<R: Arm<N>, const N: usize>(self, arm: &R) -> Vec<Latency> {
        measure(arm, self.steps)
    }
}

/// Latency of every configuration on the robot (none if it cannot be an arm of a run).
pub fn of(robot: &Robot, steps: usize) -> Vec<Latency> {
    robot.arm().map(|arm| arm.visit_ref(Measure { steps })).unwrap_or_default()
}
