//! Exact mass properties of a closed triangle mesh by polyhedral integration.
//!
//! The mesh is split into tetrahedra from the origin to each triangle; the
//! volume, first and second moments of each tetrahedron are closed forms, and
//! their signed sum is exact for the polyhedron (no sampling). The DEM takes
//! mass and inertia from here, never from the sphere clump.

use glam::{DMat3, DQuat, DVec3};
use serde::{Deserialize, Serialize};

use crate::mesh::TabletMesh;

/// Mass properties of a homogeneous solid of given density.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct MassProperties {
    /// Volume in m^3.
    pub volume_m3: f64,
    /// Mass in kg.
    pub mass_kg: f64,
    /// Centre of mass in the mesh frame, m.
    pub centroid: DVec3,
    /// Inertia tensor about the centre of mass, in the mesh frame, kg m^2.
    pub inertia: DMat3,
    /// Principal moments of inertia, ascending, kg m^2.
    pub principal_moments: DVec3,
    /// Rotation from the principal frame to the mesh frame: column k of
    /// `DMat3::from_quat(principal_axes)` is the axis of `principal_moments[k]`.
    pub principal_axes: DQuat,
}

/// Computes volume, centroid and inertia tensor of `mesh` for density
/// `density_kg_m3`, by exact polyhedral integration.
///
/// For the tetrahedron (0, a, b, c) with `d = a . (b x c)`, the volume is
/// `d / 6`, the first moment `d (a + b + c) / 24`, and the second-moment
/// (covariance) matrix `d / 120 (a a^T + b b^T + c c^T + s s^T)` with
/// `s = a + b + c`. The inertia tensor is `tr(C) I - C`.
pub fn mass_properties(mesh: &TabletMesh, density_kg_m3: f64) -> MassProperties {
    let mut volume = 0.0;
    let mut first = DVec3::ZERO;
    let mut second = DMat3::ZERO;
    for t in 0..mesh.triangle_count() {
        let [a, b, c] = mesh.corners(t);
        let d = a.dot(b.cross(c));
        let s = a + b + c;
        volume += d / 6.0;
        first += s * (d / 24.0);
        second += (outer(a, a) + outer(b, b) + outer(c, c) + outer(s, s)) * (d / 120.0);
    }
    let centroid = first / volume;
    let central = second - outer(centroid, centroid) * volume;
    let inertia = (DMat3::IDENTITY * trace(central) - central) * density_kg_m3;
    let (principal_moments, axes) = symmetric_eigen(inertia);
    MassProperties {
        volume_m3: volume,
        mass_kg: volume * density_kg_m3,
        centroid,
        inertia,
        principal_moments,
        principal_axes: DQuat::from_mat3(&axes).normalize(),
    }
}

/// The outer product `u v^T`.
pub fn outer(u: DVec3, v: DVec3) -> DMat3 {
    DMat3::from_cols(u * v.x, u * v.y, u * v.z)
}

fn trace(m: DMat3) -> f64 {
    m.x_axis.x + m.y_axis.y + m.z_axis.z
}

/// Eigen-decomposition of a symmetric 3x3 matrix by cyclic Jacobi rotations.
/// Returns the eigenvalues ascending and a proper rotation whose columns are
/// the matching unit eigenvectors.
pub fn symmetric_eigen(m: DMat3) -> (DVec3, DMat3) {
    let mut a = m.to_cols_array_2d();
    let mut v = DMat3::IDENTITY.to_cols_array_2d();
    for _sweep in 0..50 {
        let off = a[0][1].powi(2) + a[0][2].powi(2) + a[1][2].powi(2);
        let scale = a[0][0].powi(2) + a[1][1].powi(2) + a[2][2].powi(2);
        if off <= 1e-30 * scale || off == 0.0 {
            break;
        }
        for (p, q) in [(0, 1), (0, 2), (1, 2)] {
            jacobi_rotate(&mut a, &mut v, p, q);
        }
    }
    let mut order = [0usize, 1, 2];
    order.sort_by(|&i, &j| a[i][i].total_cmp(&a[j][j]));
    let values = DVec3::new(
        a[order[0]][order[0]],
        a[order[1]][order[1]],
        a[order[2]][order[2]],
    );
    let col = |k: usize| DVec3::from_array(v[order[k]]);
    let (e0, e1) = (col(0), col(1));
    let e2 = e0.cross(e1);
    (values, DMat3::from_cols(e0, e1, e2))
}

/// One Jacobi rotation zeroing the symmetric entry (p, q). `a` and `v` are
/// column-major: `a[col][row]`.
fn jacobi_rotate(a: &mut [[f64; 3]; 3], v: &mut [[f64; 3]; 3], p: usize, q: usize) {
    let apq = a[q][p];
    if apq == 0.0 {
        return;
    }
    let theta = (a[q][q] - a[p][p]) / (2.0 * apq);
    let t = theta.signum() / (theta.abs() + (theta * theta + 1.0).sqrt());
    let t = if theta == 0.0 { 1.0 } else { t };
    let c = 1.0 / (t * t + 1.0).sqrt();
    let s = t * c;
    for k in 0..3 {
        let (akp, akq) = (a[p][k], a[q][k]);
        a[p][k] = c * akp - s * akq;
        a[q][k] = s * akp + c * akq;
    }
    for k in 0..3 {
        let (apk, aqk) = (a[k][p], a[k][q]);
        a[k][p] = c * apk - s * aqk;
        a[k][q] = s * apk + c * aqk;
    }
    for row in 0..3 {
        let (vp, vq) = (v[p][row], v[q][row]);
        v[p][row] = c * vp - s * vq;
        v[q][row] = s * vp + c * vq;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn eigen_of_rotated_diagonal_recovers_values_and_axes() {
        let rot = DMat3::from_quat(DQuat::from_euler(glam::EulerRot::XYZ, 0.3, -1.1, 0.7));
        let diag = DMat3::from_diagonal(DVec3::new(3.0, 1.0, 2.0));
        let m = rot * diag * rot.transpose();
        let (values, axes) = symmetric_eigen(m);
        assert!((values - DVec3::new(1.0, 2.0, 3.0)).abs().max_element() < 1e-12);
        let back = axes * DMat3::from_diagonal(values) * axes.transpose();
        for (x, y) in back.to_cols_array().iter().zip(m.to_cols_array()) {
            assert!((x - y).abs() < 1e-12);
        }
        assert!((axes.determinant() - 1.0).abs() < 1e-12);
    }
}
