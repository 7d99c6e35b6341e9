//! Torque-free rigid clumps: conservation laws and the intermediate-axis
//! (tennis-racket) instability.

mod common;

use common::{add, empty_simulation, materials};
use glam::{DQuat, DVec3};
use pancoat_dem::{Material, MaterialsConfig, PairCoefficients, ShapeTemplate};
use pancoat_geometry::ClumpSphere;

/// An asymmetric clump: three spheres, moments 1 : 2 : 3 (principal frame
/// turned against the mesh frame, so the mesh/principal mapping is used).
fn asymmetric_clump() -> ShapeTemplate {
    let spheres = [
        ClumpSphere {
            centre: DVec3::new(0.002, 0.0, 0.0),
            radius: 0.001,
        },
        ClumpSphere {
            centre: DVec3::new(-0.002, 0.0, 0.0),
            radius: 0.001,
        },
        ClumpSphere {
            centre: DVec3::new(0.0, 0.001, 0.0),
            radius: 0.001,
        },
    ];
    let axes = DQuat::from_euler(glam::EulerRot::XYZ, 0.3, -0.7, 1.1);
    ShapeTemplate::new(
        "asymmetric",
        2e-4,
        DVec3::new(1e-9, 2e-9, 3e-9),
        axes,
        DVec3::ZERO,
        &spheres,
    )
    .expect("valid clump")
}

/// Soft materials, so that the time-step check allows long steps (no
/// contact happens in these tests).
fn any_materials() -> MaterialsConfig {
    let soft = Material {
        youngs_modulus_pa: 1e5,
        ..Material::study_tablet()
    };
    materials(soft, soft, PairCoefficients::study())
}

fn world_momentum_and_energy(sim: &pancoat_dem::Simulation) -> (DVec3, f64) {
    (sim.bed.tablets.angular_momentum[0], sim.kinetic_energy())
}

#[test]
fn torque_free_clump_conserves_energy_and_angular_momentum() {
    let mut sim = empty_simulation(asymmetric_clump(), any_materials(), 1e-5);
    add(
        &mut sim,
        DVec3::ZERO,
        DVec3::ZERO,
        DVec3::new(3.0, -1.0, 2.0),
    );
    sim.refresh();
    let (momentum_0, energy_0) = world_momentum_and_energy(&sim);
    for _ in 0..100 {
        sim.run_steps(1000);
        let (momentum, energy) = world_momentum_and_energy(&sim);
        assert!(
            (energy / energy_0 - 1.0).abs() < 1e-6,
            "energy {energy} vs {energy_0}"
        );
        let drift = (momentum - momentum_0).length() / momentum_0.length();
        assert!(drift < 1e-6, "angular momentum drift {drift}");
        assert!(sim.max_quaternion_error() < 1e-12);
    }
    // The body really tumbled: the world angular velocity is not constant.
    let omega = sim.bed.tablets.angular_velocity[0];
    assert!(
        (omega - DVec3::new(3.0, -1.0, 2.0)).length() > 0.1,
        "omega {omega}"
    );
}

/// Spins about principal axis `axis` at 10 rad/s with a 1e-4 perturbation
/// and returns the smallest body-frame spin component along that axis seen
/// over 4 s, relative to the start.
fn min_spin_fraction(axis: usize) -> f64 {
    let clump = asymmetric_clump();
    let principal_to_mesh = clump.principal_to_mesh;
    let mut sim = empty_simulation(clump, any_materials(), 1e-4);
    let mut body = DVec3::splat(1e-3);
    body[axis] = 10.0;
    // World omega for a mesh frame aligned with the world.
    add(&mut sim, DVec3::ZERO, DVec3::ZERO, principal_to_mesh * body);
    sim.refresh();
    let mut smallest: f64 = 1.0;
    for _ in 0..400 {
        sim.run_steps(100);
        let q = sim.bed.tablets.orientation[0];
        let body_omega = q.inverse() * sim.bed.tablets.angular_velocity[0];
        smallest = smallest.min(body_omega[axis] / 10.0);
    }
    smallest
}

#[test]
fn rotation_about_the_intermediate_axis_is_unstable() {
    assert!(min_spin_fraction(1) < -0.5, "intermediate axis should flip");
    assert!(min_spin_fraction(0) > 0.99, "minor axis is stable");
    assert!(min_spin_fraction(2) > 0.99, "major axis is stable");
}

