//! `pancoat design`: the best spray angle across pan speed, fill, tablet
//! shape and friction (the study's further work, Section 5: "the combined
//! effects of spray angle and other process conditions").
//!
//! Each point of the grid is the study's config with its speed, tablet
//! count, shape and friction replaced; it gets its own folder under
//! `points/`, where the DEM runs (with checkpoints) and its trajectory is
//! coated at every spray angle in one pass, as [`super::sweep`] does. A point
//! whose `point.json` is there (for the same config) is read back, a point
//! whose DEM stopped is resumed from its checkpoint, so a design killed half
//! way goes on where it stopped. Per point: where the cap-to-band thickness
//! ratio crosses 1 (the angle at which caps and bands coat equally) with its
//! standard uncertainty, the inter-tablet CoV there, and the Froude number
//! `omega^2 R / g`.

use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::Context;
use pancoat_coating::SpraySetup;
use pancoat_geometry::io::write_atomically;

use super::checkpoint::{Checkpoint, PipelineStage, CHECKPOINT_FILE};
use super::sweep::{combine_sweeps, sweep, SweepOptions, SweepResult};
use super::{resume, DemOptions, FrameSource, Study};
pub use crate::config::DesignConfig;
use crate::config::StudyConfig;
use crate::progress::Progress;
pub use crate::results::design::{DesignPoint, DesignResults, PointSpec};

impl DesignConfig {
    /// Every point, shape by shape, then friction, fill and speed.
    pub fn points(&self) -> Vec<PointSpec> {
        let frictions: Vec<Option<f64>> = if self.frictions.is_empty() {
            vec![None]
        } else {
            self.frictions.iter().map(|&f| Some(f)).collect()
        };
        let mut points = Vec::new();
        for &shape in &self.shapes {
            for &friction in &frictions {
                for &tablet_count in &self.tablet_counts {
                    for &speed_rpm in &self.speeds_rpm {
                        points.push(PointSpec {
                            shape,
                            speed_rpm,
                            tablet_count,
                            friction,
                        });
                    }
                }
            }
        }
        points
    }

    /// Checks the grid; errors name the key.
    pub fn validate(&self) -> anyhow::Result<()> {
        let nonempty = |key: &str, len: usize| {
            anyhow::ensure!(len > 0, "`design.{key}` is empty: give at least one value");
            Ok(())
        };
        nonempty("speeds_rpm", self.speeds_rpm.len())?;
        nonempty("tablet_counts", self.tablet_counts.len())?;
        nonempty("shapes", self.shapes.len())?;
        anyhow::ensure!(
            self.spray_angles_deg.len() >= 2,
            "`design.spray_angles_deg` needs at least two angles to find where the ratio crosses 1"
        );
        anyhow::ensure!(
            self.spray_angles_deg.windows(2).all(|w| w[0] < w[1]),
            "`design.spray_angles_deg` must increase"
        );
        anyhow::ensure!(
            self.blocks >= 2,
            "`design.blocks` = {} is out of range: allowed 2 or more",
            self.blocks
        );
        Ok(())
    }
}

/// Runs (or goes on with) every point of `grid` on `base` in `out`, with
/// DEM checkpoints every `checkpoint_every_s`; writes `results.json` and
/// `design.csv` (the page: [`crate::report::design::design_html`]).
pub fn design(
    base: &StudyConfig,
    grid: &DesignConfig,
    out: &Path,
    checkpoint_every_s: Option<f64>,
    progress: &mut dyn Progress,
) -> anyhow::Result<DesignResults> {
    grid.validate()?;
    let specs = grid.points();
    // Every point's config is checked before any work.
    let studies = specs
        .iter()
        .map(|spec| {
            Study::try_from(spec.config(base))
                .with_context(|| format!("design point {}", spec.label()))
        })
        .collect::<anyhow::Result<Vec<_>>>()?;
    std::fs::create_dir_all(out.join("points"))
        .with_context(|| format!("cannot create {}", out.join("points").display()))?;
    let mut points = Vec::with_capacity(specs.len());
    for (k, (spec, study)) in specs.iter().zip(&studies).enumerate() {
        progress.note(&format!(
            "design point {} of {}: {}",
            k + 1,
            specs.len(),
            spec.label()
        ));
        let point = run_point(spec, study, grid, out, checkpoint_every_s, progress)?;
        points.push(point);
    }
    let results = DesignResults {
        pancoat_version: env!("CARGO_PKG_VERSION").to_string(),
        config_hash: base.hash(),
        design: grid.clone(),
        points,
    };
    write_atomically(
        &out.join("results.json"),
        serde_json::to_string_pretty(&results)?.as_bytes(),
    )?;
    write_atomically(&out.join("design.csv"), csv(&results).as_bytes())?;
    Ok(results)
}

