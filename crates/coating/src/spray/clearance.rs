//! Nozzle clearance: whether the bed reaches the nozzle. The study puts the
//! nozzle "at the centre of the drum" (Section 3.3); in a well-filled pan the
//! top of the bed comes up to it. A tablet that crosses the nozzle plane is
//! clipped by the image method's near plane (the orthographic view) or, in
//! the perspective view, loses every triangle with a corner behind the
//! nozzle; with back faces culled, the spray then passes through the clipped
//! part to whatever lies behind. These counts say how often that happens, so
//! a result that depends on it is never silent.
//!
//! Tablets are judged by their bounding sphere (radius `R_b` about the
//! centre of mass): conservative, as a tablet lies inside it.

use glam::DVec3;
use pancoat_geometry::Pose;
use serde::{Deserialize, Serialize};

use crate::scene::Scene;
use crate::spray::setup::SprayGeometry;

/// The nozzle's clearance in one frame.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct FrameClearance {
    /// Tablets over the zone (centre within the zone's ellipse widened by
    /// `R_b`) whose bounding sphere reaches the nozzle plane (depth of the
    /// centre along the spray below `R_b`).
    pub tablets_at_nozzle_plane: u32,
    /// Of those, the tablets whose centre lies above the nozzle plane
    /// (negative depth).
    pub tablets_above_nozzle_plane: u32,
    /// Tablets whose bounding sphere comes within the set-up's
    /// `nozzle_clearance_mm` of the nozzle itself (0: contains it).
    pub tablets_near_nozzle: u32,
    /// Smallest depth along the spray of a bounding sphere over the zone,
    /// `depth - R_b`, m: the bed's clearance below the nozzle plane (negative
    /// when a tablet reaches past it); `None` with no tablet over the zone.
    pub bed_clearance_m: Option<f64>,
}

impl FrameClearance {
    /// The clearance of two guns' zones together: the tablets of each
    /// counted, the smaller bed clearance.
    pub fn with(self, other: FrameClearance) -> FrameClearance {
        FrameClearance {
            tablets_at_nozzle_plane: self.tablets_at_nozzle_plane + other.tablets_at_nozzle_plane,
            tablets_above_nozzle_plane: self.tablets_above_nozzle_plane
                + other.tablets_above_nozzle_plane,
            tablets_near_nozzle: self.tablets_near_nozzle + other.tablets_near_nozzle,
            bed_clearance_m: match (self.bed_clearance_m, other.bed_clearance_m) {
                (Some(a), Some(b)) => Some(a.min(b)),
                (a, b) => a.or(b),
            },
        }
    }
}

/// The clearance of the nozzle of `geometry` in one frame.
pub fn frame_clearance(
    geometry: &SprayGeometry,
    scene: &Scene,
    poses: &[Pose],
    nozzle_clearance_m: f64,
) -> FrameClearance {
    let mut clearance = FrameClearance::default();
    for (tablet, pose) in poses.iter().enumerate() {
        let radius = scene.shape_of(tablet).bounding_radius_m;
        let r: DVec3 = pose.position - geometry.nozzle_m;
        if r.length() < radius + nozzle_clearance_m {
            clearance.tablets_near_nozzle += 1;
        }
        let (x, y) = (r.dot(geometry.major_axis), r.dot(geometry.minor_axis));
        let (a, b) = (
            geometry.semi_major_m + radius,
            geometry.semi_minor_m + radius,
        );
        if (x / a).powi(2) + (y / b).powi(2) > 1.0 {
            continue;
        }
        let depth = r.dot(geometry.direction);
        let gap = depth - radius;
        clearance.bed_clearance_m = Some(clearance.bed_clearance_m.map_or(gap, |g| g.min(gap)));
        if gap < 0.0 {
            clearance.tablets_at_nozzle_plane += 1;
            if depth < 0.0 {
                clearance.tablets_above_nozzle_plane += 1;
            }
        }
    }
    clearance
}

