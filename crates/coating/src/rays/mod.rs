//! The ray sampler (Section 3.3): random rays of the elliptic cylinder
//! (parallel to the spray, through random points of the zone) and of the
//! elliptic cone (from the nozzle through random points of the zone placed
//! on the bed), each traced to the first triangle it meets.
//!
//! Each shape's triangles sit in one [`crate::scene::bvh::Bvh`] in the tablet frame;
//! a ray is moved into a tablet's frame by the inverse pose. A per-frame grid
//! over the zone lists the tablets whose bounding-sphere image covers each
//! cell, so a ray only visits its cell's tablets.

pub mod bed;

use glam::DVec3;
use pancoat_geometry::Pose;
use rayon::prelude::*;

use crate::rng::SplitMix64;
use crate::scene::Scene;
use crate::spray::view::View;

pub use crate::spray::setup::RayKind;

/// The first thing a ray met.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TabletHit {
    /// Tablet index.
    pub tablet: u32,
    /// Triangle index within the tablet's shape.
    pub triangle: u32,
    /// Distance from the ray's origin, m.
    pub distance_m: f64,
}

/// A ray: origin and unit direction.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ray {
    /// Origin, m.
    pub origin: DVec3,
    /// Unit direction.
    pub direction: DVec3,
}

/// The ray of `view` through zone point (`x`, `y`) (m): for the orthographic
/// view, parallel to the spray from the nozzle plane; for the perspective
/// view, from the nozzle through the point on the bed.
pub fn zone_ray(view: &View, x: f64, y: f64) -> Ray {
    let g = view.geometry();
    let offset = x * g.major_axis + y * g.minor_axis;
    match view {
        View::Orthographic(_) => Ray {
            origin: g.nozzle_m + offset,
            direction: g.direction,
        },
        View::Perspective(_, distance) => Ray {
            origin: g.nozzle_m,
            direction: (offset + *distance * g.direction).normalize(),
        },
    }
}

/// `count` uniformly random points of the ellipse with semi-axes `a`, `b`.
pub fn random_zone_points(rng: &mut SplitMix64, count: usize, a: f64, b: f64) -> Vec<(f64, f64)> {
    (0..count).map(|_| rng.point_in_ellipse(a, b)).collect()
}

/// Whether the ray meets the sphere (centre, radius) ahead of its origin.
fn ray_meets_sphere(ray: &Ray, centre: DVec3, radius: f64) -> bool {
    let to_centre = centre - ray.origin;
    let along = to_centre.dot(ray.direction);
    let miss_squared = to_centre.length_squared() - along * along;
    miss_squared <= radius * radius && along + radius > 0.0
}

/// The first triangle of tablet `tablet` that `ray` meets before `limit`.
fn hit_tablet(
    scene: &Scene,
    pose: &Pose,
    tablet: usize,
    ray: &Ray,
    limit: f64,
) -> Option<TabletHit> {
    let shape = scene.shape_of(tablet);
    if !ray_meets_sphere(ray, pose.position, shape.bounding_radius_m) {
        return None;
    }
    let inverse = pose.orientation.normalize().inverse();
    let origin = inverse * (ray.origin - pose.position);
    let direction = inverse * ray.direction;
    shape
        .bvh
        .first_hit(origin, direction, limit)
        .map(|hit| TabletHit {
            tablet: tablet as u32,
            triangle: hit.triangle,
            distance_m: hit.distance_m,
        })
}

/// The nearest hit of `ray` among `candidates`; with `lower_bounds` (the
/// least distance at which each tablet can be met, candidates sorted by
/// it), the search stops once no later candidate can be nearer.
fn nearest_hit(
    scene: &Scene,
    poses: &[Pose],
    candidates: &[u32],
    ray: &Ray,
    lower_bounds: Option<&[f64]>,
) -> Option<TabletHit> {
    let mut best: Option<TabletHit> = None;
    for &tablet in candidates {
        let limit = best.map_or(f64::INFINITY, |b| b.distance_m);
        if lower_bounds.is_some_and(|bounds| bounds[tablet as usize] > limit) {
            break;
        }
        if let Some(hit) = hit_tablet(scene, &poses[tablet as usize], tablet as usize, ray, limit) {
            best = Some(hit);
        }
    }
    best
}

/// The first tablet hit by `ray`, testing every tablet (for single rays,
/// such as the spray axis).
pub fn first_hit_any(scene: &Scene, poses: &[Pose], ray: &Ray) -> Option<TabletHit> {
    let all: Vec<u32> = (0..poses.len() as u32).collect();
    nearest_hit(scene, poses, &all, ray, None)
}

/// The per-frame culling grid: for each cell of the zone's bounding box,
/// the tablets whose bounding-sphere image may cover it.
#[derive(Debug, Clone)]
pub struct TabletGrid {
    half_x: f64,
    half_y: f64,
    cell_m: f64,
    columns: usize,
    rows: usize,
    starts: Vec<u32>,
    tablets: Vec<u32>,
    everywhere: Vec<u32>,
    /// Per tablet, the least distance from a ray's origin at which it can
    /// be met (its centre's distance along the spray, or from the nozzle,
    /// less its bounding radius); each cell's list is sorted by it.
    lower_bounds_m: Vec<f64>,
}

