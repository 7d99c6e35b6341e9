//! Points spread over a tablet's surface, and how far a clump's envelope
//! lies from them.

use glam::DVec3;

use super::ClumpSphere;
use crate::mesh::TabletMesh;

/// Points on the surface of a mesh, each standing for an equal share of
/// its triangle (area-weighted), in a fixed order.
pub(super) struct SurfaceSamples {
    /// The points, m.
    pub points: Vec<DVec3>,
    /// The area each point stands for, m^2.
    pub weights: Vec<f64>,
}

impl SurfaceSamples {
    /// About `target_count` points: each triangle is cut into n x n equal
    /// triangles (n from its area) and sampled at their centroids.
    pub fn new(mesh: &TabletMesh, target_count: usize) -> Self {
        let total_area = mesh.surface_area();
        let area_per_point = total_area / target_count.max(1) as f64;
        let mut samples = SurfaceSamples {
            points: Vec::new(),
            weights: Vec::new(),
        };
        for t in 0..mesh.triangle_count() {
            let [a, b, c] = mesh.corners(t);
            let area = mesh.triangle_area(t);
            let n = (area / area_per_point).sqrt().ceil().max(1.0) as usize;
            let weight = area / (n * n) as f64;
            let (u, v) = ((b - a) / n as f64, (c - a) / n as f64);
            for i in 0..n {
                for j in 0..(n - i) {
                    let corner = a + u * i as f64 + v * j as f64;
                    samples.points.push(corner + (u + v) / 3.0);
                    samples.weights.push(weight);
                    if i + j + 1 < n {
                        // The flipped triangle of the same cell.
                        samples.points.push(corner + (u + v) * (2.0 / 3.0));
                        samples.weights.push(weight);
                    }
                }
            }
        }
        samples
    }
}

/// Points along the tablet's mid-plane section (z = 0 in the tablet frame,
/// through the band), `spacing_m` apart: where the rim recess is measured.
pub(super) fn mid_plane_outline(mesh: &TabletMesh, spacing_m: f64) -> Vec<DVec3> {
    let mut points = Vec::new();
    for t in 0..mesh.triangle_count() {
        let corners = mesh.corners(t);
        let mut ends = Vec::with_capacity(2);
        for e in 0..3 {
            let (p, q) = (corners[e], corners[(e + 1) % 3]);
            // Half-open so that a vertex on the plane is taken once per edge
            // pair and a triangle lying in the plane gives nothing.
            if (p.z < 0.0) != (q.z < 0.0) {
                let s = p.z / (p.z - q.z);
                ends.push(p + (q - p) * s);
            }
        }
        if let [p, q] = ends[..] {
            let n = (p.distance(q) / spacing_m).ceil().max(1.0) as usize;
            points.extend((0..n).map(|i| p + (q - p) * ((i as f64 + 0.5) / n as f64)));
        }
    }
    points
}

/// How far the point `p` lies outside the clump: the distance to the union
/// of the spheres when outside it, 0 inside.
pub(super) fn gap_to_clump(p: DVec3, spheres: &[ClumpSphere]) -> f64 {
    spheres
        .iter()
        .map(|s| p.distance(s.centre) - s.radius)
        .fold(f64::INFINITY, f64::min)
        .max(0.0)
}

/// Whether the mesh is its own mirror image in the plane z = 0: every
/// surface sample mirrored lies on the surface (within `tolerance_m`).
pub(super) fn is_mirror_symmetric(
    samples: &SurfaceSamples,
    triangles: &[[DVec3; 3]],
    tolerance_m: f64,
) -> bool {
    samples.points.iter().step_by(7).all(|p| {
        let mirrored = DVec3::new(p.x, p.y, -p.z);
        super::solid::distance_to_triangles(mirrored, triangles) <= tolerance_m
    })
}
