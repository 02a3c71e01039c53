//! `critical_speed` and `speed`: the dispersion method (thesis ch. 4) and its result.

use std::path::PathBuf;

use critvel_case::Case;
use critvel_core::methods::dispersion::{
    critical_speed as core_critical_speed, DispersionOptions, DispersionResult as CoreResult,
    PERMISSIBLE_FRACTION,
};
use critvel_core::physics::soil::dispersion::{Formulation, ModeSearch};
use critvel_core::physics::soil::Profile;
use critvel_core::physics::track::Track;
use numpy::{PyArray1, PyArray2, PyArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::inputs::{self, Floats};
use crate::soil::Soil;
use crate::{errors, track};

/// The dispersion method's result: both curves on the grid and every crossing.
#[pyclass(module = "critvel", frozen)]
pub struct DispersionResult {
    result: CoreResult,
    frequencies: Py<PyArray1<f64>>,
    track: Py<PyArray2<f64>>,
    soil: Py<PyArray2<f64>>,
}

/// `rows` (each `columns` long) as a `rows x columns` array, NaN for `None`, without a copy
/// of the values.
fn matrix<'py>(
    py: Python<'py>,
    rows: usize,
    columns: usize,
    values: impl Iterator<Item = Option<f64>>,
) -> Bound<'py, PyArray2<f64>> {
    let flat: Vec<f64> = values.map(|v| v.unwrap_or(f64::NAN)).collect();
    PyArray1::from_vec(py, flat)
        .reshape([rows, columns])
        .expect("rows x columns values")
}

impl DispersionResult {
    /// The result for a track of `branches` dispersion branches.
    fn new(py: Python<'_>, result: CoreResult, branches: usize) -> Self {
        let n = result.frequencies.len();
        let track = matrix(
            py,
            branches,
            n,
            (0..branches).flat_map(|b| result.track.iter().map(move |t| t[b])),
        );
        let soil = matrix(
            py,
            result.soil.len(),
            n,
            result.soil.iter().flat_map(|m| m.iter().copied()),
        );
        Self {
            frequencies: PyArray1::from_slice(py, &result.frequencies).unbind(),
            track: track.unbind(),
            soil: soil.unbind(),
            result,
        }
    }
}

#[pymethods]
impl DispersionResult {
    /// The critical speed (m/s): the lowest crossing of the track curve with the fundamental
    /// soil mode; None when they do not cross in the frequency range (see `message`).
    #[getter]
    fn critical_speed(&self) -> Option<f64> {
        self.result.critical().map(|c| c.speed)
    }

    /// Frequency (Hz) of the critical crossing.
    #[getter]
    fn critical_frequency(&self) -> Option<f64> {
        self.result.critical().map(|c| c.frequency)
    }

    /// The permissible line speed (m/s): 70 % of the critical speed (thesis §4.5).
    #[getter]
    fn permissible_speed(&self) -> Option<f64> {
        self.result
            .critical()
            .map(|c| PERMISSIBLE_FRACTION * c.speed)
    }

    /// The frequency grid (Hz).
    #[getter]
    fn frequencies(&self, py: Python<'_>) -> Py<PyArray1<f64>> {
        self.frequencies.clone_ref(py)
    }

    /// Track phase velocities (m/s), `branches x frequencies` (a slab track has two branches),
    /// NaN in a stop band.
    #[getter]
    fn track_phase_velocity(&self, py: Python<'_>) -> Py<PyArray2<f64>> {
        self.track.clone_ref(py)
    }

    /// Soil Rayleigh-mode phase velocities (m/s), `modes x frequencies` (mode 0 the
    /// fundamental), NaN below a mode's cut-off or where it is not trapped.
    #[getter]
    fn soil_modes(&self, py: Python<'_>) -> Py<PyArray2<f64>> {
        self.soil.clone_ref(py)
    }

