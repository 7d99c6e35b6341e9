//! Pan meshes as users have them: a baffled drum written as LIGGGHTS cases
//! and CAD exports write it (open baffle shells, both end discs wound the
//! same way, triangles repeated) is read as a two-sided soup, holds the
//! same tablets' space as the closed pan it came from, gives its spheres
//! the same contacts and its bed the same motion; a soup with a hole is
//! refused with where the hole is.

mod common;

use glam::DVec3;
use pancoat_dem::walls::mesh_wall::{MeshWall, SharedMeshWall};
use pancoat_dem::{
    DemConfig, DemError, MaterialsConfig, MeshUnits, PanConfig, Simulation, SimulationSetup,
};
use pancoat_geometry::io::write_pan_stl;
use pancoat_geometry::pan::{study_pan, Baffles, PanEnd, PanMesh, PanShape, TabletSide};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

const SPHERE_RADIUS_M: f64 = 0.0015;
const BAFFLES: usize = 4;

/// The closed, consistently wound pan the soup is made from.
fn closed_pan() -> PanMesh {
    PanShape {
        end: PanEnd::Dished { depth_m: 0.012 },
        baffles: Some(Baffles {
            count: BAFFLES,
            height_m: 0.008,
            thickness_m: 0.002,
            angle_deg: 20.0,
            end_gap_m: 0.002,
        }),
        ..study_pan()
    }
    .mesh(48)
    .expect("meshes")
}

/// The closed pan as a soup: each baffle without the face sunk in the wall
/// (an open shell), the low end's triangles turned so that both ends are
/// wound alike, and the first ten triangles of the drum given twice.
fn soup_of(closed: &PanMesh) -> PanMesh {
    let half_length = 0.5 * study_pan().length_m;
    let mut triangles = Vec::new();
    for t in closed.parts[0].clone() {
        let mut tri = closed.triangles[t];
        let [a, b, c] = closed.corners(t);
        if (a.z + b.z + c.z) / 3.0 < -half_length {
            tri.swap(1, 2);
        }
        triangles.push(tri);
    }
    for part in &closed.parts[1..] {
        // The box's second face (two triangles) is the one in the wall.
        for t in part.clone() {
            if t - part.start != 2 && t - part.start != 3 {
                triangles.push(closed.triangles[t]);
            }
        }
    }
    triangles.extend_from_slice(&closed.triangles[0..10]);
    let count = triangles.len();
    PanMesh {
        vertices: closed.vertices.clone(),
        triangles,
        parts: std::iter::once(0..count).collect(),
        tablet_side: TabletSide::ReachableFrom(DVec3::ZERO),
    }
}

/// The soup is not one closed surface: the closed pan's own check refuses it.
#[test]
fn the_soup_is_not_a_closed_surface() {
    let mut soup = soup_of(&closed_pan());
    soup.tablet_side = TabletSide::Normals;
    assert!(soup.check("soup").is_err());
}

