//! ID images as PNG files in the study's colour code (Eqs. 14-17, Fig. 3):
//! written for inspection, read back by the tests.

use std::path::Path;

use crate::image::colour::{id_to_colour, BACKGROUND};
use crate::image::raster::{IdBuffer, NO_ID};
use crate::spray::zone::ZoneGrid;
use crate::CoatingError;

/// Writes the ID image as a PNG with the study's colour code (Eqs. 14-16,
/// white background), top row = largest y, as in Fig. 3, atomically. With `outline`,
/// the pixels on the zone's boundary are drawn black.
pub fn write_id_png(
    path: &Path,
    buffer: &IdBuffer,
    grid: &ZoneGrid,
    outline: bool,
) -> Result<(), CoatingError> {
    let png_error = |reason: String| CoatingError::Png {
        path: path.to_path_buf(),
        reason,
    };
    let mut rgb = Vec::with_capacity(buffer.ids.len() * 3);
    for row in (0..buffer.height).rev() {
        let (first, end) = grid.row_span(row);
        for column in 0..buffer.width {
            let id = buffer.id_at(column, row);
            let on_boundary = outline && (column == first || column + 1 == end) && first < end;
            let colour = if on_boundary {
                [0, 0, 0]
            } else if id == NO_ID {
                BACKGROUND
            } else {
                id_to_colour(id).ok_or_else(|| {
                    png_error(format!(
                        "triangle ID {id} exceeds the colour code's 255^3 - 1"
                    ))
                })?
            };
            rgb.extend_from_slice(&colour);
        }
    }
    let mut bytes = Vec::new();
    {
        let mut encoder = png::Encoder::new(&mut bytes, buffer.width, buffer.height);
        encoder.set_color(png::ColorType::Rgb);
        encoder.set_depth(png::BitDepth::Eight);
        let mut writer = encoder
            .write_header()
            .map_err(|e| png_error(e.to_string()))?;
        writer
            .write_image_data(&rgb)
            .map_err(|e| png_error(e.to_string()))?;
        writer.finish().map_err(|e| png_error(e.to_string()))?;
    }
    pancoat_geometry::io::write_atomically(path, &bytes).map_err(|e| png_error(e.to_string()))
}

/// Reads a PNG written by [`write_id_png`] back into (width, height, RGB bytes, top row first).
pub fn read_png_rgb(path: &Path) -> Result<(u32, u32, Vec<u8>), CoatingError> {
    let png_error = |reason: String| CoatingError::Png {
        path: path.to_path_buf(),
        reason,
    };
    let file = std::fs::File::open(path).map_err(|e| png_error(e.to_string()))?;
    let mut reader = png::Decoder::new(std::io::BufReader::new(file))
        .read_info()
        .map_err(|e| png_error(e.to_string()))?;
    let mut data = vec![0; reader.output_buffer_size()];
    let info = reader
        .next_frame(&mut data)
        .map_err(|e| png_error(e.to_string()))?;
    data.truncate(info.buffer_size());
    Ok((info.width, info.height, data))
}
