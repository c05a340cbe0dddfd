//! `ftc dynamics`: JSON lines in, JSON lines out, for scripts that inspect a model.

use std::io::{BufRead, Write};

use ftc_run::dynamics_query::DynamicsQuery;

use crate::args::RobotArgs;
use crate::failure::Failure;

#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    robot: RobotArgs,
}

pub fn run(a: Args) -> Result<(), Failure> {
    let mut query = DynamicsQuery::new(a.robot.resolve()?);
    let stdin = std::io::stdin();
    let stdout = std::io::stdout();
    let mut out = std::io::BufWriter::new(stdout.lock());
    for (i, line) in stdin.lock().lines().enumerate() {
        let k = i + 1;
        let line = line.map_err(|e| Failure::input(format!("line {k}: cannot read stdin: {e}")))?;
        if let Some(answer) = query.answer(k, &line).map_err(Failure::input)? {
            writeln!(out, "{answer}").map_err(|e| Failure::input(format!("cannot write stdout: {e}")))?;
        }
    }
    out.flush().map_err(|e| Failure::input(format!("cannot write stdout: {e}")))
}