/// One point: read back, resumed, or run; then swept.
fn run_point(
    spec: &PointSpec,
    study: &Study,
    grid: &DesignConfig,
    out: &Path,
    checkpoint_every_s: Option<f64>,
    progress: &mut dyn Progress,
) -> anyhow::Result<DesignPoint> {
    let dir = out.join("points").join(spec.label());
    let hash = study.config().hash();
    if let Some(done) = read_point(&dir, &hash) {
        progress.note(&format!("{}: done before, read back", spec.label()));
        return Ok(done);
    }
    let started = Instant::now();
    let replicas = study.config().replicas;
    let mut trajectories = Vec::with_capacity(replicas);
    for k in 0..replicas {
        if replicas == 1 {
            trajectories.push(dem_for_point(
                study,
                &dir,
                &hash,
                checkpoint_every_s,
                progress,
            )?);
            continue;
        }
        let replica = Study::try_from(study.config().replica(k))?;
        let replica_dir = dir.join(super::replicas::replica_folder(k));
        progress.note(&format!(
            "{}: replica {} of {replicas} (seed {})",
            spec.label(),
            k + 1,
            replica.config().seed
        ));
        let replica_hash = replica.config().hash();
        trajectories.push(dem_for_point(
            &replica,
            &replica_dir,
            &replica_hash,
            checkpoint_every_s,
            progress,
        )?);
    }
    let dem_s = started.elapsed().as_secs_f64();
    let started = Instant::now();
    let options = SweepOptions {
        spray_angles_deg: grid.spray_angles_deg.clone(),
        pixels_across: grid.pixels_across,
        rays_per_frame: grid.rays_per_frame,
        blocks: grid.blocks,
        template: study
            .config()
            .spray
            .first()
            .cloned()
            .unwrap_or_else(SpraySetup::default),
    };
    let mut sweeps = Vec::with_capacity(trajectories.len());
    for trajectory in &trajectories {
        let mut source = FrameSource::native(trajectory)?;
        sweeps.push(sweep(&mut source, trajectory, &options, progress)?);
    }
    let swept = combine_sweeps(&sweeps)?;
    let pan = study.pan_record();
    let best = swept.crossings.first();
    let point = DesignPoint {
        spec: *spec,
        label: spec.label(),
        config_hash: hash,
        froude_number: crate::regime::froude_number(&pan),
        best_angle_deg: best.map(|c| c.spray_angle_deg),
        best_angle_uncertainty_deg: best.map(|c| c.uncertainty_deg),
        inter_tablet_cov_at_best: best.and_then(|c| cov_at(&swept, c.spray_angle_deg)),
        sweep: swept,
        wall_s: [dem_s, started.elapsed().as_secs_f64()],
    };
    write_atomically(
        &dir.join("point.json"),
        serde_json::to_string_pretty(&point)?.as_bytes(),
    )?;
    Ok(point)
}

/// A point finished before for the same config.
fn read_point(dir: &Path, hash: &str) -> Option<DesignPoint> {
    let text = std::fs::read(dir.join("point.json")).ok()?;
    let point: DesignPoint = serde_json::from_slice(&text).ok()?;
    (point.config_hash == hash).then_some(DesignPoint {
        wall_s: [0.0, 0.0],
        ..point
    })
}

