//! One module per subcommand.

pub mod screen;
pub mod speed;
pub mod study;
