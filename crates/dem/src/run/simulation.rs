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
use crate::error::DemError;
use crate::law::contact::PairLaw;
use crate::law::material::{ContactLaws, Material};
use crate::law::timestep::TimeScales;
use crate::neighbours::NeighbourList;
use crate::run::fill;
use crate::state::{max_sphere_radius_m, push_tablet, ShapeTemplate, Spheres, Tablets};
use crate::step::bed::{BedState, Model};
use crate::step::forces::{MeshHistory, WallHistory};
use crate::step::scratch::StepScratch;
use crate::step::Stepper;
use crate::validate;
use crate::walls::mesh_wall::SharedMeshWall;
use crate::walls::pan::{wall_overlap, Pan, PanWalls, Wall};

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
    /// built once ([`crate::walls::pan::pan_mesh`]).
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

    /// The contact laws with both Young's moduli times `stiffness_scale`.
    pub fn contact_laws(&self, stiffness_scale: f64) -> ContactLaws {
        let (tablet, pan) = self.materials.scaled(stiffness_scale);
        ContactLaws::mixed(
            &tablet,
            &pan,
            &self.materials.tablet_tablet,
            &self.materials.tablet_pan,
            self.dem.tangential_cap,
        )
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

/// The whole engine: the bed, the model the set-up fixed and the drivers'
/// progress, kept apart as rapier keeps its sets apart from its pipeline,
/// beside the scratch buffers of a step. Serialisable for checkpoints (an
/// object of the three parts; the scratch buffers are rebuilt on the next
/// step).
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Simulation {
    /// The bed as the last step left it.
    pub bed: BedState,
    /// What the set-up fixed for the whole run.
    pub model: Model,
    /// How far the run's drivers (filling, settling, rotating) have gone.
    pub drivers: DriverState,
    /// Scratch buffers of the force pass (rebuilt on the next step).
    #[serde(skip)]
    pub(crate) scratch: StepScratch,
    /// Set by an observer of filling or settling to stop them (see
    /// [`Simulation::stop_request`]).
    #[serde(skip)]
    stop: StopRequest,
}

/// How far the drivers have taken the run: the stage, when rotation
/// started, and what filling and settling still have to do.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct DriverState {
    /// The stage.
    pub stage: Stage,
    /// Run time at which rotation started, s.
    pub rotation_start_s: Option<f64>,
    /// Step count at which rotation started.
    pub rotation_start_step: Option<u64>,
    /// Shapes of the tablets still to insert.
    pub pending: Vec<u32>,
    /// The filling's random generator.
    pub rng: ChaCha8Rng,
    /// How far filling and settling have gone, so that a state saved in the
    /// middle of either continues exactly where it stopped.
    #[serde(default)]
    pub fill_progress: FillProgress,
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
pub struct FillProgress {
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
    /// The bed, the model and the scratch buffers lent to a run of steps.
    pub(crate) fn stepper(&mut self) -> Stepper<'_> {
        Stepper {
            bed: &mut self.bed,
            model: &self.model,
            scratch: &mut self.scratch,
        }
    }

    /// One velocity-Verlet step of `dt_s`.
    pub fn step(&mut self) {
        self.stepper().run_steps(1);
    }

    /// Runs `steps` velocity-Verlet steps (see [`crate::step`]).
    pub fn run_steps(&mut self, steps: u64) {
        self.stepper().run_steps(steps);
    }

    /// Brings the sphere centres, neighbour lists and forces up to date
    /// after tablets were added or the state was changed from outside.
    pub fn refresh(&mut self) {
        self.stepper().refresh();
    }

    /// The listed sphere pairs `[i, j]`, `i < j`, in public sphere indices
    /// ([`BedState::listed_pairs`]).
    pub fn listed_pairs(&self) -> Vec<[u32; 2]> {
        self.bed.listed_pairs()
    }

    /// The spheres listed as wall candidates, public indices, ascending.
    pub fn listed_wall_spheres(&self) -> Vec<u32> {
        self.bed.listed_wall_spheres()
    }
}

