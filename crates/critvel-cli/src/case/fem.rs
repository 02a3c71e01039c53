//! Case-file tables of `critvel fem` (the 3D finite-element method, thesis ch. 6): `[fem]`
//! with its mesh, layers, regions, rail, railpads, sleepers, receivers and outputs, mapped
//! onto the core's [`FemSpec`], which holds the defaults and the rules. The keys are
//! documented in `docs/case-files.md`.

use anyhow::{anyhow, bail, Result};
use critvel_core::methods::fem::receivers::Receiver;
use critvel_core::methods::fem::sleepers::SleeperKind;
use critvel_core::methods::fem::spec::{
    Damping, FemLayer, FemRegion, FemRun, FemSpec, MaterialSpec, MeshKeys, OutputKeys, RailKeys,
    RailpadKeys, SleeperKeys, VehicleKeys, VehiclePreset, VEHICLE_PRESETS,
};
use critvel_core::methods::fem::{Face, StiffnessDamping};
use serde::{Deserialize, Serialize};

use super::{daf::train, Case};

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
    /// Default: one rail of `[track]`.
    #[serde(default)]
    pub rail: RailSection,
    /// Default: the railpads of `[track]` under one rail.
    #[serde(default)]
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
    /// The `[[soil.layers]]` entry of this name gives the material (E, nu, rho, its damping
    /// ratio) and the thickness; keys given here override them.
    pub soil: Option<String>,
    /// m.
    pub thickness: Option<f64>,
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
#[derive(Debug, Clone, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RailSection {
    /// EI of one rail (N m2), default half of `[track]`'s.
    pub bending_stiffness: Option<f64>,
    /// kg/m, one rail, default half of `[track]`'s.
    pub mass: Option<f64>,
    /// Rail element length (m), default `mesh.x_element`.
    pub element_length: Option<f64>,
    /// Distance from the track centre (m), default 0.75.
    pub y: Option<f64>,
}

/// `[fem.railpads]`.
#[derive(Debug, Clone, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RailpadSection {
    /// N/m per pad, default `[track]`'s k_p over half a spacing.
    pub stiffness: Option<f64>,
    /// N s/m per pad, default `[track]`'s c_p over half a spacing, else 0.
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
    /// kg, the whole sleeper, default a ballasted `[track]`'s sleeper_mass over one spacing.
    pub mass: Option<f64>,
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

/// A `critvel fem` case: the validated run and what the reports add.
pub struct FemCase {
    /// The case's title.
    pub title: Option<String>,
    pub train_label: String,
    pub run: FemRun,
}

/// The material of `keys` at `loc`: the three elastic keys required, a damping ratio or
/// Rayleigh's coefficients (a missing one is 0), not both.
fn material(loc: &str, keys: &MaterialKeys) -> Result<MaterialSpec> {
    let req = |key: &str, v: Option<f64>| v.ok_or_else(|| anyhow!("{loc}.{key} is missing"));
    let damping = match (keys.damping, keys.rayleigh_alpha, keys.rayleigh_beta) {
        (Some(_), Some(_), _) | (Some(_), _, Some(_)) => {
            bail!("{loc}: give either damping (a ratio) or rayleigh_alpha and rayleigh_beta, not both")
        }
        (Some(xi), None, None) => Damping::Ratio(xi),
        (None, alpha, beta) => Damping::Rayleigh {
            alpha: alpha.unwrap_or(0.0),
            beta: beta.unwrap_or(0.0),
        },
    };
    Ok(MaterialSpec {
        youngs_modulus: req("youngs_modulus", keys.youngs_modulus)?,
        poisson_ratio: req("poisson_ratio", keys.poisson_ratio)?,
        density: req("density", keys.density)?,
        damping,
    })
}

