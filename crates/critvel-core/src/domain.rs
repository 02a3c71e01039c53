//! The trusted domain: the physically meaningful range of every input quantity. A value
//! outside it is refused with its key, its value and the range, before any computation;
//! inside the ranges every method gives a finite result, reports a numerical failure, or is
//! refused by its caller's cost estimate; outside them no method is trusted. The case files
//! read every numeric key against these ranges (`critvel-case`, whose table of keys is
//! docs/input-ranges.md), and the core's own input objects check theirs
//! ([`crate::physics::soil::Material::check_domain`], [`crate::physics::soil::Profile::check_domain`],
//! the tracks' `validate`, the semi-analytical spec's `validate`, the 3D run's
//! [`crate::methods::fem::spec::FemSpec::validate`] against [`FEM`]), so that a library
//! caller gets the same refusal as a case file.
//!
//! The ranges are wider than any railway case needs (a soil of 1 kPa to 1 TPa, layers of 1 mm
//! to 1 km, speeds to 1 000 m/s) and narrow enough to keep the numbers representable: the
//! fuzzed values that broke the methods (1e-300, 1e300, 2^63-1) all lie far outside. The
//! requirements that are not a range (`poisson_ratio` < 0.5, `min` < `max`, a layer inside
//! the mesh) stay with the inputs' own checks. The numerical building blocks (a `Material` for
//! a locking test at nu = 0.4999, the softened soils of the equivalent-linear iteration) are
//! not held to the domain.

mod fem;

use std::fmt;

use crate::error::ParameterError;

pub use fem::{fem_range, FEM};

/// The closed interval a quantity's value must lie in.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Range {
    pub min: f64,
    pub max: f64,
    /// SI unit as docs/case-files.md writes it ("-" for a pure number).
    pub unit: &'static str,
}

/// The range `min` to `max` in `unit`.
pub const fn range(min: f64, max: f64, unit: &'static str) -> Range {
    Range { min, max, unit }
}

impl Range {
    /// Checks `value` of the key `key`: outside the range (or NaN) is a [`ParameterError`]
    /// "`key` = `value`: outside the range critvel accepts, min to max unit
    /// (docs/input-ranges.md)".
    pub fn check(&self, key: &str, value: f64) -> Result<(), ParameterError> {
        if value.is_nan() || value < self.min || value > self.max {
            return Err(ParameterError::new(
                key,
                value,
                format!(
                    "outside the range critvel accepts, {} to {}{} (docs/input-ranges.md)",
                    Bound(self.min),
                    Bound(self.max),
                    self.unit_suffix()
                ),
            ));
        }
        Ok(())
    }

    fn unit_suffix(&self) -> String {
        match self.unit {
            "-" => String::new(),
            unit => format!(" {unit}"),
        }
    }
}

/// A range's bound as the tables write it: `1000`, `0.001`, `1e12` (scientific from 1e5 on
/// and below 1e-3).
pub struct Bound(pub f64);

impl fmt::Display for Bound {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let v = self.0;
        if v != 0.0 && !(1e-3..1e5).contains(&v.abs()) {
            write!(f, "{v:e}")
        } else {
            write!(f, "{v}")
        }
    }
}

