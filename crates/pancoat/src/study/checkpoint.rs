//! Checkpoints: a run's whole state, written atomically to
//! `DIR/checkpoint.json` every so many seconds of wall time and at the end
//! of each stage, so that `pancoat resume DIR` continues a run killed at any
//! moment and writes what the uninterrupted run would have written.
//!
//! A checkpoint holds the study's config (and its hash), the job
//! (`simulate` or `run`, with its options), the stage reached and, during
//! the DEM, the engine's state (tablets, contact and wall histories, the
//! neighbour list, the filling's random generator and progress, time and
//! step count), the number of frames the trajectory holds and the
//! diagnostics rows so far. The trajectory is written to
//! `trajectory.pctraj.partial` and synced before each checkpoint that counts
//! its frames; it is renamed `trajectory.pctraj` when the DEM ends. The
//! coating and the report are deterministic and short: a run stopped in
//! them starts them again.

use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use anyhow::{bail, Context};
use pancoat_dem::Simulation;
use pancoat_geometry::io::write_atomically;
use serde::{Deserialize, Serialize};

use super::BedFiles;
use crate::config::StudyConfig;
use crate::results::StageTimes;

/// The checkpoint's file name in a run's output folder.
pub const CHECKPOINT_FILE: &str = "checkpoint.json";

/// Wall seconds between two checkpoints unless told otherwise.
pub const DEFAULT_CHECKPOINT_EVERY_S: f64 = 300.0;

/// What was asked for.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Job {
    /// `pancoat simulate`: the DEM alone.
    Simulate {
        /// Where the settled bed came from and goes to.
        bed: BedFiles,
    },
    /// `pancoat run`: the whole study.
    Run {
        /// Where the settled bed came from and goes to.
        bed: BedFiles,
    },
    /// `pancoat run` of a study of several replicas, each a `run` in its
    /// folder `replica-K` with its own checkpoint.
    Replicas {
        /// Replicas.
        count: usize,
    },
}

/// No bed files: what a study of replicas uses (each fills its own bed).
static NO_BED: BedFiles = BedFiles {
    load: None,
    save: None,
};

impl Job {
    /// The bed files of the job.
    pub fn bed(&self) -> &BedFiles {
        match self {
            Job::Simulate { bed } | Job::Run { bed } => bed,
            Job::Replicas { .. } => &NO_BED,
        }
    }
}

/// How far a run has come.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PipelineStage {
    /// Filling, settling, carrying over or rotating the pan.
    Dem,
    /// Spraying the trajectory.
    Coating,
    /// Writing the report.
    Report,
    /// Every output is written.
    Finished,
}

impl PipelineStage {
    /// Its name in messages.
    pub fn name(self) -> &'static str {
        match self {
            PipelineStage::Dem => "DEM",
            PipelineStage::Coating => "coating",
            PipelineStage::Report => "report",
            PipelineStage::Finished => "finished",
        }
    }
}

/// The layout of the engine's state in a checkpoint: 2 since the
/// simulation is written as its bed, model and drivers (1, the layout
/// before, had their fields side by side and is not read).
pub const ENGINE_STATE_FORMAT: u32 = 2;

/// The DEM's state at a checkpoint.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct DemState {
    /// Its layout ([`ENGINE_STATE_FORMAT`]; 1 when the key is missing).
    #[serde(default = "first_engine_state_format")]
    pub engine_format: u32,
    /// The engine, whole.
    pub simulation: Simulation,
    /// Frames the trajectory held (synced) when the state was taken.
    pub trajectory_frames: u64,
    /// The rows of `diagnostics.csv` so far, header included.
    pub diagnostics: String,
}

/// `checkpoint.json`.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Checkpoint {
    /// The pancoat that wrote it; another version refuses it.
    pub pancoat_version: String,
    /// The hash of `config` ([`StudyConfig::hash`]).
    pub config_hash: String,
    /// The study's config, with the command line's overrides applied.
    pub config: StudyConfig,
    /// What was asked for.
    pub job: Job,
    /// How far the run has come.
    pub stage: PipelineStage,
    /// Wall seconds of each finished stage, for the provenance.
    #[serde(default)]
    pub stage_wall_s: StageTimes,
    /// The DEM's state, while the DEM runs.
    pub dem: Option<DemState>,
}

impl Checkpoint {
    /// The checkpoint of `dir`, checked: written by this pancoat, of the
    /// config it holds. Errors name the file and say what to do.
    pub fn load(dir: &Path) -> anyhow::Result<Self> {
        let path = dir.join(CHECKPOINT_FILE);
        let text = std::fs::read(&path).with_context(|| {
            format!(
                "cannot read {}: is {} the output folder of a `pancoat run` or `simulate`?",
                path.display(),
                dir.display()
            )
        })?;
        let header: Header = serde_json::from_slice(&text)
            .with_context(|| format!("{} is not a pancoat checkpoint", path.display()))?;
        let ours = env!("CARGO_PKG_VERSION");
        if header.pancoat_version != ours {
            bail!(
                "{} was written by pancoat {}, this is pancoat {ours}: continue it with that version, or start the run again with --force",
                path.display(),
                header.pancoat_version
            );
        }
        if let Some(format) = header.dem {
            if format.engine_format != ENGINE_STATE_FORMAT {
                bail!(
                    "{} holds the engine's state in layout {}, written by an earlier build of pancoat {ours}; this build reads layout {ENGINE_STATE_FORMAT}: continue it with that build, or start the run again with --force",
                    path.display(),
                    format.engine_format
                );
            }
        }
        let checkpoint: Checkpoint = serde_json::from_slice(&text)
            .with_context(|| format!("{} is not a whole pancoat checkpoint", path.display()))?;
        let hash = checkpoint.config.hash();
        if hash != checkpoint.config_hash {
            bail!(
                "{}: its config hashes to {hash}, not to the {} it was written with (edited?): start the run again with --force",
                path.display(),
                checkpoint.config_hash
            );
        }
        Ok(checkpoint)
    }
}

