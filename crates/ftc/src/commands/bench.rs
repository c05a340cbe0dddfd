//! `ftc bench`: nanoseconds per dynamics call and per control sample, and the online block's
//! step-time distribution.

use ftc_run::bench;

use crate::args::RobotArgs;
use crate::failure::Failure;

#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    robot: RobotArgs,
    /// Print JSON instead of a table.
    #[arg(long)]
    json: bool,
    /// Online-block steps timed one by one per configuration (0 skips the latency table).
    #[arg(long, default_value_t = 1_000_000)]
    steps: usize,
}

pub fn run(a: Args) -> Result<(), Failure> {
    let report = bench::measure(&a.robot.resolve()?, a.steps);
    if a.json {
        println!("{}", report.json());
    } else {
        print!("{}", report.table());
    }
    Ok(())
}
