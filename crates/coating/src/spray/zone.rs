//! The pixel grid of the spray zone: the bounding box of the elliptic zone
//! covered by square pixels, each one a droplet (Eq. 1: A_p = A / n_p).

/// The pixel grid over the zone's bounding box, in image coordinates
/// (x along the major axis, y along the minor axis, metres, origin at the
/// zone's centre).
#[derive(Debug, Clone, PartialEq)]
pub struct ZoneGrid {
    /// Pixels along x (the major axis).
    pub width: u32,
    /// Pixels along y (the minor axis).
    pub height: u32,
    /// Side of one pixel, m.
    pub pixel_m: f64,
    /// Semi-major axis a, m.
    pub semi_major_m: f64,
    /// Semi-minor axis b, m.
    pub semi_minor_m: f64,
    /// Per row, the half-open range of pixel columns whose centre lies in the ellipse.
    row_spans: Vec<(u32, u32)>,
    /// Number of pixels in the ellipse, n_p of Eq. 1.
    pub pixels_in_zone: u64,
}

/// Fixed-point sub-pixel steps per pixel used by the rasteriser.
pub const SUBPIXEL: i64 = 256;

impl ZoneGrid {
    /// The grid of `width` x `height` pixels over the ellipse with semi-axes
    /// `a` >= `b` (m); the pixel side is 2a / width.
    pub fn new(semi_major_m: f64, semi_minor_m: f64, width: u32, height: u32) -> Self {
        let pixel_m = 2.0 * semi_major_m / width as f64;
        let mut grid = ZoneGrid {
            width,
            height,
            pixel_m,
            semi_major_m,
            semi_minor_m,
            row_spans: Vec::new(),
            pixels_in_zone: 0,
        };
        grid.row_spans = (0..height).map(|row| grid.span_of_row(row)).collect();
        grid.pixels_in_zone = grid.row_spans.iter().map(|(a, b)| (b - a) as u64).sum();
        grid
    }

    fn span_of_row(&self, row: u32) -> (u32, u32) {
        let columns: Vec<u32> = (0..self.width)
            .filter(|&column| self.centre_in_ellipse(column, row))
            .collect();
        match (columns.first(), columns.last()) {
            (Some(first), Some(last)) => (*first, last + 1),
            _ => (0, 0),
        }
    }

    /// The weight of every pixel (row by row, `width` per row) under an
    /// elliptic Gaussian pattern of standard deviations `sigma_major_m` and
    /// `sigma_minor_m` about the zone's centre (see
    /// [`ZoneGrid::pattern_weights`]).
    pub fn gaussian_weights(&self, sigma_major_m: f64, sigma_minor_m: f64) -> Vec<f64> {
        self.pattern_weights(|x, y| {
            (-0.5 * ((x / sigma_major_m).powi(2) + (y / sigma_minor_m).powi(2))).exp()
        })
    }

    /// The weight of every pixel (row by row, `width` per row) under the
    /// relative flux `flux(x, y)` at its centre (image coordinates, m): 0
    /// outside the ellipse, and scaled so that the zone's weights sum to its
    /// pixel count, so a gun with the pattern sprays what a uniform one
    /// sprays (all 0 when the flux is 0 all over the ellipse).
    pub fn pattern_weights(&self, flux: impl Fn(f64, f64) -> f64) -> Vec<f64> {
        let mut weights = vec![0.0; self.width as usize * self.height as usize];
        let mut total = 0.0;
        for row in 0..self.height {
            let (first, end) = self.row_span(row);
            for column in first..end {
                let (x, y) = self.pixel_centre(column, row);
                let w = flux(x, y);
                weights[row as usize * self.width as usize + column as usize] = w;
                total += w;
            }
        }
        let scale = if total > 0.0 {
            self.pixels_in_zone as f64 / total
        } else {
            0.0
        };
        for w in &mut weights {
            *w *= scale;
        }
        weights
    }

    /// Image coordinates (m) of the centre of pixel (`column`, `row`).
    pub fn pixel_centre(&self, column: u32, row: u32) -> (f64, f64) {
        let x = -self.semi_major_m + (column as f64 + 0.5) * self.pixel_m;
        let y = -0.5 * self.height as f64 * self.pixel_m + (row as f64 + 0.5) * self.pixel_m;
        (x, y)
    }

    /// Whether the centre of pixel (`column`, `row`) lies in the ellipse
    /// (x/a)^2 + (y/b)^2 <= 1.
    pub fn centre_in_ellipse(&self, column: u32, row: u32) -> bool {
        let (x, y) = self.pixel_centre(column, row);
        in_ellipse(x, y, self.semi_major_m, self.semi_minor_m)
    }

    /// The columns of `row` inside the ellipse, half-open.
    pub fn row_span(&self, row: u32) -> (u32, u32) {
        self.row_spans[row as usize]
    }

    /// Area of one pixel A_p, m^2 (Eq. 1).
    pub fn pixel_area_m2(&self) -> f64 {
        self.pixel_m * self.pixel_m
    }

    /// Image coordinates (m) to fixed-point pixel coordinates (pixel `i`
    /// spans [i, i + 1) times [`SUBPIXEL`]; its centre is at i * 256 + 128).
    pub fn to_fixed(&self, x_m: f64, y_m: f64) -> [i64; 2] {
        let scale = SUBPIXEL as f64 / self.pixel_m;
        let x = (x_m + self.semi_major_m) * scale;
        let y = (y_m + 0.5 * self.height as f64 * self.pixel_m) * scale;
        [x.round() as i64, y.round() as i64]
    }

    /// Half the image's extent along y, m.
    pub fn half_height_m(&self) -> f64 {
        0.5 * self.height as f64 * self.pixel_m
    }
}

/// Whether (x, y) lies in the ellipse with semi-axes `a`, `b`.
pub fn in_ellipse(x: f64, y: f64, a: f64, b: f64) -> bool {
    (x / a).powi(2) + (y / b).powi(2) <= 1.0
}
