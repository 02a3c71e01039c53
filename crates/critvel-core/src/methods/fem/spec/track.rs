//! The track keys of a 3D run (`[fem.rail]`, `[fem.railpads]`, `[fem.sleepers]`,
//! `[fem.vehicles]`), their defaults and rules: the first pad on an element centre where
//! sleepers take elements, the rail element halved where the mesh's misses a pad, the
//! vehicle presets.

use crate::error::{non_negative, positive, ParameterError};
use crate::methods::fem::error::FemError;
use crate::methods::fem::mesh::MeshSpec;
use crate::methods::fem::sleeper_beam::SleeperBeam;
use crate::methods::fem::sleepers::{SleeperKind, SleeperSides, SleeperSpec};
use crate::methods::fem::track_model::{PadSpec, RailSpec};
use crate::methods::fem::vehicle::{QuarterCar, GRAVITY};
use crate::physics::track::Track;

use super::FemSpec;

/// `[fem.rail]`: one rail (the half model).
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Deserialize, serde::Serialize)]
#[serde(deny_unknown_fields)]
pub struct RailKeys {
    /// EI of one rail (N m2); default half the `track`'s EI_r (both rails).
    pub bending_stiffness: Option<f64>,
    /// kg/m, one rail; default half the `track`'s m_r.
    pub mass: Option<f64>,
    /// Rail element length (m), default `mesh.x_element` (half of it where that misses a
    /// pad).
    pub element_length: Option<f64>,
    /// Distance from the track centre (m), default 0.75.
    pub y: Option<f64>,
}

impl RailKeys {
    /// One rail of bending stiffness EI (N m2) and `mass` (kg/m), the rest by default.
    pub fn new(bending_stiffness: f64, mass: f64) -> Self {
        Self {
            bending_stiffness: Some(bending_stiffness),
            mass: Some(mass),
            element_length: None,
            y: None,
        }
    }
}

/// `[fem.railpads]`.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Deserialize, serde::Serialize)]
#[serde(deny_unknown_fields)]
pub struct RailpadKeys {
    /// N/m per pad; default from the `track`: k_p s / 2 (its k_p is per metre under both
    /// rails, s the spacing).
    pub stiffness: Option<f64>,
    /// N s/m per pad; default c_p s / 2 of the `track`, else 0.
    pub damping: Option<f64>,
    /// Sleeper spacing (m), default 0.6.
    pub spacing: Option<f64>,
    /// Position of the first pad (m), default half the spacing (on an element centre with
    /// sleepers).
    pub first: Option<f64>,
}

impl RailpadKeys {
    /// Pads of `stiffness` (N/m each), the rest by default.
    pub fn new(stiffness: f64) -> Self {
        Self {
            stiffness: Some(stiffness),
            damping: None,
            spacing: None,
            first: None,
        }
    }
}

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

/// The presets of `[fem.vehicles]`, by the names of [`VEHICLE_PRESETS`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Deserialize, serde::Serialize)]
pub enum VehiclePreset {
    #[serde(rename = "x2000")]
    X2000,
    #[serde(rename = "alfa-pendular")]
    AlfaPendular,
}

/// The presets by name: (name, preset, [bogie mass, wheel mass, primary k, c, secondary k,
/// c] per wheel). Alfa-Pendular: bogie 4.8 t / 4 and wheelset 1.7 t / 2 from thesis Table
/// 6.3 (mid values of its ranges); X2000: bogie about 5 t and wheelset about 1.5 t (public
/// data, approximate). The suspensions of both are typical of passenger stock (primary about
/// 1 MN/m and 10 kN s/m, secondary about 0.2 MN/m and 20 kN s/m per wheel) and are
/// approximations: the thesis does not give them.
pub const VEHICLE_PRESETS: [(&str, VehiclePreset, [f64; 6]); 2] = [
    (
        "x2000",
        VehiclePreset::X2000,
        [1250.0, 750.0, 1.0e6, 1.0e4, 2.0e5, 2.0e4],
    ),
    (
        "alfa-pendular",
        VehiclePreset::AlfaPendular,
        [1200.0, 850.0, 1.0e6, 1.0e4, 2.0e5, 2.0e4],
    ),
];

impl VehiclePreset {
    /// [bogie mass, wheel mass (kg), primary stiffness (N/m) and damping (N s/m), secondary
    /// stiffness and damping], per wheel.
    pub fn values(self) -> [f64; 6] {
        VEHICLE_PRESETS
            .iter()
            .find(|(_, p, _)| *p == self)
            .map(|&(_, _, v)| v)
            .expect("every preset is in the table")
    }
}

