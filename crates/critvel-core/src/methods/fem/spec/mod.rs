//! A 3D run described in the terms of the case file's `[fem]` table (keys and defaults in
//! `docs/case-files.md`), and every rule that turns it into a validated model and passage:
//! [`FemSpec::validate`] gives a [`FemRun`], whose [`FemRun::build`] makes the coupled
//! model ([`super::track_model`]) and [`FemRun::run`] runs the passage. The `critvel fem`
//! command only maps TOML onto [`FemSpec`]; a library caller gets the same checks.
//!
//! Keys in error messages are the case file's (`fem.mesh.x_element`, `fem.layers[2]`), so a
//! message reads the same from the command line and from the library.
//!
//! ```
//! use critvel_core::methods::fem::spec::{
//!     FemLayer, FemSpec, MaterialSpec, MeshKeys, RailKeys, RailpadKeys,
//! };
//! use critvel_core::physics::train::{Axle, Train};
//!
//! let soil = |e: f64| MaterialSpec {
//!     youngs_modulus: e,
//!     poisson_ratio: 0.3,
//!     density: 1800.0,
//!     damping: Default::default(),
//! };
//! let mut spec = FemSpec::new(
//!     30.0, // m/s
//!     MeshKeys::new(6.0, 3.0, 0.3, 0.25),
//!     vec![
//!         FemLayer::new(0.6, 0.3, soil(150e6)),
//!         FemLayer::new(1.5, 0.5, soil(60e6)),
//!     ],
//!     RailKeys::new(6.4e6, 60.0),
//!     RailpadKeys::new(200e6),
//! );
//! spec.duration = Some(0.02);
//! spec.max_frequency = Some(5.0);
//! // A bare rail: pads on single nodes need damping (docs/fem.md "The rail's substeps").
//! spec.railpads.damping = Some(20e3); // N s/m
//! let train = Train::new(vec![Axle { position: 0.0, load: 180e3 }]).unwrap();
//! let run = spec.validate(&train).unwrap();
//! let (_model, result) = run.run(|_, _| {}).unwrap();
//! assert!(result.steps > 0 && result.histories.len() == 2); // rail and sleeper at 3 m
//! ```

mod materials;
mod mesh;
mod outputs;
mod passage;
mod ranges;
mod run;
mod sleepers;
mod soil;
mod track;
mod vehicles;

use super::columns::ColumnLayout;
use super::error::FemError;
use super::explicit::Precision;
use super::model::{Face, StiffnessDamping};
use super::receivers::Receiver;
use super::track_model::TrackModelSpec;
use super::vehicle::QuarterCar;
use crate::error::{positive, ParameterError};
use crate::physics::soil::modulus_reduction::ModulusCurve;
use crate::physics::track::Track;
use crate::physics::train::Train;

pub use materials::{Damping, MaterialSpec};
pub use outputs::{OutputKeys, DEFAULT_SPECTRA_MAX_FREQUENCY};
pub use run::{FemPass, FemRun};
pub use sleepers::{SleeperBending, SleeperKeys, SLEEPER_CONCRETE_MODULUS, SLEEPER_MODES};
pub use soil::{EquivalentLinearMode, FemEquivalentLinear, SoilOutputKeys, StrainKeys};
pub use track::{RailKeys, RailpadKeys};
pub use vehicles::{VehicleKeys, VehiclePreset, VEHICLE_PRESETS};

