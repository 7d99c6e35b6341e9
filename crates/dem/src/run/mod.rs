//! A run: the set-up and the simulation ([`simulation`]), with its drivers:
//! filling the pan (`fill`), the guards against a blown-up run ([`guard`]),
//! and carrying a settled bed over into another set-up (`carry_over`).

mod carry_over;
mod fill;
pub mod guard;
pub mod simulation;
