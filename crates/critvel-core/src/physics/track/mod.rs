//! The railway track as an infinite structure invariant along x (thesis §4.2.1): its
//! dispersion relation, the real wavenumbers k1 at which the dynamic stiffness matrix of the
//! track is singular at angular frequency omega, and the phase velocity c = omega / k1.
//!
//! Conventions (both-rail values): the rail bending stiffness and mass are for both rails
//! together, the railpad stiffness and the sleeper mass are per metre of track; the track is
//! 2b wide (b = `half_width`). The soil under the track enters only through an optional
//! constant `foundation_stiffness` (N/m per m): the thesis' ch. 4 analysis is uncoupled,
//! k_eq = 0 in eq. 4.1.
//!
//! Because k1 enters only through EI k1^4, the determinant is affine (ballasted) or quadratic
//! (slab) in x = k1^4 and the dispersion relation is solved in closed form. Railpad damping
//! makes the determinant complex and has no real root; the dispersion method uses the
//! undamped system, so `railpad_damping` is kept for the frequency-domain method (ch. 5) but
//! does not act here (the thesis finds no effect either, §4.4.7).

mod ballasted;
mod slab;

pub use ballasted::BallastedTrack;
pub use slab::SlabTrack;

/// A track type with its parameters.
#[derive(Debug, Clone, PartialEq)]
pub enum Track {
    /// Ballasted track, thesis eq. 4.1.
    Ballasted(BallastedTrack),
    /// Slab track, thesis eq. 4.2.
    Slab(SlabTrack),
}

/// Real dispersion roots of a track at one frequency: phase velocities (m/s) of up to two
/// branches. Branch 0 is the bending wave that exists from zero frequency; branch 1 (slab
/// only) the rail-on-railpad wave above its cut-off. `None` is a stop band: no real root.
pub type TrackRoots = [Option<f64>; 2];

impl Track {
    /// Phase velocities (m/s) of the track's branches at `frequency` (Hz).
    pub fn phase_velocities(&self, frequency: f64) -> TrackRoots {
        let omega = 2.0 * std::f64::consts::PI * frequency;
        let xs = match self {
            Track::Ballasted(t) => [t.k1_fourth(omega), None],
            Track::Slab(t) => t.k1_fourth(omega),
        };
        xs.map(|x| x.filter(|&x| x > 0.0).map(|x| omega / x.powf(0.25)))
    }

    /// Determinant of the track's dynamic stiffness matrix (eq. 4.1 or 4.2, undamped) at real
    /// wavenumber `k1` (rad/m) and angular frequency `omega` (rad/s): a direct evaluation,
    /// independent of the closed-form roots.
    pub fn dynamic_stiffness_determinant(&self, k1: f64, omega: f64) -> f64 {
        match self {
            Track::Ballasted(t) => t.determinant(k1, omega),
            Track::Slab(t) => t.determinant(k1, omega),
        }
    }

    /// Number of branches the track type can have (1 ballasted, 2 slab).
    pub fn branch_count(&self) -> usize {
        match self {
            Track::Ballasted(_) => 1,
            Track::Slab(_) => 2,
        }
    }
}
