//! ParaView export: one VTK XML unstructured grid (`.vtu`, ASCII) per frame
//! with every tablet's triangle mesh at its pose, cell data `tablet_id`,
//! `surface` (0 cap, 1 band) and optionally `coating_thickness_m`; a `.pvd`
//! collection with the frame times; and the pan as a surface `pan.vtu`.
//! The cap/band split is the study's (Eqs. 2-4: coating mass on cap and band).

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use glam::DVec3;
use pancoat_geometry::io::write_atomically;
use pancoat_geometry::Surface;

use crate::{Frame, PanRecord, TrajectoryError, TrajectoryHeader};

/// VTK's cell type code of a triangle.
pub const VTK_TRIANGLE: u8 = 5;

/// A triangle soup ready to write: points, triangles and per-cell data.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct TriangleGrid {
    /// Points, m.
    pub points: Vec<DVec3>,
    /// Point indices of each triangle.
    pub triangles: Vec<[u32; 3]>,
    /// Integer cell arrays (name, one value per triangle).
    pub int_cells: Vec<(String, Vec<i64>)>,
    /// Float cell arrays (name, one value per triangle).
    pub float_cells: Vec<(String, Vec<f64>)>,
}

/// The tablets of one frame at their poses. `coating_thickness_m`, when
/// given, holds per tablet one thickness per triangle of its shape's mesh.
pub fn frame_grid(
    header: &TrajectoryHeader,
    frame: &Frame,
    coating_thickness_m: Option<&[Vec<f64>]>,
) -> Result<TriangleGrid, TrajectoryError> {
    if frame.poses.len() != header.tablet_count() {
        return Err(TrajectoryError::InvalidOption {
            reason: format!(
                "frame at t = {} s has {} poses for {} tablets",
                frame.time_s,
                frame.poses.len(),
                header.tablet_count()
            ),
        });
    }
    let mut grid = TriangleGrid::default();
    let (mut ids, mut surfaces, mut thickness) = (Vec::new(), Vec::new(), Vec::new());
    for (tablet, pose) in frame.poses.iter().enumerate() {
        let shape = header.tablet_shapes[tablet] as usize;
        let mesh = &header
            .shapes
            .get(shape)
            .ok_or_else(|| TrajectoryError::InvalidHeader {
                reason: format!("tablet {tablet} refers to a missing shape {shape}"),
            })?
            .mesh;
        let base = grid.points.len() as u32;
        grid.points
            .extend(mesh.vertices.iter().map(|v| pose.transform_point(*v)));
        grid.triangles
            .extend(mesh.triangles.iter().map(|t| t.map(|i| i + base)));
        ids.extend(std::iter::repeat_n(tablet as i64, mesh.triangles.len()));
        surfaces.extend(mesh.tags.iter().map(|t| match t {
            Surface::Cap => 0,
            Surface::Band => 1,
        }));
        if let Some(all) = coating_thickness_m {
            let values = all.get(tablet).filter(|v| v.len() == mesh.triangles.len());
            let values = values.ok_or_else(|| TrajectoryError::InvalidOption {
                reason: format!(
                    "coating thickness of tablet {tablet}: expected {} values (one per triangle)",
                    mesh.triangles.len()
                ),
            })?;
            thickness.extend_from_slice(values);
        }
    }
    grid.int_cells.push(("tablet_id".into(), ids));
    grid.int_cells.push(("surface".into(), surfaces));
    if coating_thickness_m.is_some() {
        grid.float_cells
            .push(("coating_thickness_m".into(), thickness));
    }
    Ok(grid)
}

