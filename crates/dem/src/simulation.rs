//! The simulation: state, one time step, and the stages of a run (fill,
//! settle, rotate).

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

use glam::{DQuat, DVec3};
use pancoat_geometry::pan::PanMesh;
use pancoat_geometry::Pose;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use crate::config::{DemConfig, MaterialsConfig, PanConfig};
use crate::contact::PairLaw;
use crate::error::DemError;
use crate::fill;
use crate::forces::{MeshHistory, WallHistory};
use crate::material::{mix, Material};
use crate::mesh_wall::SharedMeshWall;
use crate::neighbour::NeighbourList;
use crate::pan::{wall_overlap, Pan, PanWalls, Wall};
use crate::scratch::StepScratch;
use crate::state::{max_sphere_radius_m, push_tablet, ShapeTemplate, Spheres, Tablets};
use crate::timestep::TimeScales;
use crate::validate;

/// Standard gravity along -y, m/s^2.
pub const GRAVITY_M_S2: DVec3 = DVec3::new(0.0, -9.81, 0.0);

/// What the run is doing.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Stage {
    /// Inserting tablets and letting them fall.
    Fill,
    /// Waiting for the bed to come to rest.
    Settle,
    /// The pan rotates (the trajectory's time runs from here).
    Rotate,
}

impl Stage {
    /// Its name in the diagnostics.
    pub fn name(self) -> &'static str {
        match self {
            Stage::Fill => "fill",
            Stage::Settle => "settle",
            Stage::Rotate => "rotate",
        }
    }
}

/// Everything needed to start a run.
#[derive(Debug, Clone, PartialEq)]
pub struct SimulationSetup {
    /// The tablet shapes.
    pub shapes: Vec<ShapeTemplate>,
    /// Shape index of every tablet to insert (its length is the count).
    pub tablet_shapes: Vec<u32>,
    /// The pan.
    pub pan: PanConfig,
    /// Materials and pair coefficients (unscaled).
    pub materials: MaterialsConfig,
    /// Time stepping, stiffness, output, settling.
    pub dem: DemConfig,
    /// Seed of the random filling.
    pub seed: u64,
    /// Gravity, m/s^2.
    pub gravity_m_s2: DVec3,
    /// The pan's mesh and its wall, read or built on first use and shared
    /// from then on by the checks, the engine and the caller
    /// ([`SimulationSetup::pan_mesh`], [`SimulationSetup::pan_wall`]).
    pub pan_walls: PanWalls,
}

impl SimulationSetup {
    /// `count` tablets of one shape, gravity along -y.
    pub fn single_shape(
        shape: ShapeTemplate,
        count: usize,
        pan: PanConfig,
        materials: MaterialsConfig,
        dem: DemConfig,
        seed: u64,
    ) -> Self {
        SimulationSetup {
            shapes: vec![shape],
            tablet_shapes: vec![0; count],
            pan,
            materials,
            dem,
            seed,
            gravity_m_s2: GRAVITY_M_S2,
            pan_walls: PanWalls::default(),
        }
    }

    /// The pan's mesh in its own frame (`None` for exact walls), read or
    /// built once ([`crate::pan::pan_mesh`]).
    pub fn pan_mesh(&self) -> Result<Option<Arc<PanMesh>>, DemError> {
        self.pan_walls.mesh(&self.pan)
    }

    /// The wall of the pan's mesh for this set-up's largest sphere (`None`
    /// for exact walls), put in its grid once.
    pub fn pan_wall(&self) -> Result<Option<SharedMeshWall>, DemError> {
        self.pan_walls
            .wall(&self.pan, max_sphere_radius_m(&self.shapes))
    }

    /// The pan at rest with its walls ([`Pan::with_wall`]).
    pub fn pan_at_rest(&self) -> Result<Pan, DemError> {
        Ok(Pan::with_wall(&self.pan, self.pan_wall()?))
    }

    /// The materials with both Young's moduli times the stiffness factor
    /// (shear moduli scale alike, Poisson's ratios unchanged).
    pub fn scaled_materials(&self) -> (Material, Material) {
        self.materials.scaled(self.dem.stiffness())
    }

