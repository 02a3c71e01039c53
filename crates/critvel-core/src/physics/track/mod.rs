//! The railway track as an infinite structure invariant along x (thesis §4.2.1): its
//! dispersion relation, the real wavenumbers k1 at which the dynamic stiffness matrix of the
//! track is singular at angular frequency omega, and the phase velocity c = omega / k1; and its
//! rail receptance in the wavenumber-frequency domain, for the frequency-domain method (ch. 5).
//!
//! Conventions (both-rail values): the rail bending stiffness and mass are for both rails
//! together, the railpad stiffness and the sleeper mass are per metre of track; the track is
//! 2b wide (b = `half_width`). The soil under the track enters the dispersion method only
//! through an optional constant `foundation_stiffness` (N/m per m): the thesis' ch. 4 analysis
//! is uncoupled, k_eq = 0 in eq. 4.1. [`Track::rail_receptance`] adds a complex equivalent
//! ground stiffness k_eq(k1, omega) (eq. 4.3) to it.
//!
//! Because k1 enters only through EI k1^4, the determinant is affine (ballasted, beam) or
//! quadratic (slab) in x = k1^4 and the dispersion relation is solved in closed form. Damping
//! (railpad `railpad_damping`, ballast `ballast_damping`) makes the determinant complex and
//! has no real root; the dispersion method uses the undamped system, so damping acts only in
//! the receptance (the thesis finds no effect of the railpad damping on the dispersion curves
//! either, §4.4.7).
//!
//! Time factor e^{i omega t}: a viscous damper c adds +i omega c to a stiffness, and hysteretic
//! damping multiplies a modulus by 1 + 2 i xi sgn(omega) (thesis eq. 5.5-5.6), so that every
//! receptance satisfies H(-k1, -omega, conj k_eq) = conj H(k1, omega, k_eq) and time histories
//! are real.

mod ballasted;
mod beam;
mod slab;

pub use ballasted::BallastedTrack;
pub use beam::BeamTrack;
pub use slab::SlabTrack;

use num_complex::Complex64 as C64;

/// A track type with its parameters.
#[derive(Debug, Clone, PartialEq)]
pub enum Track {
    /// Ballasted track, thesis eq. 4.1.
    Ballasted(BallastedTrack),
    /// Slab track, thesis eq. 4.2.
    Slab(SlabTrack),
    /// A bare Euler-Bernoulli rail beam (both rails), optionally on a constant spring.
    Beam(BeamTrack),
}

/// Real dispersion roots of a track at one frequency: phase velocities (m/s) of up to two
/// branches. Branch 0 is the bending wave that exists from zero frequency (from the cut-off
/// sqrt(k_f / m) for a beam on a spring); branch 1 (slab only) the rail-on-railpad wave above
/// its cut-off. `None` is a stop band: no real root.
pub type TrackRoots = [Option<f64>; 2];

impl Track {
    /// Checks the track's parameters: their signs and the trusted domain (each kind's
    /// `validate`).
    pub fn validate(&self) -> Result<(), crate::error::ParameterError> {
        match self {
            Self::Ballasted(t) => t.validate(),
            Self::Slab(t) => t.validate(),
            Self::Beam(t) => t.validate(),
        }
    }

    /// Phase velocities (m/s) of the track's branches at `frequency` (Hz).
    pub fn phase_velocities(&self, frequency: f64) -> TrackRoots {
        let omega = 2.0 * std::f64::consts::PI * frequency;
        let xs = match self {
            Track::Ballasted(t) => [t.k1_fourth(omega), None],
            Track::Slab(t) => t.k1_fourth(omega),
            Track::Beam(t) => [t.k1_fourth(omega), None],
        };
        xs.map(|x| x.filter(|&x| x > 0.0).map(|x| omega / x.powf(0.25)))
    }

    /// Determinant of the track's dynamic stiffness matrix (eq. 4.1, 4.2 or the beam's 1x1,
    /// undamped) at real wavenumber `k1` (rad/m) and angular frequency `omega` (rad/s): a
    /// direct evaluation, independent of the closed-form roots.
    pub fn dynamic_stiffness_determinant(&self, k1: f64, omega: f64) -> f64 {
        match self {
            Track::Ballasted(t) => t.determinant(k1, omega),
            Track::Slab(t) => t.determinant(k1, omega),
            Track::Beam(t) => t.determinant(k1, omega),
        }
    }

    /// Number of branches the track type can have (1 ballasted and beam, 2 slab).
    pub fn branch_count(&self) -> usize {
        match self {
            Track::Ballasted(_) | Track::Beam(_) => 1,
            Track::Slab(_) => 2,
        }
    }

    /// Rail receptance H = u_rail / P (m/N per m of track, i.e. m^2/N) for a force
    /// P e^{i(omega t - k1 x)} per metre of track on the rail, at wavenumber `k1` (rad/m) and
    /// angular frequency `omega` (rad/s, any sign; the moving-load solver evaluates it at
    /// omega = k1 c for a load moving at speed c with its transform convention, see
    /// `methods::moving_load`; the thesis' eq. 5.7 writes -k1 c with the opposite one). The ground under the track is the complex equivalent stiffness `ground`
    /// (N/m per m; k_eq of thesis eq. 4.3), added to the constant `foundation_stiffness`; a
    /// soil model supplies it with Im k_eq of the sign of omega.
    ///
    /// The track's dynamic stiffness matrix (eq. 4.1 ballasted, eq. 4.2 slab, the beam's
    /// EI k1^4 - omega^2 m + k_f + k_eq), damped (railpad k_p + i omega c_p, ballast
    /// E_b (1 + 2 i xi_b sgn omega)), solved for a unit load on the rail row. k1 enters only
    /// through k1^4, and H(-k1, -omega, conj k_eq) = conj H(k1, omega, k_eq) exactly. Finite
    /// at omega = 0 (the static series springs); not finite only where the undamped, unsupported
    /// system is exactly singular (a real dispersion root, or k1 = omega = 0 on no ground).
    pub fn rail_receptance(&self, k1: f64, omega: f64, ground: C64) -> C64 {
        match self {
            Track::Ballasted(t) => t.rail_receptance(k1, omega, ground),
            Track::Slab(t) => t.rail_receptance(k1, omega, ground),
            Track::Beam(t) => t.rail_receptance(k1, omega, ground),
        }
    }

    /// Ground receptance (m/N per m): the displacement of the ground under the track (the
    /// bottom of the ballast, of the slab, or the beam itself), averaged over the contact
    /// strip, per unit force on the rail, in the terms of [`Track::rail_receptance`]; the
    /// force the track puts on the soil is this times the ground stiffness `ground`.
    pub fn ground_receptance(&self, k1: f64, omega: f64, ground: C64) -> C64 {
        match self {
            Track::Ballasted(t) => t.ground_receptance(k1, omega, ground),
            Track::Slab(t) => t.ground_receptance(k1, omega, ground),
            Track::Beam(t) => t.rail_receptance(k1, omega, ground),
        }
    }
}
