//! The time step: velocity Verlet with the free-rotor splitting of
//! [`rigid`], run as two parallel passes per step.
//!
//! 1. The tablet pass, per tablet: the loads of the last force pass summed
//!    in a fixed order (its tablet pairs by partner, then its spheres' wall
//!    contacts in sphere order, then nothing else), the second half kick of
//!    the previous step, the first half kick of this one (`v += F/m dt/2`,
//!    `L += T dt/2`, applied twice as two separate updates, so the result is
//!    the same as two separate passes), the drift (centre of mass, free
//!    rotor, angular velocity), the tablet's sphere centres, and whether one
//!    of them has moved more than half the Verlet skin since the last build.
//! 2. The force pass: every listed sphere pair and every sphere within the
//!    skin of a wall at the last build, each updating its own history; the
//!    contacts of a tablet pair are summed, in pair order, into one record
//!    for the pair, and each wall candidate writes its own.
//!
//! Between them, the neighbour list is rebuilt when the tablet pass asked for
//! it. The steps keep the tablets in the internal order of [`crate::neighbours::order`]
//! (renewed on a schedule of step counts) and put them back in the public
//! order when a run of steps ends. A run of steps ends with a last sum of
//! loads and second half kick, so the state between calls is the full
//! step's. Every sum is taken in an order that does not depend on how the
//! work was split, so the results are the same for any number of threads.

pub mod bed;
pub mod forces;
mod inner;
mod order;
pub(crate) mod scratch;

use glam::{DMat3, DQuat, DVec3};
use rayon::prelude::*;

use crate::law::contact::PairLaw;
use crate::law::rigid;
use crate::neighbours::ContactHistory;
use crate::neighbours::NeighbourList;
use crate::state::{Spheres, Tablets};
use crate::step::bed::{BedState, Model};
use crate::step::forces::{
    mesh_wall_contact, pair_distance_sq, pair_touches, touching_pair_contact, wall_contact,
    MeshScratch, MeshWallStep, PairOutput, WallOutput,
};
use crate::step::inner::{
    may_have_reached, within_inner_skin, InnerBed, InnerStep, Motion, Pose, WallPoses, WallSort,
};
use crate::step::scratch::{StepScratch, PAIRS_PER_CHUNK};
use crate::walls::pan::Turn;

/// Tablets per work item of the tablet pass.
const TABLETS_PER_CHUNK: usize = 32;

/// The sign of a pair's force on the tablet of its sphere `i` and `j`.
const SIDE_SIGN: [f64; 2] = [1.0, -1.0];

/// Tablets whose free-rotor steps run side by side.
const ROTOR_LANES: usize = 4;

/// Spheres per work item of the wall kernel.
const SPHERES_PER_CHUNK: usize = 512;

/// Touching pairs whose contacts are computed side by side.
const CONTACTS_PER_ROUND: usize = 4;

/// Where the first half kick of a step takes its loads from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Loads {
    /// `tablets.force` and `tablets.torque` as stored (first step of a run).
    Stored,
    /// Summed from the last force pass; the previous step's second half
    /// kick comes first.
    Fresh,
}

/// The centre of a sphere at `offset` (principal frame) in a tablet at
/// `position` turned by `rotation`.
fn sphere_centre(position: DVec3, rotation: &DMat3, offset: DVec3) -> DVec3 {
    position + *rotation * offset
}

/// The bed, its model and the step's scratch buffers, borrowed together
/// for a run of steps (the simulation lends them, [`crate::run::simulation`]).
pub(crate) struct Stepper<'a> {
    /// The bed the steps advance.
    pub bed: &'a mut BedState,
    /// What the set-up fixed.
    pub model: &'a Model,
    /// The records one force pass leaves for the next tablet pass.
    pub scratch: &'a mut StepScratch,
}

