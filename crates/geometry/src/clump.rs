//! Multi-sphere clumps fitted to a tablet mesh, for the DEM (Table 1 of the
//! study: 6 to 14 rigidly joined spheres per tablet).
//!
//! # Algorithm
//! 1. Sample the solid on a regular grid (points inside by scanline parity).
//! 2. Every grid point on a coarser sub-grid is a candidate centre, with the
//!    largest radius that keeps its sphere inside the mesh (its distance to the
//!    surface). So no sphere ever sticks out of the true shape.
//! 3. Choose `sphere_count` candidates that together cover the most sample
//!    points: greedy maximum coverage, then swap passes (each sphere in turn is
//!    replaced by the candidate that covers most given the others) until no
//!    swap helps. Both steps are deterministic.
//!
//! The clump's volume error and its coverage of the true shape are reported;
//! mass and inertia for the DEM always come from the mesh, not the clump.

use glam::DVec3;
use serde::{Deserialize, Serialize};

use crate::mesh::TabletMesh;
use crate::GeometryError;

/// One sphere of a clump, in the tablet frame (metres).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ClumpSphere {
    /// Centre in the tablet frame, m.
    pub centre: DVec3,
    /// Radius, m.
    pub radius: f64,
}

/// Settings of the clump fit.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ClumpOptions {
    /// Number of spheres (the study uses 6 to 14).
    pub sphere_count: usize,
    /// Sample grid cells across the tablet's largest dimension.
    pub grid_cells: usize,
}

impl Default for ClumpOptions {
    fn default() -> Self {
        ClumpOptions {
            sphere_count: 7,
            grid_cells: 40,
        }
    }
}

/// A fitted clump and how well it matches the true shape.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Clump {
    /// The spheres, in the tablet frame.
    pub spheres: Vec<ClumpSphere>,
    /// Volume of the union of the spheres, m^3.
    pub clump_volume_m3: f64,
    /// (clump volume - true volume) / true volume.
    pub volume_error: f64,
    /// Fraction of the true solid inside at least one sphere.
    pub coverage: f64,
}

/// Fits a clump of `options.sphere_count` spheres inside `mesh`.
pub fn fit_clump(mesh: &TabletMesh, options: ClumpOptions) -> Result<Clump, GeometryError> {
    if !(1..=64).contains(&options.sphere_count) {
        return Err(GeometryError::InvalidParameter {
            name: "spheres".into(),
            value: options.sphere_count as f64,
            allowed: "1 to 64 (the study uses 6 to 14)".into(),
        });
    }
    if !(8..=400).contains(&options.grid_cells) {
        return Err(GeometryError::InvalidParameter {
            name: "grid_cells".into(),
            value: options.grid_cells as f64,
            allowed: "8 to 400".into(),
        });
    }
    let grid = SolidGrid::sample(mesh, options.grid_cells);
    let candidates = grid.candidates(mesh);
    if candidates.len() < options.sphere_count {
        return Err(GeometryError::InvalidMesh {
            source_name: "clump fit".into(),
            reason: "the solid is too thin for the sample grid; raise grid_cells".into(),
        });
    }
    let cover = CoverSets::new(&grid.points, &candidates);
    let chosen = cover.choose(options.sphere_count);
    let mut spheres: Vec<ClumpSphere> = chosen.iter().map(|&c| candidates[c]).collect();
    refine_centres(&mut spheres, &grid.points, mesh, grid.spacing);
    Ok(assess(mesh, spheres, options.grid_cells))
}

/// Wraps given spheres (e.g. read from a LIGGGHTS template) with their volume
/// error and coverage against `mesh`.
pub fn assess(mesh: &TabletMesh, spheres: Vec<ClumpSphere>, grid_cells: usize) -> Clump {
    let fine = SolidGrid::sample(mesh, 2 * grid_cells.max(8));
    let true_volume = mesh.volume();
    let inside_any = |p: DVec3| {
        spheres
            .iter()
            .any(|s| p.distance_squared(s.centre) <= s.radius * s.radius)
    };
    let covered = fine.points.iter().filter(|p| inside_any(**p)).count();
    let coverage = covered as f64 / fine.points.len().max(1) as f64;
    let clump_volume_m3 = union_volume(&spheres, fine.spacing);
    Clump {
        volume_error: (clump_volume_m3 - true_volume) / true_volume,
        clump_volume_m3,
        coverage,
        spheres,
    }
}

