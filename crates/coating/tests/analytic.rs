//! Closed-form checks: projected areas of a tilted flat tablet (Eqs. 2-3),
//! mass conservation, Eq. 12's values, the colour code (Eqs. 14-17).

mod common;

use common::*;
use glam::{DQuat, DVec3};
use pancoat_coating::analysis::{relative_standard_deviation, rsd_cap_band};
use pancoat_coating::image::colour::{colour_to_id, id_to_colour, MAX_COLOUR_ID};
use pancoat_coating::rng::SplitMix64;
use pancoat_coating::{Projection, SpraySetup};
use pancoat_geometry::Pose;

/// The study's Section 4.3: beta 1.94 gives 0.064 at alpha 1.7 and 0.058
/// at alpha 2.2, and the RSD vanishes at alpha = beta.
#[test]
fn eq12_reproduces_the_studys_values() {
    assert!(
        (rsd_cap_band(1.7, 1.94) - 0.064).abs() < 0.0005,
        "{}",
        rsd_cap_band(1.7, 1.94)
    );
    assert!(
        (rsd_cap_band(2.2, 1.94) - 0.058).abs() < 0.0005,
        "{}",
        rsd_cap_band(2.2, 1.94)
    );
    for beta in [1.143, 1.257, 1.323, 1.94] {
        assert!(rsd_cap_band(beta, beta).abs() < 1e-15);
    }
}

/// Eq. 12 is Eq. 9 applied to two uniform regions of areas beta and 1
/// holding volumes alpha and 1.
#[test]
fn eq12_is_eq9_on_two_uniform_regions() {
    for (alpha, beta) in [(1.7, 1.94), (0.5, 1.3), (3.0, 1.1)] {
        let thickness = [alpha / beta, 1.0];
        let areas = [beta, 1.0];
        let direct = relative_standard_deviation(&thickness, &areas);
        assert!((direct - rsd_cap_band(alpha, beta)).abs() < 1e-12);
    }
}

#[test]
fn colour_code_round_trips_every_id() {
    for id in 0..=MAX_COLOUR_ID {
        let colour = id_to_colour(id).expect("encodable");
        assert!(colour.iter().all(|&c| c < 255), "id {id} -> {colour:?}");
        assert_eq!(colour_to_id(colour), Some(id));
    }
    assert_eq!(id_to_colour(MAX_COLOUR_ID + 1), None);
    assert_eq!(colour_to_id([255, 255, 255]), None);
    // Eq. 15's two branches meet at 65025 = 255^2.
    assert_eq!(id_to_colour(65024), Some([254, 254, 0]));
    assert_eq!(id_to_colour(65025), Some([0, 0, 1]));
}

/// Cap and band volumes of one tablet after one frame, divided by
/// V_p dt / A_p: the projected areas S'_c and S'_b (Eqs. 2-3). The tablet is
/// also turned by 17 degrees about the spray axis, which leaves its
/// projected areas alone but keeps its straight edges off the pixel rows
/// (an edge along a pixel row is off by up to a pixel row, which for the
/// band's 61-pixel height would be 1.6 %).
fn projected_areas(setup: SpraySetup, gamma: f64, position: DVec3) -> (f64, f64) {
    let mut coater = coater(model("flat"), 1, vec![setup.clone()]);
    let spin = DQuat::from_axis_angle(setup.geometry().direction, 17f64.to_radians());
    let pose = Pose {
        position,
        orientation: spin * tilted(gamma),
    };
    coater.add_frame(0.0, &[pose]).expect("frame");
    let (cap, band) = cap_band_volumes(&coater, 0, 0);
    let per_area = setup.volume_rate_per_pixel_m3_s * DT / coater.grid(0).pixel_area_m2();
    (cap / per_area, band / per_area)
}

/// A flat tablet tilted by gamma to a vertical spray shows pi r^2 cos gamma
/// of cap and D H sin gamma of band; the image method at the default
/// resolution (800 pixels over 40 mm) gets both within 0.5 %.
#[test]
fn tilted_flat_tablet_image_method_matches_projected_areas() {
    let (diameter, height) = flat_dimensions();
    let radius = diameter / 2.0;
    let below = DVec3::new(0.0, -0.02, 0.0);
    for gamma_deg in [0.0f64, 20.0, 45.0, 70.0, 90.0] {
        let gamma = gamma_deg.to_radians();
        let (cap, band) = projected_areas(SpraySetup::at_angle(90.0), gamma, below);
        let cap_exact = std::f64::consts::PI * radius * radius * gamma.cos();
        let band_exact = diameter * height * gamma.sin();
        eprintln!(
            "gamma {gamma_deg}: cap {:.5} band {:.5}",
            cap / cap_exact,
            band / band_exact
        );
        if cap_exact > 1e-9 {
            assert!(
                (cap / cap_exact - 1.0).abs() < 0.005,
                "gamma {gamma_deg}: cap {cap} vs {cap_exact}"
            );
        } else {
            assert!(cap < 1e-3 * band_exact);
        }
        if band_exact > 1e-9 {
            assert!(
                (band / band_exact - 1.0).abs() < 0.005,
                "gamma {gamma_deg}: band {band} vs {band_exact}"
            );
        } else {
            assert!(band < 1e-3 * cap_exact, "gamma 0: band {band}");
        }
    }
}