/// The pan's inner surface: the cylinder wall (radius, length along z,
/// centred on the origin) and the two end walls, `part` 0 wall, 1 end.
pub fn pan_grid(pan: &PanRecord, segments: usize) -> TriangleGrid {
    let segments = segments.max(8);
    let half = pan.length_m / 2.0;
    let mut grid = TriangleGrid::default();
    for z in [-half, half] {
        for k in 0..segments {
            let angle = std::f64::consts::TAU * k as f64 / segments as f64;
            grid.points.push(DVec3::new(
                pan.radius_m * angle.cos(),
                pan.radius_m * angle.sin(),
                z,
            ));
        }
    }
    let centres = [grid.points.len() as u32, grid.points.len() as u32 + 1];
    grid.points.push(DVec3::new(0.0, 0.0, -half));
    grid.points.push(DVec3::new(0.0, 0.0, half));
    let mut part = Vec::new();
    let n = segments as u32;
    for k in 0..n {
        let next = (k + 1) % n;
        grid.triangles.push([k, next, n + next]);
        grid.triangles.push([k, n + next, n + k]);
        part.extend([0, 0]);
    }
    for k in 0..n {
        let next = (k + 1) % n;
        grid.triangles.push([centres[0], next, k]);
        grid.triangles.push([centres[1], n + k, n + next]);
        part.extend([1, 1]);
    }
    grid.int_cells.push(("part".into(), part));
    grid
}

/// How the data arrays of a `.vtu` are written.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum VtuEncoding {
    /// Plain text numbers (largest files; float64 points).
    Ascii,
    /// `format="binary"`: zlib-compressed blocks (`vtkZLibDataCompressor`,
    /// UInt64 headers), base64-encoded; float32 points, int32 indices.
    #[default]
    ZlibBinary,
}

/// One data array's values.
enum Values<'a> {
    F64(&'a [f64]),
    F32(Vec<f32>),
    I64(Vec<i64>),
    I32(Vec<i32>),
    U8(Vec<u8>),
}

impl Values<'_> {
    fn vtk_type(&self) -> &'static str {
        match self {
            Values::F64(_) => "Float64",
            Values::F32(_) => "Float32",
            Values::I64(_) => "Int64",
            Values::I32(_) => "Int32",
            Values::U8(_) => "UInt8",
        }
    }

    fn write_ascii(&self, out: &mut String) {
        match self {
            Values::F64(v) => write_lines(out, v.iter()),
            Values::F32(v) => write_lines(out, v.iter()),
            Values::I64(v) => write_lines(out, v.iter()),
            Values::I32(v) => write_lines(out, v.iter()),
            Values::U8(v) => write_lines(out, v.iter()),
        }
    }

    fn bytes(&self) -> Vec<u8> {
        match self {
            Values::F64(v) => v.iter().flat_map(|x| x.to_le_bytes()).collect(),
            Values::F32(v) => v.iter().flat_map(|x| x.to_le_bytes()).collect(),
            Values::I64(v) => v.iter().flat_map(|x| x.to_le_bytes()).collect(),
            Values::I32(v) => v.iter().flat_map(|x| x.to_le_bytes()).collect(),
            Values::U8(v) => v.clone(),
        }
    }
}

fn write_lines<T: std::fmt::Display>(out: &mut String, values: impl Iterator<Item = T>) {
    for (k, value) in values.enumerate() {
        let _ = write!(out, "{value}");
        out.push(if k % 16 == 15 { '\n' } else { ' ' });
    }
    out.push('\n');
}

/// Uncompressed bytes per zlib block, as VTK writes them.
pub const VTK_BLOCK_BYTES: usize = 32768;

/// VTK's compressed binary layout: base64 of the UInt64 header
/// `[blocks, block size, last partial block size (0 if full), compressed
/// sizes...]`, followed by base64 of the concatenated zlib blocks.
fn zlib_base64(raw: &[u8]) -> String {
    use std::io::Write as _;
    let blocks: Vec<Vec<u8>> = raw
        .chunks(VTK_BLOCK_BYTES)
        .map(|chunk| {
            let mut encoder =
                flate2::write::ZlibEncoder::new(Vec::new(), flate2::Compression::default());
            // Writing to a Vec cannot fail.
            let _ = encoder.write_all(chunk);
            encoder.finish().unwrap_or_default()
        })
        .collect();
    let mut header: Vec<u64> = vec![
        blocks.len() as u64,
        VTK_BLOCK_BYTES as u64,
        (raw.len() % VTK_BLOCK_BYTES) as u64,
    ];
    header.extend(blocks.iter().map(|b| b.len() as u64));
    let header_bytes: Vec<u8> = header.iter().flat_map(|x| x.to_le_bytes()).collect();
    let mut out = base64(&header_bytes);
    out.push_str(&base64(&blocks.concat()));
    out
}

