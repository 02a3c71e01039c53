//! The errors of the 3D method: an input that breaks a rule (with the key, the value and the
//! rule), and the numerical failures of a run.

use crate::error::ParameterError;

/// Why a 3D model could not be built or run.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum FemError {
    /// A numeric input outside its admissible range: key, value and rule.
    #[error(transparent)]
    Parameter(#[from] ParameterError),
    /// An input that breaks a rule with no single number to show (an empty list, a name
    /// used twice, keys that exclude each other): `"{key} {rule}"`.
    #[error("{key} {rule}")]
    Input {
        /// The case-file key (`fem.layers`, `fem.receivers[2].name`).
        key: String,
        /// What is wrong, as a phrase that follows the key (`is empty: give ...`).
        rule: String,
    },
    /// An element size too coarse for the shortest shear wavelength of a material.
    #[error("{key} = {size} m cannot resolve {material}: its shear wavelength at fem.max_frequency = {max_frequency} Hz is {wavelength:.3} m, which needs elements of at most {allowed:.3} m ({per_wavelength} per wavelength)")]
    Unresolved {
        /// The size's key and value (m).
        key: String,
        size: f64,
        /// The layer or region whose material it cannot resolve.
        material: String,
        /// The highest frequency (Hz), the shear wavelength there (m), the largest element
        /// allowed (m) and the elements per wavelength asked for.
        max_frequency: f64,
        wavelength: f64,
        allowed: f64,
        per_wavelength: f64,
    },
    /// Two railpads' footprints (flexible sleepers) share a node (1-based pad index).
    #[error("railpad {pad}: its footprint shares a node with another")]
    SharedFootprint { pad: usize },
    /// A rigid body (an embedded sleeper) takes a node that another body holds or that
    /// does not exist.
    #[error("rigid body {body}: node {node} does not exist or is already in a body")]
    BodyNode { body: usize, node: usize },
    /// The static solution by conjugate gradients did not reach its tolerance.
    #[error("the static solution did not converge in {iterations} iterations (relative residual {residual:.3e}): is the model supported against rigid motion?")]
    NotConverged { iterations: usize, residual: f64 },
    /// The time integration became unstable.
    #[error(transparent)]
    Diverged(#[from] Diverged),
}

impl FemError {
    /// The same error located: a [`ParameterError`]'s key gains the prefix (see
    /// [`ParameterError::within`]); the other variants name their place already.
    pub fn within(self, location: &str) -> Self {
        match self {
            FemError::Parameter(e) => FemError::Parameter(e.within(location)),
            other => other,
        }
    }

    /// An [`FemError::Input`] for `key`.
    pub(crate) fn input(key: impl Into<String>, rule: impl Into<String>) -> Self {
        FemError::Input {
            key: key.into(),
            rule: rule.into(),
        }
    }
}

/// A run that became unstable (a numerical failure, not a result): a displacement of the rail
/// or of the soil beyond 1 m (or not finite), or, at the end, an energy balance that
/// does not close ([`super::passage::EnergyBalance::check`]).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("the run became unstable at t = {time:.4} s (soil step {step}): {what}: lower the safety factor or the time step, or check the loads and the soil for a response beyond 1 m")]
pub struct Diverged {
    pub time: f64,
    pub step: u64,
    /// The largest rail deflection (m) or soil displacement (m) when one diverged; NaN when the
    /// energy balance failed.
    pub deflection: f64,
    /// What diverged, as a phrase ("the rail deflection reached 1.2e0 m").
    pub what: String,
}
