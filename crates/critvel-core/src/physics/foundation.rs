//! What carries the track in the frequency-domain method (thesis ch. 5): a layered soil,
//! coupled through its equivalent stiffness k_eq(k1, omega) (eq. 4.3) computed from thin-layer
//! Green's functions, or a Winkler bed (the classic beam on an elastic foundation, for checks)
//! of constant stiffness and viscous damping.

use num_complex::Complex64 as C64;

use super::soil::equivalent_stiffness::{equivalent_stiffness, strip_panels};
use super::soil::thin_layer::ThinLayerSoil;
use crate::error::{non_negative, positive, ParameterError};

/// Relative accuracy of one k_eq evaluation (the k2 quadrature of eq. 4.3).
const QUADRATURE_TOLERANCE: f64 = 1e-5;

/// The ground under the track.
#[derive(Debug, Clone, PartialEq)]
pub enum Foundation {
    /// A layered soil under a contact strip.
    Soil(SoilFoundation),
    /// A beam-on-elastic-foundation bed.
    Winkler(WinklerFoundation),
}

/// A layered soil loaded through a strip of half-width b (the track's contact with the
/// ground: the ballast's effective width for a ballasted track, the slab's for a slab).
#[derive(Debug, Clone, PartialEq)]
pub struct SoilFoundation {
    soil: ThinLayerSoil,
    contact_half_width: f64,
}

/// A Winkler bed: k + i omega c per metre of track.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WinklerFoundation {
    /// Stiffness (N/m per m), > 0.
    pub stiffness: f64,
    /// Viscous damping (N s/m per m), >= 0.
    pub viscous_damping: f64,
}

impl WinklerFoundation {
    /// A validated Winkler bed.
    pub fn new(stiffness: f64, viscous_damping: f64) -> Result<Self, ParameterError> {
        positive("stiffness", stiffness)?;
        non_negative("viscous_damping", viscous_damping)?;
        Ok(Self {
            stiffness,
            viscous_damping,
        })
    }
}

impl SoilFoundation {
    /// The thin-layer soil `soil` under a strip of half-width `contact_half_width` (m).
    pub fn new(soil: ThinLayerSoil, contact_half_width: f64) -> Result<Self, ParameterError> {
        positive("contact_half_width", contact_half_width)?;
        Ok(Self {
            soil,
            contact_half_width,
        })
    }

    /// Radial wavenumbers (rad/m) where u_zz(k, omega) varies sharply: k_s, k_p and the
    /// Rayleigh wavenumber of every material, and a 10 % geometric band over the range of
    /// surface-wave poles, omega / (1.1 max V_s) to omega / (0.8 min V_s).
    pub(crate) fn features(&self, omega: f64) -> Vec<f64> {
        let w = omega.abs();
        if w == 0.0 {
            return Vec::new();
        }
        let mut out = Vec::new();
        let (mut vs_min, mut vs_max) = (f64::INFINITY, 0.0_f64);
        for m in self.soil.materials() {
            let vs = m.shear_wave_speed();
            vs_min = vs_min.min(vs);
            vs_max = vs_max.max(vs);
            out.extend([w / vs, w / m.p_wave_speed(), w / m.rayleigh_wave_speed()]);
        }
        let (lo, hi) = (w / (1.1 * vs_max), w / (0.8 * vs_min));
        out.extend(std::iter::successors(Some(lo), |k| Some(k * 1.1)).take_while(|&k| k < hi));
        out
    }

    /// The work of one k_eq evaluation at (`k1` rad/m, `omega` rad/s), for cost estimates:
    /// the panels of its k2 quadrature (eq. 4.3; each 15 points or more) and the thin
    /// sublayers of one solve, the most over the quadrature's path (its start, its features
    /// and its end). Their product is proportional to the run time within a factor of a few.
    pub fn evaluation_work(&self, k1: f64, omega: f64) -> (usize, usize) {
        self.quadrature_work(&self.soil, k1, omega, f64::INFINITY)
    }