/// Volume of a union of spheres by midpoint sampling on a grid of `spacing`.
pub fn union_volume(spheres: &[ClumpSphere], spacing: f64) -> f64 {
    let mut lo = DVec3::splat(f64::INFINITY);
    let mut hi = DVec3::splat(f64::NEG_INFINITY);
    for s in spheres {
        lo = lo.min(s.centre - DVec3::splat(s.radius));
        hi = hi.max(s.centre + DVec3::splat(s.radius));
    }
    if spheres.is_empty() {
        return 0.0;
    }
    let cells = ((hi - lo) / spacing).ceil().as_uvec3();
    let mut count = 0usize;
    for i in 0..cells.x {
        for j in 0..cells.y {
            for k in 0..cells.z {
                let p = lo + (DVec3::new(i as f64, j as f64, k as f64) + 0.5) * spacing;
                if spheres
                    .iter()
                    .any(|s| p.distance_squared(s.centre) <= s.radius * s.radius)
                {
                    count += 1;
                }
            }
        }
    }
    count as f64 * spacing.powi(3)
}

/// Pattern search off the candidate grid: each centre in turn is moved by
/// halving steps along the six axis directions (its radius re-fitted to the
/// surface) whenever that covers more sample points. Monotone and
/// deterministic.
fn refine_centres(spheres: &mut [ClumpSphere], points: &[DVec3], mesh: &TabletMesh, spacing: f64) {
    let triangles: Vec<[DVec3; 3]> = (0..mesh.triangle_count())
        .map(|t| mesh.corners(t))
        .collect();
    let covers = |s: &ClumpSphere, p: &DVec3| p.distance_squared(s.centre) <= s.radius * s.radius;
    let mut count: Vec<u32> = points
        .iter()
        .map(|p| spheres.iter().filter(|s| covers(s, p)).count() as u32)
        .collect();
    let directions = [
        DVec3::X,
        DVec3::NEG_X,
        DVec3::Y,
        DVec3::NEG_Y,
        DVec3::Z,
        DVec3::NEG_Z,
    ];
    let mut step = 0.5 * spacing;
    while step > spacing / 16.0 {
        for i in 0..spheres.len() {
            let current = spheres[i];
            let own = |s: &ClumpSphere, count: &[u32]| {
                points
                    .iter()
                    .zip(count)
                    .filter(|(p, c)| covers(s, p) && **c <= u32::from(covers(&current, p)))
                    .count()
            };
            let base = own(&current, &count);
            let mut best = (current, base);
            for d in directions {
                let centre = current.centre + d * step;
                let radius = distance_to_triangles(centre, &triangles);
                let trial = ClumpSphere { centre, radius };
                if radius <= 0.0 || !inside_parity(centre, &triangles) {
                    continue;
                }
                let gain = own(&trial, &count);
                if gain > best.1 {
                    best = (trial, gain);
                }
            }
            if best.1 > base {
                for (p, c) in points.iter().zip(count.iter_mut()) {
                    *c = *c - u32::from(covers(&current, p)) + u32::from(covers(&best.0, p));
                }
                spheres[i] = best.0;
            }
        }
        step *= 0.5;
    }
}

/// Whether `p` is inside the closed triangle set, by the parity of crossings
/// of a ray along +x.
fn inside_parity(p: DVec3, triangles: &[[DVec3; 3]]) -> bool {
    let hits = triangles
        .iter()
        .filter(|t| {
            let ys = t.map(|v| v.y);
            let zs = t.map(|v| v.z);
            line_hit_x(**t, ys, zs, p.y, p.z).is_some_and(|x| x > p.x)
        })
        .count();
    hits % 2 == 1
}

/// Points of a regular grid that lie inside a closed mesh.
struct SolidGrid {
    points: Vec<DVec3>,
    /// Index (i, j, k) of each point on the grid.
    cells: Vec<[u32; 3]>,
    spacing: f64,
}