/// `[fem]`: the 3D run. `None` takes the documented default.
#[derive(Debug, Clone, PartialEq)]
pub struct FemSpec {
    /// Train speed (m/s).
    pub speed: f64,
    /// Simulated time (s); default: until the end of the train has left the model.
    pub duration: Option<f64>,
    /// Position of the front of the train at t = 0 (m along the model), default 0.
    pub start: Option<f64>,
    /// Length (m) over which each load grows after entering and falls before leaving,
    /// default 5 m (at most a fifth of the model).
    pub lead_in: Option<f64>,
    /// Safety factor on the stable steps, (0, 1], default 0.9.
    pub safety: Option<f64>,
    /// Rail substeps per soil step (default: as few as the rail's stable step allows).
    pub substeps: Option<usize>,
    /// The element kernel's arithmetic (`Precision`; docs/fem.md "Precision").
    pub precision: Precision,
    /// The soil's time step by hand (s); must not exceed the stable step.
    pub time_step: Option<f64>,
    /// What the beta term of the Rayleigh damping acts on (default: all of K, eq. 6.7).
    pub stiffness_damping: StiffnessDamping,
    /// The two frequencies (Hz) of eq. 6.8-6.9 for materials given a damping ratio,
    /// increasing, default [5, 20] (the thesis).
    pub damping_frequencies: Option<[f64; 2]>,
    /// The base: `Fixed` (the thesis, default) or `Absorbing`.
    pub base: Face,
    /// The ends and the far side: `Absorbing` (Lysmer dashpots, default) or `Fixed`.
    pub sides: Face,
    /// Highest frequency (Hz) the mesh must resolve, default 10.
    pub max_frequency: Option<f64>,
    /// Elements per shear wavelength at `max_frequency`, default 6.
    pub elements_per_wavelength: Option<f64>,
    /// Receiver samples every this many soil steps, default 1.
    pub record_every: Option<usize>,
    /// Also compute the static state under self-weight (gravity preload).
    pub gravity: bool,
    pub mesh: MeshKeys,
    /// Meshed layers, top (the ballast) to the base.
    pub layers: Vec<FemLayer>,
    /// Box regions with their own material or void.
    pub regions: Vec<FemRegion>,
    /// Ground-improvement column layouts (thesis §7.3.2), each made into box regions.
    pub columns: Vec<FemColumns>,
    pub rail: RailKeys,
    pub railpads: RailpadKeys,
    /// The 2D track of the same site (`[track]` of `critvel daf`), whose rail and railpads
    /// the rail and pad keys default to: one of its two rails, its pads over one spacing.
    pub track: Option<Track>,
    pub sleepers: Option<SleeperKeys>,
    /// Quarter-car vehicles per wheel instead of moving constant loads.
    pub vehicles: Option<VehicleKeys>,
    /// Named receivers; default: the rail and the sleeper at mid-length.
    pub receivers: Option<Vec<(String, Receiver)>>,
    pub output: OutputKeys,
    /// Stress points and strains recorded in the soil.
    pub soil: SoilOutputKeys,
    /// The equivalent-linear soil (thesis §6.5.1): the layers with a `modulus_curve` take
    /// part; None runs the soil linear.
    pub equivalent_linear: Option<FemEquivalentLinear>,
}

/// `[fem.mesh]`.
#[derive(Debug, Clone, Copy, PartialEq, serde::Deserialize, serde::Serialize)]
#[serde(deny_unknown_fields)]
pub struct MeshKeys {
    /// Model length along the track (m).
    pub length: f64,
    /// Half width from the track centre (m).
    pub width: f64,
    /// Element size along the track (m), all depths; must divide `length`.
    pub x_element: f64,
    /// Element size across (m) over `fine_width`.
    pub y_element: f64,
    /// Width from the centre (m) meshed with `y_element`, default 3.
    pub fine_width: Option<f64>,
    /// Largest element across (m) in the graded far field, default the largest layer
    /// `element_size`.
    pub y_element_max: Option<f64>,
    /// Geometric growth of the element size with depth and width, in [1, 3], default 1.2.
    pub stretch: Option<f64>,
}

impl MeshKeys {
    /// A mesh of `length` x `width` (m) with elements `x_element` along and `y_element`
    /// across (m), the other keys at their defaults.
    pub fn new(length: f64, width: f64, x_element: f64, y_element: f64) -> Self {
        Self {
            length,
            width,
            x_element,
            y_element,
            fine_width: None,
            y_element_max: None,
            stretch: None,
        }
    }
}

/// One `[[fem.layers]]` entry.
#[derive(Debug, Clone, PartialEq)]
pub struct FemLayer {
    /// For messages and reports (default `layer n`).
    pub name: Option<String>,
    /// Thickness (m).
    pub thickness: f64,
    /// Largest element size in the layer (m).
    pub element_size: f64,
    pub material: MaterialSpec,
    /// The layer's modulus-reduction and damping curve: it takes part in the
    /// equivalent-linear iteration (`FemSpec::equivalent_linear`).
    pub modulus_curve: Option<ModulusCurve>,
}

impl FemLayer {
    /// An unnamed layer without a modulus curve.
    pub fn new(thickness: f64, element_size: f64, material: MaterialSpec) -> Self {
        Self {
            name: None,
            thickness,
            element_size,
            material,
            modulus_curve: None,
        }
    }
}

