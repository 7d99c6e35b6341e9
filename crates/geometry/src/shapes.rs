//! Parametric tablet shapes, dimensioned the way tablet tooling is specified.
//!
//! Every shape has its axis along local z and its centroid at the origin. The
//! faces (cups) are tagged [`Surface::Cap`], the side wall [`Surface::Band`].
//! Dimensions are in millimetres, as on a tooling drawing; meshes are built in
//! metres.

use glam::{DVec2, DVec3};
use serde::{Deserialize, Serialize};

use crate::mesh::{Surface, TabletMesh};
use crate::outline::{Outline, StarPath};
use crate::GeometryError;

const MM: f64 = 1e-3;

/// A tablet shape with its tooling dimensions in mm.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum TabletShape {
    /// Round biconvex: a cylindrical band with a spherical cup on each face.
    Biconvex {
        /// Tablet diameter, mm.
        diameter_mm: f64,
        /// Height of the cylindrical band (land to land), mm.
        band_mm: f64,
        /// Depth of each spherical cup, mm.
        cup_depth_mm: f64,
    },
    /// Round flat-faced tablet: a cylinder.
    FlatFaced {
        /// Tablet diameter, mm.
        diameter_mm: f64,
        /// Tablet thickness (= band height), mm.
        thickness_mm: f64,
    },
    /// Oval (elliptical outline) tablet with flat faces.
    ///
    /// The faces are flat: the study's beta of 1.257, below the round flat
    /// tablet's 1.323, is what an elongated flat-faced outline of the same
    /// volume gives (cupped faces would raise beta towards the biconvex
    /// tablet's), and flat faces make the elliptic prism's closed forms exact.
    Elliptical {
        /// Length of the major axis, mm.
        major_mm: f64,
        /// Length of the minor axis, mm.
        minor_mm: f64,
        /// Tablet thickness (= band height), mm.
        thickness_mm: f64,
    },
    /// A star polygon outline with rounded tips and valleys, flat faces,
    /// extruded: the band is concave at the valleys.
    RoundedStar {
        /// Number of star points (tips).
        points: u32,
        /// Diameter of the circle through the (unrounded) tips, mm.
        outer_diameter_mm: f64,
        /// Diameter of the circle through the (unrounded) valleys, mm.
        inner_diameter_mm: f64,
        /// Radius of the arcs that round every tip and valley, mm.
        rounding_mm: f64,
        /// Tablet thickness (= band height), mm.
        thickness_mm: f64,
    },
}

/// How finely a shape is meshed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Resolution {
    /// Vertices around the outline (evenly spaced by arc length).
    pub segments: usize,
    /// Concentric rings of triangles on each face.
    pub rings: usize,
    /// Layers of triangles up the band.
    pub band_layers: usize,
}

impl Resolution {
    /// Checks the counts are large enough for a closed mesh.
    pub fn validate(&self) -> Result<(), GeometryError> {
        let check = |name: &str, value: usize, min: usize| {
            if value < min || value > 100_000 {
                Err(GeometryError::InvalidParameter {
                    name: name.to_string(),
                    value: value as f64,
                    allowed: format!("{min} to 100000"),
                })
            } else {
                Ok(())
            }
        };
        check("segments", self.segments, 3)?;
        check("rings", self.rings, 1)?;
        check("band_layers", self.band_layers, 1)
    }
}

/// Closed-form volume and cap and band areas of an exact (unmeshed) shape.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ExactMeasures {
    /// Volume, m^3.
    pub volume_m3: f64,
    /// Cap (both faces) area, m^2.
    pub cap_area_m2: f64,
    /// Band area, m^2.
    pub band_area_m2: f64,
}

impl TabletShape {
    /// The study's biconvex tablet (beta 1.94), 153.8 mm^3.
    ///
    /// Chosen at 8.2 mm diameter; band and cup depth then follow from the
    /// volume and beta (see `docs/tablets.md`).
    pub fn study_biconvex() -> Self {
        TabletShape::Biconvex {
            diameter_mm: 8.2,
            band_mm: 2.1795,
            cup_depth_mm: 0.7252,
        }
    }

    /// The study's flat-faced round tablet (beta 1.323), 153.8 mm^3.
    pub fn study_flat() -> Self {
        TabletShape::FlatFaced {
            diameter_mm: 8.0319,
            thickness_mm: 3.0355,
        }
    }

