//! Guards: checks of the state after every output interval that stop a run
//! whose bed has blown up (a time step too long for the stiffness, a wrong
//! unit in a config) before it writes hours of nonsense: a non-finite
//! position or velocity, an overlap deeper than a set fraction of a sphere's
//! radius, a tablet outside the pan, and (while rotating) a jump of the
//! kinetic energy by more than a set factor.

pub use crate::config::{GuardConfig, DEFAULT_KINETIC_ENERGY_JUMP};
use crate::error::DemError;
pub use crate::error::Violation;
use crate::law::contact::hertz_max_overlap;
use crate::law::timestep::TYPICAL_IMPACT_SPEED_M_S;
use crate::run::simulation::Simulation;

/// The default overlap limit is this many times the Hertz overlap of two
/// tablets meeting at [`TYPICAL_IMPACT_SPEED_M_S`] (relative to the
/// smallest sphere's radius): ~0.054 at the study's stiffness, the cap
/// below at the quick preset's (whose deepest overlaps while filling are
/// ~0.15).
pub const OVERLAP_LIMIT_FACTOR: f64 = 4.0;

/// The default overlap limit never exceeds this fraction of a radius.
pub const MAX_OVERLAP_LIMIT: f64 = 0.5;

impl Simulation {
    /// The overlap limit in force: `dem.guards.max_overlap_ratio`, or
    /// [`OVERLAP_LIMIT_FACTOR`] times the Hertz overlap at
    /// [`TYPICAL_IMPACT_SPEED_M_S`] of two of the lightest tablets on their
    /// smallest spheres, at most [`MAX_OVERLAP_LIMIT`].
    pub fn overlap_limit(&self) -> f64 {
        if let Some(limit) = self.model.dem.guards.max_overlap_ratio {
            return limit;
        }
        let radius = self
            .model
            .shapes
            .iter()
            .map(|s| s.min_radius_m())
            .fold(f64::INFINITY, f64::min);
        let mass = self
            .model
            .shapes
            .iter()
            .map(|s| s.mass_kg)
            .fold(f64::INFINITY, f64::min);
        let youngs_eff = self.model.laws.tablet_tablet.youngs_eff_pa;
        let overlap = hertz_max_overlap(
            youngs_eff,
            radius / 2.0,
            mass / 2.0,
            TYPICAL_IMPACT_SPEED_M_S,
        );
        (OVERLAP_LIMIT_FACTOR * overlap / radius).min(MAX_OVERLAP_LIMIT)
    }

    /// Checks the state (between runs of steps, so in the public order)
    /// against the guards; `previous_kinetic_energy_j`, when given, also
    /// arms the energy guard (while rotating).
    pub fn check_guards(&self, previous_kinetic_energy_j: Option<f64>) -> Result<(), Violation> {
        let t = &self.bed.tablets;
        for k in 0..t.len() {
            let finite = t.position[k].is_finite()
                && t.velocity[k].is_finite()
                && t.angular_velocity[k].is_finite();
            if !finite {
                return Err(Violation::NotFinite { tablet: k });
            }
        }
        self.check_overlaps()?;
        for k in 0..t.len() {
            if !self.bed.pan.contains(t.position[k], 0.0, 0.0) {
                return Err(Violation::OutsidePan {
                    tablet: k,
                    position: t.position[k],
                });
            }
        }
        if let Some(before) = previous_kinetic_energy_j {
            let now = self.kinetic_energy();
            let wall_speed = self.bed.pan.target_omega_rad_s.abs() * self.bed.pan.radius_m;
            let moving_bed = 0.5 * t.mass.iter().sum::<f64>() * wall_speed * wall_speed;
            let factor = self.model.dem.guards.kinetic_energy_jump;
            let reference = before.max(moving_bed);
            if now > factor * reference {
                return Err(Violation::EnergyJump {
                    now_j: now,
                    before_j: reference,
                    factor,
                });
            }
        }
        Ok(())
    }

    /// The error of a run stopped by `violation`, with the time, the stage
    /// and the time step against the Rayleigh time.
    pub fn blowup(&self, violation: Violation) -> DemError {
        let rayleigh_s = self.model.time_scales.rayleigh_s;
        DemError::Blowup {
            time_s: self.bed.time_s,
            stage: self.drivers.stage.name(),
            violation,
            dt_s: self.model.dt_s,
            fraction: self.model.dt_s / rayleigh_s,
            rayleigh_s,
        }
    }

    fn check_overlaps(&self) -> Result<(), Violation> {
        let limit = self.overlap_limit();
        let deepest = self.contact_statistics();
        match deepest.deepest_tablet {
            Some(tablet) if deepest.max_overlap_ratio > limit => Err(Violation::Overlap {
                tablet,
                ratio: deepest.max_overlap_ratio,
                limit,
            }),
            _ => Ok(()),
        }
    }
}
