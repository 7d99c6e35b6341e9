//! Errors of the DEM: every one names the parameter, its value and the fix.

use std::fmt;

use glam::DVec3;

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
    /// The pan's mesh could not be read or built, or is unusable.
    #[error("the pan's mesh (`pan.mesh_file` or the pan's baffles and ends): {problem}")]
    PanMesh {
        /// What is wrong with it.
        problem: pancoat_geometry::GeometryError,
    },
    /// A pan mesh read as a two-sided soup holds no enclosed space at its
    /// point inside.
    #[error("the pan's mesh is not one closed, consistently wound surface, so its walls are taken as two-sided and the tablets' space as what is reached from ({:.1}, {:.1}, {:.1}) mm in the pan's frame without crossing a wall: {problem}", inside_mm[0], inside_mm[1], inside_mm[2])]
    PanSpace {
        /// The point inside, mm, pan frame.
        inside_mm: [f64; 3],
        /// What is wrong and the fix.
        problem: String,
    },
    /// The wall settings contradict each other.
    #[error("{reason}")]
    InvalidPanWalls {
        /// What is wrong and the fix.
        reason: String,
    },
    /// Random insertion found no room for the remaining tablets.
    #[error("filling stopped with {placed} of {count} tablets placed: no free room found; use fewer tablets or a larger `pan`")]
    FillingStalled {
        /// Tablets placed.
        placed: usize,
        /// Tablets asked for.
        count: usize,
    },
    /// A guard found the bed blown up (see [`crate::run::guard`]).
    #[error("the run stopped at t = {time_s:.4} s ({stage}): {violation}; likely cause: a time step too long for the stiffness (dt = {dt_s:e} s is {fraction:.2} of the Rayleigh time {rayleigh_s:.3e} s; try half of it with `dem.time_step_s`), or moduli, densities or sizes in the wrong units")]
    Blowup {
        /// Simulated time, s.
        time_s: f64,
        /// The stage (`fill`, `settle`, `rotate`).
        stage: &'static str,
        /// What the guard found.
        violation: Violation,
        /// The time step, s.
        dt_s: f64,
        /// The time step over the Rayleigh time.
        fraction: f64,
        /// The Rayleigh time, s.
        rayleigh_s: f64,
    },
    /// A tablet's clump has no sphere.
    #[error("tablet `{tablet}` has no clump spheres; give `tablets.spheres` >= 1 or a `tablets.clump_file`")]
    NoClumpSpheres {
        /// The tablet's name.
        tablet: String,
    },
    /// A set-up without a tablet shape.
    #[error("no tablet shape given")]
    NoShapes,
    /// A tablet names a shape the set-up does not have.
    #[error("tablet shape index {index} does not exist (the set-up has {shapes} shapes)")]
    UnknownShapeIndex {
        /// The index given.
        index: u32,
        /// The shapes there are.
        shapes: usize,
    },
    /// A saved bed that was not filled completely.
    #[error(
        "the bed is not filled yet ({pending} tablets still to insert); save it after settling"
    )]
    BedNotFilled {
        /// Tablets still to insert.
        pending: usize,
    },
    /// A saved bed with another tablet count than the config's.
    #[error("the bed holds {bed} tablets but the config asks for `tablets.count` = {config}; use the bed's count")]
    BedCountDiffers {
        /// Tablets in the bed.
        bed: usize,
        /// Tablets in the config.
        config: usize,
    },
    /// A saved bed of other tablets than the config's.
    #[error("the bed's tablets differ from the config's (shape, clump or density); use the `[tablets]` and `materials.tablet.density_kg_m3` the bed was made with")]
    BedTabletsDiffer,
    /// A saved bed made in another pan.
    #[error("the bed was made in a pan of {bed_radius_mm} x {bed_length_mm} mm but the config's is {radius_mm} x {length_mm} mm, or the walls differ (exact or mesh, its file, baffles, ends); use the bed's `[pan]` settings")]
    BedPanDiffers {
        /// The bed's pan radius, mm.
        bed_radius_mm: f64,
        /// The bed's pan length, mm.
        bed_length_mm: f64,
        /// The config's pan radius, mm.
        radius_mm: f64,
        /// The config's pan length, mm.
        length_mm: f64,
    },
    /// Filling or settling stopped by a [`crate::StopRequest`].
    #[error("filling and settling stopped when asked, at t = {time_s} s")]
    Stopped {
        /// Simulated time at the stop, s.
        time_s: f64,
    },
}

/// What a guard found.
#[derive(Debug, Clone, PartialEq)]
pub enum Violation {
    /// A tablet's position, velocity or angular velocity is not finite.
    NotFinite {
        /// The tablet (public index).
        tablet: usize,
    },
    /// Two spheres, or a sphere and a wall, overlap too deeply.
    Overlap {
        /// A tablet of the deepest contact (public index).
        tablet: usize,
        /// The overlap over the smaller radius.
        ratio: f64,
        /// The limit.
        limit: f64,
    },
    /// A tablet's centre is outside the pan.
    OutsidePan {
        /// The tablet (public index).
        tablet: usize,
        /// Its centre, m.
        position: DVec3,
    },
    /// The kinetic energy grew too fast.
    EnergyJump {
        /// The energy now, J.
        now_j: f64,
        /// The energy it is compared with, J.
        before_j: f64,
        /// The factor allowed.
        factor: f64,
    },
}

impl fmt::Display for Violation {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Violation::NotFinite { tablet } => {
                write!(f, "tablet {tablet} has a non-finite position or velocity")
            }
            Violation::Overlap {
                tablet,
                ratio,
                limit,
            } => write!(
                f,
                "tablet {tablet} overlaps by {ratio:.3} of a sphere radius (limit {limit}, `dem.guards.max_overlap_ratio`)"
            ),
            Violation::OutsidePan { tablet, position } => write!(
                f,
                "tablet {tablet} is outside the pan, at ({:.4}, {:.4}, {:.4}) m",
                position.x, position.y, position.z
            ),
            Violation::EnergyJump {
                now_j,
                before_j,
                factor,
            } => write!(
                f,
                "the kinetic energy jumped from {before_j:.3e} J to {now_j:.3e} J in one output interval (more than x{factor}, `dem.guards.kinetic_energy_jump`)"
            ),
        }
    }
}
