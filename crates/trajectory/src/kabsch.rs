//! Least-squares rigid fit of a clump template to observed sphere centres
//! (the Kabsch problem), solved by Horn's quaternion method: the rotation is
//! the eigenvector of the largest eigenvalue of a symmetric 4x4 matrix built
//! from the cross-covariance, found here by cyclic Jacobi rotations.
//!
//! Used to recover each tablet's pose (position and quaternion, Section 3.1
//! of the study) from per-sphere dumps of multi-sphere bodies.

use glam::{DQuat, DVec3};
use pancoat_geometry::Pose;

/// A fitted pose and how well the template matched.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RigidFit {
    /// The pose mapping template coordinates onto the observed points.
    pub pose: Pose,
    /// Root-mean-square distance between the observed points and the
    /// transformed template points, in the points' units.
    pub rms_residual: f64,
    /// Ratio of the second-largest to the largest eigenvalue of Horn's
    /// matrix; near 1 the rotation is not determined (collinear points).
    pub eigenvalue_ratio: f64,
}

/// Finds the rotation `R` and translation `t` that minimise
/// `sum |observed_i - (R template_i + t)|^2` (equal weights).
///
/// Returns `None` when fewer than two points are given or the lengths differ.
pub fn fit_rigid(template: &[DVec3], observed: &[DVec3]) -> Option<RigidFit> {
    if template.len() != observed.len() || template.len() < 2 {
        return None;
    }
    let n = template.len() as f64;
    let template_mean = template.iter().copied().sum::<DVec3>() / n;
    let observed_mean = observed.iter().copied().sum::<DVec3>() / n;
    let mut s = [[0.0f64; 3]; 3];
    for (a, b) in template.iter().zip(observed) {
        let (a, b) = (
            (*a - template_mean).to_array(),
            (*b - observed_mean).to_array(),
        );
        for (row, a_i) in s.iter_mut().zip(a) {
            for (entry, b_j) in row.iter_mut().zip(b) {
                *entry += a_i * b_j;
            }
        }
    }
    let horn = horn_matrix(&s);
    let (values, vectors) = jacobi_eigen(horn);
    let mut order = [0usize, 1, 2, 3];
    order.sort_by(|&i, &j| values[j].total_cmp(&values[i]));
    let best = order[0];
    let q = DQuat::from_xyzw(
        vectors[1][best],
        vectors[2][best],
        vectors[3][best],
        vectors[0][best],
    )
    .normalize();
    let q = if q.w < 0.0 { -q } else { q };
    let translation = observed_mean - q * template_mean;
    let pose = Pose {
        position: translation,
        orientation: q,
    };
    let squared: f64 = template
        .iter()
        .zip(observed)
        .map(|(a, b)| (pose.transform_point(*a) - *b).length_squared())
        .sum();
    let spread = values[order[0]] - values[order[3]];
    let eigenvalue_ratio = if spread > 0.0 {
        (values[order[1]] - values[order[3]]) / spread
    } else {
        1.0
    };
    Some(RigidFit {
        pose,
        rms_residual: (squared / n).sqrt(),
        eigenvalue_ratio,
    })
}

