//! A small software renderer for the report's pictures: triangles seen
//! orthographically along a view direction, z-buffered, flat-shaded with a
//! per-triangle colour, written as PNG.

use anyhow::{Context, Result};
use base64::Engine;
use glam::DVec3;

/// One triangle to draw: world-frame corners and its base colour.
#[derive(Debug, Clone, Copy)]
pub struct ColouredTriangle {
    /// Corners, m.
    pub corners: [DVec3; 3],
    /// Base colour (sRGB).
    pub colour: [u8; 3],
}

/// An RGB image.
#[derive(Debug, Clone)]
pub struct Image {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// Row-major RGB bytes, top row first.
    pub rgb: Vec<u8>,
}

/// Orthographic camera looking along `view` with `up` towards the image top.
#[derive(Debug, Clone, Copy)]
pub struct Camera {
    /// Viewing direction (from the eye into the scene).
    pub view: DVec3,
    /// A direction that appears upward in the image.
    pub up: DVec3,
}

impl Camera {
    fn basis(&self) -> (DVec3, DVec3, DVec3) {
        let forward = self.view.normalize();
        let right = forward.cross(self.up).normalize();
        let up = right.cross(forward);
        (right, up, forward)
    }
}

/// Renders `triangles` into a `width`-pixel-wide image whose height follows
/// the scene's aspect ratio; the scene is fitted with a small margin.
pub fn render(triangles: &[ColouredTriangle], camera: Camera, width: u32) -> Image {
    let (right, up, forward) = camera.basis();
    let project = |p: DVec3| DVec3::new(p.dot(right), p.dot(up), p.dot(forward));
    let projected: Vec<[DVec3; 3]> = triangles.iter().map(|t| t.corners.map(project)).collect();
    let (mut lo, mut hi) = (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY));
    for tri in &projected {
        for p in tri {
            lo = lo.min(*p);
            hi = hi.max(*p);
        }
    }
    if !lo.is_finite() {
        return Image {
            width,
            height: width,
            rgb: vec![255; (width * width * 3) as usize],
        };
    }
    let span = (hi - lo).max(DVec3::splat(1e-12));
    let margin = 0.04 * span.x.max(span.y);
    let scale = (width as f64 - 1.0) / (span.x + 2.0 * margin);
    let height = ((span.y + 2.0 * margin) * scale).ceil().max(1.0) as u32;
    let mut image = Image {
        width,
        height,
        rgb: vec![255; (width * height * 3) as usize],
    };
    let mut depth = vec![f64::INFINITY; (width * height) as usize];
    let to_pixel = |p: DVec3| {
        DVec3::new(
            (p.x - lo.x + margin) * scale,
            (hi.y + margin - p.y) * scale,
            p.z,
        )
    };
    let light = (-forward + 0.6 * up + 0.3 * right).normalize();
    for (tri, source) in projected.iter().zip(triangles) {
        let normal =
            (source.corners[1] - source.corners[0]).cross(source.corners[2] - source.corners[0]);
        let n = normal.normalize_or_zero();
        let shade = 0.45 + 0.55 * n.dot(light).abs();
        let colour = source
            .colour
            .map(|c| (c as f64 * shade).round().min(255.0) as u8);
        fill_triangle(&mut image, &mut depth, tri.map(to_pixel), colour);
    }
    image
}

