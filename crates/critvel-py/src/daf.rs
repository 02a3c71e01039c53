//! `daf`: the DAF curve of a moving train by the semi-analytical method (thesis ch. 5).

use critvel_core::methods::semi_analytical::spec::{DafSpec, Ground};
use critvel_core::methods::semi_analytical::DafCurve;
use critvel_core::physics::train::Train as CoreTrain;
use numpy::PyArray1;
use pyo3::prelude::*;

use crate::inputs::{values, Floats};
use crate::soil::Soil;
use crate::train::{Train, WinklerFoundation};
use crate::watch::{watched, ProgressArg};
use crate::{errors, track};

/// One speed's `(time, displacement)` arrays.
type History<'py> = (Bound<'py, PyArray1<f64>>, Bound<'py, PyArray1<f64>>);

/// A DAF curve: the quasi-static reference and the rail's response at each speed.
#[pyclass(module = "critvel", frozen)]
pub struct DafResult {
    curve: DafCurve,
}

#[pymethods]
impl DafResult {
    /// The train speeds (m/s), in the order given.
    #[getter]
    fn speeds<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_iter(py, self.curve.speeds.iter().map(|s| s.speed))
    }

    /// Dynamic amplification factor per speed: largest downward rail displacement over the
    /// quasi-static one (-).
    #[getter]
    fn daf<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_vec(py, self.curve.daf())
    }

    /// Largest downward rail displacement per speed (m, downward positive).
    #[getter]
    fn max_downward<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_iter(py, self.curve.speeds.iter().map(|s| s.max_downward))
    }

    /// Largest upward rail displacement per speed (m, positive when the rail rises).
    #[getter]
    fn max_upward<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_iter(py, self.curve.speeds.iter().map(|s| s.max_upward))
    }

    /// Largest downward rail displacement of the quasi-static reference (m).
    #[getter]
    fn static_max_downward(&self) -> f64 {
        self.curve.reference.max_downward
    }

    /// The rail's displacement history at a fixed point, one `(time, displacement)` pair of
    /// arrays (s, m downward positive) per speed, the train front 30 m before the point at 0 s.
    #[getter]
    fn histories<'py>(&self, py: Python<'py>) -> Vec<History<'py>> {
        self.curve
            .speeds
            .iter()
            .map(|s| {
                (
                    PyArray1::from_vec(py, s.time()),
                    PyArray1::from_slice(py, &s.displacement),
                )
            })
            .collect()
    }

    /// Length of the moving-frame window (m) and largest wavenumber (rad/m) of the FFT grid.
    #[getter]
    fn grid(&self) -> (f64, f64) {
        (
            self.curve.grid.window_length(),
            self.curve.grid.max_wavenumber(),
        )
    }

    fn __repr__(&self) -> String {
        let daf = self.curve.daf();
        let top = daf
            .iter()
            .zip(&self.curve.speeds)
            .max_by(|a, b| a.0.total_cmp(b.0))
            .map_or(String::new(), |(d, s)| {
                format!(", largest DAF {d:.3} at {:.2} m/s", s.speed)
            });
        format!(
            "DafResult({} speeds, static deflection {:.3} mm{top})",
            daf.len(),
            self.curve.reference.max_downward * 1e3
        )
    }
}

/// The DAF curve of `train` (default the X2000 of thesis Table 5.2) on `track` over `ground`
/// (a `Soil`: thin-layer Green's functions coupled by the equivalent stiffness of eq. 4.3; or a
/// `WinklerFoundation`) at each of `speeds` (m/s), in the wavenumber domain with inverse FFT
/// (thesis ch. 5). The numerical keys of a case file's `[daf]`, with its defaults (None):
/// `layers_per_wavelength` (8), `contact_half_width` (m; b alpha of a ballasted track),
/// `window_length` (m) and `max_wavenumber` (rad/m) of the grid (automatic). The speeds run
/// in parallel; `progress` as for `run`. Equivalent-linear soil, modulus factors, ground
/// receivers and fields are keys of a case file: `run` computes them.
#[pyfunction]
#[pyo3(signature = (ground, track, *, speeds, train=None, layers_per_wavelength=None, contact_half_width=None, window_length=None, max_wavenumber=None, progress=ProgressArg::default()))]
#[allow(clippy::too_many_arguments)]
pub fn daf(
    py: Python<'_>,
    ground: &Bound<'_, PyAny>,
    track: &Bound<'_, PyAny>,
    speeds: Floats<'_>,
    train: Option<&Bound<'_, Train>>,
    layers_per_wavelength: Option<f64>,
    contact_half_width: Option<f64>,
    window_length: Option<f64>,
    max_wavenumber: Option<f64>,
    progress: ProgressArg,
) -> PyResult<DafResult> {
    let ground = if let Ok(s) = ground.cast::<Soil>() {
        Ground::Soil(s.get().profile.clone())
    } else if let Ok(w) = ground.cast::<WinklerFoundation>() {
        Ground::Winkler(w.get().foundation)
    } else {
        return Err(pyo3::exceptions::PyTypeError::new_err(
            "the ground is a Soil or a WinklerFoundation",
        ));
    };
    let spec = DafSpec {
        track: track::extract(track)?.1,
        train: train.map_or_else(CoreTrain::x2000, |t| t.get().train.clone()),
        ground,
        speeds: values(&speeds)?.into_owned(),
        layers_per_wavelength,
        contact_half_width,
        window_length,
        max_wavenumber,
        modulus_factors: Vec::new(),
        equivalent_linear: None,
        receivers: Vec::new(),
        field: None,
    };
    let run = spec.validate().map_err(|e| errors::semi_analytical(&e))?;
    let curve =
        watched(py, progress, move |w| run.run(w))?.map_err(|e| errors::semi_analytical(&e))?;
    Ok(DafResult { curve })
}
