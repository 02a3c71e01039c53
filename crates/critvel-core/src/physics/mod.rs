//! Physical models: the layered soil and the railway track.

pub mod soil;
pub mod track;
