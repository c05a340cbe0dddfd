//! One paper run, timed: `cargo run --release --example one_run -- fault-gfxtsmc`.

use ftc_core::run::BuiltRun;
use ftc_core::scenario::{RunSpec, Scenario};

fn main() {
    let id = std::env::args().nth(1).unwrap_or_else(|| "fault-gfxtsmc".into());
    let Some(spec) = RunSpec::paper_runs().into_iter().find(|r| r.id == id) else {
        eprintln!("unknown run '{id}'; valid: {}", RunSpec::paper_runs().iter().map(|r| r.id.clone()).collect::<Vec<_>>().join(", "));
        std::process::exit(2);
    };
    let s = Scenario::builtin(&spec.scenario).expect("built-in scenario");
    let mut p = BuiltRun::akb(&s, &spec).expect("valid built-in");
    let t0 = std::time::Instant::now();
    let r = p.simulate();
    println!("{id}: {} samples in {:.1} ms", r.recording.rows(), t0.elapsed().as_secs_f64() * 1e3);
}
