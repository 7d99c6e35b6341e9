//! The steps' side of the Morton order ([`crate::neighbours::order`]):
//! putting the bed into the internal order and back, renumbering it on a
//! schedule of step counts, and reading the pair list in public indices.

use crate::neighbours::order::{inverse, morton_order, permuted, sphere_order};
use crate::neighbours::ContactHistory;
use crate::step::bed::BedState;
use crate::step::Stepper;

/// Simulated time between two renumberings, s: about the time in which a
/// tablet in the moving bed passes its own size.
const RENUMBER_PERIOD_S: f64 = 0.02;

impl Stepper<'_> {
    /// Steps between two renumberings (see [`RENUMBER_PERIOD_S`]).
    fn renumber_interval(&self) -> u64 {
        ((RENUMBER_PERIOD_S / self.model.dt_s).round() as u64).max(1)
    }

    /// Whether the tablets are renumbered before the step that starts now:
    /// at every multiple of the interval, so on a schedule that depends on
    /// the step count alone (not on when lists were rebuilt, nor on how
    /// the steps were split into calls).
    pub(crate) fn renumber_due(&self) -> bool {
        self.bed.step_count % self.renumber_interval() == 0
    }

    /// Puts the bodies into the internal order, in which the pair list is
    /// kept; when tablets were added since that order was made (or none was
    /// made), the list is taken back to the public numbering and a new
    /// order is made.
    pub(crate) fn enter_internal_order(&mut self) {
        if self.bed.internal_order.len() == self.bed.tablets.len() {
            let order = std::mem::take(&mut self.bed.internal_order);
            self.permute_bodies(&order);
            self.bed.internal_order = order;
            return;
        }
        let old_order = std::mem::take(&mut self.bed.internal_order);
        if old_order.len() > self.bed.tablets.len() {
            // Not a state this engine wrote: start the list afresh.
            self.bed.neighbours.pairs.clear();
            self.bed.neighbours.history.clear();
            self.bed.neighbours.reference.clear();
        } else if !old_order.is_empty() {
            // The list numbers the spheres of the first tablets in the old
            // order; appended tablets have no listed pairs yet.
            self.relabel_pairs(&sphere_order(&old_order, &self.bed.tablets.first_sphere));
        }
        self.bed.internal_order = (0..self.bed.tablets.len() as u32).collect();
        self.renumber();
    }

    /// Puts the bodies back into the public order (the pair list stays in
    /// the internal one).
    pub(crate) fn leave_internal_order(&mut self) {
        self.permute_bodies(&inverse(&self.bed.internal_order));
    }

    /// Renumbers the tablets (in the internal order) along the Morton curve
    /// of their centres; the loads of the last force pass must have been
    /// summed into `tablets.force` and `tablets.torque`, since the pair
    /// list is renumbered and marked for a rebuild.
    pub(crate) fn renumber(&mut self) {
        let order = morton_order(&self.bed.tablets.position, self.morton_cell_m());
        if order.iter().enumerate().all(|(r, &k)| r == k as usize) {
            return;
        }
        let spheres = self.permute_bodies(&order);
        self.relabel_pairs(&inverse(&spheres));
        self.bed.internal_order = permuted(&self.bed.internal_order, &order);
    }

    /// The cells of the Morton curve: the largest tablet's diameter, m.
    fn morton_cell_m(&self) -> f64 {
        let extent = self
            .model
            .shapes
            .iter()
            .map(|shape| shape.bounding_radius_m)
            .fold(0.0, f64::max);
        2.0 * extent.max(f64::MIN_POSITIVE)
    }

    /// Reorders the tablets (tablet `order[r]` to index `r`), their spheres
    /// and the spheres' wall histories; returns the spheres' order. The
    /// pair list is left as it is.
    fn permute_bodies(&mut self, order: &[u32]) -> Vec<u32> {
        let new_tablet = inverse(order);
        let (tablets, spheres) = self.bed.tablets.reordered(order);
        self.bed.spheres = self.bed.spheres.reordered(&spheres, &new_tablet);
        self.bed.tablets = tablets;
        self.bed.wall_history = permuted(&self.bed.wall_history, &spheres);
        if !self.bed.mesh_history.is_empty() {
            self.bed.mesh_history = permuted(&self.bed.mesh_history, &spheres);
        }
        self.scratch.nearby.reorder(&spheres);
        self.scratch.inner.reorder(order);
        spheres
    }

    /// Renumbers the spheres of the pair list (`new_sphere[old]` is the new
    /// index) and marks it for a rebuild, which puts it back in key order
    /// and carries the histories. A pair whose spheres swap order gets the
    /// opposite history: the same contact seen from the other sphere.
    fn relabel_pairs(&mut self, new_sphere: &[u32]) {
        let list = &mut self.bed.neighbours;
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

impl BedState {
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
}
