//! The native `.pctraj` store: a streaming writer and a random-access reader.
//!
//! The byte layout is specified in `docs/trajectory-format.md`: a 32-byte
//! preamble (magic, version, velocity storage, tablet count, JSON length and
//! CRCs), a JSON header block, then fixed-size frame records, each ending in
//! the CRC32 of its bytes. The trajectory is the study's record of the bed
//! (Section 3.1: positions and quaternions of every tablet every 0.05 s).

use std::fs::File;
use std::io::{BufWriter, Read, Seek, SeekFrom, Write};
use std::path::{Path, PathBuf};

use glam::{DQuat, DVec3};
use pancoat_geometry::Pose;
use serde::{Deserialize, Serialize};

use crate::error::{io_error, TrajectoryError};
use crate::types::{Frame, TrajectoryHeader};

/// The first eight bytes of every `.pctraj` file.
pub const MAGIC: [u8; 8] = *b"\x89PCTRAJ\n";
/// The format version this build writes and reads.
pub const FORMAT_VERSION: u16 = 1;
/// Bytes of the fixed preamble before the JSON header.
pub const PREAMBLE_LEN: u64 = 32;
/// The four bytes that open every frame record.
pub const FRAME_MARKER: [u8; 4] = *b"PCFR";
/// Bytes of a frame record before its poses (marker, index, time, flags).
pub const FRAME_HEAD_LEN: usize = 24;
/// Frame flag: the velocity block holds data.
pub const FLAG_VELOCITIES: u32 = 1;
/// Frame flag: the angular-velocity block holds data.
pub const FLAG_ANGULAR_VELOCITIES: u32 = 2;

/// How (and whether) velocity and angular-velocity blocks are stored.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum VelocityStorage {
    /// Decided by the first frame: `F32` if it carries velocities, else `None`.
    #[default]
    Auto,
    /// No velocity blocks; velocities of appended frames are dropped.
    None,
    /// Velocity blocks of single-precision floats.
    F32,
    /// Velocity blocks of double-precision floats.
    F64,
}

impl VelocityStorage {
    fn code(self) -> u8 {
        match self {
            VelocityStorage::Auto | VelocityStorage::None => 0,
            VelocityStorage::F32 => 1,
            VelocityStorage::F64 => 2,
        }
    }

    fn from_code(code: u8) -> Option<Self> {
        match code {
            0 => Some(VelocityStorage::None),
            1 => Some(VelocityStorage::F32),
            2 => Some(VelocityStorage::F64),
            _ => None,
        }
    }

    /// Bytes per stored velocity component (0 when not stored).
    fn component_bytes(self) -> usize {
        match self {
            VelocityStorage::Auto | VelocityStorage::None => 0,
            VelocityStorage::F32 => 4,
            VelocityStorage::F64 => 8,
        }
    }
}

/// Size in bytes of one frame record of `tablets` tablets.
pub fn frame_record_len(tablets: usize, storage: VelocityStorage) -> u64 {
    let poses = 56 * tablets;
    let velocities = 2 * 3 * tablets * storage.component_bytes();
    (FRAME_HEAD_LEN + poses + velocities + 4) as u64
}

/// Options of [`TrajectoryWriter::create_with`].
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct WriterOptions {
    /// Velocity storage (default: decided by the first frame, f32).
    pub velocities: VelocityStorage,
}

/// The JSON block after the preamble: the header plus self-description.
#[derive(Debug, Serialize, Deserialize)]
struct HeaderEnvelope {
    format: String,
    format_version: u16,
    units: Units,
    quaternion_order: String,
    header: TrajectoryHeader,
}

#[derive(Debug, Serialize, Deserialize)]
struct Units {
    length: String,
    time: String,
    velocity: String,
    angular_velocity: String,
}

impl HeaderEnvelope {
    fn new(header: &TrajectoryHeader) -> Self {
        HeaderEnvelope {
            format: "pctraj".into(),
            format_version: FORMAT_VERSION,
            units: Units {
                length: "m".into(),
                time: "s".into(),
                velocity: "m/s".into(),
                angular_velocity: "rad/s".into(),
            },
            quaternion_order: "wxyz".into(),
            header: header.clone(),
        }
    }
}

