//! The bed and its model, the sets a step works on: what a step changes
//! and a checkpoint keeps ([`BedState`]), and what the set-up fixed for the
//! whole run ([`Model`]). The simulation ([`crate::run::simulation`]) holds
//! them beside its drivers' state and the step's scratch buffers.

use glam::DVec3;
use serde::{Deserialize, Serialize};

use crate::config::DemConfig;
use crate::law::material::ContactLaws;
use crate::law::timestep::TimeScales;
use crate::neighbours::NeighbourList;
use crate::state::{ShapeTemplate, Spheres, Tablets};
use crate::step::forces::{MeshHistory, WallHistory};
use crate::walls::pan::Pan;

/// The bed: what a step changes and a checkpoint must keep.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct BedState {
    /// The tablets.
    pub tablets: Tablets,
    /// Their spheres.
    pub spheres: Spheres,
    /// Pair list and sphere-sphere contact history, in the numbering of
    /// `internal_order` (see [`BedState::listed_pairs`] for public
    /// indices).
    pub neighbours: NeighbourList,
    /// The order in which the steps keep the tablets (see
    /// [`crate::neighbours::order`]): entry `r` is the public index of the
    /// tablet at internal index `r`; empty before the first step. Between
    /// calls the tablets and spheres are in the public order.
    #[serde(default)]
    pub internal_order: Vec<u32>,
    /// Sphere-wall contact history, one per sphere.
    pub wall_history: Vec<WallHistory>,
    /// Sphere-mesh-wall contact history, one per sphere when the walls are
    /// a mesh (empty otherwise).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub mesh_history: Vec<MeshHistory>,
    /// The pan: its walls, angle and angular speed.
    pub pan: Pan,
    /// Simulated time since the start of the run, s.
    pub time_s: f64,
    /// Steps taken.
    pub step_count: u64,
}

/// What the set-up fixed for the whole run: shapes, laws, time stepping.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Model {
    /// Shape templates.
    pub shapes: Vec<ShapeTemplate>,
    /// Contact laws.
    pub laws: ContactLaws,
    /// Time step, s.
    pub dt_s: f64,
    /// Gravity, m/s^2.
    pub gravity_m_s2: DVec3,
    /// The run's DEM settings.
    pub dem: DemConfig,
    /// The time scales of the set-up.
    pub time_scales: TimeScales,
}
