//! The engine as a whole: tablets in the pan.

mod common;

use glam::DVec3;
use pancoat_dem::law::contact::effective_radius;
use pancoat_dem::law::material::mix;
use pancoat_dem::{
    DemConfig, DemError, MaterialsConfig, PairCoefficients, PanConfig, Preset, ShapeTemplate,
    Simulation, SimulationSetup,
};
use pancoat_geometry::builtin_tablet;

fn quick_setup(count: usize, dem: DemConfig) -> SimulationSetup {
    SimulationSetup::single_shape(
        common::seven_sphere_flat_tablet(),
        count,
        PanConfig::default(),
        MaterialsConfig::default(),
        dem,
        11,
    )
}

/// A single sphere resting on the pan floor: Hertz static overlap
/// `(m g / (4/3 E* sqrt(R)))^(2/3)`, and it stays at rest.
#[test]
fn sphere_at_rest_on_the_floor_stays_at_rest_at_the_hertz_overlap() {
    let radius = 0.0015;
    let shape = ShapeTemplate::sphere(radius, 1300.0).expect("sphere");
    let mass = shape.mass_kg;
    let mut setup = SimulationSetup::single_shape(
        shape,
        0,
        PanConfig::default(),
        MaterialsConfig::default(),
        DemConfig {
            preset: Preset::Quick,
            ..DemConfig::default()
        },
        1,
    );
    setup.dem.time_step_s = Some(1e-5);
    let (tablet, pan) = setup.scaled_materials();
    let law = mix(&tablet, &pan, &setup.materials.tablet_pan);
    let mut sim = Simulation::new(&setup).expect("valid");
    let floor = -PanConfig::default().radius_m();
    let expected = (mass * 9.81
        / (4.0 / 3.0 * law.youngs_eff_pa * effective_radius(radius, f64::INFINITY).sqrt()))
    .powf(2.0 / 3.0);
    let start = DVec3::new(0.0, floor + radius - expected, 0.0);
    common::add(&mut sim, start, DVec3::ZERO, DVec3::ZERO);
    sim.refresh();
    sim.run_steps(100_000);
    let position = sim.bed.tablets.position[0];
    let overlap = floor + radius - position.y;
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

/// A flat tablet laid on the floor comes to rest and stays there.
#[test]
fn tablet_on_the_floor_stays_at_rest() {
    let mut sim = Simulation::new(&quick_setup(0, DemConfig::default())).expect("valid");
    let floor = -PanConfig::default().radius_m();
    let lying = glam::DQuat::from_rotation_x(std::f64::consts::FRAC_PI_2);
    let pose = pancoat_geometry::Pose {
        position: DVec3::new(0.0, floor + 0.0025, 0.0),
        orientation: lying,
    };
    sim.add_tablet(0, pose, DVec3::ZERO, DVec3::ZERO);
    sim.refresh();
    sim.run_steps(20_000);
    let rested = sim.bed.tablets.position[0];
    sim.run_steps(20_000);
    let drift = (sim.bed.tablets.position[0] - rested).length();
    assert!(drift < 1e-6, "drifted {drift:e} m");
    assert!(
        sim.bed.tablets.velocity[0].length() < 1e-4,
        "{}",
        sim.bed.tablets.velocity[0]
    );
    assert!(sim.all_inside(1e-4));
}

/// 60 flat tablets filled into the pan with the given pair coefficients
/// (dt 2e-6 s), and their total energy: kinetic plus potential (gravity,
/// from the pan floor) plus the Hertz springs' `8/15 E* sqrt(R*) delta^(5/2)`.
fn energy_bed(pair: PairCoefficients) -> (Simulation, impl Fn(&Simulation) -> f64) {
    let mut setup = quick_setup(60, DemConfig::default());
    setup.materials.tablet_tablet = pair;
    setup.materials.tablet_pan = pair;
    setup.dem.time_step_s = Some(2e-6);
    let mut sim = Simulation::new(&setup).expect("valid");
    sim.fill(&mut |_| {}).expect("fills");
    let floor_energy: f64 =
        sim.bed.tablets.mass.iter().sum::<f64>() * 9.81 * PanConfig::default().radius_m();
    let total = move |s: &Simulation| {
        s.kinetic_energy() + s.potential_energy() + s.elastic_energy() + floor_energy
    };
    (sim, total)
}

/// With e = 1 and mu = 0 the contacts are conservative: the total energy
/// stays within 1e-3 of the start.
#[test]
fn elastic_frictionless_bed_conserves_energy() {
    let (mut sim, total) = energy_bed(PairCoefficients {
        friction: 0.0,
        restitution: 1.0,
    });
    let start = total(&sim);
    let mut max_kinetic: f64 = 0.0;
    for _ in 0..100 {
        sim.run_steps(1000);
        max_kinetic = max_kinetic.max(sim.kinetic_energy());
        let error = (total(&sim) - start).abs() / start;
        assert!(
            error < 1e-3,
            "relative energy error {error:e} at t = {}",
            sim.bed.time_s
        );
    }
    assert!(
        max_kinetic > 0.1 * start,
        "the tablets fell and bounced: {max_kinetic:e} of {start:e}"
    );
    assert!(sim.diagnostics().contacts > 0 || max_kinetic > 0.0);
}

/// With friction (mu 0.74) the contacts only dissipate: with elastic
/// normal contacts (e = 1) and with the study's e = 0.74, the total energy
/// never rises between samples by more than 1e-4 of the start (the
/// tangential springs' small stored energy is not counted; the largest rise
/// seen is 4e-6), and the bed loses energy overall.
#[test]
fn frictional_bed_only_dissipates_energy() {
    for restitution in [1.0, 0.74] {
        let (mut sim, total) = energy_bed(PairCoefficients {
            friction: 0.74,
            restitution,
        });
        let start = total(&sim);
        let mut previous = start;
        let mut largest_rise: f64 = 0.0;
        for _ in 0..100 {
            sim.run_steps(1000);
            let now = total(&sim);
            largest_rise = largest_rise.max((now - previous) / start);
            previous = now;
        }
        assert!(
            largest_rise < 1e-4,
            "e {restitution}: energy rose by {largest_rise:e} of the start"
        );
        assert!(
            previous < 0.9 * start,
            "e {restitution}: friction dissipated too little: {previous:e} of {start:e}"
        );
    }
}

fn short_run() -> Simulation {
    let mut setup = quick_setup(120, DemConfig::default());
    setup.dem.settle.max_time_s = 0.3;
    let mut sim = Simulation::new(&setup).expect("valid");
    sim.fill(&mut |_| {}).expect("fills");
    sim.settle(&mut |_| {}).expect("settles");
    sim.start_rotation();
    sim.run_steps(2000);
    sim
}

#[test]
fn one_and_two_threads_give_identical_states() {
    let run_with = |threads| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .expect("pool");
        pool.install(short_run)
    };
    let (one, two) = (run_with(1), run_with(2));
    assert!(one.diagnostics().contacts > 20, "{:?}", one.diagnostics());
    assert!(one.bed.tablets == two.bed.tablets, "tablet states differ");
    assert!(
        one.bed.neighbours == two.bed.neighbours,
        "contact histories differ"
    );
    assert!(
        one.bed.wall_history == two.bed.wall_history,
        "wall histories differ"
    );
}

