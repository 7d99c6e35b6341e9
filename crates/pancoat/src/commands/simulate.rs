//! `pancoat simulate [CONFIG.toml] --out DIR`: the DEM alone (see
//! [`pancoat::study::simulate`]): `DIR/trajectory.pctraj` and
//! `DIR/diagnostics.csv`.

use std::path::PathBuf;

use clap::Args;
use pancoat::config::StudyOverrides;
use pancoat::study::checkpoint::DEFAULT_CHECKPOINT_EVERY_S;
use pancoat::study::outputs::{claim_output_folder, SIMULATE_OUTPUTS};
use pancoat::study::{BedFiles, DemOptions, Study};
use pancoat_dem::Preset;
use pancoat_geometry::ShapeName;

use crate::cli::terminal::Terminal;
use crate::cli::{checkpoint_interval, preset_parser};

/// Arguments of `pancoat simulate`.
#[derive(Debug, Args)]
pub struct SimulateArgs {
    /// Study config (TOML); default: the study's set-up, 1000 biconvex tablets.
    pub config: Option<PathBuf>,
    /// Output folder.
    #[arg(long)]
    pub out: PathBuf,
    /// Number of tablets (overrides `tablets.count`).
    #[arg(long)]
    pub tablets: Option<usize>,
    /// Rotating time, s (overrides `dem.duration_s`).
    #[arg(long, value_name = "SECONDS")]
    pub duration: Option<f64>,
    /// Built-in tablet shape (overrides `tablets.shape`).
    #[arg(long, value_name = "NAME")]
    pub shape: Option<ShapeName>,
    /// Seed of the random filling (overrides `seed`).
    #[arg(long, value_name = "S")]
    pub seed: Option<u64>,
    /// Spheres in the tablet's clump (overrides `tablets.spheres`).
    #[arg(long, value_name = "N")]
    pub spheres: Option<usize>,
    /// `quick` (reduced stiffness, minutes) or `paper` (E 5 GPa, dt 1e-6 s, 60 s).
    #[arg(long, value_parser = preset_parser())]
    pub preset: Option<Preset>,
    /// Write the settled bed (the whole engine state before rotation, JSON)
    /// to this file, to start other runs from the same bed with `--bed`.
    #[arg(long, value_name = "FILE")]
    pub save_bed: Option<PathBuf>,
    /// Start from a settled bed written by `--save-bed` instead of filling:
    /// same tablets and pan; the config's stiffness (ramped up in steps of
    /// 10 when stiffer), time step, speed, friction and tangential law.
    #[arg(long, value_name = "FILE")]
    pub bed: Option<PathBuf>,
    /// Wall seconds between checkpoints (`pancoat resume DIR` continues a
    /// killed run from the last one); 0: at every output interval.
    #[arg(long, value_name = "SECONDS", default_value_t = DEFAULT_CHECKPOINT_EVERY_S)]
    pub checkpoint_every: f64,
    /// Overwrite the outputs of an earlier run in the output folder.
    #[arg(long)]
    pub force: bool,
    /// No progress bar.
    #[arg(long)]
    pub quiet: bool,
}

/// Runs `pancoat simulate`.
pub fn run(args: SimulateArgs) -> anyhow::Result<()> {
    let overrides = StudyOverrides {
        preset: args.preset,
        tablet_count: args.tablets,
        duration_s: args.duration,
        shape: args.shape,
        seed: args.seed,
        replicas: None,
        spheres: args.spheres,
    };
    let study = Study::load(args.config.as_deref(), &overrides)?;
    claim_output_folder(&args.out, &SIMULATE_OUTPUTS, args.force)?;
    let options = DemOptions {
        bed: BedFiles {
            load: args.bed,
            save: args.save_bed,
        },
        checkpoint_every_s: Some(checkpoint_interval(args.checkpoint_every)?),
    };
    study.simulate(&args.out, &options, &mut Terminal::new(args.quiet))?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn invalid_config_values_are_refused_before_any_work() {
        let out = std::env::temp_dir().join(format!("pancoat-simulate-bad-{}", std::process::id()));
        let args = SimulateArgs {
            config: None,
            out: out.clone(),
            tablets: Some(100_000),
            duration: Some(0.1),
            shape: None,
            seed: None,
            spheres: None,
            preset: None,
            save_bed: None,
            bed: None,
            checkpoint_every: 300.0,
            force: false,
            quiet: true,
        };
        let error = run(args).expect_err("too many tablets");
        assert!(error.to_string().contains("tablets.count"), "{error}");
        assert!(!out.exists());
    }
}
