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
//! The wall candidates are narrowed tablet by tablet, in the pan's frame
//! (where a mesh stands still, and the exact walls are the same at any
//! angle): a tablet's candidates are sorted when its spheres may have moved
//! `s / 2` in the pan's frame since their last sorting (the same bound,
//! with the centre of mass turned into the pan's frame; the turn of the
//! tablet is the same in any frame), and all of them after a build of the
//! lists. At a sorting every candidate of the tablet gets its wall
//! contacts as before, and those within `s` of a wall (the exact walls'
//! gap, or the mesh's [`crate::walls::mesh_wall::MeshWall::may_come_within`]
//! in the pan's frame) stay in; the others had no contact (zero record,
//! empty history) and get none until their next sorting. Tablets that turn
//! with the pan are sorted rarely, the cascade's often.

use glam::{DQuat, DVec3};
use rayon::prelude::*;

use crate::neighbours::order::permuted;
use crate::state::{Spheres, Tablets};
use crate::walls::pan::{Pan, Turn};

/// The share of `s / 2` that the bound on a sphere's motion may reach
/// before the inner list is made again (the rest absorbs rounding).
const LIMIT_SHARE: f64 = 1.0 - 1e-6;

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
    /// How far the tablet has moved since this pose, now that it is at
    /// `position`, turned by `orientation`.
    #[inline(always)]
    pub(crate) fn motion(&self, position: DVec3, orientation: DQuat) -> Motion {
        let turn = orientation * self.orientation.conjugate();
        let turn_m = 2.0 * self.extent_m;
        let not_nan = |v: f64| if v.is_nan() { f64::INFINITY } else { v };
        Motion {
            shift_sq_m2: not_nan((position - self.position).length_squared()),
            turn_sq_m2: not_nan(turn.xyz().length_squared() * turn_m * turn_m),
        }
    }

    /// The tablet is now at `position`, turned by `orientation`.
    #[inline(always)]
    pub(crate) fn reset(&mut self, position: DVec3, orientation: DQuat) {
        (self.position, self.orientation) = (position, orientation);
    }

    /// A bound on how far any sphere of the tablet has moved since this
    /// pose, now that it is at `position`, turned by `orientation`, m.
    #[cfg(test)]
    fn moved_m(&self, position: DVec3, orientation: DQuat) -> f64 {
        self.motion(position, orientation).bound_m()
    }
}

/// How far one or more tablets have moved since their poses: the largest
/// squared shift of a centre of mass and the largest squared turn of a
/// sphere about it (`(2 |vec(q q_0^*)| max |o|)^2`), each `inf` when not
/// known (squares, so that the tablet pass takes no square root).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub(crate) struct Motion {
    shift_sq_m2: f64,
    turn_sq_m2: f64,
}

impl Motion {
    /// Tablets whose poses are not known.
    pub(crate) const UNKNOWN: Motion = Motion {
        shift_sq_m2: f64::INFINITY,
        turn_sq_m2: f64::INFINITY,
    };

    /// The largest shift and the largest turn of both: bounds the motion
    /// of the tablets of both (`max (a + b) <= max a + max b`).
    #[inline(always)]
    pub(crate) fn max(self, other: Motion) -> Motion {
        Motion {
            shift_sq_m2: self.shift_sq_m2.max(other.shift_sq_m2),
            turn_sq_m2: self.turn_sq_m2.max(other.turn_sq_m2),
        }
    }