#[test]
fn serialised_state_resumes_bit_identically() {
    let mut sim = short_run();
    let text = serde_json::to_string(&sim).expect("serialises");
    let mut resumed: Simulation = serde_json::from_str(&text).expect("reads back");
    sim.run_steps(300);
    resumed.run_steps(300);
    assert!(
        sim.bed.tablets == resumed.bed.tablets,
        "tablet states differ"
    );
    assert!(
        sim.bed.neighbours == resumed.bed.neighbours,
        "contact histories differ"
    );
}

/// Fills and settles a bed; with `stop_at`, the state serialised at that
/// call of the interval callback (counted over filling and settling) is read
/// back and filled and settled again from there, as `pancoat resume` does.
/// 120 tablets filled and settled for at most 0.3 s.
fn preparation_setup() -> SimulationSetup {
    let mut setup = quick_setup(120, DemConfig::default());
    setup.dem.settle.max_time_s = 0.3;
    setup
}

fn prepared_bed(stop_at: Option<usize>) -> Simulation {
    let mut sim = Simulation::new(&preparation_setup()).expect("valid");
    let mut calls = 0;
    let mut saved = None;
    let mut observe = |s: &Simulation| {
        calls += 1;
        if Some(calls) == stop_at {
            saved = Some(serde_json::to_string(s).expect("serialises"));
        }
    };
    sim.fill(&mut observe).expect("fills");
    sim.settle(&mut observe).expect("settles");
    let Some(text) = saved else {
        return sim;
    };
    let mut resumed: Simulation = serde_json::from_str(&text).expect("reads back");
    if resumed.drivers.stage == pancoat_dem::Stage::Fill {
        resumed.fill(&mut |_| {}).expect("fills");
    }
    resumed.settle(&mut |_| {}).expect("settles");
    resumed
}

