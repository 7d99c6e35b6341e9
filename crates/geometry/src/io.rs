//! Reading tablet meshes from STL and OBJ files, and writing OBJ, STL and PLY.

use std::fs::File;
use std::io::{BufReader, Write};
use std::path::Path;

use glam::DVec3;

use crate::mesh::{weld_vertices, Surface, TabletMesh};
use crate::GeometryError;

/// How an imported mesh is interpreted.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ImportOptions {
    /// Metres per file unit (CAD files for tablets are usually in mm: 1e-3).
    pub metres_per_unit: f64,
    /// A triangle whose outward normal is within this angle (degrees) of the
    /// tablet axis (local +z or -z) is tagged cap; the rest band.
    pub cap_angle_deg: f64,
}

impl Default for ImportOptions {
    fn default() -> Self {
        ImportOptions {
            metres_per_unit: 1e-3,
            cap_angle_deg: 60.0,
        }
    }
}

/// Mesh file formats pancoat writes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MeshFormat {
    /// Wavefront OBJ, cap and band triangles in groups `cap` and `band`.
    Obj,
    /// Binary STL.
    Stl,
    /// ASCII PLY with a per-face `tag` property (0 cap, 1 band).
    Ply,
}

impl MeshFormat {
    /// Parses `obj`, `stl` or `ply` (any case).
    pub fn parse(name: &str) -> Option<Self> {
        match name.to_ascii_lowercase().as_str() {
            "obj" => Some(MeshFormat::Obj),
            "stl" => Some(MeshFormat::Stl),
            "ply" => Some(MeshFormat::Ply),
            _ => None,
        }
    }
}

fn io_error(path: &Path, source: std::io::Error) -> GeometryError {
    GeometryError::Io {
        path: path.display().to_string(),
        source,
    }
}

/// Reads a closed tablet mesh from an `.stl` (ASCII or binary) or `.obj`
/// file, welds coincident vertices, checks it is watertight and consistently
/// oriented, and tags cap and band from the normals.
pub fn import_mesh(path: &Path, options: ImportOptions) -> Result<TabletMesh, GeometryError> {
    let name = path.display().to_string();
    let (vertices, triangles) =
        read_welded(path, options.metres_per_unit, "use a .stl or .obj file")?;
    let mut mesh = TabletMesh {
        vertices,
        tags: vec![Surface::Band; triangles.len()],
        triangles,
    };
    mesh.check_closed(&name)?;
    tag_by_normals(&mut mesh, options.cap_angle_deg);
    Ok(mesh)
}

/// How a pan mesh file is read: its unit, where its axis lies, and
/// whether its normals must be reversed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PanImport {
    /// Metres per file unit.
    pub metres_per_unit: f64,
    /// The axis and centre (see [`crate::pan::PanPlacement`]; the centre in
    /// metres).
    pub placement: crate::pan::PanPlacement,
    /// Reverse every triangle (for files whose normals face away from the
    /// tablets).
    pub flip_normals: bool,
    /// A point in the tablets' space, metres in the file's frame, for a
    /// mesh that is not one closed surface (see
    /// [`crate::pan::TabletSide::ReachableFrom`]); `None`: the pan's centre.
    pub inside_m: Option<DVec3>,
}