    /// Checks every parameter (see [`crate::validate`]) and returns the
    /// set-up's time scales.
    pub fn validate(&self) -> Result<TimeScales, DemError> {
        validate::validate(validate::SetupParts {
            shapes: &self.shapes,
            tablet_shapes: &self.tablet_shapes,
            pan: &self.pan,
            pan_walls: &self.pan_walls,
            materials: &self.materials,
            dem: &self.dem,
        })
    }
}

/// The contact laws of the two kinds of pair, after mixing.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ContactLaws {
    /// Tablet-tablet.
    pub tablet_tablet: PairLaw,
    /// Tablet-pan.
    pub tablet_pan: PairLaw,
}

impl ContactLaws {
    /// The laws of `setup` with both Young's moduli times `stiffness_scale`.
    pub fn of(setup: &SimulationSetup, stiffness_scale: f64) -> Self {
        let (tablet, pan) = setup.materials.scaled(stiffness_scale);
        let cap = setup.dem.tangential_cap;
        ContactLaws {
            tablet_tablet: PairLaw {
                tangential_cap: cap,
                ..mix(&tablet, &tablet, &setup.materials.tablet_tablet)
            },
            tablet_pan: PairLaw {
                tangential_cap: cap,
                ..mix(&tablet, &pan, &setup.materials.tablet_pan)
            },
        }
    }
}

/// Per-interval figures of the run.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Diagnostics {
    /// Simulated time since the start of the run (filling), s.
    pub run_time_s: f64,
    /// Time since the start of rotation (`None` before), s.
    pub rotation_time_s: Option<f64>,
    /// The stage.
    pub stage: Stage,
    /// Tablets in the pan.
    pub tablets: usize,
    /// Translational plus rotational kinetic energy, J.
    pub kinetic_energy_j: f64,
    /// Sphere-sphere plus sphere-wall contacts.
    pub contacts: usize,
    /// Largest overlap over the smaller radius of the pair.
    pub max_overlap_ratio: f64,
    /// Time steps taken so far.
    pub steps: u64,
}

/// The whole engine state; serialisable for checkpoints (scratch buffers
/// are rebuilt on the next step).
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Simulation {
    /// Shape templates.
    pub shapes: Vec<ShapeTemplate>,
    /// The tablets.
    pub tablets: Tablets,
    /// Their spheres.
    pub spheres: Spheres,
    /// Pair list and sphere-sphere contact history, in the numbering of
    /// `internal_order` (see [`Simulation::listed_pairs`] for public
    /// indices).
    pub neighbours: NeighbourList,
    /// The order in which the steps keep the tablets (see
    /// [`crate::order`]): entry `r` is the public index of the tablet at
    /// internal index `r`; empty before the first step. Between calls the
    /// tablets and spheres are in the public order.
    #[serde(default)]
    pub internal_order: Vec<u32>,
    /// Sphere-wall contact history, one per sphere.
    pub wall_history: Vec<WallHistory>,
    /// Sphere-mesh-wall contact history, one per sphere when the walls are
    /// a mesh (empty otherwise).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub mesh_history: Vec<MeshHistory>,
    /// The pan.
    pub pan: Pan,
    /// Contact laws.
    pub laws: ContactLaws,
    /// Time step, s.
    pub dt_s: f64,
    /// Gravity, m/s^2.
    pub gravity_m_s2: DVec3,
    /// Simulated time since the start of the run, s.
    pub time_s: f64,
    /// Run time at which rotation started, s.
    pub rotation_start_s: Option<f64>,
    /// Step count at which rotation started.
    pub rotation_start_step: Option<u64>,
    /// Steps taken.
    pub step_count: u64,
    /// The stage.
    pub stage: Stage,
    /// Shapes of the tablets still to insert.
    pub pending: Vec<u32>,
    /// The filling's random generator.
    pub rng: ChaCha8Rng,
    /// The run's DEM settings.
    pub dem: DemConfig,
    /// The time scales of the set-up.
    pub time_scales: TimeScales,
    /// How far filling and settling have gone, so that a state saved in the
    /// middle of either continues exactly where it stopped.
    #[serde(default)]
    pub preparation: Preparation,
    /// Scratch buffers of the force pass (rebuilt on the next step).
    #[serde(skip)]
    pub(crate) scratch: StepScratch,
    /// Set by an observer of filling or settling to stop them (see
    /// [`Simulation::stop_request`]).
    #[serde(skip)]
    stop: StopRequest,
}

