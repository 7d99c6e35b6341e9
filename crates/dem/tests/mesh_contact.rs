//! A sphere against a triangle mesh wall: one contact per touching patch,
//! so that sliding across the facets of a flat wall feels no jump, a convex
//! edge is felt once, and a corner between a baffle and the wall is felt on
//! both.

use glam::DVec3;
use pancoat_dem::mesh_contact::{sphere_mesh_contacts, Region, WallTriangle};

/// The plane z = 0 over [0, n] x [0, n] as 2 n^2 triangles (each square cut
/// on a diagonal that alternates, so that edges and vertices of every kind
/// are crossed).
fn floor(n: usize) -> Vec<WallTriangle> {
    let mut triangles = Vec::new();
    for i in 0..n {
        for j in 0..n {
            let (x, y) = (i as f64, j as f64);
            let corner = |dx: f64, dy: f64| DVec3::new(x + dx, y + dy, 0.0);
            let [a, b, c, d] = [
                corner(0.0, 0.0),
                corner(1.0, 0.0),
                corner(1.0, 1.0),
                corner(0.0, 1.0),
            ];
            if (i + j) % 2 == 0 {
                triangles.push(WallTriangle { corners: [a, b, c] });
                triangles.push(WallTriangle { corners: [a, c, d] });
            } else {
                triangles.push(WallTriangle { corners: [a, b, d] });
                triangles.push(WallTriangle { corners: [b, c, d] });
            }
        }
    }
    triangles
}

fn all(triangles: &[WallTriangle]) -> std::ops::Range<usize> {
    0..triangles.len()
}

#[test]
fn sliding_across_coplanar_facets_keeps_one_contact_of_constant_overlap() {
    let wall = floor(4);
    let (radius, height) = (0.3, 0.21);
    // Paths across edge interiors, along a diagonal through shared
    // vertices, and along a grid line (on the edges themselves).
    let paths: [(DVec3, DVec3); 3] = [
        (DVec3::new(0.4, 1.37, height), DVec3::new(3.6, 2.21, height)),
        (DVec3::new(0.5, 0.5, height), DVec3::new(3.5, 3.5, height)),
        (DVec3::new(0.5, 2.0, height), DVec3::new(3.5, 2.0, height)),
    ];
    for (from, to) in paths {
        for k in 0..=600 {
            let centre = from.lerp(to, k as f64 / 600.0);
            let contacts = sphere_mesh_contacts(centre, radius, &wall, all(&wall));
            assert_eq!(contacts.len(), 1, "at {centre}: {contacts:?}");
            let contact = contacts[0];
            // The overlap (so the Hertz force, its function) is the plane's:
            // the same on a facet, on an edge, at a vertex.
            assert!(
                (contact.overlap_m - (radius - height)).abs() < 1e-12,
                "at {centre}: {contact:?}"
            );
            assert!(
                (contact.normal - DVec3::Z).length() < 1e-12,
                "at {centre}: {contact:?}"
            );
        }
    }
}

#[test]
fn the_contacts_do_not_depend_on_the_order_of_the_triangles() {
    let wall = floor(3);
    let centre = DVec3::new(1.0, 2.0, 0.1);
    let forward = sphere_mesh_contacts(centre, 0.2, &wall, all(&wall));
    let backward = sphere_mesh_contacts(centre, 0.2, &wall, all(&wall).rev());
    assert_eq!(forward, backward);
    assert_eq!(forward.len(), 1);
}

#[test]
fn a_convex_edge_is_felt_once_along_the_bisector() {
    // The tip of a baffle: top face z = 0 over x < 0, side face x = 0 below.
    let top = [
        WallTriangle {
            corners: [
                DVec3::new(-1.0, 0.0, 0.0),
                DVec3::new(0.0, 0.0, 0.0),
                DVec3::new(0.0, 1.0, 0.0),
            ],
        },
        WallTriangle {
            corners: [
                DVec3::new(-1.0, 0.0, 0.0),
                DVec3::new(0.0, 1.0, 0.0),
                DVec3::new(-1.0, 1.0, 0.0),
            ],
        },
    ];
    let side = [
        WallTriangle {
            corners: [
                DVec3::new(0.0, 0.0, 0.0),
                DVec3::new(0.0, 0.0, -1.0),
                DVec3::new(0.0, 1.0, -1.0),
            ],
        },
        WallTriangle {
            corners: [
                DVec3::new(0.0, 0.0, 0.0),
                DVec3::new(0.0, 1.0, -1.0),
                DVec3::new(0.0, 1.0, 0.0),
            ],
        },
    ];
    let wall: Vec<WallTriangle> = top.into_iter().chain(side).collect();
    let centre = DVec3::new(0.05, 0.4, 0.05);
    let contacts = sphere_mesh_contacts(centre, 0.1, &wall, all(&wall));
    assert_eq!(contacts.len(), 1, "{contacts:?}");
    let c = contacts[0];
    assert!(matches!(c.region, Region::Edge(_)));
    assert!((c.point - DVec3::new(0.0, 0.4, 0.0)).length() < 1e-12);
    assert!((c.normal - DVec3::new(1.0, 0.0, 1.0).normalize()).length() < 1e-12);
    assert!((c.overlap_m - (0.1 - 0.05 * 2f64.sqrt())).abs() < 1e-12);
}

#[test]
fn a_sphere_in_the_corner_of_a_baffle_and_the_wall_feels_both() {
    let mut wall = floor(2);
    // A baffle's side: the plane x = 1.2, standing on the floor.
    let (a, b, c, d) = (
        DVec3::new(1.2, 0.0, 0.0),
        DVec3::new(1.2, 2.0, 0.0),
        DVec3::new(1.2, 2.0, 1.0),
        DVec3::new(1.2, 0.0, 1.0),
    );
    wall.push(WallTriangle { corners: [a, b, c] });
    wall.push(WallTriangle { corners: [a, c, d] });
    let radius = 0.1;
    let centre = DVec3::new(1.2 - 0.08, 1.0, 0.07);
    let contacts = sphere_mesh_contacts(centre, radius, &wall, all(&wall));
    assert_eq!(contacts.len(), 2, "{contacts:?}");
    let on_floor = contacts
        .iter()
        .find(|c| (c.normal - DVec3::Z).length() < 1e-12);
    let on_baffle = contacts
        .iter()
        .find(|c| (c.normal + DVec3::X).length() < 1e-12);
    let (floor_contact, baffle_contact) =
        (on_floor.expect("the floor"), on_baffle.expect("the baffle"));
    assert!((floor_contact.overlap_m - 0.03).abs() < 1e-12);
    assert!((baffle_contact.overlap_m - 0.02).abs() < 1e-12);
}
