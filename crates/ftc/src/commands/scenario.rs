//! `ftc scenario`: the built-in scenarios, listed or printed as TOML to copy and edit, and
//! `paper-fault` derived for another built-in arm.

use clap::Subcommand;
use ftc_core::scenario::{Scenario, ROBOTS, SCENARIOS};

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
    /// Print `paper-fault` carried to a built-in rigid-body arm as TOML (reference inside its
    /// joint ranges, additive fault sized by its torque demand, the paper's losses and gains).
    Derive {
        /// The arm (the closed-form puma560-akb has no engine model to derive from).
        #[arg(long, value_parser = clap::builder::PossibleValuesParser::new(&ROBOTS[1..]))]
        robot: String,
        /// The scenario's name (default: ROBOT-derived-fault).
        #[arg(long)]
        name: Option<String>,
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
        Action::Derive { robot, name } => {
            let name = name.unwrap_or_else(|| format!("{robot}-derived-fault"));
            let s = Scenario::paper_fault_on_builtin(&name, &format!("paper-fault carried to {robot} (ftc scenario derive)"), &robot).ok_or_else(|| Failure::input(format!("--robot {robot}: no engine model; valid: {}", ROBOTS[1..].join(", "))))?;
            print!("{}", s.to_toml());
        }
    }
    Ok(())
}
