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

/// The coarse mesh of the engines' decks is the same closed surface in
/// fewer triangles: the flat drum holds the polygon prism's volume exactly
/// (its ends are fans of the same polygon), and a dished end is coarsened
/// along the length only.
#[test]
fn coarse_drums_hold_the_same_volume_in_fewer_triangles() {
    let segments = 128;
    let polygon = segments as f64 / (2.0 * PI) * (2.0 * PI / segments as f64).sin();
    for end in [PanEnd::Flat, PanEnd::Dished { depth_m: 0.015 }] {
        let pan = PanShape { end, ..study_pan() };
        let fine = pan.mesh(segments).expect("meshes");
        let coarse = pan.coarse_mesh(segments, 6.0).expect("meshes");
        assert_closed(&coarse, 0);
        let fewer = if end == PanEnd::Flat { 3 } else { 1 };
        assert!(
            coarse.triangles.len() * fewer < fine.triangles.len(),
            "{end:?}"
        );
        let (v_fine, v_coarse) = (-fine.signed_volume(0), -coarse.signed_volume(0));
        assert!(
            (v_coarse / v_fine - 1.0).abs() < 1e-12,
            "{end:?}: {v_coarse} vs {v_fine}"
        );
        if end == PanEnd::Flat {
            let prism = PI * pan.radius_m.powi(2) * pan.length_m * polygon;
            assert!((v_coarse / prism - 1.0).abs() < 1e-12);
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

fn baffled() -> PanMesh {
    PanShape {
        baffles: Some(Baffles {
            count: 3,
            height_m: 0.008,
            thickness_m: 0.002,
            angle_deg: 0.0,
            end_gap_m: 0.002,
        }),
        ..study_pan()
    }
    .mesh(64)
    .expect("meshes")
}

#[test]
fn built_pans_pass_the_check_and_broken_ones_are_named() {
    let good = baffled();
    good.check("good").expect("a built pan is sound");
    // The tablets' space: the drum less the baffles' parts inside it.
    let drum = -good.signed_volume(0);
    assert!(good.tablet_space_volume_m3().expect("closed") < drum);
    // A hole: one triangle gone.
    let mut open = good.clone();
    open.triangles.remove(10);
    let message = open.check("open.stl").expect_err("open").to_string();
    assert!(
        message.contains("open.stl") && message.contains("not watertight"),
        "{message}"
    );
    // One triangle wound the other way.
    let mut flipped_one = good.clone();
    flipped_one.triangles[5].swap(1, 2);
    let message = flipped_one
        .check("mixed.stl")
        .expect_err("inconsistent")
        .to_string();
    assert!(message.contains("wound inconsistently"), "{message}");
    // Every normal away from the tablets.
    let mut inverted = good.clone();
    for t in &mut inverted.triangles {
        t.swap(1, 2);
    }
    let message = inverted
        .check("inside-out.stl")
        .expect_err("inverted")
        .to_string();
    assert!(
        message.contains("point away from the tablets") && message.contains("mesh_flip_normals"),
        "{message}"
    );
    // A third triangle on an edge (non-manifold).
    let mut fin = good.clone();
    let [a, b, _] = fin.triangles[0];
    fin.vertices.push(glam::DVec3::new(0.0, 0.0, 0.5));
    let tip = (fin.vertices.len() - 1) as u32;
    fin.triangles.push([a, b, tip]);
    let message = fin.check("fin.stl").expect_err("non-manifold").to_string();
    assert!(message.contains("fin.stl"), "{message}");
}

#[test]
fn a_pan_read_from_a_file_lands_on_pancoats_axis() {
    use pancoat_geometry::io::{import_pan_mesh, write_pan_stl, PanImport};
    use pancoat_geometry::pan::PanPlacement;
    let mesh = baffled();
    let dir = std::env::temp_dir().join(format!("pancoat-pan-import-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    // The pan as CAD would give it: in mm, axis along x, centred at (10, 0, 0) mm.
    let mut cad = mesh.clone();
    for v in &mut cad.vertices {
        *v = glam::DVec3::new(v.z + 0.010, v.x, v.y);
    }
    let path = dir.join("pan.stl");
    write_pan_stl(&cad, &path, 1e3).expect("writes");
    let options = PanImport {
        metres_per_unit: 1e-3,
        placement: PanPlacement {
            axis: glam::DVec3::X,
            centre_m: None,
        },
        flip_normals: false,
        inside_m: None,
    };
    let read = import_pan_mesh(&path, options).expect("reads");
    assert_eq!(read.triangles.len(), mesh.triangles.len());
    let (rho, low, high) = read.envelope();
    let (rho0, low0, high0) = mesh.envelope();
    // The baffles sink 1 mm into the wall: the bounding box is not centred
    // on the axis across it, but along it.
    assert!((high - low - (high0 - low0)).abs() < 1e-6, "{low} {high}");
    assert!((low + high).abs() < 1e-6);
    let volume = |m: &PanMesh| m.tablet_space_volume_m3().expect("closed");
    assert!((volume(&read) / volume(&mesh) - 1.0).abs() < 1e-5);
    assert!(rho > 0.9 * rho0);
    // Flipped on reading, the same file is refused as inside out.
    let flipped = PanImport {
        flip_normals: true,
        ..options
    };
    let message = import_pan_mesh(&path, flipped)
        .expect_err("inside out")
        .to_string();
    assert!(
        message.contains("pan.stl") && message.contains("away from the tablets"),
        "{message}"
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn the_section_of_a_baffled_pan_outlines_the_drum_and_each_baffle() {
    let mesh = baffled();
    let segments = mesh.section(0.01);
    // The drum's circle: 64 chords, each cut as two pieces (a facet is two
    // triangles), within the chords' sag R (1 - cos(pi / 64)) = 43 um of the
    // circle; each baffle cut across: its sides.
    let on_circle = |p: &glam::DVec3| (p.truncate().length() - 0.0358).abs() < 5e-5;
    let drum = segments
        .iter()
        .filter(|[p, q]| on_circle(p) && on_circle(q))
        .count();
    assert!(drum >= 2 * 64, "{drum} pieces of the drum");
    let inside = segments
        .iter()
        .filter(|[p, q]| p.truncate().length() < 0.035 || q.truncate().length() < 0.035)
        .count();
    assert!(inside >= 3 * 3, "{inside} segments of the baffles");
    assert!(segments
        .iter()
        .all(|[p, q]| (p.z - 0.01).abs() < 1e-12 && (q.z - 0.01).abs() < 1e-12));
}

/// A file that is not one closed surface (here: a hole, a repeated and a
/// zero-area triangle) is read as a two-sided soup: the repeats and slivers
/// dropped, the point inside placed with the mesh.
#[test]
fn a_pan_file_that_is_not_closed_is_read_as_a_soup() {
    use pancoat_geometry::io::{import_pan_mesh, write_pan_stl, PanImport};
    use pancoat_geometry::pan::{PanPlacement, TabletSide};
    let mut mesh = baffled();
    mesh.triangles.remove(10);
    let open_count = mesh.triangles.len();
    mesh.triangles.push(mesh.triangles[0]);
    let [a, b, _] = mesh.triangles[1];
    let middle = 0.5 * (mesh.vertices[a as usize] + mesh.vertices[b as usize]);
    mesh.vertices.push(middle);
    mesh.triangles
        .push([a, b, (mesh.vertices.len() - 1) as u32]);
    let dir = std::env::temp_dir().join(format!("pancoat-pan-soup-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    // In mm, the axis along x, the centre at (10, 0, 0) mm.
    let mut cad = mesh.clone();
    for v in &mut cad.vertices {
        *v = glam::DVec3::new(v.z + 0.010, v.x, v.y);
    }
    let path = dir.join("soup.stl");
    write_pan_stl(&cad, &path, 1e3).expect("writes");
    let options = PanImport {
        metres_per_unit: 1e-3,
        placement: PanPlacement {
            axis: glam::DVec3::X,
            centre_m: Some(glam::DVec3::new(0.010, 0.0, 0.0)),
        },
        flip_normals: false,
        // 20 mm along the axis from the centre, 5 mm off it (file frame).
        inside_m: Some(glam::DVec3::new(0.030, 0.005, 0.0)),
    };
    let read = import_pan_mesh(&path, options).expect("a soup is read");
    assert_eq!(read.triangles.len(), open_count);
    let TabletSide::ReachableFrom(inside) = read.tablet_side else {
        panic!("read as {:?}", read.tablet_side);
    };
    // File x is the pan's axis (+z); the point 5 mm off it stays so.
    assert!((inside.z - 0.020).abs() < 1e-9, "{inside}");
    assert!(
        (inside.truncate().length() - 0.005).abs() < 1e-9,
        "{inside}"
    );
    assert!(read.tablet_space_volume_m3().is_none());
    // Without a point inside: the pan's centre.
    let centred = import_pan_mesh(
        &path,
        PanImport {
            inside_m: None,
            ..options
        },
    )
    .expect("reads");
    assert_eq!(
        centred.tablet_side,
        TabletSide::ReachableFrom(glam::DVec3::ZERO)
    );
    std::fs::remove_dir_all(&dir).ok();
}
