//! The report: `results.json` with every number, and a self-contained
//! `report.html` (figures inline as SVG and PNG, opens offline).

mod charts;
pub mod design;
mod figure;
mod page;
mod pictures;
pub mod plots;
pub mod render;
mod tables;

use std::path::Path;

use anyhow::{Context, Result};
use pancoat_geometry::io::write_atomically;
use pancoat_geometry::{Pose, Tablet};
use serde::Serialize;

use crate::study::RunResults;

/// Where the numbers came from.
#[derive(Debug, Clone, Serialize)]
pub struct Provenance {
    /// pancoat's version.
    pub pancoat_version: String,
    /// The run's seed.
    pub seed: u64,
    /// Hash of the configuration (hex).
    pub config_hash: String,
    /// The preset (`quick`, `paper`) or `custom`.
    pub preset: String,
    /// Which stiffness and time step the DEM used, in words.
    pub dem_note: String,
    /// Which DEM made the trajectory: `builtin`, or the engine and version
    /// of a deck's run (`lammps ...`, `liggghts ...`), or the imported file.
    pub dem_engine: String,
    /// Simulated rotating time, s.
    pub rotating_time_s: f64,
    /// Wall-clock seconds per stage (not part of any physics output).
    pub stage_wall_s: Vec<(String, f64)>,
}

/// The state of the bed at one time, for the Fig. 5 pictures.
#[derive(Debug, Clone)]
pub struct BedSnapshot {
    /// Time since the start of rotation, s.
    pub time_s: f64,
    /// Every tablet's pose.
    pub poses: Vec<Pose>,
    /// Per spray set-up, thickness per global triangle ID (m).
    pub thickness_m: Vec<Vec<f64>>,
}

/// Normalised sample ratio against rays per frame (Fig. A1).
#[derive(Debug, Clone, Serialize)]
pub struct RayCountPoint {
    /// Spray angle of the set-up, degrees.
    pub spray_angle_deg: f64,
    /// Rays of each type per frame.
    pub rays_per_frame: u32,
    /// (m_c / m_b) / beta of the cylinder rays (Eq. 7).
    pub normalised_sample_ratio_cylinder: f64,
    /// (m_c / m_b) / beta of the cone rays (Eq. 7).
    pub normalised_sample_ratio_cone: f64,
}

/// A tablet's summary: one row of `pancoat shapes`, its JSON object with
/// `--json`, and the `tablet` entry of a run's `results.json`.
#[derive(Debug, Clone, Serialize)]
pub struct ShapeRow {
    /// The tablet's name.
    pub name: String,
    /// Its dimensions in words, or `imported`.
    pub dimensions_mm: String,
    /// Triangles of its mesh.
    pub triangles: usize,
    /// Spheres of its clump.
    pub spheres: usize,
    /// Volume, mm^3.
    pub volume_mm3: f64,
    /// Mass, mg.
    pub mass_mg: f64,
    /// Cap area, mm^2.
    pub cap_area_mm2: f64,
    /// Band area, mm^2.
    pub band_area_mm2: f64,
    /// beta (Eq. 11).
    pub cap_band_area_ratio: f64,
    /// The clump's volume error relative to the mesh's.
    pub clump_volume_error: f64,
    /// The fraction of the mesh's volume the clump covers.
    pub clump_coverage: f64,
    /// The largest gap between the surface and the clump, mm.
    pub clump_max_deviation_mm: f64,
    /// The RMS gap between the surface and the clump, mm.
    pub clump_rms_deviation_mm: f64,
    /// The largest gap between the mid-height outline and the clump, mm.
    pub clump_rim_recess_mm: f64,
    /// The smallest and largest sphere radius of the clump, mm.
    pub clump_radius_range_mm: [f64; 2],
    /// The shape's default sphere count (`pancoat shapes`; absent in a run's
    /// results, whose `spheres` is the count it used).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub default_spheres: Option<usize>,
}

