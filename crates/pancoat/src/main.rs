//! `pancoat`: spray coating of tablets in a rotating pan.
//!
//! `main` only parses the command line and dispatches; each subcommand lives
//! in its own module under `commands/`, a thin layer over the `pancoat`
//! library (the study's pipeline); what the commands share is in `cli/`.

mod cli;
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
    /// Fill, settle and rotate the pan (DEM); write trajectory.pctraj and diagnostics.csv.
    Simulate(commands::simulate::SimulateArgs),
    /// The main job: simulate, coat, analyse and report, in one command.
    Run(commands::run::RunArgs),
    /// Continue a stopped `run` or `simulate` from the checkpoint in its output folder.
    Resume(commands::resume::ResumeArgs),
    /// Run the study's four shapes and compare with its values and claims.
    Reproduce(commands::reproduce::ReproduceArgs),
    /// The built-in tablets: table, JSON, mesh and clump export.
    Shapes(commands::shapes::ShapesArgs),
    /// Trajectories: info, and conversion between .pctraj, CSV and LIGGGHTS/LAMMPS dumps.
    Trajectory(commands::trajectory::TrajectoryArgs),
    /// Coating pans as meshes: a drum with flat, conical or dished ends and baffles (STL).
    Pan(commands::pan::PanArgs),
    /// Export a trajectory for other tools (ParaView VTU/PVD).
    Export(commands::export::ExportArgs),
    /// Spray a trajectory (image method, ray sampler) and analyse the cap-to-band coating.
    Coat(commands::coat::CoatArgs),
    /// Coat one trajectory at many spray angles; find where cap and band coat equally.
    Sweep(commands::sweep::SweepArgs),
    /// The best spray angle over pan speeds, fills, tablet shapes and frictions (a grid of runs).
    Design(commands::design::DesignArgs),
    /// Print the default study config, or check a config file.
    Config(commands::config_cmd::ConfigArgs),
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        // commands: dispatch
        Command::Simulate(args) => commands::simulate::run(args),
        Command::Run(args) => commands::run::run(args),
        Command::Resume(args) => commands::resume::run(args),
        Command::Reproduce(args) => commands::reproduce::run(args),
        Command::Shapes(args) => commands::shapes::run(args),
        Command::Trajectory(args) => commands::trajectory::run(args),
        Command::Pan(args) => commands::pan::run(args),
        Command::Export(args) => commands::export::run(args),
        Command::Coat(args) => commands::coat::run(args),
        Command::Sweep(args) => commands::sweep::run(args),
        Command::Design(args) => commands::design::run(args),
        Command::Config(args) => commands::config_cmd::run(args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(error) => {
            eprintln!("error: {error:#}");
            ExitCode::from(1)
        }
    }
}
