//! One module per subcommand.

pub mod daf;
pub mod fem;
pub mod screen;
pub mod speed;
pub mod study;
