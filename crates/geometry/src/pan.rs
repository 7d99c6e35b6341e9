//! Coating pans as triangle meshes, for the DEM codes that take the pan as
//! a moving mesh wall (LIGGGHTS `fix mesh/surface`, EDEM, Rocky) and for
//! pancoat's own mesh walls: a drum about the z axis, centred at the origin
//! (pancoat's world frame), with flat, conical or dished ends and mixing
//! baffles along the wall.
//!
//! The drum is one closed surface whose normals point into the pan (towards
//! the tablets); each baffle is a closed box whose normals point out of it
//! (towards the tablets too), reaching from the wall `height` towards the
//! axis and sunk a little into the wall so that no gap is left between them.

use std::f64::consts::TAU;
use std::ops::Range;

use glam::{DQuat, DVec3};

use crate::GeometryError;

/// The shape of the drum's two ends.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum PanEnd {
    /// Flat discs.
    Flat,
    /// Cones bulging outwards by `depth_m` at the axis.
    Conical {
        /// Depth of the cone beyond the cylinder's end, m.
        depth_m: f64,
    },
    /// Spherical caps bulging outwards by `depth_m` at the axis.
    Dished {
        /// Depth of the cap beyond the cylinder's end, m.
        depth_m: f64,
    },
}

/// Straight mixing baffles, equally spaced around the wall.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Baffles {
    /// How many.
    pub count: usize,
    /// How far each reaches from the wall towards the axis, m.
    pub height_m: f64,
    /// Thickness, m.
    pub thickness_m: f64,
    /// Angle to the pan axis, degrees (0: parallel to it; up to 60).
    pub angle_deg: f64,
    /// Gap left between a baffle and each end of the cylinder, m.
    pub end_gap_m: f64,
}

/// A pan to be meshed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PanShape {
    /// Radius of the cylinder, m.
    pub radius_m: f64,
    /// Length of the cylinder (without the ends' depth), m.
    pub length_m: f64,
    /// Both ends.
    pub end: PanEnd,
    /// Baffles, if any.
    pub baffles: Option<Baffles>,
}

/// Which side of a pan's walls holds the tablets.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum TabletSide {
    /// A closed surface, every edge shared by two triangles wound against
    /// each other (a built pan, a solid from CAD): the side the normals
    /// face, found from the winding number.
    Normals,
    /// A triangle soup, as many pan files come (open baffle shells, ends
    /// wound alike, separate parts): its walls are two-sided, as LIGGGHTS
    /// and EDEM take them, and the tablets' space is what can be reached
    /// from this point (pan frame, m) without crossing a triangle.
    ReachableFrom(DVec3),
}

/// A meshed pan: the triangles of the drum, then those of each baffle.
#[derive(Debug, Clone, PartialEq)]
pub struct PanMesh {
    /// Vertices, m.
    pub vertices: Vec<DVec3>,
    /// Triangles (vertex indices); with [`TabletSide::Normals`], normals
    /// towards the tablets.
    pub triangles: Vec<[u32; 3]>,
    /// The triangles of each part: the drum first, then one per baffle (a
    /// pan read from a file is one part).
    pub parts: Vec<Range<usize>>,
    /// Which side of the walls holds the tablets.
    pub tablet_side: TabletSide,
}

impl PanMesh {
    /// The unit normal of triangle `t`.
    pub fn normal(&self, t: usize) -> DVec3 {
        let [a, b, c] = self.triangles[t].map(|i| self.vertices[i as usize]);
        (b - a).cross(c - a).normalize_or_zero()
    }

    /// The signed volume enclosed by the triangles of `part` (positive for
    /// outward normals, so negative for the drum, whose normals point in).
    pub fn signed_volume(&self, part: usize) -> f64 {
        self.parts[part]
            .clone()
            .map(|t| self.triangle_signed_volume(t))
            .sum()
    }

    /// The signed volume of the tetrahedron of triangle `t` and the origin.
    fn triangle_signed_volume(&self, t: usize) -> f64 {
        let [a, b, c] = self.corners(t);
        a.dot(b.cross(c)) / 6.0
    }
}

/// The study's pan (Section 3.1): radius 35.8 mm, flat ends, and the default
/// length of 200 mm (the study gives none; `PanConfig`'s default).
pub fn study_pan() -> PanShape {
    PanShape {
        radius_m: 0.0358,
        length_m: 0.200,
        end: PanEnd::Flat,
        baffles: None,
    }
}