/// Reads a pan from an `.stl` (ASCII or binary) or `.obj` file, welds
/// coincident vertices, places it in pancoat's frame (axis +z, centre at the
/// origin) and checks it (see [`crate::pan::PanMesh::check`]). A mesh that
/// is one closed, consistently wound surface keeps its normals' side; any
/// other (open parts, mixed winding, edges shared three ways) is read as a
/// two-sided soup whose tablets' space is reached from `options.inside_m`
/// (duplicate and zero-area triangles dropped).
pub fn import_pan_mesh(
    path: &Path,
    options: PanImport,
) -> Result<crate::pan::PanMesh, GeometryError> {
    use crate::pan::TabletSide;
    let name = path.display().to_string();
    let (vertices, mut triangles) = read_welded(
        path,
        options.metres_per_unit,
        "use a .stl or .obj file for `pan.mesh_file`",
    )?;
    if options.flip_normals {
        for t in &mut triangles {
            t.swap(1, 2);
        }
    }
    let tablet_side = if crate::mesh::check_edges(&triangles, &name).is_ok() {
        TabletSide::Normals
    } else {
        triangles = without_repeats_and_slivers(&vertices, &triangles);
        let centre = || {
            let (low, high) = crate::mesh::vertex_bounds(&vertices);
            0.5 * (low + high)
        };
        TabletSide::ReachableFrom(
            options
                .inside_m
                .or(options.placement.centre_m)
                .unwrap_or_else(centre),
        )
    };
    let count = triangles.len();
    let mesh = crate::pan::PanMesh {
        vertices,
        triangles,
        parts: std::iter::once(0..count).collect(),
        tablet_side,
    }
    .placed(options.placement)?;
    mesh.check(&name)?;
    Ok(mesh)
}

/// `triangles` less those with the same three vertices as one before them
/// and those of no area (all three corners on a line), which a soup may
/// hold and which have no side to touch.
fn without_repeats_and_slivers(vertices: &[DVec3], triangles: &[[u32; 3]]) -> Vec<[u32; 3]> {
    let mut seen = std::collections::HashSet::with_capacity(triangles.len());
    triangles
        .iter()
        .copied()
        .filter(|tri| {
            let [a, b, c] = tri.map(|i| vertices[i as usize]);
            let longest_squared = (b - a)
                .length_squared()
                .max((c - b).length_squared())
                .max((a - c).length_squared());
            let twice_area = (b - a).cross(c - a).length();
            let mut key = *tri;
            key.sort_unstable();
            twice_area > 1e-9 * longest_squared && seen.insert(key)
        })
        .collect()
}

/// The vertices (scaled to metres) and triangles of an `.stl` or `.obj`
/// file, coincident vertices welded; `hint` says what to use for another
/// extension.
fn read_welded(path: &Path, metres_per_unit: f64, hint: &str) -> Result<Soup, GeometryError> {
    let extension = path
        .extension()
        .and_then(|e| e.to_str())
        .unwrap_or("")
        .to_ascii_lowercase();
    let (vertices, triangles) = match extension.as_str() {
        "stl" => read_stl(path)?,
        "obj" => read_obj(path)?,
        _ => {
            return Err(GeometryError::UnknownFormat {
                path: path.display().to_string(),
                hint: hint.into(),
            })
        }
    };
    let vertices: Vec<DVec3> = vertices.into_iter().map(|v| v * metres_per_unit).collect();
    let extent = bounds_extent(&vertices);
    Ok(weld_vertices(&vertices, &triangles, extent * 1e-9))
}

fn bounds_extent(vertices: &[DVec3]) -> f64 {
    let lo = vertices
        .iter()
        .fold(DVec3::splat(f64::INFINITY), |a, v| a.min(*v));
    let hi = vertices
        .iter()
        .fold(DVec3::splat(f64::NEG_INFINITY), |a, v| a.max(*v));
    let extent = (hi - lo).max_element();
    if extent.is_finite() && extent > 0.0 {
        extent
    } else {
        1.0
    }
}

/// Tags a triangle cap when its normal is within `cap_angle_deg` of +-z.
pub fn tag_by_normals(mesh: &mut TabletMesh, cap_angle_deg: f64) {
    let threshold = cap_angle_deg.to_radians().cos();
    for t in 0..mesh.triangle_count() {
        let n = mesh.triangle_normal(t);
        mesh.tags[t] = if n.z.abs() >= threshold {
            Surface::Cap
        } else {
            Surface::Band
        };
    }
}

type Soup = (Vec<DVec3>, Vec<[u32; 3]>);

/// Bytes of a binary STL's header and triangle count, and of each triangle.
const STL_HEADER_BYTES: u64 = 84;
const STL_TRIANGLE_BYTES: u64 = 50;