/// Checks that every tablet refers to an existing shape.
pub fn validate_header(header: &TrajectoryHeader) -> Result<(), TrajectoryError> {
    if let Some((tablet, shape)) = header
        .tablet_shapes
        .iter()
        .enumerate()
        .find(|(_, s)| **s as usize >= header.shapes.len())
    {
        return Err(TrajectoryError::InvalidHeader {
            reason: format!(
                "tablet {tablet} refers to shape {shape} but the header has {} shapes; add the shape or fix tablet_shapes",
                header.shapes.len()
            ),
        });
    }
    if u32::try_from(header.tablet_count()).is_err() {
        return Err(TrajectoryError::InvalidHeader {
            reason: "more than 2^32 - 1 tablets".into(),
        });
    }
    Ok(())
}

fn preamble_bytes(storage: VelocityStorage, tablets: usize, json: &[u8]) -> [u8; 32] {
    let mut bytes = [0u8; 32];
    bytes[0..8].copy_from_slice(&MAGIC);
    bytes[8..10].copy_from_slice(&FORMAT_VERSION.to_le_bytes());
    bytes[10] = storage.code();
    bytes[12..16].copy_from_slice(&(tablets as u32).to_le_bytes());
    bytes[16..24].copy_from_slice(&(json.len() as u64).to_le_bytes());
    bytes[24..28].copy_from_slice(&crc32fast::hash(json).to_le_bytes());
    let crc = crc32fast::hash(&bytes[0..28]);
    bytes[28..32].copy_from_slice(&crc.to_le_bytes());
    bytes
}

/// The JSON header block of `header`.
fn header_json(header: &TrajectoryHeader) -> Result<Vec<u8>, TrajectoryError> {
    serde_json::to_vec(&HeaderEnvelope::new(header)).map_err(|e| TrajectoryError::InvalidHeader {
        reason: format!("cannot encode the header as JSON: {e}"),
    })
}

/// Streams a trajectory to a `.pctraj` file: the header is written first,
/// then each frame is appended as a fixed-size record with its own CRC32, so
/// a run killed part-way leaves every whole frame readable.
#[derive(Debug)]
pub struct TrajectoryWriter {
    path: PathBuf,
    file: BufWriter<File>,
    json: Vec<u8>,
    tablets: usize,
    storage: VelocityStorage,
    drop_velocities: bool,
    frames_written: u64,
    last_time_s: f64,
    record: Vec<u8>,
}

impl TrajectoryWriter {
    /// Creates (or overwrites) `path` and writes the header; velocities are
    /// stored as f32 if the first frame carries them.
    pub fn create(path: &Path, header: &TrajectoryHeader) -> Result<Self, TrajectoryError> {
        Self::create_with(path, header, WriterOptions::default())
    }

    /// As [`create`](Self::create), choosing how velocities are stored.
    pub fn create_with(
        path: &Path,
        header: &TrajectoryHeader,
        options: WriterOptions,
    ) -> Result<Self, TrajectoryError> {
        validate_header(header)?;
        let json = header_json(header)?;
        let file = File::create(path).map_err(|e| io_error(path, e))?;
        let mut writer = TrajectoryWriter {
            path: path.to_path_buf(),
            file: BufWriter::with_capacity(1 << 20, file),
            json,
            tablets: header.tablet_count(),
            storage: options.velocities,
            drop_velocities: options.velocities == VelocityStorage::None,
            frames_written: 0,
            last_time_s: f64::NEG_INFINITY,
            record: Vec::new(),
        };
        let preamble = preamble_bytes(writer.storage, writer.tablets, &writer.json);
        writer
            .file
            .write_all(&preamble)
            .and_then(|_| writer.file.write_all(&writer.json))
            .map_err(|e| io_error(path, e))?;
        Ok(writer)
    }

