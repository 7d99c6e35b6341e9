//! Nozzle clearance: tablets that reach the nozzle plane are counted, the
//! pixels where the image method clips them are counted, and what the
//! spray then does (it passes through the clipped part) is pinned down.

mod common;

use common::*;
use glam::DVec3;
use pancoat_coating::{Projection, SpraySetup};
use pancoat_geometry::Pose;

fn vertical_spray() -> SpraySetup {
    SpraySetup {
        pixels_across: 400,
        rays_per_frame: 0,
        ..SpraySetup::at_angle(90.0)
    }
}

/// A face-up flat tablet whose centre lies 0.5 mm below the nozzle plane
/// (its top face 1 mm above it) and a second one 20 mm below, right under
/// it. The first is counted at the nozzle plane (centre not above it); the
/// orthographic image clips it over its whole disk (pi r^2 / A_p pixels,
/// within 2 %), so its cap gets nothing and the tablet below is coated
/// through it as if it were not there.
#[test]
fn a_tablet_across_the_nozzle_plane_is_counted_and_seen_through() {
    let (diameter, _) = flat_dimensions();
    let face_up = tilted(0.0);
    let buried = Pose {
        position: DVec3::new(0.0, -0.0005, 0.0),
        orientation: face_up,
    };
    let below = Pose {
        position: DVec3::new(0.0, -0.02, 0.0),
        orientation: face_up,
    };
    let mut coater = coater(model("flat"), 2, vec![vertical_spray()]);
    coater.add_frame(0.0, &[buried, below]).expect("frame");
    let result = &coater.results().setups[0];
    let clearance = &result.nozzle_clearance;
    assert_eq!(clearance.frames_with_buried_nozzle, 1);
    assert_eq!(clearance.max_tablets_at_nozzle_plane, 1);
    assert_eq!(clearance.frames_with_tablets_above_nozzle_plane, 0);
    let disk_pixels = std::f64::consts::PI * (diameter / 2.0).powi(2) / result.pixel_area_m2;
    let pixels = clearance.pixels_behind_nozzle_plane.expect("orthographic") as f64;
    assert!(
        (pixels / disk_pixels - 1.0).abs() < 0.02,
        "{pixels} pixels behind the nozzle plane vs disk {disk_pixels}"
    );
    assert!(clearance.min_bed_clearance_mm.is_some_and(|g| g < 0.0));
    let (buried_cap, _) = cap_band_volumes(&coater, 0, 0);
    assert_eq!(buried_cap, 0.0);
    let (below_cap, _) = cap_band_volumes(&coater, 0, 1);
    let disk_volume = disk_pixels * 1e-13 * DT;
    assert!(
        (below_cap / disk_volume - 1.0).abs() < 0.02,
        "the tablet below gets the full disk: {below_cap:e} vs {disk_volume:e}"
    );
    let warning = coater.nozzle_warnings();
    assert_eq!(warning.len(), 1);
    assert!(warning[0].contains("nozzle_mm"), "{}", warning[0]);
}

/// Raised 2 mm further, the tablet's centre is above the plane; a tablet
/// around the nozzle itself counts as near it; the perspective image
/// reports no clipped pixels (it drops such triangles instead).
#[test]
fn tablets_above_the_plane_and_around_the_nozzle_are_counted() {
    let face_up = tilted(0.0);
    let above = Pose {
        position: DVec3::new(0.005, 0.0015, 0.0),
        orientation: face_up,
    };
    let around = Pose {
        position: DVec3::new(0.0, 0.0, 0.0),
        orientation: face_up,
    };
    let perspective = SpraySetup {
        image_projection: Projection::Perspective,
        bed_distance_mm: Some(20.0),
        ..vertical_spray()
    };
    let mut coater = coater(model("flat"), 2, vec![vertical_spray(), perspective]);
    coater.add_frame(0.0, &[above, around]).expect("frame");
    let results = coater.results();
    for result in &results.setups {
        let clearance = &result.nozzle_clearance;
        assert_eq!(clearance.max_tablets_at_nozzle_plane, 2);
        assert_eq!(clearance.frames_with_tablets_above_nozzle_plane, 1);
        assert_eq!(clearance.max_tablets_near_nozzle, 1);
    }
    assert!(results.setups[1]
        .nozzle_clearance
        .pixels_behind_nozzle_plane
        .is_none());
}

/// A bed 20 mm below the nozzle is clear: nothing counted, no warning, and
/// the clearance is 20 mm less the bounding radius.
#[test]
fn a_bed_well_below_the_nozzle_is_clear() {
    let pose = Pose {
        position: DVec3::new(0.0, -0.02, 0.0),
        orientation: tilted(0.3),
    };
    let mut coater = coater(model("flat"), 1, vec![vertical_spray()]);
    coater.add_frame(0.0, &[pose]).expect("frame");
    let radius = coater.scene().shape_of(0).bounding_radius_m;
    let clearance = coater.results().setups[0].nozzle_clearance.clone();
    assert_eq!(clearance.frames_with_buried_nozzle, 0);
    assert_eq!(clearance.pixels_behind_nozzle_plane, Some(0));
    let gap = clearance
        .min_bed_clearance_mm
        .expect("a tablet over the zone");
    assert!((gap - (20.0 - radius * 1e3)).abs() < 1e-9, "{gap}");
    assert!(coater.nozzle_warnings().is_empty());
}
