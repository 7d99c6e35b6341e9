//! Neighbour search: a cell list over the pan's bounding box with a Verlet
//! skin. The pair list holds every sphere pair `i < j` of different tablets
//! closer than `r_i + r_j + skin`, grouped by tablet pair: sorted by the
//! key `(owner i, owner j, i, j)` ([`pair_key`]), with the tablet pairs and
//! where each one's sphere pairs start beside it, so that the force pass
//! writes one record per tablet pair and the sum per tablet reads a few
//! records instead of one per sphere pair. The wall list holds every sphere
//! closer than the skin to a wall. Both are rebuilt when a sphere has moved
//! more than half the skin since the last build (so until then no other
//! pair, and no other sphere, can touch). The contact history (one
//! [`ContactHistory`] per pair) is carried across rebuilds by merging the
//! old and new lists in key order.

pub mod order;

use glam::DVec3;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::state::Spheres;
use crate::walls::pan::Pan;

/// Tablets per work item of the neighbour search (a work item holds whole
/// tablets, so that it can group its pairs by tablet pair).
const TABLETS_PER_SEARCH: usize = 64;

/// The history of one sphere-sphere contact.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct ContactHistory {
    /// Accumulated tangential displacement (Mindlin spring), m.
    pub shear_m: DVec3,
}

/// The Verlet pair list and its history.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct NeighbourList {
    /// Candidate pairs `[i, j]`, `i < j`, in [`pair_key`] order (grouped by
    /// tablet pair).
    pub pairs: Vec<[u32; 2]>,
    /// Contact history, one per pair.
    pub history: Vec<ContactHistory>,
    /// Sphere positions at the last build, m.
    pub reference: Vec<DVec3>,
    /// Verlet skin, m.
    pub skin_m: f64,
    /// Number of builds so far.
    pub builds: u64,
    /// The tablet pairs `[a, b]`, `a < b`, with listed sphere pairs, in the
    /// order of `pairs`.
    #[serde(default)]
    pub tablet_pairs: Vec<[u32; 2]>,
    /// Where each tablet pair's sphere pairs start in `pairs`, one more
    /// entry than `tablet_pairs` (CSR).
    #[serde(default)]
    pub tablet_pair_start: Vec<u32>,
    /// Per tablet, where its entries start in `tablet_entries` (CSR).
    pub tablet_start: Vec<u32>,
    /// Per tablet, its tablet pairs as `tablet_pair << 1 | side` (side 0:
    /// the tablet is `a`, 1: it is `b`), in increasing order.
    pub tablet_entries: Vec<u32>,
    /// Spheres closer than the skin to a wall at the last build, ascending.
    #[serde(default)]
    pub wall_spheres: Vec<u32>,
    /// Per tablet, where its spheres start in `wall_spheres` (CSR; a
    /// tablet's spheres are contiguous, so its candidates are too).
    #[serde(default)]
    pub tablet_wall_start: Vec<u32>,
    /// With a mesh wall, how far the pan may turn before the wall
    /// candidates must be listed again (none: every sphere is listed, as a
    /// list written before this was kept).
    #[serde(default)]
    pub wall_turn: Option<WallTurn>,
}

/// How far a mesh wall may turn from where the wall candidates were
/// listed: a sphere's centre in the pan's frame then moves less than the
/// skin between two builds (half from its own motion, which the skin test
/// bounds, and under half from the turn).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct WallTurn {
    /// The pan's angle at the build, rad.
    pub reference_angle_rad: f64,
    /// The turn after which the list is rebuilt, rad.
    pub limit_rad: f64,
}

/// The fraction of the skin that the pan's turn may move a sphere's
/// centre in the pan's frame between two builds (the rest of half the
/// skin absorbs rounding).
const WALL_TURN_SKIN_FRACTION: f64 = 0.45;

/// A uniform grid of cells over a box.
#[derive(Debug, Clone, Copy)]
struct Grid {
    low: DVec3,
    cell_m: f64,
    dims: [usize; 3],
}

impl Grid {
    fn new(low: DVec3, high: DVec3, min_cell_m: f64) -> Self {
        let extent = (high - low).max(DVec3::splat(min_cell_m));
        let dims = [0, 1, 2].map(|k| ((extent[k] / min_cell_m).floor() as usize).clamp(1, 256));
        let cell_m = (0..3)
            .map(|k| extent[k] / dims[k] as f64)
            .fold(f64::INFINITY, f64::min);
        Grid {
            low,
            cell_m: cell_m.max(min_cell_m),
            dims,
        }
    }

