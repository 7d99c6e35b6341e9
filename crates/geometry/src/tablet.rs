//! A tablet ready for simulation: mesh, mass properties and sphere clump.

use serde::{Deserialize, Serialize};

use crate::clump::{fit_clump, Clump, ClumpOptions};
use crate::mass::{mass_properties, MassProperties};
use crate::mesh::{TabletMesh, TaggedAreas};
use crate::shapes::{Resolution, TabletShape};
use crate::GeometryError;

/// The study's tablet density, kg/m^3 (Table 2).
pub const STUDY_DENSITY_KG_M3: f64 = 1300.0;

/// The study's tablet volume: 200 mg at 1300 kg/m^3, in m^3 (Section 3.1).
pub const STUDY_VOLUME_M3: f64 = 200e-6 / STUDY_DENSITY_KG_M3;

/// A tablet: its tagged mesh (for the spray), clump (for the DEM) and mass
/// properties (from the mesh, for the DEM).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Tablet {
    /// A short name (`biconvex`, or the imported file's stem).
    pub name: String,
    /// The parametric shape, when the tablet was not imported.
    pub shape: Option<TabletShape>,
    /// The closed, tagged mesh, centroid at the origin.
    pub mesh: TabletMesh,
    /// Mass properties of the mesh at `density_kg_m3`.
    pub mass: MassProperties,
    /// Density, kg/m^3.
    pub density_kg_m3: f64,
    /// The multi-sphere clump fitted inside the mesh.
    pub clump: Clump,
}

impl Tablet {
    /// Meshes `shape`, computes its mass properties and fits its clump.
    pub fn from_shape(
        name: &str,
        shape: TabletShape,
        resolution: Resolution,
        density_kg_m3: f64,
        clump: ClumpOptions,
    ) -> Result<Self, GeometryError> {
        let mesh = shape.mesh(resolution)?;
        let mut tablet = Tablet::from_mesh(name, mesh, density_kg_m3, clump)?;
        tablet.shape = Some(shape);
        Ok(tablet)
    }

    /// Builds a tablet from a closed, tagged mesh (moved so its centroid is
    /// at the origin).
    pub fn from_mesh(
        name: &str,
        mut mesh: TabletMesh,
        density_kg_m3: f64,
        clump: ClumpOptions,
    ) -> Result<Self, GeometryError> {
        if !(density_kg_m3 > 0.0 && density_kg_m3.is_finite()) {
            return Err(GeometryError::InvalidParameter {
                name: "density_kg_m3".into(),
                value: density_kg_m3,
                allowed: "a finite density above 0".into(),
            });
        }
        mesh.check_closed(name)?;
        let centroid = mass_properties(&mesh, density_kg_m3).centroid;
        mesh.translate(-centroid);
        let mass = mass_properties(&mesh, density_kg_m3);
        let clump = fit_clump(&mesh, clump)?;
        Ok(Tablet {
            name: name.to_string(),
            shape: None,
            mesh,
            mass,
            density_kg_m3,
            clump,
        })
    }

    /// Reads a closed STL/OBJ mesh file (see [`crate::import_mesh`]) and
    /// builds its tablet, named after the file's stem.
    pub fn from_mesh_file(
        path: &std::path::Path,
        options: crate::ImportOptions,
        density_kg_m3: f64,
        clump: ClumpOptions,
    ) -> Result<Self, GeometryError> {
        let mesh = crate::import_mesh(path, options)?;
        let name = path
            .file_stem()
            .map_or("tablet".into(), |s| s.to_string_lossy().to_string());
        Tablet::from_mesh(&name, mesh, density_kg_m3, clump)
    }

    /// Cap and band areas of the mesh.
    pub fn areas(&self) -> TaggedAreas {
        self.mesh.tagged_areas()
    }
}

/// The names of the study's four tablets (Table 1), as written in configs
/// and on the command line. The one list every message and lookup uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum ShapeName {
    /// The biconvex tablet (beta 1.94).
    Biconvex,
    /// The flat-faced round tablet (beta 1.323).
    Flat,
    /// The flat-faced elliptical tablet (beta 1.257).
    Ellipse,
    /// The rounded five-point star (beta 1.143).
    Star,
}

impl ShapeName {
    /// The four, in the study's order.
    pub const ALL: [ShapeName; 4] = [
        ShapeName::Biconvex,
        ShapeName::Flat,
        ShapeName::Ellipse,
        ShapeName::Star,
    ];

