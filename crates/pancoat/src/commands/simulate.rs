//! `pancoat simulate [CONFIG.toml] --out DIR`: fills the pan, lets the bed
//! settle, rotates it, and writes `DIR/trajectory.pctraj` (one frame per
//! output interval, t = 0 at the start of rotation) and `DIR/diagnostics.csv`
//! (per interval: kinetic energy, contacts, largest overlap, speed, stage).

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::Context;
use clap::Args;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use pancoat_dem::{Preset, ShapeTemplate, Simulation, SimulationSetup};
use pancoat_geometry::io::write_atomically;
use pancoat_trajectory::import::tablet_shape_record;
use pancoat_trajectory::{Frame, PanRecord, TrajectoryHeader, TrajectoryWriter};

use crate::config::StudyConfig;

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
    pub shape: Option<String>,
    /// Seed of the random filling (overrides `seed`).
    #[arg(long, value_name = "S")]
    pub seed: Option<u64>,
    /// `quick` (reduced stiffness, minutes) or `paper` (E 5 GPa, dt 1e-6 s, 60 s).
    #[arg(long, value_parser = ["quick", "paper"])]
    pub preset: Option<String>,
    /// Write the settled bed (the whole engine state before rotation, JSON)
    /// to this file, to start other runs from the same bed with `--bed`.
    #[arg(long, value_name = "FILE")]
    pub save_bed: Option<PathBuf>,
    /// Start from a settled bed written by `--save-bed` instead of filling:
    /// same tablets and pan; the config's stiffness (ramped up in steps of
    /// 10 when stiffer), time step, speed, friction and tangential law.
    #[arg(long, value_name = "FILE")]
    pub bed: Option<PathBuf>,
    /// No progress bar.
    #[arg(long)]
    pub quiet: bool,
}

/// Runs `pancoat simulate`.
pub fn run(args: SimulateArgs) -> anyhow::Result<()> {
    let config = load_config(&args)?;
    let bed = BedFiles {
        load: args.bed.clone(),
        save: args.save_bed.clone(),
    };
    simulate_study_with(&config, &args.out, args.quiet, &bed)?;
    Ok(())
}

/// Where a run takes its settled bed from and where it saves it.
#[derive(Debug, Clone, Default)]
pub struct BedFiles {
    /// A bed written by `--save-bed`, carried over instead of filling.
    pub load: Option<PathBuf>,
    /// Where to write the settled bed.
    pub save: Option<PathBuf>,
}

/// What a DEM run reports to the rest of the pipeline.
#[derive(Debug, Clone)]
pub struct SimulationOutcome {
    /// The trajectory written.
    pub trajectory: PathBuf,
    /// Which stiffness and time step were used, in words.
    pub stiffness_note: String,
}

/// Fills, settles and rotates the pan of `config`, writing
/// `out/trajectory.pctraj` and `out/diagnostics.csv`.
pub fn simulate_study(
    config: &StudyConfig,
    out: &Path,
    quiet: bool,
) -> anyhow::Result<SimulationOutcome> {
    simulate_study_with(config, out, quiet, &BedFiles::default())
}

