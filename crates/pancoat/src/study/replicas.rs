//! A study of several independent replicas (`replicas = N`, `--replicas N`):
//! N beds filled from the seeds `seed`, `seed + 1`, ..., each settled,
//! rotated and coated alike in `DIR/replica-K/` (a whole run of its own,
//! with its report), one after another; then their coatings taken together
//! ([`pancoat_coating::analysis::replicas`]) into `DIR/coating.json`,
//! `DIR/results.json` and `DIR/report.html`.
//!
//! Checkpoints: `DIR/checkpoint.json` says the job is N replicas; each
//! replica keeps its own. `pancoat resume DIR` skips the finished replicas
//! (their coating is read again from their trajectories, the same numbers),
//! continues the one that was stopped and runs the rest.

use std::path::{Path, PathBuf};

use anyhow::{bail, Context};
use pancoat_coating::analysis::replicas::combine_results;

use super::checkpoint::{stage_of, Checkpoint, Checkpointer, Job, PipelineStage};
use super::coat::write_coating_files;
use super::outputs::{claim_output_folder, RUN_OUTPUTS};
use super::run::{continue_run, cov_fits, provenance, run_one, RunOptions, RunOutcome, RunStart};
use super::Study;
use crate::progress::Progress;
use crate::report::{write_report, PanSection, ReportInput};
use crate::results::{
    write_results_json, RayCountPoint, ReplicaRuns, RunResults, ShapeRow, Stopwatch, TimedStage,
};

/// How the combined standard error is made (`docs/config.md`, "Replicas").
pub const COMBINATION: &str = "mean over the replicas; standard error sqrt(sum(s_i^2 + tau^2)) / n, with s_i each replica's batch-means error and tau^2 the DerSimonian-Laird estimate of the bed-to-bed variance beyond them";

/// The folder of replica `index` (0 for the first): `replica-1`, ...
pub fn replica_folder(index: usize) -> String {
    format!("replica-{}", index + 1)
}

/// Runs (or, `resuming`, continues) every replica of `study` into `out`,
/// then takes them together.
pub(crate) fn run_replicas(
    study: &Study,
    out: &Path,
    options: &RunOptions,
    resuming: bool,
    progress: &mut dyn Progress,
) -> anyhow::Result<RunResults> {
    let count = study.config().replicas;
    if options.dem.bed.load.is_some() || options.dem.bed.save.is_some() {
        bail!(
            "`replicas` = {count} fills {count} independent beds: a settled bed (--bed, --save-bed) would make them one; run with one replica to use it"
        );
    }
    std::fs::create_dir_all(out)
        .with_context(|| format!("cannot create the output folder {}", out.display()))?;
    let job = Job::Replicas { count };
    let mut checkpoints =
        Checkpointer::new(out, study.config(), job, options.dem.checkpoint_every_s);
    if resuming {
        checkpoints.stage_wall_s = Checkpoint::load(out)?.stage_wall_s;
    }
    checkpoints.save(PipelineStage::Dem, None)?;
    let mut outcomes = Vec::with_capacity(count);
    for index in 0..count {
        let watch = Stopwatch::start(TimedStage::Replica(index));
        let dir = out.join(replica_folder(index));
        let replica = Study::try_from(study.config().replica(index))
            .with_context(|| format!("replica {} of {count}", index + 1))?;
        progress.note(&format!(
            "replica {} of {count} (seed {}) in {}",
            index + 1,
            replica.config().seed,
            dir.display()
        ));
        let outcome = if resuming {
            continue_replica(&replica, &dir, options, progress)?
        } else {
            claim_output_folder(&dir, &RUN_OUTPUTS, true)?;
            run_one(&replica, &dir, options, progress)?
        };
        checkpoints.stage_wall_s.stop(watch);
        checkpoints.save(PipelineStage::Dem, None)?;
        outcomes.push(outcome);
    }
    checkpoints.save(PipelineStage::Report, None)?;
    let results = take_together(study, out, &outcomes, &mut checkpoints, progress)?;
    checkpoints.save(PipelineStage::Finished, None)?;
    Ok(results)
}

