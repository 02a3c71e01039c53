//! Case-file tables of `critvel fem` (the 3D finite-element method, thesis ch. 6): `[fem]`
//! with its mesh, layers, regions, column layouts, rail, railpads, sleepers, receivers and outputs, mapped
//! onto the core's [`FemSpec`], which holds the defaults and the rules. The keys are
//! documented in `docs/case-files.md`.

use anyhow::{anyhow, bail, Result};
use critvel_core::methods::fem::columns::{ColumnLayout, ColumnPattern};
use critvel_core::methods::fem::equivalent_linear::{EquivalentLinearMode, FemEquivalentLinear};
use critvel_core::methods::fem::receivers::Receiver;
use critvel_core::methods::fem::sleepers::{SleeperKind, SleeperSides};
use critvel_core::methods::fem::spec::{
    Damping, FemColumns, FemLayer, FemRegion, FemRun, FemSpec, MaterialSpec, MeshKeys, OutputKeys,
    RailKeys, RailpadKeys, SleeperBending, SleeperKeys, SoilOutputKeys, StrainKeys, VehicleKeys,
};
use critvel_core::methods::fem::{Face, Precision, StiffnessDamping};
use critvel_core::physics::train::Train;
use serde::{Deserialize, Serialize};

use super::{choice, curves, daf::train, Case};

/// `[fem]` as written; each key is the field of the same name of [`FemSpec`], which documents
/// its meaning, units and default (and docs/case-files.md).
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct FemSection {
    pub speed: Option<f64>,
    /// Several speeds (m/s), strictly increasing, instead of `speed`.
    pub speeds: Option<Vec<f64>>,
    pub duration: Option<f64>,
    pub start: Option<f64>,
    pub lead_in: Option<f64>,
    pub safety: Option<f64>,
    pub substeps: Option<usize>,
    pub time_step: Option<f64>,
    pub stiffness_damping: Option<String>,
    /// The element kernel's arithmetic: "double" or "single" (docs/fem.md "Precision").
    pub precision: Option<String>,
    pub damping_frequencies: Option<Vec<f64>>,
    pub base: Option<String>,
    pub sides: Option<String>,
    pub max_frequency: Option<f64>,
    pub elements_per_wavelength: Option<f64>,
    pub record_every: Option<usize>,
    pub gravity: Option<bool>,
    /// Wall-clock minutes between checkpoints (`checkpoint.bin`, for `--resume`), > 0;
    /// default [`DEFAULT_CHECKPOINT_MINUTES`]. Not part of the run's physics: a run resumes
    /// whatever it is.
    pub checkpoint_minutes: Option<f64>,
    pub mesh: MeshKeys,
    pub layers: Vec<FemLayerEntry>,
    pub regions: Option<Vec<RegionEntry>>,
    pub columns: Option<Vec<ColumnsEntry>>,
    #[serde(default)]
    pub rail: RailKeys,
    #[serde(default)]
    pub railpads: RailpadKeys,
    pub sleepers: Option<SleeperSection>,
    pub vehicles: Option<VehicleKeys>,
    pub receivers: Option<Vec<ReceiverEntry>>,
    pub output: Option<OutputSection>,
    pub stress_points: Option<Vec<StressPointEntry>>,
    pub strains: Option<StrainSection>,
    pub equivalent_linear: Option<FemEquivalentLinearSection>,
}

/// One `[[fem.stress_points]]` entry: the element containing `position` records its stress
/// and strain history.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct StressPointEntry {
    pub name: String,
    /// [x, y, z] (m): along the track, from its centre, depth below the top of the model.
    pub position: [f64; 3],
}

/// `[fem.strains]`: [`StrainKeys`].
#[derive(Debug, Clone, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct StrainSection {
    pub depths: Option<Vec<f64>>,
    pub y: Option<f64>,
    pub time: Option<f64>,
    pub every: Option<usize>,
}

/// `[fem.equivalent_linear]`: tolerance, max_iterations, strain_ratio and start as in
/// `[daf.equivalent_linear]`, and the mode ("layer", the default, or "element").
#[derive(Debug, Clone, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct FemEquivalentLinearSection {
    pub tolerance: Option<f64>,
    pub max_iterations: Option<usize>,
    pub strain_ratio: Option<f64>,
    pub mode: Option<String>,
    pub start: Option<String>,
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
    /// The `[[modulus_curves]]` entry of the layer for `[fem.equivalent_linear]`; a layer
    /// given by `soil` takes that layer's curve unless this names another.
    pub modulus_curve: Option<String>,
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