    /// Every crossing, by speed: dicts of `speed` (m/s), `frequency` (Hz), `soil_mode` and
    /// `track_branch`.
    #[getter]
    fn crossings<'py>(&self, py: Python<'py>) -> PyResult<Vec<Bound<'py, PyDict>>> {
        self.result
            .crossings
            .iter()
            .map(|c| {
                let d = PyDict::new(py);
                d.set_item("speed", c.speed)?;
                d.set_item("frequency", c.frequency)?;
                d.set_item("soil_mode", c.soil_mode)?;
                d.set_item("track_branch", c.track_branch)?;
                Ok(d)
            })
            .collect()
    }

    /// Whether the followed soil curves were recomputed by a full scan at every frequency (a
    /// lower root was found below the first critical crossing).
    #[getter]
    fn rescanned(&self) -> bool {
        self.result.rescanned
    }

    /// Numerical conditions to know about (frequencies where the fundamental mode is not
    /// trapped, crossings bracketed but not located), as `critvel speed` reports them.
    #[getter]
    fn warnings(&self) -> Vec<String> {
        self.result
            .warnings()
            .iter()
            .map(ToString::to_string)
            .collect()
    }

    /// Why there is no critical speed (None when there is one).
    #[getter]
    fn message(&self) -> Option<String> {
        self.result.no_crossing().map(|n| n.to_string())
    }

    fn __repr__(&self) -> String {
        let shape = format!(
            "{} soil modes x {} frequencies",
            self.result.soil.len(),
            self.result.frequencies.len()
        );
        match self.result.critical() {
            Some(c) => format!(
                "DispersionResult(critical_speed={:.2} m/s ({:.1} km/h) at {:.2} Hz, permissible {:.2} m/s; {shape})",
                c.speed,
                c.speed * 3.6,
                c.frequency,
                PERMISSIBLE_FRACTION * c.speed
            ),
            None => format!("DispersionResult(no critical speed; {shape})"),
        }
    }
}

/// Runs the method without the GIL.
fn compute(
    py: Python<'_>,
    profile: Profile,
    track: Track,
    frequencies: Vec<f64>,
    options: DispersionOptions,
) -> PyResult<DispersionResult> {
    let branches = track.branch_count();
    let result = py
        .detach(move || core_critical_speed(&profile, &track, &frequencies, &options))
        .map_err(|e| errors::dispersion(&e))?;
    Ok(DispersionResult::new(py, result, branches))
}

/// The critical speed of `track` on `soil` by the dispersion method (thesis ch. 4): the
/// track's dispersion curve (eq. 4.1 or 4.2, uncoupled) and the soil's Rayleigh modes on the
/// grid `frequencies` (Hz, default 0.5-60 Hz, 200 points), every crossing located exactly.
/// `modes` soil modes (3), `formulation` "fast-delta" or "compound".
#[pyfunction]
#[pyo3(signature = (soil, track, frequencies=None, *, modes=3, formulation="fast-delta"))]
pub fn critical_speed(
    py: Python<'_>,
    soil: &Bound<'_, Soil>,
    track: &Bound<'_, PyAny>,
    frequencies: Option<Floats<'_>>,
    modes: usize,
    formulation: &str,
) -> PyResult<DispersionResult> {
    let (_, track) = track::extract(track)?;
    let options = options(inputs::modes(modes)?, inputs::formulation(formulation)?);
    let frequencies = inputs::frequencies(frequencies.as_ref())?;
    compute(py, soil.get().profile.clone(), track, frequencies, options)
}

fn options(modes: usize, formulation: Formulation) -> DispersionOptions {
    DispersionOptions {
        search: ModeSearch {
            modes,
            ..Default::default()
        },
        formulation,
    }
}

/// The dispersion method on a case file (as `critvel speed CASE`, without writing outputs):
/// its soil, track, frequency grid, modes and formulation.
#[pyfunction]
pub fn speed(py: Python<'_>, case: PathBuf) -> PyResult<DispersionResult> {
    let case = Case::load(&case).map_err(|e| errors::command(&e))?;
    let profile = case
        .require_profile("speed")
        .map_err(|e| errors::command(&e))?
        .clone();
    let track = case
        .require_single_track("speed")
        .map_err(|e| errors::command(&e))?
        .track
        .clone();
    let options = options(case.modes, case.formulation);
    compute(py, profile, track, case.frequencies, options)
}