/// The layer entry at `loc`, its material and thickness from the `[[soil.layers]]` entry it
/// names (`soil`) where it does not give them.
fn layer(case: &Case, loc: &str, l: &FemLayerEntry) -> Result<FemLayer> {
    let Some(name) = &l.soil else {
        let thickness = l
            .thickness
            .ok_or_else(|| anyhow!("{loc}.thickness is missing"))?;
        return Ok(FemLayer {
            name: l.name.clone(),
            thickness,
            element_size: l.element_size,
            material: material(loc, &l.material)?,
        });
    };
    let entries = case
        .raw
        .soil
        .as_ref()
        .map_or(&[][..], |s| s.layers.as_slice());
    let index = entries
        .iter()
        .position(|e| e.name.as_deref() == Some(name.as_str()))
        .ok_or_else(|| {
            anyhow!("{loc}.soil = \"{name}\": no [[soil.layers]] entry has this name")
        })?;
    let profile = case.require_profile("fem")?;
    let soil = match profile.layers().get(index) {
        Some(layer) => (Some(layer.thickness), layer.material),
        None => (None, *profile.half_space_material()),
    };
    let from_soil = MaterialSpec::from_soil(&soil.1);
    let m = &l.material;
    let mut keys = MaterialKeys {
        youngs_modulus: m.youngs_modulus.or(Some(from_soil.youngs_modulus)),
        poisson_ratio: m.poisson_ratio.or(Some(from_soil.poisson_ratio)),
        density: m.density.or(Some(from_soil.density)),
        ..m.clone()
    };
    if m.damping.is_none() && m.rayleigh_alpha.is_none() && m.rayleigh_beta.is_none() {
        keys.damping = Some(soil.1.damping);
    }
    let thickness = l.thickness.or(soil.0).ok_or_else(|| {
        anyhow!("{loc}.thickness is missing: the soil layer \"{name}\" is the half-space, give the meshed thickness")
    })?;
    Ok(FemLayer {
        name: l.name.clone().or_else(|| Some(name.clone())),
        thickness,
        element_size: l.element_size,
        material: material(loc, &keys)?,
    })
}

/// The value of a text key among `choices` (text, value); an error listing them.
fn choice<T: Copy>(key: &str, given: Option<&str>, default: T, choices: &[(&str, T)]) -> Result<T> {
    let Some(text) = given else {
        return Ok(default);
    };
    choices
        .iter()
        .find(|(name, _)| *name == text)
        .map(|&(_, v)| v)
        .ok_or_else(|| {
            let names: Vec<String> = choices.iter().map(|(n, _)| format!("\"{n}\"")).collect();
            anyhow!("{key} = \"{text}\": must be {}", names.join(" or "))
        })
}

