//! A tablet shape prepared for the spray models: its triangles' areas and
//! tags, bounding sphere and ray-casting hierarchy, built once.

use glam::DVec3;
use pancoat_geometry::{Surface, TabletMesh};

use crate::scene::bvh::Bvh;
use crate::CoatingError;

/// One shape, ready for rasterising and ray casting.
#[derive(Debug, Clone)]
pub struct ShapeModel {
    /// The shape's name.
    pub name: String,
    /// The tagged mesh in the tablet frame, m.
    pub mesh: TabletMesh,
    /// Area A_j of each triangle, m^2 (Eq. 18).
    pub triangle_areas_m2: Vec<f64>,
    /// Whether each triangle is on the cap.
    pub is_cap: Vec<bool>,
    /// Total cap area S_c, m^2.
    pub cap_area_m2: f64,
    /// Total band area S_b, m^2.
    pub band_area_m2: f64,
    /// Radius of the sphere about the tablet-frame origin that holds the mesh, m.
    pub bounding_radius_m: f64,
    /// The ray-casting hierarchy in the tablet frame.
    pub bvh: Bvh,
}

impl ShapeModel {
    /// Prepares `mesh` (refusing empty meshes, bad indices, non-finite
    /// vertices and zero-area triangles, which Eq. 18 cannot divide by).
    pub fn new(name: &str, mesh: TabletMesh) -> Result<Self, CoatingError> {
        let invalid = |problem: String| CoatingError::InvalidShape {
            name: name.to_string(),
            problem,
        };
        if mesh.triangles.is_empty() {
            return Err(invalid("the mesh has no triangles".into()));
        }
        if mesh.tags.len() != mesh.triangles.len() {
            return Err(invalid(format!(
                "{} cap/band tags for {} triangles",
                mesh.tags.len(),
                mesh.triangles.len()
            )));
        }
        if let Some(index) = mesh.vertices.iter().position(|v| !v.is_finite()) {
            return Err(invalid(format!("vertex {index} is not finite")));
        }
        let vertex_count = mesh.vertices.len() as u32;
        if let Some(index) = mesh
            .triangles
            .iter()
            .position(|t| t.iter().any(|&v| v >= vertex_count))
        {
            return Err(invalid(format!(
                "triangle {index} refers to a vertex beyond the {vertex_count} given"
            )));
        }
        let triangle_areas_m2 = mesh.triangle_areas();
        if let Some(index) = triangle_areas_m2
            .iter()
            .position(|&a| a.is_nan() || a <= 0.0)
        {
            return Err(invalid(format!(
                "triangle {index} has zero area (Eq. 18 divides by it); weld or remove it"
            )));
        }
        let is_cap: Vec<bool> = mesh.tags.iter().map(|&t| t == Surface::Cap).collect();
        let tagged = |cap: bool| -> f64 {
            triangle_areas_m2
                .iter()
                .zip(&is_cap)
                .filter(|(_, &c)| c == cap)
                .map(|(a, _)| a)
                .sum()
        };
        let bounding_radius_m = mesh.vertices.iter().map(|v| v.length()).fold(0.0, f64::max);
        let triangles: Vec<[DVec3; 3]> = (0..mesh.triangle_count())
            .map(|i| mesh.corners(i))
            .collect();
        Ok(ShapeModel {
            name: name.to_string(),
            cap_area_m2: tagged(true),
            band_area_m2: tagged(false),
            triangle_areas_m2,
            is_cap,
            bounding_radius_m,
            bvh: Bvh::build(triangles),
            mesh,
        })
    }

    /// Number of triangles N_p (Eq. 13).
    pub fn triangle_count(&self) -> usize {
        self.triangle_areas_m2.len()
    }

    /// The cap-to-band surface area ratio beta = S_c / S_b (Eq. 11).
    pub fn beta(&self) -> f64 {
        self.cap_area_m2 / self.band_area_m2
    }
}
