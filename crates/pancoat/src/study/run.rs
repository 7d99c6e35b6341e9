//! The whole study, `pancoat run`: simulate (unless a trajectory is
//! reused), coat with every spray set-up and the cheap extra set-ups of the
//! ray-count study (Fig. A1), analyse, and write `coating.json`,
//! `results.json` ([`RunResults`]) and `report.html`.

use std::fmt::Write as _;
use std::path::Path;
use std::time::Instant;

use anyhow::Context;
use pancoat_coating::analysis::{fit_power_law, PowerLaw};
use pancoat_coating::{CoatingResults, SpraySetup};

use super::checkpoint::{Checkpointer, DemState, Job, PipelineStage};
use super::coat::{coat_frames, write_coating_files, FrameSource};
use super::simulate::{dem_note, run_dem, DemOptions};
use super::Study;
use crate::progress::Progress;
use crate::report::{write_report, BedSnapshot, PanSection, ReportInput};
use crate::results::{
    write_results_json, Provenance, RayCountPoint, RunResults, ShapeRow, StageTimes, Stopwatch,
    TimedStage,
};

/// `provenance.dem_engine` of a run whose DEM was pancoat's own.
pub const BUILTIN_ENGINE: &str = "builtin";

/// Rays per frame of the Fig. A1 study (on cheap extra set-ups).
const RAY_STUDY_COUNTS: [u32; 5] = [6, 20, 60, 200, 600];

/// Pixels across of the ray-study set-ups (their image is not used).
const RAY_STUDY_PIXELS: u32 = 40;

/// The inter-tablet CoV is fitted from this rotating time on, s (Fig. 8).
const COV_FIT_FROM_S: f64 = 1.0;

/// How to run a study.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct RunOptions {
    /// Coat `out/trajectory.pctraj` when it exists instead of simulating.
    pub reuse_trajectory: bool,
    /// The engine that made a reused trajectory, in words (`results.json`
    /// `provenance.dem_engine`; `None`: "reused").
    pub dem_engine: Option<String>,
    /// The DEM's bed files and checkpoints.
    pub dem: DemOptions,
}

/// One run of `study` into `out` (a study of one replica): DEM (unless
/// `options.reuse_trajectory` finds a trajectory there), coating,
/// `coating.json`, `results.json`, `report.html`, with a checkpoint at the
/// start, when one is due, and at the end of each stage.
pub(crate) fn run_one(
    study: &Study,
    out: &Path,
    options: &RunOptions,
    progress: &mut dyn Progress,
) -> anyhow::Result<RunOutcome> {
    std::fs::create_dir_all(out)
        .with_context(|| format!("cannot create the output folder {}", out.display()))?;
    let job = Job::Run {
        bed: options.dem.bed.clone(),
    };
    let mut checkpoints =
        Checkpointer::new(out, study.config(), job, options.dem.checkpoint_every_s);
    let existing = out.join("trajectory.pctraj");
    let start = if options.reuse_trajectory && existing.exists() {
        progress.warn(&format!("reusing {}", existing.display()));
        RunStart::Reuse(options.dem_engine.clone())
    } else {
        checkpoints.save(PipelineStage::Dem, None)?;
        RunStart::Dem(None)
    };
    continue_run(study, out, start, &mut checkpoints, progress)
}

/// Where a run starts or continues.
#[derive(Debug)]
pub(crate) enum RunStart {
    /// The DEM, from the start or from a checkpoint's state.
    Dem(Option<Box<DemState>>),
    /// The coating of the trajectory a finished DEM wrote.
    Coating,
    /// The coating of a trajectory the user asked to reuse (made by the
    /// engine named, when known).
    Reuse(Option<String>),
}

/// A finished run: its numbers, and the bed pictures its report drew.
#[derive(Debug, Clone)]
pub(crate) struct RunOutcome {
    /// The numbers of `results.json`.
    pub results: RunResults,
    /// The bed at a few times (Fig. 5).
    pub snapshots: Vec<BedSnapshot>,
}

