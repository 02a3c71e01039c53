//! Slab track, thesis eq. 4.2: rail and slab, two Euler-Bernoulli beams coupled by the railpad.

use num_complex::Complex64 as C64;

use crate::error::{non_negative, positive, ParameterError};

/// A slab track.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct SlabTrack {
    /// EI_r, both rails (N m2).
    pub rail_bending_stiffness: f64,
    /// m_r, both rails (kg/m).
    pub rail_mass: f64,
    /// k_p, per metre of track (N/m2).
    pub railpad_stiffness: f64,
    /// c_p, per metre of track (N s/m2); acts in the receptance only, not in the undamped
    /// dispersion relation.
    pub railpad_damping: f64,
    /// EI_s of the slab (N m2); E_s (2b) h^3 / 12 for a rectangular slab, see also
    /// [`SlabTrack::layered_slab`].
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

    /// A slab of bonded layers, top to bottom, each `(height, youngs_modulus, density)`
    /// (m, Pa, kg/m3) and 2b wide (b = `half_width`, m), acting as one composite Euler beam (the
    /// layers fully bonded, plane sections plane): returns (EI_s, m_s) in (N m2, kg/m) with
    /// A_i = 2b h_i, I_i = 2b h_i^3 / 12, the neutral axis at the modulus-weighted centroid
    /// z_n = sum E_i A_i z_i / sum E_i A_i (z_i the centre of layer i),
    /// EI_s = sum E_i (I_i + A_i (z_i - z_n)^2) and m_s = sum rho_i A_i. For example the thesis'
    /// Table 5.4 slab: 0.54 m of concrete on a 0.33 m hydraulically bonded layer. One layer
    /// gives [`Self::rectangular_slab`]. The values are taken as given (the caller validates
    /// them); no layers give (0, 0).
    pub fn layered_slab(layers: &[(f64, f64, f64)], half_width: f64) -> (f64, f64) {
        if layers.is_empty() {
            return (0.0, 0.0);
        }
        let w = 2.0 * half_width;
        // Centre depth of each layer below the top.
        let centres: Vec<f64> = layers
            .iter()
            .scan(0.0, |top, &(h, _, _)| {
                let z = *top + 0.5 * h;
                *top += h;
                Some(z)
            })
            .collect();
        let ea: f64 = layers.iter().map(|&(h, e, _)| e * w * h).sum();
        let ea_z: f64 = layers
            .iter()
            .zip(&centres)
            .map(|(&(h, e, _), z)| e * w * h * z)
            .sum();
        let z_n = ea_z / ea;
        let ei = layers
            .iter()
            .zip(&centres)
            .map(|(&(h, e, _), z)| e * w * (h.powi(3) / 12.0 + h * (z - z_n).powi(2)))
            .sum();
        let m = layers.iter().map(|&(h, _, rho)| rho * w * h).sum();
        (ei, m)
    }

    /// Checks every parameter: stiffnesses and masses > 0; damping and foundation >= 0.
    /// Then each within its range of the trusted domain ([`crate::domain::TRACK`]).
    pub fn validate(&self) -> Result<(), ParameterError> {
        positive("rail_bending_stiffness", self.rail_bending_stiffness)?;
        positive("rail_mass", self.rail_mass)?;
        positive("railpad_stiffness", self.railpad_stiffness)?;
        non_negative("railpad_damping", self.railpad_damping)?;
        positive("slab_bending_stiffness", self.slab_bending_stiffness)?;
        positive("slab_mass", self.slab_mass)?;
        non_negative("foundation_stiffness", self.foundation_stiffness)?;
        crate::domain::check_track(&[
            ("rail_bending_stiffness", self.rail_bending_stiffness),
            ("rail_mass", self.rail_mass),
            ("railpad_stiffness", self.railpad_stiffness),
            ("railpad_damping", self.railpad_damping),
            ("slab_bending_stiffness", self.slab_bending_stiffness),
            ("slab_mass", self.slab_mass),
            ("foundation_stiffness", self.foundation_stiffness),
        ])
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

    /// Rail receptance of eq. 4.2 (m/N per m), see [`super::Track::rail_receptance`]:
    /// d11 = EI_r k1^4 + k_p* - omega^2 m_r, d22 = EI_s k1^4 + k_p* - omega^2 m_s + k_f + k_eq,
    /// d12 = -k_p*, k_p* = k_p + i omega c_p; H = d22 / (d11 d22 - k_p*^2), with the determinant
    /// expanded as a_r a_s + k_p* (a_r + a_s) (a_r = d11 - k_p*, a_s = d22 - k_p*) so that the
    /// k_p*^2 terms do not cancel at low wavenumber and frequency.
    pub(super) fn rail_receptance(&self, k1: f64, omega: f64, ground: C64) -> C64 {
        let (kp, a_r, a_s) = self.rows(k1, omega, ground);
        (a_s + kp) / (a_r * a_s + kp * (a_r + a_s))
    }

    /// The slab's displacement per unit rail force: the rail row gives
    /// u_slab = k_p* u_rail / (a_s + k_p*), so H_ground = k_p* / (a_r a_s + k_p* (a_r + a_s)).
    pub(super) fn ground_receptance(&self, k1: f64, omega: f64, ground: C64) -> C64 {
        let (kp, a_r, a_s) = self.rows(k1, omega, ground);
        kp / (a_r * a_s + kp * (a_r + a_s))
    }

    /// (k_p*, a_r, a_s): the damped pad, the rail's and the slab's own dynamic stiffness
    /// (EI k1^4 - omega^2 m, the slab's with the ground and the foundation spring).
    fn rows(&self, k1: f64, omega: f64, ground: C64) -> (C64, C64, C64) {
        let x = k1.powi(4);
        let w2 = omega * omega;
        let kp = C64::new(self.railpad_stiffness, omega * self.railpad_damping);
        let a_r = C64::from(self.rail_bending_stiffness * x - w2 * self.rail_mass);
        let a_s = ground
            + (self.slab_bending_stiffness * x - w2 * self.slab_mass)
            + self.foundation_stiffness;
        (kp, a_r, a_s)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rel(a: f64, b: f64) -> f64 {
        (a / b - 1.0).abs()
    }

    #[test]
    fn one_layer_split_in_two_is_the_rectangular_slab() {
        let (h, e, rho, b) = (0.35, 30e9, 2500.0, 1.25);
        let (ei1, m1) = SlabTrack::rectangular_slab(e, rho, h, b);
        let (ei2, m2) = SlabTrack::layered_slab(&[(0.5 * h, e, rho), (0.5 * h, e, rho)], b);
        let (ei3, m3) = SlabTrack::layered_slab(&[(h, e, rho)], b);
        // A handful of roundings apart.
        assert!(
            rel(ei2, ei1) < 1e-12 && rel(m2, m1) < 1e-12,
            "{ei2} {ei1} {m2} {m1}"
        );
        assert!(rel(ei3, ei1) < 1e-12 && rel(m3, m1) < 1e-12);
        assert_eq!(SlabTrack::layered_slab(&[], b), (0.0, 0.0));
    }

    #[test]
    fn two_materials_by_the_transformed_section() {
        // Thesis Table 5.4: 0.54 m of concrete (34 GPa) on a 0.33 m hydraulically bonded layer
        // (5 GPa), both 2400 kg/m3, 2b = 2.5 m. By hand, transforming the lower layer into
        // concrete (width 2.5 x 5/34): areas 1.35 and 0.121324 m2 at depths 0.27 and 0.705 m,
        // neutral axis 0.3058696 m; EI = 34e9 x (2.5 x 0.54^3 / 12 + 1.35 x 0.0358696^2
        // + 0.367647 x 0.33^3 / 12 + 0.121324 x 0.3991304^2) = 1.868994e9 N m2, in exact
        // rational arithmetic 42986863125 / 23; m = 2400 x 2.5 x 0.87 = 5220 kg/m.
        let (ei, m) = SlabTrack::layered_slab(&[(0.54, 34e9, 2400.0), (0.33, 5e9, 2400.0)], 1.25);
        assert!(rel(ei, 42_986_863_125.0 / 23.0) < 1e-12, "{ei}");
        assert!(rel(m, 5220.0) < 1e-14, "{m}");
    }
}
