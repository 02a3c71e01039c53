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

use super::grid::{automatic_grid, GridOverrides};
use rayon::prelude::*;

use super::equivalent_linear::{equivalent_linear_curve, softened, DafEquivalentLinear};
use super::field::{plane_field, FieldPlane};
use super::ground::{ground_response, FIELD_SUBLAYERS};
use super::{
    daf_curve, finite, respond, DafCurve, SemiAnalyticalError, SpeedCase, QUASI_STATIC_SPEED,
};
use crate::analytical::winkler_critical_speed;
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
use crate::progress::Watch;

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
        let per_wavelength = self
            .layers_per_wavelength
            .unwrap_or(ThinLayerSoil::DEFAULT_PER_WAVELENGTH);
        let (reference, contact) = match &self.ground {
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
                (Foundation::Winkler(*w), None)
            }
            Ground::Soil(p) => {
                p.check_domain().map_err(|e| e.within("soil"))?;
                self.layers_damped(p)?;
                let b = self.contact_half_width()?;
                (soil(p, b, per_wavelength)?, Some(b))
            }
        };
        self.check_equivalent_linear()?;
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

    /// `[daf.field]`: on a soil only, its keys valid, its speed one of `speeds`: the plane and
    /// that speed's index.
    fn field_speed(&self) -> Result<Option<(FieldPlane, usize)>, SemiAnalyticalError> {
        let Some(plane) = self.field else {
            return Ok(None);
        };
        if matches!(self.ground, Ground::Winkler(_)) {
            return Err(input(
                "daf.field",
                "is a plane of a soil; a Winkler bed has none",
            ));
        }
        plane.validate()?;
        match self.speeds.iter().position(|&v| v == plane.speed) {
            Some(i) => Ok(Some((plane, i))),
            None => Err(ParameterError::new(
                "daf.field.speed",
                plane.speed,
                format!(
                    "must be one of daf.speeds ({:?} m/s): the field is that speed's ground",
                    self.speeds
                ),
            )
            .into()),
        }
    }

    /// `[daf.equivalent_linear]` and `[[daf.receivers]]`: on a soil only, the iteration not
    /// with modulus factors, one curve per layer and the half-space, receivers in the soil.
    fn check_equivalent_linear(&self) -> Result<(), SemiAnalyticalError> {
        let profile = match &self.ground {
            Ground::Soil(p) => p,
            Ground::Winkler(_) => {
                if self.equivalent_linear.is_some() {
                    return Err(input(
                        "daf.equivalent_linear",
                        "softens soil layers; a Winkler bed has none",
                    ));
                }
                if !self.receivers.is_empty() {
                    return Err(input(
                        "daf.receivers",
                        "are points of a soil; a Winkler bed has none",
                    ));
                }
                return Ok(());
            }
        };
        for (i, r) in self.receivers.iter().enumerate() {
            let key = format!("daf.receivers[{}]", i + 1);
            if !r.y.is_finite() {
                return Err(ParameterError::new(
                    &format!("{key}.y"),
                    r.y,
                    "must be a finite number (m across the track)",
                )
                .into());
            }
            if !(r.depth.is_finite() && r.depth >= 0.0) {
                return Err(ParameterError::new(&format!("{key}.z"), r.depth, "must be a depth >= 0 (m below the ground surface; a point above it is not in the soil)").into());
            }
        }
        let Some(eql) = &self.equivalent_linear else {
            return Ok(());
        };
        eql.settings
            .validate()
            .map_err(|e| e.within("daf.equivalent_linear"))?;
        if !self.modulus_factors.is_empty() {
            return Err(input(
                "daf.equivalent_linear",
                "and daf.modulus_factors both set the soil's moduli per speed: give one of them",
            ));
        }
        let n = profile.layers().len() + 1;
        if eql.curves.len() != n {
            return Err(input(
                "daf.equivalent_linear",
                format!(
                    "has {} layer curves for {n} soil layers (the half-space included)",
                    eql.curves.len()
                ),
            ));
        }
        if eql.curves.iter().all(Option::is_none) {
            return Err(input(
                "daf.equivalent_linear",
                "needs at least one soil layer with a modulus_curve",
            ));
        }
        if eql.depths_per_layer == 0 || eql.depths_per_layer > 50 {
            return Err(ParameterError::new(
                "daf.equivalent_linear.depths_per_layer",
                eql.depths_per_layer as f64,
                "must be between 1 and 50",
            )
            .into());
        }
        Ok(())
    }

    /// Every soil layer above the half-space must be damped by at least
    /// [`MIN_LAYER_DAMPING`], and so must every damping its equivalent-linear curve can give.
    /// An undamped layer traps surface waves whose poles lie on the real wavenumber axis:
    /// the k2 integral of eq. 4.3 then has no ordinary value, and its adaptive quadrature and
    /// the ray table refine without end (a Profile 3 speed takes 0.4 s at 3 % damping in the
    /// top layer, 5.8 s at 0.01 % and does not end at 0). The half-space may be undamped: its
    /// waves radiate through the base of the thin-layer model.
    fn layers_damped(&self, p: &Profile) -> Result<(), SemiAnalyticalError> {
        for (i, (xi, lowest)) in layer_dampings(p, self.equivalent_linear.as_ref()).enumerate() {
            if lowest < MIN_LAYER_DAMPING || lowest.is_nan() {
                let why = format!("the semi-analytical method needs a damping ratio of at least {MIN_LAYER_DAMPING} in every layer above the half-space (an undamped layer traps surface waves on the real wavenumber axis, where the integral of eq. 4.3 does not converge; soils have 0.01-0.05)");
                let key = |k: &str| format!("soil.layers[{}].{k}", i + 1);
                return Err(if xi < MIN_LAYER_DAMPING {
                    ParameterError::new(&key("damping"), lowest, why)
                } else {
                    // The key names a curve: its value is a name, which the caller knows
                    // (`curve` is replaced by it); the number is the curve's lowest damping.
                    ParameterError::written(
                        &key("modulus_curve"),
                        "its curve",
                        format!("its lowest damping ratio {} is below the minimum: {why}; a Darendeli curve's lowest damping is its D_min, which falls towards 0 as the loading frequency nears 0.0325 Hz: raise its frequency", crate::error::Short(lowest)),
                    )
                }
                .into());
            }
        }
        Ok(())
    }

    /// A bare beam on an undamped Winkler bed has real poles at and above its critical speed
    /// sqrt(2 sqrt(k EI) / m): no steady response exists there, and the FFT would return
    /// numbers that depend on where its bins fall. Such speeds are errors.
    fn undamped_critical(&self, w: &WinklerFoundation) -> Result<(), SemiAnalyticalError> {
        let Track::Beam(b) = &self.track else {
            return Ok(());
        };
        if w.viscous_damping > 0.0 {
            return Ok(());
        }
        let c_cr = winkler_critical_speed(
            w.stiffness + b.foundation_stiffness,
            b.rail_bending_stiffness,
            b.rail_mass,
        );
        if let Some((i, &v)) = self
            .speeds
            .iter()
            .enumerate()
            .find(|(_, &v)| v >= 0.999 * c_cr)
        {
            return Err(input(
                format!("daf.speeds[{}]", i + 1),
                format!("= {v} m/s: an undamped beam on a Winkler bed has no steady response at or above its critical speed {c_cr:.2} m/s; give foundation.viscous_damping > 0 or lower speeds"),
            ));
        }
        Ok(())
    }

    /// The strip half-width: given, else the ballast's effective half-width b alpha
    /// (ballasted); a slab or a bare beam on a soil needs it given.
    fn contact_half_width(&self) -> Result<f64, SemiAnalyticalError> {
        if let Some(b) = self.contact_half_width {
            return Ok(positive("daf.contact_half_width", b)?);
        }
        match &self.track {
            Track::Ballasted(t) => Ok(t.half_width * t.ballast_alpha),
            Track::Slab(_) | Track::Beam(_) => Err(input(
                "daf.contact_half_width",
                "is missing: give the half-width (m) of the strip through which the track loads the soil (for a slab, usually track.half_width)",
            )),
        }
    }

    /// The modulus factors checked: one per soil layer and the half-space, each > 0, the
    /// entries in increasing speed.
    fn factor_table(&self, p: &Profile) -> Result<Vec<ModulusFactors>, SemiAnalyticalError> {
        let n = p.layers().len() + 1;
        let mut previous: Option<f64> = None;
        for (i, e) in self.modulus_factors.iter().enumerate() {
            let key = format!("daf.modulus_factors[{}]", i + 1);
            let from = positive(&format!("{key}.from_speed"), e.from_speed)?;
            if e.factors.len() != n {
                return Err(input(
                    format!("{key}.factors"),
                    format!(
                        "has {} values: give one per soil layer, the half-space included ({n})",
                        e.factors.len()
                    ),
                ));
            }
            for (j, &f) in e.factors.iter().enumerate() {
                positive(&format!("{key}.factors[{}]", j + 1), f)?;
            }
            if let Some(prev) = previous.filter(|&prev| from <= prev) {
                return Err(input(
                    format!("{key}.from_speed"),
                    format!("= {from} m/s: entries must be in increasing speed (the previous one starts at {prev} m/s)"),
                ));
            }
            previous = Some(from);
        }
        Ok(self.modulus_factors.clone())
    }
}

