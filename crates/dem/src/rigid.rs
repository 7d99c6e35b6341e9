//! Rigid-body rotation for a non-spherical inertia tensor.
//!
//! Scheme: the symplectic splitting of Dullweber, Leimkuhler and McLachlan
//! (J. Chem. Phys. 107, 5840, 1997; the NO_SQUISH free-rotor substeps of
//! Miller et al. 2002). The free-rotor Hamiltonian
//! `H = sum_k L_k^2 / (2 I_k)` (body-frame angular momentum `L`, principal
//! moments `I_k`) is split into its three terms; each is integrated exactly
//! as a rotation about one principal axis, in the symmetric order
//! `1(h/2) 2(h/2) 3(h) 2(h/2) 1(h/2)`. Why this one: it is time-reversible
//! and symplectic (energy error bounded, no drift), it conserves the world
//! angular momentum exactly (each substep is an exact flow), and the
//! quaternion stays unit length because it is only ever multiplied by unit
//! quaternions. Torques enter as half-step kicks of the world-frame angular
//! momentum (velocity Verlet).

use glam::{DQuat, DVec3};

/// Rotates `orientation` (principal frame to world) and the body-frame
/// angular momentum `body_momentum` through one free-rotor step of `dt_s`
/// for principal moments `moments`.
pub fn free_rotor_step(
    orientation: &mut DQuat,
    body_momentum: &mut DVec3,
    moments: DVec3,
    dt_s: f64,
) {
    let half = 0.5 * dt_s;
    rotate_about_axis(orientation, body_momentum, moments, 0, half);
    rotate_about_axis(orientation, body_momentum, moments, 1, half);
    rotate_about_axis(orientation, body_momentum, moments, 2, dt_s);
    rotate_about_axis(orientation, body_momentum, moments, 1, half);
    rotate_about_axis(orientation, body_momentum, moments, 0, half);
    *orientation = orientation.normalize();
}

/// The exact flow of `H_k = L_k^2 / (2 I_k)` over `dt_s`: the body turns by
/// `theta = dt L_k / I_k` about its axis `k`, and the body-frame momentum
/// turns by `-theta` about the same axis.
fn rotate_about_axis(
    orientation: &mut DQuat,
    body_momentum: &mut DVec3,
    moments: DVec3,
    axis: usize,
    dt_s: f64,
) {
    let theta = dt_s * body_momentum[axis] / moments[axis];
    let (sin_half, cos_half) = (0.5 * theta).sin_cos();
    // Double-angle formulas: one sin_cos per substep.
    let (sin, cos) = (2.0 * sin_half * cos_half, 1.0 - 2.0 * sin_half * sin_half);
    let (a, b) = ((axis + 1) % 3, (axis + 2) % 3);
    let (la, lb) = (body_momentum[a], body_momentum[b]);
    body_momentum[a] = cos * la + sin * lb;
    body_momentum[b] = -sin * la + cos * lb;
    let mut vector = DVec3::ZERO;
    vector[axis] = sin_half;
    *orientation *= DQuat::from_xyzw(vector.x, vector.y, vector.z, cos_half);
}

/// World-frame angular velocity `omega = q (L_body / I)` from the world
/// angular momentum `momentum` and orientation `orientation`.
pub fn angular_velocity(orientation: DQuat, momentum: DVec3, moments: DVec3) -> DVec3 {
    let body = orientation.inverse() * momentum;
    orientation * (body / moments)
}

/// Rotational kinetic energy `sum_k L_k^2 / (2 I_k)`, J.
pub fn rotational_energy(orientation: DQuat, momentum: DVec3, moments: DVec3) -> f64 {
    let body = orientation.inverse() * momentum;
    0.5 * (body * body / moments).element_sum()
}
