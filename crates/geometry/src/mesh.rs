//! Closed triangle meshes whose every triangle is tagged cap or band.
//!
//! The coating analysis (Eqs. 2-4, 18-21 of the study) needs, for each
//! triangle, its area and whether it belongs to the cap (the faces) or the
//! band (the side wall). [`TabletMesh`] holds exactly that, in metres.

use std::collections::HashMap;

use glam::DVec3;
use serde::{Deserialize, Serialize};

use crate::GeometryError;

/// Which part of the tablet surface a triangle belongs to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Surface {
    /// The faces (cups) of the tablet, top and bottom.
    Cap,
    /// The side wall between the two faces.
    Band,
}

impl Surface {
    /// The lowercase name used in files (`cap`, `band`).
    pub fn name(self) -> &'static str {
        match self {
            Surface::Cap => "cap",
            Surface::Band => "band",
        }
    }
}

/// An indexed triangle mesh of one tablet in its own frame (metres), with a
/// cap/band tag per triangle. Triangles wind counter-clockwise seen from
/// outside, so `(b - a) x (c - a)` points outward.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TabletMesh {
    /// Vertex positions in metres.
    pub vertices: Vec<DVec3>,
    /// Vertex indices of each triangle.
    pub triangles: Vec<[u32; 3]>,
    /// Cap or band, one per triangle.
    pub tags: Vec<Surface>,
}

/// Surface areas of a mesh split by tag, in square metres.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TaggedAreas {
    /// Total area of the cap triangles, S_c.
    pub cap_m2: f64,
    /// Total area of the band triangles, S_b.
    pub band_m2: f64,
}

impl TaggedAreas {
    /// The cap-to-band surface area ratio beta = S_c / S_b (Eq. 11).
    pub fn cap_band_ratio(&self) -> f64 {
        self.cap_m2 / self.band_m2
    }

    /// The total surface area S = S_c + S_b.
    pub fn total_m2(&self) -> f64 {
        self.cap_m2 + self.band_m2
    }
}

impl TabletMesh {
    /// Number of triangles.
    pub fn triangle_count(&self) -> usize {
        self.triangles.len()
    }

    /// The three corner positions of triangle `index`.
    pub fn corners(&self, index: usize) -> [DVec3; 3] {
        let [a, b, c] = self.triangles[index];
        [
            self.vertices[a as usize],
            self.vertices[b as usize],
            self.vertices[c as usize],
        ]
    }

    /// Area-weighted normal (length = 2 x area) of triangle `index`.
    pub fn doubled_area_normal(&self, index: usize) -> DVec3 {
        let [a, b, c] = self.corners(index);
        (b - a).cross(c - a)
    }

    /// Area of triangle `index` in m^2 (the A_ij of Eq. 18).
    pub fn triangle_area(&self, index: usize) -> f64 {
        0.5 * self.doubled_area_normal(index).length()
    }

    /// Unit outward normal of triangle `index`.
    pub fn triangle_normal(&self, index: usize) -> DVec3 {
        self.doubled_area_normal(index).normalize_or_zero()
    }

    /// Areas of all triangles, in m^2.
    pub fn triangle_areas(&self) -> Vec<f64> {
        (0..self.triangle_count())
            .map(|i| self.triangle_area(i))
            .collect()
    }

    /// Cap and band areas S_c and S_b.
    pub fn tagged_areas(&self) -> TaggedAreas {
        let mut areas = TaggedAreas {
            cap_m2: 0.0,
            band_m2: 0.0,
        };
        for (i, tag) in self.tags.iter().enumerate() {
            match tag {
                Surface::Cap => areas.cap_m2 += self.triangle_area(i),
                Surface::Band => areas.band_m2 += self.triangle_area(i),
            }
        }
        areas
    }

    /// Total surface area in m^2.
    pub fn surface_area(&self) -> f64 {
        self.triangle_areas().iter().sum()
    }

    /// Enclosed volume in m^3 by the divergence theorem (positive for
    /// outward-wound closed meshes).
    pub fn volume(&self) -> f64 {
        (0..self.triangle_count())
            .map(|i| {
                let [a, b, c] = self.corners(i);
                a.dot(b.cross(c)) / 6.0
            })
            .sum()
    }

    /// Axis-aligned bounding box `(min, max)` in metres.
    pub fn bounds(&self) -> (DVec3, DVec3) {
        vertex_bounds(&self.vertices)
    }

