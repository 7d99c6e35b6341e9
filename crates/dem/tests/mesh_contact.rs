//! A sphere against a triangle mesh wall: one contact per touching patch,
//! so that sliding across the facets of a flat wall feels no jump, a convex
//! edge is felt once, and a corner between a baffle and the wall is felt on
//! both.

use glam::DVec3;
use pancoat_dem::walls::mesh_contact::{sphere_mesh_contacts, TriangleRegion, WallTriangle};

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
    assert!(matches!(c.region, TriangleRegion::Edge(_)));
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

use pancoat_dem::law::contact::{contact_force, effective_radius};
use pancoat_dem::law::material::mix;
use pancoat_dem::walls::mesh_contact::{carry_history, mesh_contact_kinematics, MeshContact};
use pancoat_dem::MaterialsConfig;

/// A sphere moved by `step` each time step over `wall`, starting at
/// `start`: the force of its mesh contacts at each step, the histories
/// carried from step to step as the engine will.
fn slide(wall: &[WallTriangle], start: DVec3, step: DVec3, steps: usize) -> Vec<DVec3> {
    slide_with(wall, start, step, steps, true)
}

/// As [`slide`]; without `carry`, the one contact's shear is kept in a
/// variable of its own (the reference: no matching across facets).
fn slide_with(
    wall: &[WallTriangle],
    start: DVec3,
    step: DVec3,
    steps: usize,
    carry: bool,
) -> Vec<DVec3> {
    let materials = MaterialsConfig::default();
    let (tablet, pan) = materials.scaled(1e-3);
    let law = mix(&tablet, &pan, &materials.tablet_pan);
    let (radius, mass, dt) = (1.5e-3, 2e-5, 1e-5);
    let velocity = step / dt;
    let mut previous: Vec<(DVec3, DVec3)> = Vec::new();
    let mut own_shear = DVec3::ZERO;
    let mut forces = Vec::new();
    for k in 0..steps {
        let centre = start + step * k as f64;
        let contacts: Vec<MeshContact> = sphere_mesh_contacts(centre, radius, wall, all(wall));
        let mut shears = if carry {
            carry_history(&previous, &contacts)
        } else {
            vec![own_shear; contacts.len()]
        };
        let mut force = DVec3::ZERO;
        for (contact, shear) in contacts.iter().zip(&mut shears) {
            let kinematics =
                mesh_contact_kinematics(contact, radius, mass, velocity, DVec3::ZERO, 0.0);
            force += contact_force(&law, &kinematics, shear, dt);
        }
        own_shear = shears.first().copied().unwrap_or(DVec3::ZERO);
        previous = contacts.iter().map(|c| c.normal).zip(shears).collect();
        forces.push(force);
    }
    forces
}

#[test]
fn a_sphere_sliding_over_facets_feels_what_it_feels_on_one_plane() {
    // The same plane as one large triangle and as 32 facets (scaled to mm).
    let scale = 0.01;
    let facets: Vec<WallTriangle> = floor(4)
        .into_iter()
        .map(|t| WallTriangle {
            corners: t.corners.map(|c| c * scale),
        })
        .collect();
    let plane = [WallTriangle {
        corners: [
            DVec3::new(-1.0, -1.0, 0.0),
            DVec3::new(1.0, -1.0, 0.0),
            DVec3::new(0.0, 1.0, 0.0),
        ],
    }];
    let start = DVec3::new(0.004, 0.0137, 1.5e-3 - 2e-5);
    let step = DVec3::new(2e-6, 7e-7, 0.0);
    let on_facets = slide(&facets, start, step, 12_000);
    let on_plane = slide_with(&plane, start, step, 12_000, false);
    // 12,000 steps cross 24 mm of the floor: many edges and a vertex or two.
    for (k, (a, b)) in on_facets.iter().zip(&on_plane).enumerate() {
        assert!(
            (*a - *b).length() <= 1e-12 * b.length(),
            "step {k}: {a} vs {b}"
        );
    }
    // The tangential force grew from the shear history (to the Coulomb
    // limit), so a reset at an edge would have shown.
    let last = on_plane[on_plane.len() - 1];
    assert!(last.x.hypot(last.y) > 0.1 * last.z, "{last}");
}

#[test]
fn the_static_hertz_overlap_on_a_mesh_floor_carries_the_weight() {
    let materials = MaterialsConfig::default();
    let (tablet, pan) = materials.scaled(1e-3);
    let law = mix(&tablet, &pan, &materials.tablet_pan);
    let (radius, mass) = (1.5e-3, 2e-5);
    let weight = mass * 9.81;
    let overlap = (weight
        / (4.0 / 3.0 * law.youngs_eff_pa * effective_radius(radius, f64::INFINITY).sqrt()))
    .powf(2.0 / 3.0);
    let wall = floor(2)
        .into_iter()
        .map(|t| WallTriangle {
            corners: t.corners.map(|c| c * 0.01),
        })
        .collect::<Vec<_>>();
    let centre = DVec3::new(0.01, 0.01, radius - overlap);
    let contacts = sphere_mesh_contacts(centre, radius, &wall, all(&wall));
    assert_eq!(contacts.len(), 1, "at a shared vertex: {contacts:?}");
    let kinematics =
        mesh_contact_kinematics(&contacts[0], radius, mass, DVec3::ZERO, DVec3::ZERO, 0.0);
    let mut shear = DVec3::ZERO;
    let force = contact_force(&law, &kinematics, &mut shear, 1e-5);
    assert!(
        (force.z - weight).abs() < 1e-9 * weight,
        "{force} vs {weight}"
    );
}

#[test]
fn the_wall_moves_at_omega_cross_r_at_the_contact() {
    let contact = MeshContact {
        triangle: 0,
        region: TriangleRegion::Face,
        point: DVec3::new(0.0, -0.0358, 0.01),
        normal: DVec3::Y,
        overlap_m: 1e-5,
    };
    let omega = 2.0;
    let k = mesh_contact_kinematics(&contact, 1.5e-3, 2e-5, DVec3::ZERO, DVec3::ZERO, omega);
    // omega z x (0, -R, z) = (omega R, 0, 0): the sphere at rest slips back.
    assert!((k.relative_velocity - DVec3::new(-omega * 0.0358, 0.0, 0.0)).length() < 1e-15);
}
