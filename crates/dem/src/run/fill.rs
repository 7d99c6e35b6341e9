//! Filling and settling: tablets are inserted at random non-overlapping
//! positions and uniformly random orientations (seeded), in batches; after
//! each batch they fall under gravity for `dem.settle.batch_fall_time_s`,
//! which frees room above the bed for the next batch. Then the bed settles
//! until its mean kinetic energy per tablet is below `1/2 m v^2` at
//! `dem.settle.speed_m_s` (or `dem.settle.max_time_s` has passed). The steps
//! are `Simulation::fill` and `Simulation::settle`; this module holds the
//! insertion: random poses, and whether a tablet fits the bed.

use glam::DVec3;
use pancoat_geometry::Pose;
use rand::Rng;

use crate::state::{ShapeTemplate, Spheres, Tablets};
use crate::walls::pan::Pan;

/// Consecutive failed insertion attempts that end a batch.
pub(crate) const FAILURES_PER_BATCH: usize = 3000;

/// Batches in a row without a single insertion before filling gives up.
pub(crate) const STALLED_BATCHES: usize = 6;

/// Gap kept between inserted spheres and to the walls, as a fraction of
/// the sphere radius.
const INSERT_GAP_FRACTION: f64 = 0.02;

/// A uniformly random centre in the pan's bounding box and a uniformly
/// random orientation (Shoemake's method), for the principal frame.
pub(crate) fn random_pose(pan: &Pan, rng: &mut impl Rng) -> Pose {
    let (low, high) = pan.bounds();
    let position = DVec3::new(
        rng.gen_range(low.x..high.x),
        rng.gen_range(low.y..high.y),
        rng.gen_range(low.z..high.z),
    );
    let (u1, u2, u3): (f64, f64, f64) = (rng.gen(), rng.gen(), rng.gen());
    let orientation = pancoat_geometry::uniform_rotation(u1, u2, u3);
    Pose {
        position,
        orientation,
    }
}

/// The bed a new tablet must fit into: the pan and the tablets in it.
pub(crate) struct Bed<'a> {
    /// The pan.
    pub pan: &'a Pan,
    /// The shapes.
    pub shapes: &'a [ShapeTemplate],
    /// The tablets placed so far.
    pub tablets: &'a Tablets,
    /// Their spheres.
    pub spheres: &'a Spheres,
}

impl Bed<'_> {
    /// Whether a tablet of `shape` at `pose` (principal frame) lies inside
    /// the pan and clear of every tablet, with the insertion gap.
    pub(crate) fn fits(&self, shape: u32, pose: &Pose) -> bool {
        let template = &self.shapes[shape as usize];
        let spheres: Vec<(DVec3, f64)> = template
            .sphere_offsets
            .iter()
            .zip(&template.sphere_radii)
            .map(|(o, &r)| (pose.transform_point(*o), r))
            .collect();
        let inside = spheres
            .iter()
            .all(|&(c, r)| self.pan.contains(c, r, INSERT_GAP_FRACTION * r));
        inside
            && (0..self.tablets.len())
                .all(|t| self.clear_of(t, template.bounding_radius_m, pose, &spheres))
    }

    fn clear_of(&self, t: usize, bounding_m: f64, pose: &Pose, spheres: &[(DVec3, f64)]) -> bool {
        let other = &self.shapes[self.tablets.shape[t] as usize];
        let reach = bounding_m + other.bounding_radius_m;
        if (self.tablets.position[t] - pose.position).length_squared() >= reach * reach {
            return true;
        }
        self.tablets.sphere_range(t).all(|k| {
            let (ck, rk) = (self.spheres.position[k], self.spheres.radius[k]);
            spheres.iter().all(|&(c, r)| {
                let gap = (r + rk) * (1.0 + INSERT_GAP_FRACTION);
                (c - ck).length_squared() >= gap * gap
            })
        })
    }
}

/// The mesh-frame pose of a tablet of `template` whose principal frame has
/// pose `principal`.
pub(crate) fn mesh_pose(template: &ShapeTemplate, principal: Pose) -> Pose {
    let orientation = (principal.orientation * template.principal_to_mesh.inverse()).normalize();
    Pose {
        position: principal.position - orientation * template.centroid_mesh_m,
        orientation,
    }
}
