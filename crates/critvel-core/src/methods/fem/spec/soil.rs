//! `[[fem.stress_points]]`, `[fem.strains]`, `[fem.equivalent_linear]` and its curves: what
//! a 3D run records in the soil and how it iterates the soil, checked against the run.

use super::{finite, FemSpec};
use crate::error::ParameterError;
use crate::methods::equivalent_linear::{EquivalentLinearSettings, IterationStart};
use crate::methods::fem::error::FemError;
use crate::methods::fem::soil_record::{AlongTrack, SoilRecordSpec};
use crate::methods::fem::spec::Damping;

/// Which parts of the soil share one modulus factor (`[fem.equivalent_linear] mode`:
/// "layer", the default, or "element").
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Deserialize, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum EquivalentLinearMode {
    /// A whole layer: its largest strain sets its G and damping (the thesis).
    #[default]
    Layer,
    /// Every element of the cross-section (a row along the track) its own.
    Element,
}

/// `[fem.equivalent_linear]`: the iteration's settings, its parts and where each speed starts
/// (the driver is [`crate::methods::fem::equivalent_linear`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FemEquivalentLinear {
    pub settings: EquivalentLinearSettings,
    pub mode: EquivalentLinearMode,
    /// Where each speed of `[fem] speeds` starts (one speed: from small strain).
    pub start: IterationStart,
}

/// `[fem.strains]`: the octahedral shear strain along the track and the per-element maxima.
#[derive(Debug, Clone, Default, PartialEq, serde::Deserialize, serde::Serialize)]
#[serde(deny_unknown_fields)]
pub struct StrainKeys {
    /// Depths (m below the top of the model) of the lines along the track (fig. 7.6);
    /// default none.
    #[serde(default)]
    pub depths: Vec<f64>,
    /// Across the track (m from its centre) of the lines; default the rail's.
    pub y: Option<f64>,
    /// The instant of the lines (s); default the contour picture's time.
    pub time: Option<f64>,
    /// Soil steps between samples of the per-element maxima; default
    /// [`crate::methods::fem::soil_record::default_sampling`] at `fem.max_frequency`.
    pub every: Option<usize>,
}

/// The soil's records of a run: stress points, the strains.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct SoilOutputKeys {
    /// Named points [x, y, z] (m).
    pub stress_points: Vec<(String, [f64; 3])>,
    /// `[fem.strains]`: None records no per-element maxima (unless the soil is iterated).
    pub strains: Option<StrainKeys>,
}

/// The record of `spec` (the points' names unique, coordinates finite; the line's time within
/// the run), with `every` left 0 when the default sampling is to be taken at the run's step.
pub(super) fn record_spec(
    spec: &FemSpec,
    rail_y: f64,
    record_every: usize,
    contour_time: f64,
    duration: f64,
) -> Result<(SoilRecordSpec, Option<usize>), FemError> {
    let keys = &spec.soil;
    let mut names: Vec<&str> = Vec::new();
    for (i, (name, p)) in keys.stress_points.iter().enumerate() {
        let loc = format!("fem.stress_points[{}]", i + 1);
        if name.trim().is_empty() {
            return Err(FemError::input(
                format!("{loc}.name"),
                format!("= \"{name}\": give a name (stress_points.csv's point column)"),
            ));
        }
        if names.contains(&name.as_str()) {
            return Err(FemError::input(
                format!("{loc}.name"),
                format!("= \"{name}\" is used twice"),
            ));
        }
        names.push(name);
        for (a, v) in p.iter().enumerate() {
            finite(&format!("{loc}.position[{}]", a + 1), *v)?;
        }
    }
    let iterated = spec.equivalent_linear.is_some();
    let mut along = None;
    let mut every = None;
    if let Some(s) = &keys.strains {
        if let Some(n) = s.every {
            if n == 0 {
                return Err(ParameterError::new(
                    "fem.strains.every",
                    0.0,
                    "must be at least 1 (soil steps between samples)",
                )
                .into());
            }
            every = Some(n);
        }
        for (i, &d) in s.depths.iter().enumerate() {
            finite(&format!("fem.strains.depths[{}]", i + 1), d)?;
        }
        if !s.depths.is_empty() {
            let y = finite("fem.strains.y", s.y.unwrap_or(rail_y))?;
            let time = match s.time {
                None => contour_time,
                Some(t) if t.is_finite() && (0.0..=duration).contains(&t) => t,
                Some(t) => {
                    return Err(ParameterError::new(
                        "fem.strains.time",
                        t,
                        format!("must be within the run (0 to {duration:.3} s)"),
                    )
                    .into())
                }
            };
            along = Some(AlongTrack {
                y,
                depths: s.depths.clone(),
                time,
            });
        }
    }
    Ok((
        SoilRecordSpec {
            points: keys.stress_points.clone(),
            record_every,
            element_maxima: iterated || keys.strains.is_some(),
            every: 0,
            along,
        },
        every,
    ))
}

/// Each layer's small-strain damping ratio for the iteration: a layer with a modulus curve
/// must give its damping as a ratio (the damping curve sets the ratio, and the Rayleigh
/// coefficients follow it through eq. 6.8-6.9; an undamped layer, alpha = beta = 0, starts
/// from the ratio 0); others report 0 (they stay as given).
pub(super) fn layer_damping(spec: &FemSpec) -> Result<Vec<f64>, FemError> {
    spec.layers
        .iter()
        .enumerate()
        .map(|(i, l)| match (&l.modulus_curve, l.material.damping) {
            (None, _) => Ok(0.0),
            (Some(_), Damping::Ratio(xi)) => Ok(xi),
            (Some(_), Damping::Rayleigh { alpha, beta }) if alpha == 0.0 && beta == 0.0 => Ok(0.0),
            (Some(_), Damping::Rayleigh { .. }) => Err(FemError::input(
                format!("fem.layers[{}].modulus_curve", i + 1),
                "needs the layer's damping as a ratio (damping), not rayleigh_alpha and rayleigh_beta: the damping curve sets the ratio and the Rayleigh coefficients follow it (eq. 6.8-6.9)",
            )),
        })
        .collect()
}