impl DafRun {
    /// The DAF curve, `watch` told of each speed (a stage labelled "daf" of one unit per speed)
    /// and asked before each whether to stop: with equivalent-linear soil each speed iterated
    /// to its moduli, and the receivers' histories on the final ground.
    pub fn run(&self, watch: &dyn Watch) -> Result<DafCurve, SemiAnalyticalError> {
        watch.start("daf", self.cases.len() as u64);
        let curve = self.run_watched(watch);
        watch.finish();
        curve
    }

    fn run_watched(&self, watch: &dyn Watch) -> Result<DafCurve, SemiAnalyticalError> {
        let mut curve = match (
            &self.equivalent_linear,
            &self.profile,
            self.contact_half_width,
        ) {
            (Some(eql), Some(profile), Some(b)) => {
                let speeds: Vec<f64> = self.cases.iter().map(|c| c.speed).collect();
                // The quasi-static reference stays at the small-strain moduli.
                let mut curve =
                    reference_only(&self.track, &self.train, &self.reference, self.grid)?;
                let iterated = equivalent_linear_curve(
                    &self.track,
                    &self.train,
                    profile,
                    b,
                    self.layers_per_wavelength,
                    eql,
                    &speeds,
                    self.grid,
                    watch,
                )?;
                for (e, rail) in iterated {
                    curve.speeds.push(finite(rail)?);
                    curve.equivalent_linear.push(e);
                }
                curve
            }
            _ => daf_curve(
                &self.track,
                &self.train,
                &self.reference,
                &self.cases,
                self.grid,
                watch,
            )?,
        };
        if !self.receivers.is_empty() {
            curve.ground = (0..self.cases.len())
                .into_par_iter()
                .map(|i| {
                    ground_response(
                        &self.track,
                        &self.train,
                        &self.ground_of(&curve, i)?,
                        self.cases[i].speed,
                        self.grid,
                        &self.receivers,
                        false,
                    )
                })
                .collect::<Result<_, _>>()?;
        }
        if let Some((plane, i)) = &self.field {
            curve.field = Some(plane_field(
                &self.track,
                &self.train,
                &self.ground_of(&curve, *i)?,
                self.grid,
                plane,
            )?);
        }
        Ok(curve)
    }
}

