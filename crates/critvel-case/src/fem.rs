//! Case-file tables of `critvel fem` (the 3D finite-element method, thesis ch. 6): `[fem]`
//! with its mesh, layers, regions, column layouts, rail, railpads, sleepers, receivers and outputs, mapped
//! onto the core's [`FemSpec`], which holds the defaults and the rules. The core's key structs
//! (`[fem.mesh]`, `[fem.rail]`, `[fem.railpads]`, `[fem.sleepers]`, `[fem.vehicles]`,
//! `[fem.output]`, `[fem.strains]`) and choices are read as they are; this crate reads what
//! refers to the rest of the case file (the layers' soil and curves, the track, the train) or
//! is written otherwise than the core holds it. The keys are documented in
//! `docs/case-files.md`.

mod columns;
mod materials;
mod records;

use anyhow::{anyhow, bail, Result};
use critvel_core::methods::fem::spec::{
    FemRun, FemSpec, MeshKeys, OutputKeys, RailKeys, RailpadKeys, SleeperKeys, SoilOutputKeys,
    StrainKeys, VehicleKeys,
};
use critvel_core::methods::fem::{Face, Precision, StiffnessDamping};
use serde::{Deserialize, Serialize};

use super::{daf::train, Case};
pub use columns::ColumnsEntry;
pub use materials::{FemLayerEntry, MaterialKeys, RegionEntry};
pub use records::{FemEquivalentLinearSection, ReceiverEntry, StressPointEntry};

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
    #[serde(default)]
    pub stiffness_damping: StiffnessDamping,
    /// The element kernel's arithmetic (docs/fem.md "Precision").
    #[serde(default)]
    pub precision: Precision,
    pub damping_frequencies: Option<Vec<f64>>,
    /// "fixed" (the default) or "absorbing".
    pub base: Option<Face>,
    /// "absorbing" (the default) or "fixed".
    pub sides: Option<Face>,
    pub max_frequency: Option<f64>,
    pub elements_per_wavelength: Option<f64>,
    pub record_every: Option<usize>,
    #[serde(default)]
    pub gravity: bool,
    /// Wall-clock minutes between checkpoints (`checkpoint.bin`, for `--resume`), > 0;
    /// default [`DEFAULT_CHECKPOINT_MINUTES`]. Not part of the run's physics: a run resumes
    /// whatever it is.
    pub checkpoint_minutes: Option<f64>,
    pub mesh: MeshKeys,
    pub layers: Vec<FemLayerEntry>,
    #[serde(default)]
    pub regions: Vec<RegionEntry>,
    #[serde(default)]
    pub columns: Vec<ColumnsEntry>,
    #[serde(default)]
    pub rail: RailKeys,
    #[serde(default)]
    pub railpads: RailpadKeys,
    pub sleepers: Option<SleeperKeys>,
    pub vehicles: Option<VehicleKeys>,
    pub receivers: Option<Vec<ReceiverEntry>>,
    #[serde(default)]
    pub output: OutputKeys,
    #[serde(default)]
    pub stress_points: Vec<StressPointEntry>,
    pub strains: Option<StrainKeys>,
    pub equivalent_linear: Option<FemEquivalentLinearSection>,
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

/// The `critvel fem` cases: one per speed (`speed`, or each of `speeds`, in increasing order),
/// each [`FemSpec`] validated with the case's train.
pub fn fem_cases(case: &Case) -> Result<Vec<FemCase>> {
    let f = case.raw.fem.as_ref().ok_or_else(|| {
        anyhow!("critvel fem needs a [fem] table (speed, [fem.mesh], [[fem.layers]], [fem.rail], [fem.railpads]); see docs/case-files.md")
    })?;
    let speeds = speeds(f)?;
    let minutes = f.checkpoint_minutes.unwrap_or(DEFAULT_CHECKPOINT_MINUTES);
    if !(minutes.is_finite() && minutes > 0.0) {
        bail!("fem.checkpoint_minutes = {minutes}: must be a number of minutes > 0 (fractions allowed)");
    }
    let spec = fem_spec(case, f)?;
    let (train, train_label) = train(case, "fem")?;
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

/// The speeds of `[fem]`: `speed`, or `speeds` (finite, > 0, increasing).
fn speeds(f: &FemSection) -> Result<Vec<f64>> {
    match (f.speed, f.speeds.as_deref()) {
        (Some(_), Some(_)) => {
            bail!("fem: give either speed (one run) or speeds (a list), not both")
        }
        (None, None) => {
            bail!("fem.speed is missing: give the train speed (m/s), or speeds = [...] for several")
        }
        (Some(v), None) => Ok(vec![v]),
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
            Ok(list.to_vec())
        }
    }
}

/// `[fem]` mapped onto [`FemSpec`] (its speed still to be set).
fn fem_spec(case: &Case, f: &FemSection) -> Result<FemSpec> {
    let damping_frequencies = match f.damping_frequencies.as_deref() {
        None => None,
        Some(&[a, b]) => Some([a, b]),
        Some(other) => bail!(
            "fem.damping_frequencies has {} values: give two frequencies (Hz), e.g. [5.0, 20.0]",
            other.len()
        ),
    };
    let numbered = |table: &str, i: usize| format!("fem.{table}[{}]", i + 1);
    let layers = f
        .layers
        .iter()
        .enumerate()
        .map(|(i, l)| materials::layer(case, &numbered("layers", i), l))
        .collect::<Result<_>>()?;
    let columns = f
        .columns
        .iter()
        .enumerate()
        .map(|(i, c)| columns::columns(&numbered("columns", i), c))
        .collect::<Result<_>>()?;
    let receivers = match &f.receivers {
        None => None,
        Some(entries) => Some(
            entries
                .iter()
                .enumerate()
                .map(|(i, r)| records::receiver(&numbered("receivers", i), r))
                .collect::<Result<_>>()?,
        ),
    };
    Ok(FemSpec {
        speed: f.speed.unwrap_or(0.0),
        duration: f.duration,
        start: f.start,
        lead_in: f.lead_in,
        safety: f.safety,
        substeps: f.substeps,
        time_step: f.time_step,
        stiffness_damping: f.stiffness_damping,
        precision: f.precision,
        damping_frequencies,
        base: f.base.unwrap_or(FemSpec::DEFAULT_BASE),
        sides: f.sides.unwrap_or(FemSpec::DEFAULT_SIDES),
        max_frequency: f.max_frequency,
        elements_per_wavelength: f.elements_per_wavelength,
        record_every: f.record_every,
        gravity: f.gravity,
        mesh: f.mesh,
        layers,
        regions: materials::regions(&f.regions)?,
        columns,
        track: match case.tracks.as_slice() {
            [one] => Some(one.track.clone()),
            _ => None,
        },
        rail: f.rail,
        railpads: f.railpads,
        sleepers: f.sleepers,
        vehicles: f.vehicles,
        receivers,
        output: f.output.clone(),
        soil: SoilOutputKeys {
            stress_points: f
                .stress_points
                .iter()
                .map(|p| (p.name.clone(), p.position))
                .collect(),
            strains: f.strains.clone(),
        },
        equivalent_linear: f
            .equivalent_linear
            .as_ref()
            .map(records::equivalent_linear)
            .transpose()?,
    })
}

#[cfg(test)]
mod tests;