#[test]
fn filling_and_settling_continue_bit_identically_from_a_saved_state() {
    let whole = prepared_bed(None);
    let mut calls = 0;
    let mut stages = Vec::new();
    let mut count = Simulation::new(&preparation_setup()).expect("valid");
    let mut observe = |s: &Simulation| {
        calls += 1;
        stages.push(s.drivers.stage);
    };
    count.fill(&mut observe).expect("fills");
    count.settle(&mut observe).expect("settles");
    let first_settle = stages
        .iter()
        .position(|s| *s == pancoat_dem::Stage::Settle)
        .expect("settling has intervals")
        + 1;
    // Mid-filling (a batch's fall cut), the last filling call, the first
    // and a later settling call.
    for stop in [2, first_settle - 1, first_settle, calls - 1] {
        assert_same_bed(&whole, &prepared_bed(Some(stop)), stop);
    }
}

/// The tablets, contact histories and step count of `other` are those of
/// `whole` (a bed stopped at observer call `stop` and gone on).
fn assert_same_bed(whole: &Simulation, other: &Simulation, stop: usize) {
    assert!(
        whole.bed.tablets == other.bed.tablets,
        "stopped at call {stop}: tablets differ"
    );
    assert!(
        whole.bed.neighbours == other.bed.neighbours,
        "stopped at call {stop}: contact histories differ"
    );
    assert_eq!(
        whole.bed.step_count, other.bed.step_count,
        "stopped at call {stop}"
    );
}

/// A stop asked for by the observer (Ctrl-C in Python) ends filling or
/// settling right after that call, and calling them again goes on to the
/// bed of an uninterrupted run.
#[test]
fn a_stop_request_ends_filling_and_settling_where_they_can_go_on() {
    let whole = prepared_bed(None);
    let setup = preparation_setup();
    let mut total_calls = 0;
    let mut count = Simulation::new(&setup).expect("valid");
    count.fill(&mut |_| total_calls += 1).expect("fills");
    let fill_calls = total_calls;
    count.settle(&mut |_| total_calls += 1).expect("settles");
    for stop_at in [2, fill_calls + 2] {
        let mut sim = Simulation::new(&setup).expect("valid");
        let stop = sim.stop_request();
        let mut calls = 0;
        let mut observe = |_: &Simulation| {
            calls += 1;
            if calls == stop_at {
                stop.request();
            }
        };
        let outcome = sim
            .fill(&mut observe)
            .and_then(|()| sim.settle(&mut observe));
        assert!(
            matches!(outcome, Err(DemError::Stopped { .. })),
            "stop at call {stop_at} of {total_calls}: {outcome:?}"
        );
        assert_eq!(calls, stop_at, "stopped right after the asking call");
        if sim.drivers.stage == pancoat_dem::Stage::Fill {
            sim.fill(&mut |_| {}).expect("fills");
        }
        sim.settle(&mut |_| {}).expect("settles");
        assert_same_bed(&whole, &sim, stop_at);
    }
}

