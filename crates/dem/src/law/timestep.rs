//! Time-step limits: the Rayleigh time of the smallest sphere and the Hertz
//! collision time of a typical tablet impact.

use serde::{Deserialize, Serialize};

use crate::law::contact::{effective_mass, effective_radius, hertz_contact_time, PairLaw};
use crate::law::material::Material;

/// Default largest time step as a fraction of the Rayleigh time. 30 %
/// accepts the study's 1e-6 s at E = 5 GPa for its clumps (spheres of about
/// 1.2-1.5 mm); 20-40 % are the usual choices in DEM practice.
pub const DEFAULT_RAYLEIGH_FRACTION: f64 = 0.3;

/// Speed used for the Hertz collision time, m/s (the fastest impacts of a
/// tablet falling in the pan, about `sqrt(2 g D)` for a 72 mm pan).
pub const TYPICAL_IMPACT_SPEED_M_S: f64 = 1.2;

/// Rayleigh time `T_R = pi R sqrt(rho / G) / (0.1631 nu + 0.8766)`, s.
pub fn rayleigh_time(radius_m: f64, material: &Material) -> f64 {
    let nu = material.poisson_ratio;
    std::f64::consts::PI * radius_m * (material.density_kg_m3 / material.shear_modulus_pa()).sqrt()
        / (0.1631 * nu + 0.8766)
}

/// The characteristic times of a set-up, s.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct TimeScales {
    /// Rayleigh time of the smallest sphere.
    pub rayleigh_s: f64,
    /// Hertz contact time of two tablets (clump masses, smallest spheres) at
    /// [`TYPICAL_IMPACT_SPEED_M_S`].
    pub hertz_s: f64,
    /// Largest time step allowed.
    pub max_time_step_s: f64,
}

/// Computes the time scales for tablets of mass `tablet_mass_kg` made of
/// spheres no smaller than `min_radius_m`.
pub fn time_scales(
    min_radius_m: f64,
    tablet_mass_kg: f64,
    material: &Material,
    law: &PairLaw,
    rayleigh_fraction: f64,
) -> TimeScales {
    let rayleigh_s = rayleigh_time(min_radius_m, material);
    let hertz_s = hertz_contact_time(
        law.youngs_eff_pa,
        effective_radius(min_radius_m, min_radius_m),
        effective_mass(tablet_mass_kg, tablet_mass_kg),
        TYPICAL_IMPACT_SPEED_M_S,
    );
    TimeScales {
        rayleigh_s,
        hertz_s,
        max_time_step_s: rayleigh_fraction * rayleigh_s,
    }
}
