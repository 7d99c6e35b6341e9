//! `pancoat sweep TRAJECTORY --spray-angle 20:70:5`: coats one trajectory at
//! many spray angles in one pass and finds the angle at which the
//! cap-to-band thickness ratio crosses 1 (see [`pancoat::study::sweep`]);
//! several trajectories (or a run folder of replicas) are replicas, taken
//! together.

use std::path::PathBuf;

use anyhow::bail;
use clap::Args;
use pancoat::config::MAX_REPLICAS;
use pancoat::study::outputs::{claim_output_folder, SWEEP_OUTPUTS};
use pancoat::study::replicas::replica_folder;
use pancoat::study::sweep::{combine_sweeps, sweep, table, write_sweep, SweepOptions};
use pancoat::study::FrameSource;

use crate::cli::import::ImportArgs;
use crate::cli::parse_angles;
use crate::cli::terminal::Terminal;
use pancoat::progress::Progress;

/// Arguments of `pancoat sweep`.
#[derive(Debug, Args)]
pub struct SweepArgs {
    /// The trajectory (`.pctraj`, CSV or LIGGGHTS/LAMMPS dump); several
    /// trajectories are independent replicas, swept alike and taken
    /// together; a `pancoat run` folder stands for its trajectory, or for
    /// its replicas' (`replica-K/trajectory.pctraj`).
    #[arg(required = true, value_name = "TRAJECTORY")]
    trajectories: Vec<PathBuf>,
    /// Take the first N replicas of a run folder (default: all); with
    /// trajectories given one by one, the number given must be N.
    #[arg(long, value_name = "N")]
    replicas: Option<usize>,
    /// Spray angles: `START:STOP:STEP` in degrees (e.g. `20:70:5`), or a
    /// single angle; repeat the flag to add more.
    #[arg(long = "spray-angle", value_name = "START:STOP:STEP", required = true)]
    spray_angles: Vec<String>,
    /// Output folder for `sweep.json` and `sweep.csv` (default: print only).
    #[arg(long)]
    out: Option<PathBuf>,
    /// Pixels across the zone's major axis (default 400: the ratio needs
    /// fewer pixels than the per-triangle map).
    #[arg(long, default_value_t = 400)]
    pixels: u32,
    /// Rays per frame of each type (default 6, as the study).
    #[arg(long, default_value_t = 6)]
    rays: u32,
    /// Blocks of frames for the standard error of each ratio (batch means).
    #[arg(long, default_value_t = 8)]
    blocks: usize,
    /// Overwrite an earlier sweep's `sweep.json` and `sweep.csv`.
    #[arg(long)]
    force: bool,
    #[command(flatten)]
    import: ImportArgs,
}

/// Runs `pancoat sweep`.
pub fn run(args: SweepArgs) -> anyhow::Result<()> {
    let mut angles = Vec::new();
    for spec in &args.spray_angles {
        angles.extend(parse_angles(spec)?);
    }
    angles.sort_by(f64::total_cmp);
    angles.dedup();
    let options = SweepOptions {
        spray_angles_deg: angles,
        pixels_across: args.pixels,
        rays_per_frame: args.rays,
        blocks: args.blocks,
        template: pancoat_coating::SpraySetup::default(),
    };
    if let Some(out) = &args.out {
        claim_output_folder(out, &SWEEP_OUTPUTS, args.force)?;
    }
    let trajectories = replica_trajectories(&args.trajectories, args.replicas)?;
    let mut progress = Terminal::new(false);
    let import = args.import.options()?;
    let mut sweeps = Vec::with_capacity(trajectories.len());
    for trajectory in &trajectories {
        if trajectories.len() > 1 {
            progress.note(&format!(
                "replica {} of {}: {}",
                sweeps.len() + 1,
                trajectories.len(),
                trajectory.display()
            ));
        }
        let mut source = FrameSource::open(trajectory, &import, &mut progress)?;
        sweeps.push(sweep(&mut source, trajectory, &options, &mut progress)?);
    }
    let result = combine_sweeps(&sweeps)?;
    print!("{}", table(&result));
    if let Some(out) = &args.out {
        write_sweep(out, &result, &mut progress)?;
    }
    Ok(())
}

/// The trajectories to sweep: the files given, a run folder's trajectory,
/// or its replicas' (the first `replicas` of them).
fn replica_trajectories(
    given: &[PathBuf],
    replicas: Option<usize>,
) -> anyhow::Result<Vec<PathBuf>> {
    if replicas == Some(0) {
        bail!("--replicas 0: give at least one");
    }
    let mut found = Vec::new();
    for path in given {
        if !path.is_dir() {
            found.push(path.clone());
            continue;
        }
        let mut own: Vec<PathBuf> = (0..MAX_REPLICAS)
            .map(|k| path.join(replica_folder(k)).join("trajectory.pctraj"))
            .take_while(|p| p.exists())
            .collect();
        if own.is_empty() {
            let single = path.join("trajectory.pctraj");
            if !single.exists() {
                bail!(
                    "{} is a folder without a trajectory.pctraj or replica-1/trajectory.pctraj: give the trajectory file",
                    path.display()
                );
            }
            own.push(single);
        }
        if let Some(n) = replicas {
            if own.len() < n {
                bail!(
                    "{} holds {} replica trajectories, fewer than --replicas {n}",
                    path.display(),
                    own.len()
                );
            }
            own.truncate(n);
        }
        found.extend(own);
    }
    if let Some(n) = replicas {
        if found.len() != n && given.iter().all(|p| !p.is_dir()) {
            bail!(
                "--replicas {n}, but {} trajectories were given: each trajectory is one replica",
                found.len()
            );
        }
    }
    Ok(found)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn angle_ranges_parse_inclusively_and_bad_ones_are_refused() {
        assert_eq!(parse_angles("20:70:5").expect("valid").len(), 11);
        assert_eq!(parse_angles("45").expect("valid"), vec![45.0]);
        assert!(parse_angles("70:20:5").is_err());
        assert!(parse_angles("20:100:10").is_err());
        assert!(parse_angles("a:b:c")
            .expect_err("not numbers")
            .to_string()
            .contains("not a number"));
    }
}
