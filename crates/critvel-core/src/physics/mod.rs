//! Physical models: the layered soil, the railway track, the ground under it (foundation) and
//! the train.

pub mod foundation;
pub mod soil;
pub mod track;
pub mod train;
