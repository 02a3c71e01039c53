//! Physical models: the layered soil, the railway track and the train.

pub mod soil;
pub mod track;
pub mod train;