/// A request to stop filling or settling at the output interval where it
/// is made: [`Simulation::fill`] and [`Simulation::settle`] then return
/// [`DemError::Stopped`], leaving the state as their observer saw it (a
/// state saved then continues the same filling or settling). A copy of a
/// simulation has a request of its own.
#[derive(Debug, Default)]
pub struct StopRequest(Arc<AtomicBool>);

impl Clone for StopRequest {
    fn clone(&self) -> Self {
        StopRequest::default()
    }
}

impl StopRequest {
    /// Asks for the stop.
    pub fn request(&self) {
        self.0.store(true, Ordering::Relaxed);
    }

    /// Whether a stop was asked for, clearing the request.
    fn take(&self) -> bool {
        self.0.swap(false, Ordering::Relaxed)
    }
}

/// The contacts touching at one time and the deepest of them.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct ContactStatistics {
    /// Touching sphere pairs and sphere-wall contacts.
    pub contacts: usize,
    /// The largest overlap over the smaller sphere radius (0 without contacts).
    pub max_overlap_ratio: f64,
    /// The tablet of the deepest contact (of its sphere `i` for a pair).
    pub deepest_tablet: Option<usize>,
}

/// How far filling and settling have gone (see [`Simulation::fill`] and
/// [`Simulation::settle`]).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct Preparation {
    /// Batches in a row that placed no tablet.
    pub stalled_batches: usize,
    /// Settling intervals begun.
    pub settle_intervals: u64,
    /// Steps left of the current batch's fall or settling interval.
    pub steps_left: u64,
}

/// The Verlet skin of `dem` for tablets of `shapes`: its fraction of the
/// largest sphere radius, m.
pub(crate) fn skin_m(dem: &DemConfig, shapes: &[ShapeTemplate]) -> f64 {
    dem.skin() * max_sphere_radius_m(shapes)
}

impl Simulation {
    /// Validates `setup` and makes an empty pan (tablets come with
    /// [`Simulation::fill`] or [`Simulation::add_tablet`]).
    pub fn new(setup: &SimulationSetup) -> Result<Self, DemError> {
        let time_scales = setup.validate()?;
        let laws = ContactLaws::of(setup, setup.dem.stiffness());
        let max_radius_m = max_sphere_radius_m(&setup.shapes);
        let pan = setup.pan_at_rest()?;
        if pan.mesh_wall().is_some_and(|mesh| !mesh.has_room()) {
            return Err(DemError::InvalidPanWalls {
                reason: format!(
                    "no tablet fits in the pan: no place inside its mesh is {:.2} mm clear of the walls (the largest sphere of the clump, with a margin); use a larger pan or smaller baffles",
                    1e3 * crate::mesh_wall::REACH_PER_RADIUS * max_radius_m
                ),
            });
        }
        Ok(Simulation {
            shapes: setup.shapes.clone(),
            tablets: Tablets::default(),
            spheres: Spheres::default(),
            neighbours: NeighbourList::new(skin_m(&setup.dem, &setup.shapes)),
            wall_history: Vec::new(),
            mesh_history: Vec::new(),
            internal_order: Vec::new(),
            pan,
            laws,
            dt_s: setup.dem.time_step(),
            gravity_m_s2: setup.gravity_m_s2,
            time_s: 0.0,
            rotation_start_s: None,
            rotation_start_step: None,
            step_count: 0,
            stage: Stage::Fill,
            pending: setup.tablet_shapes.clone(),
            rng: ChaCha8Rng::seed_from_u64(setup.seed),
            dem: setup.dem,
            time_scales,
            preparation: Preparation::default(),
            scratch: StepScratch::default(),
            stop: StopRequest::default(),
        })
    }

