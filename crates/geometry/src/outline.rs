//! Plan-view outlines of tablets: circle, ellipse and rounded star polygon.
//!
//! An outline is a closed curve in the tablet's x-y plane, star-shaped about
//! the origin (every ray from the origin crosses it once), so that scaled
//! copies nest and a face can be meshed as rings. Lengths are in metres.

use std::f64::consts::{PI, TAU};

use glam::DVec2;

use crate::GeometryError;

/// A closed plan-view outline, centred on the origin.
#[derive(Debug, Clone, PartialEq)]
pub enum Outline {
    /// A circle of the given radius (m).
    Circle {
        /// Radius, m.
        radius: f64,
    },
    /// An ellipse with semi-axes along x and y (m).
    Ellipse {
        /// Semi-axis along x, m.
        semi_major: f64,
        /// Semi-axis along y, m.
        semi_minor: f64,
    },
    /// A star polygon whose tips and valleys are rounded by circular arcs.
    RoundedStar(StarPath),
}

/// A rounded star outline as a closed chain of straight and circular pieces.
#[derive(Debug, Clone, PartialEq)]
pub struct StarPath {
    pieces: Vec<Piece>,
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Piece {
    Line {
        from: DVec2,
        to: DVec2,
    },
    Arc {
        centre: DVec2,
        radius: f64,
        start: f64,
        sweep: f64,
    },
}

impl Piece {
    fn length(&self) -> f64 {
        match *self {
            Piece::Line { from, to } => from.distance(to),
            Piece::Arc { radius, sweep, .. } => radius * sweep.abs(),
        }
    }

    fn point_at(&self, fraction: f64) -> DVec2 {
        match *self {
            Piece::Line { from, to } => from.lerp(to, fraction),
            Piece::Arc {
                centre,
                radius,
                start,
                sweep,
            } => {
                let a = start + sweep * fraction;
                centre + radius * DVec2::new(a.cos(), a.sin())
            }
        }
    }

    /// Twice the signed area swept from the origin, by Green's theorem.
    fn doubled_area(&self) -> f64 {
        match *self {
            Piece::Line { from, to } => from.perp_dot(to),
            Piece::Arc {
                centre,
                radius,
                start,
                sweep,
            } => {
                let end = start + sweep;
                radius
                    * (centre.x * (end.sin() - start.sin()) - centre.y * (end.cos() - start.cos()))
                    + radius * radius * sweep
            }
        }
    }
}

impl StarPath {
    /// Builds a star with `points` tips at `outer_radius`, valleys at
    /// `inner_radius`, and every corner rounded with radius `rounding` (all m).
    /// The first tip lies on +y.
    pub fn new(
        points: u32,
        outer_radius: f64,
        inner_radius: f64,
        rounding: f64,
    ) -> Result<Self, GeometryError> {
        let invalid = |name: &str, value: f64, allowed: &str| GeometryError::InvalidParameter {
            name: name.to_string(),
            value,
            allowed: allowed.to_string(),
        };
        if !(3..=32).contains(&points) {
            return Err(invalid("star_points", points as f64, "3 to 32"));
        }
        if !(outer_radius > 0.0 && outer_radius.is_finite()) {
            return Err(invalid("outer_diameter_mm", outer_radius * 2e3, "> 0"));
        }
        if !(inner_radius > 0.0 && inner_radius < outer_radius) {
            return Err(invalid(
                "inner_diameter_mm",
                inner_radius * 2e3,
                "between 0 and the outer diameter",
            ));
        }
        if !(rounding > 0.0 && rounding.is_finite()) {
            return Err(invalid("rounding_mm", rounding * 1e3, "> 0"));
        }
        let corners = star_corners(points, outer_radius, inner_radius);
        let n = corners.len();
        let mut fillets = Vec::with_capacity(n);
        for k in 0..n {
            let prev = corners[(k + n - 1) % n];
            let next = corners[(k + 1) % n];
            fillets.push(Fillet::at(prev, corners[k], next, rounding));
        }
        let edge = corners[0].distance(corners[1]);
        if fillets[0].tangent_length + fillets[1].tangent_length > edge {
            return Err(invalid(
                "rounding_mm",
                rounding * 1e3,
                "small enough that the tip and valley arcs fit on one edge",
            ));
        }
        let mut pieces = Vec::with_capacity(2 * n);
        for k in 0..n {
            pieces.push(fillets[k].arc());
            pieces.push(Piece::Line {
                from: fillets[k].exit,
                to: fillets[(k + 1) % n].entry,
            });
        }
        Ok(StarPath { pieces })
    }

