//! The inner pair list: of the listed sphere pairs (Verlet skin `S`),
//! those closer than their reach plus an inner skin `s < S`, so that the
//! overlap test of each step reads only these.
//!
//! The inner list is made from the pair list (not from the cell grid) at
//! every build of that list and whenever a sphere may have moved more than
//! `s / 2` since the inner list was made; until then a pair left out is at
//! least `s` beyond its reach at the making, and comes closer by less than
//! `s`, so it does not touch. A tablet's spheres move by its shift `ΔX`
//! plus a turn: a sphere at body offset `o` moves by `(R - R_0) o`, of
//! length `2 sin(θ/2) |o|` for the rotation `R R_0^T` of angle `θ`, and
//! `sin(θ/2)` is the length of the vector part of the quaternion `q q_0^*`;
//! so `|ΔX| + 2 |vec(q q_0^*)| max |o|`, one bound per tablet, bounds the
//! motion of all its spheres. The limit is taken a millionth below `s / 2`,
//! far more than the rounding of the centres and of the bound.
//!
//! A pair left out is marked apart at the making, and its history emptied
//! if it touched: it is apart then, as the overlap test would find. The
//! inner list holds indices into the pair list in ascending order, so the
//! touching pairs are found, and their contacts summed, in the order of the
//! whole list: the forces are the same to the last bit with or without it
//! (test `the_trajectory_does_not_depend_on_the_inner_skin`).
//!
//! The wall candidates are narrowed alike: at the making every candidate
//! gets its wall contacts as before, and those within the inner skin of a
//! wall (the exact walls' gap, or the mesh's
//! [`crate::walls::mesh_wall::MeshWall::may_come_within`] in the pan's
//! frame) are kept; the others had no contact (zero record, empty history)
//! and get none until the next making. The exact walls do not move; a mesh
//! turns with the pan, so with a mesh the list is also made again when the
//! pan has turned by `0.45 s / (rho_max + s)`, `rho_max` bounding every
//! sphere centre's distance from the axis at the making: a centre then
//! moves in the pan's frame by under `s / 2` of its own and under
//! `0.45 s` from the turn.

use glam::{DQuat, DVec3};
use rayon::prelude::*;

use crate::neighbours::order::permuted;
use crate::state::{Spheres, Tablets};
use crate::walls::pan::Pan;

/// The share of `s / 2` that the bound on a sphere's motion may reach
/// before the inner list is made again (the rest absorbs rounding).
const LIMIT_SHARE: f64 = 1.0 - 1e-6;

/// The share of the inner skin that a mesh's turn may move a sphere
/// centre in the pan's frame before the inner list is made again.
const TURN_SHARE: f64 = 0.45;

/// A tablet's pose when the inner list was made.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Pose {
    position: DVec3,
    orientation: DQuat,
    /// The largest distance of one of its sphere centres from its centre
    /// of mass, m.
    extent_m: f64,
}

impl Pose {
    /// A bound on how far any sphere of the tablet has moved since this
    /// pose, now that it is at `position`, turned by `orientation`, m.
    #[inline(always)]
    pub(crate) fn moved_m(&self, position: DVec3, orientation: DQuat) -> f64 {
        let turn = orientation * self.orientation.conjugate();
        (position - self.position).length() + 2.0 * turn.xyz().length() * self.extent_m
    }
}

/// The inner list and what decides when it is made again.
#[derive(Debug, Clone, Default)]
pub(crate) struct InnerList {
    /// The inner skin, m; zero: no inner list (every listed pair is
    /// tested).
    skin_m: f64,
    /// Each tablet's pose when the list was made (empty: not made).
    poses: Vec<Pose>,
    /// Whether it must be made before the next overlap test.
    stale: bool,
    /// Per listed pair slot: the pair kernel's work item that starts at
    /// pair `p` keeps its inner pairs (indices into the whole pair list,
    /// ascending) from slot `p` on.
    pub(crate) pairs: Vec<u32>,
    /// Per work item of the pair kernel, how many inner pairs it keeps.
    pub(crate) counts: Vec<u32>,
    /// Per wall candidate slot: the wall kernel's work item keeps its inner
    /// candidates (indices into its own candidates, ascending) from its
    /// first candidate's slot on.
    pub(crate) walls: Vec<u32>,
    /// Per work item of the wall kernel, how many inner candidates it keeps.
    pub(crate) wall_counts: Vec<u32>,
    /// With a mesh wall, the pan's angle at the making and the turn after
    /// which the list is made again, rad.
    wall_turn: Option<(f64, f64)>,
}