/// The DEM's state at a checkpoint, borrowed for writing.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct DemStateRef<'a> {
    /// Its layout, [`ENGINE_STATE_FORMAT`].
    pub engine_format: u32,
    /// The engine, whole.
    pub simulation: &'a Simulation,
    /// Frames the trajectory holds (synced).
    pub trajectory_frames: u64,
    /// The rows of `diagnostics.csv` so far, header included.
    pub diagnostics: &'a str,
}

/// [`Checkpoint`], borrowed for writing (the same JSON).
#[derive(Debug, Serialize)]
struct CheckpointRef<'a> {
    pancoat_version: &'a str,
    config_hash: String,
    config: &'a StudyConfig,
    job: &'a Job,
    stage: PipelineStage,
    stage_wall_s: &'a StageTimes,
    dem: Option<DemStateRef<'a>>,
}

/// What a checkpoint is checked by before the rest is read: the version
/// that wrote it and the layout of its engine state (the state itself is
/// skipped).
#[derive(Deserialize)]
struct Header {
    pancoat_version: String,
    dem: Option<EngineFormat>,
}

/// [`DemState::engine_format`] alone.
#[derive(Deserialize)]
struct EngineFormat {
    #[serde(default = "first_engine_state_format")]
    engine_format: u32,
}

/// The layout of checkpoints that do not name theirs.
fn first_engine_state_format() -> u32 {
    1
}

/// The stage field of a checkpoint, read without the engine's state.
#[derive(Deserialize)]
struct StageOnly {
    stage: PipelineStage,
}

/// The stage of the checkpoint in `dir`, `None` when there is none or it
/// cannot be read (what `pancoat resume` would then say is its own).
pub fn stage_of(dir: &Path) -> Option<PipelineStage> {
    let text = std::fs::read(dir.join(CHECKPOINT_FILE)).ok()?;
    serde_json::from_slice::<StageOnly>(&text)
        .ok()
        .map(|s| s.stage)
}

/// Writes a run's checkpoints: when one is due, and at stage ends.
#[derive(Debug)]
pub struct Checkpointer {
    dir: PathBuf,
    config: StudyConfig,
    job: Job,
    every: Option<Duration>,
    last: Instant,
    /// Wall seconds of each finished stage (of this run and of the runs it
    /// continues), for the provenance.
    pub stage_wall_s: StageTimes,
}

impl Checkpointer {
    /// Checkpoints of `job` on `config` into `dir`: at the start and end of
    /// each stage, and one due every `every_s` wall seconds (0: at every
    /// output interval); `None` writes none at all.
    pub fn new(dir: &Path, config: &StudyConfig, job: Job, every_s: Option<f64>) -> Self {
        Checkpointer {
            dir: dir.to_path_buf(),
            config: config.clone(),
            job,
            every: every_s.map(|s| Duration::from_secs_f64(s.max(0.0))),
            last: Instant::now(),
            stage_wall_s: StageTimes::default(),
        }
    }

    /// The job.
    pub fn job(&self) -> &Job {
        &self.job
    }

    /// The checkpoint file, once one was written.
    pub fn last_saved(&self) -> Option<PathBuf> {
        let path = self.dir.join(CHECKPOINT_FILE);
        (self.enabled() && path.exists()).then_some(path)
    }

    /// Whether checkpoints are written at all.
    pub fn enabled(&self) -> bool {
        self.every.is_some()
    }

    /// Whether a DEM checkpoint is due.
    pub fn due(&self) -> bool {
        self.every.is_some_and(|every| self.last.elapsed() >= every)
    }

    /// Writes the checkpoint of `stage` (with the DEM's state, if any)
    /// atomically: a temporary file, fsync, rename.
    pub fn save(
        &mut self,
        stage: PipelineStage,
        dem: Option<DemStateRef<'_>>,
    ) -> anyhow::Result<()> {
        if !self.enabled() {
            return Ok(());
        }
        let checkpoint = CheckpointRef {
            pancoat_version: env!("CARGO_PKG_VERSION"),
            config_hash: self.config.hash(),
            config: &self.config,
            job: &self.job,
            stage,
            stage_wall_s: &self.stage_wall_s,
            dem,
        };
        let text = serde_json::to_vec(&checkpoint).context("cannot serialise the checkpoint")?;
        write_atomically(&self.dir.join(CHECKPOINT_FILE), &text)?;
        self.last = Instant::now();
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_engine_state_of_another_layout_is_refused_by_name() {
        let dir = std::env::temp_dir().join(format!("pancoat-layout-{}", std::process::id()));
        std::fs::create_dir_all(&dir).expect("temp folder");
        let old = format!(
            r#"{{"pancoat_version": "{}", "dem": {{"simulation": {{"tablets": []}}, "trajectory_frames": 3}}}}"#,
            env!("CARGO_PKG_VERSION")
        );
        std::fs::write(dir.join(CHECKPOINT_FILE), old).expect("written");
        let error = Checkpoint::load(&dir).expect_err("layout 1 is not read");
        let message = format!("{error:#}");
        assert!(message.contains("in layout 1"), "{message}");
        assert!(message.contains("--force"), "{message}");
        std::fs::remove_dir_all(&dir).ok();
    }
}