    /// Reopens a `.pctraj` file this writer wrote (a run that was stopped)
    /// to append after its first `frames` whole frames; whatever follows
    /// them (a frame cut off by the stop, frames written after the checkpoint
    /// a run continues from) is cut away. Refused when the file holds fewer
    /// whole frames.
    pub fn resume(path: &Path, frames: u64) -> Result<Self, TrajectoryError> {
        let mut reader = TrajectoryReader::open(path)?;
        let whole = reader.frame_count() as u64;
        if whole < frames {
            return Err(TrajectoryError::BadHeader {
                path: path.display().to_string(),
                reason: format!(
                    "it holds {whole} whole frames but the run to continue wrote {frames}; start the run again"
                ),
            });
        }
        let last_time_s = match frames {
            0 => f64::NEG_INFINITY,
            n => reader.frame_time(n as usize - 1)?,
        };
        let header = reader.header().clone();
        let (storage, kept_len) = (
            reader.storage,
            reader.data_start + frames * reader.record_len,
        );
        drop(reader);
        let json = header_json(&header)?;
        let mut file = std::fs::OpenOptions::new()
            .write(true)
            .open(path)
            .map_err(|e| io_error(path, e))?;
        file.set_len(kept_len)
            .and_then(|_| file.seek(SeekFrom::End(0)))
            .map_err(|e| io_error(path, e))?;
        Ok(TrajectoryWriter {
            path: path.to_path_buf(),
            file: BufWriter::with_capacity(1 << 20, file),
            json,
            tablets: header.tablet_count(),
            storage,
            drop_velocities: storage == VelocityStorage::None,
            frames_written: frames,
            last_time_s,
            record: Vec::new(),
        })
    }

    /// Frames appended so far.
    pub fn frames_written(&self) -> u64 {
        self.frames_written
    }

    /// Appends one frame. Its pose count must equal the header's tablet count
    /// and its time must not be before the previous frame's.
    pub fn append(&mut self, frame: &Frame) -> Result<(), TrajectoryError> {
        self.check_frame(frame)?;
        if self.storage == VelocityStorage::Auto {
            self.resolve_auto_storage(frame)?;
        }
        self.encode(frame);
        self.file
            .write_all(&self.record)
            .map_err(|e| io_error(&self.path, e))?;
        self.frames_written += 1;
        self.last_time_s = frame.time_s;
        Ok(())
    }

    /// Flushes the frames so far to disk (fsync), keeping the writer open:
    /// what a checkpoint relies on.
    pub fn sync(&mut self) -> Result<(), TrajectoryError> {
        self.file.flush().map_err(|e| io_error(&self.path, e))?;
        self.file
            .get_ref()
            .sync_all()
            .map_err(|e| io_error(&self.path, e))
    }

    /// Flushes and fsyncs the file.
    pub fn finish(mut self) -> Result<(), TrajectoryError> {
        self.sync()
    }

    fn mismatch(&self, frame: &Frame, reason: String) -> TrajectoryError {
        TrajectoryError::FrameMismatch {
            path: self.path.display().to_string(),
            time_s: frame.time_s,
            reason,
        }
    }

    fn check_frame(&self, frame: &Frame) -> Result<(), TrajectoryError> {
        if frame.poses.len() != self.tablets {
            return Err(self.mismatch(
                frame,
                format!(
                    "it has {} poses but the header has {} tablets; write one pose per tablet",
                    frame.poses.len(),
                    self.tablets
                ),
            ));
        }
        if !frame.time_s.is_finite() || frame.time_s < self.last_time_s {
            return Err(self.mismatch(
                frame,
                format!(
                    "its time must be finite and not before the previous frame's ({} s)",
                    self.last_time_s
                ),
            ));
        }
        let carries = frame.velocities.is_some() || frame.angular_velocities.is_some();
        if carries && self.storage == VelocityStorage::None && !self.drop_velocities {
            return Err(self.mismatch(
                frame,
                "it carries velocities but the first frame did not, so the file stores none; give every frame velocities, or create the writer with WriterOptions { velocities: VelocityStorage::F32 } (or None to drop them)".into(),
            ));
        }
        for (name, block) in [
            ("velocities", &frame.velocities),
            ("angular_velocities", &frame.angular_velocities),
        ] {
            if let Some(values) = block {
                if values.len() != self.tablets {
                    return Err(self.mismatch(
                        frame,
                        format!(
                            "it has {} {name} but {} tablets; give one per tablet or none",
                            values.len(),
                            self.tablets
                        ),
                    ));
                }
            }
        }
        Ok(())
    }

    fn resolve_auto_storage(&mut self, frame: &Frame) -> Result<(), TrajectoryError> {
        let has_velocities = frame.velocities.is_some() || frame.angular_velocities.is_some();
        self.storage = if has_velocities {
            VelocityStorage::F32
        } else {
            VelocityStorage::None
        };
        if has_velocities {
            let preamble = preamble_bytes(self.storage, self.tablets, &self.json);
            let path = self.path.clone();
            self.file
                .seek(SeekFrom::Start(0))
                .and_then(|_| self.file.write_all(&preamble))
                .and_then(|_| self.file.seek(SeekFrom::End(0)))
                .map_err(|e| io_error(&path, e))?;
        }
        Ok(())
    }

