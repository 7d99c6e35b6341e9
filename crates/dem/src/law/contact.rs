//! The contact law: Hertz normal force, Mindlin tangential force with
//! history, Coulomb limit with history rescaling and viscous damping set from
//! the coefficient of restitution: LIGGGHTS 3.x `gran model hertz tangential
//! history` (the model of the study, Section 3.1 and Table 2), with the LAMMPS
//! `gran/hertz/history` cap as an option.
//!
//! With overlap `delta`, effective radius `R*`, mass `m*`, Young's modulus
//! `E*` and shear modulus `G*` of the pair:
//! - `S_n = 2 E* sqrt(R* delta)`, `k_n = 4/3 E* sqrt(R* delta)`,
//! - `S_t = 8 G* sqrt(R* delta)`, `k_t = S_t`,
//! - `beta = ln e / sqrt(ln^2 e + pi^2)`,
//! - `gamma_n = -2 sqrt(5/6) beta sqrt(S_n m*)`,
//!   `gamma_t = -2 sqrt(5/6) beta sqrt(S_t m*)`,
//! - normal force `F_n = k_n delta - gamma_n v_n` (along the normal from the
//!   partner to this body, `v_n` negative while approaching),
//! - the history `s` accumulates `v_t dt` and is projected onto the current
//!   tangent plane; the tangential force is `F_t = -k_t s - gamma_t v_t`,
//!   limited by Coulomb's `mu |F_n|` in one of two ways ([`TangentialCap`]):
//!   - [`TangentialCap::Spring`] (default; LIGGGHTS 3.x,
//!     `src/tangential_model_history.h`): the spring alone, `k_t |s|`, is
//!     compared with `mu |F_n|`. When it is larger the contact slides: the
//!     force is the spring scaled to `mu |F_n|`, the history is rescaled to
//!     give it, and the damping term is dropped. Otherwise the damping is
//!     added, and the total may then exceed `mu |F_n|`.
//!   - [`TangentialCap::Total`] (LAMMPS `gran/hertz/history`,
//!     `src/GRANULAR/pair_gran_hooke_history.cpp`): the total, spring plus
//!     damping, is compared with `mu |F_n|` and scaled down to it, and the
//!     history is set so that spring and damping give exactly that force.

use glam::DVec3;
use serde::{Deserialize, Serialize};

/// Properties of a contact pair after mixing the two materials (see
/// [`crate::law::material::mix`]).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PairLaw {
    /// Effective Young's modulus `E*`, Pa: `1/E* = (1-nu1^2)/E1 + (1-nu2^2)/E2`.
    pub youngs_eff_pa: f64,
    /// Effective shear modulus `G*`, Pa:
    /// `1/G* = 2(2-nu1)(1+nu1)/E1 + 2(2-nu2)(1+nu2)/E2`.
    pub shear_eff_pa: f64,
    /// Coulomb friction coefficient `mu`.
    pub friction: f64,
    /// `beta = ln e / sqrt(ln^2 e + pi^2)` from the restitution coefficient
    /// `e` (0 for `e = 1`).
    pub damping_beta: f64,
    /// How the Coulomb limit is applied (see the module's documentation).
    #[serde(default)]
    pub tangential_cap: TangentialCap,
}

/// Which part of the tangential force the Coulomb limit `mu |F_n|` caps.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum TangentialCap {
    /// LIGGGHTS 3.x (`src/tangential_model_history.h`), the study's code:
    /// the spring `k_t |s|` is compared with the limit; sliding rescales
    /// the spring and the history and drops the damping, sticking adds the
    /// damping on top (the total may exceed the limit).
    #[default]
    Spring,
    /// LAMMPS `gran/hertz/history` (`pair_gran_hooke_history.cpp`): spring
    /// plus damping is capped at the limit, and the history is set so that
    /// both together give the capped force.
    Total,
}

impl TangentialCap {
    /// Its name in configs: `spring` or `total`.
    pub fn name(self) -> &'static str {
        match self {
            TangentialCap::Spring => "spring",
            TangentialCap::Total => "total",
        }
    }
}

/// `beta = ln e / sqrt(ln^2 e + pi^2)` for a restitution coefficient `e` in
/// (0, 1].
pub fn damping_beta(restitution: f64) -> f64 {
    let log_e = restitution.ln();
    log_e / (log_e * log_e + std::f64::consts::PI * std::f64::consts::PI).sqrt()
}

/// Effective radius `R* = R1 R2 / (R1 + R2)`; a wall is `f64::INFINITY`.
pub fn effective_radius(radius_a_m: f64, radius_b_m: f64) -> f64 {
    if radius_b_m.is_infinite() {
        radius_a_m
    } else if radius_a_m.is_infinite() {
        radius_b_m
    } else {
        radius_a_m * radius_b_m / (radius_a_m + radius_b_m)
    }
}

/// Effective mass `m* = m1 m2 / (m1 + m2)`; a wall is `f64::INFINITY`.
pub fn effective_mass(mass_a_kg: f64, mass_b_kg: f64) -> f64 {
    effective_radius(mass_a_kg, mass_b_kg)
}

/// The geometry and kinematics of one contact, seen from body `i`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactKinematics {
    /// Overlap `delta > 0`, m.
    pub overlap_m: f64,
    /// Unit normal pointing from the partner towards body `i`.
    pub normal: DVec3,
    /// Velocity of `i`'s material point at the contact minus the partner's,
    /// m/s.
    pub relative_velocity: DVec3,
    /// Effective radius `R*`, m.
    pub radius_eff_m: f64,
    /// Effective mass `m*`, kg.
    pub mass_eff_kg: f64,
}

