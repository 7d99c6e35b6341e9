//! Multi-sphere clumps fitted to a tablet mesh, for the DEM (Table 1 of the
//! study: 6 to 14 rigidly joined spheres per tablet; here any count from 1 to
//! 64, so that a result can be shown converged in the count).
//!
//! # Algorithm
//! 1. Sample the solid on a regular grid (points inside by scanline parity)
//!    and the surface at about [`SURFACE_SAMPLES`] area-weighted points.
//! 2. Every grid point on a coarser sub-grid is a candidate centre, with the
//!    largest radius that keeps its sphere inside the mesh (its distance to
//!    the surface); candidates below the smallest radius allowed are
//!    dropped. So no sphere ever sticks out of the true shape, and every
//!    sphere touches it.
//! 3. Choose the centres whose spheres' envelope follows the surface most
//!    closely: the least area-weighted mean square gap between the surface
//!    and the clump (greedy, swaps, then a pattern search off the grid; see
//!    `fit.rs`). A tablet symmetric about its mid-plane gets a symmetric
//!    clump, in one layer or in mirrored layers as the fit finds best.
//!
//! The clump's volume error, coverage, largest and RMS surface gap, and rim
//! recess are reported ([`Clump`]); mass and inertia for the DEM always come
//! from the mesh, not the clump.

mod fit;
mod solid;
mod surface;

use glam::DVec3;
use serde::{Deserialize, Serialize};

use crate::mesh::TabletMesh;
use crate::GeometryError;

pub use solid::distance_to_triangles;

/// Surface points the fit follows and the assessment measures.
pub const SURFACE_SAMPLES: usize = 6000;

/// One sphere of a clump, in the tablet frame (metres).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ClumpSphere {
    /// Centre in the tablet frame, m.
    pub centre: DVec3,
    /// Radius, m.
    pub radius: f64,
}

/// Settings of the clump fit.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ClumpOptions {
    /// Number of spheres (the study uses 6 to 14).
    pub sphere_count: usize,
    /// Sample grid cells across the tablet's largest dimension.
    pub grid_cells: usize,
    /// The smallest sphere allowed, as a fraction of the largest sphere that
    /// fits inside the tablet (its inscribed sphere), in (0, 1]. Small
    /// spheres follow edges more closely but shorten the Rayleigh time that
    /// bounds the DEM's time step (`docs/tablets.md`).
    #[serde(default = "default_min_radius_fraction")]
    pub min_radius_fraction: f64,
}

/// The default smallest sphere: 0.8 of the inscribed sphere's radius, which
/// keeps the study's time step (1e-6 s at 5 GPa) and the quick preset's
/// (2.5e-5 s at 5 MPa) within 30 % of the Rayleigh time for every built-in
/// tablet.
pub const DEFAULT_MIN_RADIUS_FRACTION: f64 = 0.8;

fn default_min_radius_fraction() -> f64 {
    DEFAULT_MIN_RADIUS_FRACTION
}

impl Default for ClumpOptions {
    fn default() -> Self {
        ClumpOptions {
            sphere_count: 7,
            grid_cells: 40,
            min_radius_fraction: DEFAULT_MIN_RADIUS_FRACTION,
        }
    }
}

/// A fitted clump and how well it matches the true shape.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Clump {
    /// The spheres, in the tablet frame.
    pub spheres: Vec<ClumpSphere>,
    /// Volume of the union of the spheres, m^3.
    pub clump_volume_m3: f64,
    /// (clump volume - true volume) / true volume.
    pub volume_error: f64,
    /// Fraction of the true solid inside at least one sphere.
    pub coverage: f64,
    /// The largest distance between the true surface and the clump's
    /// envelope, m: the largest gap from a surface point to the nearest
    /// sphere, or the most a sphere sticks out, whichever is larger.
    #[serde(default)]
    pub max_surface_deviation_m: f64,
    /// Root mean square gap from the surface to the clump (area-weighted), m.
    #[serde(default)]
    pub rms_surface_deviation_m: f64,
    /// The rim recess, m: the largest gap between the tablet's mid-plane
    /// outline (the section z = 0 through the band) and the clump, e.g.
    /// between the ring spheres of a flat tablet.
    #[serde(default)]
    pub rim_recess_m: f64,
    /// How far the spheres stick out of the true shape at most, m (0 for a
    /// fitted clump; a clump read from a file may).
    #[serde(default)]
    pub max_protrusion_m: f64,
}