/// One `[[fem.regions]]` entry: a box with its own material, or void (`material` None).
#[derive(Debug, Clone, PartialEq)]
pub struct FemRegion {
    pub name: Option<String>,
    /// Corners [x, y, z] (m).
    pub min: [f64; 3],
    pub max: [f64; 3],
    /// None: empty space (air beside an embankment).
    pub material: Option<MaterialSpec>,
}

/// One `[[fem.columns]]` entry: a layout of ground-improvement columns
/// ([`ColumnLayout`]: ladder, grid or single, square columns of the round ones' area) and
/// their material (the thesis' lime-cement columns: E 500 MPa, nu 0.49, rho 1900 kg/m3,
/// §7.3.2).
#[derive(Debug, Clone, PartialEq)]
pub struct FemColumns {
    /// For messages and reports (default `columns n`).
    pub name: Option<String>,
    pub layout: ColumnLayout,
    pub material: MaterialSpec,
}

fn finite(key: &str, v: f64) -> Result<f64, ParameterError> {
    if v.is_finite() {
        Ok(v)
    } else {
        Err(ParameterError::new(key, v, "must be a finite number"))
    }
}

impl FemSpec {
    /// The base's default condition: fixed (the thesis).
    pub const DEFAULT_BASE: Face = Face::Fixed;
    /// The ends' and far side's default condition: absorbing (Lysmer dashpots).
    pub const DEFAULT_SIDES: Face = Face::Absorbing;

    /// A run at `speed` (m/s) on `mesh` with `layers` (top first), `rail` and `railpads`,
    /// every other key at its default (no sleepers, no regions, constant loads).
    pub fn new(
        speed: f64,
        mesh: MeshKeys,
        layers: Vec<FemLayer>,
        rail: RailKeys,
        railpads: RailpadKeys,
    ) -> Self {
        Self {
            speed,
            duration: None,
            start: None,
            lead_in: None,
            safety: None,
            precision: Precision::default(),
            substeps: None,
            time_step: None,
            stiffness_damping: StiffnessDamping::default(),
            damping_frequencies: None,
            base: Self::DEFAULT_BASE,
            sides: Self::DEFAULT_SIDES,
            max_frequency: None,
            elements_per_wavelength: None,
            record_every: None,
            gravity: false,
            mesh,
            layers,
            regions: Vec::new(),
            columns: Vec::new(),
            rail,
            railpads,
            track: None,
            sleepers: None,
            vehicles: None,
            receivers: None,
            output: OutputKeys::default(),
            soil: SoilOutputKeys::default(),
            equivalent_linear: None,
        }
    }

    /// Checks every rule and fills the defaults: the run of `train` (half of each axle load
    /// on the rail of the half model). Every number given is first held to its range
    /// ([`crate::domain::FEM`]).
    pub fn validate(&self, train: &Train) -> Result<FemRun, FemError> {
        ranges::check(self)?;
        let settings = self.settings()?;
        let resolution = (settings.max_frequency, settings.per_wavelength);
        let mesh::MeshedLayers {
            mesh,
            materials,
            layer_names,
        } = mesh::mesh_and_materials(self, settings.frequencies, resolution)?;
        let (rail, pads, sleepers) = track::track(self, &mesh)?;
        let passage = passage::passage(self, train, &mesh)?;
        let receivers = passage::receivers(self, mesh.length)?;
        let outputs = self.output.resolve(mesh.length, &passage)?;
        let (soil, strain_every) = soil::record_spec(
            self,
            rail.y,
            settings.record_every,
            outputs.contour_time,
            passage.duration,
        )?;
        let layer_damping = soil::layer_damping(self)?;
        let layer_curves = self.layer_curves()?;
        Ok(FemRun {
            spec: TrackModelSpec {
                mesh,
                materials,
                base: self.base,
                sides: self.sides,
                rail,
                pads,
                sleepers,
                safety: settings.safety,
                substeps: self.substeps,
                time_step: self.time_step,
                wheel_stiffness: passage
                    .vehicles
                    .iter()
                    .map(QuarterCar::contact_stiffness)
                    .fold(0.0, f64::max),
                overrides: Default::default(),
                precision: self.precision,
            },
            passage,
            layer_names,
            receivers,
            record_every: settings.record_every,
            surface_every: outputs.surface_every,
            volume_times: outputs.volume_times,
            contour_time: outputs.contour_time,
            velocities: outputs.velocities,
            spectra: outputs.spectra,
            max_frequency: settings.max_frequency,
            elements_per_wavelength: settings.per_wavelength,
            gravity: self.gravity,
            damping_frequencies: settings.frequencies,
            layer_curves,
            layer_damping,
            equivalent_linear: self.equivalent_linear,
            soil,
            strain_every,
        })
    }

