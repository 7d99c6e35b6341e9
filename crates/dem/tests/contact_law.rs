//! The contact law against closed forms and the Chung & Ooi (2011)
//! benchmarks (parameters in shared/reference/dem-benchmarks.md).

mod common;

use common::{
    add, alumina, cast_iron, contact_time, empty_simulation, in_contact, materials,
    run_through_contact, sphere_mass, stiffer, youngs_eff, WallImpact,
};
use glam::DVec3;
use pancoat_dem::law::contact::{
    contact_force, damping_beta, hertz_contact_time, hertz_elastic_energy, hertz_max_overlap,
    ContactKinematics, PairLaw, TangentialCap,
};
use pancoat_dem::law::material::mix;
use pancoat_dem::{Material, PairCoefficients, ShapeTemplate, Simulation};

fn frictionless(restitution: f64) -> PairCoefficients {
    PairCoefficients {
        friction: 0.0,
        restitution,
    }
}

fn glass() -> Material {
    Material {
        youngs_modulus_pa: 48e9,
        poisson_ratio: 0.2,
        density_kg_m3: 2800.0,
    }
}

/// A contact of `overlap_m` along `normal` with no relative motion.
fn at_rest(overlap_m: f64, radius_eff_m: f64, normal: DVec3) -> ContactKinematics {
    ContactKinematics {
        overlap_m,
        normal,
        relative_velocity: DVec3::ZERO,
        radius_eff_m,
        mass_eff_kg: 1e-3,
    }
}

#[test]
fn hertz_force_follows_the_closed_form() {
    let law = mix(&glass(), &glass(), &frictionless(1.0));
    let e_star = 48e9 / (2.0 * (1.0 - 0.04));
    assert!((law.youngs_eff_pa - e_star).abs() < 1e-6 * e_star);
    let r_star = 0.005;
    for overlap in [1e-7, 1e-6, 1e-5, 1e-4] {
        let contact = at_rest(overlap, r_star, DVec3::Y);
        let mut shear = DVec3::ZERO;
        let force = contact_force(&law, &contact, &mut shear, 1e-7);
        let expected = 4.0 / 3.0 * e_star * r_star.sqrt() * overlap.powf(1.5);
        assert!(
            (force.y - expected).abs() < 1e-12 * expected,
            "{overlap}: {force} vs {expected}"
        );
        assert!(force.x.abs() + force.z.abs() == 0.0);
    }
}

/// The elastic energy is the potential of the elastic normal force: a
/// central difference of `E(delta)` gives the force of [`contact_force`] at
/// rest (no damping acts without a velocity), over four decades of overlap.
#[test]
fn hertz_energy_is_the_potential_of_the_normal_force() {
    let law = mix(&glass(), &glass(), &frictionless(0.5));
    let r_star = 0.002;
    for overlap in [1e-7, 1e-6, 1e-5, 1e-4] {
        let contact = at_rest(overlap, r_star, DVec3::Z);
        let mut shear = DVec3::ZERO;
        let force = contact_force(&law, &contact, &mut shear, 1e-7).z;
        let h = 1e-4 * overlap;
        let energy = |delta| hertz_elastic_energy(law.youngs_eff_pa, r_star, delta);
        let derivative = (energy(overlap + h) - energy(overlap - h)) / (2.0 * h);
        assert!(
            (derivative - force).abs() < 1e-7 * force,
            "delta {overlap}: dE/d(delta) {derivative} vs F_n {force}"
        );
    }
}

/// One contact step worked by hand: overlap 1e-5 m, R* 1 mm, m* 1 mg,
/// E* = G* = 1 GPa, mu 0.3, e 0.5, dt 1e-4 s, a stored history `shear_0`
/// and a tangential velocity `v_t` (no normal velocity, so `F_n = k_n delta`).
struct HandStep {
    law: PairLaw,
    contact: ContactKinematics,
    shear_0: DVec3,
    dt: f64,
    /// `k_t = 8 G* sqrt(R* delta)`, N/m.
    k_t: f64,
    /// `gamma_t = -2 sqrt(5/6) beta sqrt(k_t m*)`, kg/s.
    gamma_t: f64,
    /// `mu k_n delta`, N.
    limit: f64,
}

