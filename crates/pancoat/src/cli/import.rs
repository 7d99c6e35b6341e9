//! The flags that say how to read trajectories from other codes, shared by
//! `pancoat coat`, `sweep`, `trajectory` and `export` (resolved by
//! [`pancoat::study::import`]).

use std::path::{Path, PathBuf};

use clap::Args;
pub use pancoat::study::import::mesh_file_tablet;
use pancoat::study::import::ImportSettings;
use pancoat_trajectory::{
    is_dump, load_trajectory_with_report, save_trajectory, stream_dump_to_pctraj, ImportOptions,
    ImportReport, InputFormat, OutputFormat,
};

/// How to read trajectories from other codes. Each flag may also come from
/// `--import-config FILE` (TOML, same names with `_`; flags win).
#[derive(Debug, Args, Clone)]
pub struct ImportArgs {
    /// A TOML file of import settings: `from`, `template` (relative to the
    /// TOML file), `timestep_s`, `unit_scale`, `pan_axis`, `gravity`,
    /// `pan_centre = [x, y, z]`, `shape`, `[pan] radius_m length_m speed_rpm`.
    #[arg(long, value_name = "FILE")]
    pub import_config: Option<PathBuf>,
    /// Force the input format (`pctraj`, `csv`, `dump`) instead of
    /// recognising it from the content.
    #[arg(long = "from", value_name = "FORMAT")]
    pub from: Option<String>,
    /// The clump template of a per-sphere dump: lines `x y z r` in the dump's
    /// length units, in the tablet's mesh frame.
    #[arg(long, value_name = "FILE")]
    pub template: Option<PathBuf>,
    /// Seconds per step, for dumps that carry step numbers.
    #[arg(long, value_name = "SECONDS")]
    pub timestep: Option<f64>,
    /// Metres per source length unit (e.g. 0.001 for a dump in mm; default 1).
    #[arg(long, value_name = "METRES")]
    pub unit_scale: Option<f64>,
    /// The source's pan axis, mapped onto pancoat's +z: x, y, z, -x, ...
    /// (default z).
    #[arg(long, allow_hyphen_values = true)]
    pub pan_axis: Option<String>,
    /// The source's gravity direction, mapped onto pancoat's -y (default -y).
    #[arg(long, allow_hyphen_values = true)]
    pub gravity: Option<String>,
    /// The source's pan centre `X,Y,Z` (source units), mapped onto the
    /// origin (default 0,0,0).
    #[arg(long, allow_hyphen_values = true, value_name = "X,Y,Z")]
    pub pan_centre: Option<String>,
    /// The tablet shape: a built-in name (biconvex, flat, ellipse, star) or
    /// an STL/OBJ file in mm. Default: for a per-sphere dump the built-in
    /// nearest the template's size, otherwise flat.
    #[arg(long, value_name = "NAME|FILE")]
    pub shape: Option<String>,
    /// The pan, recorded in the header: `RADIUS_M,LENGTH_M,RPM`.
    #[arg(long, value_name = "R,L,RPM")]
    pub pan: Option<String>,
}

impl ImportArgs {
    /// The library's import options (flags over the TOML file over defaults).
    pub fn options(&self) -> anyhow::Result<ImportOptions> {
        self.settings().options()
    }

    /// The flags as the library's import settings.
    pub fn settings(&self) -> ImportSettings {
        ImportSettings {
            import_config: self.import_config.clone(),
            from: self.from.clone(),
            template: self.template.clone(),
            timestep: self.timestep,
            unit_scale: self.unit_scale,
            pan_axis: self.pan_axis.clone(),
            gravity: self.gravity.clone(),
            pan_centre: self.pan_centre.clone(),
            shape: self.shape.clone(),
            pan: self.pan.clone(),
        }
    }
}

/// Converts `input` (any format `import` reads) to `output` (`.pctraj` or
/// `.csv`, by its extension), streaming a dump into a `.pctraj` one
/// snapshot at a time; prints the import's report and returns the header.
pub fn convert_trajectory(
    input: &Path,
    output: &Path,
    import: &ImportArgs,
) -> anyhow::Result<pancoat_trajectory::TrajectoryHeader> {
    let options = import.options()?;
    let to_native = OutputFormat::from_path(output)? == OutputFormat::Native;
    let (header, frames, report) = if to_native && is_dump(input, &options)? {
        // A dump of a production pan may not fit in memory: one snapshot
        // at a time.
        stream_dump_to_pctraj(input, &options, output)?
    } else {
        let (header, frames, report) = load_trajectory_with_report(input, &options)?;
        save_trajectory(output, &header, &frames)?;
        (header, frames.len(), report)
    };
    print_report(&report);
    eprintln!(
        "wrote {} ({frames} frames, {} tablets)",
        output.display(),
        header.tablet_count()
    );
    Ok(header)
}

/// Prints what an import found: the rigid fit's residuals, the shape, a
/// cut-off file.
pub fn print_report(report: &ImportReport) {
    if let Some(fit) = &report.fit {
        eprintln!(
            "rigid fit of the template: RMS residual max {:.3e} m (frame {}, tablet {}), mean {:.3e} m",
            fit.max_rms_residual_m, fit.worst.0, fit.worst.1, fit.mean_rms_residual_m
        );
        if fit.reordered_bodies > 0 {
            eprintln!(
                "note: {} bodies had sphere ids out of template order and were matched by position",
                fit.reordered_bodies
            );
        }
    }
    if report.format != InputFormat::Native {
        eprintln!("shape: {}", report.shape_note);
    }
    if let Some(t) = &report.truncation {
        eprintln!(
            "note: the file is cut off after {} whole frames (a killed run?); using those",
            t.whole_frames
        );
    }
}