#[test]
fn invalid_parameters_are_refused_with_the_key() {
    let mut setup = quick_setup(10, DemConfig::default());
    setup.materials.tablet_tablet.restitution = 1.5;
    let error = Simulation::new(&setup).expect_err("restitution 1.5");
    assert!(
        error
            .to_string()
            .contains("materials.tablet_tablet.restitution"),
        "{error}"
    );

    let mut setup = quick_setup(10, DemConfig::default());
    setup.materials.tablet_pan.friction = -0.1;
    assert!(Simulation::new(&setup)
        .expect_err("negative friction")
        .to_string()
        .contains("tablet_pan.friction"));

    let mut setup = quick_setup(10, DemConfig::default());
    setup.pan.radius_mm = 0.0;
    assert!(Simulation::new(&setup)
        .expect_err("radius 0")
        .to_string()
        .contains("pan.radius_mm"));

    let setup = quick_setup(5000, DemConfig::default());
    assert!(matches!(
        Simulation::new(&setup),
        Err(DemError::TooManyTablets { .. })
    ));

    let mut setup = quick_setup(10, DemConfig::default());
    setup.dem.time_step_s = Some(1e-3);
    let error = Simulation::new(&setup).expect_err("dt too large");
    assert!(
        matches!(error, DemError::TimeStepTooLarge { .. }),
        "{error}"
    );
    assert!(error.to_string().contains("largest allowed"), "{error}");
}

/// The study's time step 1e-6 s at E = 5 GPa is accepted for every
/// built-in tablet, and 1e-5 s is refused.
#[test]
fn paper_preset_time_step_is_accepted() {
    for name in ["biconvex", "flat", "ellipse", "star"] {
        let tablet = builtin_tablet(name)
            .expect("builtin")
            .build()
            .expect("builds");
        let shape = ShapeTemplate::from_tablet(&tablet, None, 1300.0).expect("template");
        let dem = DemConfig {
            preset: Preset::Paper,
            ..DemConfig::default()
        };
        let setup = SimulationSetup::single_shape(
            shape,
            1000,
            PanConfig::default(),
            MaterialsConfig::default(),
            dem,
            1,
        );
        let scales = setup.validate().unwrap_or_else(|e| panic!("{name}: {e}"));
        assert!(
            scales.max_time_step_s >= 1e-6 && scales.max_time_step_s < 1e-5,
            "{name}: {scales:?}"
        );
    }
}

/// 1000 study tablets, quick preset, 10 s of rotation: no tablet leaves.
#[test]
#[ignore = "heavy: run with --ignored (about 5 minutes in release on 2 cores)"]
fn no_tablet_leaves_the_rotating_pan() {
    let mut sim = Simulation::new(&quick_setup(1000, DemConfig::default())).expect("valid");
    sim.fill(&mut |_| {}).expect("fills");
    sim.settle(&mut |_| {}).expect("settles");
    sim.start_rotation();
    let per_second = (1.0 / sim.model.dt_s).round() as u64;
    for second in 0..10 {
        for _ in 0..20 {
            sim.run_steps(per_second / 20);
            assert!(
                sim.all_inside(1e-4),
                "a sphere left the pan in second {second}"
            );
        }
        assert!(sim.diagnostics().max_overlap_ratio < 0.2);
    }
}

/// Poses map the tablet MESH frame to the world: the clump's spheres, given
/// in the mesh frame by the geometry library, land on the engine's spheres.
#[test]
fn poses_map_the_mesh_frame_to_the_world() {
    let tablet = builtin_tablet("ellipse")
        .expect("ellipse")
        .build()
        .expect("builds");
    let shape = ShapeTemplate::from_tablet(&tablet, None, 1300.0).expect("template");
    let setup = SimulationSetup::single_shape(
        shape,
        20,
        PanConfig::default(),
        MaterialsConfig::default(),
        DemConfig::default(),
        5,
    );
    let mut sim = Simulation::new(&setup).expect("valid");
    sim.fill(&mut |_| {}).expect("fills");
    sim.run_steps(500);
    for t in 0..sim.bed.tablets.len() {
        let pose = sim.pose(t);
        let first = sim.bed.tablets.sphere_range(t).start;
        for (k, sphere) in tablet.clump.spheres.iter().enumerate() {
            let world = pose.transform_point(sphere.centre);
            let engine = sim.bed.spheres.position[first + k];
            assert!(
                (world - engine).length() < 1e-12,
                "tablet {t} sphere {k}: {world} vs {engine}"
            );
        }
    }
}

