//! Oblique impacts of a sphere on a flat wall: Chung & Ooi (2011) tests 4
//! and 5 (parameters in shared/reference/dem-benchmarks.md), and the two
//! Coulomb caps told apart on a damped impact.
//!
//! References: in gross sliding (`tan theta > 7/2 mu (1 + e)` for a solid
//! sphere) the rigid-body impulse gives `v_t' = v_t - mu (1 + e) v_n`,
//! `omega' R = 5/2 mu (1 + e) v_n` and the rebound angle
//! `tan theta' = v_t' / (e v_n)`. Below it (sticking and micro-slip) there is
//! no closed form: the published theory curves (Maw, Barber & Fawcett) come
//! from integrating the point-contact equations, and so does
//! [`reference_impact`] here, written on its own with a step 100 times finer
//! than the engine's and each Coulomb cap coded from its source's rule.

mod common;

use common::{
    alumina, aluminium, contact_time, shear_eff, sphere_mass, stiffer, youngs_eff, WallImpact,
};
use glam::DVec3;
use pancoat_dem::{Material, PairCoefficients, TangentialCap};

/// The outcome of an impact: tangential and normal rebound velocity of the
/// centre (normal positive away from the wall) and the spin `omega` about
/// the axis that rolling on the wall would turn (positive for topspin).
#[derive(Debug, Clone, Copy)]
struct Rebound {
    tangential: f64,
    normal: f64,
    spin: f64,
}

impl Rebound {
    /// Rebound angle of the centre's velocity from the wall normal, degrees.
    fn angle_deg(&self) -> f64 {
        self.tangential.atan2(self.normal).to_degrees()
    }
}

/// The engine's impact at `angle_deg` from the normal and `speed`.
fn engine(case: &WallImpact, v_n: f64, v_t: f64) -> Rebound {
    let (after, omega) = case.rebound(DVec3::new(v_t, 0.0, v_n));
    Rebound {
        tangential: after.x,
        normal: -after.z,
        spin: -omega.y,
    }
}

/// An independent solution of the sphere-wall contact: normal Hertz with
/// restitution damping, Mindlin tangential spring with damping, the chosen
/// Coulomb cap, one scalar tangential direction, the contact point at
/// `R - delta/2` from the centre; explicit integration with a step of
/// 1/200,000 of the Hertz contact time.
fn reference_impact(case: &WallImpact, v_n: f64, v_t: f64) -> Rebound {
    let radius = case.radius_m;
    let mass = sphere_mass(&case.sphere, radius);
    let inertia = 0.4 * mass * radius * radius;
    let youngs = youngs_eff(&case.sphere, &case.wall);
    let shear_modulus = shear_eff(&case.sphere, &case.wall);
    let log_e = case.pair.restitution.ln();
    let beta = log_e / (log_e * log_e + std::f64::consts::PI.powi(2)).sqrt();
    let damping = -2.0 * (5.0f64 / 6.0).sqrt() * beta;
    let dt = contact_time(youngs, radius, mass, v_n) / 200_000.0;
    let mu = case.pair.friction;
    let (mut overlap, mut overlap_rate, mut tangential, mut spin, mut spring) =
        (0.0f64, v_n, v_t, 0.0f64, 0.0f64);
    for _ in 0..10_000_000u64 {
        let root = (radius * overlap.max(0.0)).sqrt();
        let normal_force = 4.0 / 3.0 * youngs * root * overlap
            + damping * (2.0 * youngs * root * mass).sqrt() * overlap_rate;
        // The lever arm to the contact point, `R - delta/2`, as LIGGGHTS'
        // `surface_model_default.h`.
        let arm = radius - 0.5 * overlap.max(0.0);
        let slip = tangential - arm * spin;
        let k_t = 8.0 * shear_modulus * root;
        let damping_t = -damping * (k_t * mass).sqrt() * slip;
        let limit = mu * normal_force.abs();
        spring += slip * dt;
        let force_t = match case.cap {
            // LIGGGHTS 3.x: the spring alone against the limit; sliding
            // drops the damping.
            TangentialCap::Spring => {
                if (k_t * spring).abs() > limit {
                    spring = spring.signum() * limit / k_t;
                    -k_t * spring
                } else {
                    -k_t * spring + damping_t
                }
            }
            // LAMMPS: spring plus damping against the limit.
            TangentialCap::Total => {
                let total = -k_t * spring + damping_t;
                if total.abs() > limit {
                    let capped = total.signum() * limit;
                    spring = -(capped - damping_t) / k_t;
                    capped
                } else {
                    total
                }
            }
        };
        overlap_rate -= normal_force / mass * dt;
        overlap += overlap_rate * dt;
        tangential += force_t / mass * dt;
        spin -= arm * force_t / inertia * dt;
        if overlap <= 0.0 {
            return Rebound {
                tangential,
                normal: -overlap_rate,
                spin,
            };
        }
    }
    panic!("the reference contact did not end");
}

