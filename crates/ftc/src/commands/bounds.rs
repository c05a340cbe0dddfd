//! `ftc bounds`: the fixed-time bounds of a scenario's gains and the conditions they rest on.

use std::path::PathBuf;

use ftc_core::scenario::SCENARIOS;
use ftc_run::{bounds_report, jobs, scenario_file};

use crate::failure::Failure;

#[derive(clap::Args)]
pub struct Args {
    /// Scenario file (TOML) whose gains to check.
    file: Option<PathBuf>,
    #[arg(long, value_parser = clap::builder::PossibleValuesParser::new(SCENARIOS), conflicts_with = "file", required_unless_present = "file")]
    scenario: Option<String>,
    /// JSON (schema 1) instead of a table.
    #[arg(long)]
    json: bool,
}

pub fn run(a: Args) -> Result<(), Failure> {
    let scenario = match (&a.file, &a.scenario) {
        (Some(f), _) => scenario_file::load_scenario(f).map_err(Failure::input)?,
        (None, Some(name)) => jobs::builtin_scenario(name).map_err(Failure::input)?,
        (None, None) => return Err(Failure::input("give a scenario file or --scenario NAME")),
    };
    if a.json {
        println!("{}", bounds_report::json_text(&scenario).map_err(Failure::input)?);
    } else {
        print!("{}", bounds_report::text(&scenario).map_err(Failure::input)?);
    }
    Ok(())
}