/// Standard base64 (RFC 4648, with padding).
pub fn base64(bytes: &[u8]) -> String {
    const ALPHABET: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut out = String::with_capacity(bytes.len().div_ceil(3) * 4);
    for chunk in bytes.chunks(3) {
        let b = [
            chunk[0],
            *chunk.get(1).unwrap_or(&0),
            *chunk.get(2).unwrap_or(&0),
        ];
        let n = (u32::from(b[0]) << 16) | (u32::from(b[1]) << 8) | u32::from(b[2]);
        for k in 0..4 {
            if k <= chunk.len() {
                out.push(ALPHABET[((n >> (18 - 6 * k)) & 63) as usize] as char);
            } else {
                out.push('=');
            }
        }
    }
    out
}

fn write_array(
    out: &mut String,
    name: Option<&str>,
    components: usize,
    values: &Values,
    encoding: VtuEncoding,
) {
    let name = name.map(|n| format!(" Name=\"{n}\"")).unwrap_or_default();
    let format = match encoding {
        VtuEncoding::Ascii => "ascii",
        VtuEncoding::ZlibBinary => "binary",
    };
    let _ = writeln!(
        out,
        "<DataArray type=\"{}\"{name} NumberOfComponents=\"{components}\" format=\"{format}\">",
        values.vtk_type()
    );
    match encoding {
        VtuEncoding::Ascii => values.write_ascii(out),
        VtuEncoding::ZlibBinary => {
            out.push_str(&zlib_base64(&values.bytes()));
            out.push('\n');
        }
    }
    out.push_str("</DataArray>\n");
}

/// The grid as a VTK XML `UnstructuredGrid` file (ASCII).
pub fn vtu_text(grid: &TriangleGrid) -> String {
    vtu_text_encoded(grid, VtuEncoding::Ascii)
}

/// The grid as a VTK XML `UnstructuredGrid` file in the given encoding.
pub fn vtu_text_encoded(grid: &TriangleGrid, encoding: VtuEncoding) -> String {
    let binary = encoding == VtuEncoding::ZlibBinary;
    let mut out = String::with_capacity(64 * grid.points.len() + 64 * grid.triangles.len());
    let compressor = if binary {
        " compressor=\"vtkZLibDataCompressor\""
    } else {
        ""
    };
    let _ = write!(
        out,
        "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\"{compressor}>\n<UnstructuredGrid>\n<Piece NumberOfPoints=\"{}\" NumberOfCells=\"{}\">\n<Points>\n",
        grid.points.len(),
        grid.triangles.len()
    );
    let coordinates: Vec<f64> = grid.points.iter().flat_map(|p| p.to_array()).collect();
    let points = if binary {
        Values::F32(coordinates.iter().map(|&c| c as f32).collect())
    } else {
        Values::F64(&coordinates)
    };
    write_array(&mut out, None, 3, &points, encoding);
    out.push_str("</Points>\n<Cells>\n");
    let connectivity = grid.triangles.iter().flatten().map(|&i| i as i64);
    let offsets = (1..=grid.triangles.len()).map(|k| 3 * k as i64);
    let (connectivity, offsets) = if binary {
        (
            Values::I32(connectivity.map(|i| i as i32).collect()),
            Values::I32(offsets.map(|i| i as i32).collect()),
        )
    } else {
        (
            Values::I64(connectivity.collect()),
            Values::I64(offsets.collect()),
        )
    };
    write_array(&mut out, Some("connectivity"), 1, &connectivity, encoding);
    write_array(&mut out, Some("offsets"), 1, &offsets, encoding);
    let types = Values::U8(vec![VTK_TRIANGLE; grid.triangles.len()]);
    write_array(&mut out, Some("types"), 1, &types, encoding);
    out.push_str("</Cells>\n<CellData>\n");
    for (name, values) in &grid.int_cells {
        let values = if binary {
            Values::I32(values.iter().map(|&v| v as i32).collect())
        } else {
            Values::I64(values.clone())
        };
        write_array(&mut out, Some(name), 1, &values, encoding);
    }
    for (name, values) in &grid.float_cells {
        write_array(&mut out, Some(name), 1, &Values::F64(values), encoding);
    }
    out.push_str("</CellData>\n</Piece>\n</UnstructuredGrid>\n</VTKFile>\n");
    out
}