/// The force on body `i` of one contact (normal plus tangential), updating
/// the tangential history `shear_m` (the accumulated tangential
/// displacement) over the time step `dt_s`. Implements the module's
/// formulas; returns the total force, N.
#[inline(always)]
pub fn contact_force(
    law: &PairLaw,
    contact: &ContactKinematics,
    shear_m: &mut DVec3,
    dt_s: f64,
) -> DVec3 {
    let n = contact.normal;
    let root = (contact.radius_eff_m * contact.overlap_m).sqrt();
    let stiffness_n = 4.0 / 3.0 * law.youngs_eff_pa * root;
    let stiffness_t = 8.0 * law.shear_eff_pa * root;
    let normal_s = 2.0 * law.youngs_eff_pa * root;
    let damping_factor = -2.0 * (5.0f64 / 6.0).sqrt() * law.damping_beta;
    let gamma_n = damping_factor * (normal_s * contact.mass_eff_kg).sqrt();
    let gamma_t = damping_factor * (stiffness_t * contact.mass_eff_kg).sqrt();

    let v_n = contact.relative_velocity.dot(n);
    let force_n = stiffness_n * contact.overlap_m - gamma_n * v_n;
    let v_t = contact.relative_velocity - v_n * n;

    let tangential = tangential_force(
        shear_m,
        v_t,
        n,
        TangentialLaw {
            stiffness: stiffness_t,
            damping: gamma_t,
            limit: law.friction * force_n.abs(),
            cap: law.tangential_cap,
        },
        dt_s,
    );
    force_n * n + tangential
}

/// Stiffness, damping, Coulomb limit and cap form of the tangential spring.
#[derive(Debug, Clone, Copy)]
struct TangentialLaw {
    stiffness: f64,
    damping: f64,
    limit: f64,
    cap: TangentialCap,
}

/// Mindlin spring with history plus tangential damping under the Coulomb
/// limit (see [`TangentialCap`]); updates the history and returns the force.
#[inline(always)]
fn tangential_force(
    shear_m: &mut DVec3,
    v_t: DVec3,
    normal: DVec3,
    law: TangentialLaw,
    dt_s: f64,
) -> DVec3 {
    let mut shear = *shear_m + v_t * dt_s;
    shear -= shear.dot(normal) * normal;
    let damping_force = -law.damping * v_t;
    let (force, history) = match law.cap {
        TangentialCap::Spring => spring_cap(shear, damping_force, law),
        TangentialCap::Total => total_cap(shear, damping_force, law),
    };
    *shear_m = history;
    force
}

/// LIGGGHTS 3.x: the spring alone against the limit. Sliding gives the
/// spring scaled to the limit, no damping, and the history that gives it;
/// sticking gives spring plus damping and keeps the history.
#[inline(always)]
fn spring_cap(shear: DVec3, damping_force: DVec3, law: TangentialLaw) -> (DVec3, DVec3) {
    let spring = -law.stiffness * shear;
    let magnitude = spring.length();
    if magnitude > law.limit {
        let sliding = spring * (law.limit / magnitude);
        (sliding, -sliding / law.stiffness)
    } else {
        (spring + damping_force, shear)
    }
}

/// LAMMPS `gran/hertz/history`: spring plus damping against the limit,
/// scaled down to it, and the history set so that spring and damping give
/// the capped force: `s' = (limit / |F_t|) (s + gamma_t v_t / k_t) -
/// gamma_t v_t / k_t`.
#[inline(always)]
fn total_cap(shear: DVec3, damping_force: DVec3, law: TangentialLaw) -> (DVec3, DVec3) {
    let total = -law.stiffness * shear + damping_force;
    let magnitude = total.length();
    if magnitude <= law.limit {
        return (total, shear);
    }
    let capped = total * (law.limit / magnitude);
    let history = if law.stiffness > 0.0 {
        -(capped - damping_force) / law.stiffness
    } else {
        DVec3::ZERO
    };
    (capped, history)
}

/// The elastic energy of the Hertz spring of [`contact_force`] at overlap
/// `delta`: `E = 8/15 E* sqrt(R*) delta^(5/2)`, J, whose derivative by the
/// overlap is the elastic normal force `k_n delta = 4/3 E* sqrt(R* delta)
/// delta` (dissipation and the tangential spring apart).
pub fn hertz_elastic_energy(youngs_eff_pa: f64, radius_eff_m: f64, overlap_m: f64) -> f64 {
    8.0 / 15.0 * youngs_eff_pa * radius_eff_m.sqrt() * overlap_m.powf(2.5)
}

/// Contact duration of an undamped Hertz impact at speed `v`:
/// `t_c = 2.868 (m*^2 / (R* E*^2 v))^(1/5)`, s.
pub fn hertz_contact_time(youngs_eff_pa: f64, radius_eff_m: f64, mass_eff_kg: f64, v: f64) -> f64 {
    2.868
        * (mass_eff_kg * mass_eff_kg / (radius_eff_m * youngs_eff_pa * youngs_eff_pa * v)).powf(0.2)
}

/// Maximum overlap of an undamped Hertz impact at speed `v`:
/// `delta_max = (15 m* v^2 / (16 E* sqrt(R*)))^(2/5)`, m.
pub fn hertz_max_overlap(youngs_eff_pa: f64, radius_eff_m: f64, mass_eff_kg: f64, v: f64) -> f64 {
    (15.0 * mass_eff_kg * v * v / (16.0 * youngs_eff_pa * radius_eff_m.sqrt())).powf(0.4)
}
