//! Loading any supported trajectory (`.pctraj`, CSV, LIGGGHTS/LAMMPS text
//! dumps, each optionally gzip-compressed), the format recognised from the
//! content unless forced, and saving by extension.

use std::fs::File;
use std::io::{BufRead, BufReader, Read};
use std::path::{Path, PathBuf};

use pancoat_geometry::clump::read_template;
use pancoat_geometry::{
    builtin_tablet, builtin_tablets, mass_properties, ClumpSphere, Tablet, TabletMesh,
};

use crate::csv::{frames_from_csv, frames_to_csv};
use crate::dump::{
    parse_dump, snapshots_to_frames, DumpReader, DumpSettings, FitReport, SnapshotConverter,
};
use crate::error::io_error;
use crate::frame_map::{FrameMap, SourceFrame};
use crate::native::{write_pctraj, TrajectoryWriter, MAGIC};
use crate::{
    Frame, PanRecord, ShapeRecord, TrajectoryError, TrajectoryHeader, TrajectoryReader, Truncation,
};

/// The input formats pancoat reads.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum InputFormat {
    /// pancoat's own `.pctraj`.
    Native,
    /// CSV rows `time,tablet,x,y,z,qw,qx,qy,qz`.
    Csv,
    /// A LIGGGHTS / LAMMPS `dump custom` text file.
    Dump,
}

impl InputFormat {
    /// Parses `pctraj`/`native`, `csv`, `dump`/`liggghts`/`lammps`.
    pub fn parse(name: &str) -> Option<Self> {
        match name.to_ascii_lowercase().as_str() {
            "pctraj" | "native" => Some(InputFormat::Native),
            "csv" => Some(InputFormat::Csv),
            "dump" | "liggghts" | "lammps" => Some(InputFormat::Dump),
            _ => None,
        }
    }
}

/// The tablet shape to record for imports (CSV and dumps carry none).
#[derive(Debug, Clone, PartialEq)]
pub enum ShapeChoice {
    /// A built-in tablet by name (`biconvex`, `flat`, `ellipse`, `star`).
    Builtin(String),
    /// A tablet built or imported by the caller.
    Tablet(Box<Tablet>),
    /// A ready shape record.
    Record(Box<ShapeRecord>),
}

/// Options of [`load_trajectory`] for inputs from other codes.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ImportOptions {
    /// Force the input format instead of recognising it from the content.
    pub format: Option<InputFormat>,
    /// The clump template file (`x y z r` lines, dump length units, tablet
    /// mesh frame) for per-sphere dumps.
    pub template_path: Option<PathBuf>,
    /// The template's spheres directly (wins over `template_path`).
    pub template_spheres: Option<Vec<ClumpSphere>>,
    /// Seconds per step for dumps that carry step numbers.
    pub timestep_s: Option<f64>,
    /// The source's frame and units (default: pancoat's own, in metres).
    pub source_frame: SourceFrame,
    /// The tablet shape. Default: for a per-sphere dump, the built-in tablet
    /// whose bounding box is nearest the template's; otherwise `flat`.
    pub shape: Option<ShapeChoice>,
    /// The pan, if known (recorded in the header).
    pub pan: Option<PanRecord>,
}

/// What an import found, besides the frames.
#[derive(Debug, Clone, PartialEq)]
pub struct ImportReport {
    /// The format read.
    pub format: InputFormat,
    /// Whether the input was gzip-compressed.
    pub gzip: bool,
    /// Rigid-fit residuals (per-sphere dumps only).
    pub fit: Option<FitReport>,
    /// How the shape was chosen.
    pub shape_note: String,
    /// Where a `.pctraj` file cut off mid-frame stopped (its whole frames
    /// are returned).
    pub truncation: Option<Truncation>,
}

/// Loads any supported trajectory. `.pctraj` files are read whole through
/// [`TrajectoryReader`]; text inputs are mapped through the options' source
/// frame onto pancoat's world frame.
pub fn load_trajectory(
    path: &Path,
    options: &ImportOptions,
) -> Result<(TrajectoryHeader, Vec<Frame>), TrajectoryError> {
    load_trajectory_with_report(path, options).map(|(h, f, _)| (h, f))
}

