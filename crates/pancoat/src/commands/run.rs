//! `pancoat run [CONFIG.toml] --out DIR`: the main job (see
//! [`pancoat::study::run`]): fill, settle and rotate the pan, coat the
//! trajectory with every spray set-up, analyse, and write `coating.json`,
//! `results.json` and `report.html`.

use std::path::PathBuf;
use std::time::Instant;

use clap::Args;
use pancoat::config::StudyOverrides;
use pancoat::study::checkpoint::DEFAULT_CHECKPOINT_EVERY_S;
use pancoat::study::outputs::{claim_output_folder, RUN_OUTPUTS};
use pancoat::study::run::summary;
use pancoat::study::{DemOptions, RunOptions, Study};
use pancoat_dem::Preset;

use crate::cli::terminal::Terminal;
use crate::cli::{checkpoint_interval, preset_parser};

/// Arguments of `pancoat run`.
#[derive(Debug, Args)]
pub struct RunArgs {
    /// Study config (TOML); default: the study's set-up (1000 biconvex
    /// tablets, Table 2, spray angles 30 and 60 degrees).
    pub config: Option<PathBuf>,
    /// Output folder.
    #[arg(long)]
    pub out: PathBuf,
    /// `quick` (reduced stiffness; the default) or `paper` (E 5 GPa, dt
    /// 1e-6 s, 60 s, as the study; hours).
    #[arg(long, value_parser = preset_parser())]
    pub preset: Option<Preset>,
    /// Number of tablets (overrides `tablets.count`).
    #[arg(long)]
    pub tablets: Option<usize>,
    /// Rotating time, s (overrides `dem.duration_s`).
    #[arg(long, value_name = "SECONDS")]
    pub duration: Option<f64>,
    /// Seed of the random filling (overrides `seed`).
    #[arg(long)]
    pub seed: Option<u64>,
    /// Independent beds (seeds `seed`, `seed + 1`, ...), each run in
    /// `DIR/replica-K`; the numbers are their mean with a standard error
    /// that holds for a rerun (overrides `replicas`).
    #[arg(long, value_name = "N")]
    pub replicas: Option<usize>,
    /// Spheres in the tablet's clump (overrides `tablets.spheres`).
    #[arg(long, value_name = "N")]
    pub spheres: Option<usize>,
    /// Reuse `DIR/trajectory.pctraj` when it exists instead of simulating.
    #[arg(long)]
    pub reuse_trajectory: bool,
    /// Wall seconds between checkpoints (`pancoat resume DIR` continues a
    /// killed run from the last one); 0: at every output interval.
    #[arg(long, value_name = "SECONDS", default_value_t = DEFAULT_CHECKPOINT_EVERY_S)]
    pub checkpoint_every: f64,
    /// Overwrite the outputs of an earlier run in the output folder.
    #[arg(long)]
    pub force: bool,
    /// No progress bars (for scripts).
    #[arg(long)]
    pub quiet: bool,
}

/// Runs `pancoat run`.
pub fn run(args: RunArgs) -> anyhow::Result<()> {
    let started = Instant::now();
    let overrides = StudyOverrides {
        preset: args.preset,
        tablet_count: args.tablets,
        duration_s: args.duration,
        shape: None,
        seed: args.seed,
        replicas: args.replicas,
        spheres: args.spheres,
    };
    let study = Study::load(args.config.as_deref(), &overrides)?;
    let reused = args.reuse_trajectory
        && ["trajectory.pctraj", "replica-1/trajectory.pctraj"]
            .iter()
            .any(|t| args.out.join(t).exists());
    // Reusing a trajectory is consent to coating it again in its folder.
    claim_output_folder(&args.out, &RUN_OUTPUTS, args.force || reused)?;
    let options = RunOptions {
        reuse_trajectory: args.reuse_trajectory,
        dem: DemOptions {
            checkpoint_every_s: Some(checkpoint_interval(args.checkpoint_every)?),
            ..DemOptions::default()
        },
    };
    let results = study.run(&args.out, &options, &mut Terminal::new(args.quiet))?;
    print!(
        "{}",
        summary(&args.out, &results, started.elapsed().as_secs_f64())
    );
    Ok(())
}
