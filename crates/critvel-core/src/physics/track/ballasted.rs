//! Ballasted track, thesis eq. 4.1 (after Costa et al. 2015).
//!
//! Degrees of freedom rail, sleeper and ballast bottom. The ballast is a 1D rod of height h_b
//! and area 2 b alpha per metre, whose dynamic stiffness is
//! `E A kappa [[cot(kappa h_b), -1/sin(kappa h_b)], [-1/sin(kappa h_b), cot(kappa h_b)]]`
//! (kappa = omega / V_b): symmetric with equal diagonal entries. The thesis prints the (3,3)
//! entry of eq. 4.1 as -E A kappa cot(kappa h_b) + k_eq; that minus sign is a slip (with it
//! the Profile 3 curves do not cross at all, see docs/dispersion.md), and the (3,3) entry here
//! is + E A kappa cot(kappa h_b) + k_f + k_eq.

use num_complex::Complex64 as C64;

use crate::error::{non_negative, positive, ParameterError};

/// A ballasted track: rail (Euler beam) on railpads on sleepers (distributed mass) on a
/// ballast column of height h_b, optionally on a constant foundation spring.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct BallastedTrack {
    /// EI_r, both rails (N m2).
    pub rail_bending_stiffness: f64,
    /// m_r, both rails (kg/m).
    pub rail_mass: f64,
    /// k_p, per metre of track (N/m per m = N/m2).
    pub railpad_stiffness: f64,
    /// c_p, per metre of track (N s/m2); acts in the receptance only, not in the undamped
    /// dispersion relation.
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
    /// xi_b, hysteretic damping ratio of the ballast (-), 0 <= xi_b < 0.5: the receptance uses
    /// E_b* = E_b (1 + 2 i xi_b sgn omega) (thesis eq. 5.5-5.6); not used by the undamped
    /// dispersion relation.
    pub ballast_damping: f64,
}

impl BallastedTrack {
    /// The load-spread factor alpha of eq. 4.1 where none is given: the thesis leaves it
    /// undefined; 0.5, as in the open peers.
    pub const DEFAULT_ALPHA: f64 = 0.5;

    /// Checks every parameter: stiffnesses, masses and lengths > 0; damping and foundation >= 0;
    /// the ballast damping ratio < 0.5.
    /// Then each within its range of the trusted domain ([`crate::domain::TRACK`]).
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
        non_negative("ballast_damping", self.ballast_damping)?;
        if self.ballast_damping >= 0.5 {
            return Err(ParameterError::new(
                "ballast_damping",
                self.ballast_damping,
                "must be < 0.5",
            ));
        }
        crate::domain::check_track(&[
            ("rail_bending_stiffness", self.rail_bending_stiffness),
            ("rail_mass", self.rail_mass),
            ("railpad_stiffness", self.railpad_stiffness),
            ("railpad_damping", self.railpad_damping),
            ("sleeper_mass", self.sleeper_mass),
            ("ballast_height", self.ballast_height),
            ("ballast_youngs_modulus", self.ballast_youngs_modulus),
            ("ballast_density", self.ballast_density),
            ("half_width", self.half_width),
            ("ballast_alpha", self.ballast_alpha),
            ("foundation_stiffness", self.foundation_stiffness),
            ("ballast_damping", self.ballast_damping),
        ])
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

    /// Rail receptance of eq. 4.1 (m/N per m), see [`super::Track::rail_receptance`].
    ///
    /// With k_p* = k_p + i omega c_p, E_b* = E_b (1 + 2 i xi_b sgn omega), z = kappa h_b =
    /// omega h_b sqrt(rho_b / E_b*), S = E_b* A / h_b (A = 2 b alpha), F = k_f + k_eq, the
    /// column terms are K_t = S z cot z and K_c = S z / sin z. The unit load on the rail row
    /// gives u_rail = C11 / det, C11 = (k_p* + K_t - omega^2 m_s)(K_t + F) - K_c^2. Both are
    /// multiplied by sigma = sin(z) / z, which removes the cot / csc poles and every division
    /// by sin z, and K_t^2 - K_c^2 = -(S z)^2 is used exactly, so that with
    /// mu = -omega^2 m_s, a_r = EI_r k1^4 - omega^2 m_r,
    ///
    /// ```text
    /// B = (K_t + F) sigma = S cos z + F sigma,
    /// Q = (K_t F - (S z)^2) sigma = S (F cos z - S z sin z),
    /// C11 sigma = (k_p* + mu) B + Q,   det sigma = a_r C11 sigma + k_p* (mu B + Q),
    /// ```
    ///
    /// a ratio of forms linear in (cos z, sin z / z). At z = 0 they are (1, 1): the static
    /// limit is the rail on the series springs k_p, E_b A / h_b and F, with no 0/0.
    pub(super) fn rail_receptance(&self, k1: f64, omega: f64, ground: C64) -> C64 {
        let (c11, det, _) = self.rail_row(k1, omega, ground);
        c11 / det
    }

