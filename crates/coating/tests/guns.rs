//! Spray guns as engineers set them up: several guns along the pan axis
//! whose deposits add up, and a Gaussian spray pattern that deposits what
//! it sprays less what misses.

mod common;

use common::{cap_band_volumes, coater, model, random_bed};
use glam::DVec3;
use pancoat_coating::rng::SplitMix64;
use pancoat_coating::{Coater, SprayPattern, SpraySetup};
use pancoat_geometry::Pose;
use pancoat_trajectory::PanRecord;

/// Straight down, small images (fast), zones 40 x 20 mm with the major
/// axis along the pan axis.
fn downwards(nozzle_z_mm: f64) -> SpraySetup {
    SpraySetup {
        spray_angle_deg: 90.0,
        nozzle_mm: [0.0, 0.0, nozzle_z_mm],
        pixels_across: 240,
        ..SpraySetup::default()
    }
}

fn beds() -> Vec<Vec<Pose>> {
    let mut rng = SplitMix64::new(17);
    (0..4)
        .map(|_| random_bed(&mut rng, 0.009, 13, 2, -0.02))
        .collect()
}

fn sprayed(setups: Vec<SpraySetup>, beds: &[Vec<Pose>]) -> Coater {
    let mut coater = coater(model("biconvex"), beds[0].len(), setups);
    for (k, poses) in beds.iter().enumerate() {
        coater
            .add_frame(k as f64 * common::DT, poses)
            .expect("frame");
    }
    coater
}

#[test]
fn two_guns_whose_zones_do_not_overlap_give_the_sum_of_each_alone() {
    let beds = beds();
    // Guns at z = -30 and +30 mm: zones over -50..-10 and 10..50 mm.
    let two = SpraySetup {
        guns: 2,
        gun_spacing_mm: 60.0,
        ..downwards(0.0)
    };
    let pair = sprayed(vec![two], &beds);
    let alone = sprayed(vec![downwards(-30.0), downwards(30.0)], &beds);
    let (both, low, high) = (
        pair.thickness(0).expect("maps kept"),
        alone.thickness(0).expect("maps kept"),
        alone.thickness(1).expect("maps kept"),
    );
    let largest = both.iter().copied().fold(0.0, f64::max);
    assert!(largest > 0.0);
    let mut coated_by_each = [0, 0];
    for id in 0..both.len() {
        assert!(
            (both[id] - (low[id] + high[id])).abs() <= 1e-12 * largest,
            "triangle {id}: {} vs {} + {}",
            both[id],
            low[id],
            high[id]
        );
        coated_by_each[0] += usize::from(low[id] > 0.0);
        coated_by_each[1] += usize::from(high[id] > 0.0);
        // No triangle is coated by both: the zones do not overlap.
        assert!(
            low[id] == 0.0 || high[id] == 0.0,
            "triangle {id} under both zones"
        );
    }
    assert!(
        coated_by_each.iter().all(|&n| n > 100),
        "{coated_by_each:?}"
    );
    let (p, a) = (pair.results(), alone.results());
    let close = |x: f64, y: f64| (x - y).abs() <= 1e-12 * x.abs().max(y.abs());
    let sum = |f: fn(&pancoat_coating::SetupResult) -> f64| f(&a.setups[0]) + f(&a.setups[1]);
    assert!(close(
        p.setups[0].sprayed_volume_m3,
        sum(|s| s.sprayed_volume_m3)
    ));
    assert!(close(
        p.setups[0].deposited_volume_m3,
        sum(|s| s.deposited_volume_m3)
    ));
    assert!(close(
        p.setups[0].missed_volume_m3,
        sum(|s| s.missed_volume_m3)
    ));
}

#[test]
fn overlapping_guns_add_up_where_their_zones_meet() {
    let beds = beds();
    let two = SpraySetup {
        guns: 2,
        gun_spacing_mm: 20.0,
        ..downwards(0.0)
    };
    let pair = sprayed(vec![two, downwards(-10.0), downwards(10.0)], &beds);
    let (both, low, high) = (
        pair.thickness(0).expect("maps kept"),
        pair.thickness(1).expect("maps kept"),
        pair.thickness(2).expect("maps kept"),
    );
    let overlap = (0..both.len())
        .filter(|&id| low[id] > 0.0 && high[id] > 0.0)
        .count();
    assert!(overlap > 50, "{overlap} triangles under both zones");
    let largest = both.iter().copied().fold(0.0, f64::max);
    for id in 0..both.len() {
        assert!((both[id] - (low[id] + high[id])).abs() <= 1e-12 * largest);
    }
}

