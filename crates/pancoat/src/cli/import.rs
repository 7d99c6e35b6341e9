//! The flags that say how to read trajectories from other codes, shared by
//! `pancoat coat`, `sweep`, `trajectory` and `export`; and tablets from mesh
//! files.

use std::path::{Path, PathBuf};

use anyhow::{bail, Context};
use clap::Args;
use glam::DVec3;
use pancoat::study::IMPORTED_TABLET_SPHERES;
use pancoat_geometry::{
    ClumpOptions, ImportOptions as MeshImportOptions, ShapeName, Tablet, STUDY_DENSITY_KG_M3,
};
use pancoat_trajectory::{
    is_dump, load_trajectory_with_report, parse_axis, parse_numbers, parse_point, save_trajectory,
    stream_dump_to_pctraj, ImportOptions, ImportReport, InputFormat, OutputFormat, PanRecord,
    ShapeChoice, SourceFrame,
};
use serde::Deserialize;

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

/// The `--import-config` TOML file.
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct ImportConfig {
    from: Option<String>,
    template: Option<PathBuf>,
    timestep_s: Option<f64>,
    unit_scale: Option<f64>,
    pan_axis: Option<String>,
    gravity: Option<String>,
    pan_centre: Option<[f64; 3]>,
    shape: Option<String>,
    pan: Option<PanRecord>,
}

fn read_import_config(path: &Path) -> anyhow::Result<ImportConfig> {
    let text = std::fs::read_to_string(path)
        .with_context(|| format!("reading --import-config {}", path.display()))?;
    let mut config: ImportConfig = toml::from_str(&text)
        .with_context(|| format!("{}: not a valid import config", path.display()))?;
    if let Some(template) = &config.template {
        if template.is_relative() {
            let folder = path.parent().unwrap_or(Path::new("."));
            config.template = Some(folder.join(template));
        }
    }
    Ok(config)
}

impl ImportArgs {
    /// The library's import options (flags over the TOML file over defaults).
    pub fn options(&self) -> anyhow::Result<ImportOptions> {
        let config = match &self.import_config {
            Some(path) => read_import_config(path)?,
            None => ImportConfig::default(),
        };
        let format = match self.from.as_ref().or(config.from.as_ref()) {
            None => None,
            Some(name) => Some(
                InputFormat::parse(name)
                    .with_context(|| format!("--from {name}: use one of pctraj, csv, dump"))?,
            ),
        };
        let timestep = self.timestep.or(config.timestep_s);
        if let Some(dt) = timestep {
            if !(dt > 0.0 && dt.is_finite()) {
                bail!("--timestep {dt}: give a positive number of seconds per step");
            }
        }
        let shape = match self.shape.as_ref().or(config.shape.as_ref()) {
            None => None,
            Some(name) if ShapeName::parse(name).is_some() => {
                Some(ShapeChoice::Builtin(name.clone()))
            }
            Some(file) if Path::new(file).exists() => {
                Some(ShapeChoice::Tablet(Box::new(mesh_file_tablet(
                    Path::new(file),
                    ClumpOptions {
                        sphere_count: IMPORTED_TABLET_SPHERES,
                        ..ClumpOptions::default()
                    },
                    60.0,
                )?)))
            }
            Some(other) => bail!(
                "--shape {other}: not a built-in tablet ({}) nor an existing STL/OBJ file",
                ShapeName::list()
            ),
        };
        let pan_centre = match (&self.pan_centre, config.pan_centre) {
            (Some(text), _) => parse_point(text)?,
            (None, Some(point)) => DVec3::from_array(point),
            (None, None) => DVec3::ZERO,
        };
        let pan = match &self.pan {
            Some(text) => Some(parse_pan(text)?),
            None => config.pan,
        };
        Ok(ImportOptions {
            format,
            template_path: self.template.clone().or(config.template),
            template_spheres: None,
            timestep_s: timestep,
            source_frame: SourceFrame {
                pan_axis: parse_axis(
                    self.pan_axis
                        .as_deref()
                        .or(config.pan_axis.as_deref())
                        .unwrap_or("z"),
                )?,
                gravity: parse_axis(
                    self.gravity
                        .as_deref()
                        .or(config.gravity.as_deref())
                        .unwrap_or("-y"),
                )?,
                pan_centre,
                metres_per_unit: self.unit_scale.or(config.unit_scale).unwrap_or(1.0),
            },
            shape,
            pan,
        })
    }
}

fn parse_pan(text: &str) -> anyhow::Result<PanRecord> {
    let [r, l, rpm] = parse_numbers::<3>(text)
        .map_err(|why| anyhow::anyhow!("--pan {text}: expected RADIUS_M,LENGTH_M,RPM: {why}"))?;
    if !(r > 0.0 && l > 0.0) {
        bail!("--pan {text}: expected a positive radius and length in metres and a speed in rpm");
    }
    Ok(PanRecord {
        radius_m: r,
        length_m: l,
        speed_rpm: rpm,
    })
}

/// Loads a tablet from a closed mesh file in millimetres, with a clump of
/// `spheres` and cap triangles within `cap_angle_deg` of the tablet axis.
pub fn mesh_file_tablet(
    path: &Path,
    clump: ClumpOptions,
    cap_angle_deg: f64,
) -> anyhow::Result<Tablet> {
    if !(0.0..=90.0).contains(&cap_angle_deg) {
        bail!("--cap-angle {cap_angle_deg} is out of range: allowed 0 to 90 degrees");
    }
    let options = MeshImportOptions {
        cap_angle_deg,
        ..MeshImportOptions::default()
    };
    Ok(Tablet::from_mesh_file(
        path,
        options,
        STUDY_DENSITY_KG_M3,
        clump,
    )?)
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
