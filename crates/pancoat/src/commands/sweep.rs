//! `pancoat sweep TRAJECTORY --spray-angle 20:70:5`: coats one trajectory at
//! many spray angles in one pass and finds the angle at which the
//! cap-to-band thickness ratio crosses 1 (see [`pancoat::study::sweep`]).

use std::path::PathBuf;

use clap::Args;
use pancoat::study::outputs::{claim_output_folder, SWEEP_OUTPUTS};
use pancoat::study::sweep::{sweep, table, write_sweep, SweepOptions};
use pancoat::study::FrameSource;

use crate::cli::import::ImportArgs;
use crate::cli::parse_angles;
use crate::cli::terminal::Terminal;

/// Arguments of `pancoat sweep`.
#[derive(Debug, Args)]
pub struct SweepArgs {
    /// The trajectory (`.pctraj`, CSV or LIGGGHTS/LAMMPS dump).
    trajectory: PathBuf,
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
    let mut progress = Terminal::new(false);
    let mut source = FrameSource::open(&args.trajectory, &args.import.options()?, &mut progress)?;
    let result = sweep(&mut source, &args.trajectory, &options, &mut progress)?;
    print!("{}", table(&result));
    if let Some(out) = &args.out {
        write_sweep(out, &result, &mut progress)?;
    }
    Ok(())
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