/// One `[[fem.columns]]` entry: a [`ColumnLayout`] by its `pattern` ("ladder", "grid" or
/// "single"), each pattern with its own keys (the fields of [`ColumnPattern`]), and the
/// columns' material.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct ColumnsEntry {
    pub name: Option<String>,
    pub pattern: String,
    /// m, of the round columns (square columns of their area on the mesh).
    pub diameter: f64,
    /// m below the top of the model: the columns' heads.
    pub top: f64,
    pub wall_y: Option<f64>,
    pub from: Option<f64>,
    pub count: Option<usize>,
    pub column_spacing: Option<f64>,
    pub wall_depth: Option<f64>,
    pub deep_depth: Option<f64>,
    pub transverse_spacing: Option<f64>,
    pub transverse_depth: Option<f64>,
    pub spacing: Option<f64>,
    pub y_from: Option<f64>,
    pub y_count: Option<usize>,
    pub y_spacing: Option<f64>,
    pub depth: Option<f64>,
    pub x: Option<f64>,
    pub y: Option<f64>,
    #[serde(flatten)]
    pub material: MaterialKeys,
}

/// The keys of each column pattern (besides name, pattern, diameter, top and the material).
const PATTERN_KEYS: [(&str, &[&str]); 3] = [
    (
        "ladder",
        &[
            "wall_y",
            "from",
            "count",
            "column_spacing",
            "wall_depth",
            "deep_depth",
            "transverse_spacing",
            "transverse_depth",
        ],
    ),
    (
        "grid",
        &[
            "from",
            "count",
            "spacing",
            "y_from",
            "y_count",
            "y_spacing",
            "depth",
        ],
    ),
    ("single", &["x", "y", "depth"]),
];

/// The `[[fem.columns]]` entry at `loc` as [`FemColumns`]: its pattern's keys required
/// (`deep_depth` optional), the other patterns' keys refused.
fn columns(loc: &str, c: &ColumnsEntry) -> Result<FemColumns> {
    let given: [(&str, Option<f64>); 15] = [
        ("wall_y", c.wall_y),
        ("from", c.from),
        ("count", c.count.map(|n| n as f64)),
        ("column_spacing", c.column_spacing),
        ("wall_depth", c.wall_depth),
        ("deep_depth", c.deep_depth),
        ("transverse_spacing", c.transverse_spacing),
        ("transverse_depth", c.transverse_depth),
        ("spacing", c.spacing),
        ("y_from", c.y_from),
        ("y_count", c.y_count.map(|n| n as f64)),
        ("y_spacing", c.y_spacing),
        ("depth", c.depth),
        ("x", c.x),
        ("y", c.y),
    ];
    let Some((pattern, keys)) = PATTERN_KEYS.iter().find(|(p, _)| *p == c.pattern) else {
        bail!(
            "{loc}.pattern = \"{}\": must be \"ladder\", \"grid\" or \"single\"",
            c.pattern
        );
    };
    if let Some((key, _)) = given.iter().find(|(k, v)| v.is_some() && !keys.contains(k)) {
        bail!(
            "{loc}.{key} is not a key of pattern = \"{pattern}\" (its keys: {})",
            keys.join(", ")
        );
    }
    let req = |key: &str| {
        given
            .iter()
            .find(|(k, _)| *k == key)
            .and_then(|(_, v)| *v)
            .ok_or_else(|| anyhow!("{loc}.{key} is missing (a key of pattern = \"{pattern}\")"))
    };
    let whole = |v: f64| v as usize;
    let layout = match *pattern {
        "ladder" => ColumnPattern::Ladder {
            wall_y: req("wall_y")?,
            from: req("from")?,
            count: whole(req("count")?),
            column_spacing: req("column_spacing")?,
            wall_depth: req("wall_depth")?,
            deep_depth: c.deep_depth,
            transverse_spacing: req("transverse_spacing")?,
            transverse_depth: req("transverse_depth")?,
        },
        "grid" => ColumnPattern::Grid {
            from: req("from")?,
            count: whole(req("count")?),
            spacing: req("spacing")?,
            y_from: req("y_from")?,
            y_count: whole(req("y_count")?),
            y_spacing: req("y_spacing")?,
            depth: req("depth")?,
        },
        _ => ColumnPattern::Single {
            x: req("x")?,
            y: req("y")?,
            depth: req("depth")?,
        },
    };
    Ok(FemColumns {
        name: c.name.clone(),
        layout: ColumnLayout {
            pattern: layout,
            diameter: c.diameter,
            top: c.top,
        },
        material: material(loc, &c.material)?,
    })
}

