//! The spray as engineers set it up: the set-up and its checks
//! ([`setup`]), the zone's pixel grid ([`zone`]) and measured patterns
//! ([`pattern`]), the view along the spray ([`view`]), and whether the bed
//! reaches the nozzle ([`clearance`]).

pub mod clearance;
pub mod pattern;
pub mod setup;
pub mod view;
pub mod zone;