fn components(speed: f64, angle_deg: f64) -> (f64, f64) {
    let angle = angle_deg.to_radians();
    (speed * angle.cos(), speed * angle.sin())
}

/// Rigid-body gross sliding: `(v_t', omega' R, rebound angle)`.
fn gross_sliding(v_n: f64, v_t: f64, mu: f64, e: f64) -> (f64, f64, f64) {
    let impulse = mu * (1.0 + e) * v_n;
    let v_t_after = v_t - impulse;
    (
        v_t_after,
        2.5 * impulse,
        v_t_after.atan2(e * v_n).to_degrees(),
    )
}

/// Checks an impact in gross sliding against the rigid-body closed form:
/// `v_t'` within 1 %, `omega' R` within 2 %; returns the closed form's
/// rebound angle, degrees.
fn assert_gross_sliding(what: &str, got: Rebound, case: &WallImpact, v_n: f64, v_t: f64) -> f64 {
    let (mu, e) = (case.pair.friction, case.pair.restitution);
    let (v_t_after, spin_r, rebound_deg) = gross_sliding(v_n, v_t, mu, e);
    assert!(
        (got.tangential / v_t_after - 1.0).abs() < 0.01,
        "{what}: v_t' {} vs {v_t_after}",
        got.tangential
    );
    assert!(
        (got.spin * case.radius_m / spin_r - 1.0).abs() < 0.02,
        "{what}: spin {} vs {}",
        got.spin,
        spin_r / case.radius_m
    );
    rebound_deg
}

fn test4(cap: TangentialCap) -> WallImpact {
    WallImpact {
        sphere: alumina(),
        wall: aluminium(),
        radius_m: 0.0025,
        pair: PairCoefficients {
            friction: 0.092,
            restitution: 0.98,
        },
        cap,
    }
}

/// Checks the engine against the reference: `v_t'` within 1 % of the
/// incoming `v_t`, spin within 2 % of the rolling spin `5/7 v_t / R` (near
/// the normal the spin is a small difference of opposing impulses, so the
/// incoming motion is its natural scale), rebound angle within 0.5 degree.
fn assert_matches(what: &str, got: Rebound, reference: Rebound, v_t: f64, radius: f64) {
    let rolling_spin = 5.0 / 7.0 * v_t / radius;
    assert!(
        (got.tangential - reference.tangential).abs() < 0.01 * v_t,
        "{what}: v_t' {} vs reference {}",
        got.tangential,
        reference.tangential
    );
    assert!(
        (got.spin - reference.spin).abs() < 0.02 * rolling_spin,
        "{what}: spin {} vs reference {} (rolling {rolling_spin})",
        got.spin,
        reference.spin
    );
    assert!(
        (got.angle_deg() - reference.angle_deg()).abs() < 0.5,
        "{what}: rebound angle {} vs reference {}",
        got.angle_deg(),
        reference.angle_deg()
    );
}

/// Chung & Ooi test 4: alumina on aluminium alloy at 3.9 m/s, e 0.98,
/// mu 0.092, incidence 2 to 85 degrees from the normal: tangential velocity,
/// spin and rebound angle against the reference at every angle, and against
/// the rigid-body closed form in gross sliding (v_t' and angle within 1 %,
/// spin within 2 %).
#[test]
fn test4_oblique_impact_at_constant_speed() {
    let case = test4(TangentialCap::Spring);
    let (mu, e) = (case.pair.friction, case.pair.restitution);
    let transition_deg = (3.5 * mu * (1.0 + e)).atan().to_degrees();
    for angle_deg in [2.0, 5.0, 10.0, 20.0, 30.0, 45.0, 55.0, 65.0, 75.0, 85.0] {
        let (v_n, v_t) = components(3.9, angle_deg);
        let got = engine(&case, v_n, v_t);
        let reference = reference_impact(&case, v_n, v_t);
        assert_matches(
            &format!("{angle_deg} deg"),
            got,
            reference,
            v_t,
            case.radius_m,
        );
        if angle_deg > 1.3 * transition_deg {
            let what = format!("{angle_deg} deg");
            let rebound_deg = assert_gross_sliding(&what, got, &case, v_n, v_t);
            assert!(
                (got.angle_deg() / rebound_deg - 1.0).abs() < 0.01,
                "{angle_deg} deg: rebound {} vs {rebound_deg}",
                got.angle_deg()
            );
            // The reference reproduces the closed form too.
            let (_, spin_r, _) = gross_sliding(v_n, v_t, mu, e);
            assert!((reference.spin * case.radius_m / spin_r - 1.0).abs() < 0.02);
        }
    }
}

