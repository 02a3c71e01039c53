//! A bare rail: both rails as one Euler-Bernoulli beam, optionally on a constant spring (the
//! classic beam on an elastic foundation), with the ground added by the receptance.

use num_complex::Complex64 as C64;

use crate::error::{non_negative, positive, ParameterError};

/// A bare Euler-Bernoulli rail beam (both rails together).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct BeamTrack {
    /// EI, both rails (N m2).
    pub rail_bending_stiffness: f64,
    /// m, both rails (kg/m).
    pub rail_mass: f64,
    /// k_f, constant spring under the beam (N/m per m); 0 = a free beam.
    pub foundation_stiffness: f64,
}

impl BeamTrack {
    /// Checks every parameter: stiffness and mass > 0; foundation >= 0.
    /// Then each within its range of the trusted domain ([`crate::domain::TRACK`]).
    pub fn validate(&self) -> Result<(), ParameterError> {
        positive("rail_bending_stiffness", self.rail_bending_stiffness)?;
        positive("rail_mass", self.rail_mass)?;
        non_negative("foundation_stiffness", self.foundation_stiffness)?;
        crate::domain::check_track(&[
            ("rail_bending_stiffness", self.rail_bending_stiffness),
            ("rail_mass", self.rail_mass),
            ("foundation_stiffness", self.foundation_stiffness),
        ])
    }

    /// The root x = k1^4 = (omega^2 m - k_f) / EI of EI k1^4 - omega^2 m + k_f = 0; not
    /// positive (a stop band) below the cut-off omega^2 = k_f / m.
    pub(super) fn k1_fourth(&self, omega: f64) -> Option<f64> {
        Some(
            (omega * omega * self.rail_mass - self.foundation_stiffness)
                / self.rail_bending_stiffness,
        )
    }

    /// The beam's dynamic stiffness EI k1^4 - omega^2 m + k_f (N/m per m), undamped.
    pub(super) fn determinant(&self, k1: f64, omega: f64) -> f64 {
        self.rail_bending_stiffness * k1.powi(4) - omega * omega * self.rail_mass
            + self.foundation_stiffness
    }

    /// H = 1 / (EI k1^4 - omega^2 m + k_f + k_eq) (m/N per m); see
    /// [`super::Track::rail_receptance`].
    pub(super) fn rail_receptance(&self, k1: f64, omega: f64, ground: C64) -> C64 {
        (ground + self.determinant(k1, omega)).inv()
    }
}