/// A bed settled at the quick stiffness, carried over to 100 times that
/// stiffness: the deepest overlap shrinks as `E^(-2/3)` (by about 21x; the
/// test asks 10x), no tablet leaves the pan, the bed is settled and has
/// hardly moved (98 % of the tablets within 0.2 mm, none beyond 2 mm).
#[test]
fn settled_bed_carries_over_to_a_stiffer_contact() {
    let setup = quick_setup(100, DemConfig::default());
    let mut sim = Simulation::new(&setup).expect("valid");
    sim.fill(&mut |_| {}).expect("fills");
    assert!(
        sim.settle(&mut |_| {}).expect("no guard trips"),
        "the soft bed settles"
    );
    let soft = sim.diagnostics().max_overlap_ratio;
    let before = sim.bed.tablets.position.clone();

    let mut stiff = setup.clone();
    stiff.dem.stiffness_scale = Some(0.1);
    stiff.dem.time_step_s = Some(2.5e-6);
    let max_radius = sim.bed.spheres.radius.iter().copied().fold(0.0, f64::max);
    let quick_skin = sim.bed.neighbours.skin_m;
    sim.carry_over(&stiff, &mut |_| {}).expect("carries over");
    assert_eq!(sim.model.dt_s, 2.5e-6);
    // The default skin follows the time step: 0.4 radii at 2.5e-5 s, 0.2
    // at 2.5e-6 s (docs/config.md).
    assert!(
        (quick_skin / max_radius - 0.4).abs() < 1e-12,
        "{quick_skin}"
    );
    let skin = sim.bed.neighbours.skin_m;
    assert!((skin / max_radius - 0.2).abs() < 1e-12, "{skin}");
    let hard = sim.diagnostics().max_overlap_ratio;
    assert!(hard < soft / 10.0, "overlap {soft} -> {hard}");
    assert!(sim.all_inside(1e-4));
    assert!(sim.is_settled(), "{:?}", sim.diagnostics());
    let mut moved: Vec<f64> = before
        .iter()
        .zip(&sim.bed.tablets.position)
        .map(|(a, b)| (*a - *b).length())
        .collect();
    moved.sort_by(f64::total_cmp);
    // A tablet or two on top may topple as the contacts stiffen.
    let (most, most_at) = (moved[moved.len() * 98 / 100 - 1], 98);
    let farthest = moved[moved.len() - 1];
    assert!(
        most < 2e-4,
        "{most_at} % of the tablets moved up to {most:e} m"
    );
    assert!(farthest < 2e-3, "a tablet moved {farthest:e} m");

    let mut other = stiff.clone();
    other.tablet_shapes.pop();
    let error = sim.carry_over(&other, &mut |_| {}).expect_err("99 tablets");
    assert!(error.to_string().contains("tablets.count"), "{error}");
}

/// The neighbour lists miss no contact: while the last tablets land and
/// the pan turns, at every 25th step, every pair of spheres of different tablets that
/// overlaps (found by testing all pairs) is listed, and every sphere that
/// overlaps a wall (tested against the pan's geometry directly) is a wall
/// candidate.
#[test]
fn verlet_lists_hold_every_contact_that_all_pairs_find() {
    let setup = quick_setup(300, DemConfig::default());
    let mut sim = Simulation::new(&setup).expect("valid");
    sim.fill(&mut |_| {}).expect("fills");
    sim.run_steps(6000);
    sim.start_rotation();
    let (radius_m, half_length_m) = (sim.bed.pan.radius_m, 0.5 * sim.bed.pan.length_m);
    let (mut pair_contacts, mut wall_contacts) = (0, 0);
    for _ in 0..160 {
        sim.run_steps(25);
        let s = &sim.bed.spheres;
        let (pairs, wall_spheres) = (sim.listed_pairs(), sim.listed_wall_spheres());
        for i in 0..s.len() {
            for j in i + 1..s.len() {
                let reach = s.radius[i] + s.radius[j];
                let apart = (s.position[i] - s.position[j]).length() >= reach;
                if s.owner[i] == s.owner[j] || apart {
                    continue;
                }
                pair_contacts += 1;
                let pair = [i as u32, j as u32];
                assert!(pairs.binary_search(&pair).is_ok(), "{pair:?} unlisted");
            }
            let p = s.position[i];
            let rho = (p.x * p.x + p.y * p.y).sqrt();
            let touches_wall =
                rho + s.radius[i] > radius_m || p.z.abs() + s.radius[i] > half_length_m;
            if touches_wall {
                wall_contacts += 1;
                let listed = wall_spheres.binary_search(&(i as u32));
                assert!(listed.is_ok(), "sphere {i} touches a wall unlisted");
            }
        }
    }
    assert!(
        pair_contacts > 1000 && wall_contacts > 1000,
        "{pair_contacts} {wall_contacts}"
    );
}

