//! Tablet-level occlusion culling for the image method: tablets are drawn
//! nearest first, and a coarse map keeps, per tile of pixels, the farthest
//! depth drawn in it (or "open" while any pixel is uncovered). A tablet whose
//! nearest possible point is farther than everything already drawn in every
//! tile it may cover cannot win a single depth test, so it is skipped. The
//! result is the same image as drawing everything.

use crate::image::raster::IdBuffer;

/// Pixels per tile side.
pub const TILE: u32 = 16;

/// Per tile, the smallest nearness (farthest depth) of its pixels, or
/// negative infinity while any of them is uncovered.
#[derive(Debug, Clone)]
pub struct TileMap {
    columns: u32,
    rows: u32,
    farthest: Vec<f64>,
}

/// An inclusive range of pixel columns and rows.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct PixelRect {
    /// First and last column.
    pub columns: (u32, u32),
    /// First and last row.
    pub rows: (u32, u32),
}

impl TileMap {
    /// An open map over a `width` x `height` image.
    pub fn new(width: u32, height: u32) -> Self {
        let columns = width.div_ceil(TILE);
        let rows = height.div_ceil(TILE);
        TileMap {
            columns,
            rows,
            farthest: vec![f64::NEG_INFINITY; (columns * rows) as usize],
        }
    }

    fn tiles(&self, rect: PixelRect) -> impl Iterator<Item = (u32, u32)> {
        let (c0, c1) = (rect.columns.0 / TILE, rect.columns.1 / TILE);
        let (r0, r1) = (rect.rows.0 / TILE, rect.rows.1 / TILE);
        (r0..=r1).flat_map(move |row| (c0..=c1).map(move |column| (column, row)))
    }

    /// Whether a body whose nearness never exceeds `nearest` is hidden in
    /// every tile of `rect`.
    pub fn hidden(&self, rect: PixelRect, nearest: f64) -> bool {
        self.tiles(rect)
            .all(|(column, row)| nearest < self.farthest[(row * self.columns + column) as usize])
    }

    /// Recomputes the tiles of `rect` from `buffer`.
    pub fn update(&mut self, buffer: &IdBuffer, rect: PixelRect) {
        let tiles: Vec<(u32, u32)> = self.tiles(rect).collect();
        for (column, row) in tiles {
            let mut farthest = f64::INFINITY;
            let rows = row * TILE..((row + 1) * TILE).min(buffer.height);
            for y in rows {
                let start = (y * buffer.width) as usize;
                let span = column * TILE..((column + 1) * TILE).min(buffer.width);
                for x in span {
                    farthest = farthest.min(buffer.nearness[start + x as usize]);
                }
            }
            self.farthest[(row * self.columns + column) as usize] = farthest;
        }
        debug_assert!(self.rows > 0);
    }
}
