//! The trajectory: the contract between the DEM and the coating. A header
//! (what was simulated) and frames (time and the pose of every tablet), the
//! record the study's coating analysis is computed from (Section 3.1:
//! positions and quaternions of every tablet every 0.05 s).
//!
//! - [`TrajectoryWriter`] / [`TrajectoryReader`]: the native `.pctraj` store
//!   (byte layout in `docs/trajectory-format.md`).
//! - [`load_trajectory`]: any supported input (`.pctraj`, CSV,
//!   LIGGGHTS/LAMMPS dumps, gzip), recognised from its content.
//! - [`vtk`]: ParaView export.
//!
//! ```
//! use pancoat_geometry::Pose;
//! use pancoat_trajectory::{builtin_shape_record, Frame, TrajectoryHeader, TrajectoryReader, TrajectoryWriter};
//!
//! let header = TrajectoryHeader {
//!     pancoat_version: "0.1.0".into(),
//!     config_hash: String::new(),
//!     seed: 1,
//!     shapes: vec![builtin_shape_record("flat").unwrap()],
//!     tablet_shapes: vec![0, 0],
//!     pan: None,
//!     frame_interval_s: 0.05,
//!     source: "doc example".into(),
//! };
//! let path = std::env::temp_dir().join("pancoat-doc-example.pctraj");
//! let mut writer = TrajectoryWriter::create(&path, &header).unwrap();
//! for k in 0..3 {
//!     let poses = vec![Pose::at(glam::DVec3::new(0.01 * k as f64, -0.02, 0.0)); 2];
//!     writer.append(&Frame { time_s: 0.05 * k as f64, poses, velocities: None, angular_velocities: None }).unwrap();
//! }
//! writer.finish().unwrap();
//! let mut reader = TrajectoryReader::open(&path).unwrap();
//! assert_eq!(reader.frame_count(), 3);
//! assert_eq!(reader.read_frame(2).unwrap().poses[1].position.x, 0.02);
//! assert!(reader.truncation().is_none());
//! ```
#![warn(missing_docs)]

pub mod csv;
pub mod dump;
pub mod error;
pub mod frame_map;
pub mod import;
pub mod kabsch;
pub mod native;
pub mod types;
pub mod vtk;

pub use error::TrajectoryError;
pub use frame_map::{parse_axis, parse_numbers, parse_point, FrameMap, SourceFrame};
pub use import::{
    builtin_shape_record, is_dump, load_trajectory, load_trajectory_with_report, partial_path,
    save_trajectory, stream_dump_to_pctraj, tablet_shape_record, ImportOptions, ImportReport,
    InputFormat, OutputFormat, ShapeChoice,
};
pub use native::{
    write_pctraj, TrajectoryReader, TrajectoryWriter, Truncation, VelocityStorage, WriterOptions,
};
pub use types::{Frame, PanRecord, ShapeRecord, TrajectoryHeader};
