//! Helpers shared by the integration tests: small set-ups of the engine.
#![allow(dead_code)]

use glam::{DQuat, DVec3};
use pancoat_dem::{
    DemConfig, Material, MaterialsConfig, PairCoefficients, PanConfig, ShapeTemplate, Simulation,
    SimulationSetup,
};
use pancoat_geometry::Pose;

/// A simulation with no gravity, a pan of radius 1 m and length 2 m at
/// rest, real stiffness, the given materials and time step, and no
/// tablets yet.
pub fn empty_simulation(shape: ShapeTemplate, materials: MaterialsConfig, dt_s: f64) -> Simulation {
    let dem = DemConfig {
        time_step_s: Some(dt_s),
        stiffness_scale: Some(1.0),
        duration_s: Some(0.0),
        max_rayleigh_fraction: 1.0,
        ..DemConfig::default()
    };
    let pan = PanConfig {
        radius_mm: 1000.0,
        length_mm: 2000.0,
        speed_rpm: 0.0,
    };
    let mut setup = SimulationSetup::single_shape(shape, 0, pan, materials, dem, 7);
    setup.gravity_m_s2 = DVec3::ZERO;
    Simulation::new(&setup).expect("valid set-up")
}

/// Materials with the same pair coefficients everywhere.
pub fn materials(sphere: Material, wall: Material, pair: PairCoefficients) -> MaterialsConfig {
    MaterialsConfig {
        tablet: sphere,
        pan: wall,
        tablet_tablet: pair,
        tablet_pan: pair,
    }
}

/// Adds a tablet at `position` with the given velocities.
pub fn add(sim: &mut Simulation, position: DVec3, velocity: DVec3, omega: DVec3) {
    let pose = Pose {
        position,
        orientation: DQuat::IDENTITY,
    };
    sim.add_tablet(0, pose, velocity, omega);
}

/// Whether any contact is active now.
pub fn in_contact(sim: &Simulation) -> bool {
    sim.diagnostics().contacts > 0
}

/// Runs until the contact that starts within `max_steps` has ended; returns
/// the number of steps in contact.
pub fn run_through_contact(sim: &mut Simulation, max_steps: usize) -> usize {
    let mut steps_in_contact = 0;
    let mut started = false;
    for _ in 0..max_steps {
        sim.step();
        let touching = in_contact(sim);
        if touching {
            started = true;
            steps_in_contact += 1;
        } else if started {
            return steps_in_contact;
        }
    }
    panic!("the contact did not end within {max_steps} steps");
}

/// Alumina (Chung & Ooi tests 3 and 4): E 380 GPa, nu 0.23, rho 4000.
pub fn alumina() -> Material {
    Material {
        youngs_modulus_pa: 380e9,
        poisson_ratio: 0.23,
        density_kg_m3: 4000.0,
    }
}