fn hand_step(shear_0: DVec3, v_t: DVec3, cap: TangentialCap) -> HandStep {
    let (youngs, shear_modulus, mu, e) = (1e9, 1e9, 0.3, 0.5f64);
    let (overlap, r_eff, m_eff, dt): (f64, f64, f64, f64) = (1e-5, 1e-3, 1e-6, 1e-4);
    let beta = e.ln() / (e.ln().powi(2) + std::f64::consts::PI.powi(2)).sqrt();
    let root = (r_eff * overlap).sqrt();
    let k_t = 8.0 * shear_modulus * root;
    let gamma_t = -2.0 * (5.0f64 / 6.0).sqrt() * beta * (k_t * m_eff).sqrt();
    let normal = 4.0 / 3.0 * youngs * root * overlap;
    HandStep {
        law: PairLaw {
            youngs_eff_pa: youngs,
            shear_eff_pa: shear_modulus,
            friction: mu,
            damping_beta: beta,
            tangential_cap: cap,
        },
        contact: ContactKinematics {
            overlap_m: overlap,
            normal: DVec3::Y,
            relative_velocity: v_t,
            radius_eff_m: r_eff,
            mass_eff_kg: m_eff,
        },
        shear_0,
        dt,
        k_t,
        gamma_t,
        limit: mu * normal,
    }
}

impl HandStep {
    /// The engine's tangential force and new history.
    fn run(&self) -> (DVec3, DVec3) {
        let mut shear = self.shear_0;
        let force = contact_force(&self.law, &self.contact, &mut shear, self.dt);
        (force - force.dot(DVec3::Y) * DVec3::Y, shear)
    }
}

fn assert_close(what: &str, got: DVec3, expected: DVec3) {
    assert!(
        (got - expected).length() <= 1e-9 * expected.length(),
        "{what}: {got} vs {expected}"
    );
}

/// Sliding with damping: the spring alone exceeds mu F_n. LIGGGHTS 3.x
/// gives the spring's direction at magnitude mu F_n with no damping, and a
/// history of length mu F_n / k_t along it; LAMMPS caps spring plus damping,
/// so force direction and history differ. The stored history (along z) and
/// the velocity (along x) make the two directions differ.
#[test]
fn sliding_contact_follows_the_chosen_coulomb_cap() {
    let (shear_0, v_t) = (DVec3::new(0.0, 0.0, 2e-4), DVec3::new(3.0, 0.0, 0.0));
    let spring_step = hand_step(shear_0, v_t, TangentialCap::Spring);
    let total_step = hand_step(shear_0, v_t, TangentialCap::Total);
    let (k_t, gamma_t, limit) = (spring_step.k_t, spring_step.gamma_t, spring_step.limit);
    let shear = shear_0 + v_t * spring_step.dt;
    assert!(k_t * shear.length() > limit, "the case must slide");

    let spring_force = -shear.normalize() * limit;
    let spring_history = shear.normalize() * (limit / k_t);
    let total = -k_t * shear - gamma_t * v_t;
    let total_force = total.normalize() * limit;
    let total_history = -(total_force + gamma_t * v_t) / k_t;
    assert!((spring_force - total_force).length() > 1e-3 * limit);
    assert!((spring_history - total_history).length() > 1e-3 * spring_history.length());

    let (force, history) = spring_step.run();
    assert_close("LIGGGHTS force", force, spring_force);
    assert_close("LIGGGHTS history", history, spring_history);
    let (force, history) = total_step.run();
    assert_close("LAMMPS force", force, total_force);
    assert_close("LAMMPS history", history, total_history);
}

/// Sticking with damping: the spring is below mu F_n but spring plus
/// damping is above it. LIGGGHTS 3.x adds the full damping (the total
/// exceeds the limit) and keeps the history; LAMMPS caps the total. The
/// stored history is nearly undone by this step's slip (a reversal), so the
/// spring is small while the slip velocity, and so the damping, is large.
#[test]
fn sticking_contact_with_damping_follows_the_chosen_coulomb_cap() {
    let (shear_0, v_t) = (
        DVec3::new(-3e-4 + 1e-7, 0.0, 2e-7),
        DVec3::new(3.0, 0.0, 0.0),
    );
    let spring_step = hand_step(shear_0, v_t, TangentialCap::Spring);
    let total_step = hand_step(shear_0, v_t, TangentialCap::Total);
    let (k_t, gamma_t, limit) = (spring_step.k_t, spring_step.gamma_t, spring_step.limit);
    let shear = shear_0 + v_t * spring_step.dt;
    let total = -k_t * shear - gamma_t * v_t;
    assert!(k_t * shear.length() < limit, "the spring must stick");
    assert!(
        total.length() > 1.5 * limit,
        "spring plus damping must exceed the limit"
    );

    let (force, history) = spring_step.run();
    assert_close("LIGGGHTS force", force, total);
    assert_close("LIGGGHTS history", history, shear);
    let capped = total.normalize() * limit;
    let (force, history) = total_step.run();
    assert_close("LAMMPS force", force, capped);
    assert_close("LAMMPS history", history, -(capped + gamma_t * v_t) / k_t);
}

