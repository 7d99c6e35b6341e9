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
//!
//! The folders follow a step's pipeline: [`law`] (the contact law, material
//! mixing, time scales), [`walls`] (the exact pan and mesh walls),
//! [`neighbours`] (the pair and wall lists, the tablets' Morton order),
//! [`step`] (the force kernels and the rigid-body integration of one step) and
//! [`run`] (the set-up, the simulation and its drivers: filling, settling,
//! rotating, guards, carrying a bed over); beside them the inputs
//! ([`config`], [`validate`]), the state ([`state`]) and the errors.
#![warn(missing_docs)]

pub mod config;
pub mod error;
pub mod law;
pub mod neighbours;
pub mod run;
pub mod state;
pub mod step;
pub mod validate;
pub mod walls;

pub use config::{
    DemConfig, EndShape, MaterialsConfig, MeshAxis, MeshUnits, PanConfig, Preset, SettleConfig,
    WallModel,
};
pub use error::DemError;
pub use law::contact::TangentialCap;
pub use law::material::{ContactLaws, Material, PairCoefficients};
pub use law::timestep::TimeScales;
pub use run::simulation::{
    Diagnostics, DriverState, FillProgress, Simulation, SimulationSetup, Stage, StopRequest,
    GRAVITY_M_S2,
};
pub use state::ShapeTemplate;
pub use step::bed::{BedState, Model};