// Quantities shared by several keys.
pub const MODULUS: Range = range(1e3, 1e12, "Pa");
pub const SHEAR_WAVE_SPEED: Range = range(1.0, 1e4, "m/s");
pub const POISSON: Range = range(0.0, 0.499, "-");
pub const DENSITY: Range = range(1.0, 3e4, "kg/m3");
pub const HYSTERETIC_DAMPING: Range = range(0.0, 0.49, "-");
pub const FEM_DAMPING: Range = range(0.0, 0.49, "-");
pub const LAYER_THICKNESS: Range = range(1e-3, 1e3, "m");
pub const BENDING_STIFFNESS: Range = range(1.0, 1e12, "N m2");
pub const MASS_PER_LENGTH: Range = range(0.1, 1e5, "kg/m");
pub const STIFFNESS_PER_LENGTH: Range = range(0.0, 1e12, "N/m per m");
pub const DAMPING_PER_LENGTH: Range = range(0.0, 1e9, "N s/m per m");
pub const TRACK_LENGTH: Range = range(1e-3, 50.0, "m");
pub const SPEED: Range = range(0.1, 1e3, "m/s");
pub const SPEED_KMH: Range = range(0.36, 3.6e3, "km/h");
pub const FREQUENCY: Range = range(1e-3, 1e4, "Hz");
pub const POINT_COUNT: Range = range(2.0, 1e5, "-");
pub const POSITION: Range = range(-1e5, 1e5, "m");
pub const DISTANCE: Range = range(0.0, 1e5, "m");
pub const TIME: Range = range(0.0, 1e3, "s");
pub const STEP_COUNT: Range = range(1.0, 1e9, "-");
pub const TOLERANCE: Range = range(1e-6, 1.0, "-");
pub const ITERATIONS: Range = range(1.0, 100.0, "-");
pub const STRAIN_RATIO: Range = range(0.01, 1.0, "-");
pub const STRAIN: Range = range(1e-8, 1.0, "-");
pub const RATIO: Range = range(0.0, 1.0, "-");
pub const FEM_SIZE: Range = range(1e-3, 1e4, "m");
pub const ELEMENT_SIZE: Range = range(1e-3, 1e3, "m");
pub const MASS: Range = range(0.1, 1e6, "kg");
pub const SPRING: Range = range(1.0, 1e12, "N/m");
pub const DASHPOT: Range = range(0.0, 1e9, "N s/m");

/// The track's keys (every kind's; `[track]` in a case file, the fields of the track structs),
/// also the ranges of the sweeps that name them.
pub const TRACK: &[(&str, Range)] = &[
    ("rail_bending_stiffness", BENDING_STIFFNESS),
    ("rail_mass", MASS_PER_LENGTH),
    ("railpad_stiffness", range(1.0, 1e12, "N/m per m")),
    ("railpad_damping", DAMPING_PER_LENGTH),
    ("half_width", range(0.05, 50.0, "m")),
    ("foundation_stiffness", STIFFNESS_PER_LENGTH),
    ("sleeper_mass", MASS_PER_LENGTH),
    ("ballast_height", range(0.01, 10.0, "m")),
    ("ballast_youngs_modulus", MODULUS),
    ("ballast_density", DENSITY),
    ("ballast_alpha", range(0.1, 10.0, "-")),
    ("ballast_damping", HYSTERETIC_DAMPING),
    ("slab_height", range(0.01, 10.0, "m")),
    ("slab_youngs_modulus", MODULUS),
    ("slab_density", DENSITY),
    ("slab_bending_stiffness", BENDING_STIFFNESS),
    ("slab_mass", MASS_PER_LENGTH),
    ("slab_layers[].height", range(0.01, 10.0, "m")),
    ("slab_layers[].youngs_modulus", MODULUS),
    ("slab_layers[].density", DENSITY),
];

/// The range of the track key `key`, if it is one.
pub fn track_range(key: &str) -> Option<Range> {
    TRACK.iter().find(|(k, _)| *k == key).map(|(_, r)| *r)
}

/// Checks each `(key, value)` of a track against its range in [`TRACK`].
pub(crate) fn check_track(parameters: &[(&str, f64)]) -> Result<(), ParameterError> {
    for &(key, value) in parameters {
        if let Some(r) = track_range(key) {
            r.check(key, value)?;
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_value_outside_names_the_key_the_value_and_the_range() {
        let e = POISSON.check("poisson_ratio", 0.4995).unwrap_err();
        assert_eq!(
            e.to_string(),
            "poisson_ratio = 0.4995: outside the range critvel accepts, 0 to 0.499 (docs/input-ranges.md)"
        );
        let e = MODULUS
            .check("youngs_modulus", 1e13)
            .unwrap_err()
            .to_string();
        assert!(e.ends_with("1000 to 1e12 Pa (docs/input-ranges.md)"), "{e}");
        assert!(MODULUS.check("youngs_modulus", f64::NAN).is_err());
        assert!(
            MODULUS.check("youngs_modulus", 1e3).is_ok()
                && MODULUS.check("youngs_modulus", 1e12).is_ok()
        );
        assert_eq!(track_range("rail_mass"), Some(MASS_PER_LENGTH));
        assert_eq!(track_range("length"), None);
    }
}
