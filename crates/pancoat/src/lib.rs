//! pancoat as a library: the study of spray coating in a rotating pan, as a
//! pipeline of typed stages (see [`study`]). The `pancoat` command line is a
//! thin layer over it; a Rust program can run the same study:
//!
//! ```no_run
//! use pancoat::{config::StudyConfig, progress::Silent, study::{RunOptions, Study}};
//!
//! let study = Study::try_from(StudyConfig::default())?;
//! let results = study.run("results".as_ref(), &RunOptions::default(), &mut Silent)?;
//! for setup in &results.coating.setups {
//!     println!("{} deg: mu_c/mu_b = {:.3}", setup.spray_angle_deg, setup.main.thickness_ratio);
//! }
//! # Ok::<(), anyhow::Error>(())
//! ```
//!
//! The stages' crates are re-exported ([`geometry`], [`dem`], [`trajectory`],
//! [`coating`]), so a program needs `pancoat` alone.

#![warn(missing_docs)]

pub mod config;
pub mod decks;
pub mod progress;
pub mod regime;
pub use pancoat_coating as coating;
pub use pancoat_dem as dem;
pub use pancoat_geometry as geometry;
pub use pancoat_trajectory as trajectory;
pub mod report;
pub mod results;
pub mod study;