/// Fits the template to observed points given in unknown order: seeds
/// from pairs of points matched by their distance to the centroid, assigns
/// every observed point to its nearest transformed template point, refits
/// with [`fit_rigid`], and keeps the best one-to-one match. Returns the fit
/// and, for each observed point, the template index it was matched to.
pub fn fit_rigid_unordered(
    template: &[DVec3],
    observed: &[DVec3],
) -> Option<(RigidFit, Vec<usize>)> {
    let n = template.len();
    if n != observed.len() || n < 3 {
        return None;
    }
    let centroid = |points: &[DVec3]| points.iter().copied().sum::<DVec3>() / n as f64;
    let (tc, oc) = (centroid(template), centroid(observed));
    let t_radius: Vec<f64> = template.iter().map(|p| (*p - tc).length()).collect();
    let o_radius: Vec<f64> = observed.iter().map(|p| (*p - oc).length()).collect();
    let size = t_radius
        .iter()
        .copied()
        .fold(0.0, f64::max)
        .max(f64::MIN_POSITIVE);
    // Two observed anchors: the farthest from the centroid, and the one most
    // perpendicular to it.
    let a = (0..n).max_by(|&i, &j| o_radius[i].total_cmp(&o_radius[j]))?;
    let da = observed[a] - oc;
    let b = (0..n).filter(|&i| i != a).max_by(|&i, &j| {
        let cross = |k: usize| da.cross(observed[k] - oc).length();
        cross(i).total_cmp(&cross(j))
    })?;
    let similar = |k: usize| -> Vec<usize> {
        (0..n)
            .filter(|&t| (t_radius[t] - o_radius[k]).abs() < 0.05 * size)
            .collect()
    };
    let mut best: Option<(RigidFit, Vec<usize>)> = None;
    for &ta in &similar(a) {
        for &tb in similar(b).iter().filter(|&&tb| tb != ta) {
            let seed = fit_rigid(
                &[tc, template[ta], template[tb]],
                &[oc, observed[a], observed[b]],
            )?;
            let Some(order) = nearest_assignment(template, observed, &seed.pose) else {
                continue;
            };
            let reordered: Vec<DVec3> = order.iter().map(|&t| template[t]).collect();
            let Some(fit) = fit_rigid(&reordered, observed) else {
                continue;
            };
            if best
                .as_ref()
                .is_none_or(|(b, _)| fit.rms_residual < b.rms_residual)
            {
                best = Some((fit, order));
            }
        }
    }
    best
}

/// For each observed point, the nearest template point under `pose`, if
/// that is one-to-one.
fn nearest_assignment(template: &[DVec3], observed: &[DVec3], pose: &Pose) -> Option<Vec<usize>> {
    let placed: Vec<DVec3> = template.iter().map(|p| pose.transform_point(*p)).collect();
    let mut used = vec![false; template.len()];
    let mut order = Vec::with_capacity(observed.len());
    for point in observed {
        let nearest = (0..placed.len()).min_by(|&i, &j| {
            (placed[i] - *point)
                .length_squared()
                .total_cmp(&(placed[j] - *point).length_squared())
        })?;
        if std::mem::replace(&mut used[nearest], true) {
            return None;
        }
        order.push(nearest);
    }
    Some(order)
}

/// Horn's symmetric 4x4 matrix of the cross-covariance `s[i][j] = sum a_i b_j`;
/// its top eigenvector is the quaternion (w, x, y, z) rotating a onto b.
fn horn_matrix(s: &[[f64; 3]; 3]) -> [[f64; 4]; 4] {
    let [[sxx, sxy, sxz], [syx, syy, syz], [szx, szy, szz]] = *s;
    [
        [sxx + syy + szz, syz - szy, szx - sxz, sxy - syx],
        [syz - szy, sxx - syy - szz, sxy + syx, szx + sxz],
        [szx - sxz, sxy + syx, -sxx + syy - szz, syz + szy],
        [sxy - syx, szx + sxz, syz + szy, -sxx - syy + szz],
    ]
}

/// Eigen-decomposition of a symmetric 4x4 matrix by cyclic Jacobi
/// rotations: returns the eigenvalues and the eigenvectors as columns.
pub fn jacobi_eigen(mut a: [[f64; 4]; 4]) -> ([f64; 4], [[f64; 4]; 4]) {
    let mut v = [[0.0; 4]; 4];
    for (i, row) in v.iter_mut().enumerate() {
        row[i] = 1.0;
    }
    let scale: f64 = a.iter().flatten().map(|x| x * x).sum::<f64>().sqrt();
    for _sweep in 0..64 {
        let off: f64 = (0..4)
            .flat_map(|i| (0..4).filter(move |&j| j != i).map(move |j| (i, j)))
            .map(|(i, j)| a[i][j] * a[i][j])
            .sum::<f64>()
            .sqrt();
        if off <= 1e-300 || off <= 1e-17 * scale {
            break;
        }
        for p in 0..3 {
            for q in p + 1..4 {
                rotate(&mut a, &mut v, p, q);
            }
        }
    }
    ([a[0][0], a[1][1], a[2][2], a[3][3]], v)
}