    fn encode(&mut self, frame: &Frame) {
        let out = &mut self.record;
        out.clear();
        let mut flags = 0u32;
        let stored = self.storage.component_bytes() > 0;
        if stored && frame.velocities.is_some() {
            flags |= FLAG_VELOCITIES;
        }
        if stored && frame.angular_velocities.is_some() {
            flags |= FLAG_ANGULAR_VELOCITIES;
        }
        out.extend_from_slice(&FRAME_MARKER);
        out.extend_from_slice(&(self.frames_written as u32).to_le_bytes());
        out.extend_from_slice(&frame.time_s.to_le_bytes());
        out.extend_from_slice(&flags.to_le_bytes());
        out.extend_from_slice(&0u32.to_le_bytes());
        for pose in &frame.poses {
            let (p, q) = (pose.position, pose.orientation);
            for value in [p.x, p.y, p.z, q.w, q.x, q.y, q.z] {
                out.extend_from_slice(&value.to_le_bytes());
            }
        }
        if stored {
            let zeros = vec![DVec3::ZERO; self.tablets];
            for block in [&frame.velocities, &frame.angular_velocities] {
                let values = block.as_deref().unwrap_or(&zeros);
                for v in values {
                    for c in [v.x, v.y, v.z] {
                        push_float(out, c, self.storage);
                    }
                }
            }
        }
        let crc = crc32fast::hash(out);
        out.extend_from_slice(&crc.to_le_bytes());
    }
}

fn push_float(out: &mut Vec<u8>, value: f64, storage: VelocityStorage) {
    if storage == VelocityStorage::F32 {
        out.extend_from_slice(&(value as f32).to_le_bytes());
    } else {
        out.extend_from_slice(&value.to_le_bytes());
    }
}

/// Where a file cut off mid-frame (a killed run) stopped.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Truncation {
    /// Whole frames before the cut (all readable).
    pub whole_frames: usize,
    /// Byte offset where the partial frame starts.
    pub partial_frame_offset: u64,
    /// Bytes of the partial frame present.
    pub partial_bytes: u64,
    /// Bytes a whole frame needs.
    pub frame_bytes: u64,
}

/// Reads a `.pctraj` file: the header at open, any frame on demand by
/// seeking to its offset (frames are fixed-size), each checked by its CRC32.
#[derive(Debug)]
pub struct TrajectoryReader {
    path: PathBuf,
    file: File,
    header: TrajectoryHeader,
    storage: VelocityStorage,
    data_start: u64,
    record_len: u64,
    frame_count: usize,
    file_len: u64,
    truncation: Option<Truncation>,
    buffer: Vec<u8>,
}

/// The 32-byte preamble of a `.pctraj` file, checked.
struct Preamble {
    storage: VelocityStorage,
    tablets: usize,
    json_len: u64,
    json_crc: u32,
}

fn bad_header(path: &Path, reason: String) -> TrajectoryError {
    TrajectoryError::BadHeader {
        path: path.display().to_string(),
        reason,
    }
}

impl Preamble {
    /// Reads and checks the preamble at the start of `file` (of `file_len`
    /// bytes): magic, version, checksum, velocity storage, and that the JSON
    /// header it announces fits in the file.
    fn read(file: &mut File, path: &Path, file_len: u64) -> Result<Self, TrajectoryError> {
        let bad = |reason: String| bad_header(path, reason);
        let mut preamble = [0u8; 32];
        file.read_exact(&mut preamble).map_err(|_| {
            bad(format!(
                "the file has {file_len} bytes, fewer than the 32-byte preamble"
            ))
        })?;
        if preamble[0..8] != MAGIC {
            return Err(bad("it does not start with the .pctraj magic bytes".into()));
        }
        let version = u16::from_le_bytes([preamble[8], preamble[9]]);
        if version != FORMAT_VERSION {
            return Err(TrajectoryError::UnsupportedVersion {
                path: path.display().to_string(),
                version,
                supported: FORMAT_VERSION,
            });
        }
        if crc32fast::hash(&preamble[0..28]) != le_u32(&preamble[28..32]) {
            return Err(bad("the preamble checksum does not match".into()));
        }
        let storage = VelocityStorage::from_code(preamble[10])
            .ok_or_else(|| bad(format!("unknown velocity storage code {}", preamble[10])))?;
        let json_len = u64::from_le_bytes(bytes8(&preamble[16..24]));
        if PREAMBLE_LEN + json_len > file_len {
            return Err(bad(format!(
                "the JSON header of {json_len} bytes is cut off (file has {file_len} bytes)"
            )));
        }
        Ok(Preamble {
            storage,
            tablets: le_u32(&preamble[12..16]) as usize,
            json_len,
            json_crc: le_u32(&preamble[24..28]),
        })
    }