#[test]
fn a_soup_holds_the_space_of_the_closed_pan_it_came_from() {
    let closed = closed_pan();
    let soup = MeshWall::new(soup_of(&closed), SPHERE_RADIUS_M).expect("the soup is enclosed");
    assert!(soup.has_room());
    let mut rng = ChaCha8Rng::seed_from_u64(17);
    let (mut inside, mut outside) = (0, 0);
    for _ in 0..4000 {
        let p = DVec3::new(
            rng.gen_range(-0.04..0.04),
            rng.gen_range(-0.04..0.04),
            rng.gen_range(-0.115..0.115),
        );
        // The reference: the closed pan's generalised winding number over
        // every triangle (geometry, not the grid).
        let expected = closed.in_tablet_space(p);
        assert_eq!(soup.contains(p, 0.0, 0.0), expected, "at {p}");
        if expected {
            inside += 1;
        } else {
            outside += 1;
        }
    }
    assert!(
        inside > 1000 && outside > 1000,
        "{inside} inside, {outside} outside"
    );
    // In a baffle (between its open shell and the drum) is not in the pan.
    let in_baffle = DVec3::new(0.0358 - 0.004, 0.0, 0.0);
    assert!(!soup.contains(in_baffle, 0.0, 0.0));
    // Its volume from the grid against a Monte Carlo estimate from the
    // closed pan's winding number (50,000 points: 0.4 % standard error).
    let count = 50_000;
    let box_m3 = 0.08 * 0.08 * 0.23;
    let hits = (0..count)
        .filter(|_| {
            closed.in_tablet_space(DVec3::new(
                rng.gen_range(-0.04..0.04),
                rng.gen_range(-0.04..0.04),
                rng.gen_range(-0.115..0.115),
            ))
        })
        .count();
    let expected_m3 = box_m3 * hits as f64 / count as f64;
    let volume_m3 = soup.tablet_space_volume_m3();
    assert!(
        (volume_m3 / expected_m3 - 1.0).abs() < 0.015,
        "{volume_m3:e} against {expected_m3:e}"
    );
}

#[test]
fn a_sphere_feels_the_same_walls_in_the_soup_and_in_the_closed_pan() {
    let closed_mesh = closed_pan();
    let soup = MeshWall::new(soup_of(&closed_mesh), SPHERE_RADIUS_M).expect("enclosed");
    let closed = MeshWall::new(closed_mesh, SPHERE_RADIUS_M).expect("closed");
    let mut rng = ChaCha8Rng::seed_from_u64(29);
    let mut touching = 0;
    for _ in 0..4000 {
        let angle = rng.gen_range(0.0..std::f64::consts::TAU);
        let rho = rng.gen_range(0.020..0.0358);
        let z = rng.gen_range(-0.11..0.11);
        let centre = DVec3::new(rho * angle.cos(), rho * angle.sin(), z);
        if !closed.contains(centre, 0.0, 0.0) {
            continue;
        }
        let contacts = |wall: &MeshWall| {
            let (mut found, mut kept) = (Vec::new(), Vec::new());
            wall.contacts_into(centre, SPHERE_RADIUS_M, &mut found, &mut kept);
            let mut touches: Vec<_> = kept.iter().map(|c| (c.overlap_m, c.normal)).collect();
            touches.sort_by(|a, b| a.0.total_cmp(&b.0));
            touches
        };
        // The same contacts; a triangle turned the other way gives its
        // closest point from its corners in another order, so to rounding.
        let (expected, found) = (contacts(&closed), contacts(&soup));
        assert_eq!(found.len(), expected.len(), "at {centre}");
        for ((overlap, normal), (expected_overlap, expected_normal)) in found.iter().zip(&expected)
        {
            assert!(
                (overlap - expected_overlap).abs() < 1e-15
                    && (*normal - *expected_normal).length() < 1e-12,
                "at {centre}: {found:?} against {expected:?}"
            );
        }
        touching += usize::from(!expected.is_empty());
    }
    assert!(touching > 300, "only {touching} spheres touched a wall");
}

