//! `pancoat`: spray coating of tablets in a rotating pan.
//!
//! `main` only parses the command line and dispatches; each subcommand lives
//! in its own module under `commands/`.

mod commands;

use std::process::ExitCode;

use clap::{Parser, Subcommand};

/// Simulates the spray coating of pharmaceutical tablets in a rotating pan:
/// DEM of the tablet bed, spray models on its trajectory, and the cap-to-band
/// coating analysis of Pei & Elliott.
#[derive(Debug, Parser)]
#[command(name = "pancoat", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    // commands: variants (one line each, keep sorted by pipeline order)
    /// The built-in tablets: table, JSON, mesh and clump export.
    Shapes(commands::shapes::ShapesArgs),
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        // commands: dispatch
        Command::Shapes(args) => commands::shapes::run(args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(error) => {
            eprintln!("error: {error:#}");
            ExitCode::from(1)
        }
    }
}