/// As [`load_trajectory`], also returning what the import found.
pub fn load_trajectory_with_report(
    path: &Path,
    options: &ImportOptions,
) -> Result<(TrajectoryHeader, Vec<Frame>, ImportReport), TrajectoryError> {
    let raw = std::fs::read(path).map_err(|e| io_error(path, e))?;
    let gzip = raw.starts_with(&[0x1f, 0x8b]);
    let format = options.format.unwrap_or_else(|| sniff(&raw, gzip));
    if format == InputFormat::Native {
        if gzip {
            return Err(TrajectoryError::InvalidOption {
                reason: format!(
                    "{}: .pctraj files are read by random access; decompress it first (gunzip)",
                    path.display()
                ),
            });
        }
        let mut reader = TrajectoryReader::open(path)?;
        let frames = reader.read_all()?;
        let report = ImportReport {
            format,
            gzip,
            fit: None,
            shape_note: "from the file".into(),
            truncation: reader.truncation().copied(),
        };
        return Ok((reader.header().clone(), frames, report));
    }
    let text = decode_text(path, raw, gzip)?;
    let name = path.display().to_string();
    let map = FrameMap::new(&options.source_frame)?;
    let template = load_template(options)?;
    let (frames, fit) = match format {
        InputFormat::Csv => (frames_from_csv(&text, &name, &map)?, None),
        _ => {
            let snapshots = parse_dump(&text, &name)?;
            let settings = DumpSettings {
                template: template.as_deref(),
                timestep_s: options.timestep_s,
            };
            let (frames, fit) = snapshots_to_frames(&snapshots, &settings, &map, &name)?;
            (frames, fit.per_sphere.then_some(fit))
        }
    };
    let (shape, shape_note) = choose_shape(options, template.as_deref(), map.scale)?;
    let tablets = frames.first().map_or(0, |f| f.poses.len());
    let source = source_note(format, &name, fit.as_ref());
    let header = imported_header(
        shape,
        tablets,
        options.pan,
        nominal_interval(&frames),
        source,
    );
    let report = ImportReport {
        format,
        gzip,
        fit,
        shape_note,
        truncation: None,
    };
    Ok((header, frames, report))
}

fn sniff(raw: &[u8], gzip: bool) -> InputFormat {
    if raw.starts_with(&MAGIC) {
        return InputFormat::Native;
    }
    let head: Vec<u8> = if gzip {
        let mut out = Vec::new();
        let _ = flate2::read::GzDecoder::new(raw)
            .take(4096)
            .read_to_end(&mut out);
        out
    } else {
        raw.iter().take(4096).copied().collect()
    };
    if head.starts_with(&MAGIC) {
        return InputFormat::Native;
    }
    let text = String::from_utf8_lossy(&head);
    if text.trim_start().starts_with("ITEM:") {
        InputFormat::Dump
    } else {
        InputFormat::Csv
    }
}

fn decode_text(path: &Path, raw: Vec<u8>, gzip: bool) -> Result<String, TrajectoryError> {
    let bytes = if gzip {
        let mut out = Vec::new();
        flate2::read::GzDecoder::new(raw.as_slice())
            .read_to_end(&mut out)
            .map_err(|e| io_error(path, e))?;
        out
    } else {
        raw
    };
    String::from_utf8(bytes).map_err(|e| TrajectoryError::Parse {
        path: path.display().to_string(),
        line: 0,
        reason: format!(
            "not UTF-8 text (byte {}); give a CSV or text dump",
            e.utf8_error().valid_up_to()
        ),
    })
}

fn load_template(options: &ImportOptions) -> Result<Option<Vec<ClumpSphere>>, TrajectoryError> {
    if let Some(spheres) = &options.template_spheres {
        return Ok(Some(spheres.clone()));
    }
    let Some(path) = &options.template_path else {
        return Ok(None);
    };
    let text = std::fs::read_to_string(path).map_err(|e| io_error(path, e))?;
    Ok(Some(read_template(&text, &path.display().to_string())?))
}

/// A built-in tablet's shape record: its default-resolution mesh, centroid
/// moved to the origin.
pub fn builtin_shape_record(name: &str) -> Result<ShapeRecord, TrajectoryError> {
    let builtin = builtin_tablet(name).ok_or_else(|| TrajectoryError::InvalidOption {
        reason: format!(
            "unknown tablet `{name}`: use one of {}",
            pancoat_geometry::ShapeName::list()
        ),
    })?;
    let mesh = builtin.shape.mesh(builtin.shape.default_resolution())?;
    Ok(ShapeRecord {
        name: builtin.name.to_string(),
        shape: Some(builtin.shape),
        mesh: centred(mesh),
    })
}

/// A shape record of a tablet.
pub fn tablet_shape_record(tablet: &Tablet) -> ShapeRecord {
    ShapeRecord {
        name: tablet.name.clone(),
        shape: tablet.shape.clone(),
        mesh: centred(tablet.mesh.clone()),
    }
}

fn centred(mut mesh: TabletMesh) -> TabletMesh {
    let centroid = mass_properties(&mesh, 1.0).centroid;
    mesh.translate(-centroid);
    mesh
}

