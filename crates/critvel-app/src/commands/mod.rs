//! One module per subcommand.

pub mod compare;
pub mod daf;
pub mod fem;
pub mod screen;
pub mod speed;
pub mod study;