/// The run of `study` into `out` from `start` on.
pub(crate) fn continue_run(
    study: &Study,
    out: &Path,
    start: RunStart,
    checkpoints: &mut Checkpointer,
    progress: &mut dyn Progress,
) -> anyhow::Result<RunOutcome> {
    let dem_engine = match &start {
        RunStart::Dem(_) | RunStart::Coating => BUILTIN_ENGINE.to_string(),
        RunStart::Reuse(engine) => engine.clone().unwrap_or_else(|| "reused trajectory".into()),
    };
    let dem_note = match start {
        RunStart::Dem(state) => {
            let watch = Stopwatch::start(TimedStage::Dem);
            let outcome = run_dem(study, out, state.map(|s| *s), checkpoints, progress)?;
            checkpoints.stage_wall_s.stop(watch);
            outcome.stiffness_note
        }
        RunStart::Coating => dem_note(study)?,
        RunStart::Reuse(_) => format!("trajectory reused ({dem_engine})"),
    };
    checkpoints.save(PipelineStage::Coating, None)?;
    let trajectory = out.join("trajectory.pctraj");
    let watch = Stopwatch::start(TimedStage::Coating);
    let tablet_maps = study.config().coating.tablet_maps;
    let coated = coat(&trajectory, study.spray_setups(), tablet_maps, progress)?;
    checkpoints.stage_wall_s.stop(watch);
    write_coating_files(
        out,
        &trajectory.display().to_string(),
        &coated.coating,
        progress,
    )?;
    checkpoints.save(PipelineStage::Report, None)?;
    let t = Instant::now();
    let results = RunResults {
        replicas: None,
        provenance: provenance(
            study,
            dem_note,
            dem_engine,
            &coated.coating,
            checkpoints.stage_wall_s.clone(),
        ),
        tablet: ShapeRow::of(study.tablet()),
        pan: study.pan_record(),
        inter_tablet_cov_fit: cov_fits(&coated.coating),
        coating: coated.coating,
        ray_study: coated.ray_study,
    };
    let section = PanSection::of(study.pan_mesh(), &results.pan);
    let input = ReportInput {
        results: &results,
        tablet: study.tablet(),
        snapshots: &coated.snapshots,
        pan: Some(&section),
        replicas: &[],
    };
    write_results_json(out, &results)?;
    write_report(out, &input)?;
    progress.note(&format!(
        "report written in {:.1} s",
        t.elapsed().as_secs_f64()
    ));
    checkpoints.save(PipelineStage::Finished, None)?;
    Ok(RunOutcome {
        results,
        snapshots: coated.snapshots,
    })
}

/// The run in a few lines for the terminal: each set-up's ratios and RSDs
/// (with replicas, each mean with its combined standard error and every
/// replica's ratio), then where the outputs are, after `wall_s` seconds.
pub fn summary(out: &Path, results: &RunResults, wall_s: f64) -> String {
    let mut text = String::new();
    for s in &results.coating.setups {
        let m = &s.main;
        let _ = writeln!(
            text,
            "spray {:>5.1} deg: thickness ratio {:.3} +- {:.3}, alpha {:.3}, normalised sample ratio {:.3} (cylinder) {:.3} (cone), \
             RSD {:.4} (Eq. 9) {:.4} (Eq. 12), inter-tablet CoV {:.3}",
            s.spray_angle_deg,
            m.thickness_ratio,
            s.uncertainty.thickness_ratio_stderr,
            m.projected_area_ratio,
            m.normalised_sample_ratio_cylinder,
            m.normalised_sample_ratio_cone,
            m.rsd_average_tablet,
            m.rsd_cap_band,
            m.inter_tablet_cov
        );
        if let Some(r) = &s.replicas {
            let each: Vec<String> = r
                .thickness_ratio
                .replicas
                .iter()
                .map(|v| format!("{v:.3}"))
                .collect();
            let _ = writeln!(
                text,
                "             {} replicas (seeds {:?}): thickness ratio {}; between-replica SE {:.3}, batch means alone {:.3}",
                r.count,
                r.seeds,
                each.join(", "),
                r.thickness_ratio.between_replica_stderr,
                r.thickness_ratio.within_replica_stderr
            );
        }
    }
    let trajectory = match &results.replicas {
        Some(_) => out.join("replica-*").join("trajectory.pctraj"),
        None => out.join("trajectory.pctraj"),
    };
    let _ = writeln!(
        text,
        "done in {:.0} s: {} (report), {} (numbers), {} (trajectory)",
        wall_s,
        out.join("report.html").display(),
        out.join("results.json").display(),
        trajectory.display()
    );
    text
}

