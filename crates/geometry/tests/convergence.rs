//! Mesh area and volume converge to the closed forms as resolution grows.

use std::f64::consts::PI;

use pancoat_geometry::shapes::spherical_cap;
use pancoat_geometry::{Resolution, TabletShape};

fn relative_errors(shape: &TabletShape, segments: usize) -> (f64, f64, f64) {
    let exact = shape.exact_measures().expect("valid shape");
    let mesh = shape
        .mesh(Resolution {
            segments,
            rings: segments / 4,
            band_layers: 2,
        })
        .expect("meshes");
    let areas = mesh.tagged_areas();
    (
        (mesh.volume() - exact.volume_m3).abs() / exact.volume_m3,
        (areas.cap_m2 - exact.cap_area_m2).abs() / exact.cap_area_m2,
        (areas.band_m2 - exact.band_area_m2).abs() / exact.band_area_m2,
    )
}

fn assert_converges(shape: TabletShape) {
    let coarse = relative_errors(&shape, 32);
    let fine = relative_errors(&shape, 256);
    println!("{}: coarse {coarse:?} fine {fine:?}", shape.family());
    for (c, f) in [(coarse.0, fine.0), (coarse.1, fine.1), (coarse.2, fine.2)] {
        assert!(f < 5e-4, "fine error {f}");
        assert!(
            f < c / 20.0 || f < 1e-10,
            "error {c} -> {f} does not fall as 1/n^2"
        );
    }
}

#[test]
fn cylinder_converges_to_pi_r2_h_and_its_areas() {
    let shape = TabletShape::FlatFaced {
        diameter_mm: 8.0,
        thickness_mm: 3.0,
    };
    let exact = shape.exact_measures().expect("valid");
    let r = 4e-3;
    assert!((exact.volume_m3 - PI * r * r * 3e-3).abs() < 1e-18);
    assert!((exact.cap_area_m2 - 2.0 * PI * r * r).abs() < 1e-15);
    assert!((exact.band_area_m2 - 2.0 * PI * r * 3e-3).abs() < 1e-15);
    assert_converges(shape);
}

#[test]
fn biconvex_converges_to_spherical_caps_on_a_cylinder() {
    let shape = TabletShape::Biconvex {
        diameter_mm: 8.0,
        band_mm: 2.0,
        cup_depth_mm: 1.0,
    };
    let (cup_volume, cup_area) = spherical_cap(4e-3, 1e-3);
    // Sphere of radius R: cap of height h has V = pi h^2 (3R - h) / 3, A = 2 pi R h.
    let big_r = (16.0 + 1.0) / 2.0 * 1e-3;
    assert!((cup_volume - PI * 1e-6 * (3.0 * big_r - 1e-3) / 3.0).abs() < 1e-18);
    assert!((cup_area - 2.0 * PI * big_r * 1e-3).abs() < 1e-15);
    assert_converges(shape);
}

#[test]
fn elliptic_prism_converges() {
    assert_converges(TabletShape::Elliptical {
        major_mm: 10.0,
        minor_mm: 6.0,
        thickness_mm: 3.0,
    });
}

#[test]
fn rounded_star_converges() {
    assert_converges(TabletShape::study_star());
}

#[test]
fn invalid_dimensions_are_refused_with_the_key_named() {
    let bad = TabletShape::FlatFaced {
        diameter_mm: -1.0,
        thickness_mm: 3.0,
    };
    let message = bad
        .mesh(bad.default_resolution())
        .expect_err("negative diameter")
        .to_string();
    assert!(message.contains("diameter_mm"), "{message}");
    let deep = TabletShape::Biconvex {
        diameter_mm: 8.0,
        band_mm: 2.0,
        cup_depth_mm: 5.0,
    };
    assert!(deep
        .validate()
        .expect_err("too deep")
        .to_string()
        .contains("cup_depth_mm"));
    let coarse = Resolution {
        segments: 2,
        rings: 1,
        band_layers: 1,
    };
    assert!(TabletShape::study_flat().mesh(coarse).is_err());
}