    /// Adds a tablet of shape `shape` whose MESH frame has pose `pose`, with
    /// centre-of-mass velocity and world angular velocity.
    pub fn add_tablet(&mut self, shape: u32, pose: Pose, velocity: DVec3, angular_velocity: DVec3) {
        let template = &self.shapes[shape as usize];
        let principal = Pose {
            position: pose.transform_point(template.centroid_mesh_m),
            orientation: (pose.orientation * template.principal_to_mesh).normalize(),
        };
        push_tablet(
            &mut self.tablets,
            &mut self.spheres,
            template,
            shape,
            principal,
            velocity,
            angular_velocity,
        );
        let added = template.sphere_radii.len();
        self.wall_history
            .extend(std::iter::repeat_n(WallHistory::default(), added));
        if self.pan.mesh.is_some() {
            self.mesh_history
                .extend(std::iter::repeat_n(MeshHistory::default(), added));
        }
    }

    /// The pose of tablet `t`'s MESH frame (what the coating uses).
    pub fn pose(&self, t: usize) -> Pose {
        let template = &self.shapes[self.tablets.shape[t] as usize];
        let orientation =
            (self.tablets.orientation[t] * template.principal_to_mesh.inverse()).normalize();
        Pose {
            position: self.tablets.position[t] - orientation * template.centroid_mesh_m,
            orientation,
        }
    }

    /// Poses of all tablets (mesh frames).
    pub fn poses(&self) -> Vec<Pose> {
        (0..self.tablets.len()).map(|t| self.pose(t)).collect()
    }

    /// Time since the start of rotation, s (`None` before it starts):
    /// steps since then times the time step, so frame times carry no
    /// accumulated rounding.
    pub fn rotation_time_s(&self) -> Option<f64> {
        self.rotation_start_step
            .map(|start| (self.step_count - start) as f64 * self.dt_s)
    }

    /// Starts the pan turning; the trajectory's time 0.
    pub fn start_rotation(&mut self) {
        self.pan.omega_rad_s = self.pan.target_omega_rad_s;
        self.rotation_start_s = Some(self.time_s);
        self.rotation_start_step = Some(self.step_count);
        self.stage = Stage::Rotate;
    }

    /// Steps per output interval (at least 1).
    pub fn steps_per_output(&self) -> u64 {
        ((self.dem.output_interval_s / self.dt_s).round() as u64).max(1)
    }

    /// Total kinetic energy, J.
    pub fn kinetic_energy(&self) -> f64 {
        (0..self.tablets.len())
            .map(|t| self.tablets.kinetic_energy(t))
            .sum()
    }

    /// Potential energy in gravity, `-sum m g . x`, J.
    pub fn potential_energy(&self) -> f64 {
        (0..self.tablets.len())
            .map(|t| -self.tablets.mass[t] * self.gravity_m_s2.dot(self.tablets.position[t]))
            .sum()
    }

    /// Elastic energy stored in the normal Hertz springs,
    /// `sum 8/15 E* sqrt(R*) delta^(5/2)` over sphere-sphere and
    /// sphere-wall contacts, J (the tangential springs are not counted).
    pub fn elastic_energy(&self) -> f64 {
        let s = &self.spheres;
        let hertz = |law: &PairLaw, r_eff: f64, overlap: f64| {
            crate::contact::hertz_elastic_energy(law.youngs_eff_pa, r_eff, overlap)
        };
        let mut energy = 0.0;
        for [i, j] in self.listed_pairs() {
            let (i, j) = (i as usize, j as usize);
            let overlap = s.radius[i] + s.radius[j] - (s.position[i] - s.position[j]).length();
            if overlap > 0.0 {
                let r_eff = crate::contact::effective_radius(s.radius[i], s.radius[j]);
                energy += hertz(&self.laws.tablet_tablet, r_eff, overlap);
            }
        }
        for k in 0..s.len() {
            for overlap in self.wall_overlaps(k) {
                energy += hertz(&self.laws.tablet_pan, s.radius[k], overlap);
            }
        }
        energy
    }

