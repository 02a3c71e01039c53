//! Ballasted track, thesis eq. 4.1 (after Costa et al. 2015).

use crate::error::{non_negative, positive, ParameterError};

/// A ballasted track: rail (Euler beam) on railpads on sleepers (distributed mass) on a
/// ballast column of height h_b, optionally on a constant foundation spring.
#[derive(Debug, Clone, PartialEq)]
pub struct BallastedTrack {
    /// EI_r, both rails (N m2).
    pub rail_bending_stiffness: f64,
    /// m_r, both rails (kg/m).
    pub rail_mass: f64,
    /// k_p, per metre of track (N/m per m = N/m2).
    pub railpad_stiffness: f64,
    /// c_p, per metre of track (N s/m2); not used by the undamped dispersion relation.
    pub railpad_damping: f64,
    /// m_s, sleepers as a distributed mass (kg/m).
    pub sleeper_mass: f64,
    /// h_b (m).
    pub ballast_height: f64,
    /// E_b (Pa).
    pub ballast_youngs_modulus: f64,
    /// rho_b (kg/m3).
    pub ballast_density: f64,
    /// b, half the track width (m).
    pub half_width: f64,
    /// alpha, load-spread factor of the ballast column (-): its effective area per metre is
    /// 2 b alpha.
    pub ballast_alpha: f64,
    /// Constant spring under the ballast (N/m per m), k_eq of eq. 4.1; 0 = uncoupled (ch. 4).
    pub foundation_stiffness: f64,
}

impl BallastedTrack {
    /// Checks every parameter: stiffnesses, masses and lengths > 0; damping and foundation >= 0.
    pub fn validate(&self) -> Result<(), ParameterError> {
        positive("rail_bending_stiffness", self.rail_bending_stiffness)?;
        positive("rail_mass", self.rail_mass)?;
        positive("railpad_stiffness", self.railpad_stiffness)?;
        non_negative("railpad_damping", self.railpad_damping)?;
        positive("sleeper_mass", self.sleeper_mass)?;
        positive("ballast_height", self.ballast_height)?;
        positive("ballast_youngs_modulus", self.ballast_youngs_modulus)?;
        positive("ballast_density", self.ballast_density)?;
        positive("half_width", self.half_width)?;
        positive("ballast_alpha", self.ballast_alpha)?;
        non_negative("foundation_stiffness", self.foundation_stiffness)?;
        Ok(())
    }

    /// Ballast column terms at omega: (E A kappa, cos(kappa h_b), sin(kappa h_b)) with
    /// A = 2 b alpha, kappa = omega / V_b, V_b = sqrt(E_b / rho_b). The column's dynamic
    /// stiffness is E A kappa [[cot, -1/sin], [-1/sin, cot]] (a 1D rod).
    fn ballast_terms(&self, omega: f64) -> (f64, f64, f64) {
        let vb = (self.ballast_youngs_modulus / self.ballast_density).sqrt();
        let kappa = omega / vb;
        let ea = self.ballast_youngs_modulus * 2.0 * self.half_width * self.ballast_alpha;
        let (s, c) = (kappa * self.ballast_height).sin_cos();
        (ea * kappa, c, s)
    }

    /// Closed-form root x = k1^4 of det D(k1, omega) = 0 (eq. 4.1), or `None` where it does not
    /// exist (a singular sleeper-ballast block). Multiplying the ballast rows by sin(kappa h_b)
    /// removes the cot / csc singularities: with p = k_p - omega^2 m_s, q = k_p - omega^2 m_r,
    /// K_t s = E A kappa cos, K_c s = E A kappa, k_f the foundation spring,
    /// A33 s = E A kappa cos + k_f s, Delta s = p A33 s + E A kappa cos k_f - (E A kappa)^2 s,
    /// and x = (k_p^2 A33 s - q Delta s) / (EI_r Delta s).
    pub(super) fn k1_fourth(&self, omega: f64) -> Option<f64> {
        let (eak, c, s) = self.ballast_terms(omega);
        let kf = self.foundation_stiffness;
        let kp = self.railpad_stiffness;
        let p = kp - omega * omega * self.sleeper_mass;
        let q = kp - omega * omega * self.rail_mass;
        let a33s = eak * c + kf * s;
        let delta_s = p * a33s + eak * c * kf - eak * eak * s;
        if delta_s == 0.0 {
            return None;
        }
        Some((kp * kp * a33s - q * delta_s) / (self.rail_bending_stiffness * delta_s))
    }

    /// Direct 3x3 determinant of eq. 4.1 (rail, sleeper, ballast bottom), undamped.
    pub(super) fn determinant(&self, k1: f64, omega: f64) -> f64 {
        let (eak, c, s) = self.ballast_terms(omega);
        let kt = eak * c / s;
        let kc = eak / s;
        let kp = self.railpad_stiffness;
        let d = [
            [
                self.rail_bending_stiffness * k1.powi(4) + kp - omega * omega * self.rail_mass,
                -kp,
                0.0,
            ],
            [-kp, kp + kt - omega * omega * self.sleeper_mass, -kc],
            [0.0, -kc, kt + self.foundation_stiffness],
        ];
        det3(&d)
    }
}

fn det3(d: &[[f64; 3]; 3]) -> f64 {
    d[0][0] * (d[1][1] * d[2][2] - d[1][2] * d[2][1])
        - d[0][1] * (d[1][0] * d[2][2] - d[1][2] * d[2][0])
        + d[0][2] * (d[1][0] * d[2][1] - d[1][1] * d[2][0])
}
