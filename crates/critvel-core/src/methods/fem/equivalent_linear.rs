//! The equivalent-linear soil of the 3D model (Costa et al. 2010; thesis §6.5.1): the passage
//! is run linear, the largest octahedral shear strain of each part of the soil is taken from
//! it, the part's shear modulus and damping are read from its curve at the effective strain
//! gamma_eff = R gamma_oct,max (eq. 6.19), and the passage is rerun, until G/G_max changes by
//! no more than the tolerance, nor the damping ratio
//! ([`crate::methods::equivalent_linear::iterate`], shared with the semi-analytical method). The
//! first run is on the small-strain soil: G_max, and the damping each curve gives at zero strain
//! where it carries its own ([`crate::methods::equivalent_linear::initial_states`]).
//!
//! **Parts** ([`EquivalentLinearMode`]): a whole layer (the thesis: "the maximum value in each
//! layer was then selected") or every element of the cross-section (Costa et al.'s
//! recommendation, which the thesis did not follow): the elements of one row along the track
//! (one y and depth) share their strain, the largest over the row, since the passage is
//! steady along the track. The strains are taken over the middle half of the model, outside
//! the loads' lead-in ([`crate::methods::fem::soil_record::measured_elements`]), where the
//! rail's peaks are taken too.
//!
//! **Moduli and damping.** Young's modulus is scaled by G/G_max at the layer's Poisson's ratio
//! (so the element matrices are shared as before); the damping ratio from the curve gives the
//! Rayleigh coefficients at the run's two damping frequencies (eq. 6.8-6.9, both proportional
//! to the ratio). The stable step and the Lysmer dashpots follow the softened soil, since every
//! run builds its model anew.

use super::error::FemError;
use super::model::FemMaterial;
use super::soil_record::measured_elements;
pub use super::spec::{EquivalentLinearMode, FemEquivalentLinear};
use super::spec::{FemPass, FemRun};
use super::track_model::{element_layout, MaterialOverrides};
use crate::error::ParameterError;
use crate::methods::equivalent_linear::{
    initial_states, iterate_from, small_strain_states, EquivalentLinearResult, LayerState,
};
use crate::physics::soil::Material;

/// One part of the iteration: a layer, or one row (j, k) of a layer's elements.
#[derive(Debug, Clone, PartialEq)]
pub struct Part {
    /// The layer (index into the run's layers, top first).
    pub layer: usize,
    /// The row across (j) and in depth (k); None for a whole layer.
    pub row: Option<(usize, usize)>,
    /// Its elements ([`super::grid::Grid::element`] order), and those in the measured zone.
    pub elements: Vec<usize>,
    pub measured: Vec<usize>,
}

/// The outcome of the iteration.
#[derive(Debug, Clone, PartialEq)]
pub struct FemEquivalentLinearResult {
    pub mode: EquivalentLinearMode,
    /// The parts, in the order of the iteration's states.
    pub parts: Vec<Part>,
    /// Every run's states and strains per part, and whether it converged.
    pub result: EquivalentLinearResult,
    /// Per element, G/G_max of the last run (1 where the soil stays linear).
    pub element_g_ratio: Vec<f64>,
    /// Per element, the damping ratio of the last run for elements that take part (None
    /// elsewhere: their damping is as given).
    pub element_damping: Vec<Option<f64>>,
}

impl FemEquivalentLinearResult {
    /// The last run's proposals for `parts` (matched by layer and row), `default` where no part
    /// matches.
    fn proposals_for(&self, parts: &[Part], default: &[LayerState]) -> Vec<LayerState> {
        let last = self.result.proposals();
        parts
            .iter()
            .zip(default)
            .map(|(p, &d)| {
                self.parts
                    .iter()
                    .position(|q| q.layer == p.layer && q.row == p.row)
                    .map_or(d, |i| last[i])
            })
            .collect()
    }
}

/// The parts of `run`'s soil that take part (layers with a curve), element by element from the
/// model's layout.
fn parts(run: &FemRun, mode: EquivalentLinearMode) -> Result<Vec<Part>, FemError> {
    let (grid, element_material) = element_layout(&run.spec)?;
    let measured = measured_elements(&grid, run.spec.mesh.length, run.passage.ramp);
    let [ex, ey, ez] = grid.shape();
    let layers = run.layer_curves.len();
    let mut parts: Vec<Part> = Vec::new();
    // The part of each (layer, row) key, in the order first met.
    let mut index = std::collections::HashMap::new();
    for k in 0..ez {
        for j in 0..ey {
            for i in 0..ex {
                let e = grid.element(i, j, k);
                let layer = element_material[e] as usize;
                if layer >= layers || run.layer_curves[layer].is_none() {
                    continue;
                }
                let row = match mode {
                    EquivalentLinearMode::Layer => None,
                    EquivalentLinearMode::Element => Some((j, k)),
                };
                let p = *index.entry((layer, row)).or_insert_with(|| {
                    parts.push(Part {
                        layer,
                        row,
                        elements: Vec::new(),
                        measured: Vec::new(),
                    });
                    parts.len() - 1
                });
                parts[p].elements.push(e);
                if measured.contains(&i) {
                    parts[p].measured.push(e);
                }
            }
        }
    }
    if mode == EquivalentLinearMode::Layer {
        parts.sort_by_key(|p| p.layer);
    }
    Ok(parts)
}