impl ShapeRow {
    /// The summary of `tablet`, in mm, mg and mm^2.
    pub fn of(tablet: &Tablet) -> Self {
        let areas = tablet.areas();
        ShapeRow {
            name: tablet.name.clone(),
            dimensions_mm: tablet
                .shape
                .as_ref()
                .map(|s| s.dimensions())
                .unwrap_or_else(|| "imported".into()),
            triangles: tablet.mesh.triangle_count(),
            spheres: tablet.clump.spheres.len(),
            volume_mm3: tablet.mass.volume_m3 * 1e9,
            mass_mg: tablet.mass.mass_kg * 1e6,
            cap_area_mm2: areas.cap_m2 * 1e6,
            band_area_mm2: areas.band_m2 * 1e6,
            cap_band_area_ratio: areas.cap_band_ratio(),
            clump_volume_error: tablet.clump.volume_error,
            clump_coverage: tablet.clump.coverage,
            clump_max_deviation_mm: tablet.clump.max_surface_deviation_m * 1e3,
            clump_rms_deviation_mm: tablet.clump.rms_surface_deviation_m * 1e3,
            clump_rim_recess_mm: tablet.clump.rim_recess_m * 1e3,
            clump_radius_range_mm: radius_range_mm(&tablet.clump.spheres),
            default_spheres: None,
        }
    }

    /// The same row, naming the shape's default sphere count.
    pub fn with_default_spheres(mut self, spheres: usize) -> Self {
        self.default_spheres = Some(spheres);
        self
    }

    /// The rows of the four built-in tablets (`pancoat shapes`), each with
    /// a clump of `sphere_count` spheres (`None`: the shape's default) whose
    /// smallest sphere is `min_radius_fraction` of the inscribed sphere.
    pub fn builtin(sphere_count: Option<usize>, min_radius_fraction: f64) -> Result<Vec<Self>> {
        pancoat_geometry::builtin_tablets()
            .iter()
            .map(|builtin| {
                let clump = pancoat_geometry::ClumpOptions {
                    sphere_count: sphere_count.unwrap_or(builtin.spheres),
                    min_radius_fraction,
                    ..pancoat_geometry::ClumpOptions::default()
                };
                let tablet = builtin
                    .build_with(clump)
                    .with_context(|| format!("building the {} tablet", builtin.name))?;
                Ok(ShapeRow::of(&tablet).with_default_spheres(builtin.spheres))
            })
            .collect()
    }
}

fn radius_range_mm(spheres: &[pancoat_geometry::ClumpSphere]) -> [f64; 2] {
    let radii = spheres.iter().map(|s| s.radius * 1e3);
    [
        radii.clone().fold(f64::INFINITY, f64::min),
        radii.fold(0.0, f64::max),
    ]
}

/// The pan's cross-section at mid-length, as the report draws it.
#[derive(Debug, Clone)]
pub struct PanSection {
    /// The walls' outline at `z = 0` in the pan's own frame (pieces, m),
    /// or empty for the exact cylinder (drawn as its circle).
    pub outline_m: Vec<[glam::DVec2; 2]>,
    /// Radius of the exact cylinder (or of the mesh's envelope), m.
    pub radius_m: f64,
    /// Angular speed while rotating, rad/s (the pan's frame has turned by
    /// this times the time since the start of rotation).
    pub omega_rad_s: f64,
}

impl PanSection {
    /// The section of a pan's walls (mesh or exact) at `z = 0`.
    pub fn of(
        pan: &pancoat_dem::PanConfig,
        record: &pancoat_trajectory::PanRecord,
    ) -> Result<Self> {
        let outline_m = match pancoat_dem::pan::pan_mesh(pan)? {
            Some(mesh) => mesh
                .section(0.0)
                .into_iter()
                .map(|[p, q]| [p.truncate(), q.truncate()])
                .collect(),
            None => Vec::new(),
        };
        Ok(PanSection {
            outline_m,
            radius_m: record.radius_m,
            omega_rad_s: pan.omega_rad_s(),
        })
    }
}

/// Everything the report shows.
#[derive(Debug)]
pub struct ReportInput<'a> {
    /// The numbers of `results.json`.
    pub results: &'a RunResults,
    /// The tablet (its mesh is drawn).
    pub tablet: &'a Tablet,
    /// Bed snapshots at a few times.
    pub snapshots: &'a [BedSnapshot],
    /// The pan's walls, to draw the bed in them (`None`: not known, e.g.
    /// a trajectory from another code).
    pub pan: Option<&'a PanSection>,
    /// With replicas, each replica's own results (their spread is drawn);
    /// empty for one run.
    pub replicas: &'a [RunResults],
}

/// Writes `results.json` and `report.html` into `dir`.
pub fn write_report(dir: &Path, input: &ReportInput<'_>) -> Result<()> {
    let text = serde_json::to_string_pretty(input.results).context("serialising results.json")?;
    write_atomically(&dir.join("results.json"), text.as_bytes())?;
    let html = page::html(input)?;
    write_atomically(&dir.join("report.html"), html.as_bytes())?;
    Ok(())
}
