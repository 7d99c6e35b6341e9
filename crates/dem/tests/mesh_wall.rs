//! Mesh walls in the engine: the grid finds every touching triangle, the
//! cells know the tablets' space, a sphere in a baffle's corner feels both
//! surfaces, and a bed in a fine mesh of the study's cylinder behaves as in
//! the exact one.

mod common;

use std::f64::consts::FRAC_1_SQRT_2;

use glam::DVec3;
use pancoat_dem::law::contact::effective_radius;
use pancoat_dem::law::material::mix;
use pancoat_dem::walls::mesh_contact::{closest_point, sphere_mesh_contacts};
use pancoat_dem::walls::mesh_wall::{MeshWall, NearbyTriangles};
use pancoat_dem::{
    DemConfig, DemError, MaterialsConfig, PanConfig, Preset, ShapeTemplate, Simulation,
    SimulationSetup, WallModel,
};
use pancoat_geometry::builtin_tablet;
use pancoat_geometry::pan::{study_pan, Baffles, PanEnd, PanMesh, PanShape};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

const SPHERE_RADIUS_M: f64 = 0.0015;

fn baffled_mesh() -> PanMesh {
    PanShape {
        end: PanEnd::Dished { depth_m: 0.012 },
        baffles: Some(Baffles {
            count: 4,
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

/// Whether a point of the tablets' space of the baffled pan, by geometry
/// alone: inside the drum's cylinder part and not within a baffle's
/// straight slab (the test keeps away from ends and tilted baffle tips).
fn random_point_near_the_wall(rng: &mut ChaCha8Rng) -> DVec3 {
    let angle = rng.gen_range(0.0..std::f64::consts::TAU);
    let rho = rng.gen_range(0.024..0.038);
    let z = rng.gen_range(-0.085..0.085);
    DVec3::new(rho * angle.cos(), rho * angle.sin(), z)
}

#[test]
fn the_grid_lists_every_triangle_a_sphere_touches() {
    let mesh = baffled_mesh();
    let wall = MeshWall::new(mesh.clone(), SPHERE_RADIUS_M).expect("a closed pan makes a wall");
    let triangles = wall.triangles().to_vec();
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let mut touching = 0;
    for _ in 0..4000 {
        let centre = random_point_near_the_wall(&mut rng);
        let all = sphere_mesh_contacts(centre, SPHERE_RADIUS_M, &triangles, 0..triangles.len());
        let (mut found, mut kept) = (Vec::new(), Vec::new());
        wall.contacts_into(centre, SPHERE_RADIUS_M, &mut found, &mut kept);
        assert_eq!(all, kept, "at {centre}");
        touching += usize::from(!all.is_empty());
    }
    assert!(touching > 300, "only {touching} spheres touched a wall");
}

/// Spheres that wander near the walls of the baffled pan (steps of up to
/// 6 % of the radius, drifting outwards), their contacts found from the
/// triangles each keeps near it, listed again only when it has moved far
/// enough: the same contacts, to the last bit, as from every triangle, at
/// every step; spheres of several sizes up to the wall's largest share one
/// list each as they would in a bed renumbered between steps.
#[test]
fn triangles_kept_near_a_moving_sphere_give_the_contacts_of_all_triangles() {
    let mesh = baffled_mesh();
    let wall = MeshWall::new(mesh.clone(), SPHERE_RADIUS_M).expect("a closed pan makes a wall");
    let triangles = wall.triangles().to_vec();
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    let (mut found, mut kept) = (Vec::new(), Vec::new());
    let (mut touching, mut steps) = (0, 0);
    for walker in 0..200 {
        let mut nearby = NearbyTriangles::default();
        let mut centre = random_point_near_the_wall(&mut rng);
        for step in 0..300 {
            // A sphere of another size takes the list over now and then.
            let radius_m = if (walker + step / 50) % 3 == 0 {
                0.6 * SPHERE_RADIUS_M
            } else {
                SPHERE_RADIUS_M
            };
            let outward = DVec3::new(centre.x, centre.y, 0.0).normalize_or_zero();
            let wander = DVec3::new(
                rng.gen_range(-1.0..1.0),
                rng.gen_range(-1.0..1.0),
                rng.gen_range(-1.0..1.0),
            );
            centre += 0.06 * SPHERE_RADIUS_M * (wander + 0.3 * outward).normalize_or_zero();
            let all = sphere_mesh_contacts(centre, radius_m, &triangles, 0..triangles.len());
            wall.contacts_near_into(centre, radius_m, &mut nearby, &mut found, &mut kept);
            assert_eq!(all, kept, "walker {walker} step {step} at {centre}");
            touching += usize::from(!all.is_empty());
            steps += 1;
        }
    }
    assert!(
        touching > steps / 10,
        "only {touching} of {steps} positions touched a wall"
    );
}

/// The wall candidates' test, `MeshWall::may_come_within`, against the
/// distance to the nearest of all triangles: never "no" for a point that
/// close, at distances within and beyond the grid's reach; and "no" for
/// most points well inside the pan (a test that always said "yes" would
/// list every sphere).
#[test]
fn the_mesh_is_never_closer_than_the_candidates_test_allows() {
    let mesh = baffled_mesh();
    let wall = MeshWall::new(mesh.clone(), SPHERE_RADIUS_M).expect("a closed pan makes a wall");
    let triangles = wall.triangles();
    let nearest_m = |p: DVec3| {
        triangles
            .iter()
            .map(|t| (closest_point(t, p).0 - p).length())
            .fold(f64::INFINITY, f64::min)
    };
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let (mut far, mut excluded) = (0, 0);
    for _ in 0..3000 {
        let angle = rng.gen_range(0.0..std::f64::consts::TAU);
        let rho = rng.gen_range(0.0..0.040);
        let z = rng.gen_range(-0.090..0.090);
        let p = DVec3::new(rho * angle.cos(), rho * angle.sin(), z);
        let nearest = nearest_m(p);
        for distance_m in [0.5, 1.0, 1.2, 1.5, 3.0, 6.0].map(|f| f * SPHERE_RADIUS_M) {
            let may = wall.may_come_within(p, distance_m);
            assert!(
                may || nearest >= distance_m,
                "at {p}: a triangle {nearest:e} m away, but none within {distance_m:e} m"
            );
            if nearest > 2.0 * distance_m + 4.0 * wall.reach_m() {
                far += 1;
                excluded += usize::from(!may);
            }
        }
    }
    assert!(far > 1000, "only {far} far cases");
    assert!(
        excluded * 10 > far * 9,
        "only {excluded} of {far} far points excluded"
    );
}

/// A sphere at rest in the air, away from the walls, with no gravity: the
/// bed alone never asks for a new list, but the pan's turn does, so the
/// next baffle to come round meets the sphere and carries it along instead
/// of passing through it.
#[test]
fn a_turning_baffle_meets_a_sphere_at_rest() {
    let sim = sphere_met_by_a_baffle(DemConfig::default());
    // Without the inner list, and with a thin one inside a thick skin (the
    // lists built again only after the baffle has come 0.9 radii closer),
    // it is met alike: the sphere's candidates are sorted by its motion in
    // the pan's frame, where the baffle stands still and the sphere moves.
    for (skin, share) in [(None, 0.0), (None, 0.05), (Some(2.0), 0.05)] {
        let dem = DemConfig {
            skin_fraction: skin,
            inner_skin_share: Some(share),
            ..DemConfig::default()
        };
        let other = sphere_met_by_a_baffle(dem);
        assert!(
            other.bed.tablets == sim.bed.tablets,
            "skin {skin:?}, share {share}: the sphere differs"
        );
    }
}

/// A sphere at rest in the air, without gravity, in the baffled pan that
/// turns a quarter turn: the next baffle meets it and carries it along.
fn sphere_met_by_a_baffle(dem: DemConfig) -> Simulation {
    let shape = ShapeTemplate::sphere(SPHERE_RADIUS_M, 1300.0).expect("sphere");
    let mut setup =
        SimulationSetup::single_shape(shape, 0, baffled_pan(), MaterialsConfig::default(), dem, 1);
    setup.gravity_m_s2 = DVec3::ZERO;
    let mut sim = Simulation::new(&setup).expect("valid");
    // 31 mm from the axis, inside the baffles' 8 mm (the wall at 35.8 mm),
    // half way between two baffles (at 0 and -90 degrees, 20 degrees
    // tilted): more than the skin from every wall.
    let start = 0.031 * DVec3::new(FRAC_1_SQRT_2, -FRAC_1_SQRT_2, 0.0);
    assert!(sim
        .bed
        .pan
        .contains(start, SPHERE_RADIUS_M, 2.0 * SPHERE_RADIUS_M));
    common::add(&mut sim, start, DVec3::ZERO, DVec3::ZERO);
    sim.refresh();
    sim.start_rotation();
    let omega = sim.bed.pan.omega_rad_s;
    // A quarter turn brings the next of the 4 baffles round.
    let quarter_turn_steps = (0.5 * std::f64::consts::PI / omega / sim.model.dt_s).ceil() as u64;
    let mut fastest = 0.0f64;
    for _ in 0..quarter_turn_steps / 100 {
        sim.run_steps(100);
        fastest = fastest.max(sim.bed.tablets.velocity[0].length());
    }
    let baffle_speed = omega * 0.031;
    assert!(
        fastest > 0.5 * baffle_speed,
        "the sphere reached {fastest:e} m/s, the baffle moves at {baffle_speed:e} m/s"
    );
    assert!(
        sim.all_inside(0.0),
        "the sphere went into a baffle or the wall"
    );
    sim
}

#[test]
fn cells_and_points_know_the_tablets_space() {
    let mesh = baffled_mesh();
    let wall = MeshWall::new(mesh.clone(), SPHERE_RADIUS_M).expect("a closed pan makes a wall");
    assert!(wall.has_room());
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let (mut inside, mut outside) = (0, 0);
    for _ in 0..3000 {
        let p = DVec3::new(
            rng.gen_range(-0.04..0.04),
            rng.gen_range(-0.04..0.04),
            rng.gen_range(-0.095..0.095),
        );
        // The reference: the winding number over every triangle.
        let expected = mesh.in_tablet_space(p);
        assert_eq!(wall.contains(p, 0.0, 0.0), expected, "at {p}");
        if expected {
            inside += 1;
        } else {
            outside += 1;
        }
    }
    assert!(
        inside > 1000 && outside > 500,
        "{inside} inside, {outside} outside"
    );
    // The winding number itself against the geometry: the axis is in the
    // pan, a point beyond the wall is not, nor the middle of a baffle.
    assert!(mesh.in_tablet_space(DVec3::ZERO));
    assert!(!mesh.in_tablet_space(DVec3::new(0.0, 0.037, 0.0)));
    let in_baffle = DVec3::new(0.0358 - 0.004, 0.0, 0.0);
    assert!(!mesh.in_tablet_space(in_baffle));
    assert!((mesh.winding_number(DVec3::new(0.0, -0.01, 0.02)) + 1.0).abs() < 1e-9);
}

#[test]
fn a_sphere_in_the_corner_of_a_baffle_and_the_wall_feels_both() {
    let shape = PanShape {
        baffles: Some(Baffles {
            count: 4,
            height_m: 0.008,
            thickness_m: 0.002,
            angle_deg: 0.0,
            end_gap_m: 0.002,
        }),
        ..study_pan()
    };
    let wall = MeshWall::new(shape.mesh(128).expect("meshes"), SPHERE_RADIUS_M).expect("wall");
    // The baffle at polar angle 0 fills |y| < 1 mm from x = 27.8 mm out to
    // the wall; a sphere pressed into the corner on its +y side, 5 um into
    // the baffle's face and into the wall.
    let depth = 5e-6;
    let y = 0.001 + SPHERE_RADIUS_M - depth;
    let rho = 0.0358 - SPHERE_RADIUS_M + depth;
    let centre = DVec3::new((rho * rho - y * y).sqrt(), y, 0.01);
    let (mut found, mut kept) = (Vec::new(), Vec::new());
    wall.contacts_into(centre, SPHERE_RADIUS_M, &mut found, &mut kept);
    assert_eq!(kept.len(), 2, "{kept:#?}");
    let baffle = kept.iter().find(|c| c.normal.dot(DVec3::Y) > 0.999);
    let drum = kept
        .iter()
        .find(|c| c.normal.dot(-centre.truncate().normalize().extend(0.0)) > 0.999);
    let (baffle, drum) = (baffle.expect("the baffle's face"), drum.expect("the wall"));
    assert!((baffle.overlap_m - depth).abs() < 1e-9, "{baffle:?}");
    // The facets of the drum sag by at most R (1 - cos(pi / 128)) = 11 um.
    assert!(
        drum.overlap_m > 0.0 && drum.overlap_m < depth + 1.1e-5,
        "{drum:?}"
    );
}

fn mesh_cylinder(segments: usize) -> PanConfig {
    PanConfig {
        walls: Some(WallModel::Mesh),
        mesh_segments: segments,
        ..PanConfig::default()
    }
}

/// A single sphere resting on the floor of a meshed cylinder: the Hertz
/// static overlap `(m g / (4/3 E* sqrt(R)))^(2/3)` below the facet it lies
/// on, and it stays at rest.
#[test]
fn sphere_at_rest_on_a_mesh_floor_sits_at_the_hertz_overlap() {
    let shape = ShapeTemplate::sphere(SPHERE_RADIUS_M, 1300.0).expect("sphere");
    let mass = shape.mass_kg;
    let dem = DemConfig {
        preset: Preset::Quick,
        time_step_s: Some(1e-5),
        ..DemConfig::default()
    };
    // 126 facets: a facet's middle (at 2 pi (94 + 1/2) / 126 = 3 pi / 2),
    // not an edge, at the bottom.
    let pan = mesh_cylinder(126);
    let setup = SimulationSetup::single_shape(shape, 0, pan, MaterialsConfig::default(), dem, 1);
    let (tablet, wall) = setup.scaled_materials();
    let law = mix(&tablet, &wall, &setup.materials.tablet_pan);
    let mut sim = Simulation::new(&setup).expect("valid");
    let expected = (mass * 9.81
        / (4.0 / 3.0
            * law.youngs_eff_pa
            * effective_radius(SPHERE_RADIUS_M, f64::INFINITY).sqrt()))
    .powf(2.0 / 3.0);
    // The facet's plane at the bottom lies at R cos(pi / 126) below the axis.
    let floor = -0.0358 * (std::f64::consts::PI / 126.0).cos();
    let start = DVec3::new(0.0, floor + SPHERE_RADIUS_M - expected, 0.0);
    common::add(&mut sim, start, DVec3::ZERO, DVec3::ZERO);
    sim.refresh();
    sim.run_steps(50_000);
    let position = sim.bed.tablets.position[0];
    let overlap = floor + SPHERE_RADIUS_M - position.y;
    assert!(
        (overlap / expected - 1.0).abs() < 0.01,
        "overlap {overlap:e} vs {expected:e}"
    );
    assert!(
        (position - start).length() < 0.01 * expected,
        "moved to {position}"
    );
    assert!(sim.bed.tablets.velocity[0].length() < 1e-6);
}

fn flat_tablet() -> ShapeTemplate {
    let tablet = builtin_tablet("flat")
        .expect("flat")
        .build()
        .expect("builds");
    ShapeTemplate::from_tablet(&tablet, None, 1300.0).expect("template")
}

fn bed(pan: PanConfig, count: usize, rotate_steps: u64) -> Simulation {
    bed_with(pan, count, rotate_steps, DemConfig::default())
}

fn bed_with(pan: PanConfig, count: usize, rotate_steps: u64, mut dem: DemConfig) -> Simulation {
    dem.settle.max_time_s = 0.3;
    let setup = SimulationSetup::single_shape(
        flat_tablet(),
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

fn baffled_pan() -> PanConfig {
    PanConfig {
        baffles: 4,
        ..PanConfig::default()
    }
}

#[test]
fn a_baffled_bed_is_the_same_for_one_and_two_threads_and_after_a_reload() {
    let run_with = |threads| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .expect("pool");
        pool.install(|| bed(baffled_pan(), 100, 1500))
    };
    let (mut one, two) = (run_with(1), run_with(2));
    assert!(one.bed.tablets == two.bed.tablets, "tablet states differ");
    assert!(
        one.bed.mesh_history == two.bed.mesh_history,
        "wall histories differ"
    );
    assert!(
        one.bed.mesh_history.iter().any(|h| h.count > 0),
        "no wall contact"
    );
    assert!(one.all_inside(0.0), "a tablet left the pan");
    let text = serde_json::to_string(&one).expect("serialises");
    let mut resumed: Simulation = serde_json::from_str(&text).expect("reads back");
    one.run_steps(300);
    resumed.run_steps(300);
    assert!(
        one.bed.tablets == resumed.bed.tablets,
        "the reloaded state went its own way"
    );
}

/// The inner list leaves out of each step's wall contacts the candidates
/// beyond its skin of the turning mesh: a baffled bed without it, with a
/// thin one (made again every few steps) and with the default is the same
/// to the bit.
#[test]
fn a_baffled_bed_does_not_depend_on_the_inner_skin() {
    let run_with = |share| {
        let dem = DemConfig {
            inner_skin_share: Some(share),
            ..DemConfig::default()
        };
        bed_with(baffled_pan(), 100, 1500, dem)
    };
    let without = run_with(0.0);
    assert!(
        without.bed.mesh_history.iter().any(|h| h.count > 0),
        "no wall contact"
    );
    for share in [0.05, DemConfig::default().inner_skin_share()] {
        let with = run_with(share);
        assert!(
            with.bed.tablets == without.bed.tablets,
            "share {share}: tablets differ"
        );
        assert!(
            with.bed.mesh_history == without.bed.mesh_history,
            "share {share}: wall histories differ"
        );
    }
}

/// The turning baffles carry the bed: the pan's angle advances with its
/// speed, and the tablets against the rising side are lifted higher than in
/// the plain pan.
#[test]
fn baffles_turn_with_the_pan_and_lift_the_bed() {
    let steps = 40_000; // 1 s at the quick preset's 2.5e-5 s
    let baffled = bed(baffled_pan(), 150, steps);
    let omega = PanConfig::default().omega_rad_s();
    let turned = omega * steps as f64 * 2.5e-5;
    assert!((baffled.bed.pan.angle_rad - turned).abs() < 1e-9 * turned);
    let plain = bed(PanConfig::default(), 150, steps);
    let highest = |sim: &Simulation| {
        sim.bed
            .tablets
            .position
            .iter()
            .map(|p| p.y)
            .fold(f64::MIN, f64::max)
    };
    assert!(
        highest(&baffled) > highest(&plain),
        "baffled {} plain {}",
        highest(&baffled),
        highest(&plain)
    );
}

#[test]
fn walls_that_cannot_hold_tablets_are_refused_before_any_work() {
    let exact_with_baffles = PanConfig {
        walls: Some(WallModel::Exact),
        baffles: 2,
        ..PanConfig::default()
    };
    let tall = PanConfig {
        baffles: 4,
        baffle_height_mm: 30.0,
        ..PanConfig::default()
    };
    let missing = PanConfig {
        mesh_file: Some("no/such/pan.stl".into()),
        ..PanConfig::default()
    };
    let setup = |pan| {
        SimulationSetup::single_shape(
            flat_tablet(),
            10,
            pan,
            MaterialsConfig::default(),
            DemConfig::default(),
            1,
        )
    };
    let message = |pan| {
        Simulation::new(&setup(pan))
            .expect_err("refused")
            .to_string()
    };
    assert!(message(exact_with_baffles).contains("walls = \"mesh\""));
    assert!(message(tall).contains("pan.baffle_height_mm"));
    let missing = Simulation::new(&setup(missing)).expect_err("refused");
    assert!(matches!(missing, DemError::PanMesh { .. }), "{missing}");
    assert!(
        missing.to_string().contains("no/such/pan.stl")
            || format!("{:?}", missing).contains("no/such/pan.stl")
    );
}

/// The angle of the bed's centre of mass from the downward vertical,
/// towards the rising wall (+x), degrees.
fn com_angle_deg(sim: &Simulation) -> f64 {
    let n = sim.bed.tablets.len() as f64;
    let com = sim.bed.tablets.position.iter().copied().sum::<DVec3>() / n;
    com.x.atan2(-com.y).to_degrees()
}

/// A bed in a fine mesh of the study's cylinder (256 facets round) rolls
/// as in the exact cylinder: the mean angle of its centre of mass over
/// 1.5 s of rotation (after 0.5 s) agrees within 2 degrees (two standard
/// errors of such a mean, from the ~1.7 degree frame-to-frame scatter of a
/// rolling bed with about 10 independent frames per second; a pan with
/// baffles instead lifts the bed by more, see the test above).
#[test]
fn a_fine_mesh_cylinder_rolls_the_bed_as_the_exact_one() {
    let mean_angle = |pan: PanConfig| {
        let mut sim = bed(pan, 300, 20_000);
        let mut angles = Vec::new();
        for _ in 0..30 {
            sim.run_steps(2_000);
            angles.push(com_angle_deg(&sim));
        }
        angles.iter().sum::<f64>() / angles.len() as f64
    };
    let exact = mean_angle(PanConfig::default());
    let mesh = mean_angle(mesh_cylinder(256));
    assert!(exact > 20.0, "the bed does not roll: {exact} deg");
    assert!(
        (exact - mesh).abs() < 2.0,
        "exact {exact:.2} deg, mesh {mesh:.2} deg"
    );
}
