//! `pancoat design [CONFIG.toml] --out DIR`: the best spray angle over a
//! grid of pan speeds, fills, tablet shapes and frictions (see
//! [`pancoat::study::design`]); `results.json`, `design.csv` and
//! `report.html`, each point's run in `DIR/points/`. Run it again on the
//! same folder to go on with a design that was stopped.

use std::path::PathBuf;

use anyhow::Context;
use clap::Args;
use pancoat::config::{StudyConfig, StudyOverrides};
use pancoat::report::design::design_html;
use pancoat::study::checkpoint::DEFAULT_CHECKPOINT_EVERY_S;
use pancoat::study::design::design;
use pancoat::study::outputs::{claim_output_folder, DESIGN_OUTPUTS};
use pancoat_dem::Preset;
use pancoat_geometry::io::write_atomically;
use pancoat_geometry::ShapeName;

use crate::cli::terminal::Terminal;
use crate::cli::{checkpoint_interval, parse_angles, preset_parser};

/// Arguments of `pancoat design`.
#[derive(Debug, Args)]
pub struct DesignArgs {
    /// Study config (TOML) with an optional `[design]` grid; default: the
    /// study's set-up and the default grid (10, 20, 30 rpm x 600, 1000
    /// tablets x the four shapes, angles 20 to 70 degrees every 5).
    pub config: Option<PathBuf>,
    /// Output folder (a stopped design in it goes on where it stopped).
    #[arg(long)]
    pub out: PathBuf,
    /// `quick` (the default) or `paper`.
    #[arg(long, value_parser = preset_parser())]
    pub preset: Option<Preset>,
    /// Rotating time of each point, s (overrides `dem.duration_s`).
    #[arg(long, value_name = "SECONDS")]
    pub duration: Option<f64>,
    /// Independent beds per point (seeds `seed`, `seed + 1`, ...): each
    /// point's ratios are their mean, its best angle where the mean crosses
    /// 1 (overrides `replicas`).
    #[arg(long, value_name = "N")]
    pub replicas: Option<usize>,
    /// Pan speeds, rpm, comma-separated (overrides `design.speeds_rpm`).
    #[arg(long, value_name = "RPM,RPM,..", value_delimiter = ',')]
    pub speeds: Vec<f64>,
    /// Tablet counts, comma-separated (overrides `design.tablet_counts`).
    #[arg(long, value_name = "N,N,..", value_delimiter = ',')]
    pub tablets: Vec<usize>,
    /// Tablet shapes, comma-separated (overrides `design.shapes`).
    #[arg(long, value_name = "SHAPE,..", value_delimiter = ',')]
    pub shapes: Vec<ShapeName>,
    /// Friction coefficients, comma-separated (overrides `design.frictions`).
    #[arg(long, value_name = "MU,MU,..", value_delimiter = ',')]
    pub frictions: Vec<f64>,
    /// Spray angles `START:STOP:STEP` in degrees (overrides
    /// `design.spray_angles_deg`); repeat to add more.
    #[arg(long = "spray-angle", value_name = "START:STOP:STEP")]
    pub spray_angles: Vec<String>,
    /// Wall seconds between checkpoints of each point's DEM.
    #[arg(long, value_name = "SECONDS", default_value_t = DEFAULT_CHECKPOINT_EVERY_S)]
    pub checkpoint_every: f64,
    /// Overwrite the design files of an earlier design in the folder (its
    /// points are still reused when their config is the same).
    #[arg(long)]
    pub force: bool,
    /// No progress bars (for scripts).
    #[arg(long)]
    pub quiet: bool,
}

/// Runs `pancoat design`.
pub fn run(args: DesignArgs) -> anyhow::Result<()> {
    let overrides = StudyOverrides {
        preset: args.preset,
        tablet_count: None,
        duration_s: args.duration,
        shape: None,
        seed: None,
        replicas: args.replicas,
        spheres: None,
    };
    let base = match &args.config {
        Some(path) => StudyConfig::load(path)?.with(&overrides),
        None => StudyConfig::default().with(&overrides),
    };
    let mut grid = base.design.clone().unwrap_or_default();
    if !args.speeds.is_empty() {
        grid.speeds_rpm = args.speeds.clone();
    }
    if !args.tablets.is_empty() {
        grid.tablet_counts = args.tablets.clone();
    }
    if !args.shapes.is_empty() {
        grid.shapes = args.shapes.clone();
    }
    if !args.frictions.is_empty() {
        grid.frictions = args.frictions.clone();
    }
    if !args.spray_angles.is_empty() {
        let mut angles = Vec::new();
        for spec in &args.spray_angles {
            angles.extend(parse_angles(spec)?);
        }
        angles.sort_by(f64::total_cmp);
        angles.dedup();
        grid.spray_angles_deg = angles;
    }
    // A stopped design is continued: only the top-level files are claimed.
    let resumable = args.out.join("points").exists();
    claim_output_folder(&args.out, &DESIGN_OUTPUTS, args.force || resumable)?;
    let every = Some(checkpoint_interval(args.checkpoint_every)?);
    let mut progress = Terminal::new(args.quiet);
    let results = design(&base, &grid, &args.out, every, &mut progress)
        .with_context(|| format!("the design in {}", args.out.display()))?;
    let html = design_html(&results)?;
    write_atomically(&args.out.join("report.html"), html.as_bytes())?;
    println!(
        "{:>9} {:>7} {:>8} {:>9} {:>10} {:>16} {:>9}",
        "shape", "rpm", "tablets", "friction", "Froude", "best angle (deg)", "CoV"
    );
    for p in &results.points {
        let best = match (p.best_angle_deg, p.best_angle_uncertainty_deg) {
            (Some(a), Some(u)) => format!("{a:.1} +- {u:.1}"),
            _ => "no crossing".into(),
        };
        println!(
            "{:>9} {:>7} {:>8} {:>9} {:>10.4} {:>16} {:>9}",
            p.spec.shape.as_str(),
            p.spec.speed_rpm,
            p.spec.tablet_count,
            p.spec.friction.map_or("-".into(), |f| f.to_string()),
            p.froude_number,
            best,
            p.inter_tablet_cov_at_best
                .map_or("-".into(), |c| format!("{c:.3}"))
        );
    }
    println!(
        "wrote {} (report), results.json and design.csv",
        args.out.join("report.html").display()
    );
    Ok(())
}
