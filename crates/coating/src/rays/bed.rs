//! Where the bed is along the spray axis: the distance at which the cone's
//! ellipse is placed (Section 3.3's "rays from the nozzle to the elliptic
//! spray area" on the bed).
//!
//! Unless a set-up fixes `bed_distance_mm`, the distance is found per frame
//! as the first tablet the spray axis (the ray from the nozzle along the
//! spray direction) meets; when it meets none, the pan wall along the axis
//! (when the pan is known), else the previous frame's distance. The ellipse
//! lies perpendicular to the axis at that distance, so the cone's rays pass
//! through the same 40 x 20 mm ellipse that the cylinder's rays cross.

use pancoat_geometry::Pose;
use pancoat_trajectory::PanRecord;

use crate::rays::{first_hit_any, Ray};
use crate::scene::Scene;
use crate::spray::setup::{distance_to_pan_wall, SprayGeometry};

/// The bed distance of one frame along the spray axis, m: the first tablet
/// hit, else the pan wall; `None` when neither is found.
pub fn bed_distance(
    geometry: &SprayGeometry,
    scene: &Scene,
    poses: &[Pose],
    pan: Option<&PanRecord>,
) -> Option<f64> {
    let axis = Ray {
        origin: geometry.nozzle_m,
        direction: geometry.direction,
    };
    first_hit_any(scene, poses, &axis)
        .map(|hit| hit.distance_m)
        .or_else(|| {
            pan.and_then(|pan| distance_to_pan_wall(geometry.nozzle_m, geometry.direction, pan))
        })
}
