//! The contact law against closed forms and the Chung & Ooi (2011)
//! benchmarks (parameters in shared/reference/dem-benchmarks.md).

mod common;

use common::{add, alumina, empty_simulation, materials, run_through_contact};
use glam::DVec3;
use pancoat_dem::contact::{
    contact_force, damping_beta, hertz_contact_time, ContactKinematics, PairLaw,
};
use pancoat_dem::material::mix;
use pancoat_dem::{Material, PairCoefficients, ShapeTemplate};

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

#[test]
fn hertz_force_follows_the_closed_form() {
    let law = mix(&glass(), &glass(), &frictionless(1.0));
    let e_star = 48e9 / (2.0 * (1.0 - 0.04));
    assert!((law.youngs_eff_pa - e_star).abs() < 1e-6 * e_star);
    let r_star = 0.005;
    for overlap in [1e-7, 1e-6, 1e-5, 1e-4] {
        let contact = ContactKinematics {
            overlap_m: overlap,
            normal: DVec3::Y,
            relative_velocity: DVec3::ZERO,
            radius_eff_m: r_star,
            mass_eff_kg: 1e-3,
        };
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

#[test]
fn coulomb_limit_caps_and_rescales_the_history() {
    let law = PairLaw {
        youngs_eff_pa: 1e9,
        shear_eff_pa: 1e9,
        friction: 0.3,
        damping_beta: 0.0,
    };
    let contact = ContactKinematics {
        overlap_m: 1e-5,
        normal: DVec3::Y,
        relative_velocity: DVec3::new(10.0, 0.0, 0.0),
        radius_eff_m: 1e-3,
        mass_eff_kg: 1e-3,
    };
    let mut shear = DVec3::ZERO;
    let force = contact_force(&law, &contact, &mut shear, 1e-4);
    let normal = 4.0 / 3.0 * 1e9 * (1e-3f64 * 1e-5).sqrt() * 1e-5;
    assert!((force.y - normal).abs() < 1e-9 * normal);
    assert!(
        (force.x + 0.3 * normal).abs() < 1e-9 * normal,
        "capped: {force}"
    );
    let stiffness_t = 8.0 * 1e9 * (1e-3f64 * 1e-5).sqrt();
    assert!((shear.x * stiffness_t - 0.3 * normal).abs() < 1e-9 * normal);
}

#[test]
fn damping_beta_matches_its_definition() {
    assert_eq!(damping_beta(1.0), 0.0);
    let e: f64 = 0.5;
    let expected = e.ln() / (e.ln().powi(2) + std::f64::consts::PI.powi(2)).sqrt();
    assert!((damping_beta(e) - expected).abs() < 1e-15);
}

/// Chung & Ooi test 1: two glass spheres, R 10 mm, at +-10 m/s.
#[test]
fn binary_collision_lasts_the_hertz_contact_time() {
    let radius = 0.01;
    let shape = ShapeTemplate::sphere(radius, 2800.0).expect("sphere");
    let mass = shape.mass_kg;
    let law = mix(&glass(), &glass(), &frictionless(1.0));
    let t_c = hertz_contact_time(law.youngs_eff_pa, radius / 2.0, mass / 2.0, 20.0);
    let dt = t_c / 2000.0;
    let mut sim = empty_simulation(shape, materials(glass(), glass(), frictionless(1.0)), dt);
    add(
        &mut sim,
        DVec3::new(-0.0101, 0.0, 0.0),
        DVec3::new(10.0, 0.0, 0.0),
        DVec3::ZERO,
    );
    add(
        &mut sim,
        DVec3::new(0.0101, 0.0, 0.0),
        DVec3::new(-10.0, 0.0, 0.0),
        DVec3::ZERO,
    );
    sim.prepare();
    let steps = run_through_contact(&mut sim, 100_000);
    let duration = steps as f64 * dt;
    assert!(
        (duration / t_c - 1.0).abs() < 0.02,
        "{duration:e} vs {t_c:e}"
    );
    let rebound = sim.tablets.velocity[1].x;
    assert!((rebound - 10.0).abs() < 1e-3, "elastic rebound {rebound}");
}

fn rebound_ratio_pair(e: f64) -> f64 {
    let radius = 0.0025;
    let shape = ShapeTemplate::sphere(radius, 4000.0).expect("sphere");
    let dt = 2e-9;
    let mut sim = empty_simulation(shape, materials(alumina(), alumina(), frictionless(e)), dt);
    let gap = 1.0001 * radius;
    add(
        &mut sim,
        DVec3::new(-gap, 0.0, 0.0),
        DVec3::new(3.9, 0.0, 0.0),
        DVec3::ZERO,
    );
    add(
        &mut sim,
        DVec3::new(gap, 0.0, 0.0),
        DVec3::new(-3.9, 0.0, 0.0),
        DVec3::ZERO,
    );
    sim.prepare();
    run_through_contact(&mut sim, 1_000_000);
    (sim.tablets.velocity[1].x - sim.tablets.velocity[0].x) / 7.8
}

fn cast_iron() -> Material {
    Material {
        youngs_modulus_pa: 100e9,
        poisson_ratio: 0.25,
        density_kg_m3: 7000.0,
    }
}

/// A sphere of radius 2.5 mm hits the pan's end wall at `z = +1 m` with
/// `velocity`; returns the velocity and angular velocity after the impact.
fn wall_impact(wall: Material, pair: PairCoefficients, velocity: DVec3) -> (DVec3, DVec3) {
    let radius = 0.0025;
    let shape = ShapeTemplate::sphere(radius, 4000.0).expect("sphere");
    let mut sim = empty_simulation(shape, materials(alumina(), wall, pair), 2e-9);
    add(
        &mut sim,
        DVec3::new(0.0, 0.0, 1.0 - 1.0001 * radius),
        velocity,
        DVec3::ZERO,
    );
    sim.prepare();
    run_through_contact(&mut sim, 1_000_000);
    (sim.tablets.velocity[0], sim.tablets.angular_velocity[0])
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
        let (after, _) = wall_impact(cast_iron(), frictionless(e), DVec3::new(0.0, 0.0, 3.9));
        let wall = -after.z / 3.9;
        assert!(
            (wall / e - 1.0).abs() < 0.01,
            "sphere-wall e {e}: got {wall}"
        );
    }
}

fn aluminium() -> Material {
    Material {
        youngs_modulus_pa: 70e9,
        poisson_ratio: 0.33,
        density_kg_m3: 2700.0,
    }
}

/// Chung & Ooi test 4: oblique impact at 3.9 m/s, e 0.98, mu 0.092, on an
/// aluminium-alloy wall. In gross sliding (tan theta > 7/2 mu (1 + e)) the
/// rigid-body impulse gives `v_t' = v_t - mu (1 + e) v_n` and
/// `omega' R = 5/2 mu (1 + e) v_n`; well inside the sticking regime the
/// contact ends close to rolling, `omega' R = v_t'` with `v_t' ~ 5/7 v_t`.
#[test]
fn oblique_impact_follows_the_sliding_and_sticking_limits() {
    let (mu, e, speed, radius) = (0.092, 0.98, 3.9, 0.0025);
    let pair = PairCoefficients {
        friction: mu,
        restitution: e,
    };
    let transition = (3.5 * mu * (1.0 + e)).atan().to_degrees();
    for angle_deg in [45.0, 55.0, 65.0, 75.0, 85.0] {
        assert!(angle_deg > 1.3 * transition);
        let (v_n, v_t) = normal_tangential(speed, angle_deg);
        let (after, omega) = wall_impact(aluminium(), pair, DVec3::new(v_t, 0.0, v_n));
        let expected_vt = v_t - mu * (1.0 + e) * v_n;
        let expected_spin = 2.5 * mu * (1.0 + e) * v_n / radius;
        assert!(
            (after.x / expected_vt - 1.0).abs() < 0.01,
            "{angle_deg}: v_t' {}",
            after.x
        );
        let spin = -omega.y;
        assert!(
            (spin / expected_spin - 1.0).abs() < 0.02,
            "{angle_deg}: spin {spin} vs {expected_spin}"
        );
    }
    for angle_deg in [2.0, 5.0] {
        let (v_n, v_t) = normal_tangential(speed, angle_deg);
        let (after, omega) = wall_impact(aluminium(), pair, DVec3::new(v_t, 0.0, v_n));
        let rolling_spin = 5.0 / 7.0 * v_t / radius;
        let spin = -omega.y;
        assert!(
            spin > 0.0 && spin < 1.25 * rolling_spin,
            "{angle_deg}: spin {spin} vs rolling {rolling_spin}"
        );
        assert!(
            after.x < v_t && after.x > 0.0,
            "{angle_deg}: v_t' {}",
            after.x
        );
    }
}

fn normal_tangential(speed: f64, angle_deg: f64) -> (f64, f64) {
    let angle = f64::to_radians(angle_deg);
    (speed * angle.cos(), speed * angle.sin())
}

/// The state of the reference solution of an oblique sphere-wall impact.
#[derive(Clone, Copy)]
struct Impact {
    overlap: f64,
    overlap_rate: f64,
    tangential_velocity: f64,
    spin: f64,
    spring: f64,
}

/// An independent solution of Chung & Ooi test 4 in the sticking regime: the
/// Hertz-Mindlin point-contact equations of a sphere on a flat wall (normal
/// Hertz with restitution damping, tangential Mindlin spring with damping and
/// the Coulomb cap), integrated on their own with a step 100 times finer than
/// the engine's. This is how the theory curves of the sticking regime (Maw,
/// Barber & Fawcett) are obtained: the regime has no closed form.
fn reference_impact(v_n: f64, v_t: f64, mu: f64, e: f64, dt: f64) -> (f64, f64) {
    use pancoat_dem::contact::damping_beta;
    let (sphere, wall) = (alumina(), aluminium());
    let radius: f64 = 0.0025;
    let mass = sphere.density_kg_m3 * 4.0 / 3.0 * std::f64::consts::PI * radius.powi(3);
    let inertia = 0.4 * mass * radius * radius;
    let compliance = |m: &Material| (1.0 - m.poisson_ratio.powi(2)) / m.youngs_modulus_pa;
    let shear = |m: &Material| {
        2.0 * (2.0 - m.poisson_ratio) * (1.0 + m.poisson_ratio) / m.youngs_modulus_pa
    };
    let youngs = 1.0 / (compliance(&sphere) + compliance(&wall));
    let shear_modulus = 1.0 / (shear(&sphere) + shear(&wall));
    let damping = -2.0 * (5.0f64 / 6.0).sqrt() * damping_beta(e);
    let mut s = Impact {
        overlap: 0.0,
        overlap_rate: v_n,
        tangential_velocity: v_t,
        spin: 0.0,
        spring: 0.0,
    };
    for _ in 0..100_000_000u64 {
        let root = (radius * s.overlap.max(0.0)).sqrt();
        let normal_force = 4.0 / 3.0 * youngs * root * s.overlap
            + damping * (2.0 * youngs * root * mass).sqrt() * s.overlap_rate;
        let contact_velocity = s.tangential_velocity - radius * s.spin;
        let stiffness_t = 8.0 * shear_modulus * root;
        s.spring += contact_velocity * dt;
        let mut force_t =
            -stiffness_t * s.spring - damping * (stiffness_t * mass).sqrt() * contact_velocity;
        let limit = mu * normal_force.abs();
        if force_t.abs() > limit {
            let damping_force = -damping * (stiffness_t * mass).sqrt() * contact_velocity;
            force_t *= limit / force_t.abs();
            s.spring = -(force_t - damping_force) / stiffness_t;
        }
        s.overlap_rate -= normal_force / mass * dt;
        s.overlap += s.overlap_rate * dt;
        s.tangential_velocity += force_t / mass * dt;
        s.spin -= radius * force_t / inertia * dt;
        if s.overlap <= 0.0 {
            return (s.tangential_velocity, s.spin);
        }
    }
    panic!("the reference contact did not end");
}

/// Chung & Ooi test 4 in the sticking regime (incidence 2 to 10 degrees from
/// the normal): the engine's rebound tangential velocity matches the
/// independent Hertz-Mindlin solution within 1 %, and its spin within 2 % of
/// the rolling spin `5/7 v_t / R` (in this regime the spin is the small
/// difference of opposing tangential impulses, so the rolling spin is its
/// natural scale). The reference is converged: its step changed 1000-fold
/// moves the spin by under 1 % of the rolling spin.
#[test]
fn oblique_impact_in_the_sticking_regime_matches_the_hertz_mindlin_solution() {
    let (mu, e, speed, radius) = (0.092, 0.98, 3.9, 0.0025);
    let pair = PairCoefficients {
        friction: mu,
        restitution: e,
    };
    for angle_deg in [2.0, 5.0, 10.0] {
        let (v_n, v_t) = normal_tangential(speed, angle_deg);
        let (after, omega) = wall_impact(aluminium(), pair, DVec3::new(v_t, 0.0, v_n));
        let (reference_vt, reference_spin) = reference_impact(v_n, v_t, mu, e, 2e-11);
        let rolling_spin = 5.0 / 7.0 * v_t / radius;
        let spin = -omega.y;
        assert!(
            (after.x / reference_vt - 1.0).abs() < 0.01,
            "{angle_deg} deg: v_t' {} vs reference {reference_vt}",
            after.x
        );
        assert!(
            (spin - reference_spin).abs() < 0.02 * rolling_spin,
            "{angle_deg} deg: spin {spin} vs reference {reference_spin} (rolling {rolling_spin})"
        );
    }
}