/// [`simulate_study`], with the settled bed loaded from or saved to `bed`.
pub fn simulate_study_with(
    config: &StudyConfig,
    out: &Path,
    quiet: bool,
    bed: &BedFiles,
) -> anyhow::Result<SimulationOutcome> {
    let tablet = config.build_tablet()?;
    let template = config.clump_template()?;
    let shape = ShapeTemplate::from_tablet(
        &tablet,
        template.as_deref(),
        config.materials.tablet.density_kg_m3,
    )?;
    let setup = SimulationSetup::single_shape(
        shape,
        config.tablets.count,
        config.pan,
        config.materials,
        config.dem,
        config.seed,
    );
    let mut sim = Simulation::new(&setup)?;
    let note = summary(config, &setup, &sim);
    if !quiet {
        eprintln!("{note}");
        eprintln!("{}", estimate(config, &setup, &sim));
    }
    std::fs::create_dir_all(out)
        .with_context(|| format!("cannot create the output folder {}", out.display()))?;
    let header = TrajectoryHeader {
        pancoat_version: env!("CARGO_PKG_VERSION").to_string(),
        config_hash: config.hash(),
        seed: config.seed,
        shapes: vec![tablet_shape_record(&tablet)],
        tablet_shapes: vec![0; config.tablets.count],
        pan: Some(PanRecord {
            radius_m: config.pan.radius_m(),
            length_m: config.pan.length_m(),
            speed_rpm: config.pan.speed_rpm,
        }),
        frame_interval_s: sim.steps_per_output() as f64 * sim.dt_s,
        source: "pancoat simulate".into(),
    };
    let mut log = DiagnosticsLog::new();
    let progress = progress_bar(quiet);
    match &bed.load {
        Some(path) => sim = carry_over_bed(path, &setup, &mut log, &progress)?,
        None => prepare_bed(&mut sim, &mut log, &progress)?,
    }
    if let Some(path) = &bed.save {
        let state = serde_json::to_vec(&sim).context("cannot serialise the settled bed")?;
        write_atomically(path, &state)?;
    }
    rotate(
        &mut sim,
        out,
        &header,
        config.dem.duration(),
        &mut log,
        &progress,
    )?;
    progress.finish_and_clear();
    write_atomically(&out.join("diagnostics.csv"), log.text.as_bytes())?;
    let trajectory = out.join("trajectory.pctraj");
    if !quiet {
        eprintln!(
            "wrote {} and diagnostics.csv ({} steps, {} tablets)",
            trajectory.display(),
            sim.step_count,
            sim.tablets.len()
        );
    }
    Ok(SimulationOutcome {
        trajectory,
        stiffness_note: note.replace('\n', "; "),
    })
}

fn load_config(args: &SimulateArgs) -> anyhow::Result<StudyConfig> {
    let mut config = match &args.config {
        Some(path) => StudyConfig::load(path)?,
        None => StudyConfig::default(),
    };
    if let Some(count) = args.tablets {
        config.tablets.count = count;
    }
    if let Some(duration) = args.duration {
        config.dem.duration_s = Some(duration);
    }
    if let Some(shape) = &args.shape {
        config.tablets.shape.clone_from(shape);
        config.tablets.mesh_file = None;
    }
    if let Some(seed) = args.seed {
        config.seed = seed;
    }
    if let Some(preset) = &args.preset {
        config.dem.preset = if preset == "paper" {
            Preset::Paper
        } else {
            Preset::Quick
        };
    }
    if config.tablets.count == 0 {
        anyhow::bail!("`tablets.count` = 0 is out of range: allowed 1 or more");
    }
    Ok(config)
}

