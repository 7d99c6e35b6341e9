//! Tablet geometry for pancoat: the four shapes of the study (biconvex,
//! flat-faced, elliptical, rounded star) and imported meshes, as closed
//! triangle meshes tagged cap/band, with exact mass properties and a fitted
//! multi-sphere clump for the DEM.
//!
//! Units are SI (metres, kilograms) everywhere except the shape dimensions,
//! which are in millimetres as on tablet tooling drawings.
//!
//! ```
//! use pancoat_geometry::builtin_tablet;
//! let tablet = builtin_tablet("flat").unwrap().build().unwrap();
//! let beta = tablet.areas().cap_band_ratio();
//! assert!((beta - 1.323).abs() < 0.01);
//! ```
#![warn(missing_docs)]

pub mod clump;
pub mod io;
pub mod mass;
pub mod mesh;
pub mod outline;
pub mod pan;
pub mod pose;
pub mod reference;
pub mod shapes;
pub mod tablet;
pub mod triangle;

pub use clump::{fit_clump, Clump, ClumpOptions, ClumpSphere};
pub use io::{export_mesh, import_mesh, ImportOptions, MeshFormat};
pub use mass::{mass_properties, MassProperties};
pub use mesh::{Surface, TabletMesh, TaggedAreas};
pub use pose::{uniform_rotation, Pose};
pub use shapes::{Resolution, TabletShape};
pub use tablet::{
    builtin_tablet, builtin_tablets, BuiltinTablet, ShapeName, Tablet, UnknownShapeName,
    STUDY_DENSITY_KG_M3, STUDY_VOLUME_M3,
};

/// Everything that can go wrong building or reading a tablet.
#[derive(Debug, thiserror::Error)]
pub enum GeometryError {
    /// A dimension or setting is out of range.
    #[error("`{name}` = {value} is out of range: allowed {allowed}")]
    InvalidParameter {
        /// The parameter's name as in configs.
        name: String,
        /// The value given.
        value: f64,
        /// What would be accepted.
        allowed: String,
    },
    /// The mesh has edges used by only one triangle.
    #[error("{source_name}: the mesh is not watertight: {open_edges} edges belong to one triangle only (e.g. triangle {example_triangle}); close the holes or re-export the solid")]
    NotWatertight {
        /// The mesh's file or name.
        source_name: String,
        /// Number of directed edges without a twin.
        open_edges: usize,
        /// A triangle next to a hole.
        example_triangle: usize,
    },
    /// Two triangles traverse an edge in the same direction.
    #[error("{source_name}: triangles {triangle} and {other} are wound inconsistently (or share an edge three ways); make all normals point outward")]
    InconsistentOrientation {
        /// The mesh's file or name.
        source_name: String,
        /// One triangle of the pair.
        triangle: usize,
        /// The other.
        other: usize,
    },
    /// The mesh encloses a negative volume: its normals point inward.
    #[error("{source_name}: the mesh's normals point inward (volume {volume_m3:e} m^3); flip the triangle winding")]
    InsideOut {
        /// The mesh's file or name.
        source_name: String,
        /// The signed volume found.
        volume_m3: f64,
    },
    /// A pan's normals face away from the tablets.
    #[error("{source_name}: the pan's normals point away from the tablets (the space they face into has volume {volume_m3:e} m^3); reverse the triangles' winding (or set `pan.mesh_flip_normals = true`)")]
    PanInsideOut {
        /// The mesh's file or name.
        source_name: String,
        /// The volume of the space the normals face into.
        volume_m3: f64,
    },
    /// The mesh's indices or coordinates are unusable.
    #[error("{source_name}: invalid mesh: {reason}")]
    InvalidMesh {
        /// The mesh's file or name.
        source_name: String,
        /// What is wrong.
        reason: String,
    },
    /// A file could not be parsed.
    #[error("{source_name}{}: {reason}", at_line(*line))]
    Parse {
        /// The file.
        source_name: String,
        /// The 1-based line (0 when not known).
        line: usize,
        /// What is wrong and how to fix it.
        reason: String,
    },
    /// A file extension pancoat does not read.
    #[error("{path}: unknown mesh format; {hint}")]
    UnknownFormat {
        /// The file.
        path: String,
        /// What to use instead.
        hint: String,
    },
    /// Reading or writing a file failed.
    #[error("cannot read or write {path}")]
    Io {
        /// The file.
        path: String,
        /// The underlying error.
        source: std::io::Error,
    },
    /// Writing a file failed; the file was left as it was.
    #[error("cannot write {path} ({source}); it was left as it was: free space on the disk (or lift the file-size limit) and run again")]
    WriteFailed {
        /// The file.
        path: String,
        /// The underlying error.
        source: std::io::Error,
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
