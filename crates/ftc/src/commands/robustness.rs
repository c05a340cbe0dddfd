//! `ftc robustness`: the three laws on paper-fault under torque limits and sensor faults,
//! without and with the sensor-fault accommodation.

use std::path::PathBuf;

use ftc_run::robustness::{self, GROUPS};

use crate::failure::Failure;

#[derive(clap::Args)]
pub struct Args {
    #[arg(long, default_value = "out/robustness")]
    out: PathBuf,
    /// Only these case groups (default all).
    #[arg(long, value_parser = clap::builder::PossibleValuesParser::new(GROUPS))]
    group: Vec<String>,
    /// Shorter runs, s (the windows are cut to it); default the scenario's 40 s.
    #[arg(long)]
    duration: Option<f64>,
    #[arg(long)]
    no_figures: bool,
}

pub fn run(a: Args) -> Result<(), Failure> {
    if let Some(d) = a.duration.filter(|d| !(d.is_finite() && *d > 0.0 && *d <= 40.0)) {
        return Err(Failure::input(format!("--duration {d}: allowed 0 < duration <= 40 s (the paper-fault run)")));
    }
    robustness::prepare(&a.out).map_err(Failure::io)?;
    let study = robustness::study(&a.group, a.duration).map_err(Failure::io)?;
    robustness::write(&study, &a.out).map_err(Failure::io)?;
    let figures = !a.no_figures;
    if figures {
        ftc_figures::robustness::render(&study, &a.out.join("figures")).map_err(Failure::io)?;
    }
    print!("{}", robustness::markdown(&study));
    println!("\nwrote {}/study.json, study.csv, study.md{}", a.out.display(), if figures { ", figures/" } else { "" });
    Ok(())
}