impl PanShape {
    /// Checks the dimensions; errors name the setting and the allowed range.
    pub fn validate(&self) -> Result<(), GeometryError> {
        let invalid = |name: &str, value: f64, allowed: &str| GeometryError::InvalidParameter {
            name: name.into(),
            value,
            allowed: allowed.into(),
        };
        let positive = |name: &str, value: f64| {
            if value > 0.0 && value.is_finite() {
                Ok(())
            } else {
                Err(invalid(name, value, "a finite length above 0"))
            }
        };
        positive("radius (m)", self.radius_m)?;
        positive("length (m)", self.length_m)?;
        if let PanEnd::Conical { depth_m } | PanEnd::Dished { depth_m } = self.end {
            if !(depth_m > 0.0 && depth_m <= self.radius_m) {
                return Err(invalid(
                    "end depth (m)",
                    depth_m,
                    "above 0 and at most the radius",
                ));
            }
        }
        if let Some(b) = self.baffles {
            if b.count == 0 || b.count > 64 {
                return Err(invalid("baffles", b.count as f64, "1 to 64"));
            }
            if !(b.height_m > 0.0 && b.height_m < 0.8 * self.radius_m) {
                return Err(invalid(
                    "baffle height (m)",
                    b.height_m,
                    "above 0 and below 0.8 of the radius",
                ));
            }
            let spacing = TAU * (self.radius_m - b.height_m) / b.count as f64;
            if !(b.thickness_m > 0.0 && b.thickness_m < 0.5 * spacing) {
                return Err(invalid(
                    "baffle thickness (m)",
                    b.thickness_m,
                    "above 0 and below half the baffles' spacing at their tips",
                ));
            }
            if !(0.0..=60.0).contains(&b.angle_deg) {
                return Err(invalid("baffle angle", b.angle_deg, "0 to 60 degrees"));
            }
            if !(b.end_gap_m >= 0.0 && 2.0 * b.end_gap_m < self.length_m) {
                return Err(invalid(
                    "baffle end gap (m)",
                    b.end_gap_m,
                    "0 or more, and less than half the length",
                ));
            }
        }
        Ok(())
    }

    /// The mesh with `segments` facets around the circumference (at least
    /// 8); facets along the length about as long as wide.
    pub fn mesh(&self, segments: usize) -> Result<PanMesh, GeometryError> {
        self.mesh_with(segments, 1.0, false)
    }

    /// The same surface in fewer triangles, for engines whose mesh walls
    /// cost per triangle (LIGGGHTS' `fix mesh/surface`): facets along the
    /// length `along_aspect` times as long as wide, and flat ends as one
    /// fan from the rim to the pole.
    pub fn coarse_mesh(
        &self,
        segments: usize,
        along_aspect: f64,
    ) -> Result<PanMesh, GeometryError> {
        self.mesh_with(segments, along_aspect, true)
    }

    fn mesh_with(
        &self,
        segments: usize,
        along_aspect: f64,
        flat_end_fans: bool,
    ) -> Result<PanMesh, GeometryError> {
        self.validate()?;
        if segments < 8 {
            return Err(GeometryError::InvalidParameter {
                name: "segments".into(),
                value: segments as f64,
                allowed: "8 or more".into(),
            });
        }
        let mut mesh = PanMesh {
            vertices: Vec::new(),
            triangles: Vec::new(),
            parts: Vec::new(),
            tablet_side: TabletSide::Normals,
        };
        self.add_drum(&mut mesh, segments, along_aspect.max(1.0), flat_end_fans);
        if let Some(baffles) = self.baffles {
            for k in 0..baffles.count {
                let first = mesh.triangles.len();
                let angle = TAU * k as f64 / baffles.count as f64;
                add_baffle(&mut mesh, self, &baffles, angle);
                mesh.parts.push(first..mesh.triangles.len());
            }
        }
        Ok(mesh)
    }