impl SolidGrid {
    /// Samples cell centres inside `mesh` by parity along x-parallel lines.
    fn sample(mesh: &TabletMesh, cells_across: usize) -> Self {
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

    /// Candidate spheres: points on every second grid line, each with the
    /// radius of the largest sphere about it that stays inside the mesh.
    fn candidates(&self, mesh: &TabletMesh) -> Vec<ClumpSphere> {
        let triangles: Vec<[DVec3; 3]> = (0..mesh.triangle_count())
            .map(|t| mesh.corners(t))
            .collect();
        self.points
            .iter()
            .zip(&self.cells)
            .filter(|(_, c)| c.iter().all(|i| i % 2 == 0))
            .map(|(p, _)| ClumpSphere {
                centre: *p,
                radius: distance_to_triangles(*p, &triangles),
            })
            .collect()
    }
}

fn collect_crossings(
    tri: [DVec3; 3],
    origin: DVec3,
    spacing: f64,
    count: glam::UVec3,
    out: &mut [Vec<f64>],
) {
    let to_grid = |v: f64, o: f64| (v - o) / spacing;
    let ys = tri.map(|v| to_grid(v.y, origin.y));
    let zs = tri.map(|v| to_grid(v.z, origin.z));
    let j0 = ys
        .iter()
        .cloned()
        .fold(f64::INFINITY, f64::min)
        .ceil()
        .max(0.0) as u32;
    let j1 = ys.iter().cloned().fold(f64::NEG_INFINITY, f64::max).floor();
    let k0 = zs
        .iter()
        .cloned()
        .fold(f64::INFINITY, f64::min)
        .ceil()
        .max(0.0) as u32;
    let k1 = zs.iter().cloned().fold(f64::NEG_INFINITY, f64::max).floor();
    if j1 < 0.0 || k1 < 0.0 {
        return;
    }
    for k in k0..=(k1 as u32).min(count.z - 1) {
        for j in j0..=(j1 as u32).min(count.y - 1) {
            if let Some(x) = line_hit_x(tri, ys, zs, j as f64, k as f64) {
                out[(k * count.y + j) as usize].push(x);
            }
        }
    }
}

/// Where the x-parallel line through grid (y, z) = (`y`, `z`) crosses the
/// triangle, if it does (barycentric test in the y-z projection).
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

/// Distance from `p` to the nearest of `triangles`.
pub fn distance_to_triangles(p: DVec3, triangles: &[[DVec3; 3]]) -> f64 {
    triangles
        .iter()
        .map(|t| p.distance_squared(closest_point_on_triangle(p, *t)))
        .fold(f64::INFINITY, f64::min)
        .sqrt()
}

/// The point of triangle `[a, b, c]` closest to `p` (Voronoi-region method).
pub fn closest_point_on_triangle(p: DVec3, [a, b, c]: [DVec3; 3]) -> DVec3 {
    let (ab, ac, ap) = (b - a, c - a, p - a);
    let (d1, d2) = (ab.dot(ap), ac.dot(ap));
    if d1 <= 0.0 && d2 <= 0.0 {
        return a;
    }
    let bp = p - b;
    let (d3, d4) = (ab.dot(bp), ac.dot(bp));
    if d3 >= 0.0 && d4 <= d3 {
        return b;
    }
    let vc = d1 * d4 - d3 * d2;
    if vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0 {
        return a + ab * (d1 / (d1 - d3));
    }
    let cp = p - c;
    let (d5, d6) = (ab.dot(cp), ac.dot(cp));
    if d6 >= 0.0 && d5 <= d6 {
        return c;
    }
    let vb = d5 * d2 - d1 * d6;
    if vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0 {
        return a + ac * (d2 / (d2 - d6));
    }
    let va = d3 * d6 - d5 * d4;
    if va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0 {
        return b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
    }
    let denom = 1.0 / (va + vb + vc);
    a + ab * (vb * denom) + ac * (vc * denom)
}

/// For each candidate sphere, the set of sample points it covers, as bits.
struct CoverSets {
    words: usize,
    bits: Vec<u64>,
}

impl CoverSets {
    fn new(points: &[DVec3], candidates: &[ClumpSphere]) -> Self {
        let words = points.len().div_ceil(64);
        let mut bits = vec![0u64; words * candidates.len()];
        for (c, sphere) in candidates.iter().enumerate() {
            let r2 = sphere.radius * sphere.radius;
            for (i, p) in points.iter().enumerate() {
                if p.distance_squared(sphere.centre) <= r2 {
                    bits[c * words + i / 64] |= 1 << (i % 64);
                }
            }
        }
        CoverSets { words, bits }
    }