    fn coords(&self, p: DVec3) -> [usize; 3] {
        let rel = (p - self.low) / self.cell_m;
        [0, 1, 2].map(|k| (rel[k].max(0.0) as usize).min(self.dims[k] - 1))
    }

    fn index(&self, c: [usize; 3]) -> usize {
        (c[2] * self.dims[1] + c[1]) * self.dims[0] + c[0]
    }

    fn count(&self) -> usize {
        self.dims[0] * self.dims[1] * self.dims[2]
    }
}

/// Spheres sorted by cell (counting sort, so by index within a cell), with
/// a copy of what the search reads in the same order, so that the spheres
/// of a row of cells are read from contiguous memory.
struct CellList {
    grid: Grid,
    start: Vec<u32>,
    entries: Vec<CellEntry>,
}

/// A sphere as the search reads it.
#[derive(Debug, Clone, Copy)]
struct CellEntry {
    position: DVec3,
    radius: f64,
    index: u32,
    owner: u32,
}

impl CellList {
    fn build(grid: Grid, spheres: &Spheres) -> Self {
        let mut start = vec![0u32; grid.count() + 1];
        let cells: Vec<usize> = spheres
            .position
            .par_iter()
            .map(|&p| grid.index(grid.coords(p)))
            .collect();
        for &c in &cells {
            start[c + 1] += 1;
        }
        running_sum(&mut start);
        let mut fill = start.clone();
        let empty = CellEntry {
            position: DVec3::ZERO,
            radius: 0.0,
            index: 0,
            owner: 0,
        };
        let mut entries = vec![empty; spheres.len()];
        for (i, &c) in cells.iter().enumerate() {
            entries[fill[c] as usize] = CellEntry {
                position: spheres.position[i],
                radius: spheres.radius[i],
                index: i as u32,
                owner: spheres.owner[i],
            };
            fill[c] += 1;
        }
        CellList {
            grid,
            start,
            entries,
        }
    }

    /// Appends the pairs `[i, j]` with the neighbours `j > i` of sphere `i`
    /// within `r_i + r_j + skin`, in cell order. The three cells of a row
    /// along x are consecutive in the list, so each of the nine rows around
    /// the sphere's cell is one run of entries.
    fn push_partners(&self, i: usize, spheres: &Spheres, skin_m: f64, pairs: &mut Vec<[u32; 2]>) {
        let (p, r, owner) = (spheres.position[i], spheres.radius[i], spheres.owner[i]);
        let c = self.grid.coords(p);
        let (x_low, x_high) = (
            c[0].saturating_sub(1),
            (c[0] + 1).min(self.grid.dims[0] - 1),
        );
        for z in c[2].saturating_sub(1)..=(c[2] + 1).min(self.grid.dims[2] - 1) {
            for y in c[1].saturating_sub(1)..=(c[1] + 1).min(self.grid.dims[1] - 1) {
                let low = self.start[self.grid.index([x_low, y, z])] as usize;
                let high = self.start[self.grid.index([x_high, y, z]) + 1] as usize;
                for entry in &self.entries[low..high] {
                    if entry.index as usize <= i || entry.owner == owner {
                        continue;
                    }
                    let reach = r + entry.radius + skin_m;
                    if (entry.position - p).length_squared() < reach * reach {
                        pairs.push([i as u32, entry.index]);
                    }
                }
            }
        }
    }
}

impl NeighbourList {
    /// An empty list with the given skin.
    pub fn new(skin_m: f64) -> Self {
        NeighbourList {
            skin_m,
            ..Default::default()
        }
    }

    /// The squared displacement since the last build above which the list
    /// must be rebuilt: half the skin, squared.
    pub fn rebuild_limit_sq(&self) -> f64 {
        0.25 * self.skin_m * self.skin_m
    }

    /// Whether the list was built for as many spheres as `spheres` holds and
    /// for `tablet_count` tablets (else it must be rebuilt before use).
    pub fn is_current(&self, spheres: &Spheres, tablet_count: usize) -> bool {
        self.reference.len() == spheres.len()
            && self.tablet_wall_start.len() == tablet_count + 1
            && self.tablet_pair_start.len() == self.tablet_pairs.len() + 1
    }