impl Stepper<'_> {
    /// Runs `steps` velocity-Verlet steps (see the module's documentation).
    pub(crate) fn run_steps(&mut self, steps: u64) {
        if steps == 0 {
            return;
        }
        self.enter_internal_order();
        // Inside one scope the passes run on the pool's own threads, instead
        // of each pass being handed over to the pool from outside.
        rayon::scope(|_| {
            let mut loads = Loads::Stored;
            for _ in 0..steps {
                if self.renumber_due() {
                    if loads == Loads::Fresh {
                        self.sum_loads_and_kick(Some(0.5 * self.model.dt_s));
                    }
                    self.renumber();
                    loads = Loads::Stored;
                }
                let moved = self.tablet_pass(loads);
                self.bed.pan.angle_rad += self.bed.pan.omega_rad_s * self.model.dt_s;
                let list = &self.bed.neighbours;
                if moved
                    || !list.is_current(&self.bed.spheres, self.bed.tablets.len())
                    || list.pan_turned_too_far(self.bed.pan.angle_rad)
                {
                    self.rebuild_neighbours();
                }
                self.contact_forces();
                self.bed.time_s += self.model.dt_s;
                self.bed.step_count += 1;
                loads = Loads::Fresh;
            }
            self.sum_loads_and_kick(Some(0.5 * self.model.dt_s));
        });
        self.leave_internal_order();
    }

    /// Rebuilds the pair list and the wall candidates from the current
    /// sphere centres; a sphere that is no wall candidate is clear of every
    /// wall by more than the skin, so its wall histories are reset here
    /// (the kernel would reset them on its next look).
    pub(crate) fn rebuild_neighbours(&mut self) {
        self.bed.neighbours.rebuild(
            &self.bed.spheres,
            &self.bed.tablets.first_sphere,
            &self.bed.pan,
        );
        self.scratch
            .reset_pairs(&self.bed.neighbours, &self.bed.spheres);
        self.scratch.inner.mark_stale();
        let candidates = &self.bed.neighbours.wall_spheres;
        forget_unlisted(&mut self.bed.wall_history, candidates);
        forget_unlisted(&mut self.bed.mesh_history, candidates);
    }

    /// The tablet pass (module doc, 1.); returns whether the pair list must
    /// be rebuilt.
    fn tablet_pass(&mut self, loads: Loads) -> bool {
        let tablet_count = self.bed.tablets.len();
        let StepScratch {
            tablet_pairs,
            walls,
            inner,
            ..
        } = &mut *self.scratch;
        let view = inner.tablet_pass_view(tablet_count);
        let sums = (loads == Loads::Fresh).then_some(LoadSums {
            tablet_pairs,
            walls,
            list: &self.bed.neighbours,
            gravity: self.model.gravity_m_s2,
        });
        // The pan's turn at this step's force pass.
        let pan = &self.bed.pan;
        let wall_turn = Turn::at(pan.angle_rad + pan.omega_rad_s * self.model.dt_s);
        let Spheres {
            position: sphere_position,
            body_offset,
            ..
        } = &mut self.bed.spheres;
        let reference = &self.bed.neighbours.reference;
        let Tablets {
            position,
            velocity,
            orientation,
            angular_momentum,
            angular_velocity,
            mass,
            principal_moments,
            first_sphere,
            force,
            torque,
            ..
        } = &mut self.bed.tablets;
        let pass = TabletPass {
            sums,
            half_dt_s: 0.5 * self.model.dt_s,
            dt_s: self.model.dt_s,
            mass,
            moments: principal_moments,
            first_sphere,
            offsets: body_offset,
            reference: (reference.len() == sphere_position.len()).then_some(reference.as_slice()),
            rebuild_limit_sq: self.bed.neighbours.rebuild_limit_sq(),
            poses: view.poses,
            wall_turn,
        };
        let state = TabletState {
            position,
            velocity,
            orientation,
            momentum: angular_momentum,
            angular_velocity,
            force,
            torque,
        };
        let chunks = TabletChunk::split(state, first_sphere, sphere_position, view.walls);
        let (moved, motion) = chunks
            .into_par_iter()
            .map(|chunk| chunk.advance(&pass))
            .reduce(
                || (false, Motion::default()),
                |a, b| (a.0 | b.0, a.1.max(b.1)),
            );
        self.scratch.inner.note_motion(motion);
        moved
    }

    /// Brings the sphere centres, neighbour lists and forces up to date
    /// after tablets were added or the state was changed from outside.
    pub(crate) fn refresh(&mut self) {
        self.enter_internal_order();
        self.update_angular_velocities();
        self.place_spheres();
        self.rebuild_neighbours();
        self.contact_forces();
        self.sum_loads_and_kick(None);
        self.leave_internal_order();
    }

    /// Sets every angular velocity from the momentum and orientation.
    pub(crate) fn update_angular_velocities(&mut self) {
        let t = &mut self.bed.tablets;
        t.angular_velocity
            .par_iter_mut()
            .zip(
                t.orientation
                    .par_iter()
                    .zip(&t.angular_momentum)
                    .zip(&t.principal_moments),
            )
            .with_min_len(256)
            .for_each(|(w, ((q, l), moments))| *w = rigid::angular_velocity(*q, *l, *moments));
    }

    /// Sphere centres from their tablets' poses.
    pub(crate) fn place_spheres(&mut self) {
        let t = &self.bed.tablets;
        let s = &mut self.bed.spheres;
        s.position
            .par_iter_mut()
            .zip(s.owner.par_iter().zip(&s.body_offset))
            .with_min_len(512)
            .for_each(|(x, (owner, offset))| {
                let k = *owner as usize;
                let rotation = DMat3::from_quat(t.orientation[k]);
                *x = sphere_centre(t.position[k], &rotation, *offset);
            });
    }

    /// Pair and wall contact forces, side by side (the force pass).
    pub(crate) fn contact_forces(&mut self) {
        if self.scratch.touching.len() != self.bed.neighbours.pairs.len()
            || self.scratch.tablet_pairs.len() != self.bed.neighbours.tablet_pairs.len()
        {
            // A state read back: its records are not serialised.
            self.scratch
                .reset_pairs(&self.bed.neighbours, &self.bed.spheres);
            self.scratch.inner.mark_stale();
        }
        let inner = &mut self.scratch.inner;
        inner.set_skin(self.model.dem.inner_skin_share() * self.bed.neighbours.skin_m);
        let inner_bed = || InnerBed {
            tablets: &self.bed.tablets,
            spheres: &self.bed.spheres,
            pan: &self.bed.pan,
            pairs: (
                self.bed.neighbours.pairs.len(),
                self.scratch.chunk_start.len().saturating_sub(1),
            ),
            walls: self.bed.neighbours.wall_spheres.len(),
        };
        let (inner_step, wall_sort) = (inner.step(inner_bed()), inner.wall_sort(inner_bed()));
        let (spheres, tablets, pan) = (&self.bed.spheres, &self.bed.tablets, &self.bed.pan);
        let (laws, dt_s) = (&self.model.laws, self.model.dt_s);
        let NeighbourList {
            pairs,
            history,
            tablet_pair_start,
            wall_spheres,
            ..
        } = &mut self.bed.neighbours;
        let StepScratch {
            tablet_pairs: records,
            touching,
            reach_sq,
            tablet_pair_of,
            chunk_start,
            walls: wall_records,
            nearby,
            inner,
        } = &mut self.scratch;
        let (wall_history, mesh_history) = (&mut self.bed.wall_history, &mut self.bed.mesh_history);
        let bodies = Bodies { spheres, tablets };
        rayon::join(
            || {
                let list = PairList {
                    pairs,
                    reach_sq,
                    tablet_pair_start,
                    tablet_pair_of,
                    chunk_start,
                };
                let out = PairRecords {
                    history,
                    touching,
                    records,
                    inner: (inner_step, &mut inner.pairs, &mut inner.counts),
                };
                pair_forces(list, out, bodies, &laws.tablet_tablet, dt_s);
            },
            || {
                let law = &laws.tablet_pan;
                let (position, radius) = (&spheres.position, &spheres.radius);
                let sorting = WallSorting {
                    sort: wall_sort,
                    tablet_sorted: &inner.tablets_sorted,
                    inner: &mut inner.wall_inner,
                    owner: &spheres.owner,
                };
                if let Some(mesh) = pan.mesh_wall() {
                    nearby.prepare(mesh, mesh_history.len());
                    let walls = WallCandidates {
                        spheres: wall_spheres,
                        history: mesh_history,
                        kept: &mut nearby.lists,
                        records: wall_records,
                    };
                    let wall = MeshWallStep {
                        pan,
                        mesh,
                        turn: pan.turn(),
                        law,
                        dt_s,
                    };
                    let near = |s: usize, skin_m: f64| {
                        let local = wall.turn.to_pan_frame(position[s]);
                        mesh.may_come_within(local, radius[s] + skin_m)
                    };
                    wall_forces(
                        walls,
                        (sorting, near),
                        |s, history, scratch: &mut MeshScratch| {
                            let bodies = (bodies.spheres, bodies.tablets);
                            mesh_wall_contact(s, history, bodies, &wall, scratch)
                        },
                    );
                } else {
                    let mut nothing_kept = vec![(); wall_history.len()];
                    let walls = WallCandidates {
                        spheres: wall_spheres,
                        history: wall_history,
                        kept: &mut nothing_kept,
                        records: wall_records,
                    };
                    let near =
                        |s: usize, skin_m: f64| pan.wall_gap_m(position[s], radius[s]) < skin_m;
                    wall_forces(walls, (sorting, near), |s, (history, ()), _: &mut ()| {
                        let (spheres, tablets) = (bodies.spheres, bodies.tablets);
                        wall_contact(s, history, spheres, tablets, pan, law, dt_s)
                    });
                }
            },
        );
    }

    /// Sums the loads of the last force pass per tablet (see [`LoadSums`]);
    /// then, with `kick = Some(h)`, the second half kick `v += F/m h`,
    /// `L += T h` and the new angular velocity.
    pub(crate) fn sum_loads_and_kick(&mut self, kick: Option<f64>) {
        let t = &mut self.bed.tablets;
        let sums = LoadSums {
            tablet_pairs: &self.scratch.tablet_pairs,
            walls: &self.scratch.walls,
            list: &self.bed.neighbours,
            gravity: self.model.gravity_m_s2,
        };
        let state = t
            .force
            .par_iter_mut()
            .zip(t.torque.par_iter_mut())
            .zip(t.velocity.par_iter_mut())
            .zip(t.angular_momentum.par_iter_mut())
            .zip(t.angular_velocity.par_iter_mut());
        let fixed = t
            .mass
            .par_iter()
            .zip(&t.orientation)
            .zip(&t.principal_moments);
        state.zip(fixed).enumerate().with_min_len(128).for_each(
            |(k, (((((force, torque), v), l), w), ((m, q), moments)))| {
                let (f, tq) = sums.of_tablet(k, *m);
                *force = f;
                *torque = tq;
                if let Some(h) = kick {
                    half_kick(v, l, (f, tq), *m, h);
                    *w = rigid::angular_velocity(*q, *l, *moments);
                }
            },
        );
    }
}