/// The bed and its lists as the making of the inner list sees them.
pub(crate) struct InnerBed<'a> {
    pub(crate) tablets: &'a Tablets,
    pub(crate) spheres: &'a Spheres,
    pub(crate) pan: &'a Pan,
    /// Listed sphere pairs, and the pair kernel's work items.
    pub(crate) pairs: (usize, usize),
    /// Wall candidates, and the wall kernel's work items.
    pub(crate) walls: (usize, usize),
}

/// What the pair kernel does with the inner list at a step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum InnerStep {
    /// No inner list: test every listed pair.
    Off,
    /// Make it from the listed pairs, then test its pairs.
    Make {
        /// The inner skin, m.
        skin_m: f64,
    },
    /// Test the pairs of the list as made.
    Use,
}

impl InnerList {
    /// An inner skin of `skin_m` (zero: none); the list is made anew.
    pub(crate) fn set_skin(&mut self, skin_m: f64) {
        if skin_m != self.skin_m {
            self.skin_m = skin_m;
            self.stale = true;
        }
    }

    /// The pair list was built again: the inner list must be made anew.
    pub(crate) fn mark_stale(&mut self) {
        self.stale = true;
    }

    /// The poses, if the list was made for `tablet_count` tablets.
    pub(crate) fn poses(&self, tablet_count: usize) -> Option<&[Pose]> {
        (self.poses.len() == tablet_count).then_some(self.poses.as_slice())
    }

    /// The largest bound on a sphere's motion since the making is
    /// `moved_m` (infinite when not known): stale once it may exceed
    /// half the inner skin.
    pub(crate) fn note_motion(&mut self, moved_m: f64) {
        if moved_m.is_nan() || moved_m >= 0.5 * self.skin_m * LIMIT_SHARE {
            self.stale = true;
        }
    }

    /// What the kernels do at this step; when the list is made, the
    /// tablets' poses (and a mesh's angle) are kept now.
    pub(crate) fn step(&mut self, bed: InnerBed) -> InnerStep {
        if self.skin_m <= 0.0 {
            return InnerStep::Off;
        }
        let (tablets, spheres) = (bed.tablets, bed.spheres);
        let turned_too_far = self
            .wall_turn
            .is_some_and(|(angle, limit)| (bed.pan.angle_rad - angle).abs() >= limit);
        if !self.stale
            && !turned_too_far
            && (self.pairs.len(), self.counts.len()) == bed.pairs
            && (self.walls.len(), self.wall_counts.len()) == bed.walls
            && self.poses.len() == tablets.len()
            && self.wall_turn.is_some() == bed.pan.mesh_wall().is_some()
        {
            return InnerStep::Use;
        }
        self.poses = (0..tablets.len())
            .into_par_iter()
            .with_min_len(256)
            .map(|t| Pose {
                position: tablets.position[t],
                orientation: tablets.orientation[t],
                extent_m: spheres.body_offset[tablets.sphere_range(t)]
                    .iter()
                    .map(|o| o.length())
                    .fold(0.0, f64::max),
            })
            .collect();
        self.pairs.resize(bed.pairs.0, 0);
        self.counts.resize(bed.pairs.1, 0);
        self.walls.resize(bed.walls.0, 0);
        self.wall_counts.resize(bed.walls.1, 0);
        self.wall_turn = bed.pan.mesh_wall().map(|_| {
            let farthest_m = self
                .poses
                .iter()
                .map(|pose| pose.position.truncate().length() + pose.extent_m)
                .fold(0.0, f64::max);
            let limit = TURN_SHARE * self.skin_m / (farthest_m + self.skin_m);
            (bed.pan.angle_rad, limit)
        });
        self.stale = false;
        InnerStep::Make {
            skin_m: self.skin_m,
        }
    }