    /// The name in configs and on the command line.
    pub fn as_str(self) -> &'static str {
        match self {
            ShapeName::Biconvex => "biconvex",
            ShapeName::Flat => "flat",
            ShapeName::Ellipse => "ellipse",
            ShapeName::Star => "star",
        }
    }

    /// The name, or one of its aliases (`flat-faced`, `elliptical`, `oval`,
    /// `rounded-star`), in any case.
    pub fn parse(text: &str) -> Option<Self> {
        match text.to_ascii_lowercase().as_str() {
            "biconvex" => Some(ShapeName::Biconvex),
            "flat" | "flat-faced" | "flat_faced" => Some(ShapeName::Flat),
            "ellipse" | "elliptical" | "oval" => Some(ShapeName::Ellipse),
            "star" | "rounded-star" | "rounded_star" => Some(ShapeName::Star),
            _ => None,
        }
    }

    /// The names for messages: `biconvex, flat, ellipse, star`.
    pub fn list() -> String {
        ShapeName::ALL.map(ShapeName::as_str).join(", ")
    }

    /// The study's cap-to-band surface area ratio beta of this shape (Table 1
    /// and the caption of Fig. 11).
    pub fn study_beta(self) -> f64 {
        match self {
            ShapeName::Biconvex => 1.94,
            ShapeName::Flat => 1.323,
            ShapeName::Ellipse => 1.257,
            ShapeName::Star => 1.143,
        }
    }

    /// The built-in tablet of this name, with the default sphere count of its
    /// clump: the smallest count at which the bed (centre of mass, dynamic
    /// angle of repose), the thickness ratios at 30 and 60 degrees and the
    /// best spray angle agree, within two combined standard errors over three
    /// seeds, with every larger count measured (`validation/clump_convergence.sh`;
    /// docs/reproduction.md, "Convergence in the sphere count"); the study
    /// used 6 to 14 (Table 1), the biconvex tablet needs 19.
    pub fn builtin(self) -> BuiltinTablet {
        let (shape, spheres) = match self {
            ShapeName::Biconvex => (TabletShape::study_biconvex(), SPHERES_BICONVEX),
            ShapeName::Flat => (TabletShape::study_flat(), SPHERES_FLAT),
            ShapeName::Ellipse => (TabletShape::study_ellipse(), SPHERES_ELLIPSE),
            ShapeName::Star => (TabletShape::study_star(), SPHERES_STAR),
        };
        BuiltinTablet {
            name: self.as_str(),
            shape_name: self,
            shape,
            study_beta: self.study_beta(),
            spheres,
        }
    }
}

impl std::fmt::Display for ShapeName {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

/// The error of a name that is no built-in tablet.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("`{0}` is not a built-in tablet: use one of {list}", list = ShapeName::list())]
pub struct UnknownShapeName(pub String);

impl std::str::FromStr for ShapeName {
    type Err = UnknownShapeName;

    fn from_str(text: &str) -> Result<Self, Self::Err> {
        ShapeName::parse(text).ok_or_else(|| UnknownShapeName(text.to_string()))
    }
}

impl Serialize for ShapeName {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        serializer.serialize_str(self.as_str())
    }
}

impl<'de> Deserialize<'de> for ShapeName {
    fn deserialize<D: serde::Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        let text = String::deserialize(deserializer)?;
        text.parse().map_err(serde::de::Error::custom)
    }
}

/// Spheres of the biconvex tablet's default clump ([`ShapeName::builtin`]).
const SPHERES_BICONVEX: usize = 19;
/// Spheres of the flat-faced tablet's default clump.
const SPHERES_FLAT: usize = 13;
/// Spheres of the elliptical tablet's default clump.
const SPHERES_ELLIPSE: usize = 13;
/// Spheres of the star tablet's default clump (13 fail against 30 on the
/// ratio at 60 degrees with three seeds; docs/reproduction.md).
const SPHERES_STAR: usize = 19;

/// Spheres of a clump fitted to an imported tablet mesh when no count is
/// given: the count at which the flat-faced and elliptical tablets converged
/// (the biconvex and star tablets needed 19; check another shape with
/// `validation/clump_convergence.sh`).
pub const CONVERGED_CLUMP_SPHERES: usize = 13;

/// One of the study's four tablets (Table 1), with its default clump size.
#[derive(Debug, Clone, PartialEq)]
pub struct BuiltinTablet {
    /// Name used on the command line and in configs.
    pub name: &'static str,
    /// The same name, typed.
    pub shape_name: ShapeName,
    /// The shape and its dimensions.
    pub shape: TabletShape,
    /// The study's cap-to-band surface area ratio beta for this shape.
    pub study_beta: f64,
    /// Spheres in the default clump (converged, [`ShapeName::builtin`]).
    pub spheres: usize,
}

/// The four tablets of the study, of equal volume (153.8 mm^3).
pub fn builtin_tablets() -> Vec<BuiltinTablet> {
    ShapeName::ALL.map(ShapeName::builtin).to_vec()
}

/// Looks a built-in tablet up by name or alias (see [`ShapeName::parse`]).
pub fn builtin_tablet(name: &str) -> Option<BuiltinTablet> {
    ShapeName::parse(name).map(ShapeName::builtin)
}

impl BuiltinTablet {
    /// Builds the tablet at its default resolution, density 1300 kg/m^3 and
    /// its default clump.
    pub fn build(&self) -> Result<Tablet, GeometryError> {
        self.build_with(ClumpOptions {
            sphere_count: self.spheres,
            ..ClumpOptions::default()
        })
    }

    /// Builds the tablet at its default resolution and density 1300 kg/m^3
    /// with the clump `clump` asks for.
    pub fn build_with(&self, clump: ClumpOptions) -> Result<Tablet, GeometryError> {
        Tablet::from_shape(
            self.name,
            self.shape.clone(),
            self.shape.default_resolution(),
            STUDY_DENSITY_KG_M3,
            clump,
        )
    }
}