/// Fits a clump of `options.sphere_count` spheres inside `mesh`.
pub fn fit_clump(mesh: &TabletMesh, options: ClumpOptions) -> Result<Clump, GeometryError> {
    if !(1..=64).contains(&options.sphere_count) {
        return Err(GeometryError::InvalidParameter {
            name: "spheres".into(),
            value: options.sphere_count as f64,
            allowed: "1 to 64 (the study uses 6 to 14)".into(),
        });
    }
    if !(8..=400).contains(&options.grid_cells) {
        return Err(GeometryError::InvalidParameter {
            name: "grid_cells".into(),
            value: options.grid_cells as f64,
            allowed: "8 to 400".into(),
        });
    }
    if !(options.min_radius_fraction > 0.0 && options.min_radius_fraction <= 1.0) {
        return Err(GeometryError::InvalidParameter {
            name: "min_radius_fraction".into(),
            value: options.min_radius_fraction,
            allowed: "above 0 and at most 1".into(),
        });
    }
    let triangles = triangles_of(mesh);
    let grid = solid::SolidGrid::sample(mesh, options.grid_cells);
    let samples = surface::SurfaceSamples::new(mesh, SURFACE_SAMPLES);
    let size = {
        let (lo, hi) = mesh.bounds();
        (hi - lo).max_element()
    };
    let mut mirror = surface::is_mirror_symmetric(&samples, &triangles, 1e-4 * size);
    let inscribed: Vec<ClumpSphere> = grid
        .points
        .iter()
        .zip(&grid.cells)
        .filter(|(_, c)| c.iter().all(|i| i % 2 == 0))
        .map(|(p, _)| ClumpSphere {
            centre: *p,
            radius: distance_to_triangles(*p, &triangles),
        })
        .collect();
    let largest = inscribed.iter().map(|s| s.radius).fold(0.0, f64::max);
    let min_radius_m = options.min_radius_fraction * largest * (1.0 - 1e-9);
    let on_mid_plane = |s: &ClumpSphere| s.centre.z.abs() < 0.25 * grid.spacing;
    if mirror
        && !inscribed
            .iter()
            .any(|s| on_mid_plane(s) && s.radius >= min_radius_m)
    {
        mirror = false;
    }
    let candidates: Vec<fit::Unit> = inscribed
        .iter()
        .filter(|s| s.radius >= min_radius_m)
        .filter_map(|s| {
            if !mirror {
                Some((s.centre, false))
            } else if on_mid_plane(s) {
                Some((DVec3::new(s.centre.x, s.centre.y, 0.0), false))
            } else if s.centre.z > 0.0 {
                Some((s.centre, true))
            } else {
                None
            }
        })
        .map(|(centre, mirrored)| fit::Unit {
            centre,
            radius: distance_to_triangles(centre, &triangles),
            mirrored,
        })
        .filter(|u| u.radius >= min_radius_m)
        .collect();
    if candidates.len() < options.sphere_count.div_ceil(2) {
        return Err(GeometryError::InvalidMesh {
            source_name: "clump fit".into(),
            reason: "the solid is too thin for the sample grid; raise grid_cells".into(),
        });
    }
    // With no sphere yet, each surface point's gap is its distance to the
    // centre of its box (any large start works; this one is smooth).
    let (lo, hi) = mesh.bounds();
    let middle = 0.5 * (lo + hi);
    let baseline: Vec<f32> = samples
        .points
        .iter()
        .map(|p| p.distance(middle) as f32)
        .collect();
    let mut units = fit::choose(&samples, candidates, options.sphere_count, &baseline);
    let solid = fit::Solid {
        triangles: &triangles,
        min_radius_m,
        mirror,
    };
    fit::refine(&mut units, &samples, &solid, grid.spacing, &baseline);
    let spheres = fit::spheres_of(&units);
    if spheres.len() != options.sphere_count {
        return Err(GeometryError::InvalidMesh {
            source_name: "clump fit".into(),
            reason: format!(
                "only {} spheres of at least {:.3} mm fit; lower min_radius_fraction or the count",
                spheres.len(),
                min_radius_m * 1e3
            ),
        });
    }
    Ok(assess(mesh, spheres, options.grid_cells))
}

fn triangles_of(mesh: &TabletMesh) -> Vec<[DVec3; 3]> {
    (0..mesh.triangle_count())
        .map(|t| mesh.corners(t))
        .collect()
}