fn sorted_extent(low: glam::DVec3, high: glam::DVec3) -> [f64; 3] {
    let mut e = (high - low).to_array();
    e.sort_by(f64::total_cmp);
    e
}

fn choose_shape(
    options: &ImportOptions,
    template: Option<&[ClumpSphere]>,
    scale: f64,
) -> Result<(ShapeRecord, String), TrajectoryError> {
    match (&options.shape, template) {
        (Some(ShapeChoice::Builtin(name)), _) => {
            Ok((builtin_shape_record(name)?, format!("--shape {name}")))
        }
        (Some(ShapeChoice::Tablet(tablet)), _) => {
            Ok((tablet_shape_record(tablet), "given tablet".into()))
        }
        (Some(ShapeChoice::Record(record)), _) => Ok(((**record).clone(), "given shape".into())),
        (None, Some(spheres)) => nearest_builtin(spheres, scale),
        (None, None) => Ok((
            builtin_shape_record("flat")?,
            "default flat (no --shape given)".into(),
        )),
    }
}

/// The built-in tablet whose sorted bounding-box extents are nearest (sum of
/// squared differences) those of the template's spheres with their radii.
fn nearest_builtin(
    spheres: &[ClumpSphere],
    scale: f64,
) -> Result<(ShapeRecord, String), TrajectoryError> {
    let low = spheres
        .iter()
        .map(|s| s.centre - s.radius)
        .fold(glam::DVec3::INFINITY, glam::DVec3::min);
    let high = spheres
        .iter()
        .map(|s| s.centre + s.radius)
        .fold(glam::DVec3::NEG_INFINITY, glam::DVec3::max);
    let target = sorted_extent(low * scale, high * scale);
    let mut best: Option<(f64, ShapeRecord)> = None;
    for builtin in builtin_tablets() {
        let record = builtin_shape_record(builtin.name)?;
        let (lo, hi) = record.mesh.bounds();
        let extent = sorted_extent(lo, hi);
        let distance: f64 = extent
            .iter()
            .zip(target)
            .map(|(a, b)| (a - b).powi(2))
            .sum();
        if best.as_ref().is_none_or(|(d, _)| distance < *d) {
            best = Some((distance, record));
        }
    }
    let (distance, record) = best.ok_or_else(|| TrajectoryError::InvalidOption {
        reason: "no built-in tablets".into(),
    })?;
    let note = format!(
        "{} (nearest built-in to the template's {:.2} x {:.2} x {:.2} mm box, off by {:.3} mm; --shape overrides)",
        record.name,
        target[2] * 1e3,
        target[1] * 1e3,
        target[0] * 1e3,
        distance.sqrt() * 1e3
    );
    Ok((record, note))
}

/// The header of a trajectory imported from another program: one shape
/// for all `tablets`, no config or seed of pancoat's.
fn imported_header(
    shape: ShapeRecord,
    tablets: usize,
    pan: Option<PanRecord>,
    frame_interval_s: f64,
    source: String,
) -> TrajectoryHeader {
    TrajectoryHeader {
        pancoat_version: env!("CARGO_PKG_VERSION").to_string(),
        config_hash: String::new(),
        seed: 0,
        shapes: vec![shape],
        tablet_shapes: vec![0; tablets],
        pan,
        frame_interval_s,
        source,
    }
}

fn nominal_interval(frames: &[Frame]) -> f64 {
    match frames {
        [first, second, ..] => second.time_s - first.time_s,
        _ => 0.0,
    }
}

fn source_note(format: InputFormat, name: &str, fit: Option<&FitReport>) -> String {
    let kind = match format {
        InputFormat::Csv => "CSV",
        _ => "LIGGGHTS/LAMMPS dump",
    };
    match fit {
        Some(fit) => format!(
            "{kind} {name}; rigid fit of the template, RMS residual max {:.3e} m, mean {:.3e} m",
            fit.max_rms_residual_m, fit.mean_rms_residual_m
        ),
        None => format!("{kind} {name}"),
    }
}

/// Output formats, from the file extension.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum OutputFormat {
    /// `.pctraj`.
    Native,
    /// `.csv`.
    Csv,
}

impl OutputFormat {
    /// The format for `path`'s extension.
    pub fn from_path(path: &Path) -> Result<Self, TrajectoryError> {
        match path
            .extension()
            .and_then(|e| e.to_str())
            .map(str::to_ascii_lowercase)
            .as_deref()
        {
            Some("pctraj") => Ok(OutputFormat::Native),
            Some("csv") => Ok(OutputFormat::Csv),
            _ => Err(TrajectoryError::InvalidOption {
                reason: format!(
                    "{}: unknown output format; name the file .pctraj or .csv",
                    path.display()
                ),
            }),
        }
    }
}

