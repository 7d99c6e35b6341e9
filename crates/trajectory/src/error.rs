//! Everything that can go wrong reading, writing or importing a trajectory.

use pancoat_geometry::GeometryError;

/// A trajectory error; each names the file (and line, frame or byte offset)
/// and says how to fix it.
#[derive(Debug, thiserror::Error)]
pub enum TrajectoryError {
    /// Reading or writing a file failed.
    #[error("cannot read or write {path}")]
    Io {
        /// The file.
        path: String,
        /// The underlying error.
        source: std::io::Error,
    },
    /// The file is not a `.pctraj` file (wrong magic) or its header is damaged.
    #[error("{path}: not a readable pancoat trajectory: {reason}")]
    BadHeader {
        /// The file.
        path: String,
        /// What is wrong.
        reason: String,
    },
    /// The file was written by a newer pancoat.
    #[error("{path}: trajectory format version {version} is not supported (this pancoat reads version {supported}); upgrade pancoat")]
    UnsupportedVersion {
        /// The file.
        path: String,
        /// The version in the file.
        version: u16,
        /// The version this build reads and writes.
        supported: u16,
    },
    /// A frame's stored CRC32 does not match its bytes.
    #[error("{path}: frame {frame} (byte offset {offset}) is corrupt: its checksum does not match (stored {stored:08x}, computed {computed:08x}); the file was damaged after writing")]
    Checksum {
        /// The file.
        path: String,
        /// Index of the frame.
        frame: usize,
        /// Byte offset of the frame record.
        offset: u64,
        /// The CRC32 in the file.
        stored: u32,
        /// The CRC32 of the bytes read.
        computed: u32,
    },
    /// A frame index past the end.
    #[error("{path}: frame {frame} requested but the file holds {count} whole frames")]
    FrameOutOfRange {
        /// The file.
        path: String,
        /// The index asked for.
        frame: usize,
        /// Whole frames in the file.
        count: usize,
    },
    /// A frame does not fit the header (tablet count, velocities).
    #[error("{path}: frame at t = {time_s} s does not fit the trajectory: {reason}")]
    FrameMismatch {
        /// The file being written.
        path: String,
        /// The frame's time.
        time_s: f64,
        /// What is wrong and how to fix it.
        reason: String,
    },
    /// The header is inconsistent (shape indices, tablet counts).
    #[error("invalid trajectory header: {reason}")]
    InvalidHeader {
        /// What is wrong and how to fix it.
        reason: String,
    },
    /// A text input (CSV, dump, template) could not be parsed.
    #[error("{path}, line {line}: {reason}")]
    Parse {
        /// The file.
        path: String,
        /// The 1-based line (0 when not tied to one line).
        line: usize,
        /// What is wrong and how to fix it.
        reason: String,
    },
    /// An import option is missing or out of range.
    #[error("{reason}")]
    InvalidOption {
        /// What is wrong and how to fix it.
        reason: String,
    },
    /// A geometry error (template, shape, mesh).
    #[error(transparent)]
    Geometry(#[from] GeometryError),
}

/// Wraps an I/O error with the file's name.
pub(crate) fn io_error(path: &std::path::Path, source: std::io::Error) -> TrajectoryError {
    TrajectoryError::Io {
        path: path.display().to_string(),
        source,
    }
}