    /// The run's own settings with their defaults: the safety factor, the ratio damping's
    /// frequencies (eq. 6.8-6.9), the faces, the time step and the mesh's resolution.
    fn settings(&self) -> Result<Settings, FemError> {
        positive("fem.speed", self.speed)?;
        let safety = self.safety.unwrap_or(0.9);
        if !(safety > 0.0 && safety <= 1.0) {
            return Err(ParameterError::new(
                "fem.safety",
                safety,
                "must be in (0, 1] (a factor on the stable time step)",
            )
            .into());
        }
        let frequencies = match self.damping_frequencies {
            None => [5.0, 20.0],
            Some([a, b]) => {
                positive("fem.damping_frequencies[1]", a)?;
                positive("fem.damping_frequencies[2]", b)?;
                if a >= b {
                    return Err(FemError::input(
                        "fem.damping_frequencies",
                        format!("= [{a}, {b}]: give two increasing frequencies (Hz)"),
                    ));
                }
                [a, b]
            }
        };
        for (key, face) in [("fem.base", self.base), ("fem.sides", self.sides)] {
            if !matches!(face, Face::Fixed | Face::Absorbing) {
                return Err(FemError::input(
                    key,
                    format!("is {face:?}: must be fixed or absorbing"),
                ));
            }
        }
        if let Some(dt) = self.time_step {
            positive("fem.time_step", dt)?;
            if self.substeps.is_some() {
                return Err(FemError::input(
                    "fem.time_step",
                    format!("= {dt}: give either time_step (the soil's step) or substeps (the soil's step in rail steps), not both"),
                ));
            }
        }
        let max_frequency = positive("fem.max_frequency", self.max_frequency.unwrap_or(10.0))?;
        let per_wavelength = positive(
            "fem.elements_per_wavelength",
            self.elements_per_wavelength.unwrap_or(6.0),
        )?;
        let record_every = self.record_every.unwrap_or(1);
        if record_every == 0 {
            return Err(ParameterError::new(
                "fem.record_every",
                0.0,
                "must be at least 1 (soil steps between samples)",
            )
            .into());
        }
        Ok(Settings {
            safety,
            frequencies,
            max_frequency,
            per_wavelength,
            record_every,
        })
    }

    /// The layers' modulus curves (top first), with `[fem.equivalent_linear]` given exactly
    /// when a layer has one.
    fn layer_curves(&self) -> Result<Vec<Option<ModulusCurve>>, FemError> {
        let layer_curves: Vec<Option<ModulusCurve>> = self
            .layers
            .iter()
            .map(|l| l.modulus_curve.clone())
            .collect();
        match (&self.equivalent_linear, layer_curves.iter().any(Option::is_some)) {
            (Some(e), true) => e.settings.validate().map_err(|e| e.within("fem.equivalent_linear"))?,
            (Some(_), false) => return Err(FemError::input(
                "fem.equivalent_linear",
                "is given but no fem.layers entry has a modulus_curve: name the curves of the layers that soften",
            )),
            (None, true) => return Err(FemError::input(
                "fem.layers",
                "name a modulus_curve but [fem.equivalent_linear] is missing: add the table (it may be empty) to iterate the soil, or remove the curves",
            )),
            (None, false) => {}
        }
        Ok(layer_curves)
    }
}

/// The run's own settings, checked, with their defaults.
struct Settings {
    safety: f64,
    /// Hz, of the ratio damping (eq. 6.8-6.9).
    frequencies: [f64; 2],
    /// The resolution: highest frequency (Hz), elements per shear wavelength.
    max_frequency: f64,
    per_wavelength: f64,
    record_every: usize,
}

/// The error of a key neither given nor derivable from a `[track]`.
fn missing(key: &str) -> FemError {
    FemError::input(
        key,
        "is missing: give it, or a [track] to take it from (one of its rails, its pads and sleepers over one spacing)",
    )
}

#[cfg(test)]
pub(crate) mod tests;