    /// The cylinder and its ends, normals inwards.
    fn add_drum(
        &self,
        mesh: &mut PanMesh,
        segments: usize,
        along_aspect: f64,
        flat_end_fans: bool,
    ) {
        let (r, half) = (self.radius_m, 0.5 * self.length_m);
        let facet = along_aspect * TAU * r / segments as f64;
        let rings = ((self.length_m / facet).ceil() as usize).max(1);
        let ring = |mesh: &mut PanMesh, radius: f64, z: f64| -> u32 {
            let first = mesh.vertices.len() as u32;
            for j in 0..segments {
                let theta = TAU * j as f64 / segments as f64;
                mesh.vertices
                    .push(DVec3::new(radius * theta.cos(), radius * theta.sin(), z));
            }
            first
        };
        // The rings of the cylinder, low end to high end.
        let mut wall = Vec::with_capacity(rings + 1);
        for k in 0..=rings {
            let z = -half + self.length_m * k as f64 / rings as f64;
            wall.push(ring(mesh, r, z));
        }
        let first = mesh.triangles.len();
        for k in 0..rings {
            band(mesh, wall[k], wall[k + 1], segments);
        }
        // Each end: rings from the rim towards the axis, then the pole.
        for (rim, sign) in [(wall[rings], 1.0), (wall[0], -1.0)] {
            let profile = if flat_end_fans && self.end == PanEnd::Flat {
                Vec::new()
            } else {
                self.end_profile(segments)
            };
            let mut previous = rim;
            for &(radius, depth) in &profile {
                let next = ring(mesh, radius, sign * (half + depth));
                if sign > 0.0 {
                    band(mesh, previous, next, segments);
                } else {
                    band(mesh, next, previous, segments);
                }
                previous = next;
            }
            let pole = mesh.vertices.len() as u32;
            let depth = match self.end {
                PanEnd::Flat => 0.0,
                PanEnd::Conical { depth_m } | PanEnd::Dished { depth_m } => depth_m,
            };
            mesh.vertices
                .push(DVec3::new(0.0, 0.0, sign * (half + depth)));
            for j in 0..segments as u32 {
                let (a, b) = (previous + j, previous + (j + 1) % segments as u32);
                // Inward normals: the high end's face the -z side, the low
                // end's the +z side.
                if sign > 0.0 {
                    mesh.triangles.push([a, pole, b]);
                } else {
                    mesh.triangles.push([a, b, pole]);
                }
            }
        }
        mesh.parts.push(first..mesh.triangles.len());
    }

    /// The rings of an end between the rim and the pole, as (radius, depth
    /// beyond the cylinder's end), rim excluded, pole excluded.
    fn end_profile(&self, segments: usize) -> Vec<(f64, f64)> {
        let r = self.radius_m;
        let steps = (segments / 8).max(2);
        (1..steps)
            .map(|k| {
                let f = k as f64 / steps as f64;
                let radius = r * (1.0 - f);
                let depth = match self.end {
                    PanEnd::Flat => 0.0,
                    PanEnd::Conical { depth_m } => depth_m * f,
                    PanEnd::Dished { depth_m } => {
                        // The sphere through the rim with its pole at depth_m.
                        let rho = (r * r + depth_m * depth_m) / (2.0 * depth_m);
                        depth_m - rho + (rho * rho - radius * radius).sqrt()
                    }
                };
                (radius, depth)
            })
            .collect()
    }
}

/// Triangles between two rings of `segments` vertices (`low` nearer -z),
/// normals towards the axis.
fn band(mesh: &mut PanMesh, low: u32, high: u32, segments: usize) {
    let n = segments as u32;
    for j in 0..n {
        let (a, b) = (low + j, low + (j + 1) % n);
        let (c, d) = (high + j, high + (j + 1) % n);
        mesh.triangles.push([a, c, b]);
        mesh.triangles.push([b, c, d]);
    }
}

