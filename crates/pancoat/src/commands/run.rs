//! `pancoat run [CONFIG.toml] --out DIR`: the main job. Fill, settle and
//! rotate the pan (DEM), coat the trajectory with every spray set-up of the
//! config, analyse, and write `coating.json`, `results.json` and
//! `report.html`.

use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::Context;
use clap::Args;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use pancoat_coating::{CoatingResults, SpraySetup};
use pancoat_dem::Preset;

use super::coat::{coat_frames, write_coating_files, FrameSource};
use super::simulate::{simulate_study, SimulationOutcome};
use crate::config::StudyConfig;
use crate::report::{write_report, BedSnapshot, Provenance, RayCountPoint, ReportInput};

/// Arguments of `pancoat run`.
#[derive(Debug, Args)]
pub struct RunArgs {
    /// Study config (TOML); default: the study's set-up (1000 biconvex
    /// tablets, Table 2, spray angles 30 and 60 degrees).
    pub config: Option<PathBuf>,
    /// Output folder.
    #[arg(long)]
    pub out: PathBuf,
    /// `quick` (reduced stiffness; the default) or `paper` (E 5 GPa, dt
    /// 1e-6 s, 60 s, as the study; hours).
    #[arg(long, value_parser = ["quick", "paper"])]
    pub preset: Option<String>,
    /// Number of tablets (overrides `tablets.count`).
    #[arg(long)]
    pub tablets: Option<usize>,
    /// Rotating time, s (overrides `dem.duration_s`).
    #[arg(long, value_name = "SECONDS")]
    pub duration: Option<f64>,
    /// Seed of the random filling (overrides `seed`).
    #[arg(long)]
    pub seed: Option<u64>,
    /// Reuse `DIR/trajectory.pctraj` when it exists instead of simulating.
    #[arg(long)]
    pub reuse_trajectory: bool,
    /// No progress bars (for scripts).
    #[arg(long)]
    pub quiet: bool,
}

/// Rays per frame of the Fig. A1 study (on cheap extra set-ups).
const RAY_STUDY_COUNTS: [u32; 5] = [6, 20, 60, 200, 600];

/// Pixels across of the ray-study set-ups (their image is not used).
const RAY_STUDY_PIXELS: u32 = 40;

/// Runs `pancoat run`.
pub fn run(args: RunArgs) -> anyhow::Result<()> {
    let config = load_config(&args)?;
    run_study(&config, &args.out, args.reuse_trajectory, args.quiet)?;
    Ok(())
}

/// The whole pipeline for `config` into `out`: DEM (unless `reuse` finds a
/// trajectory there), coating, `coating.json`, `results.json`, `report.html`.
/// Returns the coating results of the configured set-ups.
pub fn run_study(
    config: &StudyConfig,
    out: &Path,
    reuse: bool,
    quiet: bool,
) -> anyhow::Result<CoatingResults> {
    let started = Instant::now();
    let setups = config.spray_setups()?;
    for setup in &setups {
        setup
            .validate(Some(&config.pan_record()))
            .context("in the config's [[spray]] set-ups")?;
    }
    std::fs::create_dir_all(out)
        .with_context(|| format!("cannot create the output folder {}", out.display()))?;
    let mut stage_wall_s = Vec::new();
    let existing = out.join("trajectory.pctraj");
    let outcome = if reuse && existing.exists() {
        eprintln!("reusing {}", existing.display());
        None
    } else {
        let t = Instant::now();
        let outcome = simulate_study(config, out, quiet)?;
        stage_wall_s.push(("DEM".to_string(), t.elapsed().as_secs_f64()));
        Some(outcome)
    };
    let trajectory = outcome.as_ref().map_or(existing, |o| o.trajectory.clone());
    let t = Instant::now();
    let coated = coat(&trajectory, &setups, quiet)?;
    stage_wall_s.push(("coating".to_string(), t.elapsed().as_secs_f64()));
    write_coating_files(out, &trajectory.display().to_string(), &coated.main)?;
    let tablet = config.build_tablet()?;
    let t = Instant::now();
    let provenance = provenance(config, outcome.as_ref(), &coated, stage_wall_s);
    let input = ReportInput {
        provenance,
        tablet: &tablet,
        pan: config.pan_record(),
        coating: &coated.main,
        snapshots: coated.snapshots,
        ray_study: coated.ray_study,
    };
    write_report(out, &input)?;
    if !quiet {
        eprintln!("report written in {:.1} s", t.elapsed().as_secs_f64());
    }
    print_summary(out, &coated.main, started.elapsed().as_secs_f64());
    Ok(coated.main)
}