    /// The ballast bottom's displacement per unit rail force: the cofactor of the ballast row,
    /// k_p* K_c, over the determinant, both times sigma (K_c sigma = S), so
    /// H_ground = k_p* S / (det sigma) (with the common factor of [`scaled_cos_sinc`] on both).
    pub(super) fn ground_receptance(&self, k1: f64, omega: f64, ground: C64) -> C64 {
        let kp = C64::new(self.railpad_stiffness, omega * self.railpad_damping);
        let (_, det, scale) = self.rail_row(k1, omega, ground);
        kp * self.column_stiffness(omega) * scale / det
    }

    /// S = E_b* A / h_b, the ballast column's static stiffness (damped).
    fn column_stiffness(&self, omega: f64) -> C64 {
        self.ballast_modulus(omega)
            * (2.0 * self.half_width * self.ballast_alpha / self.ballast_height)
    }

    /// E_b* = E_b (1 + 2 i xi_b sgn omega).
    fn ballast_modulus(&self, omega: f64) -> C64 {
        let sgn = if omega == 0.0 { 0.0 } else { omega.signum() };
        C64::new(
            self.ballast_youngs_modulus,
            2.0 * self.ballast_damping * self.ballast_youngs_modulus * sgn,
        )
    }

    /// (C11 sigma, det sigma) of [`Self::rail_receptance`], both times the factor
    /// e^{-|Im z|} of [`scaled_cos_sinc`], and that factor.
    fn rail_row(&self, k1: f64, omega: f64, ground: C64) -> (C64, C64, f64) {
        let w2 = omega * omega;
        let kp = C64::new(self.railpad_stiffness, omega * self.railpad_damping);
        let e = self.ballast_modulus(omega);
        let s = self.column_stiffness(omega);
        let z = omega * self.ballast_height * (self.ballast_density / e).sqrt();
        let (cos, sinc) = scaled_cos_sinc(z);
        let f = ground + self.foundation_stiffness;
        let mu = -w2 * self.sleeper_mass;
        let b = s * cos + f * sinc;
        let q = s * (f * cos - s * z * z * sinc);
        let c11 = (kp + mu) * b + q;
        let a_r = self.rail_bending_stiffness * k1.powi(4) - w2 * self.rail_mass;
        (c11, c11 * a_r + kp * (mu * b + q), (-z.im.abs()).exp())
    }
}

/// (cos z, sin(z) / z), both times the same factor e^{-|Im z|}: with
/// cos z = cos x cosh y - i sin x sinh y and sin z = sin x cosh y + i cos x sinh y
/// (z = x + i y), e^{-|y|} cosh y = (1 + e^{-2|y|}) / 2 and e^{-|y|} sinh y =
/// sgn(y) (1 - e^{-2|y|}) / 2, so nothing overflows at any |Im z| (a heavily damped column at
/// high frequency). sin(z) / z by its series 1 - z^2/6 + z^4/120 for |z| < 1e-4 (truncation
/// below 1e-24), so z = 0 gives (1, 1). Exactly odd / even under z -> -conj z.
fn scaled_cos_sinc(z: C64) -> (C64, C64) {
    let em = (-2.0 * z.im.abs()).exp_m1(); // e^{-2|y|} - 1, without cancellation at small y
    let ch = 1.0 + 0.5 * em;
    let sh = -0.5 * em * z.im.signum();
    let (sx, cx) = z.re.sin_cos();
    let cos = C64::new(cx * ch, -sx * sh);
    let sinc = if z.norm() < 1e-4 {
        let z2 = z * z;
        (1.0 - z2 / 6.0 + z2 * z2 / 120.0) * (-z.im.abs()).exp()
    } else {
        C64::new(sx * ch, cx * sh) / z
    };
    (cos, sinc)
}

fn det3(d: &[[f64; 3]; 3]) -> f64 {
    d[0][0] * (d[1][1] * d[2][2] - d[1][2] * d[2][1])
        - d[0][1] * (d[1][0] * d[2][2] - d[1][2] * d[2][0])
        + d[0][2] * (d[1][0] * d[2][1] - d[1][1] * d[2][0])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn scaled_cos_sinc_is_the_direct_one_times_exp_minus_abs_im() {
        // Direct complex cos / sin do not overflow at these |Im z|; the relative tolerance is a
        // few roundings of the exponentials and of the division.
        for z in [
            C64::new(0.7, 0.2),
            C64::new(3.0, -25.0),
            C64::new(-40.0, 12.5),
            C64::new(2e-4, -1e-4),
            C64::new(-3e-5, 2e-5), // series branch
            C64::new(9.9999e-5, 0.0),
        ] {
            let (c, s) = scaled_cos_sinc(z);
            let f = (-z.im.abs()).exp();
            let (c0, s0) = (z.cos() * f, z.sin() / z * f);
            assert!((c - c0).norm() < 1e-14 * c0.norm(), "{z}: {c} vs {c0}");
            assert!((s - s0).norm() < 1e-14 * s0.norm(), "{z}: {s} vs {s0}");
        }
        assert_eq!(
            scaled_cos_sinc(C64::new(0.0, 0.0)),
            (C64::new(1.0, 0.0), C64::new(1.0, 0.0))
        );
        // Far beyond the overflow of cosh (|Im z| > 710): still finite.
        let (c, s) = scaled_cos_sinc(C64::new(3000.0, -1500.0));
        assert!(c.is_finite() && s.is_finite() && c.norm() > 0.1);
    }
}