/// Baffle `k`'s box at polar angle `angle` (radians): from the wall minus
/// its height to half its thickness beyond the wall, the cylinder's length
/// less the end gaps, turned by the baffle angle about its radial centre
/// line; normals outwards.
fn add_baffle(mesh: &mut PanMesh, pan: &PanShape, baffles: &Baffles, angle: f64) {
    let r = pan.radius_m;
    let inner = r - baffles.height_m;
    let outer = r + 0.5 * baffles.thickness_m;
    let tilt = baffles.angle_deg.to_radians();
    let length =
        (pan.length_m - 2.0 * baffles.end_gap_m) / tilt.cos() - baffles.thickness_m * tilt.tan();
    let (half_t, half_l) = (
        0.5 * baffles.thickness_m,
        0.5 * length.max(baffles.thickness_m),
    );
    let radial = DVec3::new(angle.cos(), angle.sin(), 0.0);
    let tangent = DVec3::new(-angle.sin(), angle.cos(), 0.0);
    // Turned about the radial direction: the length leans towards the
    // tangent by the baffle angle.
    let turn = DQuat::from_axis_angle(radial, tilt);
    let (along, across) = (turn * DVec3::Z, turn * tangent);
    let first = mesh.vertices.len() as u32;
    for &rho in &[inner, outer] {
        for &t in &[-half_t, half_t] {
            for &l in &[-half_l, half_l] {
                mesh.vertices.push(radial * rho + across * t + along * l);
            }
        }
    }
    // Corner index = 4 (outer) + 2 (across +) + (along +).
    const FACES: [[u32; 4]; 6] = [
        [0, 1, 3, 2], // inner face (towards the axis)
        [4, 6, 7, 5], // outer face (in the wall)
        [0, 4, 5, 1], // across -
        [2, 3, 7, 6], // across +
        [0, 2, 6, 4], // along -
        [1, 5, 7, 3], // along +
    ];
    for [a, b, c, d] in FACES {
        let q = [a, b, c, d].map(|i| first + i);
        mesh.triangles.push([q[0], q[1], q[2]]);
        mesh.triangles.push([q[0], q[2], q[3]]);
    }
    // The faces above are wound for one handedness of (radial, across,
    // along); make every normal point out of the box.
    let centre = radial * 0.5 * (inner + outer);
    let from = mesh.triangles.len() - 12;
    for t in from..mesh.triangles.len() {
        let [a, b, c] = mesh.triangles[t].map(|i| mesh.vertices[i as usize]);
        let normal = (b - a).cross(c - a);
        if normal.dot((a + b + c) / 3.0 - centre) < 0.0 {
            mesh.triangles[t].swap(1, 2);
        }
    }
}

/// A pan mesh read from a file and made ready for pancoat's frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PanPlacement {
    /// The pan's axis in the file's frame (turned onto +z); it need not be
    /// a unit vector.
    pub axis: DVec3,
    /// A point of the axis at the pan's middle, in metres in the file's
    /// frame (moved to the origin); `None`: the centre of the mesh's
    /// bounding box.
    pub centre_m: Option<DVec3>,
}

impl PanMesh {
    /// Every triangle's corners, m.
    pub fn corners(&self, t: usize) -> [DVec3; 3] {
        self.triangles[t].map(|i| self.vertices[i as usize])
    }

    /// The volume the tablets can fill of a closed pan: the space the
    /// normals face into, m^3 (minus the sum of the signed volumes of all
    /// parts; positive for a pan whose normals point towards the tablets).
    /// `None` for a soup, whose space only the wall's grid finds
    /// (`pancoat_dem::walls::mesh_wall::MeshWall::tablet_space_volume_m3`).
    pub fn tablet_space_volume_m3(&self) -> Option<f64> {
        match self.tablet_side {
            TabletSide::Normals => Some(self.signed_space_volume_m3()),
            TabletSide::ReachableFrom(_) => None,
        }
    }

    fn signed_space_volume_m3(&self) -> f64 {
        -(0..self.triangles.len())
            .map(|t| self.triangle_signed_volume(t))
            .sum::<f64>()
    }

    /// The generalised winding number of a closed surface about `p` with
    /// the normals taken as outward (the solid angle of every triangle seen
    /// from `p`, Van Oosterom and Strackee's formula, over 4 pi): -1 in the
    /// tablets' space (normals face into it), 0 outside the pan and inside
    /// a baffle.
    pub fn winding_number(&self, p: DVec3) -> f64 {
        let mut solid_angle = 0.0;
        for t in 0..self.triangles.len() {
            let [a, b, c] = self.corners(t).map(|v| v - p);
            let (la, lb, lc) = (a.length(), b.length(), c.length());
            let numerator = a.dot(b.cross(c));
            let denominator = la * lb * lc + a.dot(b) * lc + a.dot(c) * lb + b.dot(c) * la;
            solid_angle += 2.0 * numerator.atan2(denominator);
        }
        solid_angle / (2.0 * TAU)
    }

