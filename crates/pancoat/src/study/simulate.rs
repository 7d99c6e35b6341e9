//! Stage 1, the DEM: fills the pan, lets the bed settle, rotates it, and
//! writes `trajectory.pctraj` (one frame per output interval, t = 0 at the
//! start of rotation) and `diagnostics.csv` (per interval: kinetic energy,
//! contacts, largest overlap, speed, stage).

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::Context;
use pancoat_dem::{Simulation, SimulationSetup, Stage};
use pancoat_geometry::io::write_atomically;
use pancoat_trajectory::import::tablet_shape_record;
use pancoat_trajectory::{partial_path, Frame, TrajectoryHeader, TrajectoryWriter};
use serde::{Deserialize, Serialize};

use super::checkpoint::{
    Checkpointer, DemState, DemStateRef, Job, PipelineStage, ENGINE_STATE_FORMAT,
};
use super::Study;
use crate::progress::{Cancelled, Progress};

/// Where a run takes its settled bed from and where it saves it.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct BedFiles {
    /// A bed written by `--save-bed`, carried over instead of filling.
    pub load: Option<PathBuf>,
    /// Where to write the settled bed.
    pub save: Option<PathBuf>,
}

/// How to run the DEM.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct DemOptions {
    /// Where the settled bed comes from and goes to.
    pub bed: BedFiles,
    /// Wall seconds between checkpoints (`None`: none at all).
    pub checkpoint_every_s: Option<f64>,
}

/// What a DEM run reports to the rest of the pipeline.
#[derive(Debug, Clone)]
pub struct SimulationOutcome {
    /// The trajectory written.
    pub trajectory: PathBuf,
    /// Which stiffness and time step were used, in words.
    pub stiffness_note: String,
}

/// Fills, settles and rotates the pan of `study` (or carries over the bed of
/// `options.bed.load`), writing `out/trajectory.pctraj` and
/// `out/diagnostics.csv`, with checkpoints every
/// `options.checkpoint_every_s`.
pub fn simulate(
    study: &Study,
    out: &Path,
    options: &DemOptions,
    progress: &mut dyn Progress,
) -> anyhow::Result<SimulationOutcome> {
    if study.config().replicas > 1 {
        anyhow::bail!(
            "`replicas` = {}: `pancoat simulate` runs one bed; run the replicas with `pancoat run`, or one of them with `--seed` and `replicas = 1`",
            study.config().replicas
        );
    }
    for warning in study.warnings() {
        progress.warn(warning);
    }
    let job = Job::Simulate {
        bed: options.bed.clone(),
    };
    let mut checkpoints = Checkpointer::new(out, study.config(), job, options.checkpoint_every_s);
    std::fs::create_dir_all(out)
        .with_context(|| format!("cannot create the output folder {}", out.display()))?;
    checkpoints.save(PipelineStage::Dem, None)?;
    let outcome = run_dem(study, out, None, &mut checkpoints, progress)?;
    checkpoints.save(PipelineStage::Finished, None)?;
    Ok(outcome)
}

