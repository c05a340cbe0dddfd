//! `ftc observer-study`: the FxTSOSMO against the FxTSMO + LPF over phi_f and the sub-steps.

use std::path::PathBuf;

use ftc_run::observer_study;

use crate::failure::Failure;

#[derive(clap::Args)]
pub struct Args {
    #[arg(long, default_value = "out/observer-study")]
    out: PathBuf,
}

pub fn run(a: Args) -> Result<(), Failure> {
    let (cases, path) = observer_study::run(&a.out).map_err(Failure::io)?;
    print!("{}", observer_study::table(&cases));
    println!("\nwrote {}", path.display());
    Ok(())
}
