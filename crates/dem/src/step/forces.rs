//! Force kernels: sphere-sphere pairs and sphere-wall contacts, each giving
//! the force on a tablet and its torque about the tablet's centre of mass.
//! Kernels write into per-pair or per-sphere buffers; the sums per tablet
//! are taken afterwards in a fixed order, so results do not depend on the
//! number of threads.

use glam::DVec3;
use serde::{Deserialize, Serialize};

use crate::law::contact::{
    contact_force, effective_mass, effective_radius, ContactKinematics, PairLaw,
};
use crate::neighbours::ContactHistory;
use crate::state::{Spheres, Tablets};
use crate::walls::mesh_contact::{carry_history_into, mesh_contact_kinematics, MeshContact};
use crate::walls::mesh_wall::NearbyTriangles;
use crate::walls::pan::{wall_overlap, Pan, Wall};

/// Force and torques of one sphere pair.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct PairOutput {
    /// Force on the tablet of sphere `i` (the other gets minus this), N.
    pub force: DVec3,
    /// Torques about their centres of mass on the tablets of sphere `i`
    /// (`[0]`) and sphere `j` (`[1]`), N m.
    pub torque: [DVec3; 2],
}

/// Force and torque of the walls on one sphere.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct WallOutput {
    /// Force, N.
    pub force: DVec3,
    /// Torque about the owner's centre of mass, N m.
    pub torque: DVec3,
}

/// The tangential histories of one sphere with the three walls.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct WallHistory {
    /// With the cylinder, m.
    pub cylinder_shear_m: DVec3,
    /// With the end wall at `z = -L/2`, m.
    pub low_end_shear_m: DVec3,
    /// With the end wall at `z = +L/2`, m.
    pub high_end_shear_m: DVec3,
}

/// The contacts a sphere keeps a history of with a mesh wall (a sphere in
/// the corner of a baffle, the wall and an end touches three).
pub const MESH_CONTACTS_KEPT: usize = 4;

/// The tangential histories of one sphere with a mesh wall: one per
/// contact of the last step, with its normal (world frame), so that the
/// next step's contacts can take them over (see
/// [`crate::walls::mesh_contact::carry_history`]).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct MeshHistory {
    /// Contacts recorded.
    pub count: u8,
    /// Each one's unit normal (towards the sphere) and shear displacement
    /// (m), as [`crate::walls::mesh_contact::carry_history`] takes them.
    pub contacts: [(DVec3, DVec3); MESH_CONTACTS_KEPT],
}

/// Scratch space of the mesh-wall kernel, one per work item.
#[derive(Debug, Default)]
pub struct MeshScratch {
    found: Vec<MeshContact>,
    kept: Vec<MeshContact>,
}

/// Velocity of tablet `t`'s material at world point `x`.
#[inline(always)]
fn point_velocity(tablets: &Tablets, t: usize, x: DVec3) -> DVec3 {
    tablets.velocity[t] + tablets.angular_velocity[t].cross(x - tablets.position[t])
}

/// `(r_i + r_j)^2` of the spheres of `pair`: the squared distance below
/// which they touch, m^2.
pub fn pair_reach_sq(pair: [u32; 2], spheres: &Spheres) -> f64 {
    let reach = spheres.radius[pair[0] as usize] + spheres.radius[pair[1] as usize];
    reach * reach
}

/// Whether the two spheres of `pair` overlap, given its
/// [`pair_reach_sq`] and the sphere centres.
pub fn pair_touches(pair: [u32; 2], reach_sq: f64, position: &[DVec3]) -> bool {
    pair_distance_sq(pair, position) < reach_sq
}

/// The squared distance of the centres of the spheres of `pair`, m^2.
#[inline(always)]
pub fn pair_distance_sq(pair: [u32; 2], position: &[DVec3]) -> f64 {
    let (i, j) = (pair[0] as usize, pair[1] as usize);
    (position[i] - position[j]).length_squared()
}

/// The contact of a pair that [`pair_touches`], updating its history.
#[inline(always)]
pub fn touching_pair_contact(
    pair: [u32; 2],
    history: &mut ContactHistory,
    spheres: &Spheres,
    tablets: &Tablets,
    law: &PairLaw,
    dt_s: f64,
) -> PairOutput {
    let (i, j) = (pair[0] as usize, pair[1] as usize);
    let delta = spheres.position[i] - spheres.position[j];
    let (ri, rj) = (spheres.radius[i], spheres.radius[j]);
    let distance = delta.length();
    let normal = delta / distance;
    let overlap_m = ri + rj - distance;
    let contact_point = spheres.position[i] - normal * (ri - 0.5 * overlap_m);
    let (ti, tj) = (spheres.owner[i] as usize, spheres.owner[j] as usize);
    let kinematics = ContactKinematics {
        overlap_m,
        normal,
        relative_velocity: point_velocity(tablets, ti, contact_point)
            - point_velocity(tablets, tj, contact_point),
        radius_eff_m: effective_radius(ri, rj),
        mass_eff_kg: effective_mass(tablets.mass[ti], tablets.mass[tj]),
    };
    let force = contact_force(law, &kinematics, &mut history.shear_m, dt_s);
    PairOutput {
        force,
        torque: [
            (contact_point - tablets.position[ti]).cross(force),
            (contact_point - tablets.position[tj]).cross(-force),
        ],
    }
}