    /// Whether `p` is in the space the tablets can fill of a closed pan
    /// (see [`PanMesh::winding_number`]; a soup's side is found by the
    /// wall's grid).
    pub fn in_tablet_space(&self, p: DVec3) -> bool {
        self.winding_number(p) < -0.5
    }

    /// The largest distance of a vertex from the z axis, and the lowest
    /// and highest z, m.
    pub fn envelope(&self) -> (f64, f64, f64) {
        self.vertices.iter().fold(
            (0.0, f64::INFINITY, f64::NEG_INFINITY),
            |(rho, low, high), v| (rho.max(v.truncate().length()), low.min(v.z), high.max(v.z)),
        )
    }

    /// Where the plane `z = z_m` cuts the surface: one segment (two points,
    /// m) per triangle it crosses.
    pub fn section(&self, z_m: f64) -> Vec<[DVec3; 2]> {
        let mut segments = Vec::new();
        for t in 0..self.triangles.len() {
            let corners = self.corners(t);
            let mut cut = Vec::with_capacity(2);
            for k in 0..3 {
                let (a, b) = (corners[k], corners[(k + 1) % 3]);
                let (da, db) = (a.z - z_m, b.z - z_m);
                if (da < 0.0) != (db < 0.0) {
                    cut.push(a + (b - a) * (da / (da - db)));
                }
            }
            if let [p, q] = cut[..] {
                segments.push([p, q]);
            }
        }
        segments
    }

    /// The mesh turned so that `placement.axis` lies along +z and moved so
    /// that its centre is at the origin (pancoat's frame).
    pub fn placed(mut self, placement: PanPlacement) -> Result<PanMesh, GeometryError> {
        let axis = placement
            .axis
            .try_normalize()
            .ok_or(GeometryError::InvalidParameter {
                name: "pan.mesh_axis".into(),
                value: placement.axis.length(),
                allowed: "a non-zero vector along the pan's axis, e.g. [1, 0, 0]".into(),
            })?;
        let centre = placement.centre_m.unwrap_or_else(|| {
            let (low, high) = crate::mesh::vertex_bounds(&self.vertices);
            0.5 * (low + high)
        });
        let turn = DQuat::from_rotation_arc(axis, DVec3::Z);
        for v in &mut self.vertices {
            *v = turn * (*v - centre);
        }
        if let TabletSide::ReachableFrom(p) = &mut self.tablet_side {
            *p = turn * (*p - centre);
        }
        Ok(self)
    }

    /// Checks that the pan can hold tablets: every coordinate finite, every
    /// triangle's vertices there and, for [`TabletSide::Normals`], every
    /// edge shared by exactly two triangles that run along it in opposite
    /// directions (closed, manifold and consistently wound) and the normals
    /// facing into a space of positive volume (a soup's space is checked by
    /// the wall's grid, which finds it). `source` names the mesh in errors,
    /// which say what to fix.
    pub fn check(&self, source: &str) -> Result<(), GeometryError> {
        let invalid = |reason: String| GeometryError::InvalidMesh {
            source_name: source.to_string(),
            reason,
        };
        if self.triangles.is_empty() {
            return Err(invalid("the mesh has no triangles".into()));
        }
        if let Some(v) = self.vertices.iter().position(|v| !v.is_finite()) {
            return Err(invalid(format!("vertex {v} has a non-finite coordinate")));
        }
        if let Some(t) = self
            .triangles
            .iter()
            .position(|tri| tri.iter().any(|&i| i as usize >= self.vertices.len()))
        {
            return Err(invalid(format!("triangle {t} refers to a missing vertex")));
        }
        if let TabletSide::ReachableFrom(p) = self.tablet_side {
            if !p.is_finite() {
                return Err(invalid(
                    "the point inside the pan (`pan.mesh_inside`) is not finite".into(),
                ));
            }
            return Ok(());
        }
        crate::mesh::check_edges(&self.triangles, source)?;
        let volume_m3 = self.signed_space_volume_m3();
        if volume_m3.is_nan() || volume_m3 <= 0.0 {
            return Err(GeometryError::PanInsideOut {
                source_name: source.to_string(),
                volume_m3,
            });
        }
        Ok(())
    }
}