    /// Rebuilds the pair list from the current positions (the cell grid
    /// covers the spheres' bounding box), carrying the history of pairs
    /// still listed, and the wall list for `pan`; `first_sphere` is
    /// [`crate::state::Tablets::first_sphere`].
    pub fn rebuild(&mut self, spheres: &Spheres, first_sphere: &[u32], pan: &Pan) {
        let tablet_count = first_sphere.len().saturating_sub(1);
        self.builds += 1;
        if spheres.is_empty() {
            *self = NeighbourList {
                skin_m: self.skin_m,
                builds: self.builds,
                tablet_pair_start: vec![0],
                tablet_start: vec![0; tablet_count + 1],
                tablet_wall_start: vec![0; tablet_count + 1],
                ..Default::default()
            };
            return;
        }
        let max_radius = spheres.radius.iter().copied().fold(0.0, f64::max);
        let (low, high) = bounding_box(&spheres.position);
        let grid = Grid::new(low, high, 2.0 * max_radius + self.skin_m);
        let cells = CellList::build(grid, spheres);
        // Runs of whole tablets, each searched into one vector; each
        // tablet's pairs (those of its spheres `i`) sorted by key, so the
        // run is sorted (its tablets in order), and so is the
        // concatenation of the runs. The key is a total order on pairs, so
        // the list does not depend on the order in which the search met
        // them.
        let runs: Vec<Vec<[u32; 2]>> = (0..tablet_count.div_ceil(TABLETS_PER_SEARCH))
            .into_par_iter()
            .map(|run| {
                let first_tablet = run * TABLETS_PER_SEARCH;
                let last_tablet = ((run + 1) * TABLETS_PER_SEARCH).min(tablet_count);
                let mut pairs = Vec::new();
                for tablet in first_tablet..last_tablet {
                    let start = pairs.len();
                    let spheres_of =
                        first_sphere[tablet] as usize..first_sphere[tablet + 1] as usize;
                    for i in spheres_of {
                        cells.push_partners(i, spheres, self.skin_m, &mut pairs);
                    }
                    pairs[start..].sort_unstable_by_key(|&p| pair_key(p, &spheres.owner));
                }
                pairs
            })
            .collect();
        let pairs = runs.concat();
        self.history = carry_history(&self.pairs, &self.history, &pairs, &spheres.owner);
        self.pairs = pairs;
        self.reference.clone_from(&spheres.position);
        self.group_by_tablet_pair(spheres);
        self.index_by_tablet(tablet_count);
        self.list_wall_spheres(spheres, tablet_count, pan);
    }

    /// The spheres closer than the skin to a wall, and their CSR by tablet.
    /// A mesh wall moves past spheres at rest: a sphere is listed when the
    /// mesh [`crate::walls::mesh_wall::MeshWall::may_come_within`] its
    /// radius plus the skin of its centre in the pan's frame, and the list
    /// holds until the pan has turned by [`WallTurn::limit_rad`] (as
    /// LIGGGHTS' `MultiNodeMesh::decideRebuild`, `src/multi_node_mesh_I.h`,
    /// asks for a new list when a moving mesh's node has moved half the
    /// skin, and `src/fix_neighlist_mesh.cpp` lists the particles within the
    /// whole skin of a moving mesh).
    fn list_wall_spheres(&mut self, spheres: &Spheres, tablet_count: usize, pan: &Pan) {
        self.wall_spheres.clear();
        let mut start = vec![0u32; tablet_count + 1];
        let mesh = pan.mesh_wall();
        let turn = pan.turn();
        let skin_m = self.skin_m;
        let near: Vec<bool> = spheres
            .position
            .par_iter()
            .zip(&spheres.radius)
            .map(|(&centre, &radius)| match mesh {
                Some(wall) => wall.may_come_within(turn.to_pan_frame(centre), radius + skin_m),
                None => pan.wall_gap_m(centre, radius) < skin_m,
            })
            .collect();
        for (s, _) in near.iter().enumerate().filter(|(_, &near)| near) {
            self.wall_spheres.push(s as u32);
            start[spheres.owner[s] as usize + 1] += 1;
        }
        running_sum(&mut start);
        self.tablet_wall_start = start;
        self.wall_turn = mesh.map(|_| {
            let farthest_m = spheres
                .position
                .iter()
                .map(|p| p.truncate().length())
                .fold(0.0, f64::max);
            WallTurn {
                reference_angle_rad: pan.angle_rad,
                limit_rad: WALL_TURN_SKIN_FRACTION * self.skin_m
                    / farthest_m.max(f64::MIN_POSITIVE),
            }
        });
    }