/// Half a kick of the velocity-Verlet step: `v += F/m h` and `L += T h`
/// with `h = dt/2`, for a tablet's velocity `v` and world-frame angular
/// momentum `L` under its loads `(F, T)`.
#[inline(always)]
fn half_kick(v: &mut DVec3, l: &mut DVec3, (force, torque): (DVec3, DVec3), mass: f64, h: f64) {
    *v += force * (h / mass);
    *l += torque * h;
}

/// What the tablet pass reads.
struct TabletPass<'a> {
    /// The loads to sum (`None`: the stored ones).
    sums: Option<LoadSums<'a>>,
    half_dt_s: f64,
    dt_s: f64,
    mass: &'a [f64],
    moments: &'a [DVec3],
    first_sphere: &'a [u32],
    offsets: &'a [DVec3],
    /// Sphere centres at the last build (`None` when the sphere count has
    /// changed since, so that a rebuild is due anyway).
    reference: Option<&'a [DVec3]>,
    rebuild_limit_sq: f64,
    /// The tablets' poses when the inner list was made (`None`: not
    /// made).
    poses: Option<&'a [Pose]>,
    /// The pan's turn at this step's force pass.
    wall_turn: Turn,
}

/// A run of consecutive tablets and their spheres: the state the tablet
/// pass changes.
struct TabletChunk<'a> {
    first_tablet: usize,
    first_sphere: usize,
    state: TabletState<'a>,
    spheres: &'a mut [DVec3],
    /// The chunk's part of the poses at the last sorting of the wall
    /// candidates ([`inner`]), when they are sorted tablet by tablet.
    walls: Option<WallPoses<'a>>,
}

