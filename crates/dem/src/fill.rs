//! Filling and settling: tablets are inserted at random non-overlapping
//! positions and uniformly random orientations (seeded), in batches; after
//! each batch they fall under gravity for `dem.settle.batch_fall_time_s`,
//! which frees room above the bed for the next batch. Then the bed settles
//! until its mean kinetic energy per tablet is below `1/2 m v^2` at
//! `dem.settle.speed_m_s` (or `dem.settle.max_time_s` has passed).

use glam::DVec3;
use pancoat_geometry::Pose;
use rand::Rng;

use crate::error::DemError;
use crate::simulation::{Simulation, Stage};

/// Consecutive failed insertion attempts that end a batch.
const FAILURES_PER_BATCH: usize = 3000;

/// Batches in a row without a single insertion before filling gives up.
const STALLED_BATCHES: usize = 6;

/// Gap kept between inserted spheres and to the walls, as a fraction of
/// the sphere radius.
const INSERT_GAP_FRACTION: f64 = 0.02;

impl Simulation {
    /// Inserts all pending tablets (see the module doc), calling
    /// `on_interval` every output interval of the deposition.
    pub fn fill(&mut self, on_interval: &mut dyn FnMut(&Simulation)) -> Result<(), DemError> {
        self.stage = Stage::Fill;
        let total = self.tablets.len() + self.pending.len();
        let mut stalled = 0;
        loop {
            let placed = self.insert_batch();
            self.prepare();
            if self.pending.is_empty() {
                return Ok(());
            }
            stalled = if placed == 0 { stalled + 1 } else { 0 };
            if stalled >= STALLED_BATCHES {
                return Err(DemError::FillingStalled {
                    placed: self.tablets.len(),
                    count: total,
                });
            }
            let steps = (self.dem.settle.batch_fall_time_s / self.dt_s).ceil() as u64;
            self.run_observed(steps, on_interval);
        }
    }

    /// Lets the bed come to rest (see the module doc), checking the
    /// criterion after every output interval (so at least one interval
    /// runs); returns whether it was met.
    pub fn settle(&mut self, on_interval: &mut dyn FnMut(&Simulation)) -> bool {
        self.stage = Stage::Settle;
        let max_intervals = (self.dem.settle.max_time_s / self.dem.output_interval_s).ceil() as u64;
        let per_interval = self.steps_per_output();
        for _ in 0..max_intervals {
            self.run_observed(per_interval, on_interval);
            if self.is_settled() {
                return true;
            }
        }
        self.is_settled()
    }

    /// Whether the mean kinetic energy per tablet is below the criterion.
    pub fn is_settled(&self) -> bool {
        let n = self.tablets.len().max(1) as f64;
        let mean_mass = self.tablets.mass.iter().sum::<f64>() / n;
        let limit = 0.5 * mean_mass * self.dem.settle.speed_m_s.powi(2);
        self.kinetic_energy() / n < limit
    }

    /// Runs `steps` steps, calling `on_interval` whenever the step count is
    /// a multiple of the output interval.
    pub fn run_observed(&mut self, steps: u64, on_interval: &mut dyn FnMut(&Simulation)) {
        let per_interval = self.steps_per_output();
        let mut left = steps;
        while left > 0 {
            let to_output = per_interval - self.step_count % per_interval;
            let chunk = to_output.min(left);
            self.run_steps(chunk);
            left -= chunk;
            if self.step_count % per_interval == 0 {
                on_interval(self);
            }
        }
    }

    /// Inserts pending tablets until `FAILURES_PER_BATCH` attempts in a
    /// row fail; returns how many were placed.
    fn insert_batch(&mut self) -> usize {
        let mut placed = 0;
        let mut failures = 0;
        while let Some(&shape) = self.pending.first() {
            if failures >= FAILURES_PER_BATCH {
                break;
            }
            let pose = self.random_pose();
            if self.fits(shape, &pose) {
                self.pending.remove(0);
                self.add_principal(shape, pose);
                placed += 1;
                failures = 0;
            } else {
                failures += 1;
            }
        }
        placed
    }

    /// A uniformly random centre in the pan's bounding box and a uniformly
    /// random orientation (Shoemake's method), for the principal frame.
    fn random_pose(&mut self) -> Pose {
        let (low, high) = self.pan.bounds();
        let rng = &mut self.rng;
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

    /// Whether a tablet of `shape` at `pose` (principal frame) lies inside
    /// the pan and clear of every tablet.
    fn fits(&self, shape: u32, pose: &Pose) -> bool {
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

    /// Adds a tablet at rest whose principal frame has pose `pose`.
    fn add_principal(&mut self, shape: u32, pose: Pose) {
        let template = &self.shapes[shape as usize];
        let orientation = (pose.orientation * template.principal_to_mesh.inverse()).normalize();
        let mesh_pose = Pose {
            position: pose.position - orientation * template.centroid_mesh_m,
            orientation,
        };
        self.add_tablet(shape, mesh_pose, DVec3::ZERO, DVec3::ZERO);
    }
}