    /// Whether a mesh pan at `angle_rad` has turned too far for the wall
    /// candidates of the last build (see [`WallTurn`]).
    pub fn pan_turned_too_far(&self, angle_rad: f64) -> bool {
        self.wall_turn
            .is_some_and(|turn| (angle_rad - turn.reference_angle_rad).abs() >= turn.limit_rad)
    }

    /// The tablet pairs of the (sorted) sphere pairs and where each starts.
    fn group_by_tablet_pair(&mut self, spheres: &Spheres) {
        let owners = |[i, j]: [u32; 2]| [spheres.owner[i as usize], spheres.owner[j as usize]];
        self.tablet_pairs.clear();
        self.tablet_pair_start.clear();
        for (k, &pair) in self.pairs.iter().enumerate() {
            let tablets = owners(pair);
            if self.tablet_pairs.last() != Some(&tablets) {
                self.tablet_pairs.push(tablets);
                self.tablet_pair_start.push(k as u32);
            }
        }
        self.tablet_pair_start.push(self.pairs.len() as u32);
    }

    /// Builds the per-tablet CSR of tablet-pair entries.
    fn index_by_tablet(&mut self, tablet_count: usize) {
        let mut start = vec![0u32; tablet_count + 1];
        for pair in &self.tablet_pairs {
            for &t in pair {
                start[t as usize + 1] += 1;
            }
        }
        running_sum(&mut start);
        let mut fill = start.clone();
        let mut entries = vec![0u32; self.tablet_pairs.len() * 2];
        for (g, pair) in self.tablet_pairs.iter().enumerate() {
            for (side, &t) in pair.iter().enumerate() {
                entries[fill[t as usize] as usize] = ((g as u32) << 1) | side as u32;
                fill[t as usize] += 1;
            }
        }
        self.tablet_start = start;
        self.tablet_entries = entries;
    }
}

/// The order of the pair list: by the tablets of the two spheres, then by
/// the spheres (`owner`: [`Spheres::owner`]).
pub fn pair_key([i, j]: [u32; 2], owner: &[u32]) -> [u32; 4] {
    [owner[i as usize], owner[j as usize], i, j]
}

/// Counts per bin, stored one place up (`start[k + 1]` counts bin `k`),
/// into CSR starts, in place.
fn running_sum(start: &mut [u32]) {
    for t in 1..start.len() {
        start[t] += start[t - 1];
    }
}

/// The smallest box holding all `points`.
pub(crate) fn bounding_box(points: &[DVec3]) -> (DVec3, DVec3) {
    points.iter().fold(
        (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY)),
        |(low, high), &p| (low.min(p), high.max(p)),
    )
}

/// The history of each pair of `new_pairs`: taken from `old_pairs` where
/// the pair was listed before, else empty. `new_pairs` is in [`pair_key`]
/// order; `old_pairs` too, unless it was read from a state written before
/// that order, in which case it is sorted here first.
fn carry_history(
    old_pairs: &[[u32; 2]],
    old_history: &[ContactHistory],
    new_pairs: &[[u32; 2]],
    owner: &[u32],
) -> Vec<ContactHistory> {
    let key = |p: [u32; 2]| pair_key(p, owner);
    let mut old: Vec<([u32; 4], ContactHistory)> = Vec::new();
    let old_sorted = old_pairs.is_sorted_by_key(|&p| key(p));
    if !old_sorted {
        old = old_pairs
            .iter()
            .zip(old_history)
            .map(|(&p, &h)| (key(p), h))
            .collect();
        old.sort_unstable_by_key(|&(k, _)| k);
    }
    let old_key = |k: usize| {
        if old_sorted {
            key(old_pairs[k])
        } else {
            old[k].0
        }
    };
    let old_value = |k: usize| if old_sorted { old_history[k] } else { old[k].1 };
    let old_count = old_pairs.len();
    // Runs of the new list merged side by side, each from the first old
    // pair not below its first key (both lists are in key order).
    new_pairs
        .par_chunks(PAIRS_PER_MERGE)
        .flat_map_iter(|run| {
            let first = key(run[0]);
            let mut k = if old_sorted {
                old_pairs.partition_point(|&p| key(p) < first)
            } else {
                old.partition_point(|&(k, _)| k < first)
            };
            run.iter().map(move |&pair| {
                let wanted = key(pair);
                while k < old_count && old_key(k) < wanted {
                    k += 1;
                }
                if k < old_count && old_key(k) == wanted {
                    old_value(k)
                } else {
                    ContactHistory::default()
                }
            })
        })
        .collect()
}