/// Contacts that begin between two rebuilds of the lists are felt from
/// their first overlap: a sphere sent at an end wall from 0.3 skins away,
/// and two spheres sent at each other from 0.6 skins apart (each moves 0.3
/// skins, under the half skin that triggers a rebuild), reach the elastic
/// Hertz maximum overlap `(15 m* v^2 / (16 E* sqrt(R*)))^(2/5)` (written
/// out here) within 2 %, as they would if the contact were seen at once.
#[test]
fn contacts_that_begin_between_rebuilds_reach_the_hertz_overlap() {
    let radius = 0.0015;
    let tablet = pancoat_dem::Material::study_tablet();
    let elastic = pancoat_dem::PairCoefficients {
        restitution: 1.0,
        ..pancoat_dem::PairCoefficients::study()
    };
    let materials = common::materials(tablet, tablet, elastic);
    let shape = ShapeTemplate::sphere(radius, tablet.density_kg_m3).expect("sphere");
    let mass = shape.mass_kg;
    let e_star = common::youngs_eff(&tablet, &tablet);
    let speed = 0.5;
    let hertz = |m_eff: f64, r_eff: f64, v: f64| {
        (15.0 * m_eff * v * v / (16.0 * e_star * r_eff.sqrt())).powf(0.4)
    };
    let dt = common::contact_time(e_star, radius, mass, speed) / 400.0;

    let mut wall = common::empty_simulation(shape.clone(), materials, dt);
    let skin = wall.bed.neighbours.skin_m;
    let start_z = -wall.bed.pan.length_m / 2.0 + radius + 0.3 * skin;
    common::add(
        &mut wall,
        DVec3::new(0.0, 0.0, start_z),
        -speed * DVec3::Z,
        DVec3::ZERO,
    );
    wall.refresh();
    let wall_overlap =
        |sim: &Simulation| -(sim.bed.spheres.position[0].z + sim.bed.pan.length_m / 2.0 - radius);
    let deepest = deepest_overlap(&mut wall, wall_overlap);
    let expected = hertz(mass, radius, speed);
    assert!(
        (deepest / expected - 1.0).abs() < 0.02,
        "wall: {deepest:e} vs {expected:e}"
    );

    let mut pair = common::empty_simulation(shape, materials, dt);
    let half_gap = radius + 0.3 * skin;
    common::add(
        &mut pair,
        DVec3::new(-half_gap, 0.0, 0.0),
        speed * DVec3::X,
        DVec3::ZERO,
    );
    common::add(
        &mut pair,
        DVec3::new(half_gap, 0.0, 0.0),
        -speed * DVec3::X,
        DVec3::ZERO,
    );
    pair.refresh();
    let pair_overlap = |sim: &Simulation| {
        2.0 * radius - (sim.bed.spheres.position[1] - sim.bed.spheres.position[0]).length()
    };
    let deepest = deepest_overlap(&mut pair, pair_overlap);
    let expected = hertz(mass / 2.0, radius / 2.0, 2.0 * speed);
    assert!(
        (deepest / expected - 1.0).abs() < 0.02,
        "pair: {deepest:e} vs {expected:e}"
    );
}

