//! The pan's walls: the rotating pan with its exact cylinder and end walls
//! or a mesh ([`pan`]), a mesh in its turning frame's grid ([`mesh_wall`]),
//! and a sphere's contacts with a triangle mesh ([`mesh_contact`]).

pub mod mesh_contact;
pub mod mesh_wall;
pub mod pan;