/// Wraps given spheres (e.g. read from a LIGGGHTS template) with their volume
/// error, coverage and surface deviations against `mesh`.
pub fn assess(mesh: &TabletMesh, spheres: Vec<ClumpSphere>, grid_cells: usize) -> Clump {
    let fine = solid::SolidGrid::sample(mesh, 2 * grid_cells.max(8));
    let true_volume = mesh.volume();
    let inside_any = |p: DVec3| {
        spheres
            .iter()
            .any(|s| p.distance_squared(s.centre) <= s.radius * s.radius)
    };
    let covered = fine.points.iter().filter(|p| inside_any(**p)).count();
    let coverage = covered as f64 / fine.points.len().max(1) as f64;
    let clump_volume_m3 = union_volume(&spheres, fine.spacing);
    let samples = surface::SurfaceSamples::new(mesh, SURFACE_SAMPLES);
    let gaps: Vec<f64> = samples
        .points
        .iter()
        .map(|p| surface::gap_to_clump(*p, &spheres))
        .collect();
    let total_weight: f64 = samples.weights.iter().sum();
    let mean_square = gaps
        .iter()
        .zip(&samples.weights)
        .map(|(g, w)| w * g * g)
        .sum::<f64>()
        / total_weight.max(f64::MIN_POSITIVE);
    let triangles = triangles_of(mesh);
    let max_protrusion_m = spheres
        .iter()
        .map(|s| {
            let depth = distance_to_triangles(s.centre, &triangles);
            let inside = solid::is_inside(s.centre, &triangles);
            let signed = if inside { depth } else { -depth };
            (s.radius - signed).max(0.0)
        })
        .fold(0.0, f64::max);
    let largest_gap = gaps.iter().cloned().fold(0.0, f64::max);
    let rim_recess_m = surface::mid_plane_outline(mesh, 0.5 * fine.spacing)
        .iter()
        .map(|p| surface::gap_to_clump(*p, &spheres))
        .fold(0.0, f64::max);
    Clump {
        volume_error: (clump_volume_m3 - true_volume) / true_volume,
        clump_volume_m3,
        coverage,
        max_surface_deviation_m: largest_gap.max(max_protrusion_m),
        rms_surface_deviation_m: mean_square.sqrt(),
        rim_recess_m,
        max_protrusion_m,
        spheres,
    }
}

/// Volume of a union of spheres by midpoint sampling on a grid of `spacing`.
pub fn union_volume(spheres: &[ClumpSphere], spacing: f64) -> f64 {
    let mut lo = DVec3::splat(f64::INFINITY);
    let mut hi = DVec3::splat(f64::NEG_INFINITY);
    for s in spheres {
        lo = lo.min(s.centre - DVec3::splat(s.radius));
        hi = hi.max(s.centre + DVec3::splat(s.radius));
    }
    if spheres.is_empty() {
        return 0.0;
    }
    let cells = ((hi - lo) / spacing).ceil().as_uvec3();
    let mut count = 0usize;
    for i in 0..cells.x {
        for j in 0..cells.y {
            for k in 0..cells.z {
                let p = lo + (DVec3::new(i as f64, j as f64, k as f64) + 0.5) * spacing;
                if spheres
                    .iter()
                    .any(|s| p.distance_squared(s.centre) <= s.radius * s.radius)
                {
                    count += 1;
                }
            }
        }
    }
    count as f64 * spacing.powi(3)
}

/// Writes spheres as LIGGGHTS `particletemplate/multisphere` lines
/// `x y z r` in metres, after a `#` comment line.
pub fn write_template(spheres: &[ClumpSphere], comment: &str) -> String {
    let mut out = format!("# {comment}\n");
    for s in spheres {
        out.push_str(&format!(
            "{:.9e} {:.9e} {:.9e} {:.9e}\n",
            s.centre.x, s.centre.y, s.centre.z, s.radius
        ));
    }
    out
}

/// Reads `x y z r` lines (metres; `#` comments and blank lines skipped), the
/// format LIGGGHTS' `particletemplate/multisphere` reads. `source` names the
/// file in errors.
pub fn read_template(text: &str, source: &str) -> Result<Vec<ClumpSphere>, GeometryError> {
    let mut spheres = Vec::new();
    for (index, raw) in text.lines().enumerate() {
        let line = raw.split('#').next().unwrap_or("").trim();
        if line.is_empty() {
            continue;
        }
        let parse_error = |reason: &str| GeometryError::Parse {
            source_name: source.to_string(),
            line: index + 1,
            reason: reason.to_string(),
        };
        let values: Vec<f64> = line
            .split_whitespace()
            .map(str::parse::<f64>)
            .collect::<Result<_, _>>()
            .map_err(|_| parse_error("expected four numbers `x y z r` in metres"))?;
        if values.len() != 4 {
            return Err(parse_error("expected four numbers `x y z r` in metres"));
        }
        if values[3] <= 0.0 || values.iter().any(|v| !v.is_finite()) {
            return Err(parse_error(
                "the radius must be positive and every value finite",
            ));
        }
        spheres.push(ClumpSphere {
            centre: DVec3::new(values[0], values[1], values[2]),
            radius: values[3],
        });
    }
    if spheres.is_empty() {
        return Err(GeometryError::Parse {
            source_name: source.to_string(),
            line: 0,
            reason: "no spheres found".into(),
        });
    }
    Ok(spheres)
}
