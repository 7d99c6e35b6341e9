//! The pan: a horizontal cylinder along world z, centred on the origin,
//! closed by flat end walls at `z = +-L/2`, rotating about +z. The wall's
//! velocity at a contact point `x` is `omega z x x`; each sphere keeps one
//! tangential history per wall (cylinder, low end, high end).

use glam::DVec3;
use serde::{Deserialize, Serialize};

use crate::config::PanConfig;

/// The pan's geometry and current angular speed.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Pan {
    /// Inner radius, m.
    pub radius_m: f64,
    /// Inner length, m.
    pub length_m: f64,
    /// Angular speed about +z now, rad/s (0 while filling).
    pub omega_rad_s: f64,
    /// Angular speed once rotating, rad/s.
    pub target_omega_rad_s: f64,
}

impl Pan {
    /// The pan of a config, at rest.
    pub fn from_config(config: &PanConfig) -> Self {
        Pan {
            radius_m: config.radius_m(),
            length_m: config.length_m(),
            omega_rad_s: 0.0,
            target_omega_rad_s: config.omega_rad_s(),
        }
    }

    /// Velocity of the wall material at point `x`, m/s.
    pub fn wall_velocity(&self, x: DVec3) -> DVec3 {
        DVec3::new(-self.omega_rad_s * x.y, self.omega_rad_s * x.x, 0.0)
    }

    /// Whether a sphere of radius `r` at `centre` is wholly inside, with
    /// `margin_m` to spare.
    pub fn contains(&self, centre: DVec3, r: f64, margin_m: f64) -> bool {
        let rho = (centre.x * centre.x + centre.y * centre.y).sqrt();
        rho + r + margin_m <= self.radius_m && centre.z.abs() + r + margin_m <= 0.5 * self.length_m
    }

    /// The smallest gap between a sphere (centre, radius) and the walls,
    /// m (negative when it overlaps one).
    pub fn wall_gap_m(&self, centre: DVec3, radius_m: f64) -> f64 {
        let rho = (centre.x * centre.x + centre.y * centre.y).sqrt();
        let half_length = 0.5 * self.length_m;
        (self.radius_m - rho)
            .min(half_length - centre.z)
            .min(half_length + centre.z)
            - radius_m
    }

    /// Lower and upper corners of the pan's bounding box, m.
    pub fn bounds(&self) -> (DVec3, DVec3) {
        let half = DVec3::new(self.radius_m, self.radius_m, 0.5 * self.length_m);
        (-half, half)
    }
}

/// Which wall a contact is with.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Wall {
    /// The cylindrical mantle.
    Cylinder,
    /// The end wall at `z = -L/2`.
    LowEnd,
    /// The end wall at `z = +L/2`.
    HighEnd,
}

/// A sphere-wall overlap: depth and the unit normal from the wall into the
/// pan (towards the sphere's centre).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WallOverlap {
    /// Overlap, m (positive when touching).
    pub overlap_m: f64,
    /// Unit normal pointing into the pan.
    pub normal: DVec3,
}

/// The overlap of a sphere (centre, radius) with `wall`; `overlap_m <= 0`
/// means no contact.
pub fn wall_overlap(pan: &Pan, wall: Wall, centre: DVec3, radius_m: f64) -> WallOverlap {
    match wall {
        Wall::Cylinder => {
            let rho = (centre.x * centre.x + centre.y * centre.y).sqrt();
            let normal = if rho > 0.0 {
                DVec3::new(-centre.x / rho, -centre.y / rho, 0.0)
            } else {
                DVec3::Y
            };
            WallOverlap {
                overlap_m: rho + radius_m - pan.radius_m,
                normal,
            }
        }
        Wall::LowEnd => WallOverlap {
            overlap_m: radius_m - centre.z - 0.5 * pan.length_m,
            normal: DVec3::Z,
        },
        Wall::HighEnd => WallOverlap {
            overlap_m: centre.z + radius_m - 0.5 * pan.length_m,
            normal: DVec3::NEG_Z,
        },
    }
}
