//! `pancoat sweep TRAJECTORY --spray-angle 20:70:5`: coats one trajectory at
//! many spray angles in one pass and finds the angle at which the cap-to-band
//! thickness ratio crosses 1 (the study's open question of an "optimum spray
//! angle", Section 4.2), with its statistical uncertainty.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use anyhow::{bail, Context};
use clap::Args;
use pancoat_coating::{SetupResult, SpraySetup};
use pancoat_geometry::io::write_atomically;
use serde::Serialize;

use super::coat::{coat_frames, FrameSource};
use super::trajectory::ImportArgs;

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
    #[command(flatten)]
    import: ImportArgs,
}

/// One angle of the sweep.
#[derive(Debug, Clone, Serialize)]
pub struct SweepPoint {
    /// Spray angle theta, degrees.
    pub spray_angle_deg: f64,
    /// mu_c / mu_b of the average tablet (Eqs. 19-21).
    pub thickness_ratio: f64,
    /// Standard error of the ratio from batch means over blocks of frames.
    pub thickness_ratio_stderr: f64,
    /// Normalised sample ratio of the cylinder rays (Eq. 7).
    pub normalised_sample_ratio_cylinder: f64,
    /// Cap-to-band RSD (Eq. 12).
    pub rsd_cap_band: f64,
}

/// Where the ratio crosses 1.
#[derive(Debug, Clone, Serialize)]
pub struct Crossing {
    /// Interpolated angle, degrees.
    pub spray_angle_deg: f64,
    /// Its standard uncertainty, degrees (from the two ratios' standard errors).
    pub uncertainty_deg: f64,
}

/// The sweep's result for the trajectory's main shape.
#[derive(Debug, Clone, Serialize)]
pub struct SweepResult {
    /// The shape.
    pub shape: String,
    /// beta of the shape.
    pub cap_band_area_ratio: f64,
    /// Frames coated.
    pub frames: usize,
    /// Every angle.
    pub points: Vec<SweepPoint>,
    /// Every crossing of 1 (usually one), in angle order.
    pub crossings: Vec<Crossing>,
}

/// Parses `START:STOP:STEP` (inclusive of STOP within rounding) or a single
/// number, in degrees.
pub fn parse_angles(spec: &str) -> anyhow::Result<Vec<f64>> {
    let parts: Vec<&str> = spec.split(':').collect();
    let number = |s: &str| -> anyhow::Result<f64> {
        s.trim()
            .parse::<f64>()
            .with_context(|| format!("--spray-angle {spec}: `{s}` is not a number"))
    };
    let angles = match parts.as_slice() {
        [one] => vec![number(one)?],
        [start, stop, step] => {
            let (start, stop, step) = (number(start)?, number(stop)?, number(step)?);
            if step.is_nan() || step <= 0.0 || stop < start {
                bail!("--spray-angle {spec}: need START <= STOP and STEP > 0");
            }
            let count = ((stop - start) / step + 1e-9).floor() as usize + 1;
            if count > 200 {
                bail!("--spray-angle {spec}: {count} angles; at most 200 in one sweep");
            }
            (0..count).map(|k| start + k as f64 * step).collect()
        }
        _ => bail!("--spray-angle {spec}: expected START:STOP:STEP (degrees) or one angle"),
    };
    if let Some(bad) = angles.iter().find(|a| !(0.0..=90.0).contains(*a)) {
        bail!("--spray-angle {spec}: {bad} is out of range: allowed 0 to 90 degrees");
    }
    Ok(angles)
}

/// Linear interpolation of the crossings of `ratio = 1` between adjacent
/// angles, with the uncertainty propagated from the two standard errors.
pub fn crossings(points: &[SweepPoint]) -> Vec<Crossing> {
    points
        .windows(2)
        .filter_map(|w| {
            let (a, b) = (&w[0], &w[1]);
            let (da, db) = (a.thickness_ratio - 1.0, b.thickness_ratio - 1.0);
            // A crossing lies in (a, b]: a sign change, or b exactly at 1
            // (so a grid point at 1 is counted once, by the window it ends).
            let crosses = da * db < 0.0 || (db == 0.0 && da != 0.0);
            if !(da.is_finite() && db.is_finite() && crosses) {
                return None;
            }
            let t = da / (da - db);
            let span = b.spray_angle_deg - a.spray_angle_deg;
            let slope = (b.thickness_ratio - a.thickness_ratio) / span;
            let sigma = ((1.0 - t).powi(2) * a.thickness_ratio_stderr.powi(2)
                + t.powi(2) * b.thickness_ratio_stderr.powi(2))
            .sqrt();
            Some(Crossing {
                spray_angle_deg: a.spray_angle_deg + t * span,
                uncertainty_deg: sigma / slope.abs(),
            })
        })
        .collect()
}

