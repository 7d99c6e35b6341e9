//! Pan meshes: every part closed and consistently wound, normals towards the
//! tablets, volumes against the closed forms of cylinder, cone and
//! spherical cap, baffles where they were asked for.

use std::collections::HashMap;
use std::f64::consts::PI;

use pancoat_geometry::pan::{study_pan, Baffles, PanEnd, PanMesh, PanShape};

/// Every edge of `part` used once in each direction.
fn assert_closed(mesh: &PanMesh, part: usize) {
    let mut directed: HashMap<(u32, u32), usize> = HashMap::new();
    for t in mesh.parts[part].clone() {
        let tri = mesh.triangles[t];
        for k in 0..3 {
            let edge = (tri[k], tri[(k + 1) % 3]);
            assert!(
                directed.insert(edge, t).is_none(),
                "part {part}: edge {edge:?} twice"
            );
        }
    }
    for &(a, b) in directed.keys() {
        assert!(
            directed.contains_key(&(b, a)),
            "part {part}: edge ({a}, {b}) is open"
        );
    }
}

fn drum_volume(radius: f64, length: f64, end: PanEnd) -> f64 {
    let cylinder = PI * radius * radius * length;
    let end_volume = match end {
        PanEnd::Flat => 0.0,
        PanEnd::Conical { depth_m } => PI * radius * radius * depth_m / 3.0,
        PanEnd::Dished { depth_m } => {
            PI * depth_m * (3.0 * radius * radius + depth_m * depth_m) / 6.0
        }
    };
    cylinder + 2.0 * end_volume
}

#[test]
fn drums_are_closed_inward_and_hold_their_volume() {
    let segments = 256;
    // A polygon of n sides holds n/(2 pi) sin(2 pi / n) of its circle.
    let polygon = segments as f64 / (2.0 * PI) * (2.0 * PI / segments as f64).sin();
    for end in [
        PanEnd::Flat,
        PanEnd::Conical { depth_m: 0.02 },
        PanEnd::Dished { depth_m: 0.015 },
    ] {
        let pan = PanShape { end, ..study_pan() };
        let mesh = pan.mesh(segments).expect("meshes");
        assert_eq!(mesh.parts.len(), 1);
        assert_closed(&mesh, 0);
        let volume = -mesh.signed_volume(0);
        let expected = drum_volume(pan.radius_m, pan.length_m, end) * polygon;
        // Normals inwards: the signed volume is negative.
        assert!(volume > 0.0, "{end:?}: normals point out of the pan");
        // The ends' rings are coarser than the wall's: a per-cent check.
        assert!(
            (volume / expected - 1.0).abs() < 0.01,
            "{end:?}: {volume} vs {expected}"
        );
        for t in 0..mesh.triangles.len() {
            let [a, b, c] = mesh.triangles[t].map(|i| mesh.vertices[i as usize]);
            let centre = (a + b + c) / 3.0;
            // Inward: towards the axis on the wall, towards the middle on the ends.
            let inward = -centre.normalize_or_zero();
            assert!(
                mesh.normal(t).dot(inward) > 0.0,
                "{end:?}: triangle {t} faces out"
            );
        }
    }
}

#[test]
fn baffles_are_boxes_of_their_size_around_the_wall() {
    let baffles = Baffles {
        count: 4,
        height_m: 0.008,
        thickness_m: 0.002,
        angle_deg: 0.0,
        end_gap_m: 0.005,
    };
    for angle_deg in [0.0, 30.0] {
        let pan = PanShape {
            baffles: Some(Baffles {
                angle_deg,
                ..baffles
            }),
            ..study_pan()
        };
        let mesh = pan.mesh(96).expect("meshes");
        assert_eq!(mesh.parts.len(), 5);
        let tilt = angle_deg.to_radians();
        let length = (pan.length_m - 2.0 * baffles.end_gap_m) / tilt.cos()
            - baffles.thickness_m * tilt.tan();
        let radial = baffles.height_m + 0.5 * baffles.thickness_m;
        for part in 1..5 {
            assert_closed(&mesh, part);
            // Outward normals: positive volume, the box's exactly.
            let volume = mesh.signed_volume(part);
            let expected = radial * baffles.thickness_m * length;
            assert!(
                (volume / expected - 1.0).abs() < 1e-9,
                "{angle_deg}: {volume} vs {expected}"
            );
            // Inside the drum's length, reaching in from the wall.
            for t in mesh.parts[part].clone() {
                for i in mesh.triangles[t] {
                    let v = mesh.vertices[i as usize];
                    assert!(v.z.abs() <= 0.5 * pan.length_m + 1e-12, "{angle_deg}: {v}");
                    assert!(v.x.hypot(v.y) >= pan.radius_m - baffles.height_m - 1e-12);
                }
            }
        }
        // Equally spaced: the baffles' tips at 0, 90, 180 and 270 degrees.
        let tip = |part: usize| {
            let range = mesh.parts[part].clone();
            let mut centre = glam::DVec3::ZERO;
            for t in range.clone() {
                for i in mesh.triangles[t] {
                    centre += mesh.vertices[i as usize];
                }
            }
            let centre = centre / (3 * range.len()) as f64;
            centre.y.atan2(centre.x).to_degrees()
        };
        let angles: Vec<f64> = (1..5).map(tip).collect();
        for (found, wanted) in angles.iter().zip([0.0, 90.0, 180.0, -90.0]) {
            assert!((found - wanted).abs() < 1e-6, "{angles:?}");
        }
    }
}

#[test]
fn impossible_pans_are_refused_by_name() {
    let too_tall = PanShape {
        baffles: Some(Baffles {
            count: 4,
            height_m: 0.03,
            thickness_m: 0.002,
            angle_deg: 0.0,
            end_gap_m: 0.0,
        }),
        ..study_pan()
    };
    let error = too_tall.mesh(64).expect_err("too tall");
    assert!(error.to_string().contains("baffle height"), "{error}");
    let deep = PanShape {
        end: PanEnd::Dished { depth_m: 0.05 },
        ..study_pan()
    };
    assert!(deep
        .mesh(64)
        .expect_err("too deep")
        .to_string()
        .contains("end depth"));
    assert!(study_pan().mesh(4).is_err());
}
