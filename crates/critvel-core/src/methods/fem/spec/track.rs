//! The rail and railpads of a 3D run (`[fem.rail]`, `[fem.railpads]`), their defaults from
//! the 2D track of the same site, and the rules: the first pad on an element centre where
//! sleepers take elements, the rail element halved where the mesh's misses a pad.

use crate::error::{non_negative, positive};
use crate::methods::fem::error::FemError;
use crate::methods::fem::mesh::MeshSpec;
use crate::methods::fem::sleepers::SleeperSpec;
use crate::methods::fem::track_model::{PadSpec, RailSpec};
use crate::physics::track::Track;

use super::sleepers::sleepers;
use super::{missing, FemSpec};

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

/// One rail of the 2D track and its pads over one spacing: EI_r and m_r of both rails, and
/// k_p and c_p per metre of track under both (None for a bare beam track).
struct TwoRails {
    bending_stiffness: f64,
    mass: f64,
    pads: Option<(f64, f64)>,
}

impl TwoRails {
    fn of(track: &Track) -> Self {
        let (bending_stiffness, mass, pads) = match track {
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
        };
        Self {
            bending_stiffness,
            mass,
            pads,
        }
    }
}

/// The rail, the railpads and the sleepers of `spec` on `mesh`.
pub(crate) fn track(
    spec: &FemSpec,
    mesh: &MeshSpec,
) -> Result<(RailSpec, PadSpec, Option<SleeperSpec>), FemError> {
    let two_rails = spec.track.as_ref().map(TwoRails::of);
    let pads = pads(spec, mesh, two_rails.as_ref())?;
    let rail = rail(spec, mesh, &pads, two_rails.as_ref())?;
    let sleeper_mass = match &spec.track {
        Some(Track::Ballasted(b)) => Some(b.sleeper_mass * pads.spacing),
        _ => None,
    };
    let sleepers = spec
        .sleepers
        .as_ref()
        .map(|s| sleepers(s, sleeper_mass))
        .transpose()?;
    Ok((rail, pads, sleepers))
}

/// The railpads: by default the 2D track's over one spacing; the first pad half a spacing
/// in, on an element centre when sleepers take the elements whose centres they hold.
fn pads(
    spec: &FemSpec,
    mesh: &MeshSpec,
    two_rails: Option<&TwoRails>,
) -> Result<PadSpec, FemError> {
    let keys = &spec.railpads;
    let spacing = positive("fem.railpads.spacing", keys.spacing.unwrap_or(0.6))?;
    let per_metre = two_rails.and_then(|t| t.pads);
    let x = mesh.x_element;
    let first = match (keys.first, &spec.sleepers) {
        (Some(v), _) => v,
        (None, None) => 0.5 * spacing,
        (None, Some(_)) => (((0.5 * spacing / x) - 0.5).round().max(0.0) + 0.5) * x,
    };
    let stiffness = keys
        .stiffness
        .or(per_metre.map(|p| 0.5 * p.0 * spacing))
        .ok_or_else(|| missing("fem.railpads.stiffness"))?;
    let damping = keys
        .damping
        .or(per_metre.map(|p| 0.5 * p.1 * spacing))
        .unwrap_or(0.0);
    Ok(PadSpec {
        stiffness: positive("fem.railpads.stiffness", stiffness)?,
        damping: non_negative("fem.railpads.damping", damping)?,
        spacing,
        first: non_negative("fem.railpads.first", first)?,
    })
}

/// The rail: by default one of the 2D track's two; its elements the mesh's, or half of them
/// where they miss a pad position.
fn rail(
    spec: &FemSpec,
    mesh: &MeshSpec,
    pads: &PadSpec,
    two_rails: Option<&TwoRails>,
) -> Result<RailSpec, FemError> {
    let x = mesh.x_element;
    let divides = |h: f64, v: f64| ((v / h).round() * h - v).abs() < 1e-9 * v.max(1.0);
    let rail_element = if divides(x, pads.spacing) && divides(x, pads.first) {
        x
    } else {
        0.5 * x
    };
    let r = &spec.rail;
    let bending_stiffness = r
        .bending_stiffness
        .or(two_rails.map(|t| 0.5 * t.bending_stiffness))
        .ok_or_else(|| missing("fem.rail.bending_stiffness"))?;
    let mass = r
        .mass
        .or(two_rails.map(|t| 0.5 * t.mass))
        .ok_or_else(|| missing("fem.rail.mass"))?;
    Ok(RailSpec {
        bending_stiffness: positive("fem.rail.bending_stiffness", bending_stiffness)?,
        mass: positive("fem.rail.mass", mass)?,
        element_length: positive(
            "fem.rail.element_length",
            r.element_length.unwrap_or(rail_element),
        )?,
        y: non_negative("fem.rail.y", r.y.unwrap_or(0.75))?,
    })
}