/// The inter-tablet CoV fit of each set-up (over t >= 1 s).
pub fn cov_fits(coating: &CoatingResults) -> Vec<Option<PowerLaw>> {
    coating
        .setups
        .iter()
        .map(|s| {
            let points: Vec<(f64, f64)> = s
                .series
                .time_s
                .iter()
                .zip(&s.series.inter_tablet_cov)
                .filter(|(t, _)| **t >= COV_FIT_FROM_S)
                .map(|(t, c)| (*t, *c))
                .collect();
            fit_power_law(&points)
        })
        .collect()
}

/// What the coating pass produced.
struct Coated {
    /// The study's spray set-ups coated (without the ray-count study's).
    coating: CoatingResults,
    snapshots: Vec<BedSnapshot>,
    ray_study: Vec<RayCountPoint>,
}

/// The cheap extra set-ups of the ray-count study, one per (angle, count).
fn ray_study_setups(setups: &[SpraySetup]) -> Vec<SpraySetup> {
    setups
        .iter()
        .flat_map(|s| {
            RAY_STUDY_COUNTS.iter().map(move |&rays| SpraySetup {
                pixels_across: RAY_STUDY_PIXELS,
                rays_per_frame: rays,
                seed: s.seed.wrapping_add(u64::from(rays)),
                ..s.clone()
            })
        })
        .collect()
}

/// Frames at which the bed is pictured (Fig. 5): a quarter, half, three
/// quarters of the way and the last.
fn snapshot_frames(count: usize) -> Vec<usize> {
    if count == 0 {
        return Vec::new();
    }
    let mut frames: Vec<usize> = [0.25, 0.5, 0.75, 1.0]
        .iter()
        .map(|f| ((count as f64 * f).ceil() as usize).clamp(1, count) - 1)
        .collect();
    frames.dedup();
    frames
}

fn coat(
    trajectory: &Path,
    setups: &[SpraySetup],
    tablet_maps: pancoat_coating::TabletMaps,
    progress: &mut dyn Progress,
) -> anyhow::Result<Coated> {
    let mut source = FrameSource::native(trajectory)?;
    let count = source.frame_count();
    let main_count = setups.len();
    let mut all = setups.to_vec();
    all.extend(ray_study_setups(setups));
    let pictured = snapshot_frames(count);
    let mut snapshots = Vec::new();
    let coater = coat_frames(
        &mut source,
        trajectory,
        all,
        None,
        tablet_maps,
        progress,
        |index, frame, coater| {
            // The bed pictures colour each tablet's triangles: without the
            // per-tablet maps there is nothing to draw.
            if pictured.contains(&index) && coater.keeps_tablet_maps() {
                let thickness_m = (0..main_count)
                    .filter_map(|k| coater.thickness(k))
                    .collect();
                snapshots.push(BedSnapshot {
                    time_s: frame.time_s,
                    poses: frame.poses.clone(),
                    thickness_m,
                });
            }
            Ok(())
        },
    )?;
    let mut results = coater.results();
    let extra = results.setups.split_off(main_count);
    let ray_study = extra
        .iter()
        .map(|s| RayCountPoint {
            spray_angle_deg: s.spray_angle_deg,
            rays_per_frame: s.setup.rays_per_frame,
            normalised_sample_ratio_cylinder: s.main.normalised_sample_ratio_cylinder,
            normalised_sample_ratio_cone: s.main.normalised_sample_ratio_cone,
        })
        .collect();
    Ok(Coated {
        coating: results,
        snapshots,
        ray_study,
    })
}

pub(crate) fn provenance(
    study: &Study,
    dem_note: String,
    dem_engine: String,
    coating: &CoatingResults,
    stage_wall_s: StageTimes,
) -> Provenance {
    let config = study.config();
    Provenance {
        pancoat_version: env!("CARGO_PKG_VERSION").to_string(),
        seed: config.seed,
        config_hash: config.hash(),
        preset: config.dem.preset.name().to_string(),
        dem_note,
        dem_engine,
        rotating_time_s: coating.frames as f64 * coating.frame_interval_s,
        stage_wall_s,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bed_pictures_at_quarters_of_the_run() {
        assert_eq!(snapshot_frames(0), Vec::<usize>::new());
        assert_eq!(snapshot_frames(1), vec![0]);
        assert_eq!(snapshot_frames(8), vec![1, 3, 5, 7]);
        assert_eq!(snapshot_frames(2), vec![0, 1]);
    }
}
