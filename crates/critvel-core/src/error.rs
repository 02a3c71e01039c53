//! Errors shared by the physical objects of the crate.

use std::fmt;

/// A physical parameter outside its admissible range (or not finite).
///
/// `name` is the parameter's key (`poisson_ratio`, `ballast_height`, ...); callers that know
/// where the parameter came from (a case file, a layer index) add that with [`Self::within`].
#[derive(Debug, Clone, PartialEq)]
pub struct ParameterError {
    /// Key of the parameter, possibly prefixed by its location (`layer 2: poisson_ratio`).
    pub name: String,
    /// The rejected value.
    pub value: f64,
    /// What the value must satisfy, as a phrase (`must be > 0`).
    pub requirement: String,
}

impl ParameterError {
    /// A new error for parameter `name` with `value` that violates `requirement`.
    pub fn new(name: &str, value: f64, requirement: impl Into<String>) -> Self {
        Self {
            name: name.to_string(),
            value,
            requirement: requirement.into(),
        }
    }

    /// The same error, located: `within("layer 2")` turns `density` into `layer 2: density`.
    pub fn within(mut self, location: &str) -> Self {
        self.name = format!("{location}: {}", self.name);
        self
    }
}

impl fmt::Display for ParameterError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} = {}: {}", self.name, self.value, self.requirement)
    }
}

impl std::error::Error for ParameterError {}

/// Checks that `value` is finite and strictly positive.
pub fn positive(name: &str, value: f64) -> Result<f64, ParameterError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(ParameterError::new(
            name,
            value,
            "must be a finite number > 0",
        ))
    }
}

/// Checks that `value` is finite and not negative.
pub fn non_negative(name: &str, value: f64) -> Result<f64, ParameterError> {
    if value.is_finite() && value >= 0.0 {
        Ok(value)
    } else {
        Err(ParameterError::new(
            name,
            value,
            "must be a finite number >= 0",
        ))
    }
}
