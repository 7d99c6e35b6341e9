//! The records one force pass leaves for the next tablet pass of
//! [`crate::step`], kept with the simulation between steps.

use glam::DVec3;
use rayon::prelude::*;

use crate::neighbours::order::permuted;
use crate::neighbours::NeighbourList;
use crate::state::Spheres;
use crate::step::forces::{pair_reach_sq, PairOutput, WallOutput};
use crate::step::inner::InnerList;
use crate::walls::mesh_wall::{MeshWall, NearbyTriangles};

/// Pairs per work item of the pair kernel.
pub(crate) const PAIRS_PER_CHUNK: usize = 256;

/// The records of the last force pass, read by the next tablet pass.
#[derive(Debug, Clone, Default)]
pub(crate) struct StepScratch {
    /// Force and torques of each listed tablet pair: the sum over its
    /// touching sphere pairs in pair order; zero when none touches.
    pub(crate) tablet_pairs: Vec<PairOutput>,
    /// Whether each listed sphere pair touched in the last force pass.
    pub(crate) touching: Vec<bool>,
    /// `(r_i + r_j)^2` of each listed sphere pair, m^2.
    pub(crate) reach_sq: Vec<f64>,
    /// The tablet pair of each listed sphere pair.
    pub(crate) tablet_pair_of: Vec<u32>,
    /// The work items of the pair kernel: runs of whole tablet pairs of at
    /// most [`PAIRS_PER_CHUNK`] sphere pairs (or one larger tablet pair),
    /// as where each starts in the tablet pairs, one more than the runs.
    pub(crate) chunk_start: Vec<u32>,
    /// The walls' force and torque on each wall candidate sphere.
    pub(crate) walls: Vec<WallOutput>,
    /// Each sphere's triangles near it in a mesh wall.
    pub(crate) nearby: NearbyLists,
    /// The listed pairs within the inner skin.
    pub(crate) inner: InnerList,
}

/// The [`NearbyTriangles`] of every sphere (in the step's order) for one
/// mesh wall: what the mesh-wall kernel keeps of a sphere between steps
/// besides its history. Not part of the bed: the contacts do not depend on
/// it, so it is made afresh when the spheres are renumbered or the wall
/// changes.
#[derive(Debug, Clone, Default)]
pub(crate) struct NearbyLists {
    /// The wall they belong to ([`MeshWall::id`]).
    wall_id: Option<u64>,
    /// One per sphere.
    pub(crate) lists: Vec<NearbyTriangles>,
}

impl NearbyLists {
    /// Ready for `sphere_count` spheres against `wall`: the lists of
    /// another wall are dropped, new spheres start with none.
    pub(crate) fn prepare(&mut self, wall: &MeshWall, sphere_count: usize) {
        if self.wall_id != Some(wall.id()) {
            self.lists.clear();
            self.wall_id = Some(wall.id());
        }
        self.lists.resize(sphere_count, NearbyTriangles::default());
    }

    /// The spheres renumbered (sphere `order[r]` to index `r`): the lists
    /// follow them.
    pub(crate) fn reorder(&mut self, order: &[u32]) {
        if self.lists.len() == order.len() {
            self.lists = permuted(&self.lists, order);
        } else {
            self.lists.clear();
        }
    }
}

impl StepScratch {
    /// Zero records for a new pair list of `spheres`; a pair is marked
    /// touching where its history is not empty, so that a history is never
    /// kept for a pair marked apart.
    pub(crate) fn reset_pairs(&mut self, list: &NeighbourList, spheres: &Spheres) {
        self.tablet_pairs.clear();
        self.tablet_pairs
            .resize(list.tablet_pairs.len(), PairOutput::default());
        self.touching.clear();
        self.touching
            .extend(list.history.iter().map(|h| h.shear_m != DVec3::ZERO));
        list.pairs
            .par_iter()
            .map(|&p| pair_reach_sq(p, spheres))
            .collect_into_vec(&mut self.reach_sq);
        self.tablet_pair_of.clear();
        self.chunk_start.clear();
        self.chunk_start.push(0);
        let mut chunk_first_pair = 0;
        for (g, range) in list.tablet_pair_start.windows(2).enumerate() {
            let (first, end) = (range[0] as usize, range[1] as usize);
            self.tablet_pair_of.extend((first..end).map(|_| g as u32));
            if end - chunk_first_pair > PAIRS_PER_CHUNK && first > chunk_first_pair {
                self.chunk_start.push(g as u32);
                chunk_first_pair = first;
            }
        }
        if list.tablet_pairs.len() > *self.chunk_start.last().unwrap_or(&0) as usize {
            self.chunk_start.push(list.tablet_pairs.len() as u32);
        }
    }
}
