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

    /// Cap and band areas of the mesh.
    pub fn areas(&self) -> TaggedAreas {
        self.mesh.tagged_areas()
    }
}

/// One of the study's four tablets (Table 1), with its default clump size.
#[derive(Debug, Clone, PartialEq)]
pub struct BuiltinTablet {
    /// Name used on the command line and in configs.
    pub name: &'static str,
    /// The shape and its dimensions.
    pub shape: TabletShape,
    /// The study's cap-to-band surface area ratio beta for this shape.
    pub study_beta: f64,
    /// Spheres in the default clump (within Table 1's 6 to 14).
    pub spheres: usize,
}

/// The four tablets of the study, of equal volume (153.8 mm^3).
pub fn builtin_tablets() -> Vec<BuiltinTablet> {
    vec![
        BuiltinTablet {
            name: "biconvex",
            shape: TabletShape::study_biconvex(),
            study_beta: 1.94,
            spheres: 7,
        },
        BuiltinTablet {
            name: "flat",
            shape: TabletShape::study_flat(),
            study_beta: 1.323,
            spheres: 7,
        },
        BuiltinTablet {
            name: "ellipse",
            shape: TabletShape::study_ellipse(),
            study_beta: 1.257,
            spheres: 9,
        },
        BuiltinTablet {
            name: "star",
            shape: TabletShape::study_star(),
            study_beta: 1.143,
            spheres: 11,
        },
    ]
}

/// Looks a built-in tablet up by name (also `flat-faced`, `elliptical`,
/// `rounded-star`).
pub fn builtin_tablet(name: &str) -> Option<BuiltinTablet> {
    let canonical = match name.to_ascii_lowercase().as_str() {
        "biconvex" => "biconvex",
        "flat" | "flat-faced" | "flat_faced" => "flat",
        "ellipse" | "elliptical" | "oval" => "ellipse",
        "star" | "rounded-star" | "rounded_star" => "star",
        _ => return None,
    };
    builtin_tablets().into_iter().find(|b| b.name == canonical)
}

impl BuiltinTablet {
    /// Builds the tablet at its default resolution and density 1300 kg/m^3.
    pub fn build(&self) -> Result<Tablet, GeometryError> {
        Tablet::from_shape(
            self.name,
            self.shape.clone(),
            self.shape.default_resolution(),
            STUDY_DENSITY_KG_M3,
            ClumpOptions {
                sphere_count: self.spheres,
                ..ClumpOptions::default()
            },
        )
    }
}