/// Refuses a binary STL whose triangle count does not match its size
/// before anything is read (a count of 1e9 in a 1 KB file must not make
/// the reader try to hold 1e9 triangles).
fn check_stl_size(path: &Path) -> Result<(), GeometryError> {
    let parse = |reason: String| GeometryError::Parse {
        source_name: path.display().to_string(),
        line: 0,
        reason,
    };
    let mut file = File::open(path).map_err(|e| io_error(path, e))?;
    let length = file.metadata().map_err(|e| io_error(path, e))?.len();
    let mut head = [0u8; STL_HEADER_BYTES as usize];
    let read = std::io::Read::read(&mut file, &mut head).map_err(|e| io_error(path, e))?;
    let ascii = head[..read].starts_with(b"solid");
    if length < STL_HEADER_BYTES {
        if ascii {
            return Ok(());
        }
        return Err(parse(format!(
            "the file has {length} bytes, too few for an STL (a binary STL needs {STL_HEADER_BYTES} bytes of header and count); export the tablet again"
        )));
    }
    let count = u64::from(u32::from_le_bytes([head[80], head[81], head[82], head[83]]));
    let expected = STL_HEADER_BYTES + STL_TRIANGLE_BYTES * count;
    if expected != length && !ascii {
        return Err(parse(format!(
            "the binary STL header claims {count} triangles ({expected} bytes) but the file has {length} bytes: it is cut off or damaged; export the tablet again"
        )));
    }
    Ok(())
}

fn read_stl(path: &Path) -> Result<Soup, GeometryError> {
    check_stl_size(path)?;
    let file = File::open(path).map_err(|e| io_error(path, e))?;
    let mut reader = BufReader::new(file);
    let stl = stl_io::read_stl(&mut reader).map_err(|e| GeometryError::Parse {
        source_name: path.display().to_string(),
        line: 0,
        reason: format!("not a readable STL file: {e}"),
    })?;
    let vertices = stl
        .vertices
        .iter()
        .map(|v| DVec3::new(v[0] as f64, v[1] as f64, v[2] as f64))
        .collect();
    let triangles = stl
        .faces
        .iter()
        .map(|f| f.vertices.map(|i| i as u32))
        .collect();
    Ok((vertices, triangles))
}

fn read_obj(path: &Path) -> Result<Soup, GeometryError> {
    let options = tobj::LoadOptions {
        triangulate: true,
        single_index: false,
        ..Default::default()
    };
    let (models, _) = tobj::load_obj(path, &options).map_err(|e| GeometryError::Parse {
        source_name: path.display().to_string(),
        line: 0,
        reason: format!("not a readable OBJ file: {e}"),
    })?;
    let mut vertices = Vec::new();
    let mut triangles = Vec::new();
    for model in models {
        let base = vertices.len() as u32;
        let p = &model.mesh.positions;
        vertices.extend(
            p.chunks_exact(3)
                .map(|c| DVec3::new(c[0] as f64, c[1] as f64, c[2] as f64)),
        );
        triangles.extend(
            model
                .mesh
                .indices
                .chunks_exact(3)
                .map(|c| [base + c[0], base + c[1], base + c[2]]),
        );
    }
    Ok((vertices, triangles))
}

/// Writes `mesh` to `path` in `format`, scaled by `units_per_metre`
/// (1e3 writes millimetres). The file is written whole to a temporary name
/// and then renamed, so a failed write never leaves half a file.
pub fn export_mesh(
    mesh: &TabletMesh,
    path: &Path,
    format: MeshFormat,
    units_per_metre: f64,
) -> Result<(), GeometryError> {
    let bytes = match format {
        MeshFormat::Obj => obj_bytes(mesh, units_per_metre),
        MeshFormat::Ply => ply_bytes(mesh, units_per_metre),
        MeshFormat::Stl => stl_bytes(mesh, units_per_metre).map_err(|e| io_error(path, e))?,
    };
    write_atomically(path, &bytes)
}