/// The DEM of `study` into the existing folder `out`, from the start or
/// from the state `resume` of a checkpoint, writing `checkpoints` as it goes
/// (the job's bed files are theirs).
pub(crate) fn run_dem(
    study: &Study,
    out: &Path,
    resume: Option<DemState>,
    checkpoints: &mut Checkpointer,
    progress: &mut dyn Progress,
) -> anyhow::Result<SimulationOutcome> {
    let setup = study.dem_setup();
    let fresh = Simulation::new(setup)?;
    let note = summary(study, &fresh);
    progress.note(&note);
    progress.note(&estimate(study, &fresh));
    let header = header(study, &fresh);
    let bed = checkpoints.job().bed().clone();
    let (mut sim, mut log, frames_written) = match resume {
        Some(state) => {
            progress.warn(&format!(
                "continuing the DEM at t = {:.3} s ({}, {} frames written)",
                state.simulation.bed.time_s,
                state.simulation.drivers.stage.name(),
                state.trajectory_frames
            ));
            let log = DiagnosticsLog::continued(state.diagnostics, &state.simulation);
            (state.simulation, log, state.trajectory_frames)
        }
        None => (fresh, DiagnosticsLog::new(), 0),
    };
    if sim.drivers.stage != Stage::Rotate {
        match &bed.load {
            Some(path) => sim = carry_over_bed(path, setup, &mut log, progress)?,
            None => prepare_bed(&mut sim, &mut log, checkpoints, progress)?,
        }
        if let Some(path) = &bed.save {
            let state = serde_json::to_vec(&sim).context("cannot serialise the settled bed")?;
            write_atomically(path, &state)?;
        }
    }
    let duration_s = study.config().dem.duration();
    let rotation = Rotation {
        out,
        header: &header,
        duration_s,
        frames_written,
    };
    rotation.run(&mut sim, &mut log, checkpoints, progress)?;
    progress.finish();
    write_atomically(&out.join("diagnostics.csv"), log.text.as_bytes())?;
    let trajectory = out.join("trajectory.pctraj");
    progress.note(&format!(
        "wrote {} and diagnostics.csv ({} steps, {} tablets)",
        trajectory.display(),
        sim.bed.step_count,
        sim.bed.tablets.len()
    ));
    Ok(SimulationOutcome {
        trajectory,
        stiffness_note: note.replace('\n', "; "),
    })
}

/// Which stiffness and time step the DEM of `study` uses, in words (the
/// provenance's `dem_note`).
pub(crate) fn dem_note(study: &Study) -> anyhow::Result<String> {
    let sim = Simulation::new(study.dem_setup())?;
    Ok(summary(study, &sim).replace('\n', "; "))
}

/// The trajectory header of a run of `study`.
fn header(study: &Study, sim: &Simulation) -> TrajectoryHeader {
    let config = study.config();
    TrajectoryHeader {
        pancoat_version: env!("CARGO_PKG_VERSION").to_string(),
        config_hash: config.hash(),
        seed: config.seed,
        shapes: vec![tablet_shape_record(study.tablet())],
        tablet_shapes: vec![0; config.tablets.count],
        pan: Some(study.pan_record()),
        frame_interval_s: sim.steps_per_output() as f64 * sim.model.dt_s,
        source: "pancoat simulate".into(),
    }
}

/// The set-up in words: tablets, pan, preset, stiffness and time step.
fn summary(study: &Study, sim: &Simulation) -> String {
    let (config, setup) = (study.config(), study.dem_setup());
    let (tablet, pan) = setup.scaled_materials();
    let scales = &sim.model.time_scales;
    format!(
        "pancoat simulate: {} x {} ({} spheres each), pan {} x {} mm at {} rpm\n\
         preset {}: stiffness x{} (tablet E {:.3e} Pa, pan E {:.3e} Pa), time step {:e} s \
         (limit {:.3e} s = {} x Rayleigh {:.3e} s; Hertz collision {:.3e} s), rotation {} s",
        config.tablets.count,
        setup.shapes[0].name,
        setup.shapes[0].sphere_radii.len(),
        config.pan.radius_mm,
        config.pan.length_mm,
        config.pan.speed_rpm,
        config.dem.preset.name(),
        config.dem.stiffness(),
        tablet.youngs_modulus_pa,
        pan.youngs_modulus_pa,
        sim.model.dt_s,
        scales.max_time_step_s,
        config.dem.max_rayleigh_fraction,
        scales.rayleigh_s,
        scales.hertz_s,
        config.dem.duration(),
    )
}

/// Throughput of `pancoat simulate` on the 2-core reference machine with
/// 2 threads, sphere-steps per second, at the study's stiffness (time step
/// 1e-6 s: few contacts begin or end per step, the lists are rebuilt every
/// few thousand steps) and at the quick preset's (2.5e-5 s: softer, deeper
/// contacts, lists rebuilt every ~20 steps). Measured in docs/performance.md
/// (`bench/dem-vs-liggghts/run.sh`, and the default study's diagnostics).
const REFERENCE_SPHERE_STEPS_PER_S: [(f64, f64); 2] = [(1.0, 5.1e7), (1e-3, 2.2e7)];

