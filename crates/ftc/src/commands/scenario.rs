//! `ftc scenario`: the built-in scenarios, listed or printed as TOML to copy and edit.

use clap::Subcommand;
use ftc_core::scenario::{Scenario, SCENARIOS};

use crate::failure::Failure;

#[derive(clap::Args)]
pub struct Args {
    #[command(subcommand)]
    action: Action,
}

#[derive(Subcommand)]
enum Action {
    /// Names and descriptions of the built-in scenarios.
    List,
    /// Print a built-in scenario as TOML.
    Show {
        #[arg(value_parser = clap::builder::PossibleValuesParser::new(SCENARIOS))]
        name: String,
    },
}

pub fn run(a: Args) -> Result<(), Failure> {
    let builtin = |name: &str| Scenario::builtin(name).ok_or_else(|| Failure::io(format!("built-in scenario {name} missing")));
    match a.action {
        Action::List => {
            for name in SCENARIOS {
                println!("{name:<22} {}", builtin(name)?.description);
            }
        }
        Action::Show { name } => print!("{}", builtin(&name)?.to_toml()),
    }
    Ok(())
}
