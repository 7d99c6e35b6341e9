//! The depth test: a tablet hidden behind another receives nothing where
//! it is covered (Section 3.2's shadowing).

mod common;

use common::*;
use glam::DVec3;
use pancoat_coating::SpraySetup;
use pancoat_geometry::Pose;

fn two_flat_tablets(offset_x: f64) -> (pancoat_coating::Coater, f64) {
    let setup = SpraySetup {
        rays_per_frame: 20_000,
        ..SpraySetup::at_angle(90.0)
    };
    let mut coater = coater(model("flat"), 2, vec![setup]);
    let face_up = tilted(0.0);
    let front = Pose {
        position: DVec3::new(0.0, -0.02, 0.001),
        orientation: face_up,
    };
    let back = Pose {
        position: DVec3::new(offset_x, -0.03, 0.001),
        orientation: face_up,
    };
    coater.add_frame(0.0, &[front, back]).expect("frame");
    let unit = 1e-13 * DT / coater.grid(0).pixel_area_m2();
    (coater, unit)
}

#[test]
fn a_tablet_right_behind_another_gets_nothing() {
    let (coater, _) = two_flat_tablets(0.0);
    let (cap, band) = cap_band_volumes(&coater, 0, 1);
    assert_eq!((cap, band), (0.0, 0.0));
    let (front_cap, _) = cap_band_volumes(&coater, 0, 0);
    assert!(front_cap > 0.0);
    let summary = &coater.results().setups[0].tablets[1];
    assert_eq!(summary.visits, 0);
}

/// Shifted sideways by one radius, the back tablet's top shows the circle
/// minus the lens it shares with the front one, and its triangles under the
/// front tablet get nothing.
#[test]
fn a_half_hidden_tablet_gets_only_its_uncovered_part() {
    let (diameter, _) = flat_dimensions();
    let r = diameter / 2.0;
    let d = r;
    let (coater, unit) = two_flat_tablets(d);
    let (cap, _) = cap_band_volumes(&coater, 0, 1);
    let lens = 2.0 * r * r * (d / (2.0 * r)).acos() - 0.5 * d * (4.0 * r * r - d * d).sqrt();
    let visible = std::f64::consts::PI * r * r - lens;
    assert!(
        (cap / unit / visible - 1.0).abs() < 0.01,
        "visible {} vs {visible}",
        cap / unit
    );
    let scene = coater.scene();
    let shape = scene.shape_of(1);
    let thickness = coater.thickness(0).expect("maps kept");
    let first = scene.global_id(1, 0) as usize;
    let margin = 0.1e-3;
    let mut hidden = 0;
    for j in 0..shape.triangle_count() {
        // Corners in the world's x-z plane relative to the front tablet's axis.
        let covered = shape.mesh.corners(j).iter().all(|c| {
            let world = tilted(0.0) * *c + DVec3::new(d, 0.0, 0.0);
            world.x.hypot(world.z) < r - margin
        });
        if covered {
            hidden += 1;
            assert_eq!(thickness[first + j], 0.0, "covered triangle {j} was coated");
        }
    }
    assert!(
        hidden > 50,
        "the test should cover many triangles ({hidden})"
    );
}