/// What a DAF run costs ([`DafRun::work`]).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct DafWork {
    /// Sum over the speeds (and runs) of panels x sublayers of one evaluation.
    pub total: f64,
    /// The speed (m/s) whose evaluation costs most, its k2 panels and its sublayers.
    pub speed: f64,
    pub panels: usize,
    pub sublayers: usize,
    /// The share of `total` spent on the ground's points (receivers and field plane).
    pub ground: f64,
}

/// The work of one run of a speed's equivalent-linear iteration in units of a linear speed's
/// (the strains at depth at strain accuracy): measured 4.5 on `examples/ledsgard-eql.toml` (its
/// 40 runs over 30 speeds in 53 s on two cores) and 6-10 on single runs of it at 19, 40 and
/// 56 m/s (their set-up and outputs included; docs/performance.md, "Cost estimates").
pub const EQUIVALENT_LINEAR_RUN_WORK: f64 = 6.0;

impl DafRun {
    /// The work of the run, for cost estimates: per speed, the work of one k_eq evaluation
    /// ([`SoilFoundation::evaluation_work`]) at the grid's largest wavenumber on the ray
    /// omega = k1 c, where it is largest; an equivalent-linear speed counts the runs of
    /// [`crate::methods::equivalent_linear::IterationStart::estimated_runs`] (`max_iterations` from small strain, at most 1.5
    /// from the speed below it), each [`EQUIVALENT_LINEAR_RUN_WORK`] times a linear speed's.
    /// Nothing on a Winkler bed, whose k_eq is a closed form.
    pub fn work(&self) -> DafWork {
        let k_max = self.grid.dk * (self.grid.n / 2) as f64;
        let lowest = self
            .cases
            .iter()
            .map(|c| c.speed)
            .fold(f64::INFINITY, f64::min);
        let runs_at = |speed: f64| {
            self.equivalent_linear.as_ref().map_or(1.0, |e| {
                let runs = e
                    .start
                    .estimated_runs(e.settings.max_iterations, speed <= lowest);
                EQUIVALENT_LINEAR_RUN_WORK * runs
            })
        };
        let light = self.light_damping_factor();
        let field = self.field.as_ref().map(|(plane, i)| (plane.points(), *i));
        let mut work = DafWork::default();
        for (i, c) in self.cases.iter().enumerate() {
            if let Foundation::Soil(s) = &c.foundation {
                let (panels, sublayers) = s.evaluation_work(k_max, c.speed * k_max);
                let one = light * (panels * sublayers) as f64;
                work.total += runs_at(c.speed) * one;
                // The ground's points: the receivers at every speed, the plane at its own.
                let mut points: Vec<&FieldPoint> = self.receivers.iter().collect();
                if let Some((plane, _)) = field.as_ref().filter(|f| f.1 == i) {
                    points.extend(plane);
                }
                if !points.is_empty() {
                    let reach = points.iter().fold(0.0_f64, |a, p| a.max(p.y.abs()));
                    let (p, n) = s.field_work(k_max, c.speed * k_max, reach, FIELD_SUBLAYERS);
                    let ground = light * GROUND_WORK * (p * n) as f64;
                    work.total += ground;
                    work.ground += ground;
                }
                if one > (work.panels * work.sublayers) as f64 {
                    (work.speed, work.panels, work.sublayers) = (c.speed, panels, sublayers);
                }
            }
        }
        work
    }