/// Writes `bytes` to a temporary file beside `path`, fsyncs it and renames
/// it to `path`; on failure (a full disk, a file-size limit) the temporary
/// file is removed and `path` is left as it was.
pub fn write_atomically(path: &Path, bytes: &[u8]) -> Result<(), GeometryError> {
    let tmp = path.with_extension(format!(
        "{}.tmp",
        path.extension().and_then(|e| e.to_str()).unwrap_or("out")
    ));
    let written = File::create(&tmp)
        .and_then(|mut file| file.write_all(bytes).and_then(|_| file.sync_all()))
        .and_then(|_| std::fs::rename(&tmp, path));
    written.map_err(|source| {
        // A full disk or a file-size limit: leave no half-written file.
        let _ = std::fs::remove_file(&tmp);
        GeometryError::WriteFailed {
            path: path.display().to_string(),
            source,
        }
    })
}

fn obj_bytes(mesh: &TabletMesh, scale: f64) -> Vec<u8> {
    let mut out = String::from("# pancoat tablet mesh; groups cap and band\n");
    for v in &mesh.vertices {
        let v = *v * scale;
        out.push_str(&format!("v {:.9} {:.9} {:.9}\n", v.x, v.y, v.z));
    }
    for surface in [Surface::Cap, Surface::Band] {
        out.push_str(&format!("g {}\n", surface.name()));
        for (tri, _) in mesh
            .triangles
            .iter()
            .zip(&mesh.tags)
            .filter(|(_, t)| **t == surface)
        {
            out.push_str(&format!("f {} {} {}\n", tri[0] + 1, tri[1] + 1, tri[2] + 1));
        }
    }
    out.into_bytes()
}

fn ply_bytes(mesh: &TabletMesh, scale: f64) -> Vec<u8> {
    let mut out = format!(
        "ply\nformat ascii 1.0\ncomment pancoat tablet mesh; tag 0 = cap, 1 = band\n\
         element vertex {}\nproperty double x\nproperty double y\nproperty double z\n\
         element face {}\nproperty list uchar uint vertex_indices\nproperty uchar tag\nend_header\n",
        mesh.vertices.len(),
        mesh.triangles.len()
    );
    for v in &mesh.vertices {
        let v = *v * scale;
        out.push_str(&format!("{:.9} {:.9} {:.9}\n", v.x, v.y, v.z));
    }
    for (tri, tag) in mesh.triangles.iter().zip(&mesh.tags) {
        let code = u8::from(*tag == Surface::Band);
        out.push_str(&format!("3 {} {} {} {code}\n", tri[0], tri[1], tri[2]));
    }
    out.into_bytes()
}

/// Writes a pan's mesh as a binary STL (atomically), scaled by
/// `units_per_metre` (1e3 writes millimetres, as LIGGGHTS cases in mm
/// expect; 1 writes metres).
pub fn write_pan_stl(
    mesh: &crate::pan::PanMesh,
    path: &Path,
    units_per_metre: f64,
) -> Result<(), GeometryError> {
    let facets = (0..mesh.triangles.len()).map(|t| {
        let corners = mesh.triangles[t].map(|i| mesh.vertices[i as usize]);
        (mesh.normal(t), corners)
    });
    let bytes = binary_stl(facets, units_per_metre).map_err(|e| io_error(path, e))?;
    write_atomically(path, &bytes)
}

fn stl_bytes(mesh: &TabletMesh, scale: f64) -> std::io::Result<Vec<u8>> {
    let facets = (0..mesh.triangle_count()).map(|t| (mesh.triangle_normal(t), mesh.corners(t)));
    binary_stl(facets, scale)
}

/// A binary STL of `facets` (unit normal, corners), coordinates times `scale`.
fn binary_stl(
    facets: impl Iterator<Item = (DVec3, [DVec3; 3])>,
    scale: f64,
) -> std::io::Result<Vec<u8>> {
    let to_vertex = |v: DVec3| {
        let v = v * scale;
        stl_io::Vertex::new([v.x as f32, v.y as f32, v.z as f32])
    };
    let triangles: Vec<stl_io::Triangle> = facets
        .map(|(n, corners)| stl_io::Triangle {
            normal: stl_io::Normal::new([n.x as f32, n.y as f32, n.z as f32]),
            vertices: corners.map(to_vertex),
        })
        .collect();
    let mut bytes = Vec::new();
    stl_io::write_stl(&mut bytes, triangles.iter())?;
    Ok(bytes)
}