    fn perimeter(&self) -> f64 {
        self.pieces.iter().map(Piece::length).sum()
    }

    fn area(&self) -> f64 {
        0.5 * self.pieces.iter().map(Piece::doubled_area).sum::<f64>()
    }

    fn sample(&self, count: usize) -> Vec<DVec2> {
        let lengths: Vec<f64> = self.pieces.iter().map(Piece::length).collect();
        let total: f64 = lengths.iter().sum();
        let mut out = Vec::with_capacity(count);
        let (mut piece, mut start) = (0usize, 0.0);
        for i in 0..count {
            let s = total * i as f64 / count as f64;
            while piece + 1 < self.pieces.len() && s >= start + lengths[piece] {
                start += lengths[piece];
                piece += 1;
            }
            let fraction = ((s - start) / lengths[piece]).clamp(0.0, 1.0);
            out.push(self.pieces[piece].point_at(fraction));
        }
        out
    }
}

fn star_corners(points: u32, outer_radius: f64, inner_radius: f64) -> Vec<DVec2> {
    (0..2 * points)
        .map(|k| {
            let radius = if k % 2 == 0 {
                outer_radius
            } else {
                inner_radius
            };
            let angle = PI / 2.0 + k as f64 * PI / points as f64;
            radius * DVec2::new(angle.cos(), angle.sin())
        })
        .collect()
}

/// The circular arc that rounds one polygon corner, tangent to both edges.
struct Fillet {
    centre: DVec2,
    radius: f64,
    entry: DVec2,
    exit: DVec2,
    tangent_length: f64,
}

impl Fillet {
    fn at(prev: DVec2, corner: DVec2, next: DVec2, radius: f64) -> Self {
        let to_prev = (prev - corner).normalize();
        let to_next = (next - corner).normalize();
        let half_angle = 0.5 * to_prev.dot(to_next).clamp(-1.0, 1.0).acos();
        let tangent_length = radius / half_angle.tan();
        let bisector = (to_prev + to_next).normalize();
        Fillet {
            centre: corner + bisector * (radius / half_angle.sin()),
            radius,
            entry: corner + to_prev * tangent_length,
            exit: corner + to_next * tangent_length,
            tangent_length,
        }
    }

    fn arc(&self) -> Piece {
        let start = (self.entry - self.centre).to_angle();
        let end = (self.exit - self.centre).to_angle();
        let sweep = (end - start + PI).rem_euclid(TAU) - PI;
        Piece::Arc {
            centre: self.centre,
            radius: self.radius,
            start,
            sweep,
        }
    }
}

impl Outline {
    /// Enclosed area in m^2 (exact for every outline).
    pub fn area(&self) -> f64 {
        match self {
            Outline::Circle { radius } => PI * radius * radius,
            Outline::Ellipse {
                semi_major,
                semi_minor,
            } => PI * semi_major * semi_minor,
            Outline::RoundedStar(path) => path.area(),
        }
    }

    /// Perimeter in m (exact for circle and star; the ellipse by the
    /// trapezoid rule on its periodic integrand, accurate to rounding).
    pub fn perimeter(&self) -> f64 {
        match self {
            Outline::Circle { radius } => TAU * radius,
            Outline::Ellipse {
                semi_major,
                semi_minor,
            } => ellipse_perimeter(*semi_major, *semi_minor),
            Outline::RoundedStar(path) => path.perimeter(),
        }
    }