/// Without damping both caps agree: the force is mu F_n against the
/// slip and the history is rescaled to give it.
#[test]
fn undamped_sliding_is_the_same_under_both_caps() {
    for cap in [TangentialCap::Spring, TangentialCap::Total] {
        let mut step = hand_step(DVec3::ZERO, DVec3::new(10.0, 0.0, 0.0), cap);
        step.law.damping_beta = 0.0;
        let (force, history) = step.run();
        assert_close("force", force, DVec3::new(-step.limit, 0.0, 0.0));
        assert_close(
            "history",
            history,
            DVec3::new(step.limit / step.k_t, 0.0, 0.0),
        );
    }
}

#[test]
fn damping_beta_matches_its_definition() {
    assert_eq!(damping_beta(1.0), 0.0);
    let e: f64 = 0.5;
    let expected = e.ln() / (e.ln().powi(2) + std::f64::consts::PI.powi(2)).sqrt();
    assert!((damping_beta(e) - expected).abs() < 1e-15);
}

/// Two spheres on the x axis, centres at `-+gap`, moving towards each
/// other at `speed` each; ready to step.
fn add_head_on_pair(sim: &mut Simulation, gap: f64, speed: f64) {
    for side in [-1.0, 1.0] {
        add(
            sim,
            DVec3::new(side * gap, 0.0, 0.0),
            DVec3::new(-side * speed, 0.0, 0.0),
            DVec3::ZERO,
        );
    }
    sim.refresh();
}

/// One sample of an impact: time since first contact, overlap, force.
#[derive(Debug, Clone, Copy)]
struct Sample {
    time_s: f64,
    overlap_m: f64,
    force_n: f64,
}

/// Steps through one contact, recording the overlap and the contact force
/// (from the state after each step, as `overlap_and_force` reads them).
fn record_impact(
    sim: &mut Simulation,
    overlap_and_force: impl Fn(&Simulation) -> (f64, f64),
) -> Vec<Sample> {
    let mut samples = Vec::new();
    for _ in 0..1_000_000 {
        sim.step();
        if in_contact(sim) {
            let (overlap_m, force_n) = overlap_and_force(sim);
            samples.push(Sample {
                time_s: samples.len() as f64 * sim.model.dt_s,
                overlap_m,
                force_n,
            });
        } else if !samples.is_empty() {
            return samples;
        }
    }
    panic!("the contact did not end");
}

/// Checks a recorded elastic impact against Hertz: the force at every step
/// is `4/3 E* sqrt(R*) delta^(3/2)` (1e-9), the largest overlap is
/// `(15 m* v^2 / (16 E* sqrt(R*)))^(2/5)` (0.5 %), the peak force comes at
/// half the contact time `2.868 (m*^2/(R* E*^2 v))^(1/5)` (2 %) and the
/// contact lasts that long (1 %).
fn assert_hertz_impact(samples: &[Sample], e_star: f64, r_star: f64, m_star: f64, speed: f64) {
    for s in samples {
        let hertz = 4.0 / 3.0 * e_star * r_star.sqrt() * s.overlap_m.powf(1.5);
        assert!(
            (s.force_n - hertz).abs() <= 1e-9 * hertz,
            "t {:e}: force {} vs Hertz {hertz}",
            s.time_s,
            s.force_n
        );
    }
    let peak = samples
        .iter()
        .max_by(|a, b| a.overlap_m.total_cmp(&b.overlap_m))
        .expect("samples");
    let expected_max = (15.0 * m_star * speed * speed / (16.0 * e_star * r_star.sqrt())).powf(0.4);
    let library = hertz_max_overlap(e_star, r_star, m_star, speed);
    assert!(
        (library / expected_max - 1.0).abs() < 1e-12,
        "hertz_max_overlap {library:e}"
    );
    assert!(
        (peak.overlap_m / expected_max - 1.0).abs() < 0.005,
        "largest overlap {:e} vs {expected_max:e}",
        peak.overlap_m
    );
    let t_c = contact_time(e_star, r_star, m_star, speed);
    let library = hertz_contact_time(e_star, r_star, m_star, speed);
    assert!(
        (library / t_c - 1.0).abs() < 1e-12,
        "hertz_contact_time {library:e}"
    );
    let duration = samples.len() as f64
        * samples
            .first()
            .map_or(0.0, |s| samples.get(1).map_or(0.0, |n| n.time_s - s.time_s));
    assert!(
        (duration / t_c - 1.0).abs() < 0.01,
        "duration {duration:e} vs {t_c:e}"
    );
    let force_peak = samples
        .iter()
        .max_by(|a, b| a.force_n.total_cmp(&b.force_n))
        .expect("samples");
    assert!(
        (force_peak.time_s / (0.5 * t_c) - 1.0).abs() < 0.02,
        "force peak at {:e} vs t_c/2 {:e}",
        force_peak.time_s,
        0.5 * t_c
    );
}