fn point(result: &SetupResult, blocks: usize) -> SweepPoint {
    let s = &result.series;
    SweepPoint {
        spray_angle_deg: result.spray_angle_deg,
        thickness_ratio: result.main.thickness_ratio,
        thickness_ratio_stderr: pancoat_coating::analysis::block_ratio_stderr(
            &s.frame_cap_pixels,
            &s.frame_band_pixels,
            result.main.cap_band_area_ratio,
            blocks,
        ),
        normalised_sample_ratio_cylinder: result.main.normalised_sample_ratio_cylinder,
        rsd_cap_band: result.main.rsd_cap_band,
    }
}

/// Runs `pancoat sweep`.
pub fn run(args: SweepArgs) -> anyhow::Result<()> {
    let mut angles = Vec::new();
    for spec in &args.spray_angles {
        angles.extend(parse_angles(spec)?);
    }
    angles.sort_by(f64::total_cmp);
    angles.dedup();
    let setups: Vec<SpraySetup> = angles
        .iter()
        .map(|&a| SpraySetup {
            pixels_across: args.pixels,
            rays_per_frame: args.rays,
            ..SpraySetup::at_angle(a)
        })
        .collect();
    let mut source = FrameSource::open(&args.trajectory, &args.import)?;
    let coater = coat_frames(
        &mut source,
        &args.trajectory,
        setups,
        None,
        |_, _, _| Ok(()),
    )?;
    let count = coater.frames();
    let results = coater.results();
    let points: Vec<SweepPoint> = results
        .setups
        .iter()
        .map(|r| point(r, args.blocks))
        .collect();
    let first = &results.setups[0].main;
    let sweep = SweepResult {
        shape: first.shape.clone(),
        cap_band_area_ratio: first.cap_band_area_ratio,
        frames: count,
        crossings: crossings(&points),
        points,
    };
    print!("{}", table(&sweep));
    if let Some(out) = &args.out {
        write_outputs(out, &sweep)?;
    }
    Ok(())
}

fn table(sweep: &SweepResult) -> String {
    let mut text = format!(
        "{} (beta {:.3}), {} frames\n theta_deg  mu_c/mu_b   stderr   m/beta(cyl)  rsd_eq12\n",
        sweep.shape, sweep.cap_band_area_ratio, sweep.frames
    );
    for p in &sweep.points {
        let _ = writeln!(
            text,
            "{:>10.1} {:>10.4} {:>8.4} {:>12.4} {:>9.4}",
            p.spray_angle_deg,
            p.thickness_ratio,
            p.thickness_ratio_stderr,
            p.normalised_sample_ratio_cylinder,
            p.rsd_cap_band
        );
    }
    if sweep.crossings.is_empty() {
        text.push_str("the thickness ratio does not cross 1 in this range of angles\n");
    }
    for c in &sweep.crossings {
        let _ = writeln!(
            text,
            "cap and band coat equally (ratio 1) at {:.1} +- {:.1} deg",
            c.spray_angle_deg, c.uncertainty_deg
        );
    }
    text
}

fn write_outputs(out: &Path, sweep: &SweepResult) -> anyhow::Result<()> {
    std::fs::create_dir_all(out).with_context(|| format!("cannot create {}", out.display()))?;
    write_atomically(
        &out.join("sweep.json"),
        serde_json::to_string_pretty(sweep)?.as_bytes(),
    )?;
    let mut csv = String::from("spray_angle_deg,thickness_ratio,thickness_ratio_stderr,normalised_sample_ratio_cylinder,rsd_cap_band\n");
    for p in &sweep.points {
        let _ = writeln!(
            csv,
            "{},{},{},{},{}",
            p.spray_angle_deg,
            p.thickness_ratio,
            p.thickness_ratio_stderr,
            p.normalised_sample_ratio_cylinder,
            p.rsd_cap_band
        );
    }
    write_atomically(&out.join("sweep.csv"), csv.as_bytes())?;
    eprintln!("wrote {} and sweep.csv", out.join("sweep.json").display());
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn at(angle: f64, ratio: f64, stderr: f64) -> SweepPoint {
        SweepPoint {
            spray_angle_deg: angle,
            thickness_ratio: ratio,
            thickness_ratio_stderr: stderr,
            normalised_sample_ratio_cylinder: ratio,
            rsd_cap_band: 0.0,
        }
    }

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

    #[test]
    fn crossing_of_a_linear_ratio_is_found_with_propagated_uncertainty() {
        // ratio = 0.8 + 0.005 (theta - 20): crosses 1 at 60 degrees.
        let points: Vec<SweepPoint> = (0..11)
            .map(|k| 20.0 + 5.0 * k as f64)
            .map(|a| at(a, 0.8 + 0.005 * (a - 20.0), 0.01))
            .collect();
        let found = crossings(&points);
        assert_eq!(found.len(), 1);
        assert!((found[0].spray_angle_deg - 60.0).abs() < 1e-9);
        // At a grid point the uncertainty is one standard error over the slope.
        assert!((found[0].uncertainty_deg - 0.01 / 0.005).abs() < 1e-9);
        assert!(crossings(&points[..3]).is_empty());
    }
}
