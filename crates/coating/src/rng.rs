//! A small seeded random number generator (SplitMix64) for the ray sampler,
//! so that runs are reproducible bit for bit on every platform.

/// SplitMix64 (Steele, Lea & Flood 2014): fast, 64-bit state, passes BigCrush
/// when used as here for sampling points.
#[derive(Debug, Clone)]
pub struct SplitMix64 {
    state: u64,
}

impl SplitMix64 {
    /// A generator from `seed`.
    pub fn new(seed: u64) -> Self {
        SplitMix64 { state: seed }
    }

    /// A generator for stream `stream` of `seed` (e.g. one per frame).
    pub fn for_stream(seed: u64, stream: u64) -> Self {
        let mut mixer = SplitMix64::new(seed ^ stream.wrapping_mul(0xD1B5_4A32_D192_ED03));
        SplitMix64::new(mixer.next_u64())
    }

    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.state = self.state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// A uniform number in [0, 1) with 53 random bits.
    pub fn next_f64(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// A point uniformly distributed in the ellipse with semi-axes `a`, `b`
    /// centred on the origin (polar sampling with r = sqrt(U)).
    pub fn point_in_ellipse(&mut self, a: f64, b: f64) -> (f64, f64) {
        let radius = self.next_f64().sqrt();
        let angle = std::f64::consts::TAU * self.next_f64();
        (a * radius * angle.cos(), b * radius * angle.sin())
    }
}
