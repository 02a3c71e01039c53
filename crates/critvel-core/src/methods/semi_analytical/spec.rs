//! A DAF curve described in the terms of the case file (`[daf]`, `[foundation]` or
//! `[[soil.layers]]`, keys and defaults in `docs/case-files.md`) and every rule that turns it
//! into the grounds, speeds and wavenumber grid of [`daf_curve`]: [`DafSpec::validate`] gives
//! a [`DafRun`], [`DafRun::run`] computes the curve. The `critvel daf` command only maps
//! TOML onto [`DafSpec`]; a library caller gets the same checks. Keys in messages are the
//! case file's (`daf.speeds[2]`).
//!
//! ```
//! use critvel_core::methods::semi_analytical::spec::{DafSpec, Ground};
//! use critvel_core::physics::foundation::WinklerFoundation;
//! use critvel_core::physics::track::{BeamTrack, Track};
//! use critvel_core::progress::Unwatched;
//! use critvel_core::physics::train::Train;
//!
//! let spec = DafSpec {
//!     track: Track::Beam(BeamTrack {
//!         rail_bending_stiffness: 12.9e6, // N m2
//!         rail_mass: 610.0,               // kg/m
//!         foundation_stiffness: 0.0,
//!     }),
//!     train: Train::x2000(),
//!     ground: Ground::Winkler(WinklerFoundation::new(40e6, 1e5)?), // N/m2, N s/m2
//!     speeds: vec![30.0, 60.0], // m/s
//!     layers_per_wavelength: None,
//!     contact_half_width: None,
//!     window_length: None,
//!     max_wavenumber: None,
//!     modulus_factors: Vec::new(),
//!     equivalent_linear: None,
//!     receivers: Vec::new(),
//!     field: None,
//! };
//! let curve = spec.validate()?.run(&Unwatched)?;
//! assert!(curve.daf()[1] > curve.daf()[0]); // closer to the critical speed, 104 m/s
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

mod rules;
mod run;

use super::equivalent_linear::{softened, DafEquivalentLinear};
use super::field::FieldPlane;
use super::grid::{automatic_grid, GridOverrides};
use super::{SemiAnalyticalError, SpeedCase};
use crate::domain;
use crate::error::{positive, ParameterError};
use crate::methods::equivalent_linear::LayerState;
use crate::methods::moving_load::WavenumberGrid;
use crate::physics::foundation::{Foundation, SoilFoundation, WinklerFoundation};
use crate::physics::soil::strip_field::FieldPoint;
use crate::physics::soil::thin_layer::ThinLayerSoil;
use crate::physics::soil::Profile;
use crate::physics::track::Track;
use crate::physics::train::Train;

pub use run::{DafWork, EQUIVALENT_LINEAR_RUN_WORK};

/// The ground under the track.
#[derive(Debug, Clone, PartialEq)]
pub enum Ground {
    /// A layered soil (thin-layer Green's functions, eq. 4.3).
    Soil(Profile),
    /// A Winkler bed (`[foundation]`).
    Winkler(WinklerFoundation),
}

/// One `[[daf.modulus_factors]]` entry: from `from_speed` (m/s) on, until the next entry,
/// each soil layer's Young's modulus is multiplied by its factor (top first, the half-space
/// last): the thesis' hand-set reduction above 38.9 m/s at Ledsgård.
#[derive(Debug, Clone, PartialEq)]
pub struct ModulusFactors {
    pub from_speed: f64,
    pub factors: Vec<f64>,
}

/// `[daf]` with the track, the train and the ground.
#[derive(Debug, Clone, PartialEq)]
pub struct DafSpec {
    pub track: Track,
    pub train: Train,
    pub ground: Ground,
    /// Train speeds (m/s), at least one, each > 0.
    pub speeds: Vec<f64>,
    /// Thin sublayers per wavelength (eq. 5.2), soil only, default 8.
    pub layers_per_wavelength: Option<f64>,
    /// Half-width b (m) of the strip through which the track loads the soil (eq. 4.3), soil
    /// only; default b alpha of a ballasted track, required for the other kinds.
    pub contact_half_width: Option<f64>,
    /// Length (m) of the moving-frame window and largest wavenumber (rad/m) of the FFT
    /// (default: automatic).
    pub window_length: Option<f64>,
    pub max_wavenumber: Option<f64>,
    /// Soil only, in increasing `from_speed`.
    pub modulus_factors: Vec<ModulusFactors>,
    /// Soil only, not with `modulus_factors`: the equivalent-linear iteration per speed.
    pub equivalent_linear: Option<DafEquivalentLinear>,
    /// Soil only: points of the ground whose displacement histories are wanted.
    pub receivers: Vec<FieldPoint>,
    /// Soil only: the ground's displacement on a plane at one of the speeds.
    pub field: Option<FieldPlane>,
}