fn load_config(args: &RunArgs) -> anyhow::Result<StudyConfig> {
    let mut config = match &args.config {
        Some(path) => StudyConfig::load(path)?,
        None => StudyConfig::default(),
    };
    if let Some(preset) = &args.preset {
        config.dem.preset = if preset == "paper" {
            Preset::Paper
        } else {
            Preset::Quick
        };
    }
    if let Some(count) = args.tablets {
        config.tablets.count = count;
    }
    if let Some(duration) = args.duration {
        config.dem.duration_s = Some(duration);
    }
    if let Some(seed) = args.seed {
        config.seed = seed;
    }
    config.validate()?;
    Ok(config)
}

/// What the coating pass produced.
struct Coated {
    main: CoatingResults,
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

fn coat(trajectory: &Path, setups: &[SpraySetup], quiet: bool) -> anyhow::Result<Coated> {
    let mut source = FrameSource::native(trajectory)?;
    let count = source.frame_count();
    let main_count = setups.len();
    let mut all = setups.to_vec();
    all.extend(ray_study_setups(setups));
    let pictured = snapshot_frames(count);
    let bar = stage_bar("coating", count as u64, quiet);
    let mut snapshots = Vec::new();
    let coater = coat_frames(
        &mut source,
        trajectory,
        all,
        None,
        |index, frame, coater| {
            if pictured.contains(&index) {
                let thickness_m = (0..main_count)
                    .map(|k| coater.thickness(k).to_vec())
                    .collect();
                snapshots.push(BedSnapshot {
                    time_s: frame.time_s,
                    poses: frame.poses.clone(),
                    thickness_m,
                });
            }
            bar.inc(1);
            Ok(())
        },
    )?;
    bar.finish_and_clear();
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
        main: results,
        snapshots,
        ray_study,
    })
}

/// A progress bar on stderr with ETA (hidden with `quiet`).
pub fn stage_bar(stage: &str, total: u64, quiet: bool) -> ProgressBar {
    let bar = ProgressBar::with_draw_target(Some(total), ProgressDrawTarget::stderr());
    if quiet {
        bar.set_draw_target(ProgressDrawTarget::hidden());
    }
    if let Ok(style) =
        ProgressStyle::with_template("{prefix:>8} [{bar:40}] {pos}/{len} frames, ETA {eta}")
    {
        bar.set_style(style.progress_chars("=> "));
    }
    bar.set_prefix(stage.to_string());
    bar
}

fn provenance(
    config: &StudyConfig,
    outcome: Option<&SimulationOutcome>,
    coated: &Coated,
    stage_wall_s: Vec<(String, f64)>,
) -> Provenance {
    let rotating_time_s = coated.main.frames as f64 * coated.main.frame_interval_s;
    Provenance {
        pancoat_version: env!("CARGO_PKG_VERSION").to_string(),
        seed: config.seed,
        config_hash: config.hash(),
        preset: config.dem.preset.name().to_string(),
        dem_note: outcome
            .map(|o| o.stiffness_note.clone())
            .unwrap_or_else(|| "trajectory reused".into()),
        rotating_time_s,
        stage_wall_s,
    }
}

fn print_summary(out: &Path, results: &CoatingResults, wall_s: f64) {
    for s in &results.setups {
        let m = &s.main;
        println!(
            "spray {:>5.1} deg: thickness ratio {:.3}, alpha {:.3}, normalised sample ratio {:.3} (cylinder) {:.3} (cone), \
             RSD {:.4} (Eq. 9) {:.4} (Eq. 12), inter-tablet CoV {:.3}",
            s.spray_angle_deg,
            m.thickness_ratio,
            m.projected_area_ratio,
            m.normalised_sample_ratio_cylinder,
            m.normalised_sample_ratio_cone,
            m.rsd_average_tablet,
            m.rsd_cap_band,
            m.inter_tablet_cov
        );
    }
    println!(
        "done in {:.0} s: {} (report), {} (numbers), {} (trajectory)",
        wall_s,
        out.join("report.html").display(),
        out.join("results.json").display(),
        out.join("trajectory.pctraj").display()
    );
}
