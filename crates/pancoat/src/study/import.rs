//! How to read trajectories from other codes (a dump's template, units,
//! axes, shape, pan), resolved into the trajectory crate's
//! [`ImportOptions`]: the settings behind the command line's import flags
//! and Python's `open_trajectory`; and tablets from mesh files.

use std::path::{Path, PathBuf};

use anyhow::{bail, Context};
use glam::DVec3;
use pancoat_geometry::{
    ClumpOptions, ImportOptions as MeshImportOptions, ShapeName, Tablet, STUDY_DENSITY_KG_M3,
};
use pancoat_trajectory::{
    parse_axis, parse_numbers, parse_point, ImportOptions, InputFormat, PanRecord, ShapeChoice,
    SourceFrame,
};
use serde::Deserialize;

use crate::study::IMPORTED_TABLET_SPHERES;

/// Import settings as a user gives them (each `None` takes the
/// `import_config` file's value, then the default). The names are the
/// command line's flags (`--pan-axis` is `pan_axis`); errors name them so.
#[derive(Debug, Clone, Default)]
pub struct ImportSettings {
    /// A TOML file of import settings (same names; these fields win).
    pub import_config: Option<PathBuf>,
    /// The input format (`pctraj`, `csv`, `dump`) instead of recognising it.
    pub from: Option<String>,
    /// The clump template of a per-sphere dump (`x y z r` lines).
    pub template: Option<PathBuf>,
    /// Seconds per step, for dumps that carry step numbers.
    pub timestep: Option<f64>,
    /// Metres per source length unit.
    pub unit_scale: Option<f64>,
    /// The source's pan axis, mapped onto pancoat's +z (`x`, `-y`, ...).
    pub pan_axis: Option<String>,
    /// The source's gravity direction, mapped onto pancoat's -y.
    pub gravity: Option<String>,
    /// The source's pan centre `X,Y,Z` in source units.
    pub pan_centre: Option<String>,
    /// A built-in tablet name or an STL/OBJ file in mm.
    pub shape: Option<String>,
    /// The pan `RADIUS_M,LENGTH_M,RPM`.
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

impl ImportSettings {
    /// The trajectory crate's import options (these settings over the
    /// `import_config` file over the defaults).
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