    /// The study's flat-faced oval tablet (beta 1.257), 153.8 mm^3, axes 3:2.
    pub fn study_ellipse() -> Self {
        TabletShape::Elliptical {
            major_mm: 9.7691,
            minor_mm: 6.5127,
            thickness_mm: 3.0779,
        }
    }

    /// The study's five-point rounded star (beta 1.143), 153.8 mm^3.
    pub fn study_star() -> Self {
        TabletShape::RoundedStar {
            points: 5,
            outer_diameter_mm: 9.866,
            inner_diameter_mm: 6.906,
            rounding_mm: 0.6,
            thickness_mm: 3.099,
        }
    }

    /// A short lowercase name of the shape family.
    pub fn family(&self) -> &'static str {
        match self {
            TabletShape::Biconvex { .. } => "biconvex",
            TabletShape::FlatFaced { .. } => "flat",
            TabletShape::Elliptical { .. } => "ellipse",
            TabletShape::RoundedStar { .. } => "star",
        }
    }

    /// The dimensions as a short human-readable string, in mm.
    pub fn dimensions(&self) -> String {
        match self {
            TabletShape::Biconvex { diameter_mm, band_mm, cup_depth_mm } => format!(
                "D {diameter_mm} band {band_mm} cup {cup_depth_mm} (T {:.3})",
                band_mm + 2.0 * cup_depth_mm
            ),
            TabletShape::FlatFaced { diameter_mm, thickness_mm } => {
                format!("D {diameter_mm} T {thickness_mm}")
            }
            TabletShape::Elliptical { major_mm, minor_mm, thickness_mm } => {
                format!("{major_mm} x {minor_mm} T {thickness_mm}")
            }
            TabletShape::RoundedStar {
                points,
                outer_diameter_mm,
                inner_diameter_mm,
                rounding_mm,
                thickness_mm,
            } => format!(
                "{points}-point D {outer_diameter_mm}/{inner_diameter_mm} r {rounding_mm} T {thickness_mm}"
            ),
        }
    }

    /// A mesh resolution that resolves this shape's curvature well.
    pub fn default_resolution(&self) -> Resolution {
        let segments = match self {
            TabletShape::RoundedStar { points, .. } => 32 * *points as usize,
            TabletShape::Elliptical { .. } => 80,
            _ => 64,
        };
        // Curved cups need more rings than flat faces for the same chord error.
        let rings = if matches!(self, TabletShape::Biconvex { .. }) {
            8
        } else {
            4
        };
        Resolution {
            segments,
            rings,
            band_layers: 2,
        }
    }

    /// Largest extent across the tablet (the largest plan dimension), mm.
    pub fn largest_dimension_mm(&self) -> f64 {
        match self {
            TabletShape::Biconvex { diameter_mm, .. }
            | TabletShape::FlatFaced { diameter_mm, .. } => *diameter_mm,
            TabletShape::Elliptical { major_mm, .. } => *major_mm,
            TabletShape::RoundedStar { .. } => {
                let outline = self.outline().map(|o| o.sample(2000)).unwrap_or_default();
                2.0 * outline.iter().map(|p| p.length()).fold(0.0, f64::max) / MM
            }
        }
    }

    /// Overall thickness along the axis, mm.
    pub fn thickness_mm(&self) -> f64 {
        match self {
            TabletShape::Biconvex {
                band_mm,
                cup_depth_mm,
                ..
            } => band_mm + 2.0 * cup_depth_mm,
            TabletShape::FlatFaced { thickness_mm, .. }
            | TabletShape::Elliptical { thickness_mm, .. }
            | TabletShape::RoundedStar { thickness_mm, .. } => *thickness_mm,
        }
    }

    /// Checks every dimension is positive, finite and consistent.
    pub fn validate(&self) -> Result<(), GeometryError> {
        let positive = |name: &str, value: f64| {
            if value > 0.0 && value.is_finite() && value < 1000.0 {
                Ok(())
            } else {
                Err(GeometryError::InvalidParameter {
                    name: name.to_string(),
                    value,
                    allowed: "a finite length above 0 and below 1000 mm".to_string(),
                })
            }
        };
        match *self {
            TabletShape::Biconvex {
                diameter_mm,
                band_mm,
                cup_depth_mm,
            } => {
                positive("diameter_mm", diameter_mm)?;
                positive("band_mm", band_mm)?;
                positive("cup_depth_mm", cup_depth_mm)?;
                if cup_depth_mm > diameter_mm / 2.0 {
                    return Err(GeometryError::InvalidParameter {
                        name: "cup_depth_mm".into(),
                        value: cup_depth_mm,
                        allowed: format!("at most half the diameter ({} mm)", diameter_mm / 2.0),
                    });
                }
            }
            TabletShape::FlatFaced {
                diameter_mm,
                thickness_mm,
            } => {
                positive("diameter_mm", diameter_mm)?;
                positive("thickness_mm", thickness_mm)?;
            }
            TabletShape::Elliptical {
                major_mm,
                minor_mm,
                thickness_mm,
            } => {
                positive("major_mm", major_mm)?;
                positive("minor_mm", minor_mm)?;
                positive("thickness_mm", thickness_mm)?;
            }
            TabletShape::RoundedStar { thickness_mm, .. } => {
                positive("thickness_mm", thickness_mm)?;
                self.outline()?;
            }
        }
        Ok(())
    }

    /// The plan-view outline (at the band), in metres.
    pub fn outline(&self) -> Result<Outline, GeometryError> {
        Ok(match *self {
            TabletShape::Biconvex { diameter_mm, .. }
            | TabletShape::FlatFaced { diameter_mm, .. } => Outline::Circle {
                radius: 0.5 * diameter_mm * MM,
            },
            TabletShape::Elliptical {
                major_mm, minor_mm, ..
            } => Outline::Ellipse {
                semi_major: 0.5 * major_mm * MM,
                semi_minor: 0.5 * minor_mm * MM,
            },
            TabletShape::RoundedStar {
                points,
                outer_diameter_mm,
                inner_diameter_mm,
                rounding_mm,
                ..
            } => Outline::RoundedStar(StarPath::new(
                points,
                0.5 * outer_diameter_mm * MM,
                0.5 * inner_diameter_mm * MM,
                rounding_mm * MM,
            )?),
        })
    }

    /// Height of the band (the straight side wall), m.
    fn band_height(&self) -> f64 {
        match *self {
            TabletShape::Biconvex { band_mm, .. } => band_mm * MM,
            _ => self.thickness_mm() * MM,
        }
    }

    /// Height of the upper face above the band's top edge at plan position
    /// `p` (m): the spherical cup for biconvex tablets, zero for flat faces.
    fn cup_height(&self, p: DVec2) -> f64 {
        match *self {
            TabletShape::Biconvex {
                diameter_mm,
                cup_depth_mm,
                ..
            } => {
                let (r, h) = (0.5 * diameter_mm * MM, cup_depth_mm * MM);
                let cup_radius = (r * r + h * h) / (2.0 * h);
                (cup_radius * cup_radius - p.length_squared())
                    .max(0.0)
                    .sqrt()
                    - (cup_radius - h)
            }
            _ => 0.0,
        }
    }

    /// Closed-form volume and cap/band areas of the exact shape.
    pub fn exact_measures(&self) -> Result<ExactMeasures, GeometryError> {
        let outline = self.outline()?;
        let band = self.band_height();
        let (cup_volume, cup_area) = match *self {
            TabletShape::Biconvex {
                diameter_mm,
                cup_depth_mm,
                ..
            } => spherical_cap(0.5 * diameter_mm * MM, cup_depth_mm * MM),
            _ => (0.0, outline.area()),
        };
        Ok(ExactMeasures {
            volume_m3: outline.area() * band + 2.0 * cup_volume,
            cap_area_m2: 2.0 * cup_area,
            band_area_m2: outline.perimeter() * band,
        })
    }

    /// Builds the closed, outward-wound, tagged triangle mesh.
    pub fn mesh(&self, resolution: Resolution) -> Result<TabletMesh, GeometryError> {
        self.validate()?;
        resolution.validate()?;
        let outline = self.outline()?.sample(resolution.segments);
        check_star_shaped(&outline)?;
        Ok(MeshBuilder::new(self, &outline, resolution).build())
    }
}

