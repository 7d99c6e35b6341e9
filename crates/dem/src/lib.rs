//! The pancoat DEM engine: rigid multi-sphere tablets (clumps) tumbling in a
//! rotating pan, with the Hertz-Mindlin contact law of LIGGGHTS
//! `gran model hertz tangential history` (the study's Section 3.1, Table 2).
//!
//! World frame: pan axis along z, gravity along -y, origin at the pan's
//! centre (on the axis, mid-length); positive rotation about +z lifts the bed
//! on the +x side.
//!
//! A run: [`Simulation::new`] (validates everything), [`Simulation::fill`],
//! [`Simulation::settle`], [`Simulation::start_rotation`], then
//! [`Simulation::run_observed`] / [`Simulation::step`]. Poses handed out
//! ([`Simulation::pose`]) map the tablet MESH frame to the world frame.
#![warn(missing_docs)]

mod carry_over;
pub mod config;
pub mod contact;
pub mod error;
mod fill;
pub mod forces;
pub mod guard;
pub mod material;
pub mod mesh_contact;
pub mod mesh_wall;
pub mod neighbour;
pub mod order;
pub mod pan;
pub mod rigid;
mod scratch;
pub mod simulation;
pub mod state;
mod step;
pub mod timestep;
pub mod validate;

pub use config::{
    DemConfig, EndShape, MaterialsConfig, MeshAxis, MeshUnits, PanConfig, Preset, SettleConfig,
    WallModel,
};
pub use contact::TangentialCap;
pub use error::DemError;
pub use material::{Material, PairCoefficients};
pub use simulation::{
    Diagnostics, Preparation, Simulation, SimulationSetup, Stage, StopRequest, GRAVITY_M_S2,
};
pub use state::ShapeTemplate;
pub use timestep::TimeScales;