    /// The tablets renumbered (tablet `order[r]` to index `r`): the poses
    /// follow them.
    pub(crate) fn reorder(&mut self, order: &[u32]) {
        if self.poses.len() == order.len() {
            self.poses = permuted(&self.poses, order);
        } else {
            self.poses.clear();
            self.stale = true;
        }
    }
}

/// Whether a pair at squared distance `distance_sq` with squared reach
/// `reach_sq` belongs in the inner list of skin `skin_m`.
#[inline(always)]
pub(crate) fn within_inner_skin(distance_sq: f64, reach_sq: f64, skin_m: f64) -> bool {
    let inner_reach = reach_sq.sqrt() + skin_m;
    distance_sq < inner_reach * inner_reach
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A generator of numbers in [-0.5, 0.5).
    fn numbers(mut seed: u64) -> impl FnMut() -> f64 {
        move || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        }
    }

    /// The bound against the true motion of points of shifted and turned
    /// bodies: never below it.
    #[test]
    fn no_sphere_moves_further_than_its_tablet_s_bound() {
        let mut next = numbers(7);
        for _ in 0..20_000 {
            let mut vector = || DVec3::new(next(), next(), next());
            let offsets = [vector() * 0.004, vector() * 0.002, vector() * 0.004];
            let (position, orientation) = (vector() * 0.1, DQuat::from_scaled_axis(vector() * 6.0));
            let (shift, turn) = (vector() * 1e-4, DQuat::from_scaled_axis(vector() * 0.4));
            let pose = Pose {
                position,
                orientation,
                extent_m: offsets.iter().map(|o| o.length()).fold(0.0, f64::max),
            };
            let (new_position, new_orientation) = (position + shift, turn * orientation);
            let bound = pose.moved_m(new_position, new_orientation);
            for offset in offsets {
                let before = position + orientation * offset;
                let after = new_position + new_orientation * offset;
                let moved = (after - before).length();
                assert!(moved <= bound * (1.0 + 1e-12), "{moved} > {bound}");
            }
        }
    }

    /// The bound is reached, by a shift alone and by a turn alone.
    #[test]
    fn the_bound_is_reached_by_a_shift_and_by_a_turn() {
        let offset = DVec3::new(0.004, 0.0, 0.0);
        let pose = Pose {
            position: DVec3::ZERO,
            orientation: DQuat::IDENTITY,
            extent_m: offset.length(),
        };
        let shift = DVec3::new(0.0, 3e-4, 4e-4);
        assert_eq!(pose.moved_m(shift, DQuat::IDENTITY), 5e-4);
        let angle = 0.1_f64;
        let turned = DQuat::from_rotation_z(angle);
        let chord = (turned * offset - offset).length();
        let bound = pose.moved_m(DVec3::ZERO, turned);
        assert!((bound - chord).abs() < 1e-15, "{bound} against {chord}");
        assert!((chord - 2.0 * (angle / 2.0).sin() * 0.004).abs() < 1e-15);
    }

    #[test]
    fn the_list_is_stale_once_a_sphere_may_have_moved_half_the_inner_skin() {
        let mut list = InnerList::default();
        list.set_skin(1e-4);
        list.stale = false;
        list.note_motion(0.49e-4);
        assert!(!list.stale);
        list.note_motion(0.5e-4);
        assert!(list.stale, "at half the skin");
        list.stale = false;
        list.note_motion(f64::INFINITY);
        assert!(list.stale, "not known");
        list.stale = false;
        list.note_motion(f64::NAN);
        assert!(list.stale, "not a number");
    }

    #[test]
    fn a_pair_belongs_in_the_inner_list_below_its_reach_plus_the_skin() {
        let (reach, skin): (f64, f64) = (2e-3, 1e-4);
        assert!(within_inner_skin(
            (reach + 0.99 * skin).powi(2),
            reach * reach,
            skin
        ));
        assert!(!within_inner_skin(
            (reach + 1.01 * skin).powi(2),
            reach * reach,
            skin
        ));
    }
}