impl TabletGrid {
    /// The grid over |x| <= `half_x`, |y| <= `half_y` for `view` and the frame's poses.
    pub fn build(view: &View, scene: &Scene, poses: &[Pose], half_x: f64, half_y: f64) -> Self {
        let mut disks = Vec::new();
        let mut everywhere = Vec::new();
        let g = view.geometry();
        let lower_bounds_m: Vec<f64> = poses
            .iter()
            .enumerate()
            .map(|(tablet, pose)| {
                let offset = pose.position - g.nozzle_m;
                let reach = match view {
                    View::Orthographic(_) => offset.dot(g.direction),
                    View::Perspective(..) => offset.length(),
                };
                reach - scene.shape_of(tablet).bounding_radius_m
            })
            .collect();
        for (tablet, pose) in poses.iter().enumerate() {
            let radius = scene.shape_of(tablet).bounding_radius_m;
            if !view.sphere_may_reach(pose.position, radius, half_x, half_y) {
                continue;
            }
            match view.sphere_disk(pose.position, radius) {
                Some(disk) => disks.push((tablet as u32, disk)),
                None => everywhere.push(tablet as u32),
            }
        }
        let largest = disks.iter().map(|(_, d)| d.2).fold(0.0, f64::max);
        let cell_m = (2.0 * largest).max(2.0 * half_x / 512.0).max(1e-9);
        let columns = ((2.0 * half_x / cell_m).ceil() as usize).clamp(1, 4096);
        let rows = ((2.0 * half_y / cell_m).ceil() as usize).clamp(1, 4096);
        let mut grid = TabletGrid {
            half_x,
            half_y,
            cell_m,
            columns,
            rows,
            starts: vec![0; columns * rows + 1],
            tablets: Vec::new(),
            everywhere,
            lower_bounds_m,
        };
        disks.sort_by(|a, b| {
            grid.lower_bounds_m[a.0 as usize]
                .total_cmp(&grid.lower_bounds_m[b.0 as usize])
                .then(a.0.cmp(&b.0))
        });
        grid.fill(&disks);
        grid
    }

    fn cell_range(&self, low: f64, high: f64, half: f64, count: usize) -> (usize, usize) {
        let to_cell =
            |v: f64| (((v + half) / self.cell_m).floor().max(0.0) as usize).min(count - 1);
        (to_cell(low), to_cell(high))
    }

    fn cells_of(&self, (x, y, r): (f64, f64, f64)) -> impl Iterator<Item = usize> + '_ {
        let (c0, c1) = self.cell_range(x - r, x + r, self.half_x, self.columns);
        let (r0, r1) = self.cell_range(y - r, y + r, self.half_y, self.rows);
        (r0..=r1).flat_map(move |row| (c0..=c1).map(move |column| row * self.columns + column))
    }

    fn fill(&mut self, disks: &[(u32, (f64, f64, f64))]) {
        let mut counts = vec![0u32; self.columns * self.rows];
        for (_, disk) in disks {
            for cell in self.cells_of(*disk) {
                counts[cell] += 1;
            }
        }
        for (cell, count) in counts.iter().enumerate() {
            self.starts[cell + 1] = self.starts[cell] + count;
        }
        let mut cursor: Vec<u32> = self.starts[..counts.len()].to_vec();
        self.tablets = vec![0; self.starts[counts.len()] as usize];
        for &(tablet, disk) in disks {
            let cells: Vec<usize> = self.cells_of(disk).collect();
            for cell in cells {
                self.tablets[cursor[cell] as usize] = tablet;
                cursor[cell] += 1;
            }
        }
    }

    /// The least distance at which each tablet can be met.
    pub fn lower_bounds(&self) -> &[f64] {
        &self.lower_bounds_m
    }

    /// The tablets that may cover image point (`x`, `y`) (sorted by their
    /// lower bound) plus those that straddle the nozzle plane (listed
    /// separately, they may cover any point).
    pub fn candidates(&self, x: f64, y: f64) -> (&[u32], &[u32]) {
        let (column, _) = self.cell_range(x, x, self.half_x, self.columns);
        let (row, _) = self.cell_range(y, y, self.half_y, self.rows);
        let cell = row * self.columns + column;
        let range = self.starts[cell] as usize..self.starts[cell + 1] as usize;
        (&self.tablets[range], &self.everywhere)
    }
}

/// Traces the rays of `view` through `points` (zone coordinates, m) and
/// returns the first tablet triangle each meets, in order. Rays run in
/// parallel; each result depends on its ray alone, so the output does not
/// depend on the thread count.
pub fn trace_zone_rays(
    view: &View,
    scene: &Scene,
    poses: &[Pose],
    points: &[(f64, f64)],
) -> Vec<Option<TabletHit>> {
    let g = view.geometry();
    let grid = TabletGrid::build(view, scene, poses, g.semi_major_m, g.semi_minor_m);
    points
        .par_iter()
        .with_min_len(256)
        .map(|&(x, y)| {
            let ray = zone_ray(view, x, y);
            let (cell, everywhere) = grid.candidates(x, y);
            let near = nearest_hit(scene, poses, cell, &ray, Some(grid.lower_bounds()));
            let far = nearest_hit(scene, poses, everywhere, &ray, None);
            match (near, far) {
                (Some(a), Some(b)) => Some(if b.distance_m < a.distance_m { b } else { a }),
                (a, b) => a.or(b),
            }
        })
        .collect()
}