/// `[fem.vehicles]`: a quarter car per wheel (eq. 6.17), its body mass the rest of the
/// wheel's load. A preset gives the values the other keys do not (all per wheel).
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Deserialize, serde::Serialize)]
#[serde(deny_unknown_fields)]
pub struct VehicleKeys {
    pub preset: Option<VehiclePreset>,
    /// kg: a quarter of a bogie frame (m_b / 4).
    pub bogie_mass: Option<f64>,
    /// kg: half a wheelset (the unsprung mass of one wheel).
    pub wheel_mass: Option<f64>,
    /// N/m and N s/m between the wheel and the bogie.
    pub primary_stiffness: Option<f64>,
    pub primary_damping: Option<f64>,
    /// N/m and N s/m between the bogie and the car body.
    pub secondary_stiffness: Option<f64>,
    pub secondary_damping: Option<f64>,
    /// Hertz constant K_H (N/m^1.5) of F = K_H d^1.5 (eq. 6.18), default 1e9.
    pub hertz: Option<f64>,
}

impl VehicleKeys {
    /// One quarter car per wheel (position m, load N), each with the wheel's load as its
    /// weight.
    pub(crate) fn quarter_cars(&self, wheels: &[(f64, f64)]) -> Result<Vec<QuarterCar>, FemError> {
        let preset = self.preset.map(VehiclePreset::values);
        let keys = [
            ("bogie_mass", self.bogie_mass),
            ("wheel_mass", self.wheel_mass),
            ("primary_stiffness", self.primary_stiffness),
            ("primary_damping", self.primary_damping),
            ("secondary_stiffness", self.secondary_stiffness),
            ("secondary_damping", self.secondary_damping),
        ];
        let mut values = [0.0; 6];
        for (i, (key, given)) in keys.iter().enumerate() {
            values[i] = match (given, preset) {
                (Some(x), _) => *x,
                (None, Some(p)) => p[i],
                (None, None) => {
                    return Err(FemError::input(
                        format!("fem.vehicles.{key}"),
                        "is missing: give it, or a preset (\"x2000\" or \"alfa-pendular\")",
                    ))
                }
            };
        }
        let [bogie, wheel, kp, cp, ks, cs] = values;
        let hertz = self.hertz.unwrap_or(1e9);
        wheels
            .iter()
            .enumerate()
            .map(|(i, &(_, load))| {
                let body = load / GRAVITY - bogie - wheel;
                if body.is_nan() || body <= 0.0 {
                    return Err(ParameterError::new(
                        "fem.vehicles.bogie_mass",
                        bogie,
                        format!(
                            "with wheel_mass = {wheel} kg weighs {:.0} N, more than wheel {} carries ({load:.0} N): lower bogie_mass or wheel_mass",
                            (bogie + wheel) * GRAVITY,
                            i + 1,
                        ),
                    )
                    .into());
                }
                let q = QuarterCar {
                    body_mass: body,
                    bogie_mass: bogie,
                    wheel_mass: wheel,
                    secondary_stiffness: ks,
                    secondary_damping: cs,
                    primary_stiffness: kp,
                    primary_damping: cp,
                    hertz,
                };
                q.validate().map_err(|e| e.within("fem.vehicles"))?;
                Ok(q)
            })
            .collect()
    }
}