    /// The growth of the work with light damping: the adaptive k2 quadrature (eq. 4.3)
    /// resolves a ground pole of relative width about xi by halving panels, so its work grows
    /// with ln(1 / xi) of the least damped layer above the half-space (its lowest curve damping
    /// when iterated). Measured on Profile 3 with the top layer's xi from 0.03 down to 1e-4 (0.36,
    /// 0.75, 1.81, 3.13, 4.67 and 5.77 s for one speed): 1 + 2.3 ln(0.03 / xi) below 0.03, an
    /// upper bound at every point but the last (16 against 14 times).
    fn light_damping_factor(&self) -> f64 {
        const REFERENCE: f64 = 0.03;
        let Some(p) = &self.profile else {
            return 1.0;
        };
        let least = layer_dampings(p, self.equivalent_linear.as_ref())
            .map(|(_, lowest)| lowest)
            .fold(REFERENCE, f64::min)
            .max(MIN_LAYER_DAMPING);
        1.0 + 2.3 * (REFERENCE / least).ln()
    }

    /// The soil of speed `i` as the curve ran it: softened to its equivalent-linear moduli
    /// when iterated, else the speed's own.
    fn ground_of(&self, curve: &DafCurve, i: usize) -> Result<SoilFoundation, SemiAnalyticalError> {
        let foundation = match (curve.equivalent_linear.get(i), &self.profile) {
            (Some(e), Some(p)) => soil(
                &softened(p, &e.result.states)?,
                self.contact_half_width.expect("a soil has a strip"),
                self.layers_per_wavelength,
            )?,
            _ => self.cases[i].foundation.clone(),
        };
        match foundation {
            Foundation::Soil(s) => Ok(s),
            Foundation::Winkler(_) => Err(input(
                "daf.receivers",
                "are points of a soil; a Winkler bed has none",
            )),
        }
    }
}

/// The curve with the quasi-static reference only.
fn reference_only(
    track: &Track,
    train: &Train,
    reference: &Foundation,
    grid: WavenumberGrid,
) -> Result<DafCurve, SemiAnalyticalError> {
    Ok(DafCurve {
        grid,
        reference: finite(respond(track, train, reference, QUASI_STATIC_SPEED, grid))?,
        speeds: Vec::new(),
        equivalent_linear: Vec::new(),
        ground: Vec::new(),
        field: None,
    })
}

fn input(key: impl Into<String>, rule: impl Into<String>) -> SemiAnalyticalError {
    SemiAnalyticalError::Input {
        key: key.into(),
        rule: rule.into(),
    }
}

/// The thin-layer ground of `profile` under a strip of half-width `b` (m).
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

/// The work of the ground's points per unit of [`SoilFoundation::field_work`] at the grid's top,
/// in units of one k_eq evaluation's work: measured on `examples/profile3-field.toml` (its
/// surface plane of 41 points, 20 s of the 20.2 s run).
const GROUND_WORK: f64 = 13.0;

/// The least hysteretic damping ratio of a soil layer above the half-space in `critvel daf`
/// (see [`DafSpec::validate`]).
pub const MIN_LAYER_DAMPING: f64 = 1e-3;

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