/// The tablet state the tablet pass changes, of all tablets or of a run.
struct TabletState<'a> {
    position: &'a mut [DVec3],
    velocity: &'a mut [DVec3],
    orientation: &'a mut [DQuat],
    momentum: &'a mut [DVec3],
    angular_velocity: &'a mut [DVec3],
    force: &'a mut [DVec3],
    torque: &'a mut [DVec3],
}

impl<'a> TabletChunk<'a> {
    /// The tablets in runs of [`TABLETS_PER_CHUNK`], each with its spheres
    /// (`first_sphere` as in [`Tablets`]).
    fn split(
        state: TabletState<'a>,
        first_sphere: &[u32],
        mut spheres: &'a mut [DVec3],
        mut walls: Option<WallPoses<'a>>,
    ) -> Vec<Self> {
        let size = TABLETS_PER_CHUNK;
        let mut chunks = Vec::with_capacity(state.position.len().div_ceil(size));
        let mut taken = 0;
        let runs = state
            .position
            .chunks_mut(size)
            .zip(state.velocity.chunks_mut(size))
            .zip(state.orientation.chunks_mut(size))
            .zip(state.momentum.chunks_mut(size))
            .zip(state.angular_velocity.chunks_mut(size))
            .zip(
                state
                    .force
                    .chunks_mut(size)
                    .zip(state.torque.chunks_mut(size)),
            );
        for (c, (((((x, v), q), l), w), (f, tq))) in runs.enumerate() {
            let first_tablet = c * size;
            let end = first_sphere[first_tablet + x.len()] as usize;
            let (mine, rest) = std::mem::take(&mut spheres).split_at_mut(end - taken);
            let my_walls = walls.as_mut().map(|walls| {
                let (poses, other_poses) = std::mem::take(&mut walls.poses).split_at_mut(x.len());
                let (sorted, other_sorted) =
                    std::mem::take(&mut walls.sorted).split_at_mut(x.len());
                (walls.poses, walls.sorted) = (other_poses, other_sorted);
                WallPoses {
                    poses,
                    sorted,
                    limit_m: walls.limit_m,
                }
            });
            let state = TabletState {
                position: x,
                velocity: v,
                orientation: q,
                momentum: l,
                angular_velocity: w,
                force: f,
                torque: tq,
            };
            chunks.push(TabletChunk {
                first_tablet,
                first_sphere: taken,
                state,
                spheres: mine,
                walls: my_walls,
            });
            spheres = rest;
            taken = end;
        }
        chunks
    }

    /// The tablet pass over this chunk; whether a sphere has moved more
    /// than half the skin, and how far the tablets have moved since the
    /// inner list was made ([`Pose::motion`]). The free rotor
    /// runs for [`ROTOR_LANES`] tablets side by side (see
    /// [`rigid::free_rotor_steps`]); a body of isotropic inertia (a loose
    /// sphere) turns exactly about its angular velocity instead
    /// ([`rigid::isotropic_spin`]). Each body's result is its own, whatever
    /// the bodies beside it.
    fn advance(self, pass: &TabletPass) -> (bool, Motion) {
        let tablets = self.first_tablet..self.first_tablet + self.state.position.len();
        if pass.moments[tablets]
            .iter()
            .any(|&m| rigid::is_isotropic(m))
        {
            self.advance_with::<true>(pass)
        } else {
            self.advance_with::<false>(pass)
        }
    }

    /// [`TabletChunk::advance`], with `SPINS` when the chunk holds a body
    /// of isotropic inertia (the chunk of tablets alone is then compiled
    /// without the test).
    fn advance_with<const SPINS: bool>(mut self, pass: &TabletPass) -> (bool, Motion) {
        let mut moved = pass.reference.is_none();
        let mut motion = Motion::default();
        let count = self.state.position.len();
        for start in (0..count).step_by(ROTOR_LANES) {
            let lanes = (count - start).min(ROTOR_LANES);
            let mut orientation = [DQuat::IDENTITY; ROTOR_LANES];
            let mut body = [DVec3::ZERO; ROTOR_LANES];
            let mut moments = [DVec3::ONE; ROTOR_LANES];
            let mut spins = [false; ROTOR_LANES];
            for lane in 0..lanes {
                let i = start + lane;
                self.kick_and_move(i, pass);
                let k = self.first_tablet + i;
                let (q, l) = (self.state.orientation[i], self.state.momentum[i]);
                if SPINS && rigid::is_isotropic(pass.moments[k]) {
                    let (q, omega) = rigid::isotropic_spin(q, l, pass.moments[k].x, pass.dt_s);
                    self.state.orientation[i] = q;
                    self.state.angular_velocity[i] = omega;
                    spins[lane] = true;
                    continue;
                }
                orientation[lane] = q;
                body[lane] = rigid::body_momentum(q, l);
                moments[lane] = pass.moments[k];
            }
            if !SPINS || spins[..lanes].contains(&false) {
                // The lanes of spinning bodies turn an identity at rest.
                rigid::free_rotor_steps(&mut orientation, &mut body, &moments, pass.dt_s);
            }
            for lane in 0..lanes {
                let i = start + lane;
                if !(SPINS && spins[lane]) {
                    self.state.orientation[i] = orientation[lane];
                    self.state.angular_velocity[i] =
                        orientation[lane] * (body[lane] / moments[lane]);
                }
                moved |= self.place_spheres::<SPINS>(i, pass);
                motion = motion.max(self.motion(i, pass));
                self.mark_wall_sort(i, pass);
            }
        }
        (moved, motion)
    }

