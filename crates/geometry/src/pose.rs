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
