//! The closest point of a triangle to a point, and the part of the triangle
//! it lies on: one routine for the clump fit (distances to a tablet's
//! surface) and the DEM's mesh walls (contacts of spheres with facets).
//!
//! The Voronoi-region method of Ericson, *Real-Time Collision Detection*
//! (2005), 5.1.5: the point's projections on the edges decide whether the
//! closest point is a corner, a point of an edge, or the projection on the
//! face, with no square root and no division outside the chosen region.

use glam::DVec3;

/// Where on a triangle its closest point to a query point lies.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum TriangleRegion {
    /// Inside the face.
    Face,
    /// On an edge (`k`: from corner k to corner k+1).
    Edge(u8),
    /// At a corner.
    Vertex(u8),
}

/// The point of triangle `[a, b, c]` closest to `p`, and where on the
/// triangle it lies (Ericson 2005, 5.1.5). Inlined across crates: the
/// mesh walls call it for every sphere near a wall at every step.
#[inline]
pub fn closest_point_on_triangle(p: DVec3, [a, b, c]: [DVec3; 3]) -> (DVec3, TriangleRegion) {
    let (ab, ac, ap) = (b - a, c - a, p - a);
    let (d1, d2) = (ab.dot(ap), ac.dot(ap));
    if d1 <= 0.0 && d2 <= 0.0 {
        return (a, TriangleRegion::Vertex(0));
    }
    let bp = p - b;
    let (d3, d4) = (ab.dot(bp), ac.dot(bp));
    if d3 >= 0.0 && d4 <= d3 {
        return (b, TriangleRegion::Vertex(1));
    }
    let vc = d1 * d4 - d3 * d2;
    if vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0 {
        let v = d1 / (d1 - d3);
        return (a + ab * v, TriangleRegion::Edge(0));
    }
    let cp = p - c;
    let (d5, d6) = (ab.dot(cp), ac.dot(cp));
    if d6 >= 0.0 && d5 <= d6 {
        return (c, TriangleRegion::Vertex(2));
    }
    let vb = d5 * d2 - d1 * d6;
    if vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0 {
        let w = d2 / (d2 - d6);
        return (a + ac * w, TriangleRegion::Edge(2));
    }
    let va = d3 * d6 - d5 * d4;
    if va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0 {
        let w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
        return (b + (c - b) * w, TriangleRegion::Edge(1));
    }
    let denominator = 1.0 / (va + vb + vc);
    let (v, w) = (vb * denominator, vc * denominator);
    (a + ab * v + ac * w, TriangleRegion::Face)
}

#[cfg(test)]
mod tests {
    use super::*;

    const TRIANGLE: [DVec3; 3] = [
        DVec3::ZERO,
        DVec3::new(2.0, 0.0, 0.0),
        DVec3::new(0.0, 2.0, 0.0),
    ];

    /// The brute-force answer: the nearest of a fine grid of barycentric
    /// points, independent of the region logic under test.
    fn nearest_by_sampling(p: DVec3) -> DVec3 {
        let [a, b, c] = TRIANGLE;
        let n = 400;
        let mut best = (f64::INFINITY, DVec3::ZERO);
        for i in 0..=n {
            for j in 0..=(n - i) {
                let (u, v) = (i as f64 / n as f64, j as f64 / n as f64);
                let q = a + (b - a) * u + (c - a) * v;
                let d = q.distance_squared(p);
                if d < best.0 {
                    best = (d, q);
                }
            }
        }
        best.1
    }

    #[test]
    fn each_region_is_found_with_its_closest_point() {
        let cases = [
            (
                DVec3::new(0.5, 0.5, 1.0),
                TriangleRegion::Face,
                DVec3::new(0.5, 0.5, 0.0),
            ),
            (
                DVec3::new(-1.0, -1.0, 0.3),
                TriangleRegion::Vertex(0),
                TRIANGLE[0],
            ),
            (
                DVec3::new(3.0, -0.5, 0.0),
                TriangleRegion::Vertex(1),
                TRIANGLE[1],
            ),
            (
                DVec3::new(-0.5, 3.0, -2.0),
                TriangleRegion::Vertex(2),
                TRIANGLE[2],
            ),
            (
                DVec3::new(1.0, -1.0, 0.5),
                TriangleRegion::Edge(0),
                DVec3::new(1.0, 0.0, 0.0),
            ),
            (
                DVec3::new(2.0, 2.0, 0.0),
                TriangleRegion::Edge(1),
                DVec3::new(1.0, 1.0, 0.0),
            ),
            (
                DVec3::new(-1.0, 1.5, 0.0),
                TriangleRegion::Edge(2),
                DVec3::new(0.0, 1.5, 0.0),
            ),
        ];
        for (p, region, expected) in cases {
            let (point, found) = closest_point_on_triangle(p, TRIANGLE);
            assert_eq!(found, region, "query {p}");
            assert!(
                point.distance(expected) < 1e-12,
                "query {p}: {point} vs {expected}"
            );
        }
    }

    #[test]
    fn agrees_with_sampling_the_triangle() {
        let queries = [
            DVec3::new(0.3, 1.9, 0.7),
            DVec3::new(1.7, 0.6, -0.4),
            DVec3::new(-0.2, 0.4, 1.5),
            DVec3::new(2.5, 1.1, 0.2),
            DVec3::new(0.9, -0.8, -1.1),
        ];
        for p in queries {
            let (point, _) = closest_point_on_triangle(p, TRIANGLE);
            let sampled = nearest_by_sampling(p);
            // The grid's spacing is 2/400, so the sampled point is within one cell.
            assert!(
                point.distance(sampled) < 0.01,
                "query {p}: {point} vs {sampled}"
            );
            assert!(point.distance(p) <= sampled.distance(p) + 1e-12);
        }
    }
}
