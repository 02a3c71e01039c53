//! Case-file tables of `critvel fem` (the 3D finite-element method, thesis ch. 6): `[fem]`
//! with its mesh, layers, regions, rail, railpads, sleepers, receivers and outputs, turned
//! into the core's model description and passage. The keys are documented in
//! `docs/case-files.md`.

use anyhow::{anyhow, bail, Result};
use critvel_core::methods::fem::mesh::{LayerMesh, MeshSpec, Region};
use critvel_core::methods::fem::passage::{Passage, Receiver};
use critvel_core::methods::fem::sleepers::{SleeperKind, SleeperSpec};
use critvel_core::methods::fem::track_model::{PadSpec, RailSpec, TrackModelSpec};
use critvel_core::methods::fem::vehicle::{QuarterCar, GRAVITY};
use critvel_core::methods::fem::{Face, FemMaterial, StiffnessDamping, VOID};
use critvel_core::physics::soil::Material;
use serde::{Deserialize, Serialize};

use super::{daf::train, positive, Case};

/// `[fem]`.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct FemSection {
    /// Train speed (m/s).
    pub speed: f64,
    /// Simulated time (s); default: until the end of the train has left the model.
    pub duration: Option<f64>,
    /// Position of the front of the train at t = 0 (m along the model), default 0.
    pub start: Option<f64>,
    /// Length (m) over which each load grows after entering and falls before leaving, default
    /// 5 m (at most a fifth of the model).
    pub lead_in: Option<f64>,
    /// Safety factor on the stable steps, (0, 1], default 0.9.
    pub safety: Option<f64>,
    /// Rail substeps per soil step (default: as few as the rail's stable step allows).
    pub substeps: Option<usize>,
    /// The soil's time step by hand (s); must not exceed the stable step.
    pub time_step: Option<f64>,
    /// "full" (C = alpha M + beta K, eq. 6.7, default) or "shear" (beta on the shear part).
    pub stiffness_damping: Option<String>,
    /// The two frequencies (Hz) of eq. 6.8-6.9 for layers given a `damping` ratio, default
    /// [5, 20] (the thesis).
    pub damping_frequencies: Option<Vec<f64>>,
    /// "fixed" (the thesis, default) or "absorbing".
    pub base: Option<String>,
    /// The ends and the far side: "absorbing" (Lysmer dashpots, default) or "fixed".
    pub sides: Option<String>,
    /// Highest frequency (Hz) the mesh must resolve, default 10.
    pub max_frequency: Option<f64>,
    /// Elements per shear wavelength at `max_frequency`, default 6.
    pub elements_per_wavelength: Option<f64>,
    /// Receiver samples every this many soil steps, default 1.
    pub record_every: Option<usize>,
    /// Also compute the static state under self-weight (gravity preload), default false.
    pub gravity: Option<bool>,
    pub mesh: MeshSection,
    /// Meshed layers, top (the ballast) to the base.
    pub layers: Vec<FemLayerEntry>,
    /// Box regions with their own material or void.
    pub regions: Option<Vec<RegionEntry>>,
    pub rail: RailSection,
    pub railpads: RailpadSection,
    pub sleepers: Option<SleeperSection>,
    /// Quarter-car vehicles per wheel instead of moving constant loads.
    pub vehicles: Option<VehicleSection>,
    pub receivers: Option<Vec<ReceiverEntry>>,
    pub output: Option<OutputSection>,
}

/// `[fem.mesh]`.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct MeshSection {
    /// Model length along the track (m).
    pub length: f64,
    /// Half width from the track centre (m).
    pub width: f64,
    /// Element size along the track (m), all depths.
    pub x_element: f64,
    /// Element size across (m) over `fine_width`.
    pub y_element: f64,
    /// Width from the centre (m) meshed with `y_element`, default 3.
    pub fine_width: Option<f64>,
    /// Largest element across (m) in the graded far field, default the largest layer
    /// `element_size`.
    pub y_element_max: Option<f64>,
    /// Geometric growth of the element size with depth and width, default 1.2.
    pub stretch: Option<f64>,
}

