//! `pancoat sweep`: one trajectory coated at many spray angles in one pass,
//! and the angle at which the cap-to-band thickness ratio crosses 1 (the
//! study's open question of an "optimum spray angle", Section 4.2), with its
//! statistical uncertainty.

use std::fmt::Write as _;
use std::path::Path;

use anyhow::Context;
use pancoat_coating::analysis::replicas::combine;
use pancoat_coating::analysis::{block_ratio_stderr, unit_crossings, RatioPoint};
use pancoat_coating::{SetupResult, SpraySetup};
use pancoat_geometry::io::write_atomically;

use super::coat::{coat_frames, FrameSource};
use crate::progress::Progress;
pub use crate::results::sweep::{Crossing, SweepPoint, SweepResult};

/// How to sweep.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepOptions {
    /// Spray angles, degrees, in increasing order.
    pub spray_angles_deg: Vec<f64>,
    /// Pixels across the zone's major axis.
    pub pixels_across: u32,
    /// Rays per frame of each type.
    pub rays_per_frame: u32,
    /// Blocks of frames for the standard error of each ratio (batch means).
    pub blocks: usize,
    /// The set-up each angle is sprayed with (its angle, pixels and rays
    /// replaced): guns, pattern, zone, nozzle.
    pub template: SpraySetup,
}

/// Sweeps of independent replicas (the same angles) taken together: at
/// every angle the mean ratio with its combined standard error
/// ([`pancoat_coating::analysis::replicas::combine`]), the other quantities their
/// means; the crossings are those of the mean ratio, and each replica's
/// own are kept.
pub fn combine_sweeps(sweeps: &[SweepResult]) -> anyhow::Result<SweepResult> {
    let first = sweeps.first().context("no sweeps to combine")?;
    if sweeps.len() == 1 {
        return Ok(first.clone());
    }
    let angles: Vec<f64> = first.points.iter().map(|p| p.spray_angle_deg).collect();
    for s in sweeps {
        let theirs: Vec<f64> = s.points.iter().map(|p| p.spray_angle_deg).collect();
        anyhow::ensure!(
            theirs == angles,
            "the replicas were swept at different angles"
        );
    }
    let mean = |values: Vec<f64>| -> f64 {
        let finite: Vec<f64> = values.into_iter().filter(|v| v.is_finite()).collect();
        if finite.is_empty() {
            f64::NAN
        } else {
            finite.iter().sum::<f64>() / finite.len() as f64
        }
    };
    let points: Vec<SweepPoint> = (0..angles.len())
        .map(|k| {
            let at = |f: fn(&SweepPoint) -> f64| -> Vec<f64> {
                sweeps.iter().map(|s| f(&s.points[k])).collect()
            };
            let ratios = at(|p| p.thickness_ratio);
            let stat = combine(&ratios, &at(|p| p.thickness_ratio_stderr));
            let behind: Vec<f64> = sweeps
                .iter()
                .filter_map(|s| s.points[k].fraction_of_zone_behind_nozzle_plane)
                .collect();
            SweepPoint {
                spray_angle_deg: angles[k],
                thickness_ratio: stat.mean,
                thickness_ratio_stderr: stat.stderr,
                normalised_sample_ratio_cylinder: mean(at(|p| p.normalised_sample_ratio_cylinder)),
                normalised_sample_ratio_cone: mean(at(|p| p.normalised_sample_ratio_cone)),
                fraction_of_zone_behind_nozzle_plane: (!behind.is_empty()).then(|| mean(behind)),
                rsd_cap_band: mean(at(|p| p.rsd_cap_band)),
                inter_tablet_cov: mean(at(|p| p.inter_tablet_cov)),
                thickness_ratio_between_replica_stderr: Some(stat.between_replica_stderr),
                thickness_ratio_replicas: ratios,
            }
        })
        .collect();
    Ok(SweepResult {
        shape: first.shape.clone(),
        cap_band_area_ratio: first.cap_band_area_ratio,
        frames: sweeps.iter().map(|s| s.frames).sum(),
        crossings: crossings(&points),
        points,
        replicas: sweeps.len(),
        replica_crossings: sweeps.iter().map(|s| s.crossings.clone()).collect(),
    })
}