/// Builds the `critvel fem` case: maps `[fem]` onto [`FemSpec`] and validates it with the
/// case's train.
pub fn fem_case(case: &Case) -> Result<FemCase> {
    let f = case.raw.fem.as_ref().ok_or_else(|| {
        anyhow!("critvel fem needs a [fem] table (speed, [fem.mesh], [[fem.layers]], [fem.rail], [fem.railpads]); see docs/case-files.md")
    })?;
    let damping_frequencies = match f.damping_frequencies.as_deref() {
        None => None,
        Some(&[a, b]) => Some([a, b]),
        Some(other) => bail!(
            "fem.damping_frequencies has {} values: give two frequencies (Hz), e.g. [5.0, 20.0]",
            other.len()
        ),
    };
    let layers = f
        .layers
        .iter()
        .enumerate()
        .map(|(i, l)| layer(case, &format!("fem.layers[{}]", i + 1), l))
        .collect::<Result<_>>()?;
    let regions = f
        .regions
        .iter()
        .flatten()
        .enumerate()
        .map(|(i, r)| {
            let loc = format!("fem.regions[{}]", i + 1);
            let material = if r.void.unwrap_or(false) {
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
                None
            } else {
                Some(material(&loc, &r.material)?)
            };
            Ok(FemRegion {
                name: r.name.clone(),
                min: r.min,
                max: r.max,
                material,
            })
        })
        .collect::<Result<_>>()?;
    let sleepers = match &f.sleepers {
        None => None,
        Some(s) => Some(SleeperKeys {
            kind: choice(
                "fem.sleepers.kind",
                s.kind.as_deref(),
                SleeperKind::Embedded,
                &[
                    ("embedded", SleeperKind::Embedded),
                    ("flexible", SleeperKind::Flexible),
                ],
            )?,
            width: s.width,
            half_length: s.half_length,
            height: s.height,
            mass: s.mass,
        }),
    };
    let vehicles = match &f.vehicles {
        None => None,
        Some(v) => {
            let presets: Vec<(&str, Option<VehiclePreset>)> = VEHICLE_PRESETS
                .iter()
                .map(|&(n, p, _)| (n, Some(p)))
                .collect();
            Some(VehicleKeys {
                preset: choice("fem.vehicles.preset", v.preset.as_deref(), None, &presets)?,
                bogie_mass: v.bogie_mass,
                wheel_mass: v.wheel_mass,
                primary_stiffness: v.primary_stiffness,
                primary_damping: v.primary_damping,
                secondary_stiffness: v.secondary_stiffness,
                secondary_damping: v.secondary_damping,
                hertz: v.hertz,
            })
        }
    };
    let receivers = match &f.receivers {
        None => None,
        Some(entries) => Some(
            entries
                .iter()
                .enumerate()
                .map(|(i, r)| receiver(&format!("fem.receivers[{}]", i + 1), r))
                .collect::<Result<_>>()?,
        ),
    };
    let out = f.output.clone().unwrap_or_default();
    let m = &f.mesh;
    let spec = FemSpec {
        speed: f.speed,
        duration: f.duration,
        start: f.start,
        lead_in: f.lead_in,
        safety: f.safety,
        substeps: f.substeps,
        time_step: f.time_step,
        stiffness_damping: choice(
            "fem.stiffness_damping",
            f.stiffness_damping.as_deref(),
            StiffnessDamping::Full,
            &[
                ("full", StiffnessDamping::Full),
                ("shear", StiffnessDamping::Shear),
            ],
        )?,
        damping_frequencies,
        base: choice(
            "fem.base",
            f.base.as_deref(),
            Face::Fixed,
            &[("fixed", Face::Fixed), ("absorbing", Face::Absorbing)],
        )?,
        sides: choice(
            "fem.sides",
            f.sides.as_deref(),
            Face::Absorbing,
            &[("absorbing", Face::Absorbing), ("fixed", Face::Fixed)],
        )?,
        max_frequency: f.max_frequency,
        elements_per_wavelength: f.elements_per_wavelength,
        record_every: f.record_every,
        gravity: f.gravity.unwrap_or(false),
        mesh: MeshKeys {
            length: m.length,
            width: m.width,
            x_element: m.x_element,
            y_element: m.y_element,
            fine_width: m.fine_width,
            y_element_max: m.y_element_max,
            stretch: m.stretch,
        },
        layers,
        regions,
        track: match case.tracks.as_slice() {
            [one] => Some(one.track.clone()),
            _ => None,
        },
        rail: RailKeys {
            bending_stiffness: f.rail.bending_stiffness,
            mass: f.rail.mass,
            element_length: f.rail.element_length,
            y: f.rail.y,
        },
        railpads: RailpadKeys {
            stiffness: f.railpads.stiffness,
            damping: f.railpads.damping,
            spacing: f.railpads.spacing,
            first: f.railpads.first,
        },
        sleepers,
        vehicles,
        receivers,
        output: OutputKeys {
            surface_every: out.surface_every,
            volume_times: out.volume_times.unwrap_or_default(),
            contour_time: out.contour_time,
        },
    };
    let (train, train_label) = train(case, "fem")?;
    Ok(FemCase {
        title: case.raw.title.clone(),
        train_label,
        run: spec.validate(&train)?,
    })
}

/// One receiver entry at `loc`: its name and where it reads.
fn receiver(loc: &str, r: &ReceiverEntry) -> Result<(String, Receiver)> {
    let x = r.x;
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
            y: r.y.unwrap_or(0.0),
            z: r.z.unwrap_or(0.0),
        },
        other => bail!("{loc}.kind = \"{other}\": must be \"rail\", \"sleeper\" or \"ground\""),
    };
    Ok((r.name.clone(), receiver))
}
