//! `[fem.sleepers]`: embedded (rigid or beam) or flexible sleepers, their keys, defaults and
//! rules.

use crate::error::{positive, ParameterError};
use crate::methods::fem::error::FemError;
use crate::methods::fem::sleeper_beam::SleeperBeam;
use crate::methods::fem::sleepers::{SleeperKind, SleeperSides, SleeperSpec};

use super::missing;

/// `[fem.sleepers]`.
#[derive(Debug, Clone, Copy, PartialEq, serde::Deserialize, serde::Serialize)]
#[serde(deny_unknown_fields)]
pub struct SleeperKeys {
    /// Default embedded.
    #[serde(default)]
    pub kind: SleeperKind,
    /// Along the track (m).
    pub width: f64,
    /// From the track centre (m).
    pub half_length: f64,
    /// m, embedded from the top of the ballast: required for embedded sleepers, not given
    /// for flexible ones.
    pub height: Option<f64>,
    /// kg, the whole sleeper; default the ballasted `track`'s m_s (kg/m) over one spacing.
    pub mass: Option<f64>,
    /// What holds embedded sleepers' sides: default free (the ballast beside them over their
    /// height left out); not given for flexible ones.
    pub sides: Option<SleeperSides>,
    /// Embedded sleepers rigid in translation (the default) or a beam that pitches and
    /// bends; not given for flexible ones.
    pub bending: Option<SleeperBending>,
    /// A beam sleeper's Young's modulus (Pa, default [`SLEEPER_CONCRETE_MODULUS`]) and its
    /// symmetric bending modes (default [`SLEEPER_MODES`]).
    pub youngs_modulus: Option<f64>,
    pub modes: Option<usize>,
}

/// How an embedded sleeper deforms (`[fem.sleepers] bending`: "rigid" or "beam").
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Deserialize, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum SleeperBending {
    /// A rigid body in translation.
    #[default]
    Rigid,
    /// Rigid translation, pitch and the free-free beam's symmetric bending modes
    /// ([`crate::methods::fem::sleeper_beam`]).
    Beam,
}

/// The default Young's modulus of a beam sleeper's concrete (Pa): the thesis' concrete
/// (Table 4.1, 30 000 MPa).
pub const SLEEPER_CONCRETE_MODULUS: f64 = 30e9;

/// The default number of a beam sleeper's symmetric bending modes.
pub const SLEEPER_MODES: usize = 2;

/// The sleepers of `keys`, their mass defaulting to `track_mass` (the ballasted track's
/// sleepers over one spacing, kg): a height for embedded ones only, sides and bending for
/// embedded ones only, a beam's modulus and modes only with `bending = "beam"`.
pub(super) fn sleepers(s: &SleeperKeys, track_mass: Option<f64>) -> Result<SleeperSpec, FemError> {
    let height =
        match (s.kind, s.height) {
            (SleeperKind::Embedded, Some(h)) => positive("fem.sleepers.height", h)?,
            (SleeperKind::Embedded, None) => return Err(FemError::input(
                "fem.sleepers.height",
                "is missing: give the depth (m) to which the sleepers are embedded in the ballast",
            )),
            (SleeperKind::Flexible, Some(h)) => return Err(ParameterError::new(
                "fem.sleepers.height",
                h,
                "flexible sleepers rest on the ballast top and have no height (leave the key out)",
            )
            .into()),
            (SleeperKind::Flexible, None) => 0.0,
        };
    let sides = match (s.kind, s.sides) {
        (SleeperKind::Embedded, sides) => sides.unwrap_or_default(),
        (SleeperKind::Flexible, Some(_)) => {
            return Err(FemError::input(
                "fem.sleepers.sides",
                "is for embedded sleepers: flexible ones rest on the ballast top and have no sides (leave the key out)",
            ))
        }
        (SleeperKind::Flexible, None) => SleeperSides::Free,
    };
    Ok(SleeperSpec {
        kind: s.kind,
        sides,
        beam: beam(s)?,
        width: positive("fem.sleepers.width", s.width)?,
        half_length: positive("fem.sleepers.half_length", s.half_length)?,
        height,
        mass: positive(
            "fem.sleepers.mass",
            s.mass
                .or(track_mass)
                .ok_or_else(|| missing("fem.sleepers.mass"))?,
        )?,
    })
}

/// The beam of embedded sleepers that bend; the beam's keys refused for rigid or flexible
/// ones.
fn beam(s: &SleeperKeys) -> Result<Option<SleeperBeam>, FemError> {
    let beam = match (s.kind, s.bending.unwrap_or_default()) {
        (SleeperKind::Embedded, SleeperBending::Beam) => Some(SleeperBeam {
            youngs_modulus: s.youngs_modulus.unwrap_or(SLEEPER_CONCRETE_MODULUS),
            modes: s.modes.unwrap_or(SLEEPER_MODES),
        }),
        (SleeperKind::Flexible, SleeperBending::Beam) => {
            return Err(FemError::input(
                "fem.sleepers.bending",
                "is for embedded sleepers: a flexible one has no stiffness (leave the key out)",
            ))
        }
        (_, SleeperBending::Rigid) => None,
    };
    if beam.is_none() {
        if let Some(e) = s.youngs_modulus {
            return Err(ParameterError::new(
                "fem.sleepers.youngs_modulus",
                e,
                "is for sleepers that bend: give bending = \"beam\" with it",
            )
            .into());
        }
        if let Some(m) = s.modes {
            return Err(ParameterError::new(
                "fem.sleepers.modes",
                m as f64,
                "is for sleepers that bend: give bending = \"beam\" with it",
            )
            .into());
        }
    }
    Ok(beam)
}