/// The rail, the railpads and the sleepers of `spec` on `mesh`. The first pad: half a
/// spacing in, on an element centre when sleepers take the elements whose centres they
/// hold. The rail's elements: the mesh's, or half of them where they miss a pad position.
pub(crate) fn track(
    spec: &FemSpec,
    mesh: &MeshSpec,
) -> Result<(RailSpec, PadSpec, Option<SleeperSpec>), FemError> {
    let keys = &spec.railpads;
    let spacing = positive("fem.railpads.spacing", keys.spacing.unwrap_or(0.6))?;
    // One rail of the 2D track and its pads over one spacing: EI_r, m_r, k_p and c_p are
    // both rails' (per metre of track for the pads).
    let two_rails = spec.track.as_ref().map(|t| match t {
        Track::Ballasted(b) => (
            b.rail_bending_stiffness,
            b.rail_mass,
            Some((b.railpad_stiffness, b.railpad_damping)),
        ),
        Track::Slab(s) => (
            s.rail_bending_stiffness,
            s.rail_mass,
            Some((s.railpad_stiffness, s.railpad_damping)),
        ),
        Track::Beam(b) => (b.rail_bending_stiffness, b.rail_mass, None),
    });
    let from_track = |key: &str, given: Option<f64>, derived: Option<f64>| {
        given.or(derived).ok_or_else(|| {
            FemError::input(
                key,
                "is missing: give it, or a [track] to take it from (one of its rails, its pads and sleepers over one spacing)",
            )
        })
    };
    let pads_per_metre = two_rails.and_then(|t| t.2);
    let sleeper_mass = match &spec.track {
        Some(Track::Ballasted(b)) => Some(b.sleeper_mass * spacing),
        _ => None,
    };
    let x = mesh.x_element;
    let first = match (keys.first, &spec.sleepers) {
        (Some(v), _) => v,
        (None, None) => 0.5 * spacing,
        (None, Some(_)) => (((0.5 * spacing / x) - 0.5).round().max(0.0) + 0.5) * x,
    };
    let stiffness = from_track(
        "fem.railpads.stiffness",
        keys.stiffness,
        pads_per_metre.map(|p| 0.5 * p.0 * spacing),
    )?;
    let damping = keys
        .damping
        .or(pads_per_metre.map(|p| 0.5 * p.1 * spacing))
        .unwrap_or(0.0);
    let pads = PadSpec {
        stiffness: positive("fem.railpads.stiffness", stiffness)?,
        damping: non_negative("fem.railpads.damping", damping)?,
        spacing,
        first: non_negative("fem.railpads.first", first)?,
    };
    let divides = |h: f64, v: f64| ((v / h).round() * h - v).abs() < 1e-9 * v.max(1.0);
    let rail_element = if divides(x, spacing) && divides(x, pads.first) {
        x
    } else {
        0.5 * x
    };
    let r = &spec.rail;
    let bending_stiffness = from_track(
        "fem.rail.bending_stiffness",
        r.bending_stiffness,
        two_rails.map(|t| 0.5 * t.0),
    )?;
    let mass = from_track("fem.rail.mass", r.mass, two_rails.map(|t| 0.5 * t.1))?;
    let rail = RailSpec {
        bending_stiffness: positive("fem.rail.bending_stiffness", bending_stiffness)?,
        mass: positive("fem.rail.mass", mass)?,
        element_length: positive(
            "fem.rail.element_length",
            r.element_length.unwrap_or(rail_element),
        )?,
        y: non_negative("fem.rail.y", r.y.unwrap_or(0.75))?,
    };
    let sleepers = match &spec.sleepers {
        None => None,
        Some(s) => {
            let height = match (s.kind, s.height) {
                (SleeperKind::Embedded, Some(h)) => positive("fem.sleepers.height", h)?,
                (SleeperKind::Embedded, None) => {
                    return Err(FemError::input(
                        "fem.sleepers.height",
                        "is missing: give the depth (m) to which the sleepers are embedded in the ballast",
                    ))
                }
                (SleeperKind::Flexible, Some(h)) => {
                    return Err(ParameterError::new(
                        "fem.sleepers.height",
                        h,
                        "flexible sleepers rest on the ballast top and have no height (leave the key out)",
                    )
                    .into())
                }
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
            let beam = match (s.kind, s.bending.unwrap_or_default()) {
                (SleeperKind::Embedded, SleeperBending::Beam) => Some(SleeperBeam {
                    youngs_modulus: s.youngs_modulus.unwrap_or(SLEEPER_CONCRETE_MODULUS),
                    modes: s.modes.unwrap_or(SLEEPER_MODES),
                }),
                (SleeperKind::Flexible, SleeperBending::Beam) => return Err(FemError::input(
                    "fem.sleepers.bending",
                    "is for embedded sleepers: a flexible one has no stiffness (leave the key out)",
                )),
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
            Some(SleeperSpec {
                kind: s.kind,
                sides,
                beam,
                width: positive("fem.sleepers.width", s.width)?,
                half_length: positive("fem.sleepers.half_length", s.half_length)?,
                height,
                mass: positive(
                    "fem.sleepers.mass",
                    from_track("fem.sleepers.mass", s.mass, sleeper_mass)?,
                )?,
            })
        }
    };
    Ok((rail, pads, sleepers))
}
