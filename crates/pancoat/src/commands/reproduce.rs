//! `pancoat reproduce --out DIR`: the study's four shapes at 30 and 60
//! degrees, and a table of pancoat's numbers beside the study's values and
//! claims (see [`pancoat::study::reproduction`]).

use std::path::PathBuf;

use clap::Args;
use pancoat::config::StudyOverrides;
use pancoat::study::checkpoint::DEFAULT_CHECKPOINT_EVERY_S;
use pancoat::study::outputs::{claim_output_folder, REPRODUCE_OUTPUTS, RUN_OUTPUTS};
use pancoat::study::reproduction::{reproduce, write_reproduction};
use pancoat::study::{DemOptions, RunOptions};
use pancoat_dem::Preset;
use pancoat_geometry::ShapeName;

use crate::cli::preset_parser;
use crate::cli::terminal::Terminal;

/// Arguments of `pancoat reproduce`.
#[derive(Debug, Args)]
pub struct ReproduceArgs {
    /// Output folder: one sub-folder per shape, and the table.
    #[arg(long)]
    out: PathBuf,
    /// Only these shapes (default: all four).
    #[arg(long = "shape")]
    shapes: Vec<ShapeName>,
    /// Rotating time, s, for every shape (default: the preset's).
    #[arg(long, value_name = "SECONDS")]
    duration: Option<f64>,
    /// `quick` (default) or `paper`.
    #[arg(long, value_parser = preset_parser())]
    preset: Option<Preset>,
    /// Independent beds per shape (seeds 1, 2, ...), each in
    /// `DIR/SHAPE/replica-K`; every claim is judged on their mean and its
    /// combined standard error.
    #[arg(long, value_name = "N")]
    replicas: Option<usize>,
    /// Reuse trajectories already in the output folders.
    #[arg(long)]
    reuse_trajectory: bool,
    /// Overwrite an earlier reproduction's outputs.
    #[arg(long)]
    force: bool,
    /// No progress bars.
    #[arg(long)]
    quiet: bool,
}

/// Runs `pancoat reproduce`.
pub fn run(args: ReproduceArgs) -> anyhow::Result<()> {
    let shapes: Vec<ShapeName> = ShapeName::ALL
        .into_iter()
        .filter(|s| args.shapes.is_empty() || args.shapes.contains(s))
        .collect();
    let overrides = StudyOverrides {
        preset: args.preset,
        duration_s: args.duration,
        replicas: args.replicas,
        ..StudyOverrides::default()
    };
    let reuse = args.reuse_trajectory;
    claim_output_folder(&args.out, &REPRODUCE_OUTPUTS, args.force || reuse)?;
    for shape in &shapes {
        claim_output_folder(
            &args.out.join(shape.as_str()),
            &RUN_OUTPUTS,
            args.force || reuse,
        )?;
    }
    let options = RunOptions {
        reuse_trajectory: reuse,
        dem_engine: None,
        dem: DemOptions {
            checkpoint_every_s: Some(DEFAULT_CHECKPOINT_EVERY_S),
            ..DemOptions::default()
        },
    };
    let mut progress = Terminal::new(args.quiet);
    let reproduction = reproduce(&shapes, &overrides, &args.out, &options, &mut progress)?;
    let command = std::env::args().collect::<Vec<_>>().join(" ");
    let table = write_reproduction(&args.out, &reproduction, &command)?;
    for summary in &reproduction.summaries {
        print!("{summary}");
    }
    println!("{table}");
    eprintln!("wrote {}", args.out.join("reproduction.md").display());
    Ok(())
}
