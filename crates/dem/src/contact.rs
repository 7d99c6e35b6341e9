//! The contact law: Hertz normal force, Mindlin tangential force with
//! history, Coulomb limit with history rescaling and viscous damping set from
//! the coefficient of restitution, as LIGGGHTS `gran model hertz tangential
//! history` (the model of the study, Section 3.1 and Table 2).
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
//! - tangential force `F_t = -k_t s - gamma_t v_t`, where the history `s`
//!   accumulates `v_t dt` and is projected onto the current tangent plane;
//!   when `|F_t| > mu |F_n|` the total tangential force (spring and
//!   damping) is capped at `mu |F_n|` and `s` is reset so that it gives
//!   exactly that force (as LIGGGHTS does).

use glam::DVec3;
use serde::{Deserialize, Serialize};

/// Properties of a contact pair after mixing the two materials (see
/// [`crate::material::mix`]).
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

/// Hertz normal stiffness `k_n = 4/3 E* sqrt(R* delta)`, N/m.
pub fn hertz_stiffness(law: &PairLaw, radius_eff_m: f64, overlap_m: f64) -> f64 {
    4.0 / 3.0 * law.youngs_eff_pa * (radius_eff_m * overlap_m).sqrt()
}

/// The elastic Hertz force `F = 4/3 E* sqrt(R*) delta^(3/2)`, N.
pub fn hertz_elastic_force(law: &PairLaw, radius_eff_m: f64, overlap_m: f64) -> f64 {
    hertz_stiffness(law, radius_eff_m, overlap_m) * overlap_m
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
        },
        dt_s,
    );
    force_n * n + tangential
}

/// Stiffness, damping and Coulomb limit of the tangential spring.
#[derive(Debug, Clone, Copy)]
struct TangentialLaw {
    stiffness: f64,
    damping: f64,
    limit: f64,
}

/// Mindlin spring with history plus tangential damping, the total capped at
/// the Coulomb limit as LIGGGHTS does: when `|F_t| > mu |F_n|` the force is
/// scaled down to the limit and the history set so that spring and damping
/// give exactly that force, `s' = (limit / |F_t|) (s + gamma_t v_t / k_t) -
/// gamma_t v_t / k_t`.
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
    let total = -law.stiffness * shear + damping_force;
    let magnitude = total.length();
    let force = if magnitude > law.limit {
        let capped = total * (law.limit / magnitude);
        shear = if law.stiffness > 0.0 {
            -(capped - damping_force) / law.stiffness
        } else {
            DVec3::ZERO
        };
        capped
    } else {
        total
    };
    *shear_m = shear;
    force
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