    fn set(&self, c: usize) -> &[u64] {
        &self.bits[c * self.words..(c + 1) * self.words]
    }

    fn candidate_count(&self) -> usize {
        self.bits.len() / self.words.max(1)
    }

    /// The candidate adding most to `covered` (lowest index on ties).
    fn best_addition(&self, covered: &[u64]) -> (usize, u32) {
        (0..self.candidate_count())
            .map(|c| {
                let gain = self
                    .set(c)
                    .iter()
                    .zip(covered)
                    .map(|(s, k)| (s & !k).count_ones())
                    .sum();
                (c, gain)
            })
            .fold(
                (0, 0),
                |best, next| if next.1 > best.1 { next } else { best },
            )
    }

    fn union_of(&self, chosen: &[usize]) -> Vec<u64> {
        let mut covered = vec![0u64; self.words];
        for &c in chosen {
            for (k, s) in covered.iter_mut().zip(self.set(c)) {
                *k |= s;
            }
        }
        covered
    }

    fn choose(&self, count: usize) -> Vec<usize> {
        let mut chosen = Vec::with_capacity(count);
        for _ in 0..count {
            let (best, _) = self.best_addition(&self.union_of(&chosen));
            chosen.push(best);
        }
        for _pass in 0..20 {
            let mut improved = false;
            for slot in 0..count {
                let others: Vec<usize> = chosen
                    .iter()
                    .enumerate()
                    .filter(|(i, _)| *i != slot)
                    .map(|(_, c)| *c)
                    .collect();
                let base = self.union_of(&others);
                let current_gain: u32 = self
                    .set(chosen[slot])
                    .iter()
                    .zip(&base)
                    .map(|(s, k)| (s & !k).count_ones())
                    .sum();
                let (best, gain) = self.best_addition(&base);
                if gain > current_gain {
                    chosen[slot] = best;
                    improved = true;
                }
            }
            if !improved {
                break;
            }
        }
        chosen
    }
}

/// Writes spheres as LIGGGHTS `particletemplate/multisphere` lines
/// `x y z r` in metres, after a `#` comment line.
pub fn write_template(spheres: &[ClumpSphere], comment: &str) -> String {
    let mut out = format!("# {comment}\n");
    for s in spheres {
        out.push_str(&format!(
            "{:.9e} {:.9e} {:.9e} {:.9e}\n",
            s.centre.x, s.centre.y, s.centre.z, s.radius
        ));
    }
    out
}

/// Reads `x y z r` lines (metres; `#` comments and blank lines skipped), the
/// format LIGGGHTS' `particletemplate/multisphere` reads. `source` names the
/// file in errors.
pub fn read_template(text: &str, source: &str) -> Result<Vec<ClumpSphere>, GeometryError> {
    let mut spheres = Vec::new();
    for (index, raw) in text.lines().enumerate() {
        let line = raw.split('#').next().unwrap_or("").trim();
        if line.is_empty() {
            continue;
        }
        let parse_error = |reason: &str| GeometryError::Parse {
            source_name: source.to_string(),
            line: index + 1,
            reason: reason.to_string(),
        };
        let values: Vec<f64> = line
            .split_whitespace()
            .map(str::parse::<f64>)
            .collect::<Result<_, _>>()
            .map_err(|_| parse_error("expected four numbers `x y z r` in metres"))?;
        if values.len() != 4 {
            return Err(parse_error("expected four numbers `x y z r` in metres"));
        }
        if values[3] <= 0.0 || values.iter().any(|v| !v.is_finite()) {
            return Err(parse_error(
                "the radius must be positive and every value finite",
            ));
        }
        spheres.push(ClumpSphere {
            centre: DVec3::new(values[0], values[1], values[2]),
            radius: values[3],
        });
    }
    if spheres.is_empty() {
        return Err(GeometryError::Parse {
            source_name: source.to_string(),
            line: 0,
            reason: "no spheres found".into(),
        });
    }
    Ok(spheres)
}