/// Steps `sim` through one impact; the deepest `overlap` seen.
fn deepest_overlap(sim: &mut Simulation, overlap: impl Fn(&Simulation) -> f64) -> f64 {
    let builds = sim.bed.neighbours.builds;
    let mut deepest: f64 = 0.0;
    for _ in 0..20_000 {
        sim.step();
        deepest = deepest.max(overlap(sim));
        if deepest > 0.0 && overlap(sim) < 0.0 {
            break;
        }
    }
    assert!(deepest > 0.0, "no impact");
    assert_eq!(
        sim.bed.neighbours.builds, builds,
        "the lists were rebuilt before the impact"
    );
    deepest
}

/// 120 tablets filled, settled and rotated for 4000 steps with `dem`.
fn settled_and_rotated(dem: DemConfig) -> Simulation {
    let mut sim = Simulation::new(&quick_setup(120, dem)).expect("valid");
    sim.fill(&mut |_| {}).expect("fills");
    sim.run_steps(8000);
    sim.start_rotation();
    sim.run_steps(4000);
    sim
}

/// The skin decides only which pairs are listed, never a force: runs with
/// skins of 0.1 and 0.5 sphere radii (rebuilt at different steps, with
/// lists of different lengths) give bit-identical tablets.
#[test]
fn the_trajectory_does_not_depend_on_the_skin() {
    let run_with = |skin_fraction| {
        settled_and_rotated(DemConfig {
            skin_fraction: Some(skin_fraction),
            ..DemConfig::default()
        })
    };
    let (thin, thick) = (run_with(0.1), run_with(0.5));
    assert!(thin.bed.neighbours.builds > thick.bed.neighbours.builds + 10);
    assert!(thin.bed.neighbours.pairs.len() < thick.bed.neighbours.pairs.len());
    assert!(
        thin.diagnostics().contacts > 100,
        "{:?}",
        thin.diagnostics()
    );
    assert!(thin.bed.tablets == thick.bed.tablets, "the tablets differ");
}

/// The inner list only narrows the overlap test to pairs that may touch:
/// runs without it, with a thin inner skin (made again every few steps)
/// and with the default give bit-identical tablets, in a bed that settles
/// and rotates (contacts made and broken, histories kept and emptied).
#[test]
fn the_trajectory_does_not_depend_on_the_inner_skin() {
    let run_with = |share| {
        settled_and_rotated(DemConfig {
            inner_skin_share: Some(share),
            ..DemConfig::default()
        })
    };
    let without = run_with(0.0);
    assert!(
        without.diagnostics().contacts > 100,
        "{:?}",
        without.diagnostics()
    );
    for share in [0.05, DemConfig::default().inner_skin_share()] {
        let with = run_with(share);
        assert!(
            with.bed.tablets == without.bed.tablets,
            "share {share}: the tablets differ"
        );
        assert!(
            with.bed.neighbours == without.bed.neighbours,
            "share {share}: the histories differ"
        );
    }
}

/// The steps keep the tablets renumbered along a space-filling curve
/// (`pancoat_dem::neighbours::order`); between calls they are back in the public
/// order. Tablets of two shapes taken in turns: after runs that renumber,
/// every index still holds its own shape and mass, and no tablet jumps
/// further than its speed allows (a tablet handed another's state would).
#[test]
fn renumbering_keeps_every_tablet_at_its_public_index() {
    let sphere = ShapeTemplate::sphere(1.52e-3, 1300.0).expect("sphere");
    let mut setup = quick_setup(160, DemConfig::default());
    setup.shapes.push(sphere);
    setup.tablet_shapes = (0..160).map(|k| k % 2).collect();
    let mut sim = Simulation::new(&setup).expect("valid");
    sim.fill(&mut |_| {}).expect("fills");
    sim.start_rotation();
    let shapes = sim.bed.tablets.shape.clone();
    let masses = sim.bed.tablets.mass.clone();
    assert_eq!(shapes, setup.tablet_shapes, "filled in the shapes' order");
    for _ in 0..6 {
        let before = sim.bed.tablets.position.clone();
        let fastest = sim
            .bed
            .tablets
            .velocity
            .iter()
            .map(|v| v.length())
            .fold(0.0, f64::max);
        let steps = 500;
        sim.run_steps(steps);
        assert!(
            sim.bed.tablets.shape == shapes,
            "shapes moved between indices"
        );
        assert!(
            sim.bed.tablets.mass == masses,
            "masses moved between indices"
        );
        let bound = 2.0 * (fastest + 1.0) * steps as f64 * sim.model.dt_s;
        for (k, (a, b)) in before.iter().zip(&sim.bed.tablets.position).enumerate() {
            assert!((*b - *a).length() < bound, "tablet {k} jumped {a} -> {b}");
        }
    }
    let identity: Vec<u32> = (0..160).collect();
    assert!(
        sim.bed.internal_order.len() == 160 && sim.bed.internal_order != identity,
        "the test must see a renumbered bed"
    );
}