/// The material of `base` softened to `state`: E times G/G_max at the same Poisson's ratio,
/// the Rayleigh damping of the state's ratio at `frequencies` (Hz, eq. 6.8-6.9).
fn softened(
    base: &FemMaterial,
    state: LayerState,
    frequencies: [f64; 2],
) -> Result<FemMaterial, ParameterError> {
    let e = &base.elastic;
    let elastic = Material::new(
        e.youngs_modulus * state.modulus_factor,
        e.poisson_ratio,
        e.density,
        0.0,
    )?;
    let mut m =
        FemMaterial::with_damping_ratio(elastic, state.damping, frequencies[0], frequencies[1]);
    m.stiffness_damping = base.stiffness_damping;
    Ok(m)
}

/// The run with the parts at `states`: layers replace their material; rows get their own
/// materials element by element.
fn with_states(
    run: &FemRun,
    mode: EquivalentLinearMode,
    parts: &[Part],
    states: &[LayerState],
) -> Result<FemRun, FemError> {
    let mut next = run.clone();
    let frequencies = run.damping_frequencies;
    match mode {
        EquivalentLinearMode::Layer => {
            for (p, &s) in parts.iter().zip(states) {
                let base = &run.spec.materials[p.layer];
                next.spec.materials[p.layer] = softened(base, s, frequencies)?;
            }
        }
        EquivalentLinearMode::Element => {
            let mut overrides = MaterialOverrides::default();
            for (p, &s) in parts.iter().zip(states) {
                let base = &run.spec.materials[p.layer];
                overrides.materials.push(softened(base, s, frequencies)?);
                let m = (overrides.materials.len() - 1) as u16;
                overrides
                    .elements
                    .extend(p.elements.iter().map(|&e| (e, m)));
            }
            next.spec.overrides = overrides;
        }
    }
    Ok(next)
}

impl FemRun {
    /// Iterates the soil to its equivalent-linear moduli and damping
    /// ([`FemRun::equivalent_linear`] must be set): `pass(run, iteration)` runs the passage of
    /// the given run with the per-element maxima recorded (as [`FemRun::run_recorded`] does);
    /// the last run and the iteration's outcome. Iteration 1 is the linear run itself, or,
    /// with `start` (another speed's outcome on the same mesh), the run at that outcome's last
    /// proposals: each part takes the proposal of the part with the same layer and row there
    /// (small strain where there is none).
    pub fn run_equivalent_linear<E: From<FemError> + From<ParameterError>>(
        &self,
        start: Option<&FemEquivalentLinearResult>,
        mut pass: impl FnMut(&FemRun, usize) -> Result<FemPass, E>,
    ) -> Result<(FemPass, FemEquivalentLinearResult), E> {
        let Some(eql) = self.equivalent_linear else {
            return Err(FemError::input(
                "fem.equivalent_linear",
                "is not set: the run has no soil to iterate",
            )
            .into());
        };
        let parts = parts(self, eql.mode)?;
        let curves: Vec<_> = parts
            .iter()
            .map(|p| self.layer_curves[p.layer].clone())
            .collect();
        let damping: Vec<f64> = parts.iter().map(|p| self.layer_damping[p.layer]).collect();
        // The iteration's small-strain soil (the curves' own damping where they replace the
        // layer's), and the soil as written, which this run already is.
        let initial = initial_states(&curves, &damping);
        let as_written = small_strain_states(&damping);
        let first = match start {
            None => initial.clone(),
            Some(previous) => previous.proposals_for(&parts, &initial),
        };
        let mut last = None;
        let mut iteration = 0;
        let result = iterate_from(&eql.settings, &curves, &damping, &first, |states| {
            iteration += 1;
            let run = if states == as_written.as_slice() {
                self.clone()
            } else {
                with_states(self, eql.mode, &parts, states)?
            };
            let done = pass(&run, iteration)?;
            let maxima = &done.record.element_max;
            let strains = parts
                .iter()
                .map(|p| {
                    p.measured
                        .iter()
                        .map(|&e| maxima.get(e).copied().unwrap_or(0.0))
                        .fold(0.0, f64::max)
                })
                .collect();
            last = Some(done);
            Ok::<_, E>(strains)
        })?;
        let done = last.expect("the iteration runs the model at least once");
        let count = done.model.elements;
        let mut element_g_ratio = vec![1.0; count];
        let mut element_damping = vec![None; count];
        for (p, s) in parts.iter().zip(&result.states) {
            for &e in &p.elements {
                element_g_ratio[e] = s.modulus_factor;
                element_damping[e] = Some(s.damping);
            }
        }
        Ok((
            done,
            FemEquivalentLinearResult {
                mode: eql.mode,
                parts,
                result,
                element_g_ratio,
                element_damping,
            },
        ))
    }
}