fn summary(config: &StudyConfig, setup: &SimulationSetup, sim: &Simulation) -> String {
    let (tablet, pan) = setup.scaled_materials();
    let scales = &sim.time_scales;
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
        sim.dt_s,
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
fn estimate(config: &StudyConfig, setup: &SimulationSetup, sim: &Simulation) -> String {
    let spheres: usize = setup
        .tablet_shapes
        .iter()
        .map(|&s| setup.shapes[s as usize].sphere_radii.len())
        .sum();
    let simulated_s = config.dem.duration() + 0.5;
    let steps = simulated_s / sim.dt_s;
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

fn progress_bar(quiet: bool) -> ProgressBar {
    let bar = ProgressBar::with_draw_target(Some(1000), ProgressDrawTarget::stderr());
    if quiet {
        bar.set_draw_target(ProgressDrawTarget::hidden());
    }
    let style = ProgressStyle::with_template("{prefix} [{bar:30}] {msg} ETA {eta}")
        .unwrap_or_else(|_| ProgressStyle::default_bar());
    bar.set_style(style);
    bar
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

    fn record(&mut self, sim: &Simulation) {
        let elapsed = self.last_wall.elapsed().as_secs_f64();
        if elapsed > 0.0 {
            self.steps_per_s = (sim.step_count - self.last_steps) as f64 / elapsed;
        }
        self.last_wall = Instant::now();
        self.last_steps = sim.step_count;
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

/// Fills the pan and lets the bed settle, logging every interval.
fn prepare_bed(
    sim: &mut Simulation,
    log: &mut DiagnosticsLog,
    bar: &ProgressBar,
) -> anyhow::Result<()> {
    bar.set_prefix("fill/settle");
    let mut observe = |s: &Simulation| {
        log.record(s);
        bar.set_message(format!(
            "{} tablets, t = {:.2} s, {:.0} steps/s",
            s.tablets.len(),
            s.time_s,
            log.steps_per_s
        ));
        bar.tick();
    };
    sim.fill(&mut observe)?;
    let settled = sim.settle(&mut observe);
    if !settled {
        bar.println(format!(
            "warning: the bed did not meet the settling criterion within dem.settle.max_time_s = {} s; rotating anyway",
            sim.dem.settle.max_time_s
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
    bar: &ProgressBar,
) -> anyhow::Result<Simulation> {
    let text = std::fs::read(path)
        .with_context(|| format!("cannot read the bed file {}", path.display()))?;
    let mut sim: Simulation = serde_json::from_slice(&text).with_context(|| {
        format!(
            "{} is not a bed written by `pancoat simulate --save-bed`",
            path.display()
        )
    })?;
    bar.set_prefix("carry over");
    sim.carry_over(setup, &mut |s: &Simulation| {
        log.record(s);
        bar.set_message(format!("t = {:.3} s, dt {:e} s", s.time_s, s.dt_s));
        bar.tick();
    })
    .with_context(|| format!("cannot start from the bed {}", path.display()))?;
    Ok(sim)
}

/// Rotates the pan for `duration_s`, writing a frame every output interval.
fn rotate(
    sim: &mut Simulation,
    out: &Path,
    header: &TrajectoryHeader,
    duration_s: f64,
    log: &mut DiagnosticsLog,
    bar: &ProgressBar,
) -> anyhow::Result<()> {
    let path = out.join("trajectory.pctraj");
    let mut writer = TrajectoryWriter::create(&path, header)?;
    sim.start_rotation();
    let per_frame = sim.steps_per_output();
    let frames = (duration_s / (per_frame as f64 * sim.dt_s)).round() as u64;
    bar.set_prefix("rotate");
    bar.set_length(frames.max(1));
    bar.set_position(0);
    bar.reset_eta();
    writer.append(&frame(sim))?;
    log.record(sim);
    for k in 1..=frames {
        sim.run_steps(per_frame);
        writer.append(&frame(sim))?;
        log.record(sim);
        bar.set_position(k);
        bar.set_message(format!(
            "t = {:.2} / {duration_s} s, {:.0} steps/s",
            sim.rotation_time_s().unwrap_or(0.0),
            log.steps_per_s
        ));
    }
    writer.finish()?;
    Ok(())
}

/// The frame of the current state: mesh-frame poses and velocities.
fn frame(sim: &Simulation) -> Frame {
    Frame {
        time_s: sim.rotation_time_s().unwrap_or(0.0),
        poses: sim.poses(),
        velocities: Some(sim.tablets.velocity.clone()),
        angular_velocities: Some(sim.tablets.angular_velocity.clone()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use pancoat_trajectory::TrajectoryReader;

    #[test]
    fn simulate_writes_frames_from_the_start_of_rotation() {
        let out =
            std::env::temp_dir().join(format!("pancoat-simulate-test-{}", std::process::id()));
        let args = SimulateArgs {
            config: None,
            out: out.clone(),
            tablets: Some(30),
            duration: Some(0.1),
            shape: Some("flat".into()),
            seed: Some(4),
            preset: None,
            save_bed: None,
            bed: None,
            quiet: true,
        };
        run(args).expect("simulate runs");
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
            preset: None,
            save_bed: None,
            bed: None,
            quiet: true,
        };
        let error = run(args).expect_err("too many tablets");
        assert!(error.to_string().contains("tablets.count"), "{error}");
        assert!(!out.exists());
    }
}