/// A material: elastic constants and damping (a ratio, or Rayleigh alpha and beta).
#[derive(Debug, Clone, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct MaterialKeys {
    pub youngs_modulus: Option<f64>,
    pub poisson_ratio: Option<f64>,
    pub density: Option<f64>,
    /// Damping ratio at the `damping_frequencies` (eq. 6.8-6.9).
    pub damping: Option<f64>,
    /// Rayleigh coefficients (1/s, s) instead of `damping`.
    pub rayleigh_alpha: Option<f64>,
    pub rayleigh_beta: Option<f64>,
}

/// One `[[fem.layers]]` entry.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct FemLayerEntry {
    pub name: Option<String>,
    /// m.
    pub thickness: f64,
    /// Largest element size in the layer (m).
    pub element_size: f64,
    #[serde(flatten)]
    pub material: MaterialKeys,
}

/// One `[[fem.regions]]` entry: a box (m) with its own material, or `void = true`.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RegionEntry {
    pub name: Option<String>,
    /// Corners [x, y, z] (m).
    pub min: [f64; 3],
    pub max: [f64; 3],
    /// Empty space (air beside an embankment).
    pub void: Option<bool>,
    #[serde(flatten)]
    pub material: MaterialKeys,
}

/// `[fem.rail]`: one rail (the half model).
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RailSection {
    /// EI of one rail (N m2).
    pub bending_stiffness: f64,
    /// kg/m, one rail.
    pub mass: f64,
    /// Rail element length (m), default `mesh.x_element`.
    pub element_length: Option<f64>,
    /// Distance from the track centre (m), default 0.75.
    pub y: Option<f64>,
}

/// `[fem.railpads]`.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RailpadSection {
    /// N/m per pad.
    pub stiffness: f64,
    /// N s/m per pad, default 0.
    pub damping: Option<f64>,
    /// Sleeper spacing (m), default 0.6.
    pub spacing: Option<f64>,
    /// Position of the first pad (m), default half the spacing.
    pub first: Option<f64>,
}

/// `[fem.sleepers]`.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct SleeperSection {
    /// "embedded" (rigid bodies in the ballast, the default) or "flexible" (a massive
    /// footprint on the ballast top, the semi-analytical model's assumption).
    pub kind: Option<String>,
    /// Along the track (m).
    pub width: f64,
    /// From the track centre (m).
    pub half_length: f64,
    /// m, embedded from the top of the ballast (embedded sleepers only).
    pub height: Option<f64>,
    /// kg, the whole sleeper.
    pub mass: f64,
}

/// `[fem.vehicles]`: a quarter car per wheel (eq. 6.17), its body mass the rest of the
/// wheel's load from `[train]`. A preset gives documented approximations; the other keys
/// override them (all per wheel).
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct VehicleSection {
    /// "x2000" or "alfa-pendular".
    pub preset: Option<String>,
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

/// The presets of `[fem.vehicles]`: (bogie mass, wheel mass, primary k, c, secondary k, c),
/// per wheel. Alfa-Pendular: bogie 4.8 t / 4 and wheelset 1.7 t / 2 from thesis Table 6.3
/// (mid values of its ranges); X2000: bogie about 5 t and wheelset about 1.5 t (public data,
/// approximate). The suspensions of both are typical of passenger stock (primary about
/// 1 MN/m and 10 kN s/m, secondary about 0.2 MN/m and 20 kN s/m per wheel) and are
/// approximations: the thesis does not give them.
const VEHICLE_PRESETS: [(&str, [f64; 6]); 2] = [
    ("x2000", [1250.0, 750.0, 1.0e6, 1.0e4, 2.0e5, 2.0e4]),
    ("alfa-pendular", [1200.0, 850.0, 1.0e6, 1.0e4, 2.0e5, 2.0e4]),
];

/// One `[[fem.receivers]]` entry.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct ReceiverEntry {
    pub name: String,
    /// "rail", "sleeper" or "ground".
    pub kind: String,
    pub x: f64,
    /// Ground only (m from the track centre, default 0).
    pub y: Option<f64>,
    /// Ground only (m below the top of the model, default 0).
    pub z: Option<f64>,
}