/// A validated DAF curve: the track, the train, the grounds per speed and the grid.
#[derive(Debug, Clone, PartialEq)]
pub struct DafRun {
    pub track: Track,
    pub train: Train,
    /// The ground at the original moduli (the quasi-static reference).
    pub reference: Foundation,
    /// One entry per speed, with the ground at that speed.
    pub cases: Vec<SpeedCase>,
    /// The modulus factors applied at each speed (empty without modulus factors).
    pub factors: Vec<Vec<f64>>,
    pub grid: WavenumberGrid,
    /// Whether the grid was chosen automatically (no override given).
    pub grid_automatic: bool,
    /// Contact half-width (m), for a soil.
    pub contact_half_width: Option<f64>,
    /// Thin sublayers per wavelength.
    pub layers_per_wavelength: f64,
    /// The soil profile at the original moduli (none for a Winkler bed).
    pub profile: Option<Profile>,
    /// The equivalent-linear iteration, when asked.
    pub equivalent_linear: Option<DafEquivalentLinear>,
    /// The ground receivers.
    pub receivers: Vec<FieldPoint>,
    /// The field plane, and the index of its speed among `cases`.
    pub field: Option<(FieldPlane, usize)>,
}

impl DafSpec {
    /// Checks every rule and fills the defaults.
    pub fn validate(&self) -> Result<DafRun, SemiAnalyticalError> {
        if self.speeds.is_empty() {
            return Err(input(
                "daf.speeds",
                "is empty: give at least one train speed (m/s)",
            ));
        }
        self.track.validate().map_err(|e| e.within("track"))?;
        self.check_speeds()?;
        let per_wavelength = self
            .layers_per_wavelength
            .unwrap_or(ThinLayerSoil::DEFAULT_PER_WAVELENGTH);
        let (reference, contact) = self.reference(per_wavelength)?;
        self.check_equivalent_linear()?;
        let (cases, factors) = self.cases(&reference, contact, per_wavelength)?;
        let overrides = GridOverrides {
            window_length: self.window_length,
            max_wavenumber: self.max_wavenumber,
        };
        let grid = automatic_grid(&self.train, &self.track, &reference, overrides).map_err(
            |e| match e {
                SemiAnalyticalError::Parameter(p) => {
                    SemiAnalyticalError::Parameter(p.within("daf"))
                }
                other => other,
            },
        )?;
        Ok(DafRun {
            track: self.track.clone(),
            train: self.train.clone(),
            reference,
            cases,
            factors,
            grid,
            grid_automatic: overrides == GridOverrides::default(),
            contact_half_width: contact,
            layers_per_wavelength: per_wavelength,
            profile: match &self.ground {
                Ground::Soil(p) => Some(p.clone()),
                Ground::Winkler(_) => None,
            },
            equivalent_linear: self.equivalent_linear.clone(),
            receivers: self.receivers.clone(),
            field: self.field_speed()?,
        })
    }

    /// Each speed > 0, in the trusted domain, and given once.
    fn check_speeds(&self) -> Result<(), SemiAnalyticalError> {
        for (i, &v) in self.speeds.iter().enumerate() {
            let key = format!("daf.speeds[{}]", i + 1);
            positive(&key, v)?;
            domain::SPEED.check(&key, v)?;
            // A speed twice would be two rows of one speed (with the equivalent-linear chain,
            // two different ones: the second started from the first's states).
            if let Some(j) = self.speeds[..i].iter().position(|&w| w == v) {
                return Err(ParameterError::new(
                    &key,
                    v,
                    format!("repeats daf.speeds[{}]: give each speed once", j + 1),
                )
                .into());
            }
        }
        Ok(())
    }

