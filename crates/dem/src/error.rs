//! Errors of the DEM: every one names the parameter, its value and the fix.

/// Everything that can stop a DEM run.
#[derive(Debug, thiserror::Error)]
pub enum DemError {
    /// A parameter is out of range.
    #[error("`{key}` = {value} is out of range: allowed {allowed}")]
    InvalidParameter {
        /// The config key (e.g. `materials.tablet.youngs_modulus_pa`).
        key: String,
        /// The value given.
        value: f64,
        /// The allowed range.
        allowed: String,
    },
    /// The time step is above the safe limit.
    #[error("`dem.time_step_s` = {time_step_s:e} s is above the safe limit: the largest allowed is {max_s:e} s ({fraction} of the Rayleigh time {rayleigh_s:e} s; Hertz collision time {hertz_s:e} s at stiffness x{stiffness_scale}); lower the time step or the stiffness")]
    TimeStepTooLarge {
        /// The time step asked for, s.
        time_step_s: f64,
        /// The largest allowed, s.
        max_s: f64,
        /// The fraction of the Rayleigh time allowed.
        fraction: f64,
        /// The Rayleigh time, s.
        rayleigh_s: f64,
        /// The Hertz collision time, s.
        hertz_s: f64,
        /// Factor on the moduli in force.
        stiffness_scale: f64,
    },
    /// More tablets than the pan can hold.
    #[error("`tablets.count` = {count} is more than the pan holds: allowed at most {max} for this tablet and pan (radius {radius_mm} mm, length {length_mm} mm); use fewer tablets or a larger `pan`")]
    TooManyTablets {
        /// Tablets asked for.
        count: usize,
        /// The most the pan holds.
        max: usize,
        /// Pan radius, mm.
        radius_mm: f64,
        /// Pan length, mm.
        length_mm: f64,
    },
    /// Random insertion found no room for the remaining tablets.
    #[error("filling stopped with {placed} of {count} tablets placed: no free room found; use fewer tablets or a larger `pan`")]
    FillingStalled {
        /// Tablets placed.
        placed: usize,
        /// Tablets asked for.
        count: usize,
    },
    /// A tablet has no spheres or a sphere lies outside the pan.
    #[error("{0}")]
    Setup(String),
}
