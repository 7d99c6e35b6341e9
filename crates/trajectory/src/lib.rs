//! The trajectory: the contract between the DEM and the coating. A header
//! (what was simulated) and frames (time and the pose of every tablet).
#![warn(missing_docs)]

pub mod types;

pub use types::{Frame, PanRecord, ShapeRecord, TrajectoryHeader};
