//! One module per subcommand.

// commands: modules
pub mod shapes;
