//! The layered soil: isotropic elastic materials (thesis eq. 2.1-2.3), horizontally layered
//! profiles over a half-space, and their Rayleigh-wave dispersion ([`dispersion`]).

pub mod dispersion;
pub mod equivalent_stiffness;
pub mod modulus_reduction;
pub mod rayleigh;
pub mod strain;
pub mod strip_field;
pub mod thin_layer;

use num_complex::Complex64 as C64;

use crate::domain;
use crate::error::{non_negative, positive, ParameterError};

/// An isotropic linear elastic material.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Material {
    /// Young's modulus E (Pa).
    pub youngs_modulus: f64,
    /// Poisson's ratio nu (-), 0 <= nu < 0.5.
    pub poisson_ratio: f64,
    /// Mass density rho (kg/m3).
    pub density: f64,
    /// Hysteretic damping ratio xi (-), used by the frequency-domain methods; 0 <= xi < 0.5.
    pub damping: f64,
}

impl Material {
    /// A material from E (Pa), nu, rho (kg/m3) and the hysteretic damping ratio.
    ///
    /// Poisson's ratio is restricted to [0, 0.5): negative values do not occur in soils and
    /// 0.5 (incompressible) has no finite P-wave speed.
    pub fn new(
        youngs_modulus: f64,
        poisson_ratio: f64,
        density: f64,
        damping: f64,
    ) -> Result<Self, ParameterError> {
        positive("youngs_modulus", youngs_modulus)?;
        check_poisson(poisson_ratio)?;
        positive("density", density)?;
        non_negative("damping", damping)?;
        if damping >= 0.5 {
            return Err(ParameterError::new("damping", damping, "must be < 0.5"));
        }
        Ok(Self {
            youngs_modulus,
            poisson_ratio,
            density,
            damping,
        })
    }

    /// A material from its shear-wave speed V_s (m/s): E = 2 (1 + nu) rho V_s^2 (eq. 2.2).
    pub fn from_shear_wave_speed(
        shear_wave_speed: f64,
        poisson_ratio: f64,
        density: f64,
        damping: f64,
    ) -> Result<Self, ParameterError> {
        positive("shear_wave_speed", shear_wave_speed)?;
        check_poisson(poisson_ratio)?;
        positive("density", density)?;
        let e = 2.0 * (1.0 + poisson_ratio) * density * shear_wave_speed * shear_wave_speed;
        Self::new(e, poisson_ratio, density, damping)
    }

    /// Shear modulus G = E / (2 (1 + nu)) (Pa).
    pub fn shear_modulus(&self) -> f64 {
        self.youngs_modulus / (2.0 * (1.0 + self.poisson_ratio))
    }

    /// Lamé's first parameter lambda = E nu / ((1 + nu)(1 - 2 nu)) (Pa).
    pub fn lame_lambda(&self) -> f64 {
        let nu = self.poisson_ratio;
        self.youngs_modulus * nu / ((1.0 + nu) * (1.0 - 2.0 * nu))
    }

    /// Complex Lamé constants with hysteretic damping, thesis eq. 5.5-5.6 with xi_p = xi_s = xi:
    /// lambda* = lambda (1 + 2 i xi sgn omega), mu* = mu (1 + 2 i xi sgn omega). The sign keeps
    /// u(-k, -omega) = conj u(k, omega), so that time histories are real.
    pub fn damped_lame(&self, omega: f64) -> (C64, C64) {
        // sgn 0 = 0 (f64::signum would give 1 for +0): the static moduli are real.
        let sign = if omega > 0.0 {
            1.0
        } else if omega < 0.0 {
            -1.0
        } else {
            0.0
        };
        let f = C64::new(1.0, 2.0 * self.damping * sign);
        (self.lame_lambda() * f, self.shear_modulus() * f)
    }