impl Simulation {
    /// Validates `setup` and makes an empty pan (tablets come with
    /// [`Simulation::fill`] or [`Simulation::add_tablet`]).
    pub fn new(setup: &SimulationSetup) -> Result<Self, DemError> {
        let time_scales = setup.validate()?;
        let laws = setup.contact_laws(setup.dem.stiffness());
        let max_radius_m = max_sphere_radius_m(&setup.shapes);
        let pan = setup.pan_at_rest()?;
        if pan.mesh_wall().is_some_and(|mesh| !mesh.has_room()) {
            return Err(DemError::InvalidPanWalls {
                reason: format!(
                    "no tablet fits in the pan: no place inside its mesh is {:.2} mm clear of the walls (the largest sphere of the clump, with a margin); use a larger pan or smaller baffles",
                    1e3 * crate::walls::mesh_wall::REACH_PER_RADIUS * max_radius_m
                ),
            });
        }
        Ok(Simulation {
            bed: BedState {
                tablets: Tablets::default(),
                spheres: Spheres::default(),
                neighbours: NeighbourList::new(skin_m(&setup.dem, &setup.shapes)),
                internal_order: Vec::new(),
                wall_history: Vec::new(),
                mesh_history: Vec::new(),
                pan,
                time_s: 0.0,
                step_count: 0,
            },
            model: Model {
                shapes: setup.shapes.clone(),
                laws,
                dt_s: setup.dem.time_step(),
                gravity_m_s2: setup.gravity_m_s2,
                dem: setup.dem,
                time_scales,
            },
            drivers: DriverState {
                stage: Stage::Fill,
                rotation_start_s: None,
                rotation_start_step: None,
                pending: setup.tablet_shapes.clone(),
                rng: ChaCha8Rng::seed_from_u64(setup.seed),
                fill_progress: FillProgress::default(),
            },
            scratch: StepScratch::default(),
            stop: StopRequest::default(),
        })
    }

    /// Adds a tablet of shape `shape` whose MESH frame has pose `pose`, with
    /// centre-of-mass velocity and world angular velocity.
    pub fn add_tablet(&mut self, shape: u32, pose: Pose, velocity: DVec3, angular_velocity: DVec3) {
        let template = &self.model.shapes[shape as usize];
        let principal = Pose {
            position: pose.transform_point(template.centroid_mesh_m),
            orientation: (pose.orientation * template.principal_to_mesh).normalize(),
        };
        push_tablet(
            &mut self.bed.tablets,
            &mut self.bed.spheres,
            template,
            shape,
            principal,
            velocity,
            angular_velocity,
        );
        let added = template.sphere_radii.len();
        self.bed
            .wall_history
            .extend(std::iter::repeat_n(WallHistory::default(), added));
        if self.bed.pan.mesh.is_some() {
            self.bed
                .mesh_history
                .extend(std::iter::repeat_n(MeshHistory::default(), added));
        }
    }

    /// The pose of tablet `t`'s MESH frame (what the coating uses).
    pub fn pose(&self, t: usize) -> Pose {
        let template = &self.model.shapes[self.bed.tablets.shape[t] as usize];
        let orientation =
            (self.bed.tablets.orientation[t] * template.principal_to_mesh.inverse()).normalize();
        Pose {
            position: self.bed.tablets.position[t] - orientation * template.centroid_mesh_m,
            orientation,
        }
    }

    /// Poses of all tablets (mesh frames).
    pub fn poses(&self) -> Vec<Pose> {
        (0..self.bed.tablets.len()).map(|t| self.pose(t)).collect()
    }

    /// Time since the start of rotation, s (`None` before it starts):
    /// steps since then times the time step, so frame times carry no
    /// accumulated rounding.
    pub fn rotation_time_s(&self) -> Option<f64> {
        self.drivers
            .rotation_start_step
            .map(|start| (self.bed.step_count - start) as f64 * self.model.dt_s)
    }

    /// Starts the pan turning; the trajectory's time 0.
    pub fn start_rotation(&mut self) {
        self.bed.pan.omega_rad_s = self.bed.pan.target_omega_rad_s;
        self.drivers.rotation_start_s = Some(self.bed.time_s);
        self.drivers.rotation_start_step = Some(self.bed.step_count);
        self.drivers.stage = Stage::Rotate;
    }

    /// Steps per output interval (at least 1).
    pub fn steps_per_output(&self) -> u64 {
        ((self.model.dem.output_interval_s / self.model.dt_s).round() as u64).max(1)
    }

