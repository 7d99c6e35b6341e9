//! Polyhedral integration against the closed forms for a cylinder and a sphere.

use std::f64::consts::PI;

use glam::DVec3;
use pancoat_geometry::reference::icosphere;
use pancoat_geometry::{mass_properties, Resolution, TabletShape};

#[test]
fn cylinder_inertia_matches_closed_form() {
    let (r, h, rho) = (4e-3, 3e-3, 1300.0);
    let shape = TabletShape::FlatFaced {
        diameter_mm: 8.0,
        thickness_mm: 3.0,
    };
    let mesh = shape
        .mesh(Resolution {
            segments: 512,
            rings: 4,
            band_layers: 1,
        })
        .expect("meshes");
    let props = mass_properties(&mesh, rho);
    let m = rho * PI * r * r * h;
    let axial = 0.5 * m * r * r;
    let transverse = m * (3.0 * r * r + h * h) / 12.0;
    let i = props.inertia;
    assert!(
        (i.z_axis.z - axial).abs() / axial < 1e-4,
        "{} vs {axial}",
        i.z_axis.z
    );
    assert!((i.x_axis.x - transverse).abs() / transverse < 1e-4);
    assert!((i.y_axis.y - transverse).abs() / transverse < 1e-4);
    assert!(i.x_axis.y.abs() < 1e-6 * axial && i.x_axis.z.abs() < 1e-6 * axial);
    assert!((props.principal_moments.z - axial).abs() / axial < 1e-4);
    // The axial moment is the largest, and its principal axis is z.
    let axes = glam::DMat3::from_quat(props.principal_axes);
    assert!(axes.z_axis.z.abs() > 1.0 - 1e-9);
}

#[test]
fn sphere_mesh_inertia_converges_to_two_fifths_m_r2() {
    let (r, rho) = (2e-3, 1000.0);
    let mut last_error = f64::INFINITY;
    for levels in [2, 4, 6] {
        let mesh = icosphere(r, levels);
        mesh.check_closed("icosphere").expect("closed");
        let props = mass_properties(&mesh, rho);
        let m = rho * 4.0 / 3.0 * PI * r.powi(3);
        let expected = 0.4 * m * r * r;
        let error = (props.principal_moments - DVec3::splat(expected))
            .abs()
            .max_element()
            / expected;
        assert!(
            error < last_error / 3.0,
            "level {levels}: {error} after {last_error}"
        );
        assert!(props.centroid.length() < 1e-15);
        last_error = error;
    }
    assert!(last_error < 1e-3, "{last_error}");
}

#[test]
fn offset_mesh_has_offset_centroid_and_the_same_central_inertia() {
    let shape = TabletShape::study_biconvex();
    let mesh = shape.mesh(shape.default_resolution()).expect("meshes");
    let mut moved = mesh.clone();
    moved.translate(DVec3::new(1e-2, -2e-2, 3e-3));
    let (a, b) = (
        mass_properties(&mesh, 1300.0),
        mass_properties(&moved, 1300.0),
    );
    assert!((b.centroid - DVec3::new(1e-2, -2e-2, 3e-3)).length() < 1e-12);
    let scale = a.principal_moments.max_element();
    assert!(
        (a.principal_moments - b.principal_moments)
            .abs()
            .max_element()
            < 1e-6 * scale
    );
}
