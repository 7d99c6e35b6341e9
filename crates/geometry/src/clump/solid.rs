//! The solid of a closed mesh as grid points, and distances to its surface.

use glam::{DVec3, UVec3};

use crate::mesh::TabletMesh;
use crate::triangle::closest_point_on_triangle;

/// Points of a regular grid that lie inside a closed mesh.
pub(super) struct SolidGrid {
    /// The inside points, m.
    pub points: Vec<DVec3>,
    /// Index (i, j, k) of each point on the grid.
    pub cells: Vec<[u32; 3]>,
    /// Grid spacing, m.
    pub spacing: f64,
}

impl SolidGrid {
    /// Samples cell centres inside `mesh` by parity along x-parallel lines,
    /// `cells_across` cells across the mesh's largest dimension.
    pub fn sample(mesh: &TabletMesh, cells_across: usize) -> Self {
        let (lo, hi) = mesh.bounds();
        let spacing = (hi - lo).max_element() / cells_across as f64;
        // The grid is centred on the box centre (a point with even indices,
        // so candidates include the mid-planes of symmetric tablets); a tiny
        // offset keeps the lines off mesh vertices and edges.
        let half_cells = ((hi - lo) / (2.0 * spacing)).ceil().as_uvec3();
        let half_cells = half_cells + half_cells % 2;
        let centre = 0.5 * (lo + hi);
        let origin = centre - half_cells.as_dvec3() * spacing
            + DVec3::new(0.0, 1.234e-5, 2.345e-5) * spacing;
        let count = 2 * half_cells + 1;
        let mut crossings: Vec<Vec<f64>> = vec![Vec::new(); (count.y * count.z) as usize];
        for t in 0..mesh.triangle_count() {
            collect_crossings(mesh.corners(t), origin, spacing, count, &mut crossings);
        }
        let mut grid = SolidGrid {
            points: Vec::new(),
            cells: Vec::new(),
            spacing,
        };
        for (line, xs) in crossings.iter_mut().enumerate() {
            xs.sort_by(f64::total_cmp);
            let (j, k) = (line as u32 % count.y, line as u32 / count.y);
            for pair in xs.chunks_exact(2) {
                let first = ((pair[0] - origin.x) / spacing).ceil().max(0.0) as u32;
                let last = ((pair[1] - origin.x) / spacing).floor();
                if last < 0.0 {
                    continue;
                }
                for i in first..=(last as u32) {
                    let p = origin + DVec3::new(i as f64, j as f64, k as f64) * spacing;
                    grid.points.push(p);
                    grid.cells.push([i, j, k]);
                }
            }
        }
        grid
    }
}

fn collect_crossings(
    tri: [DVec3; 3],
    origin: DVec3,
    spacing: f64,
    count: UVec3,
    out: &mut [Vec<f64>],
) {
    let to_grid = |v: f64, o: f64| (v - o) / spacing;
    let ys = tri.map(|v| to_grid(v.y, origin.y));
    let zs = tri.map(|v| to_grid(v.z, origin.z));
    let (j0, j1) = index_range(ys);
    let (k0, k1) = index_range(zs);
    let (Some(j1), Some(k1)) = (j1, k1) else {
        return;
    };
    for k in k0..=k1.min(count.z - 1) {
        for j in j0..=j1.min(count.y - 1) {
            if let Some(x) = line_hit_x(tri, ys, zs, j as f64, k as f64) {
                out[(k * count.y + j) as usize].push(x);
            }
        }
    }
}

/// The grid lines `first..=last` a span of coordinates covers (`last` none
/// when it lies before the grid).
fn index_range(values: [f64; 3]) -> (u32, Option<u32>) {
    let low = values.iter().cloned().fold(f64::INFINITY, f64::min);
    let high = values.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
    let first = low.ceil().max(0.0) as u32;
    let last = high.floor();
    (first, (last >= 0.0).then_some(last as u32))
}

/// Where the x-parallel line through (y, z) = (`y`, `z`) crosses the
/// triangle whose corners have those coordinates `ys`, `zs`, if it does
/// (barycentric test in the y-z projection).
fn line_hit_x(tri: [DVec3; 3], ys: [f64; 3], zs: [f64; 3], y: f64, z: f64) -> Option<f64> {
    let det = (ys[1] - ys[0]) * (zs[2] - zs[0]) - (ys[2] - ys[0]) * (zs[1] - zs[0]);
    if det == 0.0 {
        return None;
    }
    let u = ((y - ys[0]) * (zs[2] - zs[0]) - (ys[2] - ys[0]) * (z - zs[0])) / det;
    let v = ((ys[1] - ys[0]) * (z - zs[0]) - (y - ys[0]) * (zs[1] - zs[0])) / det;
    if u < 0.0 || v < 0.0 || u + v > 1.0 {
        return None;
    }
    Some(tri[0].x + u * (tri[1].x - tri[0].x) + v * (tri[2].x - tri[0].x))
}

/// Whether `p` is inside the closed, outward-wound triangle set: its
/// winding number, the sum of the solid angles the triangles subtend at `p`
/// over 4 pi (Van Oosterom & Strackee's formula), is 1 inside and 0 outside,
/// exactly so for points on a plane through mesh vertices, where counting
/// the crossings of a ray can miscount.
pub(super) fn is_inside(p: DVec3, triangles: &[[DVec3; 3]]) -> bool {
    let solid_angle: f64 = triangles
        .iter()
        .map(|t| {
            let [a, b, c] = t.map(|v| v - p);
            let (la, lb, lc) = (a.length(), b.length(), c.length());
            let numerator = a.dot(b.cross(c));
            let denominator = la * lb * lc + a.dot(b) * lc + a.dot(c) * lb + b.dot(c) * la;
            2.0 * numerator.atan2(denominator)
        })
        .sum();
    solid_angle > 2.0 * std::f64::consts::PI
}

/// Distance from `p` to the nearest of `triangles`.
pub fn distance_to_triangles(p: DVec3, triangles: &[[DVec3; 3]]) -> f64 {
    triangles
        .iter()
        .map(|t| p.distance_squared(closest_point_on_triangle(p, *t).0))
        .fold(f64::INFINITY, f64::min)
        .sqrt()
}
