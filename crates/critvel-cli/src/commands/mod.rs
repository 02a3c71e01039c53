//! One module per subcommand.

pub mod speed;