fn fill_triangle(image: &mut Image, depth: &mut [f64], [a, b, c]: [DVec3; 3], colour: [u8; 3]) {
    let area = (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
    if area.abs() < 1e-12 {
        return;
    }
    let x0 = a.x.min(b.x).min(c.x).floor().max(0.0) as u32;
    let x1 = (a.x.max(b.x).max(c.x).ceil() as u32).min(image.width.saturating_sub(1));
    let y0 = a.y.min(b.y).min(c.y).floor().max(0.0) as u32;
    let y1 = (a.y.max(b.y).max(c.y).ceil() as u32).min(image.height.saturating_sub(1));
    for y in y0..=y1 {
        for x in x0..=x1 {
            let (px, py) = (x as f64 + 0.5, y as f64 + 0.5);
            let w0 = ((b.x - px) * (c.y - py) - (b.y - py) * (c.x - px)) / area;
            let w1 = ((c.x - px) * (a.y - py) - (c.y - py) * (a.x - px)) / area;
            let w2 = 1.0 - w0 - w1;
            if w0 < 0.0 || w1 < 0.0 || w2 < 0.0 {
                continue;
            }
            let z = w0 * a.z + w1 * b.z + w2 * c.z;
            let index = (y * image.width + x) as usize;
            if z < depth[index] {
                depth[index] = z;
                image.rgb[3 * index..3 * index + 3].copy_from_slice(&colour);
            }
        }
    }
}

/// Coating colour: white-blue for none, darkening to navy at `fraction` 1
/// (the study's Fig. 5 shows coating as the darkness of blue).
pub fn coating_colour(fraction: f64) -> [u8; 3] {
    let t = fraction.clamp(0.0, 1.0);
    let lerp = |a: f64, b: f64| (a + (b - a) * t).round() as u8;
    [lerp(235.0, 8.0), lerp(240.0, 32.0), lerp(250.0, 120.0)]
}

/// A perceptual colour (viridis: dark purple, blue, green, yellow; even in
/// lightness and readable by the colour-blind) for `fraction` in [0, 1].
pub fn perceptual_colour(fraction: f64) -> [u8; 3] {
    // matplotlib's viridis at 0, 0.1, ..., 1.
    const STOPS: [[f64; 3]; 11] = [
        [68.0, 1.0, 84.0],
        [72.0, 36.0, 117.0],
        [65.0, 68.0, 135.0],
        [53.0, 95.0, 141.0],
        [42.0, 120.0, 142.0],
        [33.0, 145.0, 140.0],
        [34.0, 168.0, 132.0],
        [68.0, 191.0, 112.0],
        [122.0, 209.0, 81.0],
        [189.0, 223.0, 38.0],
        [253.0, 231.0, 37.0],
    ];
    let t = if fraction.is_finite() {
        fraction.clamp(0.0, 1.0)
    } else {
        0.0
    } * 10.0;
    let k = (t.floor() as usize).min(9);
    let f = t - k as f64;
    let (a, b) = (STOPS[k], STOPS[k + 1]);
    [0, 1, 2].map(|c| (a[c] + (b[c] - a[c]) * f).round() as u8)
}

/// A diverging colour for values around 1: blue below, red above.
pub fn tag_colour(is_cap: bool) -> [u8; 3] {
    if is_cap {
        [214, 96, 77]
    } else {
        [67, 147, 195]
    }
}

impl Image {
    /// Encodes the image as PNG bytes.
    pub fn to_png(&self) -> Result<Vec<u8>> {
        let mut bytes = Vec::new();
        {
            let mut encoder = png::Encoder::new(&mut bytes, self.width, self.height);
            encoder.set_color(png::ColorType::Rgb);
            encoder.set_depth(png::BitDepth::Eight);
            let mut writer = encoder.write_header().context("PNG header")?;
            writer.write_image_data(&self.rgb).context("PNG data")?;
        }
        Ok(bytes)
    }

    /// The PNG as a `data:` URI for inline `<img>` tags.
    pub fn to_data_uri(&self) -> Result<String> {
        let png = self.to_png()?;
        Ok(format!(
            "data:image/png;base64,{}",
            base64::engine::general_purpose::STANDARD.encode(png)
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nearer_triangle_hides_the_farther_one() {
        let square = |z: f64, colour| {
            let (a, b, c, d) = (
                DVec3::new(-1.0, -1.0, z),
                DVec3::new(1.0, -1.0, z),
                DVec3::new(1.0, 1.0, z),
                DVec3::new(-1.0, 1.0, z),
            );
            vec![
                ColouredTriangle {
                    corners: [a, b, c],
                    colour,
                },
                ColouredTriangle {
                    corners: [a, c, d],
                    colour,
                },
            ]
        };
        let mut scene = square(0.0, [255, 0, 0]);
        scene.extend(square(-1.0, [0, 0, 255]));
        // Looking along -z, the square at z = 0 is nearer and must win.
        let image = render(
            &scene,
            Camera {
                view: DVec3::NEG_Z,
                up: DVec3::Y,
            },
            64,
        );
        let centre = ((image.height / 2) * image.width + image.width / 2) as usize * 3;
        assert!(
            image.rgb[centre] > 100 && image.rgb[centre + 2] < 50,
            "{:?}",
            &image.rgb[centre..centre + 3]
        );
        let png = image.to_png().expect("encodes");
        assert_eq!(&png[1..4], b"PNG");
    }
}