/// An eccentric clump (a dumbbell: two spheres of 1 mm at +-2 mm, tilted
/// 30 degrees) hits the end wall with one sphere, elastic and frictionless.
/// The impulse `J n` at the contact point `rho` from the centre of mass,
/// worked by hand from the rigid-body impact law
/// `J = -(1 + e) v_c.n / (1/m + n . (I^-1 (rho x n)) x rho)`,
/// gives the momentum `m v + J n` and angular momentum `L + rho x J n`
/// after the impact; the engine matches both within 1e-3 of the change,
/// and conserves the kinetic energy.
#[test]
fn eccentric_clump_impact_matches_the_impulse_law() {
    use glam::DMat3;
    let (radius, half_length) = (1e-3, 2e-3);
    let spheres = [
        ClumpSphere {
            centre: DVec3::new(half_length, 0.0, 0.0),
            radius,
        },
        ClumpSphere {
            centre: DVec3::new(-half_length, 0.0, 0.0),
            radius,
        },
    ];
    let (mass, moments) = (1.7e-5, DVec3::new(7e-12, 7.5e-11, 7.5e-11));
    let dumbbell = ShapeTemplate::new(
        "dumbbell",
        mass,
        moments,
        DQuat::IDENTITY,
        DVec3::ZERO,
        &spheres,
    )
    .expect("valid clump");
    let stiff = common::cast_iron();
    let elastic = PairCoefficients {
        friction: 0.0,
        restitution: 1.0,
    };
    let mut sim = empty_simulation(dumbbell, materials(stiff, stiff, elastic), 2e-10);
    let tilt = DQuat::from_rotation_y(-30f64.to_radians());
    let near_sphere = tilt * spheres[0].centre;
    let centre = DVec3::new(0.0, 0.0, 1.0 - radius - near_sphere.z - 1e-8);
    let (velocity, omega) = (DVec3::new(0.2, 0.0, 1.0), DVec3::new(0.0, 4.0, 0.0));
    let pose = pancoat_geometry::Pose {
        position: centre,
        orientation: tilt,
    };
    sim.add_tablet(0, pose, velocity, omega);
    sim.refresh();
    let energy_before = sim.kinetic_energy();
    common::run_through_contact(&mut sim, 1_000_000);

    let normal = DVec3::NEG_Z;
    let rho = near_sphere + radius * DVec3::Z;
    let rotation = DMat3::from_quat(tilt);
    let inertia = rotation * DMat3::from_diagonal(moments) * rotation.transpose();
    let inverse = inertia.inverse();
    let approach = (velocity + omega.cross(rho)).dot(normal);
    let compliance = 1.0 / mass + normal.dot((inverse * rho.cross(normal)).cross(rho));
    let impulse = -2.0 * approach / compliance * normal;
    let expected_velocity = velocity + impulse / mass;
    let expected_momentum = inertia * omega + rho.cross(impulse);

    let got_velocity = sim.bed.tablets.velocity[0];
    let got_momentum = sim.bed.tablets.angular_momentum[0];
    let dv = (expected_velocity - velocity).length();
    let dl = (expected_momentum - inertia * omega).length();
    assert!(
        (got_velocity - expected_velocity).length() < 1e-3 * dv,
        "velocity {got_velocity} vs {expected_velocity}"
    );
    assert!(
        (got_momentum - expected_momentum).length() < 1e-3 * dl,
        "angular momentum {got_momentum} vs {expected_momentum}"
    );
    let energy_after = sim.kinetic_energy();
    assert!((energy_after / energy_before - 1.0).abs() < 1e-4);
}

/// A free sphere (isotropic inertia) spinning about an oblique axis at
/// 500 rad/s, 0.05 rad per step: its angular velocity stays what it was
/// given and its orientation after 2000 steps is the closed-form turn
/// about that fixed axis by `|omega| t` (glam's axis-angle quaternion),
/// within 1e-12 rad; the five-turn splitting of the non-spherical rotor
/// is off by about 0.01 rad here, so a sphere sent through it fails this.
#[test]
fn a_free_sphere_turns_about_its_fixed_axis_at_its_rate() {
    let sphere = ShapeTemplate::sphere(0.0015, 1200.0).expect("a sphere");
    let dt_s = 1e-4;
    let mut sim = empty_simulation(sphere, any_materials(), dt_s);
    let omega = DVec3::new(300.0, -200.0, 346.41);
    add(&mut sim, DVec3::ZERO, DVec3::ZERO, omega);
    sim.refresh();
    let steps = 2000;
    sim.run_steps(steps);
    let turned = DQuat::from_axis_angle(omega.normalize(), omega.length() * dt_s * steps as f64);
    let q = sim.bed.tablets.orientation[0];
    // Twice the vector part of the quaternion between them: the angle, rad.
    let error = 2.0 * (q * turned.inverse()).xyz().length();
    assert!(
        error < 1e-12,
        "orientation {q} against {turned}: {error:e} rad apart"
    );
    let spin = sim.bed.tablets.angular_velocity[0];
    assert!(
        (spin - omega).length() < 1e-12 * omega.length(),
        "omega {spin} against {omega}"
    );
}
