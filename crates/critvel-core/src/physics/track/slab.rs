//! Slab track, thesis eq. 4.2: rail and slab, two Euler-Bernoulli beams coupled by the railpad.

use crate::error::{non_negative, positive, ParameterError};

/// A slab track.
#[derive(Debug, Clone, PartialEq)]
pub struct SlabTrack {
    /// EI_r, both rails (N m2).
    pub rail_bending_stiffness: f64,
    /// m_r, both rails (kg/m).
    pub rail_mass: f64,
    /// k_p, per metre of track (N/m2).
    pub railpad_stiffness: f64,
    /// c_p, per metre of track (N s/m2); not used by the undamped dispersion relation.
    pub railpad_damping: f64,
    /// EI_s of the slab (N m2); E_s (2b) h^3 / 12 for a rectangular slab.
    pub slab_bending_stiffness: f64,
    /// m_s of the slab (kg/m); rho (2b) h for a rectangular slab.
    pub slab_mass: f64,
    /// Constant spring under the slab (N/m per m); 0 = uncoupled (ch. 4).
    pub foundation_stiffness: f64,
}

impl SlabTrack {
    /// A rectangular concrete slab 2b wide and h high: EI_s = E (2b) h^3 / 12, m_s = rho (2b) h.
    pub fn rectangular_slab(
        youngs_modulus: f64,
        density: f64,
        height: f64,
        half_width: f64,
    ) -> (f64, f64) {
        let w = 2.0 * half_width;
        (
            youngs_modulus * w * height.powi(3) / 12.0,
            density * w * height,
        )
    }

    /// Checks every parameter: stiffnesses and masses > 0; damping and foundation >= 0.
    pub fn validate(&self) -> Result<(), ParameterError> {
        positive("rail_bending_stiffness", self.rail_bending_stiffness)?;
        positive("rail_mass", self.rail_mass)?;
        positive("railpad_stiffness", self.railpad_stiffness)?;
        non_negative("railpad_damping", self.railpad_damping)?;
        positive("slab_bending_stiffness", self.slab_bending_stiffness)?;
        positive("slab_mass", self.slab_mass)?;
        non_negative("foundation_stiffness", self.foundation_stiffness)?;
        Ok(())
    }

    /// The two roots x = k1^4 of det D = 0 (eq. 4.2), a quadratic
    /// EI_r EI_s x^2 + (EI_r a_s + EI_s a_r) x + a_r a_s - k_p^2 = 0 with a_r = k_p - omega^2 m_r,
    /// a_s = k_p + k_f - omega^2 m_s. Branch 0 is the larger root (the bending wave that exists
    /// from zero frequency), branch 1 the smaller one; `None` for complex roots (stop band).
    pub(super) fn k1_fourth(&self, omega: f64) -> [Option<f64>; 2] {
        let (ei_r, ei_s) = (self.rail_bending_stiffness, self.slab_bending_stiffness);
        let a_r = self.railpad_stiffness - omega * omega * self.rail_mass;
        let a_s =
            self.railpad_stiffness + self.foundation_stiffness - omega * omega * self.slab_mass;
        let qa = ei_r * ei_s;
        let qb = ei_r * a_s + ei_s * a_r;
        let qc = a_r * a_s - self.railpad_stiffness.powi(2);
        let disc = qb * qb - 4.0 * qa * qc;
        if disc < 0.0 {
            return [None, None];
        }
        // Cancellation-free quadratic roots.
        let t = -0.5 * (qb + qb.signum() * disc.sqrt());
        let (r1, r2) = if t != 0.0 {
            (t / qa, qc / t)
        } else {
            (0.0, 0.0)
        };
        [Some(r1.max(r2)), Some(r1.min(r2))]
    }

    /// Direct 2x2 determinant of eq. 4.2, undamped.
    pub(super) fn determinant(&self, k1: f64, omega: f64) -> f64 {
        let x = k1.powi(4);
        let kp = self.railpad_stiffness;
        let d11 = self.rail_bending_stiffness * x + kp - omega * omega * self.rail_mass;
        let d22 = self.slab_bending_stiffness * x + kp + self.foundation_stiffness
            - omega * omega * self.slab_mass;
        d11 * d22 - kp * kp
    }
}
