//! The errors of the coating crate: each says what is wrong, where, and how to fix it.

use std::path::PathBuf;

/// Everything that can go wrong setting up or running the spray models.
#[derive(Debug, thiserror::Error)]
pub enum CoatingError {
    /// A spray set-up key has a value that cannot work.
    #[error("spray set-up {setup}: `{key}` = {value}: {problem}")]
    InvalidSetup {
        /// Which set-up (its index and spray angle).
        setup: String,
        /// The config key at fault.
        key: &'static str,
        /// The value given, as text.
        value: String,
        /// What is wrong and what would work.
        problem: String,
    },
    /// Replicas that cannot be taken together.
    #[error("replicas: {0}")]
    Replicas(String),
    /// No spray set-up was given.
    #[error("no spray set-up given: pass at least one (e.g. `--spray-angle 30`)")]
    NoSetup,
    /// A tablet refers to a shape that is not defined.
    #[error("tablet {tablet} refers to shape {shape}, but only {count} shape(s) are defined; fix `tablet_shapes` or add the shape")]
    UnknownShape {
        /// Tablet index.
        tablet: usize,
        /// The shape index it names.
        shape: u32,
        /// Number of shapes defined.
        count: usize,
    },
    /// A shape's mesh cannot be coated.
    #[error("shape `{name}`: {problem}")]
    InvalidShape {
        /// The shape's name.
        name: String,
        /// What is wrong.
        problem: String,
    },
    /// A frame holds a pose that is NaN or infinite.
    #[error("frame {frame} (t = {time_s} s): tablet {tablet} has a non-finite pose (position {position}, orientation {orientation}); the trajectory is corrupt there")]
    NonFinitePose {
        /// Frame index (0-based, in the order given).
        frame: usize,
        /// The frame's time, s.
        time_s: f64,
        /// Tablet index.
        tablet: usize,
        /// The position, as text.
        position: String,
        /// The quaternion, as text.
        orientation: String,
    },
    /// A frame has the wrong number of poses.
    #[error(
        "frame {frame} (t = {time_s} s): {got} poses, but the trajectory has {expected} tablets"
    )]
    PoseCount {
        /// Frame index.
        frame: usize,
        /// The frame's time, s.
        time_s: f64,
        /// Poses in the frame.
        got: usize,
        /// Tablets in the header.
        expected: usize,
    },
    /// The frame interval (the Delta t of Eq. 18) is unusable.
    #[error("frame interval {value} s: must be finite and above 0 (it is the Delta t of Eq. 18)")]
    InvalidFrameInterval {
        /// The value given.
        value: f64,
    },
    /// A measured spray pattern could not be read.
    #[error("{path}{}: {problem}", at_line(*line))]
    PatternFile {
        /// The file (`pattern_file`).
        path: String,
        /// The 1-based line (0 for the file as a whole).
        line: usize,
        /// What is wrong and how to fix it.
        problem: String,
    },
    /// Writing an image failed.
    #[error("{path}: cannot write the PNG: {reason}")]
    Png {
        /// The file.
        path: PathBuf,
        /// Why.
        reason: String,
    },
}

/// `, line N` for a known line, nothing for 0.
fn at_line(line: usize) -> String {
    if line == 0 {
        String::new()
    } else {
        format!(", line {line}")
    }
}