    /// The work of one strip-field evaluation (the ground's displacement at points up to
    /// `reach` m from the track centre, thin sublayers at least `per_wavelength` per
    /// wavelength) at (`k1` rad/m, `omega` rad/s), for cost estimates: its k2 panels (none
    /// wider than 2 pi / (reach + b), the points' phase) and the sublayers of one solve, as
    /// [`Self::evaluation_work`] counts them.
    pub fn field_work(
        &self,
        k1: f64,
        omega: f64,
        reach: f64,
        per_wavelength: f64,
    ) -> (usize, usize) {
        let widest = 2.0 * std::f64::consts::PI / (reach + self.contact_half_width);
        self.quadrature_work(&self.soil.at_least(per_wavelength), k1, omega, widest)
    }

    /// The panels of a k2 quadrature (none wider than `widest` rad/m) on `soil` and the most
    /// thin sublayers of one solve over its path (its start, its features and its end).
    fn quadrature_work(
        &self,
        soil: &ThinLayerSoil,
        k1: f64,
        omega: f64,
        widest: f64,
    ) -> (usize, usize) {
        let features = self.features(omega);
        let (breaks, big) = strip_panels(k1, self.contact_half_width, &features, widest);
        let sublayers = features
            .iter()
            .chain([k1, big].iter())
            .map(|&k| soil.sublayer_count(k.max(k1), omega))
            .max()
            .unwrap_or(1);
        (breaks.len() - 1, sublayers)
    }

    /// The thin-layer soil.
    pub fn soil(&self) -> &ThinLayerSoil {
        &self.soil
    }

    /// Half-width of the contact strip (m).
    pub fn contact_half_width(&self) -> f64 {
        self.contact_half_width
    }
}

impl Foundation {
    /// The ground's stiffness under the track, k_eq(k1, omega) (N/m per m), at wavenumber
    /// `k1` (rad/m) and angular frequency `omega` (rad/s); k_eq(-k1, -omega) = conj k_eq(k1,
    /// omega). For a soil, k1 = omega = 0 is singular (k_eq -> 0) and gives 0.
    pub fn equivalent_stiffness(&self, k1: f64, omega: f64) -> C64 {
        match self {
            Foundation::Winkler(w) => C64::new(w.stiffness, omega * w.viscous_damping),
            Foundation::Soil(s) => {
                if k1 == 0.0 && omega == 0.0 {
                    return C64::new(0.0, 0.0);
                }
                let k = equivalent_stiffness(
                    |k| s.soil.surface_displacement(k, omega.abs()),
                    k1.abs(),
                    s.contact_half_width,
                    &s.features(omega),
                    QUADRATURE_TOLERANCE,
                );
                if omega < 0.0 {
                    k.conj()
                } else {
                    k
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::physics::soil::{Layer, Material, Profile};

    fn soil() -> Foundation {
        let m = Material::new(40e6, 0.35, 1900.0, 0.05).unwrap();
        let hs = Material::new(90e6, 0.4, 2000.0, 0.05).unwrap();
        let p = Profile::new(vec![Layer::new(2.0, m).unwrap()], hs);
        let tls = ThinLayerSoil::new(&p, 8.0).unwrap();
        Foundation::Soil(SoilFoundation::new(tls, 1.5).unwrap())
    }

    #[test]
    fn soil_stiffness_is_hermitian_varies_with_k1_and_is_damped() {
        let f = soil();
        let omega = 2.0 * std::f64::consts::PI * 8.0;
        let a = f.equivalent_stiffness(0.4, omega);
        let b = f.equivalent_stiffness(-0.4, -omega);
        assert!((b - a.conj()).norm() < 1e-12 * a.norm(), "{a} {b}");
        assert!(a.im > 0.0, "positive damping for omega > 0: {a}");
        let c = f.equivalent_stiffness(1.2, omega);
        assert!((c - a).norm() > 0.05 * a.norm(), "varies with k1: {a} {c}");
    }

    #[test]
    fn winkler_bed_is_a_spring_and_dashpot() {
        let w = Foundation::Winkler(WinklerFoundation::new(40e6, 1e5).unwrap());
        assert_eq!(w.equivalent_stiffness(3.0, 2.0), C64::new(40e6, 2e5));
        assert!(WinklerFoundation::new(-1.0, 0.0).is_err());
    }
}
