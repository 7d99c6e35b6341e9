//! Refusals: set-ups that cannot work and corrupt trajectories are refused
//! with errors that name the key, frame or tablet.

mod common;

use common::*;
use glam::{DQuat, DVec3};
use pancoat_coating::{Coater, CoatingError, CoatingOptions, Scene, SpraySetup};
use pancoat_geometry::Pose;
use pancoat_trajectory::PanRecord;

const PAN: PanRecord = PanRecord {
    radius_m: 0.0358,
    length_m: 0.15,
    speed_rpm: 20.0,
};

fn refusal(setup: SpraySetup) -> String {
    setup
        .validate(Some(&PAN))
        .expect_err("should be refused")
        .to_string()
}

#[test]
fn the_default_setups_fit_the_study_pan() {
    for theta in [30.0, 60.0, 90.0] {
        SpraySetup::at_angle(theta)
            .validate(Some(&PAN))
            .expect("fits");
    }
}

#[test]
fn a_nozzle_outside_the_pan_is_refused() {
    let message = refusal(SpraySetup {
        nozzle_mm: [0.0, 50.0, 0.0],
        ..SpraySetup::default()
    });
    assert!(
        message.contains("nozzle_mm") && message.contains("outside the pan"),
        "{message}"
    );
    let message = refusal(SpraySetup {
        nozzle_mm: [0.0, 0.0, 80.0],
        ..SpraySetup::default()
    });
    assert!(message.contains("nozzle_mm"), "{message}");
}

#[test]
fn a_zone_that_misses_the_pan_is_refused() {
    let message = refusal(SpraySetup {
        nozzle_mm: [0.0, 0.0, 60.0],
        ..SpraySetup::default()
    });
    assert!(
        message.contains("zone_major_mm") && message.contains("misses the pan"),
        "{message}"
    );
    let message = refusal(SpraySetup {
        zone_major_mm: 90.0,
        zone_minor_mm: 80.0,
        ..SpraySetup::default()
    });
    assert!(message.contains("misses the pan"), "{message}");
}

#[test]
fn zero_pixels_and_bad_numbers_are_refused() {
    let message = refusal(SpraySetup {
        pixels_across: 0,
        ..SpraySetup::default()
    });
    assert!(message.contains("pixels_across"), "{message}");
    let message = refusal(SpraySetup {
        spray_angle_deg: f64::NAN,
        ..SpraySetup::default()
    });
    assert!(message.contains("spray_angle_deg"), "{message}");
    let message = refusal(SpraySetup {
        volume_rate_per_pixel_m3_s: -1.0,
        ..SpraySetup::default()
    });
    assert!(message.contains("volume_rate_per_pixel_m3_s"), "{message}");
    let message = refusal(SpraySetup {
        zone_minor_mm: 0.0,
        ..SpraySetup::default()
    });
    assert!(message.contains("zone_minor_mm"), "{message}");
}

#[test]
fn unknown_config_keys_are_refused() {
    let error =
        serde_json::from_str::<SpraySetup>(r#"{"spray_angle": 30}"#).expect_err("unknown key");
    assert!(error.to_string().contains("spray_angle"), "{error}");
    let setup: SpraySetup =
        serde_json::from_str(r#"{"spray_angle_deg": 60}"#).expect("defaults fill the rest");
    assert_eq!(setup, SpraySetup::at_angle(60.0));
}

#[test]
fn non_finite_poses_are_refused_with_frame_and_tablet() {
    let mut coater = coater(model("flat"), 3, vec![SpraySetup::default()]);
    let good = Pose::at(DVec3::new(0.0, -0.02, 0.0));
    coater.add_frame(0.0, &[good; 3]).expect("finite frame");
    let bad = Pose {
        position: DVec3::new(f64::NAN, 0.0, 0.0),
        orientation: DQuat::IDENTITY,
    };
    let message = coater
        .add_frame(0.05, &[good, good, bad])
        .expect_err("NaN")
        .to_string();
    assert!(
        message.contains("frame 1") && message.contains("tablet 2"),
        "{message}"
    );
    let bad = Pose {
        position: DVec3::ZERO,
        orientation: DQuat::from_xyzw(0.0, f64::INFINITY, 0.0, 1.0),
    };
    let message = coater
        .add_frame(0.05, &[bad, good, good])
        .expect_err("inf")
        .to_string();
    assert!(message.contains("tablet 0"), "{message}");
    let message = coater
        .add_frame(0.05, &[good; 2])
        .expect_err("count")
        .to_string();
    assert!(
        message.contains("2 poses") && message.contains("3 tablets"),
        "{message}"
    );
}

#[test]
fn unknown_shapes_are_refused() {
    let error = Scene::new(vec![model("flat")], vec![0, 1, 0]).expect_err("shape 1 is unknown");
    assert!(matches!(
        error,
        CoatingError::UnknownShape {
            tablet: 1,
            shape: 1,
            count: 1
        }
    ));
    assert!(error.to_string().contains("tablet 1"));
}

#[test]
fn a_coater_needs_setups_and_a_frame_interval() {
    let scene = || Scene::new(vec![model("flat")], vec![0]).expect("scene");
    let options = CoatingOptions {
        frame_interval_s: 0.05,
        pan: Some(PAN),
        tablet_maps: Default::default(),
    };
    assert!(matches!(
        Coater::new(scene(), vec![], options),
        Err(CoatingError::NoSetup)
    ));
    let bad_interval = CoatingOptions {
        frame_interval_s: 0.0,
        ..options
    };
    assert!(Coater::new(scene(), vec![SpraySetup::default()], bad_interval).is_err());
    let outside = SpraySetup {
        nozzle_mm: [0.0, 40.0, 0.0],
        ..SpraySetup::default()
    };
    assert!(Coater::new(scene(), vec![outside], options).is_err());
}