/// The reference throughput for a stiffness factor: the measured one
/// nearest on a log scale.
fn reference_rate(stiffness: f64) -> f64 {
    let distance = |reference: f64| (stiffness.max(1e-12) / reference).ln().abs();
    REFERENCE_SPHERE_STEPS_PER_S
        .iter()
        .min_by(|a, b| distance(a.0).total_cmp(&distance(b.0)))
        .map_or(REFERENCE_SPHERE_STEPS_PER_S[0].1, |&(_, rate)| rate)
}

/// The estimated wall time of the DEM, from the step count and the
/// reference throughput (scaled by the threads available, up to 2).
fn estimate(study: &Study, sim: &Simulation) -> String {
    let (config, setup) = (study.config(), study.dem_setup());
    let spheres: usize = setup
        .tablet_shapes
        .iter()
        .map(|&s| setup.shapes[s as usize].sphere_radii.len())
        .sum();
    let simulated_s = config.dem.duration() + 0.5;
    let steps = simulated_s / sim.model.dt_s;
    let threads = rayon::current_num_threads().clamp(1, 2) as f64;
    let rate = reference_rate(config.dem.stiffness()) * threads / 2.0;
    let seconds = steps * spheres as f64 / rate;
    let (value, unit) = if seconds > 7200.0 {
        (seconds / 3600.0, "hours")
    } else if seconds > 120.0 {
        (seconds / 60.0, "minutes")
    } else {
        (seconds, "seconds")
    };
    format!(
        "estimated DEM time: about {value:.1} {unit} ({steps:.2e} steps x {spheres} spheres at ~{rate:.1e} sphere-steps/s)"
    )
}

/// The diagnostics rows, with the wall-clock speed between rows.
struct DiagnosticsLog {
    text: String,
    last_wall: Instant,
    last_steps: u64,
    steps_per_s: f64,
}

impl DiagnosticsLog {
    fn new() -> Self {
        DiagnosticsLog {
            text: "run_time_s,rotation_time_s,stage,tablets,kinetic_energy_j,contacts,max_overlap_ratio,steps,steps_per_s\n".into(),
            last_wall: Instant::now(),
            last_steps: 0,
            steps_per_s: 0.0,
        }
    }

    /// The log of a run continued from a checkpoint: its rows so far, the
    /// speed measured from now on.
    fn continued(text: String, sim: &Simulation) -> Self {
        DiagnosticsLog {
            text,
            last_wall: Instant::now(),
            last_steps: sim.bed.step_count,
            steps_per_s: 0.0,
        }
    }

    fn record(&mut self, sim: &Simulation) {
        let elapsed = self.last_wall.elapsed().as_secs_f64();
        if elapsed > 0.0 {
            self.steps_per_s = (sim.bed.step_count - self.last_steps) as f64 / elapsed;
        }
        self.last_wall = Instant::now();
        self.last_steps = sim.bed.step_count;
        let d = sim.diagnostics();
        let rotation = d
            .rotation_time_s
            .map_or(String::new(), |t| format!("{t:.6}"));
        let _ = writeln!(
            self.text,
            "{:.6},{rotation},{},{},{:.6e},{},{:.6e},{},{:.1}",
            d.run_time_s,
            d.stage.name(),
            d.tablets,
            d.kinetic_energy_j,
            d.contacts,
            d.max_overlap_ratio,
            d.steps,
            self.steps_per_s
        );
    }
}

