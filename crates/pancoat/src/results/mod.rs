//! The numbers of a run, `results.json`: a leaf that the study writes and
//! the report reads ([`RunResults`] and its parts), with those of a sweep
//! ([`sweep`]) and of a design ([`design`]).

use std::path::Path;

use anyhow::{Context, Result};
use pancoat_coating::analysis::PowerLaw;
use pancoat_coating::CoatingResults;
use pancoat_geometry::io::write_atomically;
use pancoat_geometry::Tablet;
use pancoat_trajectory::PanRecord;
use serde::Serialize;

pub mod design;
pub mod sweep;
pub mod timing;

pub use timing::{StageTimes, Stopwatch, TimedStage};

/// Which runs a study's numbers are the mean of (`results.json`, key
/// `replicas`).
#[derive(Debug, Clone, Serialize)]
pub struct ReplicaRuns {
    /// Replicas.
    pub count: usize,
    /// Their filling seeds.
    pub seeds: Vec<u64>,
    /// Their folders, relative to the study's.
    pub folders: Vec<String>,
    /// How each quantity's standard error combines the replicas, in words.
    pub combination: String,
}

/// What a run produced: the numbers of `results.json`.
#[derive(Debug, Clone, Serialize)]
pub struct RunResults {
    /// With replicas: which beds the numbers are the mean of (absent for
    /// one run). Every set-up of `coating` then holds the replicas' mean
    /// and, under `replicas`, each quantity over them.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub replicas: Option<ReplicaRuns>,
    /// Where the numbers came from.
    pub provenance: Provenance,
    /// The tablet's summary.
    pub tablet: ShapeRow,
    /// The pan.
    pub pan: PanRecord,
    /// The coating of every configured spray set-up.
    pub coating: CoatingResults,
    /// Normalised sample ratio against rays per frame (Fig. A1).
    pub ray_study: Vec<RayCountPoint>,
    /// The fit `CoV = a t^b` of each set-up's inter-tablet CoV (Fig. 8),
    /// over t >= 1 s.
    pub inter_tablet_cov_fit: Vec<Option<PowerLaw>>,
}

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
    pub stage_wall_s: StageTimes,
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

/// Writes `results` as `dir/results.json` (pretty JSON, atomically).
pub fn write_results_json(dir: &Path, results: &RunResults) -> Result<()> {
    let text = serde_json::to_string_pretty(results).context("serialising results.json")?;
    Ok(write_atomically(
        &dir.join("results.json"),
        text.as_bytes(),
    )?)
}