/// Coats every frame of `source` (named `trajectory` in errors) at each
/// angle of `options` and finds where the thickness ratio crosses 1.
pub fn sweep(
    source: &mut FrameSource,
    trajectory: &Path,
    options: &SweepOptions,
    progress: &mut dyn Progress,
) -> anyhow::Result<SweepResult> {
    let setups: Vec<SpraySetup> = options
        .spray_angles_deg
        .iter()
        .map(|&a| SpraySetup {
            spray_angle_deg: a,
            pixels_across: options.pixels_across,
            rays_per_frame: options.rays_per_frame,
            ..options.template.clone()
        })
        .collect();
    let coater = coat_frames(
        source,
        trajectory,
        setups,
        None,
        pancoat_coating::TabletMaps::Auto,
        progress,
        |_, _, _| Ok(()),
    )?;
    let count = coater.frames();
    let results = coater.results();
    let points: Vec<SweepPoint> = results
        .setups
        .iter()
        .map(|r| point(r, options.blocks))
        .collect();
    let first = &results
        .setups
        .first()
        .context("a sweep needs at least one spray angle")?
        .main;
    Ok(SweepResult {
        shape: first.shape.clone(),
        cap_band_area_ratio: first.cap_band_area_ratio,
        frames: count,
        crossings: crossings(&points),
        points,
        replicas: 1,
        replica_crossings: Vec::new(),
    })
}

/// The crossings of ratio 1 between adjacent angles (see
/// [`unit_crossings`]).
pub fn crossings(points: &[SweepPoint]) -> Vec<Crossing> {
    let ratios: Vec<RatioPoint> = points
        .iter()
        .map(|p| RatioPoint {
            x: p.spray_angle_deg,
            ratio: p.thickness_ratio,
            stderr: p.thickness_ratio_stderr,
        })
        .collect();
    unit_crossings(&ratios)
        .into_iter()
        .map(|c| Crossing {
            spray_angle_deg: c.x,
            uncertainty_deg: c.x_stderr,
        })
        .collect()
}

fn point(result: &SetupResult, blocks: usize) -> SweepPoint {
    let s = &result.series;
    SweepPoint {
        spray_angle_deg: result.spray_angle_deg,
        thickness_ratio: result.main.thickness_ratio,
        thickness_ratio_stderr: block_ratio_stderr(
            &s.frame_cap_pixels,
            &s.frame_band_pixels,
            result.main.cap_band_area_ratio,
            blocks,
        ),
        normalised_sample_ratio_cylinder: result.main.normalised_sample_ratio_cylinder,
        normalised_sample_ratio_cone: result.main.normalised_sample_ratio_cone,
        fraction_of_zone_behind_nozzle_plane: result
            .nozzle_clearance
            .fraction_of_zone_behind_nozzle_plane,
        rsd_cap_band: result.main.rsd_cap_band,
        inter_tablet_cov: result.main.inter_tablet_cov,
        thickness_ratio_replicas: Vec::new(),
        thickness_ratio_between_replica_stderr: None,
    }
}

/// The sweep as a table for the terminal.
pub fn table(sweep: &SweepResult) -> String {
    let replicas = if sweep.replicas > 1 {
        format!(
            " over {} replicas (their mean; stderr combines their scatter and batch means)",
            sweep.replicas
        )
    } else {
        String::new()
    };
    let mut text = format!(
        "{} (beta {:.3}), {} frames{replicas}\n theta_deg  mu_c/mu_b   stderr   m/beta(cyl)  rsd_eq12\n",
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
    for (k, own) in sweep.replica_crossings.iter().enumerate() {
        let each: Vec<String> = own
            .iter()
            .map(|c| format!("{:.1} +- {:.1}", c.spray_angle_deg, c.uncertainty_deg))
            .collect();
        let _ = writeln!(
            text,
            "  replica {}: {}",
            k + 1,
            if each.is_empty() {
                "no crossing".to_string()
            } else {
                each.join(", ")
            }
        );
    }
    text
}

/// Writes `sweep.json` and `sweep.csv` into `out`.
pub fn write_sweep(
    out: &Path,
    sweep: &SweepResult,
    progress: &mut dyn Progress,
) -> anyhow::Result<()> {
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
    progress.note(&format!(
        "wrote {} and sweep.csv",
        out.join("sweep.json").display()
    ));
    Ok(())
}
