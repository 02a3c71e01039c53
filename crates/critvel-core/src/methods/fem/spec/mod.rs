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
//! let train = Train::new(vec![Axle { position: 0.0, load: 180e3 }]).unwrap();
//! let run = spec.validate(&train).unwrap();
//! let (_model, result) = run.run(|_, _| {}).unwrap();
//! assert!(result.steps > 0 && result.histories.len() == 2); // rail and sleeper at 3 m
//! ```

mod materials;
mod outputs;
mod track;

use super::error::FemError;
use super::mesh::{LayerMesh, MeshSpec, Region};
use super::model::{Face, StiffnessDamping, VOID};
use super::passage::{self, Passage, PassageResult, Probe, Receiver};
use super::track_model::{self, TrackModel, TrackModelSpec};
use super::vehicle::QuarterCar;
use crate::error::{positive, ParameterError};
use crate::physics::train::Train;

pub use materials::{Damping, MaterialSpec};
pub use outputs::OutputKeys;
pub use track::{RailKeys, RailpadKeys, SleeperKeys, VehicleKeys, VehiclePreset, VEHICLE_PRESETS};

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
    pub rail: RailKeys,
    pub railpads: RailpadKeys,
    pub sleepers: Option<SleeperKeys>,
    /// Quarter-car vehicles per wheel instead of moving constant loads.
    pub vehicles: Option<VehicleKeys>,
    /// Named receivers; default: the rail and the sleeper at mid-length.
    pub receivers: Option<Vec<(String, Receiver)>>,
    pub output: OutputKeys,
}

/// `[fem.mesh]`.
#[derive(Debug, Clone, Copy, PartialEq)]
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
}