/// Saves a trajectory in the format of `path`'s extension (CSV written
/// atomically; `.pctraj` streamed).
pub fn save_trajectory(
    path: &Path,
    header: &TrajectoryHeader,
    frames: &[Frame],
) -> Result<(), TrajectoryError> {
    match OutputFormat::from_path(path)? {
        OutputFormat::Native => write_pctraj(path, header, frames),
        OutputFormat::Csv => {
            pancoat_geometry::io::write_atomically(path, frames_to_csv(frames).as_bytes())?;
            Ok(())
        }
    }
}

/// Whether `path` holds a text dump (gzip-compressed or not), by its first
/// bytes, or as `options` says.
pub fn is_dump(path: &Path, options: &ImportOptions) -> Result<bool, TrajectoryError> {
    if let Some(format) = options.format {
        return Ok(format == InputFormat::Dump);
    }
    // The first 64 KiB (compressed or not) hold far more than the 4 KiB of
    // text that `sniff` looks at.
    let mut head = Vec::with_capacity(1 << 16);
    File::open(path)
        .and_then(|file| file.take(1 << 16).read_to_end(&mut head))
        .map_err(|e| io_error(path, e))?;
    let gzip = head.starts_with(&[0x1f, 0x8b]);
    Ok(sniff(&head, gzip) == InputFormat::Dump)
}

/// Converts a LIGGGHTS/LAMMPS text dump (gzip-compressed or not) into a
/// `.pctraj` one snapshot at a time: memory holds one snapshot and one
/// frame whatever the dump's length. The output is written to
/// `OUTPUT.partial` and renamed when whole. The frame interval of the header
/// is that of the first two frames. Returns the header, the frame count and
/// what the import found.
pub fn stream_dump_to_pctraj(
    input: &Path,
    options: &ImportOptions,
    output: &Path,
) -> Result<(TrajectoryHeader, usize, ImportReport), TrajectoryError> {
    let file = File::open(input).map_err(|e| io_error(input, e))?;
    let mut file = BufReader::with_capacity(1 << 20, file);
    let gzip = file
        .fill_buf()
        .map_err(|e| io_error(input, e))?
        .starts_with(&[0x1f, 0x8b]);
    let source: Box<dyn BufRead> = if gzip {
        let decoder = flate2::read::GzDecoder::new(file);
        Box::new(BufReader::with_capacity(1 << 20, decoder))
    } else {
        Box::new(file)
    };
    let name = input.display().to_string();
    let map = FrameMap::new(&options.source_frame)?;
    let template = load_template(options)?;
    let settings = DumpSettings {
        template: template.as_deref(),
        timestep_s: options.timestep_s,
    };
    let mut snapshots = DumpReader::new(source, &name);
    let first = snapshots
        .next()
        .transpose()?
        .ok_or_else(|| TrajectoryError::Parse {
            path: name.clone(),
            line: 1,
            reason: "no snapshot".into(),
        })?;
    let mut converter = SnapshotConverter::new(&first, &settings, &map, &name)?;
    let mut pending = vec![converter.frame(&first)?];
    drop(first);
    if let Some(second) = snapshots.next().transpose()? {
        pending.push(converter.frame(&second)?);
    }
    let (shape, shape_note) = choose_shape(options, template.as_deref(), map.scale)?;
    let tablets = pending[0].poses.len();
    let per_sphere = converter.report().per_sphere;
    let fit_note = if per_sphere {
        "; rigid fit of the template (streamed: residuals in the conversion report)"
    } else {
        ""
    };
    let source = format!("LIGGGHTS/LAMMPS dump {name}{fit_note}");
    let header = imported_header(
        shape,
        tablets,
        options.pan,
        nominal_interval(&pending),
        source,
    );
    let partial = partial_path(output);
    let mut writer = TrajectoryWriter::create(&partial, &header)?;
    let mut count = 0;
    for frame in pending.drain(..) {
        writer.append(&frame)?;
        count += 1;
    }
    for snapshot in snapshots {
        writer.append(&converter.frame(&snapshot?)?)?;
        count += 1;
    }
    writer.finish()?;
    std::fs::rename(&partial, output).map_err(|e| io_error(output, e))?;
    let report = ImportReport {
        format: InputFormat::Dump,
        gzip,
        fit: per_sphere.then(|| converter.report()),
        shape_note,
        truncation: None,
    };
    Ok((header, count, report))
}

/// `OUTPUT.partial`, beside `output`.
/// Where a trajectory is written until it is whole: `NAME.partial` beside
/// `output`, renamed to `output` once the last frame is on disk.
pub fn partial_path(output: &Path) -> PathBuf {
    let mut name = output.file_name().unwrap_or_default().to_os_string();
    name.push(".partial");
    output.with_file_name(name)
}
