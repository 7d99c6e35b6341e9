//! The data a trajectory holds, independent of how it is stored.

use glam::DVec3;
use pancoat_geometry::{Pose, TabletMesh, TabletShape};
use serde::{Deserialize, Serialize};

/// One tablet shape used in the trajectory.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ShapeRecord {
    /// Its name (`biconvex`, `flat`, `ellipse`, `star`, or a file stem).
    pub name: String,
    /// The parametric shape when it is one of pancoat's, else `None`.
    pub shape: Option<TabletShape>,
    /// The tagged mesh in the tablet frame (m), centroid at the origin.
    pub mesh: TabletMesh,
}

/// The pan: a horizontal cylinder along world z, centred on the origin,
/// rotating about +z (positive speed lifts the bed on the +x side).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PanRecord {
    /// Inner radius, m.
    pub radius_m: f64,
    /// Inner length between the end walls, m.
    pub length_m: f64,
    /// Rotation speed about +z, revolutions per minute.
    pub speed_rpm: f64,
}

/// Everything that describes a trajectory apart from its frames.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TrajectoryHeader {
    /// The pancoat version that wrote it.
    pub pancoat_version: String,
    /// A hash of the configuration that produced it (hex), or `""`.
    pub config_hash: String,
    /// The random seed of the run.
    pub seed: u64,
    /// The shapes; tablets refer to them by index.
    pub shapes: Vec<ShapeRecord>,
    /// Shape index of each tablet (its length is the tablet count).
    pub tablet_shapes: Vec<u32>,
    /// The pan, when known (imports from other codes may not say).
    pub pan: Option<PanRecord>,
    /// Nominal time between frames, s.
    pub frame_interval_s: f64,
    /// Free-form provenance (e.g. `"pancoat simulate"`, `"LIGGGHTS dump"`).
    pub source: String,
}

impl TrajectoryHeader {
    /// Number of tablets in every frame.
    pub fn tablet_count(&self) -> usize {
        self.tablet_shapes.len()
    }
}

/// The state of every tablet at one time.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Frame {
    /// Time since the start of rotation, s.
    pub time_s: f64,
    /// Pose of each tablet, in tablet order.
    pub poses: Vec<Pose>,
    /// Centroid velocity of each tablet, m/s, when recorded.
    pub velocities: Option<Vec<DVec3>>,
    /// Angular velocity of each tablet (world frame), rad/s, when recorded.
    pub angular_velocities: Option<Vec<DVec3>>,
}