    /// The figures of the current state.
    pub fn diagnostics(&self) -> Diagnostics {
        let ContactStatistics {
            contacts,
            max_overlap_ratio,
            ..
        } = self.contact_statistics();
        Diagnostics {
            run_time_s: self.time_s,
            rotation_time_s: self.rotation_time_s(),
            stage: self.stage,
            tablets: self.tablets.len(),
            kinetic_energy_j: self.kinetic_energy(),
            contacts,
            max_overlap_ratio,
            steps: self.step_count,
        }
    }

    /// The contacts touching now (listed sphere pairs and sphere-wall) and
    /// the deepest of them, as overlap over the smaller radius.
    pub(crate) fn contact_statistics(&self) -> ContactStatistics {
        let s = &self.spheres;
        let mut found = ContactStatistics {
            contacts: 0,
            max_overlap_ratio: 0.0,
            deepest_tablet: None,
        };
        let mut add = |ratio: f64, sphere: usize| {
            found.contacts += 1;
            if ratio > found.max_overlap_ratio {
                found.max_overlap_ratio = ratio;
                found.deepest_tablet = Some(s.owner[sphere] as usize);
            }
        };
        for [i, j] in self.listed_pairs() {
            let (i, j) = (i as usize, j as usize);
            let overlap = s.radius[i] + s.radius[j] - (s.position[i] - s.position[j]).length();
            if overlap > 0.0 {
                add(overlap / s.radius[i].min(s.radius[j]), i);
            }
        }
        for k in 0..s.len() {
            for overlap in self.wall_overlaps(k) {
                add(overlap / s.radius[k], k);
            }
        }
        found
    }

    /// The overlaps of sphere `k`'s contacts with the walls now, m.
    fn wall_overlaps(&self, k: usize) -> Vec<f64> {
        let (centre, radius) = (self.spheres.position[k], self.spheres.radius[k]);
        if let Some(mesh) = self.pan.mesh_wall() {
            let (mut found, mut kept) = (Vec::new(), Vec::new());
            mesh.contacts_into(self.pan.to_pan_frame(centre), radius, &mut found, &mut kept);
            return kept.iter().map(|c| c.overlap_m).collect();
        }
        [Wall::Cylinder, Wall::LowEnd, Wall::HighEnd]
            .into_iter()
            .map(|wall| wall_overlap(&self.pan, wall, centre, radius).overlap_m)
            .filter(|&overlap| overlap > 0.0)
            .collect()
    }

    /// Whether every sphere is inside the pan (up to `tolerance_m`).
    pub fn all_inside(&self, tolerance_m: f64) -> bool {
        (0..self.spheres.len()).all(|k| {
            self.pan
                .contains(self.spheres.position[k], 0.0, -tolerance_m)
        })
    }

    /// Unit quaternion check helper for tests: largest `| |q| - 1 |`.
    pub fn max_quaternion_error(&self) -> f64 {
        self.tablets
            .orientation
            .iter()
            .map(|q: &DQuat| (q.length() - 1.0).abs())
            .fold(0.0, f64::max)
    }
}

/// Filling and settling (see [`crate::fill`]).
impl Simulation {
    /// A handle on the request that stops [`Simulation::fill`] or
    /// [`Simulation::settle`] at the next call of their observer (made by
    /// the observer itself, or from another thread).
    pub fn stop_request(&self) -> StopRequest {
        StopRequest(Arc::clone(&self.stop.0))
    }