/// Replica `dir` of a study being resumed: read again when it finished,
/// continued from its checkpoint when it was stopped, run when it had not
/// started.
fn continue_replica(
    replica: &Study,
    dir: &Path,
    options: &RunOptions,
    progress: &mut dyn Progress,
) -> anyhow::Result<RunOutcome> {
    let Some(stage) = stage_of(dir) else {
        claim_output_folder(dir, &RUN_OUTPUTS, true)?;
        return run_one(replica, dir, options, progress);
    };
    let saved = Checkpoint::load(dir)?;
    if saved.config != *replica.config() {
        bail!(
            "{}: its checkpoint is of another config than replica seed {} of this study: start the study again with --force",
            dir.display(),
            replica.config().seed
        );
    }
    let mut checkpoints = Checkpointer::new(
        dir,
        &saved.config,
        saved.job.clone(),
        options.dem.checkpoint_every_s,
    );
    checkpoints.stage_wall_s = saved.stage_wall_s.clone();
    // The coating is done again (and timed again) whatever stage it reached.
    checkpoints.stage_wall_s.keep_only(TimedStage::Dem);
    let start = match stage {
        PipelineStage::Dem => RunStart::Dem(saved.dem.map(Box::new)),
        PipelineStage::Coating | PipelineStage::Report | PipelineStage::Finished => {
            RunStart::Coating
        }
    };
    continue_run(replica, dir, start, &mut checkpoints, progress)
}

/// The replicas' coatings combined and written into `out`: `coating.json`
/// (and its CSV files), `results.json`, `report.html`.
fn take_together(
    study: &Study,
    out: &Path,
    outcomes: &[RunOutcome],
    checkpoints: &mut Checkpointer,
    progress: &mut dyn Progress,
) -> anyhow::Result<RunResults> {
    let watch = Stopwatch::start(TimedStage::Combination);
    let seeds: Vec<u64> = (0..outcomes.len())
        .map(|k| study.config().replica(k).seed)
        .collect();
    let coatings: Vec<_> = outcomes.iter().map(|o| o.results.coating.clone()).collect();
    let coating = combine_results(&coatings, &seeds)?;
    let folders: Vec<String> = (0..outcomes.len()).map(replica_folder).collect();
    let trajectories: Vec<PathBuf> = folders
        .iter()
        .map(|f| Path::new(f).join("trajectory.pctraj"))
        .collect();
    let source = trajectories
        .iter()
        .map(|p| p.display().to_string())
        .collect::<Vec<_>>()
        .join(", ");
    write_coating_files(out, &source, &coating, progress)?;
    let first = &outcomes[0].results;
    let mut stage_wall_s = checkpoints.stage_wall_s.clone();
    stage_wall_s.stop(watch);
    let replicas: Vec<RunResults> = outcomes.iter().map(|o| o.results.clone()).collect();
    let results = RunResults {
        replicas: Some(ReplicaRuns {
            count: outcomes.len(),
            seeds,
            folders,
            combination: COMBINATION.to_string(),
        }),
        provenance: provenance(
            study,
            first.provenance.dem_note.clone(),
            first.provenance.dem_engine.clone(),
            &coating,
            stage_wall_s,
        ),
        tablet: ShapeRow::of(study.tablet()),
        pan: study.pan_record(),
        inter_tablet_cov_fit: cov_fits(&coating),
        ray_study: mean_ray_study(&replicas),
        coating,
    };
    let section = PanSection::of(study.pan_mesh(), &results.pan);
    let input = ReportInput {
        results: &results,
        tablet: study.tablet(),
        snapshots: &outcomes[0].snapshots,
        pan: Some(&section),
        replicas: &replicas,
    };
    write_results_json(out, &results)?;
    write_report(out, &input)?;
    progress.note(&format!(
        "{} replicas taken together in {:.1} s",
        outcomes.len(),
        watch.elapsed_s()
    ));
    Ok(results)
}

/// The ray-count study (Fig. A1) averaged over the replicas, point by point.
fn mean_ray_study(replicas: &[RunResults]) -> Vec<RayCountPoint> {
    let n = replicas.len() as f64;
    let mut points = replicas[0].ray_study.clone();
    for (k, point) in points.iter_mut().enumerate() {
        let sum = |f: fn(&RayCountPoint) -> f64| -> f64 {
            replicas.iter().map(|r| f(&r.ray_study[k])).sum()
        };
        point.normalised_sample_ratio_cylinder = sum(|p| p.normalised_sample_ratio_cylinder) / n;
        point.normalised_sample_ratio_cone = sum(|p| p.normalised_sample_ratio_cone) / n;
    }
    points
}