/// Writes a VTK series frame by frame, then the `.pvd` collection.
#[derive(Debug)]
pub struct VtkSeriesWriter {
    dir: PathBuf,
    stem: String,
    entries: Vec<(f64, String)>,
    pan_file: Option<String>,
    encoding: VtuEncoding,
}

impl VtkSeriesWriter {
    /// Creates `dir` and writes `pan.vtu` when the header has a pan.
    /// Frame files are `<stem>_00000.vtu`, the collection `<stem>.pvd`.
    pub fn create(
        dir: &Path,
        stem: &str,
        header: &TrajectoryHeader,
    ) -> Result<Self, TrajectoryError> {
        Self::create_encoded(dir, stem, header, VtuEncoding::default())
    }

    /// As [`create`](Self::create), choosing the encoding of the data arrays.
    pub fn create_encoded(
        dir: &Path,
        stem: &str,
        header: &TrajectoryHeader,
        encoding: VtuEncoding,
    ) -> Result<Self, TrajectoryError> {
        std::fs::create_dir_all(dir).map_err(|e| crate::error::io_error(dir, e))?;
        let mut pan_file = None;
        if let Some(pan) = &header.pan {
            let name = format!("{stem}_pan.vtu");
            write_atomically(
                &dir.join(&name),
                vtu_text_encoded(&pan_grid(pan, 72), encoding).as_bytes(),
            )?;
            pan_file = Some(name);
        }
        Ok(VtkSeriesWriter {
            dir: dir.to_path_buf(),
            stem: stem.to_string(),
            entries: Vec::new(),
            pan_file,
            encoding,
        })
    }

    /// Writes one frame's `.vtu`; returns its path.
    pub fn write_frame(
        &mut self,
        header: &TrajectoryHeader,
        frame: &Frame,
        coating_thickness_m: Option<&[Vec<f64>]>,
    ) -> Result<PathBuf, TrajectoryError> {
        let grid = frame_grid(header, frame, coating_thickness_m)?;
        let name = format!("{}_{:05}.vtu", self.stem, self.entries.len());
        let path = self.dir.join(&name);
        write_atomically(&path, vtu_text_encoded(&grid, self.encoding).as_bytes())?;
        self.entries.push((frame.time_s, name));
        Ok(path)
    }

    /// Writes the `.pvd` collection (tablets part 0, pan part 1) and returns its path.
    pub fn finish(self) -> Result<PathBuf, TrajectoryError> {
        let mut out = String::from("<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n<Collection>\n");
        for (time_s, file) in &self.entries {
            let _ = writeln!(
                out,
                "<DataSet timestep=\"{time_s}\" group=\"\" part=\"0\" file=\"{file}\"/>"
            );
            if let Some(pan) = &self.pan_file {
                let _ = writeln!(
                    out,
                    "<DataSet timestep=\"{time_s}\" group=\"\" part=\"1\" file=\"{pan}\"/>"
                );
            }
        }
        out.push_str("</Collection>\n</VTKFile>\n");
        let path = self.dir.join(format!("{}.pvd", self.stem));
        write_atomically(&path, out.as_bytes())?;
        Ok(path)
    }
}