/// Volume and curved area of a spherical cap of base radius `a` and height
/// `h` (m): `V = pi h (3 a^2 + h^2) / 6`, `A = pi (a^2 + h^2)`.
pub fn spherical_cap(a: f64, h: f64) -> (f64, f64) {
    use std::f64::consts::PI;
    (PI * h * (3.0 * a * a + h * h) / 6.0, PI * (a * a + h * h))
}

fn check_star_shaped(outline: &[DVec2]) -> Result<(), GeometryError> {
    let n = outline.len();
    for i in 0..n {
        if outline[i].perp_dot(outline[(i + 1) % n]) <= 0.0 {
            return Err(GeometryError::InvalidParameter {
                name: "outline".into(),
                value: i as f64,
                allowed: "an outline that every ray from the centre crosses once".into(),
            });
        }
    }
    Ok(())
}

/// Assembles the mesh: the top face as rings, the band as layers, the bottom
/// face mirrored; the face rims are shared with the band so the mesh is closed.
struct MeshBuilder<'a> {
    shape: &'a TabletShape,
    outline: &'a [DVec2],
    resolution: Resolution,
    mesh: TabletMesh,
}

impl<'a> MeshBuilder<'a> {
    fn new(shape: &'a TabletShape, outline: &'a [DVec2], resolution: Resolution) -> Self {
        let mesh = TabletMesh {
            vertices: Vec::new(),
            triangles: Vec::new(),
            tags: Vec::new(),
        };
        MeshBuilder {
            shape,
            outline,
            resolution,
            mesh,
        }
    }

