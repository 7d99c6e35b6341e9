//! The report: a self-contained `report.html` (figures inline as SVG and
//! PNG, opens offline) of a run's results ([`crate::results`]).

mod charts;
pub mod design;
mod figure;
mod page;
mod pictures;
pub mod plots;
pub mod render;
mod tables;

use std::path::Path;

use anyhow::Result;
use pancoat_geometry::io::write_atomically;
use pancoat_geometry::{Pose, Tablet};

use crate::results::RunResults;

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
    /// The section at `z = 0` of a pan's walls: its `mesh` (`None` for the
    /// exact cylinder), the pan's size and speed from `record`.
    pub fn of(
        mesh: Option<&pancoat_geometry::pan::PanMesh>,
        record: &pancoat_trajectory::PanRecord,
    ) -> Self {
        let outline_m = mesh.map_or_else(Vec::new, |mesh| {
            mesh.section(0.0)
                .into_iter()
                .map(|[p, q]| [p.truncate(), q.truncate()])
                .collect()
        });
        PanSection {
            outline_m,
            radius_m: record.radius_m,
            omega_rad_s: record.speed_rpm * std::f64::consts::TAU / 60.0,
        }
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

/// Writes `report.html` into `dir` (the study writes `results.json`,
/// [`crate::results::write_results_json`]).
pub fn write_report(dir: &Path, input: &ReportInput<'_>) -> Result<()> {
    let html = page::html(input)?;
    write_atomically(&dir.join("report.html"), html.as_bytes())?;
    Ok(())
}