    /// Whether tablet `i` of the chunk has its wall candidates sorted at
    /// this step: when its spheres may have moved half the inner skin in
    /// the pan's frame since the last sorting (its pose is then reset).
    #[inline(always)]
    fn mark_wall_sort(&mut self, i: usize, pass: &TabletPass) {
        let Some(walls) = &mut self.walls else {
            return;
        };
        let (x, q) = (self.state.position[i], self.state.orientation[i]);
        let x_pan = pass.wall_turn.to_pan_frame(x);
        let due = may_have_reached(walls.poses[i].motion(x_pan, q), walls.limit_m);
        walls.sorted[i] = due;
        if due {
            walls.poses[i].reset(x_pan, q);
        }
    }

    /// How far tablet `i` of the chunk has moved since the inner list was
    /// made.
    #[inline(always)]
    fn motion(&self, i: usize, pass: &TabletPass) -> Motion {
        let Some(poses) = pass.poses else {
            return Motion::UNKNOWN;
        };
        let k = self.first_tablet + i;
        poses[k].motion(self.state.position[i], self.state.orientation[i])
    }

    /// Tablet `i` of the chunk: the sum of its loads and the previous
    /// step's second half kick (when the loads are fresh), this step's
    /// first half kick, and the drift of its centre of mass.
    #[inline(always)]
    fn kick_and_move(&mut self, i: usize, pass: &TabletPass) {
        let k = self.first_tablet + i;
        let (mass, h) = (pass.mass[k], pass.half_dt_s);
        let (v, l) = (&mut self.state.velocity[i], &mut self.state.momentum[i]);
        if let Some(sums) = &pass.sums {
            let (f, tq) = sums.of_tablet(k, mass);
            self.state.force[i] = f;
            self.state.torque[i] = tq;
            half_kick(v, l, (f, tq), mass, h);
        }
        let loads = (self.state.force[i], self.state.torque[i]);
        half_kick(v, l, loads, mass, h);
        self.state.position[i] += *v * pass.dt_s;
    }

    /// The sphere centres of tablet `i` of the chunk from its pose;
    /// whether one has moved more than half the skin since the last build
    /// (with `SPINS`, a single sphere at the centre of mass is placed
    /// without a rotation).
    #[inline(always)]
    fn place_spheres<const SPINS: bool>(&mut self, i: usize, pass: &TabletPass) -> bool {
        let k = self.first_tablet + i;
        let spheres = pass.first_sphere[k] as usize..pass.first_sphere[k + 1] as usize;
        let x = self.state.position[i];
        if SPINS && spheres.len() == 1 && pass.offsets[spheres.start] == DVec3::ZERO {
            // A loose sphere: its centre is the body's (what the rotation
            // of a zero offset gives, to the bit).
            let s = spheres.start;
            self.spheres[s - self.first_sphere] = x;
            return pass.reference.is_some_and(|reference| {
                (x - reference[s]).length_squared() > pass.rebuild_limit_sq
            });
        }
        let rotation = DMat3::from_quat(self.state.orientation[i]);
        let mut moved = false;
        for s in spheres {
            let centre = sphere_centre(x, &rotation, pass.offsets[s]);
            self.spheres[s - self.first_sphere] = centre;
            if let Some(reference) = pass.reference {
                moved |= (centre - reference[s]).length_squared() > pass.rebuild_limit_sq;
            }
        }
        moved
    }
}

/// What the per-tablet sum of loads reads.
struct LoadSums<'a> {
    tablet_pairs: &'a [PairOutput],
    walls: &'a [WallOutput],
    list: &'a NeighbourList,
    gravity: DVec3,
}

impl LoadSums<'_> {
    /// Force and torque on tablet `k` of mass `mass_kg`: gravity, its
    /// tablet pairs in list order (a tablet pair that does not touch adds
    /// zero), its spheres' wall contacts in sphere order.
    fn of_tablet(&self, k: usize, mass_kg: f64) -> (DVec3, DVec3) {
        let mut force = self.gravity * mass_kg;
        let mut torque = DVec3::ZERO;
        let list = self.list;
        let entries = list.tablet_start[k] as usize..list.tablet_start[k + 1] as usize;
        for &entry in &list.tablet_entries[entries] {
            let out = &self.tablet_pairs[(entry >> 1) as usize];
            let side = (entry & 1) as usize;
            // `+ (-1 * f)` is `- f` exactly: no branch on the side.
            force += out.force * SIDE_SIGN[side];
            torque += out.torque[side];
        }
        let walls = list.tablet_wall_start[k] as usize..list.tablet_wall_start[k + 1] as usize;
        for wall in &self.walls[walls] {
            force += wall.force;
            torque += wall.torque;
        }
        (force, torque)
    }
}