/// Chung & Ooi test 5: constant normal speed 5 m/s, tangential speed 0.1 to
/// 70 m/s, mu 0.3, elastic (e = 1), a steel and a polyethylene sphere
/// (R 10 mm: benchmarks.md gives none, and the normalised results do not
/// depend on it) on a plane 1000 times stiffer than the sphere.
#[test]
fn test5_constant_normal_speed_varying_tangential_speed() {
    let steel = Material {
        youngs_modulus_pa: 208e9,
        poisson_ratio: 0.3,
        density_kg_m3: 7850.0,
    };
    let polyethylene = Material {
        youngs_modulus_pa: 1e9,
        poisson_ratio: 0.4,
        density_kg_m3: 1400.0,
    };
    let pair = PairCoefficients {
        friction: 0.3,
        restitution: 1.0,
    };
    for sphere in [steel, polyethylene] {
        let case = WallImpact {
            sphere,
            wall: stiffer(sphere, 1000.0),
            radius_m: 0.01,
            pair,
            cap: TangentialCap::Spring,
        };
        let v_n = 5.0;
        let transition = 3.5 * pair.friction * 2.0 * v_n;
        for v_t in [0.1, 1.0, 5.0, 10.0, 20.0, 40.0, 70.0] {
            let got = engine(&case, v_n, v_t);
            let what = format!("E {:e}, v_t {v_t}", sphere.youngs_modulus_pa);
            assert!(
                (got.normal / v_n - 1.0).abs() < 0.01,
                "{what}: normal rebound {}",
                got.normal
            );
            assert_matches(
                &what,
                got,
                reference_impact(&case, v_n, v_t),
                v_t,
                case.radius_m,
            );
            if v_t > 1.3 * transition {
                assert_gross_sliding(&what, got, &case, v_n, v_t);
            }
        }
    }
}

/// On a damped impact (e 0.3, mu 0.3, alumina on aluminium, 45 to 70
/// degrees) the LIGGGHTS and LAMMPS caps give different rebounds; the
/// engine follows the reference of the cap it is set to, and the two
/// references differ by far more than the tolerance, so this test fails on
/// the wrong law. With this much damping neither cap meets the rigid-body
/// sliding limit at 80 degrees: the LIGGGHTS cap adds the damping while the
/// spring is still below `mu |F_n|` (early in the contact), so the tangential
/// impulse exceeds `mu (1 + e) m v_n` (spin 46 % above it); the LAMMPS cap
/// stores the damping in the history, which the growing stiffness then
/// rescales, and falls 13 % short. The first is checked here.
#[test]
fn damped_impact_tells_the_two_coulomb_caps_apart() {
    let pair = PairCoefficients {
        friction: 0.3,
        restitution: 0.3,
    };
    let case = |cap| WallImpact { pair, ..test4(cap) };
    let mut largest_gap: f64 = 0.0;
    for angle_deg in [45.0, 50.0, 60.0, 70.0] {
        let (v_n, v_t) = components(3.9, angle_deg);
        let rolling_spin = 5.0 / 7.0 * v_t / 0.0025;
        let spring_ref = reference_impact(&case(TangentialCap::Spring), v_n, v_t);
        let total_ref = reference_impact(&case(TangentialCap::Total), v_n, v_t);
        largest_gap = largest_gap.max((spring_ref.spin - total_ref.spin).abs() / rolling_spin);
        for (cap, reference) in [
            (TangentialCap::Spring, spring_ref),
            (TangentialCap::Total, total_ref),
        ] {
            let got = engine(&case(cap), v_n, v_t);
            assert_matches(
                &format!("{} cap, {angle_deg} deg", cap.name()),
                got,
                reference,
                v_t,
                0.0025,
            );
        }
    }
    assert!(
        largest_gap > 0.2,
        "the two caps must differ by 10 x the spin tolerance: {largest_gap}"
    );

    let (v_n, v_t) = components(3.9, 80.0);
    let (_, spin_r, _) = gross_sliding(v_n, v_t, pair.friction, pair.restitution);
    let spring = engine(&case(TangentialCap::Spring), v_n, v_t);
    assert!(
        spring.spin * 0.0025 > 1.05 * spin_r,
        "LIGGGHTS cap: spin {} should exceed the sliding limit {}",
        spring.spin,
        spin_r / 0.0025
    );
}
