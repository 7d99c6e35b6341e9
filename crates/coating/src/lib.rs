//! Spray coating of tablets on a trajectory (Sections 2, 3.2 and 3.3 of the
//! study): the image method (a depth-tested ID image of the bed seen along
//! the spray, Eqs. 13-18), the ray sampler (first hits of random rays of the
//! elliptic cylinder and cone, Eqs. 5-7) and the cap-to-band analysis
//! (Eqs. 4, 8-12, 19-21).
//!
//! World frame: pan axis z, gravity -y, origin at the pan's centre. A
//! [`Coater`] takes the tablets' shapes and, frame by frame, their poses
//! (`add_frame(time_s, &poses)`), for any number of [`SpraySetup`]s at once.
//!
//! ```
//! use pancoat_coating::{Coater, CoatingOptions, Scene, ShapeModel, SpraySetup};
//! use pancoat_geometry::{builtin_tablet, Pose};
//! use glam::DVec3;
//!
//! let tablet = builtin_tablet("flat").unwrap().build().unwrap();
//! let shape = ShapeModel::new("flat", tablet.mesh).unwrap();
//! let scene = Scene::new(vec![shape], vec![0]).unwrap();
//! let setup = SpraySetup { pixels_across: 200, ..SpraySetup::at_angle(90.0) };
//! let options = CoatingOptions { frame_interval_s: 0.05, pan: None, tablet_maps: Default::default() };
//! let mut coater = Coater::new(scene, vec![setup], options).unwrap();
//! // The tablet lies flat 20 mm below the nozzle; the spray points straight down.
//! coater.add_frame(0.0, &[Pose::at(DVec3::new(0.0, -0.02, 0.0))]).unwrap();
//! let result = &coater.results().setups[0];
//! assert!(result.deposited_volume_m3 > 0.0);
//! assert!((result.deposited_volume_m3 + result.missed_volume_m3 - result.sprayed_volume_m3).abs() < 1e-20);
//! ```
//!
//! The folders follow the pipeline: [`spray`] (the set-up, its zone, pattern
//! and view, the nozzle's clearance), [`scene`] (the tablets' shapes and
//! their global triangle IDs), [`image`] (the depth-tested ID image and its
//! rasteriser), [`rays`] (the ray sampler and the bed's distance), [`coater`]
//! (spraying frame after frame, the time series and the summary), and
//! [`analysis`] (the study's equations, the results, replicas taken
//! together).
#![warn(missing_docs)]

pub mod analysis;
pub mod cap_band;
pub mod coater;
mod error;
pub mod image;
pub mod rays;
pub mod rng;
pub mod scene;
pub mod spray;

pub use analysis::results::{
    AverageTablet, AverageTabletSpread, CoatingResults, FrameRecord, SetupResult, ShapeSummary,
    TabletCoating, TimeSeries, Uncertainty,
};
pub use cap_band::{CapBand, PerRay};
pub use coater::tablet_maps::TabletMaps;
pub use coater::{CoatTiming, Coater, CoatingOptions};
pub use error::CoatingError;
pub use scene::model::ShapeModel;
pub use scene::Scene;
pub use spray::clearance::NozzleClearance;
pub use spray::setup::{
    Projection, RayKind, SprayGeometry, SprayPattern, SpraySetup, SpraySide, TurningWalls,
    ZoneAxis, STUDY_SPRAY_ANGLES_DEG,
};
pub use spray::view::View;
pub use spray::zone::ZoneGrid;