    /// A bound on how far a sphere of these tablets has moved, m.
    pub(crate) fn bound_m(self) -> f64 {
        self.shift_sq_m2.sqrt() + self.turn_sq_m2.sqrt()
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
    /// pair `p` keeps its inner pairs (indices into its own pairs,
    /// ascending) from slot `p` on.
    pub(crate) pairs: Vec<u32>,
    /// Per work item of the pair kernel, how many inner pairs it keeps.
    pub(crate) counts: Vec<u32>,
    /// Each tablet's pose at the last sorting of its wall candidates, its
    /// centre of mass in the pan's frame (empty: not sorted).
    wall_poses: Vec<Pose>,
    /// Whether each tablet's wall candidates are sorted at this step
    /// (written by the tablet pass).
    pub(crate) tablets_sorted: Vec<bool>,
    /// Per wall candidate, whether it was within the inner skin of a wall
    /// at its tablet's last sorting.
    pub(crate) wall_inner: Vec<bool>,
    /// Whether every tablet's candidates are sorted at the next force pass.
    walls_stale: bool,
}

/// How the wall kernel treats the candidates at a step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum WallSort {
    /// No inner list: every candidate.
    Off,
    /// Every candidate, sorted within `skin_m` of a wall or not.
    All {
        /// The inner skin, m.
        skin_m: f64,
    },
    /// The candidates of the tablets marked in [`InnerList::tablets_sorted`],
    /// sorted within `skin_m`, and the inner ones of the others.
    ByTablet {
        /// The inner skin, m.
        skin_m: f64,
    },
}

/// The bed and its lists as the making of the inner list sees them.
pub(crate) struct InnerBed<'a> {
    pub(crate) tablets: &'a Tablets,
    pub(crate) spheres: &'a Spheres,
    pub(crate) pan: &'a Pan,
    /// Listed sphere pairs, and the pair kernel's work items.
    pub(crate) pairs: (usize, usize),
    /// Wall candidates.
    pub(crate) walls: usize,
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
            self.walls_stale = true;
        }
    }

    /// The pair list was built again: the inner list must be made anew,
    /// and every tablet's wall candidates sorted.
    pub(crate) fn mark_stale(&mut self) {
        self.stale = true;
        self.walls_stale = true;
    }

    /// The tablets have moved by `motion` since the making: stale once a
    /// sphere may have moved half the inner skin.
    pub(crate) fn note_motion(&mut self, motion: Motion) {
        if reached(motion, half_skin_limit_m(self.skin_m)) {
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
        if !self.stale
            && (self.pairs.len(), self.counts.len()) == bed.pairs
            && self.poses.len() == tablets.len()
        {
            return InnerStep::Use;
        }
        self.poses = poses_of(tablets, spheres, None);
        self.pairs.resize(bed.pairs.0, 0);
        self.counts.resize(bed.pairs.1, 0);
        self.stale = false;
        InnerStep::Make {
            skin_m: self.skin_m,
        }
    }

    /// How the wall kernel treats the candidates at this step; when every
    /// tablet's are sorted, the tablets' poses in the pan's frame are kept
    /// now.
    pub(crate) fn wall_sort(&mut self, bed: InnerBed) -> WallSort {
        if self.skin_m <= 0.0 {
            return WallSort::Off;
        }
        let skin_m = self.skin_m;
        let tablet_count = bed.tablets.len();
        if !self.walls_stale
            && self.wall_poses.len() == tablet_count
            && self.tablets_sorted.len() == tablet_count
            && self.wall_inner.len() == bed.walls
        {
            return WallSort::ByTablet { skin_m };
        }
        self.wall_poses = poses_of(bed.tablets, bed.spheres, Some(bed.pan.turn()));
        self.tablets_sorted.clear();
        self.tablets_sorted.resize(tablet_count, true);
        self.wall_inner.clear();
        self.wall_inner.resize(bed.walls, true);
        self.walls_stale = false;
        WallSort::All { skin_m }
    }

    /// What the tablet pass over `tablet_count` tablets reads and writes:
    /// the poses of the inner list's making (if made for these tablets),
    /// and, when every tablet's candidates were sorted and none is due
    /// for a sorting of all, the poses at their last sorting, where it
    /// writes which tablets' candidates it sorts, and the motion that makes a
    /// tablet due.
    pub(crate) fn tablet_pass_view(&mut self, tablet_count: usize) -> TabletPassView<'_> {
        let walls_known = !self.walls_stale
            && self.skin_m > 0.0
            && self.wall_poses.len() == tablet_count
            && self.tablets_sorted.len() == tablet_count;
        TabletPassView {
            poses: (self.poses.len() == tablet_count).then_some(self.poses.as_slice()),
            walls: walls_known.then_some(WallPoses {
                poses: &mut self.wall_poses,
                sorted: &mut self.tablets_sorted,
                limit_m: half_skin_limit_m(self.skin_m),
            }),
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
        if self.wall_poses.len() == order.len() {
            self.wall_poses = permuted(&self.wall_poses, order);
        } else {
            self.wall_poses.clear();
            self.walls_stale = true;
        }
    }
}

