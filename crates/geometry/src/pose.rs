//! The pose of a rigid tablet: where its centroid is and how it is turned.

use glam::{DQuat, DVec3};
use serde::{Deserialize, Serialize};

/// Position of a tablet's centroid (m, world frame) and the unit quaternion
/// that maps tablet-frame vectors to world-frame vectors.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Pose {
    /// Centroid position in the world frame, m.
    pub position: DVec3,
    /// Rotation from the tablet frame to the world frame.
    pub orientation: DQuat,
}

impl Pose {
    /// The pose at `position` with the tablet axes aligned to the world's.
    pub fn at(position: DVec3) -> Self {
        Pose {
            position,
            orientation: DQuat::IDENTITY,
        }
    }

    /// Maps a point from the tablet frame to the world frame.
    pub fn transform_point(&self, local: DVec3) -> DVec3 {
        self.position + self.orientation * local
    }

    /// Maps a direction from the tablet frame to the world frame.
    pub fn transform_vector(&self, local: DVec3) -> DVec3 {
        self.orientation * local
    }

    /// Maps a world-frame point into the tablet frame.
    pub fn inverse_transform_point(&self, world: DVec3) -> DVec3 {
        self.orientation.inverse() * (world - self.position)
    }
}

/// The rotation that three independent uniform numbers in [0, 1) map to by
/// Shoemake's method: uniformly distributed over all rotations when the
/// inputs are.
pub fn uniform_rotation(u1: f64, u2: f64, u3: f64) -> DQuat {
    let tau = std::f64::consts::TAU;
    let (a, b) = ((1.0 - u1).sqrt(), u1.sqrt());
    DQuat::from_xyzw(
        a * (tau * u2).sin(),
        a * (tau * u2).cos(),
        b * (tau * u3).sin(),
        b * (tau * u3).cos(),
    )
    .normalize()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn uniform_rotation_is_unit_and_spreads_an_axis_evenly() {
        // A stratified grid of inputs: the rotated z axis must average to
        // zero and its z component must be uniform on [-1, 1] (mean square 1/3).
        let n = 24;
        let (mut sum, mut square) = (DVec3::ZERO, 0.0);
        for i in 0..n {
            for j in 0..n {
                for k in 0..n {
                    let u = |m: usize| (m as f64 + 0.5) / n as f64;
                    let q = uniform_rotation(u(i), u(j), u(k));
                    assert!((q.length() - 1.0).abs() < 1e-12);
                    let axis = q * DVec3::Z;
                    sum += axis;
                    square += axis.z * axis.z;
                }
            }
        }
        let count = (n * n * n) as f64;
        assert!((sum / count).length() < 1e-3, "{}", sum / count);
        assert!(
            (square / count - 1.0 / 3.0).abs() < 1e-3,
            "{}",
            square / count
        );
    }
}
