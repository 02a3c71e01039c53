//! The moving load: `Train` (axle lists, the X2000 of thesis Table 5.2) and the Winkler bed
//! `WinklerFoundation` of the moving-load closed forms.

use critvel_core::physics::foundation::WinklerFoundation as CoreWinkler;
use critvel_core::physics::train::{Axle, Train as CoreTrain};
use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::PyTuple;

use crate::{errors, Reduced};

/// A train: its axles, each `(position, load)`, the distance behind the train's front (m) and
/// the vertical axle load (N, both wheels). `Train.x2000()` is the Ledsgård test train.
#[pyclass(module = "critvel", frozen)]
#[derive(Clone)]
pub struct Train {
    pub train: CoreTrain,
}

#[pymethods]
impl Train {
    #[new]
    fn new(axles: Vec<(f64, f64)>) -> PyResult<Self> {
        let axles = axles
            .into_iter()
            .map(|(position, load)| Axle { position, load })
            .collect();
        let train = CoreTrain::new(axles).map_err(|e| errors::parameter(&e))?;
        Ok(Self { train })
    }

    /// The X2000 of thesis Table 5.2 (power car, three coaches, driving trailer; 20 axles),
    /// with coaches `coach_length` m long (24.95), running the other way when `reversed`;
    /// `[train] builtin = "x2000"` of a case file.
    #[staticmethod]
    #[pyo3(signature = (*, coach_length=24.95, reversed=false))]
    fn x2000(coach_length: f64, reversed: bool) -> PyResult<Self> {
        let train = CoreTrain::x2000_with_coach_length(coach_length)
            .map_err(|e| errors::parameter(&e.within("train")))?;
        Ok(Self {
            train: if reversed { train.reversed() } else { train },
        })
    }

    /// Axle positions behind the front (m).
    #[getter]
    fn positions<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_iter(py, self.train.axles().iter().map(|a| a.position))
    }

    /// Axle loads (N).
    #[getter]
    fn loads<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_iter(py, self.train.axles().iter().map(|a| a.load))
    }

    /// Front to rear end (m).
    #[getter]
    fn length(&self) -> f64 {
        self.train.length()
    }

    /// Sum of the axle loads (N).
    #[getter]
    fn total_load(&self) -> f64 {
        self.train.total_load()
    }

    fn __len__(&self) -> usize {
        self.train.axles().len()
    }

    fn __repr__(&self) -> String {
        format!(
            "Train({} axles, {:.2} m long, {:.1} kN in all)",
            self.train.axles().len(),
            self.train.length(),
            self.train.total_load() / 1e3
        )
    }

    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<Reduced<'py>> {
        let axles: Vec<(f64, f64)> = slf
            .get()
            .train
            .axles()
            .iter()
            .map(|a| (a.position, a.load))
            .collect();
        let args = PyTuple::new(slf.py(), [axles])?;
        Ok((slf.get_type().into_any(), args))
    }
}

/// A Winkler bed under the track instead of the soil (a case file's `[foundation]`):
/// `stiffness` k (N/m per m of track) and `viscous_damping` c (N s/m per m).
#[pyclass(module = "critvel", frozen)]
#[derive(Clone)]
pub struct WinklerFoundation {
    pub foundation: CoreWinkler,
}

#[pymethods]
impl WinklerFoundation {
    #[new]
    #[pyo3(signature = (stiffness, viscous_damping=0.0))]
    fn new(stiffness: f64, viscous_damping: f64) -> PyResult<Self> {
        let foundation = CoreWinkler::new(stiffness, viscous_damping)
            .map_err(|e| errors::parameter(&e.within("foundation")))?;
        Ok(Self { foundation })
    }

    /// k (N/m per m).
    #[getter]
    fn stiffness(&self) -> f64 {
        self.foundation.stiffness
    }

    /// c (N s/m per m).
    #[getter]
    fn viscous_damping(&self) -> f64 {
        self.foundation.viscous_damping
    }

    fn __repr__(&self) -> String {
        format!(
            "WinklerFoundation(stiffness={:?}, viscous_damping={:?})",
            self.foundation.stiffness, self.foundation.viscous_damping
        )
    }

    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<Reduced<'py>> {
        let f = slf.get().foundation;
        let args = (f.stiffness, f.viscous_damping).into_pyobject(slf.py())?;
        Ok((slf.get_type().into_any(), args))
    }
}