/// The bodies the force kernels read.
#[derive(Clone, Copy)]
struct Bodies<'a> {
    spheres: &'a Spheres,
    tablets: &'a Tablets,
}

/// The pair list as the pair kernel reads it.
struct PairList<'a> {
    /// Sphere pairs grouped by tablet pair ([`NeighbourList::pairs`]).
    pairs: &'a [[u32; 2]],
    /// `(r_i + r_j)^2` of each sphere pair, m^2.
    reach_sq: &'a [f64],
    /// Where each tablet pair's sphere pairs start (CSR).
    tablet_pair_start: &'a [u32],
    /// The tablet pair of each sphere pair.
    tablet_pair_of: &'a [u32],
    /// The work items, as where each starts in the tablet pairs.
    chunk_start: &'a [u32],
}

/// What the pair kernel changes: per sphere pair its history and whether
/// it touches, per tablet pair its record.
struct PairRecords<'a> {
    history: &'a mut [ContactHistory],
    touching: &'a mut [bool],
    records: &'a mut [PairOutput],
    /// What to do with the inner list ([`inner`]), its slots (one per
    /// listed pair) and its counts (one per work item).
    inner: (InnerStep, &'a mut [u32], &'a mut [u32]),
}

/// Every listed pair's force and torques, summed per tablet pair, updating
/// the histories; the work is split by runs of whole tablet pairs.
fn pair_forces(list: PairList, out: PairRecords, bodies: Bodies, law: &PairLaw, dt_s: f64) {
    let mut work = Vec::with_capacity(list.chunk_start.len());
    let PairRecords {
        mut history,
        mut touching,
        mut records,
        inner: (inner_step, mut inner_pairs, mut inner_counts),
    } = out;
    for run in list.chunk_start.windows(2) {
        let (first_group, end_group) = (run[0] as usize, run[1] as usize);
        let first = list.tablet_pair_start[first_group] as usize;
        let pair_count = list.tablet_pair_start[end_group] as usize - first;
        let (h, rest_h) = std::mem::take(&mut history).split_at_mut(pair_count);
        let (t, rest_t) = std::mem::take(&mut touching).split_at_mut(pair_count);
        let groups = end_group - first_group;
        let (r, rest_r) = std::mem::take(&mut records).split_at_mut(groups);
        let inner = if inner_step == InnerStep::Off {
            None
        } else {
            let (p, rest_p) = std::mem::take(&mut inner_pairs).split_at_mut(pair_count);
            let (c, rest_c) = std::mem::take(&mut inner_counts).split_at_mut(1);
            (inner_pairs, inner_counts) = (rest_p, rest_c);
            Some(InnerRun {
                step: inner_step,
                pairs: p,
                count: &mut c[0],
            })
        };
        work.push(PairChunk {
            pairs: &list.pairs[first..first + pair_count],
            reach_sq: &list.reach_sq[first..first + pair_count],
            tablet_pair_of: &list.tablet_pair_of[first..first + pair_count],
            first_group,
            history: h,
            touching: t,
            records: r,
            inner,
        });
        (history, touching, records) = (rest_h, rest_t, rest_r);
    }
    work.into_par_iter()
        .for_each(|chunk| chunk.forces(bodies, law, dt_s));
}

/// A run of whole tablet pairs: their sphere pairs with histories and
/// flags, and their records.
struct PairChunk<'a> {
    pairs: &'a [[u32; 2]],
    reach_sq: &'a [f64],
    tablet_pair_of: &'a [u32],
    /// The index of the run's first tablet pair.
    first_group: usize,
    history: &'a mut [ContactHistory],
    touching: &'a mut [bool],
    records: &'a mut [PairOutput],
    /// The run's inner list (`None`: every pair is tested).
    inner: Option<InnerRun<'a>>,
}

/// A run's part of the inner list.
struct InnerRun<'a> {
    /// Make it, or use it as made.
    step: InnerStep,
    /// Its pairs, as indices into the run's pairs, ascending, at the front.
    pairs: &'a mut [u32],
    /// How many.
    count: &'a mut u32,
}

