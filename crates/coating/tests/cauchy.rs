//! Cauchy's projection theorem: a convex body in uniformly random
//! orientations shows on average a quarter of each surface patch's area, so
//! projected and surface area ratios agree (alpha -> beta) and the
//! cap-to-band thickness ratio and normalised sample ratio tend to 1.

mod common;

use common::*;
use glam::DVec3;
use pancoat_coating::analysis::relative_standard_deviation;
use pancoat_coating::rng::SplitMix64;
use pancoat_coating::{ShapeModel, SpraySetup};
use pancoat_geometry::reference::icosphere;
use pancoat_geometry::Pose;

const FRAMES: usize = 30;

/// 400 biconvex tablets 9.5 mm apart (their bounding spheres, 4.5 mm in
/// radius, never overlap in projection, so nothing shadows) in a 270 mm
/// zone, 30 frames of fresh uniformly random orientations: K = 12000
/// orientations. Measured on this set-up, the ratio over K orientations
/// scatters by about 0.7 / sqrt(K) (1.9 % at K = 1920, where a 30-frame run
/// of 64 tablets gave 0.967, and 0.5 % at K = 15360, which gave 0.995), so
/// at K = 12000 the standard error is about 0.65 % and the tolerance, 3 %, is
/// over 4 of them. The sample ratios add the rays' binomial error (about
/// 3e5 band hits: 0.2 %).
#[test]
fn random_orientations_give_unit_thickness_and_sample_ratios() {
    let setup = SpraySetup {
        zone_major_mm: 270.0,
        zone_minor_mm: 270.0,
        pixels_across: 1800,
        rays_per_frame: 100_000,
        seed: 11,
        // The cone from 10 m away is nearly parallel, so its oblique rays
        // cannot pass between neighbours onto hidden sides.
        nozzle_mm: [0.0, 10_000.0, 0.0],
        bed_distance_mm: Some(10_036.0),
        ..SpraySetup::at_angle(90.0)
    };
    let per_side = 20;
    let spacing = 0.0095;
    let mut coater = coater(model("biconvex"), per_side * per_side, vec![setup]);
    let mut rng = SplitMix64::new(5);
    let half = (per_side as f64 - 1.0) / 2.0;
    for frame in 0..FRAMES {
        let poses: Vec<Pose> = (0..per_side * per_side)
            .map(|n| Pose {
                position: DVec3::new(
                    ((n / per_side) as f64 - half) * spacing,
                    -0.036,
                    ((n % per_side) as f64 - half) * spacing,
                ),
                orientation: random_rotation(&mut rng),
            })
            .collect();
        coater.add_frame(frame as f64 * DT, &poses).expect("frame");
    }
    let results = coater.results();
    let main = &results.setups[0].main;
    eprintln!(
        "thickness ratio {} normalised sample ratios {} {}",
        main.thickness_ratio,
        main.normalised_sample_ratio_cylinder,
        main.normalised_sample_ratio_cone
    );
    assert!(
        (main.thickness_ratio - 1.0).abs() < 0.03,
        "thickness ratio {}",
        main.thickness_ratio
    );
    assert!((main.projected_area_ratio / main.cap_band_area_ratio - 1.0).abs() < 0.03);
    for ratio in [
        main.normalised_sample_ratio_cylinder,
        main.normalised_sample_ratio_cone,
    ] {
        assert!(
            (ratio - 1.0).abs() < 0.03,
            "normalised sample ratio {ratio}"
        );
    }
    let result = &results.setups[0];
    assert!(
        (result.deposited_volume_m3 + result.missed_volume_m3 - result.sprayed_volume_m3).abs()
            < 1e-9 * result.sprayed_volume_m3
    );
    // Every tablet sat in the zone in every frame: one visit of all frames.
    assert!(result
        .tablets
        .iter()
        .all(|t| t.visits == 1 && (t.time_in_zone_s - FRAMES as f64 * DT).abs() < 1e-9));
}

/// One exposure of a sphere: the thickness of each facet is proportional
/// to the cosine of its normal's angle to the (reversed) spray, and the
/// area-weighted CoV of max(cos, 0) over the sphere is sqrt(5/3) (mean 1/4,
/// mean square 1/6).
#[test]
fn sphere_after_one_trial() {
    let radius = 0.009;
    let mesh = icosphere(radius, 3);
    assert!(mesh.volume() > 0.0, "outward winding");
    let shape = ShapeModel::new("sphere", mesh).expect("sphere");
    let setup = SpraySetup {
        pixels_across: 2000,
        ..SpraySetup::at_angle(90.0)
    };
    let mut coater = coater(shape, 1, vec![setup.clone()]);
    coater
        .add_frame(0.0, &[Pose::at(DVec3::new(0.0, -0.02, 0.0))])
        .expect("frame");
    let unit = setup.volume_rate_per_pixel_m3_s * DT / coater.grid(0).pixel_area_m2();
    let shape = coater.scene().shape_of(0);
    let thickness = coater.thickness(0).expect("maps kept");
    let spray = setup.geometry().direction;
    let mut worst = 0.0f64;
    for (j, &h) in thickness.iter().enumerate() {
        let cosine = -shape.mesh.triangle_normal(j).dot(spray);
        if cosine > 0.3 {
            worst = worst.max((h / unit / cosine - 1.0).abs());
        } else if cosine < 0.0 {
            assert_eq!(h, 0.0, "facet {j} faces away but got coating");
        }
    }
    assert!(worst < 0.03, "thickness off cos by {worst}");
    let rsd = relative_standard_deviation(&thickness, &shape.triangle_areas_m2);
    let expected = (5.0f64 / 3.0).sqrt();
    assert!(
        (rsd / expected - 1.0).abs() < 0.01,
        "CoV {rsd} vs sqrt(5/3) = {expected}"
    );
}
