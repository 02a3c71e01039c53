//! One module per subcommand.

pub mod daf;
pub mod screen;
pub mod speed;
pub mod study;