/// `[fem.output]`.
#[derive(Debug, Clone, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct OutputSection {
    /// A ground-surface VTU snapshot every this many soil steps (0 or absent: none).
    pub surface_every: Option<usize>,
    /// Times (s) of whole-volume VTU snapshots.
    pub volume_times: Option<Vec<f64>>,
    /// Time (s) of the ground-surface contour picture (the Mach cone); default: when the
    /// front of the train reaches three quarters of the model (within the run).
    pub contour_time: Option<f64>,
}

/// A validated `critvel fem` case.
pub struct FemCase {
    /// The case's title.
    pub title: Option<String>,
    pub spec: TrackModelSpec,
    pub passage: Passage,
    pub train_label: String,
    /// Layer names (top first) for reports.
    pub layer_names: Vec<String>,
    pub receivers: Vec<(String, Receiver)>,
    pub record_every: usize,
    pub surface_every: usize,
    pub volume_times: Vec<f64>,
    pub contour_time: f64,
    pub max_frequency: f64,
    pub elements_per_wavelength: f64,
    pub gravity: bool,
}

fn finite(key: &str, v: f64) -> Result<f64> {
    if v.is_finite() {
        Ok(v)
    } else {
        bail!("{key} = {v}: must be a finite number")
    }
}

fn non_negative(key: &str, v: f64) -> Result<f64> {
    if v.is_finite() && v >= 0.0 {
        Ok(v)
    } else {
        bail!("{key} = {v}: must be a finite number >= 0")
    }
}

/// The material of `keys` at `loc`.
fn material(
    loc: &str,
    keys: &MaterialKeys,
    frequencies: (f64, f64),
    stiffness_damping: StiffnessDamping,
) -> Result<FemMaterial> {
    let req = |key: &str, v: Option<f64>| v.ok_or_else(|| anyhow!("{loc}.{key} is missing"));
    let elastic = Material::new(
        req("youngs_modulus", keys.youngs_modulus)?,
        req("poisson_ratio", keys.poisson_ratio)?,
        req("density", keys.density)?,
        0.0,
    )
    .map_err(|e| anyhow!("{}", e.within(loc)))?;
    let mut m = match (keys.damping, keys.rayleigh_alpha, keys.rayleigh_beta) {
        (Some(_), Some(_), _) | (Some(_), _, Some(_)) => {
            bail!("{loc}: give either damping (a ratio) or rayleigh_alpha and rayleigh_beta, not both")
        }
        (Some(xi), None, None) => {
            if !(0.0..1.0).contains(&xi) {
                bail!("{loc}.damping = {xi}: must be a ratio in [0, 1)");
            }
            FemMaterial::with_damping_ratio(elastic, xi, frequencies.0, frequencies.1)
        }
        (None, alpha, beta) => {
            let mut m = FemMaterial::undamped(elastic);
            m.alpha = non_negative(&format!("{loc}.rayleigh_alpha"), alpha.unwrap_or(0.0))?;
            m.beta = non_negative(&format!("{loc}.rayleigh_beta"), beta.unwrap_or(0.0))?;
            m
        }
    };
    m.stiffness_damping = stiffness_damping;
    Ok(m)
}