    /// Total kinetic energy, J.
    pub fn kinetic_energy(&self) -> f64 {
        (0..self.bed.tablets.len())
            .map(|t| self.bed.tablets.kinetic_energy(t))
            .sum()
    }

    /// Potential energy in gravity, `-sum m g . x`, J.
    pub fn potential_energy(&self) -> f64 {
        (0..self.bed.tablets.len())
            .map(|t| {
                -self.bed.tablets.mass[t]
                    * self.model.gravity_m_s2.dot(self.bed.tablets.position[t])
            })
            .sum()
    }

    /// Elastic energy stored in the normal Hertz springs,
    /// `sum 8/15 E* sqrt(R*) delta^(5/2)` over sphere-sphere and
    /// sphere-wall contacts, J (the tangential springs are not counted).
    pub fn elastic_energy(&self) -> f64 {
        let s = &self.bed.spheres;
        let hertz = |law: &PairLaw, r_eff: f64, overlap: f64| {
            crate::law::contact::hertz_elastic_energy(law.youngs_eff_pa, r_eff, overlap)
        };
        let mut energy = 0.0;
        for (i, j, overlap) in self.touching_pairs() {
            let r_eff = crate::law::contact::effective_radius(s.radius[i], s.radius[j]);
            energy += hertz(&self.model.laws.tablet_tablet, r_eff, overlap);
        }
        for k in 0..s.len() {
            for overlap in self.wall_overlaps(k) {
                energy += hertz(&self.model.laws.tablet_pan, s.radius[k], overlap);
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
            run_time_s: self.bed.time_s,
            rotation_time_s: self.rotation_time_s(),
            stage: self.drivers.stage,
            tablets: self.bed.tablets.len(),
            kinetic_energy_j: self.kinetic_energy(),
            contacts,
            max_overlap_ratio,
            steps: self.bed.step_count,
        }
    }

    /// The contacts touching now (listed sphere pairs and sphere-wall) and
    /// the deepest of them, as overlap over the smaller radius.
    pub(crate) fn contact_statistics(&self) -> ContactStatistics {
        let s = &self.bed.spheres;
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
        for (i, j, overlap) in self.touching_pairs() {
            add(overlap / s.radius[i].min(s.radius[j]), i);
        }
        for k in 0..s.len() {
            for overlap in self.wall_overlaps(k) {
                add(overlap / s.radius[k], k);
            }
        }
        found
    }

    /// The listed sphere pairs that overlap now, `(i, j, overlap_m)` in
    /// public sphere indices, `i < j`.
    fn touching_pairs(&self) -> Vec<(usize, usize, f64)> {
        let spheres = &self.bed.spheres;
        self.listed_pairs()
            .into_iter()
            .map(|[i, j]| (i as usize, j as usize))
            .map(|(i, j)| (i, j, spheres.overlap_m(i, j)))
            .filter(|&(_, _, overlap_m)| overlap_m > 0.0)
            .collect()
    }

    /// The overlaps of sphere `k`'s contacts with the walls now, m.
    fn wall_overlaps(&self, k: usize) -> Vec<f64> {
        let (centre, radius) = (self.bed.spheres.position[k], self.bed.spheres.radius[k]);
        if let Some(mesh) = self.bed.pan.mesh_wall() {
            let (mut found, mut kept) = (Vec::new(), Vec::new());
            mesh.contacts_into(
                self.bed.pan.to_pan_frame(centre),
                radius,
                &mut found,
                &mut kept,
            );
            return kept.iter().map(|c| c.overlap_m).collect();
        }
        [Wall::Cylinder, Wall::LowEnd, Wall::HighEnd]
            .into_iter()
            .map(|wall| wall_overlap(&self.bed.pan, wall, centre, radius).overlap_m)
            .filter(|&overlap| overlap > 0.0)
            .collect()
    }

    /// Whether every sphere is inside the pan (up to `tolerance_m`).
    pub fn all_inside(&self, tolerance_m: f64) -> bool {
        (0..self.bed.spheres.len()).all(|k| {
            self.bed
                .pan
                .contains(self.bed.spheres.position[k], 0.0, -tolerance_m)
        })
    }

    /// Unit quaternion check helper for tests: largest `| |q| - 1 |`.
    pub fn max_quaternion_error(&self) -> f64 {
        self.bed
            .tablets
            .orientation
            .iter()
            .map(|q: &DQuat| (q.length() - 1.0).abs())
            .fold(0.0, f64::max)
    }
}

/// Filling and settling (the placement rules are in `run/fill.rs`).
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
        self.drivers.stage = Stage::Fill;
        let total = self.bed.tablets.len() + self.drivers.pending.len();
        loop {
            if self.drivers.fill_progress.steps_left == 0 {
                let placed = self.insert_batch();
                self.refresh();
                if self.drivers.pending.is_empty() {
                    return Ok(());
                }
                let stalled = &mut self.drivers.fill_progress.stalled_batches;
                *stalled = if placed == 0 { *stalled + 1 } else { 0 };
                if *stalled >= fill::STALLED_BATCHES {
                    return Err(DemError::FillingStalled {
                        placed: self.bed.tablets.len(),
                        count: total,
                    });
                }
                self.drivers.fill_progress.steps_left =
                    (self.model.dem.settle.batch_fall_time_s / self.model.dt_s).ceil() as u64;
            }
            self.run_preparation_steps(on_interval)?;
        }
    }

    /// Lets the bed come to rest (see the module doc), checking the
    /// criterion after every output interval (so at least one interval
    /// runs); returns whether it was met. A state saved at one of the calls
    /// of `on_interval` continues the same settling when called again.
    /// Fails when a guard finds the bed blown up ([`crate::run::guard`]).
    pub fn settle(&mut self, on_interval: &mut dyn FnMut(&Simulation)) -> Result<bool, DemError> {
        if self.drivers.stage != Stage::Settle {
            self.drivers.stage = Stage::Settle;
            self.drivers.fill_progress.settle_intervals = 0;
            self.drivers.fill_progress.steps_left = 0;
        }
        let max_intervals =
            (self.model.dem.settle.max_time_s / self.model.dem.output_interval_s).ceil() as u64;
        loop {
            if self.drivers.fill_progress.steps_left == 0 {
                let begun = self.drivers.fill_progress.settle_intervals;
                if begun > 0 && self.is_settled() {
                    return Ok(true);
                }
                if begun >= max_intervals {
                    return Ok(self.is_settled());
                }
                self.drivers.fill_progress.settle_intervals += 1;
                self.drivers.fill_progress.steps_left = self.steps_per_output();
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
        while self.drivers.fill_progress.steps_left > 0 {
            let (run, at_output) = self.run_to_next_output(self.drivers.fill_progress.steps_left);
            self.drivers.fill_progress.steps_left -= run;
            if at_output {
                self.check_guards(None).map_err(|v| self.blowup(v))?;
                on_interval(self);
                if self.stop.take() {
                    return Err(DemError::Stopped {
                        time_s: self.bed.time_s,
                    });
                }
            }
        }
        Ok(())
    }

    /// Whether the mean kinetic energy per tablet is below the criterion.
    pub fn is_settled(&self) -> bool {
        let n = self.bed.tablets.len().max(1) as f64;
        let mean_mass = self.bed.tablets.mass.iter().sum::<f64>() / n;
        let limit = 0.5 * mean_mass * self.model.dem.settle.speed_m_s.powi(2);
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
        let to_output = per_interval - self.bed.step_count % per_interval;
        let run = to_output.min(at_most);
        self.run_steps(run);
        (run, self.bed.step_count % per_interval == 0)
    }

    /// Inserts pending tablets until [`fill::FAILURES_PER_BATCH`] attempts
    /// in a row fail; returns how many were placed.
    fn insert_batch(&mut self) -> usize {
        let mut placed = 0;
        let mut failures = 0;
        while let Some(&shape) = self.drivers.pending.first() {
            if failures >= fill::FAILURES_PER_BATCH {
                break;
            }
            let pose = fill::random_pose(&self.bed.pan, &mut self.drivers.rng);
            let bed = fill::Bed {
                pan: &self.bed.pan,
                shapes: &self.model.shapes,
                tablets: &self.bed.tablets,
                spheres: &self.bed.spheres,
            };
            if bed.fits(shape, &pose) {
                self.drivers.pending.remove(0);
                let pose = fill::mesh_pose(&self.model.shapes[shape as usize], pose);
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