/// The point's trajectory: there already (its DEM finished), continued from
/// its checkpoint, or run afresh.
fn dem_for_point(
    study: &Study,
    dir: &Path,
    hash: &str,
    checkpoint_every_s: Option<f64>,
    progress: &mut dyn Progress,
) -> anyhow::Result<PathBuf> {
    let trajectory = dir.join("trajectory.pctraj");
    if dir.join(CHECKPOINT_FILE).exists() {
        match Checkpoint::load(dir) {
            Ok(saved)
                if saved.config.hash() == hash
                    && saved.stage == PipelineStage::Finished
                    && trajectory.exists() =>
            {
                return Ok(trajectory);
            }
            Ok(saved) if saved.config.hash() == hash && saved.stage != PipelineStage::Finished => {
                progress.note(&format!("continuing the DEM in {}", dir.display()));
                resume(dir, checkpoint_every_s, progress)?;
                return Ok(trajectory);
            }
            _ => {}
        }
    }
    super::outputs::claim_output_folder(dir, &super::outputs::SIMULATE_OUTPUTS, true)?;
    let options = DemOptions {
        bed: Default::default(),
        checkpoint_every_s,
    };
    Ok(study.simulate(dir, &options, progress)?.trajectory)
}

/// The inter-tablet CoV at `angle` by linear interpolation between the
/// sweep's angles.
fn cov_at(sweep: &SweepResult, angle: f64) -> Option<f64> {
    let points = &sweep.points;
    let k = points
        .windows(2)
        .position(|w| w[0].spray_angle_deg <= angle && angle <= w[1].spray_angle_deg)?;
    let (a, b) = (&points[k], &points[k + 1]);
    let span = b.spray_angle_deg - a.spray_angle_deg;
    let f = if span > 0.0 {
        (angle - a.spray_angle_deg) / span
    } else {
        0.0
    };
    Some(a.inter_tablet_cov + f * (b.inter_tablet_cov - a.inter_tablet_cov))
}

fn csv(results: &DesignResults) -> String {
    let mut text = String::from(
        "shape,speed_rpm,tablet_count,friction,froude_number,best_angle_deg,best_angle_uncertainty_deg,inter_tablet_cov_at_best,crossings\n",
    );
    let number = |v: Option<f64>| v.map_or(String::new(), |v| v.to_string());
    for p in &results.points {
        text.push_str(&format!(
            "{},{},{},{},{},{},{},{},{}\n",
            p.spec.shape.as_str(),
            p.spec.speed_rpm,
            p.spec.tablet_count,
            number(p.spec.friction),
            p.froude_number,
            number(p.best_angle_deg),
            number(p.best_angle_uncertainty_deg),
            number(p.inter_tablet_cov_at_best),
            p.sweep.crossings.len()
        ));
    }
    text
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_default_grid_is_three_speeds_two_fills_four_shapes() {
        let grid = DesignConfig::default();
        let points = grid.points();
        assert_eq!(points.len(), 3 * 2 * 4);
        let labels: std::collections::BTreeSet<String> = points.iter().map(|p| p.label()).collect();
        assert_eq!(labels.len(), points.len(), "labels must be unique");
        assert!(labels.contains("flat-20rpm-1000"));
        grid.validate().expect("valid");
    }

    #[test]
    fn bad_grids_are_refused_by_key() {
        let empty = DesignConfig {
            speeds_rpm: Vec::new(),
            ..DesignConfig::default()
        };
        assert!(empty
            .validate()
            .expect_err("empty")
            .to_string()
            .contains("design.speeds_rpm"));
        let one_angle = DesignConfig {
            spray_angles_deg: vec![45.0],
            ..DesignConfig::default()
        };
        assert!(one_angle
            .validate()
            .expect_err("one angle")
            .to_string()
            .contains("at least two"));
    }
}
