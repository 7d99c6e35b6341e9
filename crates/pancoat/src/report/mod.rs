//! The report: `results.json` with every number, and a self-contained
//! `report.html` (figures inline as SVG and PNG, opens offline).

pub mod figures;
pub mod plots;
pub mod render;

use std::path::Path;

use anyhow::{Context, Result};
use pancoat_coating::CoatingResults;
use pancoat_geometry::{Pose, Tablet};
use pancoat_trajectory::PanRecord;
use serde::Serialize;

use crate::commands::shapes::ShapeRow;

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

/// A power law `y = a t^b` fitted in log-log space.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct PowerLaw {
    /// Prefactor a.
    pub prefactor: f64,
    /// Exponent b (about -0.5 for random coating trials).
    pub exponent: f64,
}

/// Everything the report shows.
#[derive(Debug)]
pub struct ReportInput<'a> {
    /// Provenance.
    pub provenance: Provenance,
    /// The tablet.
    pub tablet: &'a Tablet,
    /// The pan.
    pub pan: PanRecord,
    /// The coating results, one per configured spray set-up.
    pub coating: &'a CoatingResults,
    /// Bed snapshots at a few times.
    pub snapshots: Vec<BedSnapshot>,
    /// The ray-count study.
    pub ray_study: Vec<RayCountPoint>,
}

/// Fits `y = a t^b` to the points with positive t and y (least squares on
/// logarithms); `None` with fewer than three such points.
pub fn fit_power_law(points: &[(f64, f64)]) -> Option<PowerLaw> {
    let logs: Vec<(f64, f64)> = points
        .iter()
        .filter(|(t, y)| *t > 0.0 && *y > 0.0 && t.is_finite() && y.is_finite())
        .map(|(t, y)| (t.ln(), y.ln()))
        .collect();
    if logs.len() < 3 {
        return None;
    }
    let n = logs.len() as f64;
    let (sx, sy) = logs
        .iter()
        .fold((0.0, 0.0), |(a, b), (x, y)| (a + x, b + y));
    let (mx, my) = (sx / n, sy / n);
    let sxx: f64 = logs.iter().map(|(x, _)| (x - mx).powi(2)).sum();
    let sxy: f64 = logs.iter().map(|(x, y)| (x - mx) * (y - my)).sum();
    if sxx <= 0.0 {
        return None;
    }
    let exponent = sxy / sxx;
    Some(PowerLaw {
        prefactor: (my - exponent * mx).exp(),
        exponent,
    })
}

/// The machine-readable results (`results.json`).
#[derive(Debug, Serialize)]
struct ResultsJson<'a> {
    provenance: &'a Provenance,
    tablet: ShapeRow,
    pan: PanRecord,
    coating: &'a CoatingResults,
    ray_study: &'a [RayCountPoint],
    inter_tablet_cov_fit: Vec<Option<PowerLaw>>,
}

/// The inter-tablet CoV fit of each set-up (over t >= 1 s).
pub fn cov_fits(coating: &CoatingResults) -> Vec<Option<PowerLaw>> {
    coating
        .setups
        .iter()
        .map(|s| {
            let points: Vec<(f64, f64)> = s
                .series
                .time_s
                .iter()
                .zip(&s.series.inter_tablet_cov)
                .filter(|(t, _)| **t >= 1.0)
                .map(|(t, c)| (*t, *c))
                .collect();
            fit_power_law(&points)
        })
        .collect()
}

/// Writes `results.json` and `report.html` into `dir`.
pub fn write_report(dir: &Path, input: &ReportInput<'_>) -> Result<()> {
    let fits = cov_fits(input.coating);
    let json = ResultsJson {
        provenance: &input.provenance,
        tablet: ShapeRow::of(input.tablet),
        pan: input.pan,
        coating: input.coating,
        ray_study: &input.ray_study,
        inter_tablet_cov_fit: fits.clone(),
    };
    let text = serde_json::to_string_pretty(&json).context("serialising results.json")?;
    pancoat_geometry::io::write_atomically(&dir.join("results.json"), text.as_bytes())?;
    let html = figures::html(input, &fits)?;
    pancoat_geometry::io::write_atomically(&dir.join("report.html"), html.as_bytes())?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn power_law_fit_recovers_exponent_and_prefactor() {
        let points: Vec<(f64, f64)> = (1..50)
            .map(|i| (i as f64, 0.7 * (i as f64).powf(-0.5)))
            .collect();
        let fit = fit_power_law(&points).expect("fits");
        assert!((fit.exponent + 0.5).abs() < 1e-12 && (fit.prefactor - 0.7).abs() < 1e-12);
        assert!(fit_power_law(&points[..2]).is_none());
    }
}