impl PairChunk<'_> {
    /// First the overlap test of every sphere pair (a pair that stopped
    /// touching gets an empty history; only a pair marked touching can have
    /// a history), then the contacts of those that touch, each added to its
    /// tablet pair's record in pair order: two loops, so that neither has a
    /// branch that goes one way or the other at random.
    fn forces(self, bodies: Bodies, law: &PairLaw, dt_s: f64) {
        let mut on_stack = [0u32; PAIRS_PER_CHUNK];
        let mut on_heap = Vec::new();
        let hits = if self.pairs.len() <= PAIRS_PER_CHUNK {
            &mut on_stack[..]
        } else {
            on_heap.resize(self.pairs.len(), 0);
            &mut on_heap[..]
        };
        let run = OverlapTest {
            pairs: self.pairs,
            reach_sq: self.reach_sq,
            touching: self.touching,
            history: self.history,
        };
        let position = &bodies.spheres.position;
        let count = match self.inner {
            None => mark_touching(run, position, hits),
            Some(InnerRun {
                step: InnerStep::Make { skin_m },
                pairs,
                count,
            }) => {
                let (touching, inner) = mark_touching_listing(run, position, skin_m, hits, pairs);
                *count = inner as u32;
                touching
            }
            Some(InnerRun { pairs, count, .. }) => {
                mark_touching_of(run, &pairs[..*count as usize], position, hits)
            }
        };
        self.records.fill(PairOutput::default());
        let (pairs, history) = (self.pairs, &mut *self.history);
        let (spheres, tablets) = (bodies.spheres, bodies.tablets);
        let contact = |k: usize, shear: &mut ContactHistory| {
            touching_pair_contact(pairs[k], shear, spheres, tablets, law, dt_s)
        };
        // Several contacts per round, so that their chains of dependent
        // square roots overlap; added to the records in hit order.
        let mut rounds = hits[..count].chunks_exact(CONTACTS_PER_ROUND);
        for round in &mut rounds {
            let mut shear: [ContactHistory; CONTACTS_PER_ROUND] =
                std::array::from_fn(|lane| history[round[lane] as usize]);
            let out: [PairOutput; CONTACTS_PER_ROUND] =
                std::array::from_fn(|lane| contact(round[lane] as usize, &mut shear[lane]));
            for lane in 0..CONTACTS_PER_ROUND {
                let k = round[lane] as usize;
                history[k] = shear[lane];
                add_to_record(
                    self.records,
                    self.tablet_pair_of[k],
                    self.first_group,
                    &out[lane],
                );
            }
        }
        for &k in rounds.remainder() {
            let k = k as usize;
            let mut shear = history[k];
            let out = contact(k, &mut shear);
            history[k] = shear;
            add_to_record(self.records, self.tablet_pair_of[k], self.first_group, &out);
        }
    }
}

/// A run of sphere pairs as the overlap test reads and writes them.
struct OverlapTest<'a> {
    pairs: &'a [[u32; 2]],
    reach_sq: &'a [f64],
    touching: &'a mut [bool],
    history: &'a mut [ContactHistory],
}

/// The overlap test of every pair of `run`: marks each pair touching or
/// not, empties the history of a pair that stopped touching, and writes the
/// indices of the touching pairs to the front of `hits` (at least as long
/// as the run); returns how many touch. Out of line, so that a profile
/// tells its cost from the contacts' (bench/roofline).
#[inline(never)]
fn mark_touching(run: OverlapTest, position: &[DVec3], hits: &mut [u32]) -> usize {
    let n = run.pairs.len();
    let (reach_sq, touching, history) = (
        &run.reach_sq[..n],
        &mut run.touching[..n],
        &mut run.history[..n],
    );
    let mut count = 0;
    for k in 0..n {
        let touches = pair_touches(run.pairs[k], reach_sq[k], position);
        count = mark_pair(k, touches, (touching, history), (hits, count));
    }
    count
}

/// Marks pair `k` of a run touching or not (emptying its history if it
/// stopped touching at this step) and writes it to `hits` after the
/// `count` there, kept when it touches; returns the new count. No branch
/// on `touches`, which goes either way from pair to pair: only one taken
/// by a pair that stopped touching (rare, so predicted).
#[inline(always)]
fn mark_pair(
    k: usize,
    touches: bool,
    (touching, history): (&mut [bool], &mut [ContactHistory]),
    (hits, count): (&mut [u32], usize),
) -> usize {
    hits[count] = k as u32;
    let stopped = u8::from(touching[k]) > u8::from(touches);
    if stopped {
        history[k] = ContactHistory::default();
    }
    touching[k] = touches;
    count + usize::from(touches)
}

/// [`mark_touching`], and the inner list ([`inner`]) of skin `skin_m` made
/// at the same time, at the front of `inner` (as long as the run): a pair
/// left out is apart, so the overlap test has already emptied its history
/// if it touched before. Returns how many touch and how many are inner.
#[inline(never)]
fn mark_touching_listing(
    run: OverlapTest,
    position: &[DVec3],
    skin_m: f64,
    hits: &mut [u32],
    inner: &mut [u32],
) -> (usize, usize) {
    let n = run.pairs.len();
    let (reach_sq, touching, history) = (
        &run.reach_sq[..n],
        &mut run.touching[..n],
        &mut run.history[..n],
    );
    let (mut count, mut inner_count) = (0, 0);
    for k in 0..n {
        let distance_sq = pair_distance_sq(run.pairs[k], position);
        let touches = distance_sq < reach_sq[k];
        count = mark_pair(k, touches, (touching, history), (hits, count));
        inner[inner_count] = k as u32;
        inner_count += usize::from(within_inner_skin(distance_sq, reach_sq[k], skin_m));
    }
    (count, inner_count)
}

