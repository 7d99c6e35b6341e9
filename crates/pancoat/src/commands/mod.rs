//! One module per subcommand.

// commands: modules
pub mod coat;
pub mod config_cmd;
pub mod design;
pub mod export;
pub mod pan;
pub mod reproduce;
pub mod resume;
pub mod run;
pub mod shapes;
pub mod simulate;
pub mod sweep;
pub mod trajectory;