    /// Reads the JSON header that follows the preamble and checks it against
    /// its checksum, the preamble's tablet count and itself.
    fn read_header(
        &self,
        file: &mut File,
        path: &Path,
    ) -> Result<TrajectoryHeader, TrajectoryError> {
        let bad = |reason: String| bad_header(path, reason);
        let mut json = vec![0u8; self.json_len as usize];
        file.read_exact(&mut json).map_err(|e| io_error(path, e))?;
        if crc32fast::hash(&json) != self.json_crc {
            return Err(bad("the JSON header checksum does not match".into()));
        }
        let envelope: HeaderEnvelope = serde_json::from_slice(&json)
            .map_err(|e| bad(format!("the JSON header does not parse: {e}")))?;
        let header = envelope.header;
        if header.tablet_count() != self.tablets {
            return Err(bad(format!(
                "the preamble says {} tablets but the JSON header lists {}",
                self.tablets,
                header.tablet_count()
            )));
        }
        validate_header(&header)?;
        Ok(header)
    }
}

impl TrajectoryReader {
    /// Opens `path`, reading and checking only the preamble and header.
    pub fn open(path: &Path) -> Result<Self, TrajectoryError> {
        let mut file = File::open(path).map_err(|e| io_error(path, e))?;
        let file_len = file.metadata().map_err(|e| io_error(path, e))?.len();
        let preamble = Preamble::read(&mut file, path, file_len)?;
        let header = preamble.read_header(&mut file, path)?;
        let data_start = PREAMBLE_LEN + preamble.json_len;
        let record_len = frame_record_len(preamble.tablets, preamble.storage);
        let data_len = file_len - data_start;
        let frame_count = (data_len / record_len) as usize;
        let partial_bytes = data_len % record_len;
        let truncation = (partial_bytes > 0).then_some(Truncation {
            whole_frames: frame_count,
            partial_frame_offset: data_start + frame_count as u64 * record_len,
            partial_bytes,
            frame_bytes: record_len,
        });
        Ok(TrajectoryReader {
            path: path.to_path_buf(),
            file,
            header,
            storage: preamble.storage,
            data_start,
            record_len,
            frame_count,
            file_len,
            truncation,
            buffer: Vec::new(),
        })
    }

    /// The header.
    pub fn header(&self) -> &TrajectoryHeader {
        &self.header
    }

    /// Whole frames in the file.
    pub fn frame_count(&self) -> usize {
        self.frame_count
    }

    /// How velocities are stored.
    pub fn velocity_storage(&self) -> VelocityStorage {
        self.storage
    }

    /// Size of the file in bytes.
    pub fn file_len(&self) -> u64 {
        self.file_len
    }

    /// Bytes of one frame record.
    pub fn frame_bytes(&self) -> u64 {
        self.record_len
    }

    /// Where a file cut off mid-frame stopped, or `None` if it ends on a frame
    /// boundary.
    pub fn truncation(&self) -> Option<&Truncation> {
        self.truncation.as_ref()
    }

    /// Reads frame `index` (seeking to it, not reading the frames before it)
    /// and checks its CRC32.
    pub fn read_frame(&mut self, index: usize) -> Result<Frame, TrajectoryError> {
        if index >= self.frame_count {
            return Err(TrajectoryError::FrameOutOfRange {
                path: self.path.display().to_string(),
                frame: index,
                count: self.frame_count,
            });
        }
        let offset = self.data_start + index as u64 * self.record_len;
        self.buffer.resize(self.record_len as usize, 0);
        self.file
            .seek(SeekFrom::Start(offset))
            .and_then(|_| self.file.read_exact(&mut self.buffer))
            .map_err(|e| io_error(&self.path, e))?;
        self.check_record(index, offset)?;
        Ok(decode_record(
            &self.buffer,
            self.header.tablet_count(),
            self.storage,
        ))
    }

