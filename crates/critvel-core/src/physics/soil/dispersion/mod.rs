//! Rayleigh-wave dispersion of a layered half-space: the phase velocity c_m(f) of the
//! fundamental (m = 0) and higher modes of free surface waves (thesis §4.2.2; the thesis'
//! "apparent velocity" with one mode, M = 1, is the fundamental mode).
//!
//! A mode at angular frequency omega is a phase velocity c at which the secular (dispersion)
//! function F(c, omega) of the profile vanishes. Two independent formulations of F are
//! implemented:
//! - [`FastDelta`] (production): the fast delta-matrix algorithm of Buchen & Ben-Hador (1996),
//!   real arithmetic, with every layer's hyperbolic terms scaled by exp(-(nu_p + nu_s) h) and the
//!   vector rescaled by exact powers of two, so it cannot overflow at any k h;
//! - [`Compound`] (reference): the compound-matrix (2x2 minor) propagation of the first-order
//!   P-SV system of Aki & Richards (2002, eq. 7.28), built from the layer eigenvectors in complex
//!   arithmetic; slower, derived independently, used to cross-check [`FastDelta`].
//!
//! Both are pole-free on the search range (0, V_s of the half-space), where the modes are
//! trapped (non-leaky). [`modes`] finds their roots.

mod compound;
mod fast_delta;
pub mod modes;

pub use compound::Compound;
pub use fast_delta::FastDelta;
pub use modes::{ModeError, ModeSearch};

use super::Profile;

/// A secular function F(c, omega) of a layered profile whose zeros in c are the Rayleigh modes.
///
/// Implementations must be continuous in c on `(c_min, c_max)` of [`Self::search_range`], free
/// of poles there, and keep the sign of F (any normalisation must be by positive factors), so
/// that sign changes bracket exactly the modes.
pub trait SecularFunction {
    /// F at phase velocity `c` (m/s) and angular frequency `omega` (rad/s).
    fn value(&self, c: f64, omega: f64) -> f64;

    /// The profile the function describes.
    fn profile(&self) -> &Profile;

    /// Phase-velocity range `(c_min, c_max)` that holds every trapped mode: c_max just below the
    /// half-space shear-wave speed, c_min below the smallest Rayleigh speed of any layer.
    fn search_range(&self) -> (f64, f64) {
        search_range(self.profile())
    }
}

/// See [`SecularFunction::search_range`]. No mode of a layered elastic half-space travels
/// slower than the slowest Rayleigh wave of its materials (the interface and channel waves all
/// travel faster); 2 % below that is a safe lower end.
pub(crate) fn search_range(profile: &Profile) -> (f64, f64) {
    let c_min = profile
        .materials()
        .map(|m| m.rayleigh_wave_speed())
        .fold(f64::INFINITY, f64::min)
        * 0.98;
    let c_max = profile.half_space_material().shear_wave_speed() * (1.0 - 1e-9);
    (c_min, c_max)
}

/// Which secular function to use.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Formulation {
    /// Scaled fast delta matrix ([`FastDelta`]), the default.
    #[default]
    FastDelta,
    /// Compound-matrix propagation ([`Compound`]), independent and slower.
    Compound,
}
