//! The image method (Section 3.2): render every tablet triangle into an ID
//! buffer seen along the spray, with a depth test, and count the pixels of
//! the elliptic zone that each triangle holds (the n_ij of Eq. 18).

pub mod colour;
pub mod id_png;
pub mod occlusion;
pub mod raster;

use std::time::Instant;

use glam::DVec3;
use pancoat_geometry::Pose;

use crate::image::occlusion::{PixelRect, TileMap};
use crate::image::raster::{IdBuffer, RasterVertex, NO_ID};
use crate::scene::Scene;
use crate::spray::view::View;
use crate::spray::zone::ZoneGrid;

/// The pixels of one frame's zone that fell on tablets.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct PixelCounts {
    /// (global triangle ID, pixels in the zone), sorted by ID.
    pub per_triangle: Vec<(u32, u32)>,
    /// The spray pattern's weight of each triangle's pixels, in the order
    /// of `per_triangle` (the pixel count itself for a uniform pattern).
    pub per_triangle_weight: Vec<f64>,
    /// Pixels of the zone that hit no tablet.
    pub missed: u64,
    /// Their weight (`missed` for a uniform pattern).
    pub missed_weight: f64,
    /// Pixels of the zone where a tablet reaching past the nozzle plane was
    /// clipped (the pixel shows what lies behind it).
    pub behind_nozzle_plane: u64,
}

/// Seconds spent in each phase of rendering, summed over frames.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct RenderTiming {
    /// Choosing the tablets to draw: the bounding-sphere test against the
    /// image, the depth sort and the occlusion tiles, s.
    pub culling_s: f64,
    /// Vertices to the image plane, s.
    pub transform_s: f64,
    /// Triangles into the ID buffer with the depth test, s.
    pub raster_s: f64,
}

impl RenderTiming {
    /// The sum of two timings.
    pub fn plus(self, other: RenderTiming) -> RenderTiming {
        RenderTiming {
            culling_s: self.culling_s + other.culling_s,
            transform_s: self.transform_s + other.transform_s,
            raster_s: self.raster_s + other.raster_s,
        }
    }
}

/// Renders the tablets of one frame into `buffer` (cleared first). Tablets
/// whose bounding sphere cannot reach the image are culled, the rest are
/// drawn nearest first and skipped when everything they could cover is
/// already nearer ([`crate::image::occlusion`]); within a tablet, back faces are
/// skipped (the mesh is closed, so they are hidden).
pub fn render_frame(
    buffer: &mut IdBuffer,
    grid: &ZoneGrid,
    view: &View,
    scene: &Scene,
    poses: &[Pose],
) {
    render_frame_timed(
        buffer,
        grid,
        view,
        scene,
        poses,
        &mut RenderTiming::default(),
    );
}

/// As [`render_frame`], adding the time of each phase to `timing`.
pub fn render_frame_timed(
    buffer: &mut IdBuffer,
    grid: &ZoneGrid,
    view: &View,
    scene: &Scene,
    poses: &[Pose],
    timing: &mut RenderTiming,
) {
    render(buffer, grid, view, scene, poses, true, timing);
}

/// As [`render_frame`] but drawing every tablet that may reach the image,
/// hidden or not: the reference the occlusion culling must reproduce.
pub fn render_frame_without_occlusion(
    buffer: &mut IdBuffer,
    grid: &ZoneGrid,
    view: &View,
    scene: &Scene,
    poses: &[Pose],
) {
    render(
        buffer,
        grid,
        view,
        scene,
        poses,
        false,
        &mut RenderTiming::default(),
    );
}

fn render(
    buffer: &mut IdBuffer,
    grid: &ZoneGrid,
    view: &View,
    scene: &Scene,
    poses: &[Pose],
    occlusion: bool,
    timing: &mut RenderTiming,
) {
    let mut clock = Instant::now();
    let mut lap = |phase: &mut f64| {
        let now = Instant::now();
        *phase += (now - clock).as_secs_f64();
        clock = now;
    };
    buffer.clear();
    let mut order: Vec<(f64, usize)> = poses
        .iter()
        .enumerate()
        .filter(|(tablet, pose)| {
            let radius = scene.shape_of(*tablet).bounding_radius_m;
            view.sphere_may_reach(
                pose.position,
                radius,
                grid.semi_major_m,
                grid.half_height_m(),
            )
        })
        .map(|(tablet, pose)| {
            (
                (pose.position - view.geometry().nozzle_m).dot(view.geometry().direction),
                tablet,
            )
        })
        .collect();
    order.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
    let mut tiles = TileMap::new(buffer.width, buffer.height);
    let mut corners: Vec<Option<RasterVertex>> = Vec::new();
    for (_, tablet) in order {
        let pose = &poses[tablet];
        let shape = scene.shape_of(tablet);
        let bounds = sphere_bounds(view, grid, pose.position, shape.bounding_radius_m);
        if let Some((rect, nearest)) = bounds {
            if occlusion && tiles.hidden(rect, nearest) {
                continue;
            }
        }
        lap(&mut timing.culling_s);
        let orientation = pose.orientation.normalize();
        corners.clear();
        corners.extend(shape.mesh.vertices.iter().map(|&local| {
            let world: DVec3 = pose.position + orientation * local;
            view.project(world).map(|p| RasterVertex {
                fixed: grid.to_fixed(p.x_m, p.y_m),
                nearness: p.nearness,
            })
        }));
        lap(&mut timing.transform_s);
        for (triangle, indices) in shape.mesh.triangles.iter().enumerate() {
            let [a, b, c] = indices.map(|i| corners[i as usize]);
            if let (Some(a), Some(b), Some(c)) = (a, b, c) {
                buffer.fill_triangle(
                    [a, b, c],
                    scene.global_id(tablet, triangle),
                    view.max_nearness(),
                );
            }
        }
        lap(&mut timing.raster_s);
        let rect = bounds.map_or(full_rect(buffer), |(rect, _)| rect);
        tiles.update(buffer, rect);
    }
    lap(&mut timing.culling_s);
}