    /// Reads every whole frame in order.
    pub fn read_all(&mut self) -> Result<Vec<Frame>, TrajectoryError> {
        (0..self.frame_count).map(|i| self.read_frame(i)).collect()
    }

    /// Iterates over the whole frames in order, each read on demand.
    pub fn frames(&mut self) -> impl Iterator<Item = Result<Frame, TrajectoryError>> + '_ {
        (0..self.frame_count).map(move |index| self.read_frame(index))
    }

    /// Reads only the time of frame `index` (no checksum check).
    pub fn frame_time(&mut self, index: usize) -> Result<f64, TrajectoryError> {
        let offset = self.data_start + index as u64 * self.record_len + 8;
        let mut bytes = [0u8; 8];
        self.file
            .seek(SeekFrom::Start(offset))
            .and_then(|_| self.file.read_exact(&mut bytes))
            .map_err(|e| io_error(&self.path, e))?;
        Ok(f64::from_le_bytes(bytes))
    }

    fn check_record(&self, index: usize, offset: u64) -> Result<(), TrajectoryError> {
        let body_len = self.buffer.len() - 4;
        let stored = le_u32(&self.buffer[body_len..]);
        let computed = crc32fast::hash(&self.buffer[..body_len]);
        let marker_ok = self.buffer[0..4] == FRAME_MARKER;
        let index_ok = le_u32(&self.buffer[4..8]) as usize == index;
        if stored != computed || !marker_ok || !index_ok {
            return Err(TrajectoryError::Checksum {
                path: self.path.display().to_string(),
                frame: index,
                offset,
                stored,
                computed,
            });
        }
        Ok(())
    }
}

fn decode_record(bytes: &[u8], tablets: usize, storage: VelocityStorage) -> Frame {
    let time_s = f64::from_le_bytes(bytes8(&bytes[8..16]));
    let flags = le_u32(&bytes[16..20]);
    let mut cursor = FRAME_HEAD_LEN;
    let next_f64 = |cursor: &mut usize| {
        let value = f64::from_le_bytes(bytes8(&bytes[*cursor..*cursor + 8]));
        *cursor += 8;
        value
    };
    let poses = (0..tablets)
        .map(|_| {
            let mut v = [0.0; 7];
            for value in &mut v {
                *value = next_f64(&mut cursor);
            }
            Pose {
                position: DVec3::new(v[0], v[1], v[2]),
                orientation: DQuat::from_xyzw(v[4], v[5], v[6], v[3]),
            }
        })
        .collect();
    let width = storage.component_bytes();
    let read_block = |cursor: &mut usize| -> Vec<DVec3> {
        (0..tablets)
            .map(|_| {
                let mut c = [0.0; 3];
                for value in &mut c {
                    *value = read_float(&bytes[*cursor..*cursor + width]);
                    *cursor += width;
                }
                DVec3::from_array(c)
            })
            .collect()
    };
    let (mut velocities, mut angular_velocities) = (None, None);
    if width > 0 {
        let v = read_block(&mut cursor);
        let w = read_block(&mut cursor);
        velocities = (flags & FLAG_VELOCITIES != 0).then_some(v);
        angular_velocities = (flags & FLAG_ANGULAR_VELOCITIES != 0).then_some(w);
    }
    Frame {
        time_s,
        poses,
        velocities,
        angular_velocities,
    }
}

fn read_float(bytes: &[u8]) -> f64 {
    if bytes.len() == 4 {
        f32::from_le_bytes([bytes[0], bytes[1], bytes[2], bytes[3]]) as f64
    } else {
        f64::from_le_bytes(bytes8(bytes))
    }
}

fn le_u32(bytes: &[u8]) -> u32 {
    u32::from_le_bytes([bytes[0], bytes[1], bytes[2], bytes[3]])
}

fn bytes8(bytes: &[u8]) -> [u8; 8] {
    let mut out = [0u8; 8];
    out.copy_from_slice(&bytes[..8]);
    out
}

/// Writes a whole trajectory to a `.pctraj` file.
pub fn write_pctraj(
    path: &Path,
    header: &TrajectoryHeader,
    frames: &[Frame],
) -> Result<(), TrajectoryError> {
    let mut writer = TrajectoryWriter::create(path, header)?;
    for frame in frames {
        writer.append(frame)?;
    }
    writer.finish()
}