/// The walls' force on sphere `s`, updating its wall histories.
pub fn wall_contact(
    s: usize,
    history: &mut WallHistory,
    spheres: &Spheres,
    tablets: &Tablets,
    pan: &Pan,
    law: &PairLaw,
    dt_s: f64,
) -> WallOutput {
    let mut output = WallOutput::default();
    let slots = [
        (Wall::Cylinder, &mut history.cylinder_shear_m),
        (Wall::LowEnd, &mut history.low_end_shear_m),
        (Wall::HighEnd, &mut history.high_end_shear_m),
    ];
    for (wall, shear) in slots {
        let centre = spheres.position[s];
        let radius = spheres.radius[s];
        let overlap = wall_overlap(pan, wall, centre, radius);
        if overlap.overlap_m <= 0.0 {
            *shear = DVec3::ZERO;
            continue;
        }
        let t = spheres.owner[s] as usize;
        let contact_point = centre - overlap.normal * (radius - 0.5 * overlap.overlap_m);
        let kinematics = ContactKinematics {
            overlap_m: overlap.overlap_m,
            normal: overlap.normal,
            relative_velocity: point_velocity(tablets, t, contact_point)
                - pan.wall_velocity(contact_point),
            radius_eff_m: radius,
            mass_eff_kg: tablets.mass[t],
        };
        let force = contact_force(law, &kinematics, shear, dt_s);
        output.force += force;
        output.torque += (contact_point - tablets.position[t]).cross(force);
    }
    output
}

/// The mesh wall of a step, as the mesh-wall kernel reads it.
#[derive(Debug, Clone, Copy)]
pub struct MeshWallStep<'a> {
    /// The pan.
    pub pan: &'a Pan,
    /// Its mesh.
    pub mesh: &'a crate::walls::mesh_wall::MeshWall,
    /// The pan's turn at this step.
    pub turn: crate::walls::pan::Turn,
    /// The tablet-pan contact law.
    pub law: &'a PairLaw,
    /// The time step, s.
    pub dt_s: f64,
}

/// The mesh wall's force on sphere `s`, updating its history: the contacts
/// are found in the pan's frame (the centre turned back by the pan's angle;
/// among the sphere's `nearby` triangles, listed again when it has moved)
/// and turned into the world frame, each takes over the shear of the last
/// step's contact with the nearest normal, and each gets the contact law of
/// the exact walls (the wall infinitely heavy and large, its material moving
/// at `omega z x x`).
pub fn mesh_wall_contact(
    s: usize,
    (history, nearby): (&mut MeshHistory, &mut NearbyTriangles),
    bodies: (&Spheres, &Tablets),
    wall: &MeshWallStep,
    scratch: &mut MeshScratch,
) -> WallOutput {
    let (mesh, turn, law, dt_s) = (wall.mesh, wall.turn, wall.law, wall.dt_s);
    let (spheres, tablets) = bodies;
    let centre = spheres.position[s];
    let radius = spheres.radius[s];
    let local = turn.to_pan_frame(centre);
    mesh.contacts_near_into(local, radius, nearby, &mut scratch.found, &mut scratch.kept);
    let contacts = &mut scratch.kept;
    if contacts.is_empty() {
        if history.count > 0 {
            *history = MeshHistory::default();
        }
        return WallOutput::default();
    }
    for contact in contacts.iter_mut() {
        contact.point = turn.to_world(contact.point);
        contact.normal = turn.to_world(contact.normal);
    }
    let kept = contacts.len().min(MESH_CONTACTS_KEPT);
    let mut shear = [DVec3::ZERO; MESH_CONTACTS_KEPT];
    carry_history_into(
        &history.contacts[..history.count as usize],
        &contacts[..kept],
        &mut shear[..kept],
    );
    let t = spheres.owner[s] as usize;
    let (velocity, spin) = (
        point_velocity(tablets, t, centre),
        tablets.angular_velocity[t],
    );
    let mut output = WallOutput::default();
    let previous_count = usize::from(history.count);
    history.count = 0;
    for (k, contact) in contacts.iter().enumerate() {
        let kinematics = mesh_contact_kinematics(
            contact,
            radius,
            tablets.mass[t],
            velocity,
            spin,
            wall.pan.omega_rad_s,
        );
        let mut spring = if k < kept { shear[k] } else { DVec3::ZERO };
        let force = contact_force(law, &kinematics, &mut spring, dt_s);
        let contact_point = centre - contact.normal * (radius - 0.5 * contact.overlap_m);
        output.force += force;
        output.torque += (contact_point - tablets.position[t]).cross(force);
        if k < kept {
            history.contacts[k] = (contact.normal, spring);
            history.count += 1;
        }
    }
    // The slots no longer used read as a fresh history's (checkpoints
    // compare equal).
    for slot in &mut history.contacts[kept..previous_count.max(kept)] {
        *slot = (DVec3::ZERO, DVec3::ZERO);
    }
    output
}