    /// Compression-wave speed V_p (m/s), thesis eq. 2.1.
    pub fn p_wave_speed(&self) -> f64 {
        let nu = self.poisson_ratio;
        (self.youngs_modulus * (1.0 - nu) / (self.density * (1.0 + nu) * (1.0 - 2.0 * nu))).sqrt()
    }

    /// Shear-wave speed V_s (m/s), thesis eq. 2.2.
    pub fn shear_wave_speed(&self) -> f64 {
        (self.shear_modulus() / self.density).sqrt()
    }

    /// Rayleigh-wave speed V_R (m/s) of a half-space of this material: the exact root of the
    /// Rayleigh equation ([`rayleigh::rayleigh_speed_ratio`]), not the approximation eq. 2.3.
    pub fn rayleigh_wave_speed(&self) -> f64 {
        rayleigh::rayleigh_speed_ratio(self.poisson_ratio) * self.shear_wave_speed()
    }

    /// Checks the material against the trusted domain ([`crate::domain`]): E, nu, rho and the
    /// damping ratio each within its range (a case file's soil layer is held to the same).
    pub fn check_domain(&self) -> Result<(), ParameterError> {
        domain::MODULUS.check("youngs_modulus", self.youngs_modulus)?;
        check_domain_but_stiffness(self.poisson_ratio, self.density, self.damping)
    }

    /// [`Material::new`] for an input: each value first held to the trusted domain, with the
    /// message a case file's layer gets (so that nu = 0.5 reads as outside the range, as
    /// there).
    pub fn new_in_domain(
        youngs_modulus: f64,
        poisson_ratio: f64,
        density: f64,
        damping: f64,
    ) -> Result<Self, ParameterError> {
        domain::MODULUS.check("youngs_modulus", youngs_modulus)?;
        check_domain_but_stiffness(poisson_ratio, density, damping)?;
        Self::new(youngs_modulus, poisson_ratio, density, damping)
    }

    /// [`Material::from_shear_wave_speed`] for an input, as [`Material::new_in_domain`].
    pub fn from_shear_wave_speed_in_domain(
        shear_wave_speed: f64,
        poisson_ratio: f64,
        density: f64,
        damping: f64,
    ) -> Result<Self, ParameterError> {
        domain::SHEAR_WAVE_SPEED.check("shear_wave_speed", shear_wave_speed)?;
        check_domain_but_stiffness(poisson_ratio, density, damping)?;
        Self::from_shear_wave_speed(shear_wave_speed, poisson_ratio, density, damping)
    }
}

/// nu, rho and the damping ratio within the trusted domain.
fn check_domain_but_stiffness(nu: f64, density: f64, damping: f64) -> Result<(), ParameterError> {
    domain::POISSON.check("poisson_ratio", nu)?;
    domain::DENSITY.check("density", density)?;
    domain::HYSTERETIC_DAMPING.check("damping", damping)
}

fn check_poisson(nu: f64) -> Result<(), ParameterError> {
    if nu.is_finite() && (0.0..0.5).contains(&nu) {
        Ok(())
    } else {
        Err(ParameterError::new(
            "poisson_ratio",
            nu,
            "must be >= 0 and < 0.5 (0.5 is incompressible: no finite P-wave speed)",
        ))
    }
}

/// A soil layer of finite thickness.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Layer {
    /// Thickness h (m), > 0.
    pub thickness: f64,
    /// The layer's material.
    pub material: Material,
}

impl Layer {
    /// A layer of `thickness` (m) of `material`.
    pub fn new(thickness: f64, material: Material) -> Result<Self, ParameterError> {
        positive("thickness", thickness)?;
        Ok(Self {
            thickness,
            material,
        })
    }

    /// Checks the layer against the trusted domain ([`crate::domain`]): its thickness and its
    /// material.
    pub fn check_domain(&self) -> Result<(), ParameterError> {
        domain::LAYER_THICKNESS.check("thickness", self.thickness)?;
        self.material.check_domain()
    }
}