    /// The ground at the original moduli and, on a soil, the strip's half-width: a Winkler
    /// bed takes none of the soil's keys.
    fn reference(
        &self,
        per_wavelength: f64,
    ) -> Result<(Foundation, Option<f64>), SemiAnalyticalError> {
        match &self.ground {
            Ground::Winkler(w) => {
                self.undamped_critical(w)?;
                if self.contact_half_width.is_some() {
                    return Err(input(
                        "daf.contact_half_width",
                        "is the width of the strip on a soil; a Winkler bed has none",
                    ));
                }
                if !self.modulus_factors.is_empty() {
                    return Err(input(
                        "daf.modulus_factors",
                        "scales soil layers; a Winkler bed has none",
                    ));
                }
                if let Some(n) = self.layers_per_wavelength {
                    return Err(input(
                        "daf.layers_per_wavelength",
                        format!(
                            "= {n}: it sets the thin sublayers of a soil; a Winkler bed has none"
                        ),
                    ));
                }
                Ok((Foundation::Winkler(*w), None))
            }
            Ground::Soil(p) => {
                p.check_domain().map_err(|e| e.within("soil"))?;
                self.layers_damped(p)?;
                let b = self.contact_half_width()?;
                Ok((soil(p, b, per_wavelength)?, Some(b)))
            }
        }
    }

    /// One case per speed, its ground scaled by the modulus factors in force at it, and the
    /// factors applied (empty without modulus factors; 1 below the first entry).
    fn cases(
        &self,
        reference: &Foundation,
        contact: Option<f64>,
        per_wavelength: f64,
    ) -> Result<(Vec<SpeedCase>, Vec<Vec<f64>>), SemiAnalyticalError> {
        let factor_table = match &self.ground {
            Ground::Soil(p) => self.factor_table(p)?,
            Ground::Winkler(_) => Vec::new(),
        };
        let mut cases = Vec::with_capacity(self.speeds.len());
        let mut factors = Vec::new();
        for &speed in &self.speeds {
            let applied = factor_table
                .iter()
                .rev()
                .find(|m| m.from_speed <= speed)
                .map(|m| m.factors.clone());
            let foundation = match (&applied, &self.ground, contact) {
                (Some(f), Ground::Soil(p), Some(b)) => soil(&scaled(p, f)?, b, per_wavelength)?,
                _ => reference.clone(),
            };
            if !factor_table.is_empty() {
                // Speeds below the first entry keep their moduli (factor 1 each).
                let n = factor_table[0].factors.len();
                factors.push(applied.unwrap_or_else(|| vec![1.0; n]));
            }
            cases.push(SpeedCase { speed, foundation });
        }
        Ok((cases, factors))
    }
}

fn input(key: impl Into<String>, rule: impl Into<String>) -> SemiAnalyticalError {
    SemiAnalyticalError::Input {
        key: key.into(),
        rule: rule.into(),
    }
}

/// Per soil layer above the half-space, top first: its damping ratio and the lowest its
/// equivalent-linear curve can give it (the same without a curve).
fn layer_dampings<'a>(
    p: &'a Profile,
    eql: Option<&'a DafEquivalentLinear>,
) -> impl Iterator<Item = (f64, f64)> + 'a {
    p.layers().iter().enumerate().map(move |(i, l)| {
        let xi = l.material.damping;
        let curve = eql.and_then(|e| e.curves.get(i)).and_then(Option::as_ref);
        (xi, curve.map_or(xi, |c| c.lowest_damping(xi)))
    })
}

/// The least hysteretic damping ratio of a soil layer above the half-space in `critvel daf`
/// (see [`DafSpec::validate`]).
pub const MIN_LAYER_DAMPING: f64 = 1e-3;

/// The thin-layer ground of `profile` under a strip of half-width `b` (m).
fn soil(profile: &Profile, b: f64, per_wavelength: f64) -> Result<Foundation, ParameterError> {
    let tls = ThinLayerSoil::new(profile, per_wavelength).map_err(|e| e.within("daf"))?;
    let s = SoilFoundation::new(tls, b).map_err(|e| e.within("daf"))?;
    Ok(Foundation::Soil(s))
}

/// The profile with each material's Young's modulus multiplied by its factor (damping kept).
fn scaled(p: &Profile, factors: &[f64]) -> Result<Profile, ParameterError> {
    let states: Vec<LayerState> = p
        .materials()
        .zip(factors)
        .map(|(m, &f)| LayerState {
            modulus_factor: f,
            damping: m.damping,
        })
        .collect();
    softened(p, &states).map_err(|e| e.within("daf.modulus_factors"))
}