/// Builds the `critvel fem` case.
pub fn fem_case(case: &Case) -> Result<FemCase> {
    let f = case.raw.fem.as_ref().ok_or_else(|| {
        anyhow!("critvel fem needs a [fem] table (speed, [fem.mesh], [[fem.layers]], [fem.rail], [fem.railpads]); see docs/case-files.md")
    })?;
    let speed = positive("fem.speed", f.speed)?;
    let safety = f.safety.unwrap_or(0.9);
    if !(safety > 0.0 && safety <= 1.0) {
        bail!("fem.safety = {safety}: must be in (0, 1] (a factor on the stable time step)");
    }
    let stiffness_damping = match f.stiffness_damping.as_deref() {
        None | Some("full") => StiffnessDamping::Full,
        Some("shear") => StiffnessDamping::Shear,
        Some(other) => bail!("fem.stiffness_damping = \"{other}\": must be \"full\" or \"shear\""),
    };
    let frequencies = match f.damping_frequencies.as_deref() {
        None => (5.0, 20.0),
        Some(&[a, b]) => {
            positive("fem.damping_frequencies[1]", a)?;
            positive("fem.damping_frequencies[2]", b)?;
            if a >= b {
                bail!("fem.damping_frequencies = [{a}, {b}]: give two increasing frequencies (Hz)");
            }
            (a, b)
        }
        Some(other) => bail!(
            "fem.damping_frequencies has {} values: give two frequencies (Hz), e.g. [5.0, 20.0]",
            other.len()
        ),
    };
    let base = match f.base.as_deref() {
        None | Some("fixed") => Face::Fixed,
        Some("absorbing") => Face::Absorbing,
        Some(other) => bail!("fem.base = \"{other}\": must be \"fixed\" or \"absorbing\""),
    };
    let sides = match f.sides.as_deref() {
        None | Some("absorbing") => Face::Absorbing,
        Some("fixed") => Face::Fixed,
        Some(other) => bail!("fem.sides = \"{other}\": must be \"absorbing\" or \"fixed\""),
    };
    if let Some(dt) = f.time_step {
        positive("fem.time_step", dt)?;
        if f.substeps.is_some() {
            bail!("fem.time_step = {dt}: give either time_step (the soil's step) or substeps (the soil's step in rail steps), not both");
        }
    }
    let max_frequency = positive("fem.max_frequency", f.max_frequency.unwrap_or(10.0))?;
    let per_wavelength = positive(
        "fem.elements_per_wavelength",
        f.elements_per_wavelength.unwrap_or(6.0),
    )?;
    let record_every = f.record_every.unwrap_or(1);
    if record_every == 0 {
        bail!("fem.record_every = 0: must be at least 1 (soil steps between samples)");
    }

    // Layers and their materials.
    if f.layers.is_empty() {
        bail!("fem.layers is empty: give the meshed layers, top (ballast) to the base, each with thickness and element_size");
    }
    // The far field across is meshed up to this size (default: the largest layer's).
    let largest = f.layers.iter().map(|l| l.element_size).fold(0.0, f64::max);
    let y_element_max = f.mesh.y_element_max.unwrap_or(largest);
    let mut materials = Vec::new();
    let mut layers = Vec::new();
    let mut layer_names = Vec::new();
    for (i, l) in f.layers.iter().enumerate() {
        let loc = format!("fem.layers[{}]", i + 1);
        positive(&format!("{loc}.thickness"), l.thickness)?;
        positive(&format!("{loc}.element_size"), l.element_size)?;
        let m = material(&loc, &l.material, frequencies, stiffness_damping)?;
        let name = l.name.clone().unwrap_or_else(|| loc.clone());
        let mut sizes = vec![
            (format!("{loc}.element_size"), l.element_size),
            ("fem.mesh.x_element".to_string(), f.mesh.x_element),
            ("fem.mesh.y_element".to_string(), f.mesh.y_element),
        ];
        sizes.push(("fem.mesh.y_element_max".to_string(), y_element_max));
        resolves(&name, &m, &sizes, max_frequency, per_wavelength)?;
        materials.push(m);
        layers.push(LayerMesh {
            thickness: l.thickness,
            element_size: l.element_size,
            material: i as u16,
        });
        layer_names.push(l.name.clone().unwrap_or_else(|| format!("layer {}", i + 1)));
    }
    let mut regions = Vec::new();
    for (i, r) in f.regions.iter().flatten().enumerate() {
        let loc = format!("fem.regions[{}]", i + 1);
        for a in 0..3 {
            finite(&format!("{loc}.min[{}]", a + 1), r.min[a])?;
            finite(&format!("{loc}.max[{}]", a + 1), r.max[a])?;
        }
        let index = if r.void.unwrap_or(false) {
            let g = &r.material;
            let keys = [
                g.youngs_modulus,
                g.poisson_ratio,
                g.density,
                g.damping,
                g.rayleigh_alpha,
                g.rayleigh_beta,
            ];
            if keys.iter().any(Option::is_some) {
                bail!("{loc}: a void region has no material keys (youngs_modulus, poisson_ratio, density, damping, rayleigh_alpha, rayleigh_beta)");
            }
            VOID
        } else {
            let m = material(&loc, &r.material, frequencies, stiffness_damping)?;
            let name = r.name.clone().unwrap_or_else(|| loc.clone());
            let sizes = [
                ("fem.mesh.x_element".to_string(), f.mesh.x_element),
                ("fem.mesh.y_element".to_string(), f.mesh.y_element),
            ];
            resolves(&name, &m, &sizes, max_frequency, per_wavelength)?;
            materials.push(m);
            (materials.len() - 1) as u16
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
    let m = &f.mesh;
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
        bail!(
            "fem.mesh.x_element = {}: must divide fem.mesh.length = {} m into whole elements ({along:.3} here)",
            mesh.x_element,
            mesh.length
        );
    }
    if !(1.0..=3.0).contains(&mesh.stretch) {
        bail!(
            "fem.mesh.stretch = {}: must be between 1 and 3 (the thesis grades by 1.2)",
            mesh.stretch
        );
    }

    // Track. The first pad: half a spacing in, on an element centre when sleepers take the
    // elements whose centres they hold.
    let spacing = positive("fem.railpads.spacing", f.railpads.spacing.unwrap_or(0.6))?;
    let x = mesh.x_element;
    let first = match (f.railpads.first, &f.sleepers) {
        (Some(v), _) => v,
        (None, None) => 0.5 * spacing,
        (None, Some(_)) => (((0.5 * spacing / x) - 0.5).round().max(0.0) + 0.5) * x,
    };
    let pads = PadSpec {
        stiffness: positive("fem.railpads.stiffness", f.railpads.stiffness)?,
        damping: non_negative("fem.railpads.damping", f.railpads.damping.unwrap_or(0.0))?,
        spacing,
        first: non_negative("fem.railpads.first", first)?,
    };
    // The rail's elements: the mesh's, or half of them where they miss a pad position.
    let divides = |h: f64, v: f64| ((v / h).round() * h - v).abs() < 1e-9 * v.max(1.0);
    let rail_element = if divides(x, spacing) && divides(x, pads.first) {
        x
    } else {
        0.5 * x
    };
    let rail = RailSpec {
        bending_stiffness: positive("fem.rail.bending_stiffness", f.rail.bending_stiffness)?,
        mass: positive("fem.rail.mass", f.rail.mass)?,
        element_length: positive(
            "fem.rail.element_length",
            f.rail.element_length.unwrap_or(rail_element),
        )?,
        y: non_negative("fem.rail.y", f.rail.y.unwrap_or(0.75))?,
    };
    let sleepers = match &f.sleepers {
        None => None,
        Some(s) => {
            let kind = match s.kind.as_deref() {
                None | Some("embedded") => SleeperKind::Embedded,
                Some("flexible") => SleeperKind::Flexible,
                Some(other) => {
                    bail!("fem.sleepers.kind = \"{other}\": must be \"embedded\" or \"flexible\"")
                }
            };
            let height = match (kind, s.height) {
                (SleeperKind::Embedded, Some(h)) => positive("fem.sleepers.height", h)?,
                (SleeperKind::Embedded, None) => bail!(
                    "fem.sleepers.height is missing: give the depth (m) to which the sleepers are embedded in the ballast"
                ),
                (SleeperKind::Flexible, Some(h)) => bail!(
                    "fem.sleepers.height = {h}: flexible sleepers rest on the ballast top and have no height (leave the key out)"
                ),
                (SleeperKind::Flexible, None) => 0.0,
            };
            Some(SleeperSpec {
                kind,
                width: positive("fem.sleepers.width", s.width)?,
                half_length: positive("fem.sleepers.half_length", s.half_length)?,
                height,
                mass: positive("fem.sleepers.mass", s.mass)?,
            })
        }
    };

    // The train: half of each axle load on the rail of the half model.
    let (train, train_label) = train(case, "fem")?;
    let wheels: Vec<(f64, f64)> = train
        .axles()
        .iter()
        .map(|a| (a.position, 0.5 * a.load))
        .collect();
    let vehicles = match &f.vehicles {
        None => Vec::new(),
        Some(v) => vehicles(v, &wheels)?,
    };
    let length = mesh.length;
    let lead_in = non_negative(
        "fem.lead_in",
        f.lead_in.unwrap_or(5.0_f64.min(0.2 * length)),
    )?;
    let start = finite("fem.start", f.start.unwrap_or(0.0))?;
    let duration = match f.duration {
        Some(d) => positive("fem.duration", d)?,
        None => {
            let leaves = length + train.length() - start;
            if leaves <= 0.0 {
                bail!("fem.start = {start}: the whole train starts beyond the model (length {length} m)");
            }
            leaves / speed
        }
    };
    let passage = Passage {
        speed,
        wheels,
        start,
        ramp: lead_in,
        duration,
        vehicles,
    };
    passage
        .validate(length)
        .map_err(|e| anyhow!("{}", e.within("fem")))?;

    // Receivers: by default the rail and the sleeper at mid-length.
    let entries = f.receivers.clone().unwrap_or_else(|| {
        vec![
            ReceiverEntry {
                name: "rail".into(),
                kind: "rail".into(),
                x: 0.5 * length,
                y: None,
                z: None,
            },
            ReceiverEntry {
                name: "sleeper".into(),
                kind: "sleeper".into(),
                x: 0.5 * length,
                y: None,
                z: None,
            },
        ]
    });
    let mut receivers = Vec::new();
    for (i, r) in entries.iter().enumerate() {
        let loc = format!("fem.receivers[{}]", i + 1);
        if r.name.is_empty() || r.name.contains([',', '"', '\n']) {
            bail!(
                "{loc}.name = \"{}\": give a name without commas or quotes",
                r.name
            );
        }
        if receivers.iter().any(|(n, _)| n == &r.name) {
            bail!("{loc}.name = \"{}\" is used twice", r.name);
        }
        let x = finite(&format!("{loc}.x"), r.x)?;
        let receiver = match r.kind.as_str() {
            "rail" | "sleeper" => {
                if r.y.is_some() || r.z.is_some() {
                    bail!(
                        "{loc}: y and z are for kind = \"ground\"; a {} receiver has only x",
                        r.kind
                    );
                }
                if r.kind == "rail" {
                    Receiver::Rail { x }
                } else {
                    Receiver::Sleeper { x }
                }
            }
            "ground" => Receiver::Ground {
                x,
                y: finite(&format!("{loc}.y"), r.y.unwrap_or(0.0))?,
                z: finite(&format!("{loc}.z"), r.z.unwrap_or(0.0))?,
            },
            other => bail!("{loc}.kind = \"{other}\": must be \"rail\", \"sleeper\" or \"ground\""),
        };
        receivers.push((r.name.clone(), receiver));
    }

    let out = f.output.clone().unwrap_or_default();
    let mut volume_times = out.volume_times.unwrap_or_default();
    for (i, &t) in volume_times.iter().enumerate() {
        if !(t.is_finite() && t >= 0.0 && t <= duration) {
            bail!(
                "fem.output.volume_times[{}] = {t}: must be within the run (0 to {duration:.3} s)",
                i + 1
            );
        }
    }
    volume_times.sort_by(f64::total_cmp);
    // Default picture: the front of the train at three quarters of the model, the cone of
    // waves trailing behind the first axles.
    let default_contour = ((0.75 * length - start) / speed).clamp(0.0, duration);
    let contour_time = match out.contour_time {
        Some(t) => {
            if !(t.is_finite() && t >= 0.0 && t <= duration) {
                bail!(
                    "fem.output.contour_time = {t}: must be within the run (0 to {duration:.3} s)"
                );
            }
            t
        }
        None => default_contour,
    };
    Ok(FemCase {
        title: case.raw.title.clone(),
        spec: TrackModelSpec {
            mesh,
            materials,
            base,
            sides,
            rail,
            pads,
            sleepers,
            safety,
            substeps: f.substeps,
            time_step: f.time_step,
            wheel_stiffness: passage
                .vehicles
                .iter()
                .map(QuarterCar::contact_stiffness)
                .fold(0.0, f64::max),
        },
        passage,
        train_label,
        layer_names,
        receivers,
        record_every,
        surface_every: out.surface_every.unwrap_or(0),
        volume_times,
        contour_time,
        max_frequency,
        elements_per_wavelength: per_wavelength,
        gravity: f.gravity.unwrap_or(false),
    })
}

/// One quarter car per wheel from `[fem.vehicles]`, each with the wheel's load as its weight.
fn vehicles(v: &VehicleSection, wheels: &[(f64, f64)]) -> Result<Vec<QuarterCar>> {
    let preset = match v.preset.as_deref() {
        None => None,
        Some(name) => Some(
            VEHICLE_PRESETS
                .iter()
                .find(|(n, _)| *n == name)
                .map(|(_, p)| *p)
                .ok_or_else(|| {
                    anyhow!(
                        "fem.vehicles.preset = \"{name}\": must be \"x2000\" or \"alfa-pendular\""
                    )
                })?,
        ),
    };
    let keys = [
        ("bogie_mass", v.bogie_mass),
        ("wheel_mass", v.wheel_mass),
        ("primary_stiffness", v.primary_stiffness),
        ("primary_damping", v.primary_damping),
        ("secondary_stiffness", v.secondary_stiffness),
        ("secondary_damping", v.secondary_damping),
    ];
    let mut values = [0.0; 6];
    for (i, (key, given)) in keys.iter().enumerate() {
        values[i] = match (given, preset) {
            (Some(x), _) => *x,
            (None, Some(p)) => p[i],
            (None, None) => bail!(
                "fem.vehicles.{key} is missing: give it, or a preset (\"x2000\" or \"alfa-pendular\")"
            ),
        };
    }
    let [bogie, wheel, kp, cp, ks, cs] = values;
    let hertz = v.hertz.unwrap_or(1e9);
    wheels
        .iter()
        .enumerate()
        .map(|(i, &(_, load))| {
            let body = load / GRAVITY - bogie - wheel;
            if body.is_nan() || body <= 0.0 {
                bail!(
                    "fem.vehicles: wheel {} carries {load:.0} N, less than the weight of its bogie and wheel masses ({:.0} N): lower bogie_mass or wheel_mass",
                    i + 1,
                    (bogie + wheel) * GRAVITY
                );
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
            q.validate()
                .map_err(|e| anyhow!("{}", e.within("fem.vehicles")))?;
            Ok(q)
        })
        .collect()
}

/// Checks that element sizes `sizes` (key, m) resolve the shear wavelength c_s / f_max of
/// material `m` (of the layer or region `name`) with `per_wavelength` elements.
fn resolves(
    name: &str,
    m: &FemMaterial,
    sizes: &[(String, f64)],
    max_frequency: f64,
    per_wavelength: f64,
) -> Result<()> {
    let wavelength = m.elastic.shear_wave_speed() / max_frequency;
    let allowed = wavelength / per_wavelength;
    for (key, size) in sizes {
        if *size > allowed * (1.0 + 1e-9) {
            bail!(
                "{key} = {size} m cannot resolve {name}: its shear wavelength at fem.max_frequency = {max_frequency} Hz is {wavelength:.3} m, which needs elements of at most {allowed:.3} m ({per_wavelength} per wavelength)"
            );
        }
    }
    Ok(())
}