impl FemLayer {
    /// An unnamed layer.
    pub fn new(thickness: f64, element_size: f64, material: MaterialSpec) -> Self {
        Self {
            name: None,
            thickness,
            element_size,
            material,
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

/// A validated 3D run: the model's description, the passage, the receivers and what to
/// write.
#[derive(Debug, Clone, PartialEq)]
pub struct FemRun {
    pub spec: TrackModelSpec,
    pub passage: Passage,
    /// Layer names (top first) for reports.
    pub layer_names: Vec<String>,
    pub receivers: Vec<(String, Receiver)>,
    /// Receiver samples every this many soil steps.
    pub record_every: usize,
    /// A ground-surface snapshot every this many soil steps (0: none).
    pub surface_every: usize,
    /// Times (s) of whole-volume snapshots, ascending, within the run.
    pub volume_times: Vec<f64>,
    /// Time (s) of the ground-surface picture (the Mach cone).
    pub contour_time: f64,
    /// The resolution asked for: highest frequency (Hz), elements per shear wavelength.
    pub max_frequency: f64,
    pub elements_per_wavelength: f64,
    /// Whether the self-weight state is computed.
    pub gravity: bool,
}

fn finite(key: &str, v: f64) -> Result<f64, ParameterError> {
    if v.is_finite() {
        Ok(v)
    } else {
        Err(ParameterError::new(key, v, "must be a finite number"))
    }
}

impl FemSpec {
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
            substeps: None,
            time_step: None,
            stiffness_damping: StiffnessDamping::Full,
            damping_frequencies: None,
            base: Face::Fixed,
            sides: Face::Absorbing,
            max_frequency: None,
            elements_per_wavelength: None,
            record_every: None,
            gravity: false,
            mesh,
            layers,
            regions: Vec::new(),
            rail,
            railpads,
            sleepers: None,
            vehicles: None,
            receivers: None,
            output: OutputKeys::default(),
        }
    }

    /// Checks every rule and fills the defaults: the run of `train` (half of each axle load
    /// on the rail of the half model).
    pub fn validate(&self, train: &Train) -> Result<FemRun, FemError> {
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
        let resolution = (max_frequency, per_wavelength);
        let (mesh, materials, layer_names) = self.mesh_and_materials(frequencies, resolution)?;
        let (rail, pads, sleepers) = track::track(self, &mesh)?;
        let passage = self.passage(train, &mesh)?;
        let receivers = self.receivers(mesh.length)?;
        let outputs = self.output.resolve(mesh.length, &passage)?;
        Ok(FemRun {
            spec: TrackModelSpec {
                mesh,
                materials,
                base: self.base,
                sides: self.sides,
                rail,
                pads,
                sleepers,
                safety,
                substeps: self.substeps,
                time_step: self.time_step,
                wheel_stiffness: passage
                    .vehicles
                    .iter()
                    .map(QuarterCar::contact_stiffness)
                    .fold(0.0, f64::max),
            },
            passage,
            layer_names,
            receivers,
            record_every,
            surface_every: outputs.surface_every,
            volume_times: outputs.volume_times,
            contour_time: outputs.contour_time,
            max_frequency,
            elements_per_wavelength: per_wavelength,
            gravity: self.gravity,
        })
    }

    /// The mesh, the materials of its layers and regions (each checked against the
    /// resolution rule) and the layers' names.
    fn mesh_and_materials(
        &self,
        frequencies: [f64; 2],
        (max_frequency, per_wavelength): (f64, f64),
    ) -> Result<(MeshSpec, Vec<super::model::FemMaterial>, Vec<String>), FemError> {
        if self.layers.is_empty() {
            return Err(FemError::input(
                "fem.layers",
                "is empty: give the meshed layers, top (ballast) to the base, each with thickness and element_size",
            ));
        }
        let m = &self.mesh;
        // The far field across is meshed up to this size (default: the largest layer's).
        let largest = self
            .layers
            .iter()
            .map(|l| l.element_size)
            .fold(0.0, f64::max);
        let y_element_max = m.y_element_max.unwrap_or(largest);
        let mut materials = Vec::new();
        let mut layers = Vec::new();
        let mut layer_names = Vec::new();
        for (i, l) in self.layers.iter().enumerate() {
            let loc = format!("fem.layers[{}]", i + 1);
            positive(&format!("{loc}.thickness"), l.thickness)?;
            positive(&format!("{loc}.element_size"), l.element_size)?;
            let material = l
                .material
                .material(&loc, frequencies, self.stiffness_damping)?;
            let name = l.name.clone().unwrap_or_else(|| loc.clone());
            let sizes = [
                (format!("{loc}.element_size"), l.element_size),
                ("fem.mesh.x_element".to_string(), m.x_element),
                ("fem.mesh.y_element".to_string(), m.y_element),
                ("fem.mesh.y_element_max".to_string(), y_element_max),
            ];
            materials::resolves(&name, &material, &sizes, max_frequency, per_wavelength)?;
            materials.push(material);
            layers.push(LayerMesh {
                thickness: l.thickness,
                element_size: l.element_size,
                material: i as u16,
            });
            layer_names.push(l.name.clone().unwrap_or_else(|| format!("layer {}", i + 1)));
        }
        let mut regions = Vec::new();
        for (i, r) in self.regions.iter().enumerate() {
            let loc = format!("fem.regions[{}]", i + 1);
            for a in 0..3 {
                finite(&format!("{loc}.min[{}]", a + 1), r.min[a])?;
                finite(&format!("{loc}.max[{}]", a + 1), r.max[a])?;
            }
            let index = match &r.material {
                None => VOID,
                Some(spec) => {
                    let material = spec.material(&loc, frequencies, self.stiffness_damping)?;
                    let name = r.name.clone().unwrap_or_else(|| loc.clone());
                    let sizes = [
                        ("fem.mesh.x_element".to_string(), m.x_element),
                        ("fem.mesh.y_element".to_string(), m.y_element),
                    ];
                    materials::resolves(&name, &material, &sizes, max_frequency, per_wavelength)?;
                    materials.push(material);
                    (materials.len() - 1) as u16
                }
            };
            regions.push(Region {
                name: r
                    .name
                    .clone()
                    .unwrap_or_else(|| format!("region {}", i + 1)),
                min: r.min,
                max: r.max,
                material: index,
            });
        }
        let mesh = MeshSpec {
            length: positive("fem.mesh.length", m.length)?,
            x_element: positive("fem.mesh.x_element", m.x_element)?,
            width: positive("fem.mesh.width", m.width)?,
            fine_width: positive("fem.mesh.fine_width", m.fine_width.unwrap_or(3.0))?,
            y_element: positive("fem.mesh.y_element", m.y_element)?,
            y_element_max: positive("fem.mesh.y_element_max", y_element_max)?,
            y_breaks: Vec::new(),
            stretch: m.stretch.unwrap_or(1.2),
            layers,
            regions,
        };
        let along = mesh.length / mesh.x_element;
        if (along - along.round()).abs() > 1e-6 * along.max(1.0) {
            return Err(ParameterError::new(
                "fem.mesh.x_element",
                mesh.x_element,
                format!(
                    "must divide fem.mesh.length = {} m into whole elements ({along:.3} here)",
                    mesh.length
                ),
            )
            .into());
        }
        if !(1.0..=3.0).contains(&mesh.stretch) {
            return Err(ParameterError::new(
                "fem.mesh.stretch",
                mesh.stretch,
                "must be between 1 and 3 (the thesis grades by 1.2)",
            )
            .into());
        }
        Ok((mesh, materials, layer_names))
    }

    /// The passage of `train` over the mesh: half of each axle load on the rail of the half
    /// model, the quarter cars, lead-in, start and duration.
    fn passage(&self, train: &Train, mesh: &MeshSpec) -> Result<Passage, FemError> {
        let wheels: Vec<(f64, f64)> = train
            .axles()
            .iter()
            .map(|a| (a.position, 0.5 * a.load))
            .collect();
        let vehicles = match &self.vehicles {
            None => Vec::new(),
            Some(v) => v.quarter_cars(&wheels)?,
        };
        let length = mesh.length;
        let lead_in = crate::error::non_negative(
            "fem.lead_in",
            self.lead_in.unwrap_or(5.0_f64.min(0.2 * length)),
        )?;
        let start = finite("fem.start", self.start.unwrap_or(0.0))?;
        let duration = match self.duration {
            Some(d) => positive("fem.duration", d)?,
            None => {
                let leaves = length + train.length() - start;
                if leaves <= 0.0 {
                    return Err(ParameterError::new(
                        "fem.start",
                        start,
                        format!("the whole train starts beyond the model (length {length} m)"),
                    )
                    .into());
                }
                leaves / self.speed
            }
        };
        let passage = Passage {
            speed: self.speed,
            wheels,
            start,
            ramp: lead_in,
            duration,
            vehicles,
        };
        passage.validate(length).map_err(|e| e.within("fem"))?;
        Ok(passage)
    }

    /// The receivers: by default the rail and the sleeper at mid-length. Names must be
    /// unique and not empty; coordinates finite.
    fn receivers(&self, length: f64) -> Result<Vec<(String, Receiver)>, FemError> {
        let entries = self.receivers.clone().unwrap_or_else(|| {
            vec![
                ("rail".into(), Receiver::Rail { x: 0.5 * length }),
                ("sleeper".into(), Receiver::Sleeper { x: 0.5 * length }),
            ]
        });
        let mut receivers: Vec<(String, Receiver)> = Vec::new();
        for (i, (name, r)) in entries.into_iter().enumerate() {
            let loc = format!("fem.receivers[{}]", i + 1);
            if name.is_empty() || name.contains([',', '"', '\n']) {
                return Err(FemError::input(
                    format!("{loc}.name"),
                    format!("= \"{name}\": give a name without commas or quotes"),
                ));
            }
            if receivers.iter().any(|(n, _)| n == &name) {
                return Err(FemError::input(
                    format!("{loc}.name"),
                    format!("= \"{name}\" is used twice"),
                ));
            }
            let coordinates = match r {
                Receiver::Rail { x } | Receiver::Sleeper { x } => vec![("x", x)],
                Receiver::Ground { x, y, z } => vec![("x", x), ("y", y), ("z", z)],
            };
            for (key, v) in coordinates {
                finite(&format!("{loc}.{key}"), v)?;
            }
            receivers.push((name, r));
        }
        Ok(receivers)
    }
}

impl FemRun {
    /// Builds the coupled model ([`track_model::build`]) and locates the receivers in it;
    /// the passage's loads checked against the rail's step. Errors are located in `fem`.
    pub fn build(&self) -> Result<(TrackModel, Vec<Probe>), FemError> {
        let model = track_model::build(&self.spec).map_err(|e| e.within("fem"))?;
        self.passage
            .check_step(model.track.rail().time_steps().1)
            .map_err(|e| e.within("fem"))?;
        let probes = self
            .receivers
            .iter()
            .map(|(name, r)| r.locate(&model, name))
            .collect::<Result<_, _>>()
            .map_err(|e| e.within("fem"))?;
        Ok((model, probes))
    }

    /// Builds the model and runs the passage, calling `observer(model, step)` after every
    /// step; the model at the end and the passage's result.
    pub fn run(
        &self,
        observer: impl FnMut(&TrackModel, u64),
    ) -> Result<(TrackModel, PassageResult), FemError> {
        let (mut model, probes) = self.build()?;
        let result = passage::run(
            &mut model,
            &self.passage,
            &probes,
            self.record_every,
            observer,
        )?;
        Ok((model, result))
    }
}
