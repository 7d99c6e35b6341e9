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
        ..PanConfig::default()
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

/// Cast iron (Chung & Ooi test 3's wall): E 100 GPa, nu 0.25, rho 7000.
pub fn cast_iron() -> Material {
    Material {
        youngs_modulus_pa: 100e9,
        poisson_ratio: 0.25,
        density_kg_m3: 7000.0,
    }
}

/// Aluminium alloy (Chung & Ooi test 4's wall): E 70 GPa, nu 0.33, rho 2700.
pub fn aluminium() -> Material {
    Material {
        youngs_modulus_pa: 70e9,
        poisson_ratio: 0.33,
        density_kg_m3: 2700.0,
    }
}

/// A wall `factor` times stiffer than `sphere` (the "rigid" plane of
/// Chung & Ooi tests 2 and 5).
pub fn stiffer(sphere: Material, factor: f64) -> Material {
    Material {
        youngs_modulus_pa: sphere.youngs_modulus_pa * factor,
        ..sphere
    }
}

/// `E*` of a pair, written out here (not the engine's `mix`):
/// `1/E* = (1-nu1^2)/E1 + (1-nu2^2)/E2`.
pub fn youngs_eff(a: &Material, b: &Material) -> f64 {
    let c = |m: &Material| (1.0 - m.poisson_ratio.powi(2)) / m.youngs_modulus_pa;
    1.0 / (c(a) + c(b))
}

/// `G*` of a pair, written out here:
/// `1/G* = 2(2-nu1)(1+nu1)/E1 + 2(2-nu2)(1+nu2)/E2`.
pub fn shear_eff(a: &Material, b: &Material) -> f64 {
    let c = |m: &Material| {
        2.0 * (2.0 - m.poisson_ratio) * (1.0 + m.poisson_ratio) / m.youngs_modulus_pa
    };
    1.0 / (c(a) + c(b))
}

/// Solid sphere mass, kg.
pub fn sphere_mass(material: &Material, radius_m: f64) -> f64 {
    material.density_kg_m3 * 4.0 / 3.0 * std::f64::consts::PI * radius_m.powi(3)
}

/// Duration of an elastic Hertz impact, written out here:
/// `t_c = 2.868 (m*^2 / (R* E*^2 v))^(1/5)`, s.
pub fn contact_time(youngs_eff_pa: f64, radius_eff_m: f64, mass_eff_kg: f64, speed: f64) -> f64 {
    2.868 * (mass_eff_kg.powi(2) / (radius_eff_m * youngs_eff_pa.powi(2) * speed)).powf(0.2)
}

/// A sphere impact on the pan's end wall at `z = +1 m`.
#[derive(Debug, Clone, Copy)]
pub struct WallImpact {
    /// The sphere's material.
    pub sphere: Material,
    /// The wall's material.
    pub wall: Material,
    /// Sphere radius, m.
    pub radius_m: f64,
    /// Friction and restitution.
    pub pair: PairCoefficients,
    /// The Coulomb cap.
    pub cap: pancoat_dem::TangentialCap,
}

impl WallImpact {
    /// The simulation just before contact, moving at `velocity` (+z is
    /// towards the wall), with a step of 1/2000 of the Hertz contact time.
    pub fn simulation(&self, velocity: DVec3) -> Simulation {
        let shape =
            ShapeTemplate::sphere(self.radius_m, self.sphere.density_kg_m3).expect("sphere");
        let t_c = contact_time(
            youngs_eff(&self.sphere, &self.wall),
            self.radius_m,
            shape.mass_kg,
            velocity.z,
        );
        let mut sim = empty_simulation(
            shape,
            materials(self.sphere, self.wall, self.pair),
            t_c / 2000.0,
        );
        sim.model.laws.tablet_pan.tangential_cap = self.cap;
        let gap = 1e-4 * self.radius_m;
        add(
            &mut sim,
            DVec3::new(0.0, 0.0, 1.0 - self.radius_m - gap),
            velocity,
            DVec3::ZERO,
        );
        sim.refresh();
        sim
    }

    /// Velocity and angular velocity after the impact.
    pub fn rebound(&self, velocity: DVec3) -> (DVec3, DVec3) {
        let mut sim = self.simulation(velocity);
        run_through_contact(&mut sim, 1_000_000);
        (
            sim.bed.tablets.velocity[0],
            sim.bed.tablets.angular_velocity[0],
        )
    }
}

/// The flat tablet as a 7-sphere clump: the engine's tests keep the bed
/// their tolerances were made on, whatever the product's default clump
/// (docs/reproduction.md, "Convergence in the sphere count").
pub fn seven_sphere_flat_tablet() -> ShapeTemplate {
    let tablet = pancoat_geometry::builtin_tablet("flat")
        .expect("flat")
        .build_with(pancoat_geometry::ClumpOptions {
            sphere_count: 7,
            ..pancoat_geometry::ClumpOptions::default()
        })
        .expect("builds");
    ShapeTemplate::from_tablet(&tablet, None, 1300.0).expect("template")
}
