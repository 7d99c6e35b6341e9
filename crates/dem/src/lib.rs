//! The pancoat DEM engine (work in progress).
#![warn(missing_docs)]