    /// Moves every vertex by `offset`.
    pub fn translate(&mut self, offset: DVec3) {
        for v in &mut self.vertices {
            *v += offset;
        }
    }

    /// Checks that the mesh is closed and consistently oriented: every
    /// directed edge appears exactly once and its reverse exactly once, no
    /// triangle is degenerate, and the enclosed volume is positive (outward
    /// normals). `source` names the mesh in errors.
    pub fn check_closed(&self, source: &str) -> Result<(), GeometryError> {
        self.check_indices(source)?;
        check_edges(&self.triangles, source)?;
        let volume = self.volume();
        if volume.is_nan() || volume <= 0.0 {
            return Err(GeometryError::InsideOut {
                source_name: source.to_string(),
                volume_m3: volume,
            });
        }
        Ok(())
    }

    fn check_indices(&self, source: &str) -> Result<(), GeometryError> {
        let bad = |reason: String| GeometryError::InvalidMesh {
            source_name: source.to_string(),
            reason,
        };
        if self.triangles.is_empty() {
            return Err(bad("the mesh has no triangles".into()));
        }
        if self.tags.len() != self.triangles.len() {
            return Err(bad(format!(
                "{} tags for {} triangles",
                self.tags.len(),
                self.triangles.len()
            )));
        }
        if let Some(v) = self.vertices.iter().position(|v| !v.is_finite()) {
            return Err(bad(format!("vertex {v} has a non-finite coordinate")));
        }
        let n = self.vertices.len() as u32;
        for (t, tri) in self.triangles.iter().enumerate() {
            if tri.iter().any(|&i| i >= n) {
                return Err(bad(format!("triangle {t} refers to a missing vertex")));
            }
            if tri[0] == tri[1] || tri[1] == tri[2] || tri[0] == tri[2] {
                return Err(bad(format!("triangle {t} repeats a vertex")));
            }
        }
        Ok(())
    }
}

/// The lowest and highest corner of the box around `vertices`.
pub fn vertex_bounds(vertices: &[DVec3]) -> (DVec3, DVec3) {
    let mut lo = DVec3::splat(f64::INFINITY);
    let mut hi = DVec3::splat(f64::NEG_INFINITY);
    for v in vertices {
        lo = lo.min(*v);
        hi = hi.max(*v);
    }
    (lo, hi)
}

/// Checks that every directed edge of `triangles` appears exactly once and
/// its reverse exactly once (closed, manifold, consistently wound);
/// `source` names the mesh in errors.
pub fn check_edges(triangles: &[[u32; 3]], source: &str) -> Result<(), GeometryError> {
    let mut directed: HashMap<(u32, u32), usize> = HashMap::with_capacity(3 * triangles.len());
    for (t, tri) in triangles.iter().enumerate() {
        for k in 0..3 {
            let edge = (tri[k], tri[(k + 1) % 3]);
            if let Some(first) = directed.insert(edge, t) {
                return Err(GeometryError::InconsistentOrientation {
                    source_name: source.to_string(),
                    triangle: t,
                    other: first,
                });
            }
        }
    }
    let open: Vec<usize> = directed
        .iter()
        .filter(|((a, b), _)| !directed.contains_key(&(*b, *a)))
        .map(|(_, &t)| t)
        .collect();
    match open.iter().min() {
        Some(&example_triangle) => Err(GeometryError::NotWatertight {
            source_name: source.to_string(),
            open_edges: open.len(),
            example_triangle,
        }),
        None => Ok(()),
    }
}

/// Merges vertices closer than `tolerance` (metres) and drops triangles that
/// collapse, so that meshes read from triangle soups (STL) share their edges.
pub fn weld_vertices(
    vertices: &[DVec3],
    triangles: &[[u32; 3]],
    tolerance: f64,
) -> (Vec<DVec3>, Vec<[u32; 3]>) {
    let key = |v: DVec3| {
        let q = (v / tolerance).round();
        (q.x as i64, q.y as i64, q.z as i64)
    };
    let mut index_of: HashMap<(i64, i64, i64), u32> = HashMap::new();
    let mut welded = Vec::new();
    let remap: Vec<u32> = vertices
        .iter()
        .map(|&v| {
            *index_of.entry(key(v)).or_insert_with(|| {
                welded.push(v);
                (welded.len() - 1) as u32
            })
        })
        .collect();
    let tris = triangles
        .iter()
        .map(|t| t.map(|i| remap[i as usize]))
        .filter(|t| t[0] != t[1] && t[1] != t[2] && t[0] != t[2])
        .collect();
    (welded, tris)
}
