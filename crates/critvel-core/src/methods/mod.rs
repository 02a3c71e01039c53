//! The thesis' methods, built on [`crate::physics`].
//!
//! - [`dispersion`]: critical speed as the crossing of the track and soil dispersion curves
//!   (thesis ch. 4);
//! - [`indicators`]: the quick indicators of thesis ch. 2 (Mach ratio, layer resonance, ...).

pub mod dispersion;
pub mod indicators;
