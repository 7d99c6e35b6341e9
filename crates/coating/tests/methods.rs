//! The image method and the ray sampler measure the same thing (Eq. 6 vs
//! Eqs. 2-4): as pixels and rays grow, the share of the zone landing on
//! caps and on bands agrees between them, on a shadowed random bed.

mod common;

use common::*;
use pancoat_coating::rng::SplitMix64;
use pancoat_coating::{Projection, SpraySetup};

/// Largest difference between the image's and the rays' cap and band
/// fractions, in binomial standard errors of the rays, and the fractions.
fn disagreement(pixels: u32, rays: u32, projection: Projection, frames: usize) -> (f64, f64) {
    let setup = SpraySetup {
        pixels_across: pixels,
        rays_per_frame: rays,
        seed: 21,
        image_projection: projection,
        ..SpraySetup::at_angle(45.0)
    };
    let mut coater = coater(model("biconvex"), 6 * 6 * 3, vec![setup]);
    let mut rng = SplitMix64::new(9);
    let mut image = [0u64; 2];
    for frame in 0..frames {
        let poses = random_bed(&mut rng, 0.0075, 6, 3, -0.02);
        coater.add_frame(frame as f64 * DT, &poses).expect("frame");
    }
    let results = coater.results();
    let result = &results.setups[0];
    image[0] = result.series.frame_cap_pixels.iter().sum();
    image[1] = result.series.frame_band_pixels.iter().sum();
    let hits = match projection {
        Projection::Orthographic => result.main.cylinder_hits_cap_band,
        Projection::Perspective => result.main.cone_hits_cap_band,
    };
    let cast = (rays as usize * frames) as f64;
    let pixels_total = (result.pixels_in_zone as usize * frames) as f64;
    let mut worst = 0.0f64;
    let mut largest_gap = 0.0f64;
    for part in 0..2 {
        let from_image = image[part] as f64 / pixels_total;
        let from_rays = hits[part] as f64 / cast;
        let error = (from_image * (1.0 - from_image) / cast).sqrt();
        worst = worst.max((from_image - from_rays).abs() / error);
        largest_gap = largest_gap.max((from_image - from_rays).abs());
    }
    (worst, largest_gap)
}

/// With 800 pixels across and 3e5 rays, the fractions agree to within 4
/// standard errors of the rays (a few 1e-3); with 50 pixels and 300 rays
/// the gap is larger in absolute terms.
#[test]
fn image_method_and_rays_agree_as_both_grow() {
    for projection in [Projection::Orthographic, Projection::Perspective] {
        let (sigmas, fine_gap) = disagreement(800, 100_000, projection, 3);
        assert!(
            sigmas < 4.0,
            "{projection:?}: {sigmas} standard errors apart"
        );
        let (_, coarse_gap) = disagreement(50, 300, projection, 3);
        eprintln!("{projection:?}: fine gap {fine_gap:.5} ({sigmas:.2} sigma), coarse gap {coarse_gap:.5}");
        assert!(
            fine_gap < coarse_gap,
            "{projection:?}: fine {fine_gap} vs coarse {coarse_gap}"
        );
        assert!(fine_gap < 0.005);
    }
}