    fn build(mut self) -> TabletMesh {
        let half_band = 0.5 * self.shape.band_height();
        let top_rim = self.face(1.0, half_band);
        let bottom_rim = self.face(-1.0, half_band);
        let mut upper = top_rim;
        for layer in 1..self.resolution.band_layers {
            let z = half_band - 2.0 * half_band * layer as f64 / self.resolution.band_layers as f64;
            let lower = self.ring(1.0, z, 1.0);
            self.band_strip(upper, lower);
            upper = lower;
        }
        self.band_strip(upper, bottom_rim);
        // The two faces mirror each other about z = 0 and every outline is
        // symmetric under a half turn or a reflection, so the centroid is the origin.
        self.mesh
    }

    /// Adds a ring of vertices at `scale` times the outline, at height
    /// `z_rim` plus the cup height there; `side` is +1 for the top face and
    /// -1 for the bottom. Returns the ring's first vertex index.
    fn ring(&mut self, side: f64, z_rim: f64, scale: f64) -> u32 {
        let first = self.mesh.vertices.len() as u32;
        for p in self.outline {
            let q = *p * scale;
            let z = z_rim + self.shape.cup_height(q);
            self.mesh.vertices.push(DVec3::new(q.x, q.y, side * z));
        }
        first
    }

    /// Meshes one face; returns the first index of its rim ring.
    fn face(&mut self, side: f64, half_band: f64) -> u32 {
        let centre = self.mesh.vertices.len() as u32;
        let apex = half_band + self.shape.cup_height(DVec2::ZERO);
        self.mesh.vertices.push(DVec3::new(0.0, 0.0, side * apex));
        let rings = self.resolution.rings;
        let mut inner = self.ring(side, half_band, 1.0 / rings as f64);
        self.fan(centre, inner, side);
        for k in 2..=rings {
            let outer = self.ring(side, half_band, k as f64 / rings as f64);
            self.face_strip(inner, outer, side);
            inner = outer;
        }
        inner
    }

    fn next(&self, ring: u32, i: usize) -> u32 {
        ring + ((i + 1) % self.outline.len()) as u32
    }

    fn push(&mut self, tri: [u32; 3], side: f64, tag: Surface) {
        let tri = if side > 0.0 {
            tri
        } else {
            [tri[0], tri[2], tri[1]]
        };
        self.mesh.triangles.push(tri);
        self.mesh.tags.push(tag);
    }

    fn fan(&mut self, centre: u32, ring: u32, side: f64) {
        for i in 0..self.outline.len() {
            let tri = [centre, ring + i as u32, self.next(ring, i)];
            self.push(tri, side, Surface::Cap);
        }
    }

    fn face_strip(&mut self, inner: u32, outer: u32, side: f64) {
        for i in 0..self.outline.len() {
            let (a, b) = (inner + i as u32, outer + i as u32);
            let (c, d) = (self.next(outer, i), self.next(inner, i));
            self.push([a, b, c], side, Surface::Cap);
            self.push([a, c, d], side, Surface::Cap);
        }
    }

    fn band_strip(&mut self, upper: u32, lower: u32) {
        for i in 0..self.outline.len() {
            let (u0, d0) = (upper + i as u32, lower + i as u32);
            let (u1, d1) = (self.next(upper, i), self.next(lower, i));
            self.push([u0, d0, d1], 1.0, Surface::Band);
            self.push([u0, d1, u1], 1.0, Surface::Band);
        }
    }
}