    /// Inserts all pending tablets (see the module doc), calling
    /// `on_interval` every output interval of the deposition. A state saved
    /// at one of those calls continues the same filling when called again.
    pub fn fill(&mut self, on_interval: &mut dyn FnMut(&Simulation)) -> Result<(), DemError> {
        self.stage = Stage::Fill;
        let total = self.tablets.len() + self.pending.len();
        loop {
            if self.preparation.steps_left == 0 {
                let placed = self.insert_batch();
                self.prepare();
                if self.pending.is_empty() {
                    return Ok(());
                }
                let stalled = &mut self.preparation.stalled_batches;
                *stalled = if placed == 0 { *stalled + 1 } else { 0 };
                if *stalled >= fill::STALLED_BATCHES {
                    return Err(DemError::FillingStalled {
                        placed: self.tablets.len(),
                        count: total,
                    });
                }
                self.preparation.steps_left =
                    (self.dem.settle.batch_fall_time_s / self.dt_s).ceil() as u64;
            }
            self.run_preparation_steps(on_interval)?;
        }
    }

    /// Lets the bed come to rest (see the module doc), checking the
    /// criterion after every output interval (so at least one interval
    /// runs); returns whether it was met. A state saved at one of the calls
    /// of `on_interval` continues the same settling when called again.
    /// Fails when a guard finds the bed blown up ([`crate::guard`]).
    pub fn settle(&mut self, on_interval: &mut dyn FnMut(&Simulation)) -> Result<bool, DemError> {
        if self.stage != Stage::Settle {
            self.stage = Stage::Settle;
            self.preparation.settle_intervals = 0;
            self.preparation.steps_left = 0;
        }
        let max_intervals = (self.dem.settle.max_time_s / self.dem.output_interval_s).ceil() as u64;
        loop {
            if self.preparation.steps_left == 0 {
                let begun = self.preparation.settle_intervals;
                if begun > 0 && self.is_settled() {
                    return Ok(true);
                }
                if begun >= max_intervals {
                    return Ok(self.is_settled());
                }
                self.preparation.settle_intervals += 1;
                self.preparation.steps_left = self.steps_per_output();
            }
            self.run_preparation_steps(on_interval)?;
        }
    }

    /// Runs the `preparation.steps_left` steps, counting them down, with a
    /// check of the guards and a call of `on_interval` whenever the step
    /// count is a multiple of the output interval.
    fn run_preparation_steps(
        &mut self,
        on_interval: &mut dyn FnMut(&Simulation),
    ) -> Result<(), DemError> {
        while self.preparation.steps_left > 0 {
            let (run, at_output) = self.run_to_next_output(self.preparation.steps_left);
            self.preparation.steps_left -= run;
            if at_output {
                self.check_guards(None).map_err(|v| self.blowup(v))?;
                on_interval(self);
                if self.stop.take() {
                    return Err(DemError::Stopped {
                        time_s: self.time_s,
                    });
                }
            }
        }
        Ok(())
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
        let mut left = steps;
        while left > 0 {
            let (run, at_output) = self.run_to_next_output(left);
            left -= run;
            if at_output {
                on_interval(self);
            }
        }
    }

    /// Runs up to the next output boundary or `at_most` steps, whichever
    /// comes first; returns the steps run and whether the step count is now
    /// at an output boundary.
    fn run_to_next_output(&mut self, at_most: u64) -> (u64, bool) {
        let per_interval = self.steps_per_output();
        let to_output = per_interval - self.step_count % per_interval;
        let run = to_output.min(at_most);
        self.run_steps(run);
        (run, self.step_count % per_interval == 0)
    }

    /// Inserts pending tablets until [`fill::FAILURES_PER_BATCH`] attempts
    /// in a row fail; returns how many were placed.
    fn insert_batch(&mut self) -> usize {
        let mut placed = 0;
        let mut failures = 0;
        while let Some(&shape) = self.pending.first() {
            if failures >= fill::FAILURES_PER_BATCH {
                break;
            }
            let pose = fill::random_pose(&self.pan, &mut self.rng);
            let bed = fill::Bed {
                pan: &self.pan,
                shapes: &self.shapes,
                tablets: &self.tablets,
                spheres: &self.spheres,
            };
            if bed.fits(shape, &pose) {
                self.pending.remove(0);
                let pose = fill::mesh_pose(&self.shapes[shape as usize], pose);
                self.add_tablet(shape, pose, DVec3::ZERO, DVec3::ZERO);
                placed += 1;
                failures = 0;
            } else {
                failures += 1;
            }
        }
        placed
    }
}
