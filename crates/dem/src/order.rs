//! Tablets renumbered along a space-filling curve, so that tablets close in
//! the pan are close in memory: the force pass then finds a tablet's
//! neighbours in the cache, and a thread's share of the tablets is one
//! region of the bed.
//!
//! The order is a Morton (Z-order) curve over a grid of cells about one
//! tablet wide, ties broken by the tablet's index, so it depends on the
//! positions alone.

use glam::DVec3;

use crate::neighbour::{bounding_box, ContactHistory};
use crate::simulation::Simulation;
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
fn permuted<T: Copy>(values: &[T], order: &[u32]) -> Vec<T> {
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
    fn reordered(&self, order: &[u32]) -> (Tablets, Vec<u32>) {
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
    fn reordered(&self, order: &[u32], new_tablet: &[u32]) -> Spheres {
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

/// Simulated time between two renumberings, s: about the time in which a
/// tablet in the moving bed passes its own size.
const RENUMBER_PERIOD_S: f64 = 0.02;

/// The spheres in the order of the tablets `order` (`first_sphere` as in
/// [`Tablets`]): entry `r` is the index, in that numbering, of the `r`-th
/// sphere of the reordered tablets.
fn sphere_order(order: &[u32], first_sphere: &[u32]) -> Vec<u32> {
    order
        .iter()
        .flat_map(|&k| first_sphere[k as usize]..first_sphere[k as usize + 1])
        .collect()
}

impl Simulation {
    /// Steps between two renumberings (see [`RENUMBER_PERIOD_S`]).
    fn renumber_interval(&self) -> u64 {
        ((RENUMBER_PERIOD_S / self.dt_s).round() as u64).max(1)
    }

    /// Whether the tablets are renumbered before the step that starts now:
    /// at every multiple of the interval, so on a schedule that depends on
    /// the step count alone (not on when lists were rebuilt, nor on how
    /// the steps were split into calls).
    pub(crate) fn renumber_due(&self) -> bool {
        self.step_count % self.renumber_interval() == 0
    }

    /// Puts the bodies into the internal order, in which the pair list is
    /// kept; when tablets were added since that order was made (or none was
    /// made), the list is taken back to the public numbering and a new
    /// order is made.
    pub(crate) fn enter_internal_order(&mut self) {
        if self.internal_order.len() == self.tablets.len() {
            let order = std::mem::take(&mut self.internal_order);
            self.permute_bodies(&order);
            self.internal_order = order;
            return;
        }
        let old_order = std::mem::take(&mut self.internal_order);
        if old_order.len() > self.tablets.len() {
            // Not a state this engine wrote: start the list afresh.
            self.neighbours.pairs.clear();
            self.neighbours.history.clear();
            self.neighbours.reference.clear();
        } else if !old_order.is_empty() {
            // The list numbers the spheres of the first tablets in the old
            // order; appended tablets have no listed pairs yet.
            self.relabel_pairs(&sphere_order(&old_order, &self.tablets.first_sphere));
        }
        self.internal_order = (0..self.tablets.len() as u32).collect();
        self.renumber();
    }

    /// Puts the bodies back into the public order (the pair list stays in
    /// the internal one).
    pub(crate) fn leave_internal_order(&mut self) {
        self.permute_bodies(&inverse(&self.internal_order));
    }

    /// Renumbers the tablets (in the internal order) along the Morton curve
    /// of their centres; the loads of the last force pass must have been
    /// summed into `tablets.force` and `tablets.torque`, since the pair
    /// list is renumbered and marked for a rebuild.
    pub(crate) fn renumber(&mut self) {
        let order = morton_order(&self.tablets.position, self.morton_cell_m());
        if order.iter().enumerate().all(|(r, &k)| r == k as usize) {
            return;
        }
        let spheres = self.permute_bodies(&order);
        self.relabel_pairs(&inverse(&spheres));
        self.internal_order = permuted(&self.internal_order, &order);
    }

    /// The cells of the Morton curve: the largest tablet's diameter, m.
    fn morton_cell_m(&self) -> f64 {
        let extent = self
            .shapes
            .iter()
            .map(|shape| shape.bounding_radius_m)
            .fold(0.0, f64::max);
        2.0 * extent.max(f64::MIN_POSITIVE)
    }

    /// For each sphere of the internal order, its index in the public one.
    pub fn public_sphere_of_internal(&self) -> Vec<u32> {
        if self.internal_order.len() == self.tablets.len() {
            sphere_order(&self.internal_order, &self.tablets.first_sphere)
        } else {
            (0..self.spheres.len() as u32).collect()
        }
    }

    /// The listed sphere pairs `[i, j]`, `i < j`, in public sphere indices.
    pub fn listed_pairs(&self) -> Vec<[u32; 2]> {
        let public = self.public_sphere_of_internal();
        let mut pairs: Vec<[u32; 2]> = self
            .neighbours
            .pairs
            .iter()
            .map(|pair| {
                let [i, j] = pair.map(|s| public[s as usize]);
                [i.min(j), i.max(j)]
            })
            .collect();
        pairs.sort_unstable();
        pairs
    }

    /// The spheres listed as wall candidates, public indices, ascending.
    pub fn listed_wall_spheres(&self) -> Vec<u32> {
        let public = self.public_sphere_of_internal();
        let mut spheres: Vec<u32> = self
            .neighbours
            .wall_spheres
            .iter()
            .map(|&s| public[s as usize])
            .collect();
        spheres.sort_unstable();
        spheres
    }

    /// Reorders the tablets (tablet `order[r]` to index `r`), their spheres
    /// and the spheres' wall histories; returns the spheres' order. The
    /// pair list is left as it is.
    fn permute_bodies(&mut self, order: &[u32]) -> Vec<u32> {
        let new_tablet = inverse(order);
        let (tablets, spheres) = self.tablets.reordered(order);
        self.spheres = self.spheres.reordered(&spheres, &new_tablet);
        self.tablets = tablets;
        self.wall_history = permuted(&self.wall_history, &spheres);
        if !self.mesh_history.is_empty() {
            self.mesh_history = permuted(&self.mesh_history, &spheres);
        }
        spheres
    }

    /// Renumbers the spheres of the pair list (`new_sphere[old]` is the new
    /// index) and marks it for a rebuild, which puts it back in key order
    /// and carries the histories. A pair whose spheres swap order gets the
    /// opposite history: the same contact seen from the other sphere.
    fn relabel_pairs(&mut self, new_sphere: &[u32]) {
        let list = &mut self.neighbours;
        for (pair, history) in list.pairs.iter_mut().zip(&mut list.history) {
            let [i, j] = pair.map(|s| new_sphere[s as usize]);
            if i < j {
                *pair = [i, j];
            } else {
                *pair = [j, i];
                *history = ContactHistory {
                    shear_m: -history.shear_m,
                };
            }
        }
        list.reference.clear();
        list.wall_spheres.clear();
        list.tablet_wall_start.clear();
    }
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
