//! Tablets renumbered along a space-filling curve, so that tablets close in
//! the pan are close in memory: the force pass then finds a tablet's
//! neighbours in the cache, and a thread's share of the tablets is one
//! region of the bed.
//!
//! The order is a Morton (Z-order) curve over a grid of cells about one
//! tablet wide, ties broken by the tablet's index, so it depends on the
//! positions alone.

use glam::DVec3;

use crate::neighbours::bounding_box;
use crate::state::{Spheres, Tablets};

/// Bits per axis of the Morton code (a grid of up to 1024^3 cells).
const BITS_PER_AXIS: u32 = 10;

/// The tablets sorted along a Morton curve of their centres of mass over
/// cells of `cell_m`: entry `r` is the tablet to put at index `r`.
pub fn morton_order(position: &[DVec3], cell_m: f64) -> Vec<u32> {
    let (low, _) = bounding_box(position);
    let limit = f64::from((1u32 << BITS_PER_AXIS) - 1);
    let mut keyed: Vec<(u32, u32)> = position
        .iter()
        .enumerate()
        .map(|(k, &p)| {
            let cell = ((p - low) / cell_m).clamp(DVec3::ZERO, DVec3::splat(limit));
            let code =
                spread(cell.x as u32) | spread(cell.y as u32) << 1 | spread(cell.z as u32) << 2;
            (code, k as u32)
        })
        .collect();
    keyed.sort_unstable();
    keyed.into_iter().map(|(_, k)| k).collect()
}

/// The bits of `x` (below [`BITS_PER_AXIS`]) spread to every third bit.
fn spread(x: u32) -> u32 {
    let mut x = x & 0x3ff;
    x = (x | x << 16) & 0x0300_00ff;
    x = (x | x << 8) & 0x0300_f00f;
    x = (x | x << 4) & 0x030c_30c3;
    (x | x << 2) & 0x0924_9249
}

/// `values` reordered: entry `r` is `values[order[r]]`.
pub(crate) fn permuted<T: Copy>(values: &[T], order: &[u32]) -> Vec<T> {
    order.iter().map(|&k| values[k as usize]).collect()
}

/// The inverse of a permutation: `inverse[order[r]] = r`.
pub fn inverse(order: &[u32]) -> Vec<u32> {
    let mut inverse = vec![0u32; order.len()];
    for (r, &k) in order.iter().enumerate() {
        inverse[k as usize] = r as u32;
    }
    inverse
}

impl Tablets {
    /// The tablets reordered (tablet `order[r]` to index `r`) and the same
    /// order for their spheres.
    pub(crate) fn reordered(&self, order: &[u32]) -> (Tablets, Vec<u32>) {
        let sphere_order = sphere_order(order, &self.first_sphere);
        let mut first_sphere = Vec::with_capacity(order.len() + 1);
        first_sphere.push(0);
        for &k in order {
            let count = self.first_sphere[k as usize + 1] - self.first_sphere[k as usize];
            first_sphere.push(first_sphere.last().copied().unwrap_or(0) + count);
        }
        let tablets = Tablets {
            position: permuted(&self.position, order),
            velocity: permuted(&self.velocity, order),
            orientation: permuted(&self.orientation, order),
            angular_momentum: permuted(&self.angular_momentum, order),
            angular_velocity: permuted(&self.angular_velocity, order),
            mass: permuted(&self.mass, order),
            principal_moments: permuted(&self.principal_moments, order),
            shape: permuted(&self.shape, order),
            first_sphere,
            force: permuted(&self.force, order),
            torque: permuted(&self.torque, order),
        };
        (tablets, sphere_order)
    }
}

impl Spheres {
    /// The spheres reordered (sphere `order[r]` to index `r`), owned by the
    /// tablets renumbered by `new_tablet` (old index to new).
    pub(crate) fn reordered(&self, order: &[u32], new_tablet: &[u32]) -> Spheres {
        Spheres {
            position: permuted(&self.position, order),
            radius: permuted(&self.radius, order),
            material: permuted(&self.material, order),
            owner: order
                .iter()
                .map(|&s| new_tablet[self.owner[s as usize] as usize])
                .collect(),
            body_offset: permuted(&self.body_offset, order),
        }
    }
}

/// The spheres in the order of the tablets `order` (`first_sphere` as in
/// [`Tablets`]): entry `r` is the index, in that numbering, of the `r`-th
/// sphere of the reordered tablets.
pub(crate) fn sphere_order(order: &[u32], first_sphere: &[u32]) -> Vec<u32> {
    order
        .iter()
        .flat_map(|&k| first_sphere[k as usize]..first_sphere[k as usize + 1])
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Bit `b` of each axis goes to bit `3 b + axis`: a reference that
    /// walks the bits one by one.
    fn interleaved(x: u32, y: u32, z: u32) -> u32 {
        (0..BITS_PER_AXIS).fold(0, |code, b| {
            let bit = |v: u32, axis: u32| ((v >> b) & 1) << (3 * b + axis);
            code | bit(x, 0) | bit(y, 1) | bit(z, 2)
        })
    }

    #[test]
    fn spread_bits_interleave_the_three_axes() {
        for v in 0..1024 {
            assert_eq!(spread(v), interleaved(v, 0, 0), "{v}");
            let (x, y, z) = (v, 1023 - v, (v * 7) % 1024);
            let code = spread(x) | spread(y) << 1 | spread(z) << 2;
            assert_eq!(code, interleaved(x, y, z), "{x} {y} {z}");
        }
    }

    #[test]
    fn corners_of_a_cube_come_in_z_order() {
        // The corners listed in reverse of the Z order x, then y, then z.
        let corners: Vec<DVec3> = (0..8)
            .rev()
            .map(|c| DVec3::new((c & 1) as f64, (c >> 1 & 1) as f64, (c >> 2) as f64))
            .collect();
        assert_eq!(morton_order(&corners, 1.0), vec![7, 6, 5, 4, 3, 2, 1, 0]);
        let order = morton_order(&corners, 1.0);
        assert_eq!(
            permuted(&order, &inverse(&order)),
            (0..8).collect::<Vec<_>>()
        );
    }
}