/// `[fem.sleepers]`: [`SleeperKeys`] (`kind` "embedded", the default, or "flexible").
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct SleeperSection {
    pub kind: Option<String>,
    pub width: f64,
    pub half_length: f64,
    pub height: Option<f64>,
    pub mass: Option<f64>,
    /// "free" (the default for embedded sleepers) or "bonded".
    pub sides: Option<String>,
    /// "rigid" (the default) or "beam" (embedded sleepers that pitch and bend).
    pub bending: Option<String>,
    /// A beam sleeper's concrete (Pa).
    pub youngs_modulus: Option<f64>,
    /// A beam sleeper's symmetric bending modes.
    pub modes: Option<usize>,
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

/// `[fem.output]`: [`OutputKeys`].
#[derive(Debug, Clone, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct OutputSection {
    pub surface_every: Option<usize>,
    pub volume_times: Option<Vec<f64>>,
    pub contour_time: Option<f64>,
    pub velocities: Option<bool>,
    pub spectra: Option<bool>,
    pub spectra_max_frequency: Option<f64>,
}

/// The default of `[fem] checkpoint_minutes`: a run shorter than this writes no checkpoint
/// (it costs nothing), a longer one writes one every 10 minutes of its time loop.
pub const DEFAULT_CHECKPOINT_MINUTES: f64 = 10.0;