    /// `count` points around the outline, counter-clockwise, evenly spaced
    /// by arc length, starting on the +y side for stars and +x otherwise.
    pub fn sample(&self, count: usize) -> Vec<DVec2> {
        match self {
            Outline::Circle { radius } => (0..count)
                .map(|i| {
                    let a = TAU * i as f64 / count as f64;
                    *radius * DVec2::new(a.cos(), a.sin())
                })
                .collect(),
            Outline::Ellipse {
                semi_major,
                semi_minor,
            } => sample_ellipse(*semi_major, *semi_minor, count),
            Outline::RoundedStar(path) => path.sample(count),
        }
    }
}

/// Perimeter of an ellipse with semi-axes `a` and `b` (trapezoid rule on the
/// smooth periodic integrand, which converges exponentially).
pub fn ellipse_perimeter(a: f64, b: f64) -> f64 {
    let n = 4096;
    (0..n)
        .map(|i| {
            let t = TAU * i as f64 / n as f64;
            (a * a * t.sin().powi(2) + b * b * t.cos().powi(2)).sqrt()
        })
        .sum::<f64>()
        * TAU
        / n as f64
}

fn sample_ellipse(a: f64, b: f64, count: usize) -> Vec<DVec2> {
    let fine = 64 * count.max(16);
    let point = |t: f64| DVec2::new(a * t.cos(), b * t.sin());
    let mut cumulative = Vec::with_capacity(fine + 1);
    cumulative.push(0.0);
    for i in 0..fine {
        let t0 = TAU * i as f64 / fine as f64;
        let t1 = TAU * (i + 1) as f64 / fine as f64;
        let last = cumulative[i];
        cumulative.push(last + point(t0).distance(point(t1)));
    }
    let total = cumulative[fine];
    let mut out = Vec::with_capacity(count);
    let mut j = 0;
    for i in 0..count {
        let s = total * i as f64 / count as f64;
        while cumulative[j + 1] < s {
            j += 1;
        }
        let f = (s - cumulative[j]) / (cumulative[j + 1] - cumulative[j]);
        out.push(point(TAU * (j as f64 + f) / fine as f64));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn polygon_area(points: &[DVec2]) -> f64 {
        let n = points.len();
        0.5 * (0..n)
            .map(|i| points[i].perp_dot(points[(i + 1) % n]))
            .sum::<f64>()
    }

    #[test]
    fn star_area_and_perimeter_match_its_dense_polygon() {
        let star =
            Outline::RoundedStar(StarPath::new(5, 4.9e-3, 3.4e-3, 0.6e-3).expect("valid star"));
        let dense = star.sample(20_000);
        let area = polygon_area(&dense);
        assert!((area - star.area()).abs() / star.area() < 1e-6);
        let n = dense.len();
        let perimeter: f64 = (0..n).map(|i| dense[i].distance(dense[(i + 1) % n])).sum();
        assert!((perimeter - star.perimeter()).abs() / star.perimeter() < 1e-6);
    }

    #[test]
    fn ellipse_perimeter_matches_ramanujan_and_circle_limit() {
        let (a, b) = (5.0f64, 3.0f64);
        let h = ((a - b) / (a + b)).powi(2);
        let ramanujan = PI * (a + b) * (1.0 + 3.0 * h / (10.0 + (4.0 - 3.0 * h).sqrt()));
        assert!((ellipse_perimeter(a, b) - ramanujan).abs() / ramanujan < 1e-8);
        assert!((ellipse_perimeter(2.0, 2.0) - TAU * 2.0).abs() < 1e-12);
    }

    #[test]
    fn too_large_rounding_is_refused() {
        assert!(StarPath::new(5, 4.9e-3, 3.4e-3, 3.0e-3).is_err());
    }
}
