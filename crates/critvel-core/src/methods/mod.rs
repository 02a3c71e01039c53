//! The thesis' methods, built on [`crate::physics`].
//!
//! - [`dispersion`]: critical speed as the crossing of the track and soil dispersion curves
//!   (thesis ch. 4);
//! - [`indicators`]: the quick indicators of thesis ch. 2 (Mach ratio, layer resonance, ...);
//! - [`study`]: many profiles through one track, random profiles and statistics (thesis §4.4).

pub mod dispersion;
pub mod indicators;
pub mod study;
