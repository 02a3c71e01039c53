//! The description of a 3D model that the mesh generator and the track builder produce and the
//! explicit solver reads: the structured grid, a material per element (or void), and the
//! condition on each of the six faces of the box.

use super::grid::Grid;
use crate::error::ParameterError;
use crate::physics::soil::Material;

/// A material of the 3D model: elastic constants and Rayleigh damping C = alpha M + beta K.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FemMaterial {
    /// E, nu, rho (the hysteretic `damping` is not used).
    pub elastic: Material,
    /// Mass-proportional damping alpha (1/s).
    pub alpha: f64,
    /// Stiffness-proportional damping beta (s).
    pub beta: f64,
    /// Which part of K the beta term damps.
    pub stiffness_damping: StiffnessDamping,
}

/// The part of the stiffness that the beta term of the Rayleigh damping acts on
/// (`[fem] stiffness_damping`: "full" or "shear").
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Deserialize, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum StiffnessDamping {
    /// C = alpha M + beta K (eq. 6.7, the thesis).
    #[default]
    Full,
    /// C = alpha M + beta (K - lambda V b b^T): the beta term damps everything but the
    /// element's mean dilatation (its stiff volumetric mode; the other volumetric parts are
    /// relieved by the incompatible modes and have the shear scale). In a nearly
    /// incompressible soil (nu 0.49-0.498) the element's highest frequency is a P-wave mode
    /// about c_p / c_s = 8-16 times above the shear modes,
    /// and beta K damps it so heavily that the stable step (eq. 6.5) falls 5-10 times; this
    /// variant keeps the shear damping of the thesis and leaves the P waves damped by alpha
    /// only (see docs/fem.md).
    Shear,
}

impl FemMaterial {
    /// Rayleigh coefficients for the damping ratio `xi` at the two frequencies `f1`, `f2`
    /// (Hz): alpha = 2 xi w1 w2 / (w1 + w2), beta = 2 xi / (w1 + w2), w = 2 pi f (eq. 6.8-6.9).
    pub fn with_damping_ratio(elastic: Material, xi: f64, f1: f64, f2: f64) -> Self {
        let (w1, w2) = (
            2.0 * std::f64::consts::PI * f1,
            2.0 * std::f64::consts::PI * f2,
        );
        Self {
            elastic,
            alpha: 2.0 * xi * w1 * w2 / (w1 + w2),
            beta: 2.0 * xi / (w1 + w2),
            stiffness_damping: StiffnessDamping::Full,
        }
    }

    /// Undamped.
    pub fn undamped(elastic: Material) -> Self {
        Self {
            elastic,
            alpha: 0.0,
            beta: 0.0,
            stiffness_damping: StiffnessDamping::Full,
        }
    }
}

/// The condition on one face of the box. A case file names the two that `[fem] base` and
/// `sides` take: "fixed" and "absorbing".
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Deserialize, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Face {
    /// Traction free.
    #[serde(skip_deserializing)]
    Free,
    /// All displacements zero (a fixed base).
    Fixed,
    /// Normal displacement zero, tangential free (a symmetry plane, a roller).
    #[serde(skip_deserializing)]
    Roller,
    /// Lysmer-Kuhlemeyer dashpots: rho c_p normal and rho c_s tangential per unit area.
    Absorbing,
}

/// Conditions on the six faces.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Faces {
    pub x_min: Face,
    pub x_max: Face,
    /// The symmetry plane of the half model: `Roller`.
    pub y_min: Face,
    pub y_max: Face,
    /// The ground surface: `Free`.
    pub z_min: Face,
    /// The base.
    pub z_max: Face,
}

impl Faces {
    /// The same condition on all six faces.
    pub fn all(face: Face) -> Self {
        Self {
            x_min: face,
            x_max: face,
            y_min: face,
            y_max: face,
            z_min: face,
            z_max: face,
        }
    }
}

/// The element material of empty space (air beside an embankment): no stiffness, no mass;
/// nodes touching only void elements are held at rest.
pub const VOID: u16 = u16::MAX;

/// The model: grid, one material per element, face conditions.
#[derive(Debug, Clone, PartialEq)]
pub struct Model {
    pub grid: Grid,
    pub materials: Vec<FemMaterial>,
    /// Index into `materials` of each element (in `Grid::element` order), or [`VOID`].
    pub element_material: Vec<u16>,
    pub faces: Faces,
}

impl Model {
    /// Checks that every element has a material that exists (or is void) and that at least
    /// one element is not void.
    pub fn check(&self) -> Result<(), ParameterError> {
        let count = self.grid.element_count();
        if self.element_material.len() != count {
            return Err(ParameterError::new(
                "element_material",
                self.element_material.len() as f64,
                format!("needs one material per element ({count})"),
            ));
        }
        if let Some(&m) = self
            .element_material
            .iter()
            .find(|&&m| m != VOID && m as usize >= self.materials.len())
        {
            return Err(ParameterError::new(
                "element_material",
                m as f64,
                "names a material that does not exist",
            ));
        }
        if self.element_material.iter().all(|&m| m == VOID) {
            return Err(ParameterError::new(
                "element_material",
                0.0,
                "every element is void: the model has no material",
            ));
        }
        Ok(())
    }
}
