//! `pancoat resume DIR`: continues a `pancoat run` or `pancoat simulate`
//! that was stopped (killed, rebooted, out of time) from the checkpoint in
//! its output folder (see [`pancoat::study::checkpoint`]).

use std::path::PathBuf;
use std::time::Instant;

use clap::Args;
use pancoat::study::checkpoint::DEFAULT_CHECKPOINT_EVERY_S;
use pancoat::study::run::summary;
use pancoat::study::{resume, Resumed};

use crate::cli::checkpoint_interval;
use crate::cli::terminal::Terminal;

/// Arguments of `pancoat resume`.
#[derive(Debug, Args)]
pub struct ResumeArgs {
    /// The output folder of the stopped run (it holds `checkpoint.json`).
    pub dir: PathBuf,
    /// Wall seconds between checkpoints from now on; 0: at every output
    /// interval.
    #[arg(long, value_name = "SECONDS", default_value_t = DEFAULT_CHECKPOINT_EVERY_S)]
    pub checkpoint_every: f64,
    /// No progress bars.
    #[arg(long)]
    pub quiet: bool,
}

/// Runs `pancoat resume`.
pub fn run(args: ResumeArgs) -> anyhow::Result<()> {
    let started = Instant::now();
    let every = checkpoint_interval(args.checkpoint_every)?;
    let mut progress = Terminal::new(args.quiet);
    match resume(&args.dir, Some(every), &mut progress)? {
        Resumed::Simulated(outcome) => {
            println!("done: {}", outcome.trajectory.display());
        }
        Resumed::Ran(results) => {
            print!(
                "{}",
                summary(&args.dir, &results, started.elapsed().as_secs_f64())
            );
        }
    }
    Ok(())
}