#[test]
fn a_soup_with_a_hole_is_refused_with_where_the_hole_is() {
    let closed = closed_pan();
    let mut holed = soup_of(&closed);
    // Take out the drum's triangles around (0, -R, 50 mm) across 8 mm.
    let hole = DVec3::new(0.0, -0.0358, 0.05);
    holed.triangles.retain(|tri| {
        let centroid = tri
            .iter()
            .map(|&i| holed.vertices[i as usize])
            .sum::<DVec3>()
            / 3.0;
        (centroid - hole).length() > 0.008
    });
    let error = MeshWall::new(holed, SPHERE_RADIUS_M).expect_err("leaks");
    assert!(matches!(error, DemError::PanSpace { .. }), "{error}");
    let message = error.to_string();
    assert!(message.contains("not enclosed"), "{message}");
    // The place named is within a few cells of the hole.
    let near: Vec<f64> = message
        .split("near (")
        .nth(1)
        .and_then(|rest| rest.split(')').next())
        .expect("a place")
        .split(", ")
        .map(|x| x.parse::<f64>().expect("mm") * 1e-3)
        .collect();
    let place = DVec3::new(near[0], near[1], near[2]);
    assert!(
        (place - hole).length() < 0.015,
        "named {place}, hole at {hole}"
    );
    // A point inside walled in: inside the drum's wall material, out of
    // the mesh's bounds.
    let mut outside = soup_of(&closed);
    outside.tablet_side = TabletSide::ReachableFrom(DVec3::new(0.0, 0.0, 1.0));
    let message = MeshWall::new(outside, SPHERE_RADIUS_M)
        .expect_err("out of bounds")
        .to_string();
    assert!(message.contains("pan.mesh_inside"), "{message}");
}

#[test]
fn a_soup_survives_a_checkpoint() {
    let wall = SharedMeshWall(std::sync::Arc::new(
        MeshWall::new(soup_of(&closed_pan()), SPHERE_RADIUS_M).expect("enclosed"),
    ));
    let text = serde_json::to_string(&wall).expect("serialises");
    let back: SharedMeshWall = serde_json::from_str(&text).expect("reads back");
    assert_eq!(back.0.mesh.tablet_side, wall.0.mesh.tablet_side);
    let p = DVec3::new(0.0, -0.03, 0.02);
    assert!(back.0.contains(p, 0.0, 0.0) && wall.0.contains(p, 0.0, 0.0));
}

fn bed(pan: PanConfig, count: usize, rotate_steps: u64) -> Simulation {
    let mut dem = DemConfig::default();
    dem.settle.max_time_s = 0.3;
    let setup = SimulationSetup::single_shape(
        common::seven_sphere_flat_tablet(),
        count,
        pan,
        MaterialsConfig::default(),
        dem,
        11,
    );
    let mut sim = Simulation::new(&setup).expect("valid");
    sim.fill(&mut |_| {}).expect("fills");
    sim.settle(&mut |_| {}).expect("settles");
    sim.start_rotation();
    sim.run_steps(rotate_steps);
    sim
}

/// Both pans written as STL files in mm, read back by `pan.mesh_file`: the
/// soup runs in the engine and its bed moves as the closed pan's.
#[test]
fn a_bed_in_the_soup_moves_as_in_the_closed_pan() {
    let dir = std::env::temp_dir().join(format!("pancoat-soup-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let closed = closed_pan();
    let config = |name: &str, mesh: &PanMesh| {
        let path = dir.join(name);
        write_pan_stl(mesh, &path, 1e3).expect("writes");
        PanConfig {
            mesh_file: Some(path),
            mesh_units: MeshUnits::Mm,
            ..PanConfig::default()
        }
    };
    let soup_pan = config("soup.stl", &soup_of(&closed));
    let closed_pan = config("closed.stl", &closed);
    let steps = 4000;
    let in_soup = bed(soup_pan, 120, steps);
    let in_closed = bed(closed_pan, 120, steps);
    let side = in_soup
        .bed
        .pan
        .mesh_wall()
        .map(|wall| wall.mesh.tablet_side);
    assert!(
        matches!(side, Some(TabletSide::ReachableFrom(_))),
        "the soup was read as {side:?}"
    );
    assert!(in_soup.all_inside(0.0), "a tablet left the soup");
    let mean = |sim: &Simulation| {
        sim.bed.tablets.position.iter().copied().sum::<DVec3>() / sim.bed.tablets.len() as f64
    };
    let gap = (mean(&in_soup) - mean(&in_closed)).length();
    assert!(gap < 1e-4, "centres of mass {gap:e} m apart");
    std::fs::remove_dir_all(&dir).ok();
}
