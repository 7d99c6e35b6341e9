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
    let (mut q, mut l) = ([*orientation], [*body_momentum]);
    free_rotor_steps(&mut q, &mut l, &[moments], dt_s);
    (*orientation, *body_momentum) = (q[0], l[0]);
}

/// [`free_rotor_step`] for `N` bodies side by side: each substep is taken
/// for every body before the next, so that the bodies' chains of dependent
/// operations overlap in the processor. Each body's result is bit for bit
/// what [`free_rotor_step`] gives it alone.
pub fn free_rotor_steps<const N: usize>(
    orientations: &mut [DQuat; N],
    body_momenta: &mut [DVec3; N],
    moments: &[DVec3; N],
    dt_s: f64,
) {
    let half = 0.5 * dt_s;
    let inverse = moments.map(|m| m.recip());
    let (q, l) = (orientations, body_momenta);
    for k in 0..N {
        rotate_about_axis::<0>(&mut q[k], &mut l[k], inverse[k], half);
    }
    for k in 0..N {
        rotate_about_axis::<1>(&mut q[k], &mut l[k], inverse[k], half);
    }
    for k in 0..N {
        rotate_about_axis::<2>(&mut q[k], &mut l[k], inverse[k], dt_s);
    }
    for k in 0..N {
        rotate_about_axis::<1>(&mut q[k], &mut l[k], inverse[k], half);
    }
    for k in 0..N {
        rotate_about_axis::<0>(&mut q[k], &mut l[k], inverse[k], half);
    }
    for q in q.iter_mut() {
        *q = q.normalize();
    }
}

/// The exact flow of `H_k = L_k^2 / (2 I_k)` over `dt_s` for `k = AXIS`
/// (`inverse_moments` holds the `1 / I_k`): the body turns by
/// `theta = dt L_k / I_k` about its axis `k`, and the body-frame momentum
/// turns by `-theta` about the same axis.
fn rotate_about_axis<const AXIS: usize>(
    orientation: &mut DQuat,
    body_momentum: &mut DVec3,
    inverse_moments: DVec3,
    dt_s: f64,
) {
    let theta = dt_s * body_momentum[AXIS] * inverse_moments[AXIS];
    let (sin_half, cos_half) = sin_cos(0.5 * theta);
    // Double-angle formulas: one sin_cos per substep.
    let (sin, cos) = (2.0 * sin_half * cos_half, 1.0 - 2.0 * sin_half * sin_half);
    let (a, b) = ((AXIS + 1) % 3, (AXIS + 2) % 3);
    let (la, lb) = (body_momentum[a], body_momentum[b]);
    body_momentum[a] = cos * la + sin * lb;
    body_momentum[b] = -sin * la + cos * lb;
    *orientation = turn_about_axis::<AXIS>(*orientation, sin_half, cos_half);
}

/// `q * r` for the rotation `r = cos_half + sin_half e_AXIS` about a
/// principal axis, written out (`r` has two non-zero components, so this
/// is half the work of a general quaternion product).
fn turn_about_axis<const AXIS: usize>(q: DQuat, sin_half: f64, cos_half: f64) -> DQuat {
    let (s, c) = (sin_half, cos_half);
    let (x, y, z, w) = (q.x, q.y, q.z, q.w);
    match AXIS {
        0 => DQuat::from_xyzw(c * x + w * s, c * y + z * s, c * z - y * s, c * w - x * s),
        1 => DQuat::from_xyzw(c * x - z * s, c * y + w * s, c * z + x * s, c * w - y * s),
        _ => DQuat::from_xyzw(c * x + y * s, c * y - x * s, c * z + w * s, c * w - z * s),
    }
}

/// Below this magnitude (rad) [`sin_cos`] uses its Taylor polynomials.
const SMALL_ANGLE_RAD: f64 = 0.125;

/// Below this magnitude (rad) the polynomials stop at `x^5` and `x^6`.
const TINY_ANGLE_RAD: f64 = 1.0 / 512.0;

/// `(sin x, cos x)`. The rotor's angles are `|omega| dt / 2`, about 1e-5 to
/// 1e-2 rad, so for `|x| < 1/8` Taylor polynomials replace the library call:
/// to `x^9` and `x^10`, whose truncation errors (below `2.3e-17 |x|` and
/// `3e-20`) are under half an ulp, and for `|x| < 1/512` to `x^5` and
/// `x^6` (errors below `1.1e-20 |x|` and `5.3e-27`). Otherwise the library's
/// `sin_cos`.
pub fn sin_cos(x: f64) -> (f64, f64) {
    const S: [f64; 4] = [-1.0 / 6.0, 1.0 / 120.0, -1.0 / 5040.0, 1.0 / 362_880.0];
    const C: [f64; 5] = [
        -0.5,
        1.0 / 24.0,
        -1.0 / 720.0,
        1.0 / 40_320.0,
        -1.0 / 3_628_800.0,
    ];
    let x2 = x * x;
    if x.abs() < TINY_ANGLE_RAD {
        let sin = x + x * x2 * (S[0] + x2 * S[1]);
        let cos = 1.0 + x2 * (C[0] + x2 * (C[1] + x2 * C[2]));
        return (sin, cos);
    }
    if x.abs() >= SMALL_ANGLE_RAD {
        return x.sin_cos();
    }
    let sin = x + x * x2 * (S[0] + x2 * (S[1] + x2 * (S[2] + x2 * S[3])));
    let cos = 1.0 + x2 * (C[0] + x2 * (C[1] + x2 * (C[2] + x2 * (C[3] + x2 * C[4]))));
    (sin, cos)
}