/// Chung & Ooi test 1 over the whole impact: two glass spheres and two
/// limestone spheres, R 10 mm, at +-10 m/s; force against overlap,
/// largest overlap, force peak and duration.
#[test]
fn test1_binary_impact_follows_hertz_throughout() {
    let limestone = Material {
        youngs_modulus_pa: 20e9,
        poisson_ratio: 0.25,
        density_kg_m3: 2500.0,
    };
    let radius = 0.01;
    for material in [glass(), limestone] {
        let mass = sphere_mass(&material, radius);
        let e_star = youngs_eff(&material, &material);
        let t_c = contact_time(e_star, radius / 2.0, mass / 2.0, 20.0);
        let shape = ShapeTemplate::sphere(radius, material.density_kg_m3).expect("sphere");
        let mut sim = empty_simulation(
            shape,
            materials(material, material, frictionless(1.0)),
            t_c / 2000.0,
        );
        add_head_on_pair(&mut sim, 1.00001 * radius, 10.0);
        let samples = record_impact(&mut sim, |s| {
            let distance = (s.bed.tablets.position[1] - s.bed.tablets.position[0]).length();
            (2.0 * radius - distance, s.bed.tablets.force[1].x)
        });
        assert_hertz_impact(&samples, e_star, radius / 2.0, mass / 2.0, 20.0);
        let rebound = sim.bed.tablets.velocity[1].x;
        assert!((rebound - 10.0).abs() < 1e-3, "elastic rebound {rebound}");
    }
}

/// Chung & Ooi test 2: a sphere of R 0.1 m at 0.2 m/s on a rigid plane
/// (1000 times stiffer), frictionless; aluminium and magnesium alloys.
#[test]
fn test2_sphere_on_a_rigid_plane_follows_hertz_throughout() {
    let aluminium = Material {
        youngs_modulus_pa: 70e9,
        poisson_ratio: 0.3,
        density_kg_m3: 2699.0,
    };
    let magnesium = Material {
        youngs_modulus_pa: 40e9,
        poisson_ratio: 0.35,
        density_kg_m3: 1800.0,
    };
    let radius = 0.1;
    for material in [aluminium, magnesium] {
        let impact = WallImpact {
            sphere: material,
            wall: stiffer(material, 1000.0),
            radius_m: radius,
            pair: frictionless(1.0),
            cap: TangentialCap::Spring,
        };
        let mut sim = impact.simulation(DVec3::new(0.0, 0.0, 0.2));
        let samples = record_impact(&mut sim, |s| {
            (
                s.bed.tablets.position[0].z + radius - 1.0,
                -s.bed.tablets.force[0].z,
            )
        });
        let e_star = youngs_eff(&material, &impact.wall);
        assert_hertz_impact(
            &samples,
            e_star,
            radius,
            sphere_mass(&material, radius),
            0.2,
        );
        let rebound = sim.bed.tablets.velocity[0].z;
        assert!((rebound + 0.2).abs() < 1e-4, "elastic rebound {rebound}");
    }
}

fn rebound_ratio_pair(e: f64) -> f64 {
    let radius = 0.0025;
    let shape = ShapeTemplate::sphere(radius, 4000.0).expect("sphere");
    let dt = 2e-9;
    let mut sim = empty_simulation(shape, materials(alumina(), alumina(), frictionless(e)), dt);
    add_head_on_pair(&mut sim, 1.0001 * radius, 3.9);
    run_through_contact(&mut sim, 1_000_000);
    (sim.bed.tablets.velocity[1].x - sim.bed.tablets.velocity[0].x) / 7.8
}

/// Chung & Ooi test 3: rebound / impact speed = e, sphere-sphere and
/// sphere-wall, e = 0.2 ... 1.0, within 1 %.
#[test]
fn normal_restitution_matches_the_coefficient() {
    for e in [0.2, 0.4, 0.6, 0.8, 1.0] {
        let pair = rebound_ratio_pair(e);
        assert!(
            (pair / e - 1.0).abs() < 0.01,
            "sphere-sphere e {e}: got {pair}"
        );
        let impact = WallImpact {
            sphere: alumina(),
            wall: cast_iron(),
            radius_m: 0.0025,
            pair: frictionless(e),
            cap: TangentialCap::Spring,
        };
        let (after, _) = impact.rebound(DVec3::new(0.0, 0.0, 3.9));
        let wall = -after.z / 3.9;
        assert!(
            (wall / e - 1.0).abs() < 0.01,
            "sphere-wall e {e}: got {wall}"
        );
    }
}
