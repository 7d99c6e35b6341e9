//! The physics as pure functions: the Hertz-Mindlin force with tangential
//! history ([`contact`]), the mixing of two materials into a pair's
//! coefficients ([`material`]), the time scales that bound the time step
//! ([`timestep`]), and a rigid body's free rotation with its symplectic
//! splitting integrator ([`rigid`]).

pub mod contact;
pub mod material;
pub mod rigid;
pub mod timestep;