/// Fills the pan and lets the bed settle (or goes on filling or settling a
/// bed from a checkpoint), logging every interval and writing a checkpoint
/// when one is due.
fn prepare_bed(
    sim: &mut Simulation,
    log: &mut DiagnosticsLog,
    checkpoints: &mut Checkpointer,
    progress: &mut dyn Progress,
) -> anyhow::Result<()> {
    progress.stage("fill/settle", None);
    let mut failure = None;
    let stop = sim.stop_request();
    let mut observe = |s: &Simulation| {
        log.record(s);
        let status = format!(
            "{} tablets, t = {:.2} s, {:.0} steps/s",
            s.bed.tablets.len(),
            s.bed.time_s,
            log.steps_per_s
        );
        progress.advance(0, &status);
        let cancelled = progress.cancelled();
        if failure.is_none() && (cancelled || checkpoints.due()) {
            let state = DemStateRef {
                engine_format: ENGINE_STATE_FORMAT,
                simulation: s,
                trajectory_frames: 0,
                diagnostics: &log.text,
            };
            failure = checkpoints.save(PipelineStage::Dem, Some(state)).err();
        }
        if cancelled {
            stop.request();
        }
    };
    let mut prepared = || -> Result<bool, pancoat_dem::DemError> {
        if sim.drivers.stage == Stage::Fill {
            sim.fill(&mut observe)?;
        }
        sim.settle(&mut observe)
    };
    let settled = prepared();
    if let Some(error) = failure {
        return Err(error.context("cannot write a checkpoint"));
    }
    let settled = settled.map_err(|e| stopped(e, checkpoints))?;
    if !settled {
        progress.warn(&format!(
            "warning: the bed did not meet the settling criterion within dem.settle.max_time_s = {} s; rotating anyway",
            sim.model.dem.settle.max_time_s
        ));
    }
    Ok(())
}

/// Reads a settled bed written by `--save-bed` and carries it over to
/// `setup` (see `pancoat_dem::Simulation::carry_over`).
fn carry_over_bed(
    path: &Path,
    setup: &SimulationSetup,
    log: &mut DiagnosticsLog,
    progress: &mut dyn Progress,
) -> anyhow::Result<Simulation> {
    let text = std::fs::read(path)
        .with_context(|| format!("cannot read the bed file {}", path.display()))?;
    let mut sim: Simulation = serde_json::from_slice(&text).with_context(|| {
        format!(
            "{} is not a bed written by `pancoat simulate --save-bed`",
            path.display()
        )
    })?;
    progress.stage("carry over", None);
    sim.carry_over(setup, &mut |s: &Simulation| {
        log.record(s);
        progress.advance(
            0,
            &format!("t = {:.3} s, dt {:e} s", s.bed.time_s, s.model.dt_s),
        );
    })
    .with_context(|| format!("cannot start from the bed {}", path.display()))?;
    Ok(sim)
}

/// The rotating stage: a frame every output interval for `duration_s`,
/// into `out/trajectory.pctraj.partial`, renamed `trajectory.pctraj` at the
/// end; `frames_written` frames are already there when continuing a run.
struct Rotation<'a> {
    out: &'a Path,
    header: &'a TrajectoryHeader,
    duration_s: f64,
    frames_written: u64,
}

impl Rotation<'_> {
    fn run(
        &self,
        sim: &mut Simulation,
        log: &mut DiagnosticsLog,
        checkpoints: &mut Checkpointer,
        progress: &mut dyn Progress,
    ) -> anyhow::Result<()> {
        let path = self.out.join("trajectory.pctraj");
        let partial = partial_path(&path);
        let per_frame = sim.steps_per_output();
        let frames = (self.duration_s / (per_frame as f64 * sim.model.dt_s)).round() as u64;
        progress.stage("rotate", Some(frames.max(1)));
        let mut writer = if self.frames_written == 0 {
            let mut writer = TrajectoryWriter::create(&partial, self.header)?;
            sim.start_rotation();
            writer.append(&frame(sim))?;
            log.record(sim);
            writer
        } else {
            TrajectoryWriter::resume(&partial, self.frames_written)?
        };
        for k in writer.frames_written()..=frames {
            let energy_before = sim.kinetic_energy();
            sim.run_steps(per_frame);
            if let Err(violation) = sim.check_guards(Some(energy_before)) {
                writer.finish()?;
                let error = anyhow::anyhow!(
                    "{}; {} holds the {k} whole frames before it (`pancoat trajectory info` reads it)",
                    sim.blowup(violation),
                    partial.display()
                );
                return Err(stopped(error, checkpoints));
            }
            writer.append(&frame(sim))?;
            log.record(sim);
            let status = format!(
                "t = {:.2} / {} s, {:.0} steps/s",
                sim.rotation_time_s().unwrap_or(0.0),
                self.duration_s,
                log.steps_per_s
            );
            progress.advance(k, &status);
            let cancelled = progress.cancelled();
            if cancelled || checkpoints.due() {
                writer.sync()?;
                let state = DemStateRef {
                    engine_format: ENGINE_STATE_FORMAT,
                    simulation: sim,
                    trajectory_frames: writer.frames_written(),
                    diagnostics: &log.text,
                };
                checkpoints.save(PipelineStage::Dem, Some(state))?;
            }
            if cancelled {
                writer.finish()?;
                return Err(stopped(anyhow::Error::new(Cancelled), checkpoints));
            }
        }
        writer.finish()?;
        std::fs::rename(&partial, &path).with_context(|| {
            format!("cannot rename {} to {}", partial.display(), path.display())
        })?;
        Ok(())
    }
}