/// [`mark_touching`] for the pairs `inner` of the run (ascending) only:
/// the others are apart, with empty histories.
#[inline(never)]
fn mark_touching_of(
    run: OverlapTest,
    inner: &[u32],
    position: &[DVec3],
    hits: &mut [u32],
) -> usize {
    let n = run.pairs.len();
    let (pairs, reach_sq, touching, history) = (
        &run.pairs[..n],
        &run.reach_sq[..n],
        &mut run.touching[..n],
        &mut run.history[..n],
    );
    let mut count = 0;
    for &k in inner {
        let k = k as usize;
        let touches = pair_touches(pairs[k], reach_sq[k], position);
        count = mark_pair(k, touches, (touching, history), (hits, count));
    }
    count
}

/// Adds a contact to the record of its tablet pair `tablet_pair`, in a run
/// of records that starts at tablet pair `first`.
fn add_to_record(records: &mut [PairOutput], tablet_pair: u32, first: usize, out: &PairOutput) {
    let record = &mut records[tablet_pair as usize - first];
    record.force += out.force;
    record.torque[0] += out.torque[0];
    record.torque[1] += out.torque[1];
}

/// Clears the wall histories of the spheres that are not wall
/// `candidates` (ascending): they touch no wall until the next build.
fn forget_unlisted<H: Default + PartialEq>(histories: &mut [H], candidates: &[u32]) {
    let mut candidates = candidates.iter().peekable();
    for (s, history) in histories.iter_mut().enumerate() {
        if candidates.peek().is_some_and(|&&c| c as usize == s) {
            candidates.next();
        } else if *history != H::default() {
            *history = H::default();
        }
    }
}

/// The wall candidates and where the wall kernel writes.
struct WallCandidates<'a, H, C> {
    /// Candidate spheres, ascending.
    spheres: &'a [u32],
    /// Wall histories of all spheres.
    history: &'a mut [H],
    /// What the kernel keeps of each sphere between steps besides its
    /// history (as many as the histories).
    kept: &'a mut [C],
    /// One record per candidate.
    records: &'a mut Vec<WallOutput>,
}

/// How the wall kernel sorts the candidates at a step ([`inner`]): the
/// step's [`WallSort`], the tablets sorted at this step, each candidate's
/// flag (within the inner skin at its tablet's last sorting), and the
/// spheres' tablets.
struct WallSorting<'a> {
    sort: WallSort,
    tablet_sorted: &'a [bool],
    inner: &'a mut [bool],
    owner: &'a [u32],
}

/// The walls' force and torque on the candidate spheres by `kernel`
/// (sphere, its history and what else it keeps, scratch of the work item),
/// updating their histories; the work is split by runs of spheres. A
/// candidate is computed when its tablet is sorted at this step (and is
/// then flagged inner or not, by `near`: whether a sphere is within a
/// distance, m, of a wall) or when it is flagged inner; the others'
/// records stay the zero of their sorting.
fn wall_forces<H: Send, C: Send, S: Default>(
    walls: WallCandidates<H, C>,
    (sorting, near): (WallSorting, impl Fn(usize, f64) -> bool + Sync),
    kernel: impl Fn(usize, (&mut H, &mut C), &mut S) -> WallOutput + Sync,
) {
    walls
        .records
        .resize(walls.spheres.len(), WallOutput::default());
    let mut work = Vec::with_capacity(walls.history.len().div_ceil(SPHERES_PER_CHUNK));
    let (mut candidates, mut records) = (walls.spheres, walls.records.as_mut_slice());
    let WallSorting {
        sort,
        tablet_sorted,
        inner: mut flags,
        owner,
    } = sorting;
    let sorted = sort != WallSort::Off;
    let runs = walls
        .history
        .chunks_mut(SPHERES_PER_CHUNK)
        .zip(walls.kept.chunks_mut(SPHERES_PER_CHUNK));
    for (c, (history, kept)) in runs.enumerate() {
        let first = c * SPHERES_PER_CHUNK;
        let end = first + history.len();
        let count = candidates.partition_point(|&s| (s as usize) < end);
        let (mine, rest) = candidates.split_at(count);
        let (mine_out, rest_out) = std::mem::take(&mut records).split_at_mut(count);
        let mine_flags = if sorted {
            let (mine_flags, other_flags) = std::mem::take(&mut flags).split_at_mut(count);
            flags = other_flags;
            mine_flags
        } else {
            &mut []
        };
        work.push((first, history, kept, mine, mine_out, mine_flags));
        (candidates, records) = (rest, rest_out);
    }
    work.into_par_iter()
        .for_each(|(first, history, kept, candidates, records, flags)| {
            let mut scratch = S::default();
            let mut contact = |k: usize, record: &mut WallOutput| {
                let s = candidates[k] as usize;
                let mine = (&mut history[s - first], &mut kept[s - first]);
                *record = kernel(s, mine, &mut scratch);
            };
            match sort {
                WallSort::Off => {
                    for (k, record) in records.iter_mut().enumerate() {
                        contact(k, record);
                    }
                }
                WallSort::All { skin_m } => {
                    for (k, record) in records.iter_mut().enumerate() {
                        contact(k, record);
                        flags[k] = near(candidates[k] as usize, skin_m);
                    }
                }
                WallSort::ByTablet { skin_m } => {
                    for (k, record) in records.iter_mut().enumerate() {
                        let s = candidates[k] as usize;
                        if tablet_sorted[owner[s] as usize] {
                            contact(k, record);
                            flags[k] = near(s, skin_m);
                        } else if flags[k] {
                            contact(k, record);
                        }
                    }
                }
            }
        });
}
