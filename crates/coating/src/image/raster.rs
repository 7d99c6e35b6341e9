//! A depth-tested triangle rasteriser into an ID buffer (Section 3.2).
//!
//! Vertices are snapped to a fixed-point grid of 1/256 pixel, so that the
//! edge functions are exact integers: a pixel centre on an edge shared by two
//! triangles is claimed by exactly one of them (the top-left rule: with y up
//! and counter-clockwise triangles, an edge owns its pixels when it runs
//! downwards, or horizontally towards -x). Each pixel keeps the ID of the
//! nearest triangle (the depth test); a `u32` ID per pixel is the exact
//! equivalent of the study's colour code (Eqs. 14-17).

use crate::spray::zone::SUBPIXEL;

/// The ID of a pixel that no triangle covers.
pub const NO_ID: u32 = u32::MAX;

/// Coordinates beyond this (fixed-point units) are not rasterised, which
/// keeps every edge-function product inside `i64`.
const MAX_FIXED: i64 = 1 << 30;

/// The ID buffer with its depth buffer. The depth is held as a "nearness"
/// key: larger is nearer to the nozzle.
#[derive(Debug, Clone)]
pub struct IdBuffer {
    /// Pixels along x.
    pub width: u32,
    /// Pixels along y (row 0 at the lowest y).
    pub height: u32,
    /// The triangle ID of each pixel, row-major, [`NO_ID`] for background.
    pub ids: Vec<u32>,
    /// The nearness key of each pixel's triangle.
    pub nearness: Vec<f64>,
    /// Whether a front face covering the pixel was clipped by the near plane
    /// (a tablet reaching past the nozzle plane: the pixel then shows what
    /// lies behind that tablet's clipped part).
    pub clipped: Vec<bool>,
}

/// The edge function of the directed edge `a -> b` at `p`: twice the signed
/// area of (a, b, p), positive when p lies to the left.
pub fn edge_function(a: [i64; 2], b: [i64; 2], p: [i64; 2]) -> i64 {
    (b[0] - a[0]) * (p[1] - a[1]) - (b[1] - a[1]) * (p[0] - a[0])
}

/// Whether the edge `a -> b` of a counter-clockwise triangle (y up) is a top
/// or left edge, and so owns pixel centres lying exactly on it.
pub fn is_top_left(a: [i64; 2], b: [i64; 2]) -> bool {
    let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
    dy < 0 || (dy == 0 && dx < 0)
}

/// One vertex ready for rasterising: fixed-point position and nearness key.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RasterVertex {
    /// Fixed-point pixel coordinates (see [`crate::spray::zone::ZoneGrid::to_fixed`]).
    pub fixed: [i64; 2],
    /// Nearness key (larger is nearer), interpolated linearly on screen.
    pub nearness: f64,
}

impl IdBuffer {
    /// An empty buffer of `width` x `height` pixels.
    pub fn new(width: u32, height: u32) -> Self {
        let count = width as usize * height as usize;
        IdBuffer {
            width,
            height,
            ids: vec![NO_ID; count],
            nearness: vec![f64::NEG_INFINITY; count],
            clipped: vec![false; count],
        }
    }

    /// Resets every pixel to the background.
    pub fn clear(&mut self) {
        self.ids.fill(NO_ID);
        self.nearness.fill(f64::NEG_INFINITY);
        self.clipped.fill(false);
    }

    /// The ID at pixel (`column`, `row`).
    pub fn id_at(&self, column: u32, row: u32) -> u32 {
        self.ids[row as usize * self.width as usize + column as usize]
    }

    /// Draws triangle `id` if it is counter-clockwise on screen (back faces
    /// and edge-on triangles are skipped), keeping at each covered pixel
    /// centre the nearest triangle. With `max_nearness`, pixels whose
    /// interpolated key exceeds it are clipped (the near plane) and marked in
    /// [`IdBuffer::clipped`].
    pub fn fill_triangle(&mut self, vertices: [RasterVertex; 3], id: u32, max_nearness: f64) {
        let [p0, p1, p2] = vertices.map(|v| v.fixed);
        if [p0, p1, p2]
            .iter()
            .any(|p| p[0].abs() > MAX_FIXED || p[1].abs() > MAX_FIXED)
        {
            return;
        }
        let area = edge_function(p0, p1, p2);
        if area <= 0 {
            return;
        }
        let Some((columns, rows)) = self.pixel_box([p0, p1, p2]) else {
            return;
        };
        let edges = [(p1, p2), (p2, p0), (p0, p1)];
        let bias = edges.map(|(a, b)| if is_top_left(a, b) { 0 } else { -1 });
        let steps = edges.map(|(a, b)| -(b[1] - a[1]) * SUBPIXEL);
        let keys = vertices.map(|v| v.nearness);
        let inverse_area = 1.0 / area as f64;
        for row in rows.0..=rows.1 {
            let centre = [
                columns.0 as i64 * SUBPIXEL + SUBPIXEL / 2,
                row as i64 * SUBPIXEL + SUBPIXEL / 2,
            ];
            let mut weights = edges.map(|(a, b)| edge_function(a, b, centre));
            let row_start = row as usize * self.width as usize;
            for column in columns.0..=columns.1 {
                if (0..3).all(|k| weights[k] + bias[k] >= 0) {
                    let key = (weights[0] as f64 * keys[0]
                        + weights[1] as f64 * keys[1]
                        + weights[2] as f64 * keys[2])
                        * inverse_area;
                    let index = row_start + column as usize;
                    if key > max_nearness {
                        self.clipped[index] = true;
                    } else if key > self.nearness[index] {
                        self.nearness[index] = key;
                        self.ids[index] = id;
                    }
                }
                for k in 0..3 {
                    weights[k] += steps[k];
                }
            }
        }
    }

    /// The inclusive ranges of columns and rows whose centres lie in the
    /// triangle's bounding box, clipped to the buffer.
    fn pixel_box(&self, points: [[i64; 2]; 3]) -> Option<((u32, u32), (u32, u32))> {
        let range = |axis: usize, limit: u32| {
            let low = points.iter().map(|p| p[axis]).min().unwrap_or(0);
            let high = points.iter().map(|p| p[axis]).max().unwrap_or(-1);
            let first = (low - SUBPIXEL / 2 + SUBPIXEL - 1)
                .div_euclid(SUBPIXEL)
                .max(0);
            let last = (high - SUBPIXEL / 2)
                .div_euclid(SUBPIXEL)
                .min(limit as i64 - 1);
            (first <= last).then_some((first as u32, last as u32))
        };
        Some((range(0, self.width)?, range(1, self.height)?))
    }
}
