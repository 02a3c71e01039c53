//! Arguments shared by the functions: frequency grids, the secular function, numpy inputs.

use std::borrow::Cow;

use critvel_case::DEFAULT_GRID;
use critvel_core::methods::dispersion::linear_grid;
use critvel_core::physics::soil::dispersion::Formulation;
use numpy::{AllowTypeChange, PyArrayLike1, PyArrayMethods, PyReadonlyArray1};
use pyo3::prelude::*;

use crate::errors;

/// A float array argument: a numpy array (read in place when it is contiguous float64), or
/// anything `numpy.asarray` takes.
pub type Floats<'py> = PyArrayLike1<'py, f64, AllowTypeChange>;

/// The values of `a`, borrowed when its layout allows (contiguous and aligned), else copied
/// (numpy allows unaligned buffers: an array unpickled on a Dask worker can be one).
pub fn values<'a>(a: &'a PyReadonlyArray1<'_, f64>) -> PyResult<Cow<'a, [f64]>> {
    if !(a.data() as usize).is_multiple_of(std::mem::align_of::<f64>()) {
        let copy = a.call_method0("copy")?;
        return Ok(Cow::Owned(
            copy.extract::<PyReadonlyArray1<f64>>()?.as_array().to_vec(),
        ));
    }
    Ok(match a.as_slice() {
        Ok(s) => Cow::Borrowed(s),
        Err(_) => Cow::Owned(a.as_array().to_vec()),
    })
}

/// The frequency grid (Hz): the given one, or the case file's default (0.5 to 60 Hz, 200
/// points). Checked by the method (positive, strictly increasing).
pub fn frequencies(given: Option<&Floats<'_>>) -> PyResult<Vec<f64>> {
    Ok(match given {
        Some(f) => values(f)?.into_owned(),
        None => {
            let (min, max, count) = DEFAULT_GRID;
            linear_grid(min, max, count)
        }
    })
}

/// The secular function by its case-file name, `soil.formulation`.
pub fn formulation(name: &str) -> PyResult<Formulation> {
    match name {
        "fast-delta" => Ok(Formulation::FastDelta),
        "compound" => Ok(Formulation::Compound),
        other => Err(errors::input(format!(
            "formulation = \"{other}\": must be \"fast-delta\" or \"compound\""
        ))),
    }
}

/// The number of soil modes, by the case file's rule for `soil.modes`.
pub fn modes(modes: usize) -> PyResult<usize> {
    if (1..=20).contains(&modes) {
        Ok(modes)
    } else {
        Err(errors::input(format!(
            "modes = {modes}: must be between 1 and 20"
        )))
    }
}