/// Whether `moments` are one moment three times (a solid sphere, or any
/// body of isotropic inertia): its free rotation is then a turn about a
/// fixed axis (see [`isotropic_spin`]).
#[inline]
pub fn is_isotropic(moments: DVec3) -> bool {
    moments.x == moments.y && moments.y == moments.z
}

/// One free-rotor step of `dt_s` for a body whose principal moments are
/// all `moment` (see [`is_isotropic`]), exactly: its angular velocity
/// `omega = L / I` (world frame) stays fixed, and it turns by `|omega| dt`
/// about it, `q <- (cos(|omega| dt / 2), sin(|omega| dt / 2) omega /
/// |omega|) q`. The splitting of [`free_rotor_steps`] gives the same turn
/// to its order (`O(dt^3)` per step), in five turns. Returns the new
/// orientation and the angular velocity.
#[inline]
pub fn isotropic_spin(
    orientation: DQuat,
    momentum: DVec3,
    moment: f64,
    dt_s: f64,
) -> (DQuat, DVec3) {
    let omega = momentum / moment;
    let rate = omega.length();
    if rate == 0.0 {
        return (orientation, omega);
    }
    let (sin_half, cos_half) = sin_cos(0.5 * rate * dt_s);
    let axis = omega / rate;
    let turn = DQuat::from_xyzw(
        sin_half * axis.x,
        sin_half * axis.y,
        sin_half * axis.z,
        cos_half,
    );
    ((turn * orientation).normalize(), omega)
}

/// The body-frame angular momentum `q^-1 L` of world momentum `momentum`.
pub fn body_momentum(orientation: DQuat, momentum: DVec3) -> DVec3 {
    orientation.inverse() * momentum
}

/// World-frame angular velocity `omega = q (L_body / I)` from the world
/// angular momentum `momentum` and orientation `orientation`.
/// For isotropic moments, `L / I` itself (as [`isotropic_spin`]).
pub fn angular_velocity(orientation: DQuat, momentum: DVec3, moments: DVec3) -> DVec3 {
    if is_isotropic(moments) {
        return momentum / moments.x;
    }
    let body = body_momentum(orientation, momentum);
    orientation * (body / moments)
}

/// Rotational kinetic energy `sum_k L_k^2 / (2 I_k)`, J.
pub fn rotational_energy(orientation: DQuat, momentum: DVec3, moments: DVec3) -> f64 {
    let body = orientation.inverse() * momentum;
    0.5 * (body * body / moments).element_sum()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn small_angle_sin_cos_matches_the_library_to_an_ulp() {
        let mut worst = (0.0f64, 0.0f64);
        for k in 1..=20_000 {
            // Log-spaced angles from 1e-9 up to just under the threshold
            // (both polynomial ranges), both signs.
            let magnitude = 1e-9 * (SMALL_ANGLE_RAD * 0.999 / 1e-9).powf(k as f64 / 20_000.0);
            for x in [magnitude, -magnitude] {
                let (sin, cos) = sin_cos(x);
                let (sin_ref, cos_ref) = x.sin_cos();
                let ulps = |got: f64, want: f64| (got - want).abs() / (want.abs() * f64::EPSILON);
                worst.0 = worst.0.max(ulps(sin, sin_ref));
                worst.1 = worst.1.max(ulps(cos, cos_ref));
            }
        }
        assert!(
            worst.0 <= 2.0 && worst.1 <= 2.0,
            "worst sin, cos errors in ulps: {worst:?}"
        );
    }

    #[test]
    fn side_by_side_rotor_steps_equal_single_ones_bit_for_bit() {
        let orientations = [
            DQuat::from_xyzw(0.3, -0.5, 0.2, 0.78).normalize(),
            DQuat::from_xyzw(-0.1, 0.9, 0.05, 0.4).normalize(),
            DQuat::IDENTITY,
            DQuat::from_xyzw(0.6, 0.1, -0.7, 0.2).normalize(),
        ];
        // Angles in both polynomial ranges and beyond them.
        let momenta = [
            DVec3::new(1e-7, -2e-7, 3e-8),
            DVec3::new(4e-5, 1e-5, -2e-5),
            DVec3::new(-3e-3, 2e-3, 1e-3),
            DVec3::ZERO,
        ];
        let moments = [
            DVec3::new(1e-9, 2e-9, 3e-9),
            DVec3::new(2e-9, 2e-9, 1e-9),
            DVec3::new(1e-9, 1.5e-9, 1.7e-9),
            DVec3::new(3e-9, 1e-9, 2e-9),
        ];
        let (mut q, mut l) = (orientations, momenta);
        free_rotor_steps(&mut q, &mut l, &moments, 1e-4);
        for k in 0..4 {
            let (mut q1, mut l1) = (orientations[k], momenta[k]);
            free_rotor_step(&mut q1, &mut l1, moments[k], 1e-4);
            assert_eq!((q[k], l[k]), (q1, l1), "lane {k}");
        }
    }

    #[test]
    fn axis_turn_is_the_quaternion_product() {
        let q = DQuat::from_xyzw(0.3, -0.5, 0.2, 0.78).normalize();
        let (s, c) = (0.25f64.sin(), 0.25f64.cos());
        let expected = [
            q * DQuat::from_xyzw(s, 0.0, 0.0, c),
            q * DQuat::from_xyzw(0.0, s, 0.0, c),
            q * DQuat::from_xyzw(0.0, 0.0, s, c),
        ];
        let got = [
            turn_about_axis::<0>(q, s, c),
            turn_about_axis::<1>(q, s, c),
            turn_about_axis::<2>(q, s, c),
        ];
        for (got, expected) in got.iter().zip(&expected) {
            assert!(
                (*got - *expected).length() < 1e-15,
                "{got:?} vs {expected:?}"
            );
        }
    }
}