/// A run stopped by `error` (a guard, or the caller through
/// [`Progress::cancelled`]): the message also names the last checkpoint to
/// go back to (for a stop asked for, the one written at the stop).
fn stopped(error: impl Into<anyhow::Error>, checkpoints: &Checkpointer) -> anyhow::Error {
    let error = error.into();
    let asked = error.is::<Cancelled>()
        || matches!(
            error.downcast_ref::<pancoat_dem::DemError>(),
            Some(pancoat_dem::DemError::Stopped { .. })
        );
    if asked {
        let error = anyhow::Error::new(Cancelled);
        return match checkpoints.last_saved() {
            Some(path) => error.context(format!(
                "{} holds the run so far (`pancoat resume` goes on from it)",
                path.display()
            )),
            None => error,
        };
    }
    match checkpoints.last_saved() {
        Some(path) => anyhow::anyhow!(
            "{error:#}; the last good checkpoint is {} (a config change needs a new run: fix it and start again with --force)",
            path.display()
        ),
        None => error,
    }
}

/// The frame of the current state: mesh-frame poses and velocities.
fn frame(sim: &Simulation) -> Frame {
    Frame {
        time_s: sim.rotation_time_s().unwrap_or(0.0),
        poses: sim.poses(),
        velocities: Some(sim.bed.tablets.velocity.clone()),
        angular_velocities: Some(sim.bed.tablets.angular_velocity.clone()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::StudyConfig;
    use crate::progress::Silent;
    use pancoat_geometry::ShapeName;
    use pancoat_trajectory::TrajectoryReader;

    #[test]
    fn simulate_writes_frames_from_the_start_of_rotation() {
        let out =
            std::env::temp_dir().join(format!("pancoat-simulate-test-{}", std::process::id()));
        let mut config = StudyConfig::default();
        config.tablets.count = 30;
        config.tablets.shape = ShapeName::Flat;
        config.dem.duration_s = Some(0.1);
        config.seed = 4;
        let study = Study::try_from(config).expect("valid study");
        simulate(&study, &out, &DemOptions::default(), &mut Silent).expect("simulate runs");
        let mut reader = TrajectoryReader::open(&out.join("trajectory.pctraj")).expect("readable");
        assert_eq!(reader.header().tablet_count(), 30);
        let frames = reader.read_all().expect("frames");
        let times: Vec<f64> = frames.iter().map(|f| f.time_s).collect();
        assert_eq!(times.len(), 3, "{times:?}");
        assert!(
            times[0] == 0.0 && (times[2] - 0.1).abs() < 1e-9,
            "{times:?}"
        );
        let radius = 0.0358;
        for pose in &frames[2].poses {
            assert!(pose.position.x.hypot(pose.position.y) < radius);
            assert!((pose.orientation.length() - 1.0).abs() < 1e-9);
        }
        let csv = std::fs::read_to_string(out.join("diagnostics.csv")).expect("diagnostics");
        assert!(csv.lines().any(|l| l.contains(",settle,")));
        assert!(csv.lines().any(|l| l.contains(",rotate,")));
        let _ = std::fs::remove_dir_all(&out);
    }
}