/// Pairs of the new list per work item of the history merge.
const PAIRS_PER_MERGE: usize = 4096;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn history_survives_a_rebuild_that_keeps_the_pair() {
        // One sphere per tablet, so the key order is the sphere order.
        let owner: Vec<u32> = (0..10).collect();
        let old = [[0, 5], [1, 2], [3, 4]];
        let shear = |x| ContactHistory {
            shear_m: DVec3::new(x, 0.0, 0.0),
        };
        let history = [shear(1.0), shear(2.0), shear(3.0)];
        let new = [[0, 1], [1, 2], [3, 4], [4, 9]];
        let carried = carry_history(&old, &history, &new, &owner);
        assert_eq!(
            carried,
            vec![shear(0.0), shear(2.0), shear(3.0), shear(0.0)]
        );
    }

    #[test]
    fn history_of_a_long_list_is_carried_across_the_merge_s_work_items() {
        // 3000 tablets of 4 spheres; pairs between neighbouring tablets.
        let owner: Vec<u32> = (0..12_000).map(|s| s / 4).collect();
        let pairs_between =
            |a: u32, b: u32| (0..4).flat_map(move |i| (0..4).map(move |j| [4 * a + i, 4 * b + j]));
        let sorted = |mut pairs: Vec<[u32; 2]>| {
            pairs.sort_by_key(|&p| pair_key(p, &owner));
            pairs
        };
        // Old: tablets t and t + 1; new: t and t + 1 for even t, t and
        // t + 2 for all t (some pairs kept, some new), over several
        // work items of the merge.
        let old = sorted((0..2999).flat_map(|t| pairs_between(t, t + 1)).collect());
        let new = sorted(
            (0..2999)
                .filter(|t| t % 2 == 0)
                .flat_map(|t| pairs_between(t, t + 1))
                .chain((0..2998).flat_map(|t| pairs_between(t, t + 2)))
                .collect(),
        );
        assert!(new.len() > 3 * PAIRS_PER_MERGE);
        let shear_of = |[i, j]: [u32; 2]| ContactHistory {
            shear_m: DVec3::new(f64::from(i), f64::from(j), 1.0),
        };
        let history: Vec<_> = old.iter().map(|&p| shear_of(p)).collect();
        let kept: std::collections::HashSet<[u32; 2]> = old.iter().copied().collect();
        let expected: Vec<_> = new
            .iter()
            .map(|&p| {
                if kept.contains(&p) {
                    shear_of(p)
                } else {
                    ContactHistory::default()
                }
            })
            .collect();
        assert_eq!(carry_history(&old, &history, &new, &owner), expected);
    }

    #[test]
    fn history_is_found_in_a_list_of_the_older_order() {
        // Tablets of two spheres: by sphere, [0, 4] (tablets 0 and 2) comes
        // before [1, 2] (tablets 0 and 1); by key, tablet pair (0, 1) first.
        let owner = [0, 0, 1, 1, 2, 2];
        let shear = |x| ContactHistory {
            shear_m: DVec3::new(x, 0.0, 0.0),
        };
        let by_sphere = [[0, 4], [1, 2], [1, 5]];
        let history = [shear(1.0), shear(2.0), shear(3.0)];
        let new = [[1, 2], [0, 4], [1, 5]];
        assert!(new.is_sorted_by_key(|&p| pair_key(p, &owner)));
        let carried = carry_history(&by_sphere, &history, &new, &owner);
        assert_eq!(carried, vec![shear(2.0), shear(1.0), shear(3.0)]);
    }
}