/// The same steps give the same state whether taken in one call or in
/// many (each call puts the tablets into the internal order and back; the
/// renumbering falls on the same steps either way).
#[test]
fn steps_split_into_calls_give_the_same_state() {
    let start = short_run();
    let mut whole = start.clone();
    whole.run_steps(2000);
    let mut split = start;
    for steps in [1, 299, 700, 999, 1] {
        split.run_steps(steps);
    }
    assert_eq!(split.bed.step_count, whole.bed.step_count);
    assert!(
        whole.bed.tablets == split.bed.tablets,
        "tablet states differ"
    );
    assert!(
        whole.bed.neighbours == split.bed.neighbours,
        "contact histories differ"
    );
    assert!(
        whole.bed.wall_history == split.bed.wall_history,
        "wall histories differ"
    );
}

#[test]
fn guards_name_a_blown_up_tablet() {
    use pancoat_dem::run::guard::Violation;
    let bed = prepared_bed(None);
    assert_eq!(bed.check_guards(Some(bed.kinetic_energy())), Ok(()));
    // The default limit at the quick preset: the cap, well above the 15 %
    // the deepest filling overlaps reach.
    assert!(
        (bed.overlap_limit() - 0.5).abs() < 1e-12,
        "{}",
        bed.overlap_limit()
    );

    let mut nan = bed.clone();
    nan.bed.tablets.velocity[7].y = f64::NAN;
    assert_eq!(
        nan.check_guards(None),
        Err(Violation::NotFinite { tablet: 7 })
    );

    let mut out = bed.clone();
    out.bed.tablets.position[3].x = 0.05;
    assert!(matches!(
        out.check_guards(None),
        Err(Violation::OutsidePan { tablet: 3, .. })
    ));

    let mut fast = bed.clone();
    let before = fast.kinetic_energy();
    for v in &mut fast.bed.tablets.velocity {
        *v = DVec3::new(0.0, 3.0, 0.0);
    }
    assert!(matches!(
        fast.check_guards(Some(before)),
        Err(Violation::EnergyJump { .. })
    ));
    assert!(
        fast.check_guards(None).is_ok(),
        "the energy guard needs a last value"
    );

    let mut deep = bed.clone();
    deep.model.dem.guards.max_overlap_ratio = Some(1e-4);
    let found = deep.check_guards(None);
    assert!(matches!(found, Err(Violation::Overlap { .. })), "{found:?}");
    let message = deep.blowup(found.expect_err("overlap")).to_string();
    assert!(
        message.contains("overlaps by")
            && message.contains("Rayleigh time")
            && message.contains("t = "),
        "{message}"
    );
}

#[test]
fn a_tripped_guard_stops_settling() {
    let mut setup = quick_setup(120, DemConfig::default());
    setup.dem.guards.max_overlap_ratio = Some(1e-4);
    let mut sim = Simulation::new(&setup).expect("valid");
    sim.fill(&mut |_| {})
        .expect("one batch: no interval to check");
    let mut intervals = 0;
    let error = sim
        .settle(&mut |_| intervals += 1)
        .expect_err("a guard trips");
    assert!(
        matches!(
            error,
            DemError::Blowup {
                stage: "settle",
                ..
            }
        ),
        "{error}"
    );
    assert_eq!(
        intervals, 0,
        "the guard stops the run before the interval is reported"
    );
}