/// The nozzle clearance of a whole run under one set-up (in `coating.json`).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct NozzleClearance {
    /// Frames in which a tablet over the zone reaches the nozzle plane or a
    /// tablet comes within `nozzle_clearance_mm` of the nozzle.
    pub frames_with_buried_nozzle: usize,
    /// Frames in which a tablet over the zone has its centre above the
    /// nozzle plane.
    pub frames_with_tablets_above_nozzle_plane: usize,
    /// Mean over frames of the tablets over the zone that reach the nozzle
    /// plane.
    pub mean_tablets_at_nozzle_plane: f64,
    /// Largest number of them in one frame.
    pub max_tablets_at_nozzle_plane: u32,
    /// Largest number of tablets near the nozzle in one frame.
    pub max_tablets_near_nozzle: u32,
    /// Zone pixels, summed over frames, where the orthographic image clipped
    /// a tablet at the nozzle plane (`None` for the perspective image, which
    /// drops such triangles instead).
    pub pixels_behind_nozzle_plane: Option<u64>,
    /// Those pixels as a share of all zone pixels sprayed.
    pub fraction_of_zone_behind_nozzle_plane: Option<f64>,
    /// Smallest per-frame bed clearance below the nozzle plane (bounding
    /// spheres), mm; negative when tablets reach past it.
    pub min_bed_clearance_mm: Option<f64>,
    /// Median over frames of the bed clearance, mm.
    pub median_bed_clearance_mm: Option<f64>,
}

impl NozzleClearance {
    /// The summary of per-frame clearances and pixel counts (`pixels` is
    /// `None` for the perspective image); `zone_pixels` is n_p of Eq. 1.
    pub fn summarise(frames: &[FrameClearance], pixels: Option<&[u64]>, zone_pixels: u64) -> Self {
        let buried =
            |f: &&FrameClearance| f.tablets_at_nozzle_plane > 0 || f.tablets_near_nozzle > 0;
        let mut gaps: Vec<f64> = frames.iter().filter_map(|f| f.bed_clearance_m).collect();
        gaps.sort_by(f64::total_cmp);
        let total_pixels = pixels.map(|p| p.iter().sum::<u64>());
        let sprayed = zone_pixels as f64 * frames.len() as f64;
        NozzleClearance {
            frames_with_buried_nozzle: frames.iter().filter(buried).count(),
            frames_with_tablets_above_nozzle_plane: frames
                .iter()
                .filter(|f| f.tablets_above_nozzle_plane > 0)
                .count(),
            mean_tablets_at_nozzle_plane: frames
                .iter()
                .map(|f| f.tablets_at_nozzle_plane as f64)
                .sum::<f64>()
                / frames.len().max(1) as f64,
            max_tablets_at_nozzle_plane: frames
                .iter()
                .map(|f| f.tablets_at_nozzle_plane)
                .max()
                .unwrap_or(0),
            max_tablets_near_nozzle: frames
                .iter()
                .map(|f| f.tablets_near_nozzle)
                .max()
                .unwrap_or(0),
            pixels_behind_nozzle_plane: total_pixels,
            fraction_of_zone_behind_nozzle_plane: total_pixels
                .filter(|_| sprayed > 0.0)
                .map(|p| p as f64 / sprayed),
            min_bed_clearance_mm: gaps.first().map(|g| g * 1e3),
            median_bed_clearance_mm: (!gaps.is_empty()).then(|| gaps[gaps.len() / 2] * 1e3),
        }
    }

    /// A warning for the user when the bed reached the nozzle, else `None`.
    pub fn warning(&self, frames: usize, label: &str) -> Option<String> {
        if self.frames_with_buried_nozzle == 0 {
            return None;
        }
        let pixels = self
            .fraction_of_zone_behind_nozzle_plane
            .map_or(String::new(), |f| {
                format!("; {:.2} % of the zone's pixels saw through them", 100.0 * f)
            });
        Some(format!(
            "warning: spray set-up {label}: the bed reaches the nozzle in {} of {frames} frames (up to {} tablets at the nozzle plane; a tablet centre above it in {} frames{pixels}); the image method sees through the part above the plane: move the nozzle away from the bed (`nozzle_mm`) or use fewer tablets (docs/coating.md, \"Nozzle clearance\")",
            self.frames_with_buried_nozzle,
            self.max_tablets_at_nozzle_plane,
            self.frames_with_tablets_above_nozzle_plane,
        ))
    }
}