/// The whole buffer as a pixel rectangle.
fn full_rect(buffer: &IdBuffer) -> PixelRect {
    PixelRect {
        columns: (0, buffer.width - 1),
        rows: (0, buffer.height - 1),
    }
}

/// The pixels a sphere's image may cover and its largest nearness, or
/// `None` when unbounded (a sphere across the perspective nozzle plane).
fn sphere_bounds(
    view: &View,
    grid: &ZoneGrid,
    centre: DVec3,
    radius: f64,
) -> Option<(PixelRect, f64)> {
    let (x, y, spread) = view.sphere_disk(centre, radius)?;
    let g = view.geometry();
    let depth = (centre - g.nozzle_m).dot(g.direction);
    let nearest = match view {
        View::Orthographic(_) => -(depth - radius),
        View::Perspective(..) => 1.0 / (depth - radius),
    };
    let to_pixel = |value: f64, offset: f64, count: u32| -> u32 {
        ((value + offset) / grid.pixel_m)
            .floor()
            .clamp(0.0, (count - 1) as f64) as u32
    };
    let (a, h) = (grid.semi_major_m, grid.half_height_m());
    let rect = PixelRect {
        columns: (
            to_pixel(x - spread, a, grid.width),
            to_pixel(x + spread, a, grid.width),
        ),
        rows: (
            to_pixel(y - spread, h, grid.height),
            to_pixel(y + spread, h, grid.height),
        ),
    };
    Some((rect, nearest))
}

/// Counts the zone's pixels per triangle ID and, with `weights` (one per
/// pixel, row by row: a spray pattern, see [`ZoneGrid::gaussian_weights`]),
/// sums their weights too. `scratch` is reused for the (ID, pixel) pairs of
/// the zone's covered pixels, sorted by ID with a stable sort, so that each
/// ID's weights are summed in raster order; the memory is the zone's, not
/// one counter per triangle of the scene (2e9 at a production pan's 1e6
/// tablets).
pub fn count_zone_pixels(
    buffer: &IdBuffer,
    grid: &ZoneGrid,
    scratch: &mut Vec<(u32, u32)>,
    weights: Option<&[f64]>,
) -> PixelCounts {
    scratch.clear();
    let (mut missed, mut behind_nozzle_plane) = (0u64, 0u64);
    let mut missed_weight = 0.0;
    for row in 0..grid.height {
        let (first, end) = grid.row_span(row);
        let row_start = row as usize * buffer.width as usize;
        for column in first..end {
            let pixel = row_start + column as usize;
            behind_nozzle_plane += buffer.clipped[pixel] as u64;
            let id = buffer.id_at(column, row);
            if id == NO_ID {
                missed += 1;
                missed_weight += weights.map_or(0.0, |p| p[pixel]);
                continue;
            }
            scratch.push((id, pixel as u32));
        }
    }
    scratch.sort_by_key(|&(id, _)| id);
    let mut per_triangle = Vec::new();
    let mut per_triangle_weight = Vec::new();
    for run in scratch.chunk_by(|a, b| a.0 == b.0) {
        let count = run.len() as u32;
        per_triangle.push((run[0].0, count));
        per_triangle_weight.push(match weights {
            Some(pattern) => run
                .iter()
                .fold(0.0, |sum, &(_, pixel)| sum + pattern[pixel as usize]),
            None => count as f64,
        });
    }
    PixelCounts {
        per_triangle,
        per_triangle_weight,
        missed,
        missed_weight: if weights.is_some() {
            missed_weight
        } else {
            missed as f64
        },
        behind_nozzle_plane,
    }
}
