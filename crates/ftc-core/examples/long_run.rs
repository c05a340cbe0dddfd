//! A day of the online block at 1 kHz on ftc's plant (not a test: it takes minutes):
//! `cargo run --profile ci -p ftc-core --example long_run -- --hours 24 [--miss-every N]
//! [--seed S] [--rho-max R]` (`--miss-every 0`: no sample missed; `--rho-max`: both
//! observers' `adaptive.rho_max`, absent by default as in the spec).
//!
//! paper-fault's block and plant (every fault of (59) on from 10 s and 20 s, for the rest of the
//! day), white measurement noise on what the block sees, and one sample in every million
//! missed (the control thread skips it; the drive holds the torque over 2 h). The sample time
//! is `t = k h` from the integer k, never a sum of h. Reports the statuses seen (exactly 0 and,
//! once per missed sample, 6 are expected), the resident memory at the start, middle and end
//! (/proc/self/statm; it must not grow), what an accumulated-h clock would read at the end,
//! and the wall time per step. Exits 1 if a status or the memory is not as expected.

use ftc_core::online::Status;
use ftc_core::run::BuiltRun;
use ftc_core::scenario::{RunSpec, Scenario};
use nalgebra::SVector;
use rand::SeedableRng;
use rand_distr::{Distribution, StandardNormal};

/// Noise of the measurement: an encoder's few counts and a differentiated velocity's noise.
const POSITION_STD: f64 = 1e-6;
const VELOCITY_STD: f64 = 1e-4;

/// Resident memory, bytes (the second field of /proc/self/statm, in 4 KiB pages).
fn resident() -> u64 {
    let statm = std::fs::read_to_string("/proc/self/statm").unwrap_or_default();
    statm.split_whitespace().nth(1).and_then(|v| v.parse::<u64>().ok()).map_or(0, |pages| pages * 4096)
}

fn arg(name: &str, default: f64) -> f64 {
    let args: Vec<String> = std::env::args().collect();
    match args.iter().position(|a| a == name) {
        Some(i) => args.get(i + 1).and_then(|v| v.parse().ok()).unwrap_or_else(|| {
            eprintln!("{name} needs a number");
            std::process::exit(2)
        }),
        None => default,
    }
}

fn main() {
    let hours = arg("--hours", 24.0);
    let seed = arg("--seed", 1.0) as u64;
    let miss_every = arg("--miss-every", 1e6) as u64;
    let mut s = Scenario::paper_fault();
    let rho_max = arg("--rho-max", f64::NAN);
    if rho_max.is_finite() {
        s.observers.fxtsmo.adaptive.rho_max = Some(rho_max);
        s.observers.fxtsosmo.adaptive.rho_max = Some(rho_max);
    }
    let spec = RunSpec::paper_runs().into_iter().find(|r| r.id == "fault-gfxtsmc").expect("the paper's run");
    let mut p = BuiltRun::akb(&s, &spec).expect("paper-fault builds");
    let (h, sub) = (p.timing.sample_period, p.timing.plant_substeps);
    let steps = (hours * 3600.0 / h).round() as u64;
    let mut rng = rand::rngs::ChaCha8Rng::seed_from_u64(seed);
    let mut x = p.x0;
    let mut tau = SVector::<f64, 3>::zeros();
    let mut statuses = [0u64; Status::ALL.len()];
    let (mut missed, mut accumulated, mut max_error_last_hour) = (0u64, 0.0f64, 0.0f64);
    p.online.reset();
    let start = std::time::Instant::now();
    let rss_start = resident();
    let mut rss_middle = 0;
    let max_gain = |p: &BuiltRun<_, 3>| p.online.observers().iter().map(|o| o.diagnosis().gain.max()).fold(0.0f64, f64::max);
    let mut first_unexpected: Option<(f64, Status, f64)> = None;
    let mut gain_per_hour = Vec::new();
    println!("{steps} steps of h = {h} s ({hours} h of simulated time), paper-fault's faults, noise {POSITION_STD} rad / {VELOCITY_STD} rad/s, one sample in {miss_every} missed (0: none), seed {seed}, rho_max {}", if rho_max.is_finite() { rho_max.to_string() } else { "none (the spec's)".into() });
    for k in 0..steps {
        let t = k as f64 * h;
        if miss_every > 0 && k % miss_every == miss_every / 2 {
            missed += 1;
        } else {
            let mut m = x;
            for i in 0..3 {
                let (a, b): (f64, f64) = (StandardNormal.sample(&mut rng), StandardNormal.sample(&mut rng));
                m.q[i] += POSITION_STD * a;
                m.qd[i] += VELOCITY_STD * b;
            }
            let r = p.online.step(t, &m);
            let status = r.as_ref().err().map_or(Status::Ok, |e| e.status);
            statuses[status.code() as usize] += 1;
            if !matches!(status, Status::Ok | Status::SamplesMissed) && first_unexpected.is_none() {
                first_unexpected = Some((t, status, max_gain(&p)));
            }
            tau = match r {
                Ok(tau) => tau,
                Err(e) => e.tau,
            };
            if steps - k <= 3_600_000 {
                max_error_last_hour = max_error_last_hour.max((x.q - p.online.output().reference.q).abs().max());
            }
        }
        x = p.plant.integrate_sample(t, &x, &tau, h / sub as f64, sub).0;
        accumulated += h;
        if k == steps / 2 {
            rss_middle = resident();
        }
        if k % 3_600_000 == 0 {
            gain_per_hour.push(max_gain(&p));
        }
    }
    let rss_end = resident();
    let wall = start.elapsed().as_secs_f64();
    let exact = steps as f64 * h;
    println!("wall {wall:.0} s, {:.0} ns per step (plant included)", wall / steps as f64 * 1e9);
    println!("statuses:");
    for (st, n) in Status::ALL.iter().zip(statuses).filter(|(_, n)| *n > 0) {
        println!("  {:>2} {:?}: {n}", st.code(), st);
    }
    println!("missed samples injected: {missed}");
    if let Some((t, st, k)) = first_unexpected {
        println!("first unexpected status: {st:?} at t = {t:.3} s ({:.3} h), the largest adaptive gain k then {k:e}", t / 3600.0);
    }
    println!("largest adaptive gain k, hour by hour: {}", gain_per_hour.iter().map(|k| format!("{k:.3e}")).collect::<Vec<_>>().join(" "));
    println!("resident memory: start {} KiB, middle {} KiB, end {} KiB", rss_start / 1024, rss_middle / 1024, rss_end / 1024);
    println!("clock at the end: k h = {exact:.6} s; accumulated h = {accumulated:.9} s; difference {:e} s ({:.3} periods)", accumulated - exact, (accumulated - exact) / h);
    println!("max |q - q_d| over the last hour: {max_error_last_hour:e} rad");
    let alarms: Vec<String> = p.online.observers().iter().map(|o| format!("{} alarm {:?}", o.name(), o.diagnosis().alarm)).collect();
    println!("at the end: {}", alarms.join("; "));
    let mut expected = [0u64; Status::ALL.len()];
    expected[Status::SamplesMissed.code() as usize] = missed;
    expected[Status::Ok.code() as usize] = steps - 2 * missed;
    let statuses_ok = statuses == expected;
    let memory_ok = rss_end <= rss_start + 1024 * 1024 && rss_middle <= rss_start + 1024 * 1024;
    println!("statuses as expected: {statuses_ok}; memory flat (within 1 MiB of the start): {memory_ok}");
    if !(statuses_ok && memory_ok) {
        std::process::exit(1);
    }
}
