//! The two views of the spray: parallel (the elliptic cylinder) and from the
//! nozzle (the elliptic cone) (Section 3.3, Fig. 4), as projections of world
//! points onto the zone's image plane.

use glam::DVec3;

use crate::spray::setup::{Projection, SprayGeometry};

/// Points closer than this to the nozzle plane are not projected in the
/// perspective view, m.
pub const PERSPECTIVE_NEAR_M: f64 = 1e-6;

/// A projection of the world onto the zone's image coordinates.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum View {
    /// Parallel projection along the spray direction, near plane at the nozzle.
    Orthographic(SprayGeometry),
    /// Central projection from the nozzle onto the zone placed on the bed
    /// at `bed_distance_m` along the spray axis, perpendicular to it.
    Perspective(SprayGeometry, f64),
}

/// A projected point: image coordinates (m) and nearness (larger is nearer).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Projected {
    /// Along the major axis, m.
    pub x_m: f64,
    /// Along the minor axis, m.
    pub y_m: f64,
    /// Orthographic: minus the depth along the spray; perspective: one over
    /// the depth. Either is linear across a triangle on screen.
    pub nearness: f64,
}

impl View {
    /// The view of `projection` for a spray of `geometry`: orthographic
    /// always, perspective only with the bed's distance along the spray
    /// axis, where the zone is placed (`None` without it).
    pub fn of(
        projection: Projection,
        geometry: SprayGeometry,
        bed_distance_m: Option<f64>,
    ) -> Option<View> {
        match projection {
            Projection::Orthographic => Some(View::Orthographic(geometry)),
            Projection::Perspective => bed_distance_m.map(|d| View::Perspective(geometry, d)),
        }
    }

    /// The spray geometry.
    pub fn geometry(&self) -> &SprayGeometry {
        match self {
            View::Orthographic(g) | View::Perspective(g, _) => g,
        }
    }

    /// The largest nearness a visible point may have: 0 for the
    /// orthographic view (depth >= 0, the near plane at the nozzle), no limit
    /// for the perspective one (points behind the nozzle are not projected).
    pub fn max_nearness(&self) -> f64 {
        match self {
            View::Orthographic(_) => 0.0,
            View::Perspective(..) => f64::INFINITY,
        }
    }

    /// Projects a world point, `None` behind the perspective view's nozzle.
    pub fn project(&self, point: DVec3) -> Option<Projected> {
        let g = self.geometry();
        let r = point - g.nozzle_m;
        let depth = r.dot(g.direction);
        let (x, y) = (r.dot(g.major_axis), r.dot(g.minor_axis));
        match self {
            View::Orthographic(_) => Some(Projected {
                x_m: x,
                y_m: y,
                nearness: -depth,
            }),
            View::Perspective(_, distance) => (depth > PERSPECTIVE_NEAR_M).then(|| Projected {
                x_m: distance * x / depth,
                y_m: distance * y / depth,
                nearness: 1.0 / depth,
            }),
        }
    }

    /// Whether a sphere (centre, radius, m) can project into the box
    /// |x| <= `half_x`, |y| <= `half_y` (conservative: false only when it cannot).
    pub fn sphere_may_reach(&self, centre: DVec3, radius: f64, half_x: f64, half_y: f64) -> bool {
        let g = self.geometry();
        let r = centre - g.nozzle_m;
        let depth = r.dot(g.direction);
        let (x, y) = (r.dot(g.major_axis), r.dot(g.minor_axis));
        match self {
            View::Orthographic(_) => {
                depth >= -radius && x.abs() <= half_x + radius && y.abs() <= half_y + radius
            }
            View::Perspective(_, distance) => {
                if depth + radius <= PERSPECTIVE_NEAR_M {
                    return false;
                }
                let planes = [
                    (g.major_axis, half_x),
                    (-g.major_axis, half_x),
                    (g.minor_axis, half_y),
                    (-g.minor_axis, half_y),
                ];
                planes.iter().all(|&(axis, half)| {
                    let normal = (*distance * axis - half * g.direction).normalize();
                    normal.dot(r) <= radius
                })
            }
        }
    }

    /// A conservative disk (centre x, y and radius, m, in image coordinates)
    /// holding the image of a sphere, or `None` when the sphere crosses the
    /// perspective view's nozzle plane (its image is unbounded).
    pub fn sphere_disk(&self, centre: DVec3, radius: f64) -> Option<(f64, f64, f64)> {
        let g = self.geometry();
        let r = centre - g.nozzle_m;
        let depth = r.dot(g.direction);
        let (x, y) = (r.dot(g.major_axis), r.dot(g.minor_axis));
        match self {
            View::Orthographic(_) => Some((x, y, radius)),
            View::Perspective(_, distance) => {
                if depth <= radius + PERSPECTIVE_NEAR_M {
                    return None;
                }
                // |L q/q_z - L c/c_z| <= L r (c_z + |c_xy|) / ((c_z - r) c_z) for |q - c| <= r.
                let lateral = x.hypot(y);
                let spread = distance * radius * (depth + lateral) / ((depth - radius) * depth);
                Some((distance * x / depth, distance * y / depth, spread))
            }
        }
    }
}