#[test]
fn a_gaussian_gun_deposits_what_it_sprays_less_what_misses() {
    let beds = beds();
    let gaussian = SpraySetup {
        pattern: SprayPattern::Gaussian,
        pattern_sigma_major_mm: Some(8.0),
        pattern_sigma_minor_mm: Some(4.0),
        ..downwards(0.0)
    };
    let coater = sprayed(vec![gaussian, downwards(0.0)], &beds);
    let results = coater.results();
    let (g, u) = (&results.setups[0], &results.setups[1]);
    // Normalised to the gun's rate: it sprays what the uniform gun sprays.
    assert!((g.sprayed_volume_m3 - u.sprayed_volume_m3).abs() <= 1e-12 * u.sprayed_volume_m3);
    assert!(
        (g.deposited_volume_m3 + g.missed_volume_m3 - g.sprayed_volume_m3).abs()
            <= 1e-9 * g.sprayed_volume_m3,
        "{} + {} vs {}",
        g.deposited_volume_m3,
        g.missed_volume_m3,
        g.sprayed_volume_m3
    );
    // The volume on the tablets equals the sum of thickness times area.
    let on_tablets: f64 = (0..beds[0].len())
        .map(|t| {
            let (cap, band) = cap_band_volumes(&coater, 0, t);
            cap + band
        })
        .sum();
    assert!((on_tablets - g.deposited_volume_m3).abs() <= 1e-9 * g.deposited_volume_m3);
    // Under the zone's centre the Gaussian gives more than the uniform
    // gun, near its edge less.
    let nearest_to = |x: f64, z: f64| {
        (0..beds[0].len())
            .min_by(|&a, &b| {
                let d = |t: usize| {
                    let p = beds[0][t].position;
                    (DVec3::new(p.x - x, 0.0, p.z - z)).length()
                };
                d(a).total_cmp(&d(b))
            })
            .expect("tablets")
    };
    let volume = |setup: usize, t: usize| {
        let (cap, band) = cap_band_volumes(&coater, setup, t);
        cap + band
    };
    let centre = nearest_to(0.0, 0.0);
    let edge = nearest_to(0.0, 0.017);
    assert!(volume(0, centre) > 1.5 * volume(1, centre), "centre");
    assert!(volume(0, edge) < volume(1, edge), "edge");
}

#[test]
fn guns_outside_the_pan_or_without_spacing_are_refused() {
    let pan = PanRecord {
        radius_m: 0.0358,
        length_m: 0.150,
        speed_rpm: 20.0,
    };
    let spread = SpraySetup {
        guns: 3,
        gun_spacing_mm: 80.0,
        ..SpraySetup::default()
    };
    let message = spread
        .validate(Some(&pan))
        .expect_err("outside")
        .to_string();
    assert!(
        message.contains("nozzle of the gun at z = -80.0 mm"),
        "{message}"
    );
    let zone = SpraySetup {
        guns: 2,
        gun_spacing_mm: 120.0,
        ..SpraySetup::default()
    };
    let message = zone.validate(Some(&pan)).expect_err("zone").to_string();
    assert!(
        message
            .contains("zone of the gun at z = -60.0 mm (`guns`, `gun_spacing_mm`) misses the pan"),
        "{message}"
    );
    let none = SpraySetup {
        guns: 0,
        ..SpraySetup::default()
    };
    assert!(none
        .validate(None)
        .expect_err("no gun")
        .to_string()
        .contains("guns"));
    let flat = SpraySetup {
        guns: 2,
        gun_spacing_mm: 0.0,
        ..SpraySetup::default()
    };
    assert!(flat
        .validate(None)
        .expect_err("spacing")
        .to_string()
        .contains("gun_spacing_mm"));
    let narrow = SpraySetup {
        pattern: SprayPattern::Gaussian,
        pattern_sigma_minor_mm: Some(-1.0),
        ..SpraySetup::default()
    };
    assert!(narrow
        .validate(None)
        .expect_err("sigma")
        .to_string()
        .contains("pattern_sigma_minor_mm"));
}