/// One Jacobi rotation zeroing `a[p][q]`, accumulated into `v`.
fn rotate(a: &mut [[f64; 4]; 4], v: &mut [[f64; 4]; 4], p: usize, q: usize) {
    if a[p][q] == 0.0 {
        return;
    }
    let theta = (a[q][q] - a[p][p]) / (2.0 * a[p][q]);
    let t = theta.signum() / (theta.abs() + (theta * theta + 1.0).sqrt());
    let t = if theta == 0.0 { 1.0 } else { t };
    let c = 1.0 / (t * t + 1.0).sqrt();
    let s = t * c;
    for k in 0..4 {
        let (akp, akq) = (a[k][p], a[k][q]);
        a[k][p] = c * akp - s * akq;
        a[k][q] = s * akp + c * akq;
    }
    for k in 0..4 {
        let (apk, aqk) = (a[p][k], a[q][k]);
        a[p][k] = c * apk - s * aqk;
        a[q][k] = s * apk + c * aqk;
    }
    for row in v.iter_mut() {
        let (vkp, vkq) = (row[p], row[q]);
        row[p] = c * vkp - s * vkq;
        row[q] = s * vkp + c * vkq;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn jacobi_diagonalises_a_known_matrix() {
        // Eigenvalues of [[2,1,0,0],[1,2,0,0],[0,0,5,0],[0,0,0,-1]]: 1, 3, 5, -1.
        let a = [
            [2.0, 1.0, 0.0, 0.0],
            [1.0, 2.0, 0.0, 0.0],
            [0.0, 0.0, 5.0, 0.0],
            [0.0, 0.0, 0.0, -1.0],
        ];
        let (mut values, _) = jacobi_eigen(a);
        values.sort_by(f64::total_cmp);
        for (got, want) in values.iter().zip([-1.0, 1.0, 3.0, 5.0]) {
            assert!((got - want).abs() < 1e-14, "{values:?}");
        }
    }

    #[test]
    fn exact_points_give_the_pose_back() {
        let template = [
            DVec3::new(0.0, 0.0, 0.0),
            DVec3::new(1.0, 0.0, 0.0),
            DVec3::new(0.0, 2.0, 0.0),
            DVec3::new(0.0, 0.0, 3.0),
        ];
        let q = DQuat::from_axis_angle(DVec3::new(1.0, 2.0, -0.5).normalize(), 2.9);
        let t = DVec3::new(0.3, -0.2, 7.0);
        let observed: Vec<DVec3> = template.iter().map(|p| q * *p + t).collect();
        let fit = fit_rigid(&template, &observed).expect("fit");
        assert!((fit.pose.position - t).length() < 1e-13);
        assert!(fit.pose.orientation.dot(q).abs() > 1.0 - 1e-14);
        assert!(fit.rms_residual < 1e-13);
    }

    #[test]
    fn shuffled_points_are_matched_and_fitted() {
        // An asymmetric template, so the pose is unique.
        let template = [
            DVec3::new(0.0, 0.0, 0.0),
            DVec3::new(2.0, 0.0, 0.0),
            DVec3::new(0.0, 1.0, 0.0),
            DVec3::new(0.3, 0.2, 1.5),
            DVec3::new(-1.0, -0.5, 0.2),
        ];
        let q = DQuat::from_axis_angle(DVec3::new(-0.3, 1.0, 0.2).normalize(), 1.3);
        let t = DVec3::new(1.0, 2.0, 3.0);
        let shuffle = [3usize, 0, 4, 2, 1];
        let observed: Vec<DVec3> = shuffle.iter().map(|&k| q * template[k] + t).collect();
        let (fit, order) = fit_rigid_unordered(&template, &observed).expect("fit");
        assert_eq!(order, shuffle);
        assert!((fit.pose.position - t).length() < 1e-12);
        assert!(fit.pose.orientation.dot(q).abs() > 1.0 - 1e-12);
    }
}