/// A `critvel fem` case: the validated run and what the reports add.
pub struct FemCase {
    /// The case's title.
    pub title: Option<String>,
    pub train_label: String,
    pub run: FemRun,
    /// Wall-clock seconds of the time loop between checkpoints.
    pub checkpoint_every: f64,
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
    let named_curve = match &l.modulus_curve {
        Some(name) => {
            Some(curves::curve(&case.curves, name, &format!("{loc}.modulus_curve"))?.clone())
        }
        None => None,
    };
    let Some(name) = &l.soil else {
        let thickness = l
            .thickness
            .ok_or_else(|| anyhow!("{loc}.thickness is missing"))?;
        return Ok(FemLayer {
            name: l.name.clone(),
            thickness,
            element_size: l.element_size,
            material: material(loc, &l.material)?,
            modulus_curve: named_curve,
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
        modulus_curve: named_curve.or_else(|| case.layer_curves.get(index).cloned().flatten()),
    })
}

/// The `critvel fem` cases: one per speed (`speed`, or each of `speeds`, in increasing order),
/// each [`FemSpec`] validated with the case's train.
pub fn fem_cases(case: &Case) -> Result<Vec<FemCase>> {
    let f = case.raw.fem.as_ref().ok_or_else(|| {
        anyhow!("critvel fem needs a [fem] table (speed, [fem.mesh], [[fem.layers]], [fem.rail], [fem.railpads]); see docs/case-files.md")
    })?;
    let speeds = match (f.speed, f.speeds.as_deref()) {
        (Some(_), Some(_)) => {
            bail!("fem: give either speed (one run) or speeds (a list), not both")
        }
        (None, None) => {
            bail!("fem.speed is missing: give the train speed (m/s), or speeds = [...] for several")
        }
        (Some(v), None) => vec![v],
        (None, Some([])) => bail!("fem.speeds is empty: give at least one speed (m/s)"),
        (None, Some(list)) => {
            for (i, &v) in list.iter().enumerate() {
                if !(v.is_finite() && v > 0.0) {
                    bail!(
                        "fem.speeds[{}] = {v}: must be a finite number > 0 (m/s)",
                        i + 1
                    );
                }
                if i > 0 && v <= list[i - 1] {
                    bail!(
                        "fem.speeds[{}] = {v}: the speeds must increase (the one before is {})",
                        i + 1,
                        list[i - 1]
                    );
                }
            }
            list.to_vec()
        }
    };
    let minutes = f.checkpoint_minutes.unwrap_or(DEFAULT_CHECKPOINT_MINUTES);
    if !(minutes.is_finite() && minutes > 0.0) {
        bail!("fem.checkpoint_minutes = {minutes}: must be a number of minutes > 0 (fractions allowed)");
    }
    let (spec, train, train_label) = fem_spec(case, f)?;
    speeds
        .into_iter()
        .map(|v| {
            let mut spec = spec.clone();
            spec.speed = v;
            Ok(FemCase {
                title: case.raw.title.clone(),
                train_label: train_label.clone(),
                run: spec.validate(&train)?,
                checkpoint_every: 60.0 * minutes,
            })
        })
        .collect()
}

/// `[fem]` mapped onto [`FemSpec`] (its speed still to be set), with the case's train.
fn fem_spec(case: &Case, f: &FemSection) -> Result<(FemSpec, Train, String)> {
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
    let regions = regions(f)?;
    let column_layouts = f
        .columns
        .iter()
        .flatten()
        .enumerate()
        .map(|(i, c)| columns(&format!("fem.columns[{}]", i + 1), c))
        .collect::<Result<_>>()?;
    let sleepers = f.sleepers.as_ref().map(sleeper_keys).transpose()?;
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
    let spec = FemSpec {
        speed: f.speed.unwrap_or(0.0),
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
        precision: choice(
            "fem.precision",
            f.precision.as_deref(),
            Precision::default(),
            &[("double", Precision::Double), ("single", Precision::Single)],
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
        mesh: f.mesh,
        layers,
        regions,
        columns: column_layouts,
        track: match case.tracks.as_slice() {
            [one] => Some(one.track.clone()),
            _ => None,
        },
        rail: f.rail,
        railpads: f.railpads,
        sleepers,
        vehicles: f.vehicles,
        receivers,
        output: OutputKeys {
            surface_every: out.surface_every,
            volume_times: out.volume_times.unwrap_or_default(),
            contour_time: out.contour_time,
            velocities: out.velocities.unwrap_or(false),
            spectra: out.spectra.unwrap_or(false),
            spectra_max_frequency: out.spectra_max_frequency,
        },
        soil: soil_outputs(f),
        equivalent_linear: match &f.equivalent_linear {
            None => None,
            Some(e) => Some(equivalent_linear(e)?),
        },
    };
    let (train, train_label) = train(case, "fem")?;
    Ok((spec, train, train_label))
}

/// `[[fem.regions]]`: boxes of their own material, or void.
fn regions(f: &FemSection) -> Result<Vec<FemRegion>> {
    f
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
        .collect::<Result<_>>()
}

/// `[fem.sleepers]`: the strings read into their choices (errors name the keys).
fn sleeper_keys(s: &SleeperSection) -> Result<SleeperKeys> {
    Ok(SleeperKeys {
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
        sides: s
            .sides
            .as_deref()
            .map(|sides| {
                choice(
                    "fem.sleepers.sides",
                    Some(sides),
                    SleeperSides::Free,
                    &[
                        ("free", SleeperSides::Free),
                        ("bonded", SleeperSides::Bonded),
                    ],
                )
            })
            .transpose()?,
        bending: s
            .bending
            .as_deref()
            .map(|bending| {
                choice(
                    "fem.sleepers.bending",
                    Some(bending),
                    SleeperBending::Rigid,
                    &[
                        ("rigid", SleeperBending::Rigid),
                        ("beam", SleeperBending::Beam),
                    ],
                )
            })
            .transpose()?,
        youngs_modulus: s.youngs_modulus,
        modes: s.modes,
    })
}

/// The soil's records: `[[fem.stress_points]]` and `[fem.strains]`.
fn soil_outputs(f: &FemSection) -> SoilOutputKeys {
    SoilOutputKeys {
        stress_points: f
            .stress_points
            .iter()
            .flatten()
            .map(|p| (p.name.clone(), p.position))
            .collect(),
        strains: f.strains.as_ref().map(|s| StrainKeys {
            depths: s.depths.clone().unwrap_or_default(),
            y: s.y,
            time: s.time,
            every: s.every,
        }),
    }
}

/// `[fem.equivalent_linear]` validated (errors name its keys).
fn equivalent_linear(e: &FemEquivalentLinearSection) -> Result<FemEquivalentLinear> {
    let settings = curves::iteration_settings(
        "fem.equivalent_linear",
        e.tolerance,
        e.max_iterations,
        e.strain_ratio,
    )?;
    let mode = choice(
        "fem.equivalent_linear.mode",
        e.mode.as_deref(),
        EquivalentLinearMode::Layer,
        &[
            ("layer", EquivalentLinearMode::Layer),
            ("element", EquivalentLinearMode::Element),
        ],
    )?;
    let start = curves::iteration_start("fem.equivalent_linear", e.start.as_deref())?;
    Ok(FemEquivalentLinear {
        settings,
        mode,
        start,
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