/// The same with the perspective (cone) image from a nozzle 10 m away, at
/// a spray angle of 30 degrees (the tilt is measured from the spray).
#[test]
fn tilted_flat_tablet_perspective_image_matches_projected_areas() {
    let (diameter, height) = flat_dimensions();
    let radius = diameter / 2.0;
    let setup = SpraySetup {
        image_projection: Projection::Perspective,
        ..SpraySetup::at_angle(30.0)
    };
    let direction = setup.geometry().direction;
    let nozzle = -10.0 * direction;
    let setup = SpraySetup {
        nozzle_mm: (nozzle * 1e3).to_array(),
        ..setup
    };
    // Tablet axis turned from -direction by gamma about z.
    let base_angle = (-direction).y.atan2((-direction).x) - std::f64::consts::FRAC_PI_2;
    for gamma_deg in [25.0f64, 60.0] {
        let gamma = gamma_deg.to_radians();
        let (cap, band) = projected_areas(setup.clone(), base_angle + gamma, DVec3::ZERO);
        let cap_exact = std::f64::consts::PI * radius * radius * gamma.cos();
        let band_exact = diameter * height * gamma.sin();
        eprintln!(
            "perspective gamma {gamma_deg}: cap {:.5} band {:.5}",
            cap / cap_exact,
            band / band_exact
        );
        assert!(
            (cap / cap_exact - 1.0).abs() < 0.005,
            "gamma {gamma_deg}: cap {cap} vs {cap_exact}"
        );
        assert!(
            (band / band_exact - 1.0).abs() < 0.005,
            "gamma {gamma_deg}: band {band} vs {band_exact}"
        );
    }
}

/// Ray sampler: the fraction of rays hitting cap and band is S'/A (Eq. 5).
/// With 2e6 rays the binomial standard error on the band's fraction is
/// 0.15 %, so 0.5 % is more than 3 standard errors.
#[test]
fn tilted_flat_tablet_ray_fractions_match_projected_areas() {
    let (diameter, height) = flat_dimensions();
    let radius = diameter / 2.0;
    let gamma = 60f64.to_radians();
    let small_zone = SpraySetup {
        zone_major_mm: 12.0,
        zone_minor_mm: 12.0,
        pixels_across: 16,
        rays_per_frame: 100_000,
        seed: 7,
        ..SpraySetup::at_angle(90.0)
    };
    let far = SpraySetup {
        nozzle_mm: [0.0, 10_000.0, 0.0],
        seed: 8,
        ..small_zone.clone()
    };
    let mut coater = coater(model("flat"), 1, vec![small_zone, far]);
    let pose = Pose {
        position: DVec3::new(0.0, -0.02, 0.0),
        orientation: tilted(gamma),
    };
    let frames = 20;
    for frame in 0..frames {
        coater.add_frame(frame as f64 * DT, &[pose]).expect("frame");
    }
    let zone_area = std::f64::consts::PI * 0.006 * 0.006;
    let rays = frames as f64 * 100_000.0;
    let cap_exact = std::f64::consts::PI * radius * radius * gamma.cos();
    let band_exact = diameter * height * gamma.sin();
    let results = coater.results();
    for (setup, kind) in [(0, "cylinder"), (1, "cone")] {
        let summary = &results.setups[setup].main;
        for (hits, exact, part) in [
            (summary.cylinder_hits_cap_band, cap_exact, "cap"),
            (summary.cone_hits_cap_band, cap_exact, "cap (cone rays)"),
        ]
        .into_iter()
        .filter(|(_, _, p)| (kind == "cone") == p.contains("cone"))
        {
            let cap = hits[0] as f64 / rays * zone_area;
            let band = hits[1] as f64 / rays * zone_area;
            eprintln!(
                "{kind}: cap {:.5} band {:.5}",
                cap / exact,
                band / band_exact
            );
            assert!(
                (cap / exact - 1.0).abs() < 0.005,
                "{kind} {part}: {cap} vs {exact}"
            );
            assert!(
                (band / band_exact - 1.0).abs() < 0.005,
                "{kind} band: {band} vs {band_exact}"
            );
        }
    }
}

/// Deposited + missed = sprayed in every frame, with the deposit summed
/// from the thickness field (Sum h_ij A_ij), on a dense random bed.
#[test]
fn mass_is_conserved_every_frame() {
    let mut rng = SplitMix64::new(3);
    let setups = vec![
        SpraySetup {
            pixels_across: 400,
            ..SpraySetup::at_angle(30.0)
        },
        SpraySetup {
            pixels_across: 400,
            image_projection: Projection::Perspective,
            ..SpraySetup::at_angle(60.0)
        },
    ];
    let mut coater = coater(model("biconvex"), 5 * 5 * 3, setups.clone());
    for frame in 0..4 {
        let poses = random_bed(&mut rng, 0.0085, 5, 3, -0.015);
        coater.add_frame(frame as f64 * DT, &poses).expect("frame");
        let results = coater.results();
        for (index, setup) in setups.iter().enumerate() {
            let result = &results.setups[index];
            let series = &result.series;
            let deposited: f64 = (0..coater.scene().tablet_count())
                .map(|t| {
                    let (cap, band) = cap_band_volumes(&coater, index, t);
                    cap + band
                })
                .sum();
            let sprayed = (frame + 1) as f64
                * result.pixels_in_zone as f64
                * setup.volume_rate_per_pixel_m3_s
                * DT;
            assert!((series.sprayed_volume_m3[frame] - sprayed).abs() < 1e-9 * sprayed);
            let missed = series.missed_volume_m3[frame];
            assert!(
                deposited > 0.0 && missed > 0.0,
                "set-up {index}: the zone should catch both"
            );
            assert!(
                (deposited + missed - sprayed).abs() < 1e-9 * sprayed,
                "set-up {index} frame {frame}"
            );
            assert!((series.deposited_volume_m3[frame] - deposited).abs() < 1e-9 * sprayed);
        }
    }
}