/// What [`InnerList::tablet_pass_view`] lends the tablet pass.
pub(crate) struct TabletPassView<'a> {
    pub(crate) poses: Option<&'a [Pose]>,
    pub(crate) walls: Option<WallPoses<'a>>,
}

/// The tablets' poses at the last sorting of their wall candidates, and
/// whether each is sorted at this step.
pub(crate) struct WallPoses<'a> {
    pub(crate) poses: &'a mut [Pose],
    pub(crate) sorted: &'a mut [bool],
    /// A tablet is sorted once a sphere may have moved this far, m.
    pub(crate) limit_m: f64,
}

/// The motion after which a sphere may have moved half of `skin_m`, m.
fn half_skin_limit_m(skin_m: f64) -> f64 {
    0.5 * skin_m * LIMIT_SHARE
}

/// Whether tablets moved by `motion` have reached `limit_m` (or may have).
fn reached(motion: Motion, limit_m: f64) -> bool {
    let moved_m = motion.bound_m();
    moved_m.is_nan() || moved_m >= limit_m
}

/// [`reached`] without a square root, a little early: `(a + b)^2 <= 2 (a^2
/// + b^2)` for the shift `a` and the turn `b`.
#[inline(always)]
pub(crate) fn may_have_reached(motion: Motion, limit_m: f64) -> bool {
    let twice_squares = 2.0 * (motion.shift_sq_m2 + motion.turn_sq_m2);
    twice_squares.is_nan() || twice_squares >= limit_m * limit_m
}

/// Each tablet's pose now, its centre of mass turned into the pan's frame
/// by `turn` when given.
fn poses_of(tablets: &Tablets, spheres: &Spheres, turn: Option<Turn>) -> Vec<Pose> {
    (0..tablets.len())
        .into_par_iter()
        .with_min_len(256)
        .map(|t| Pose {
            position: turn.map_or(tablets.position[t], |turn| {
                turn.to_pan_frame(tablets.position[t])
            }),
            orientation: tablets.orientation[t],
            extent_m: spheres.body_offset[tablets.sphere_range(t)]
                .iter()
                .map(|o| o.length())
                .fold(0.0, f64::max),
        })
        .collect()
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
        let moved = |shift_m: f64, turn_m: f64| Motion {
            shift_sq_m2: shift_m * shift_m,
            turn_sq_m2: turn_m * turn_m,
        };
        list.note_motion(moved(0.3e-4, 0.19e-4));
        assert!(!list.stale);
        list.note_motion(moved(0.3e-4, 0.2e-4));
        assert!(list.stale, "at half the skin");
        list.stale = false;
        list.note_motion(Motion::UNKNOWN);
        assert!(list.stale, "not known");
        list.stale = false;
        let pose = Pose {
            position: DVec3::ZERO,
            orientation: DQuat::IDENTITY,
            extent_m: 1e-3,
        };
        list.note_motion(pose.motion(DVec3::splat(f64::NAN), DQuat::IDENTITY));
        assert!(list.stale, "not a number");
        list.stale = false;
        let spinning = moved(0.0, 0.0).max(moved(0.0, 0.3e-4));
        list.note_motion(moved(0.3e-4, 0.0).max(spinning));
        assert!(list.stale, "one tablet shifted, another turned");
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