#[test]
fn a_gun_set_at_a_distance_from_the_bed_follows_it_but_not_behind_its_mount() {
    // One flat layer of tablets whose tops lie about 30 mm below the nozzle.
    let mut rng = SplitMix64::new(5);
    let bed = random_bed(&mut rng, 0.009, 13, 1, -0.032);
    let set_at = |mm: f64| SpraySetup {
        gun_to_bed_mm: Some(mm),
        image_projection: pancoat_coating::Projection::Perspective,
        ..downwards(0.0)
    };
    let coater = sprayed(vec![set_at(12.0), set_at(60.0), downwards(0.0)], &[bed]);
    let results = coater.results();
    let distance = |k: usize| results.setups[k].series.bed_distance_m[0].expect("a bed");
    let found = distance(2);
    assert!(found > 0.025 && found < 0.035, "bed at {found} m");
    // 12 mm: the gun came down to 12 mm above the bed.
    assert!((distance(0) - 0.012).abs() < 1e-12, "{}", distance(0));
    // 60 mm is behind the mount: the gun stays at its nozzle.
    assert!((distance(1) - found).abs() < 1e-12);
    // The nozzle clearance is reported from where the gun stood: nearer by
    // exactly the distance it moved.
    let clearance = |k: usize| {
        results.setups[k].series.frame_clearance[0]
            .bed_clearance_m
            .expect("tablets over the zone")
    };
    let moved = found - 0.012;
    assert!((clearance(2) - clearance(0) - moved).abs() < 1e-12);
    assert!(results.setups[0].deposited_volume_m3 > 0.0);
}

fn pattern_file(name: &str, text: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("pancoat-patterns-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let path = dir.join(name);
    std::fs::write(&path, text).expect("writes");
    path
}

fn measured(path: std::path::PathBuf) -> SpraySetup {
    SpraySetup {
        pattern: SprayPattern::Measured,
        pattern_file: Some(path),
        ..downwards(0.0)
    }
}

#[test]
fn a_measured_pattern_weights_the_zone_as_its_grid_says() {
    let beds = beds();
    let flat = pattern_file("flat.csv", "# an even gun\n2, 2, 2\n2, 2, 2\n");
    // All the flux on the zone's +major half (towards +z).
    let one_sided = pattern_file("one_sided.csv", "0, 0, 0, 1, 1, 1\n0, 0, 0, 1, 1, 1\n");
    let coater = sprayed(
        vec![measured(flat), measured(one_sided), downwards(0.0)],
        &beds,
    );
    // An even grid is the uniform gun, to the last bit.
    assert_eq!(
        coater.thickness(0).expect("maps kept"),
        coater.thickness(2).expect("maps kept")
    );
    let results = coater.results();
    let s = &results.setups[1];
    assert!(
        (s.sprayed_volume_m3 - results.setups[2].sprayed_volume_m3).abs()
            <= 1e-12 * s.sprayed_volume_m3
    );
    assert!(
        (s.deposited_volume_m3 + s.missed_volume_m3 - s.sprayed_volume_m3).abs()
            <= 1e-9 * s.sprayed_volume_m3
    );
    // What falls on the -z side comes only from the interpolation across
    // the middle cells: the tablets well on the -z side get nothing.
    let (mut plus, mut minus) = (0.0, 0.0);
    for (t, pose) in beds[0].iter().enumerate() {
        let (cap, band) = cap_band_volumes(&coater, 1, t);
        if pose.position.z > 0.01 {
            plus += cap + band;
        }
        if pose.position.z < -0.01 {
            minus += cap + band;
        }
    }
    assert!(plus > 0.0 && minus == 0.0, "+z {plus}, -z {minus}");
}

#[test]
fn bad_pattern_files_are_named_with_the_line_and_the_fix() {
    let cases = [
        ("ragged.csv", "1, 1, 1\n1, 1\n", "line 2"),
        ("negative.csv", "1, -1\n", "0 or more"),
        ("words.csv", "1, one\n", "`one` is not a number"),
        ("zero.csv", "0, 0\n0, 0\n", "spray nothing"),
        ("empty.csv", "# nothing\n", "no rows"),
    ];
    for (name, text, expected) in cases {
        let error = measured(pattern_file(name, text))
            .validate(None)
            .expect_err(name)
            .to_string();
        assert!(
            error.contains(name) && error.contains(expected),
            "{name}: {error}"
        );
    }
    let missing = measured("no/such/pattern.csv".into())
        .validate(None)
        .expect_err("missing");
    assert!(missing.to_string().contains("no/such/pattern.csv"));
    let unset = SpraySetup {
        pattern: SprayPattern::Measured,
        ..SpraySetup::default()
    };
    assert!(unset
        .validate(None)
        .expect_err("no file")
        .to_string()
        .contains("pattern_file"));
}