/// A horizontally layered soil: finite layers, top to bottom, over a homogeneous half-space.
#[derive(Debug, Clone, PartialEq)]
pub struct Profile {
    layers: Vec<Layer>,
    half_space: Material,
}

impl Profile {
    /// A profile of `layers` (top first; may be empty) over `half_space`.
    pub fn new(layers: Vec<Layer>, half_space: Material) -> Self {
        Self { layers, half_space }
    }

    /// Checks every layer and the half-space against the trusted domain ([`crate::domain`]);
    /// the error names the layer (`layer 2: density`, `half-space: poisson_ratio`).
    pub fn check_domain(&self) -> Result<(), ParameterError> {
        for (i, layer) in self.layers.iter().enumerate() {
            layer
                .check_domain()
                .map_err(|e| e.within(&format!("layer {}", i + 1)))?;
        }
        self.half_space
            .check_domain()
            .map_err(|e| e.within("half-space"))
    }

    /// A homogeneous half-space.
    pub fn half_space(material: Material) -> Self {
        Self::new(Vec::new(), material)
    }

    /// The finite layers, top first.
    pub fn layers(&self) -> &[Layer] {
        &self.layers
    }

    /// The half-space under the layers.
    pub fn half_space_material(&self) -> &Material {
        &self.half_space
    }

    /// All materials, top first, the half-space last.
    pub fn materials(&self) -> impl Iterator<Item = &Material> {
        self.layers
            .iter()
            .map(|l| &l.material)
            .chain(std::iter::once(&self.half_space))
    }

    /// The same profile with Poisson's ratio `nu` in every layer and the half-space (the
    /// thesis' saturation study, §4.4.7: only nu changes, E and rho stay).
    pub fn with_poisson_ratio(&self, nu: f64) -> Result<Self, ParameterError> {
        let set = |m: &Material| Material::new(m.youngs_modulus, nu, m.density, m.damping);
        let layers = self
            .layers
            .iter()
            .map(|l| {
                Ok(Layer {
                    thickness: l.thickness,
                    material: set(&l.material)?,
                })
            })
            .collect::<Result<_, ParameterError>>()?;
        Ok(Self::new(layers, set(&self.half_space)?))
    }

    /// Depth of the top of the half-space (m): the sum of the layer thicknesses.
    pub fn depth(&self) -> f64 {
        self.layers.iter().map(|l| l.thickness).sum()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wave_speeds_follow_eq_2_1_and_2_2() {
        // E = 2 (1 + nu) rho Vs^2 with Vs = 100 m/s, nu = 1/3: Vp / Vs = sqrt(2(1-nu)/(1-2nu)) = 2.
        let m = Material::from_shear_wave_speed(100.0, 1.0 / 3.0, 2000.0, 0.0).unwrap();
        assert!((m.shear_wave_speed() - 100.0).abs() < 1e-10);
        assert!((m.p_wave_speed() - 200.0).abs() < 1e-9);
        assert!(
            (m.lame_lambda() + 2.0 * m.shear_modulus() - 2000.0 * 200.0_f64.powi(2)).abs() < 1e-3
        );
    }

    #[test]
    fn rejects_inadmissible_materials_naming_the_key() {
        let e = Material::new(30e6, 0.5, 2000.0, 0.0).unwrap_err();
        assert_eq!(e.name, "poisson_ratio");
        assert_eq!(
            Material::new(-1.0, 0.3, 2000.0, 0.0).unwrap_err().name,
            "youngs_modulus"
        );
        assert_eq!(
            Material::new(1e6, 0.3, 0.0, 0.0).unwrap_err().name,
            "density"
        );
        assert_eq!(
            Material::new(1e6, f64::NAN, 1.0, 0.0).unwrap_err().name,
            "poisson_ratio"
        );
        assert_eq!(
            Layer::new(0.0, Material::new(1e6, 0.3, 1.0, 0.0).unwrap())
                .unwrap_err()
                .name,
            "thickness"
        );
    }
}
