//! The native module of the `critvel` Python package (`critvel._critvel`), on the public API
//! of `critvel-core` and the case files and subcommands of `critvel-cli`. The package's
//! Python layer (`python/critvel`) adds the data-frame handling and the Dask helpers; the API
//! is documented in docs/python.md.

mod daf;
mod dispersion;
mod errors;
mod inputs;
mod run;
mod screen;
mod soil;
mod study;
mod track;
mod train;
mod watch;

use pyo3::prelude::*;
use pyo3::types::PyTuple;

/// What `__reduce__` returns for pickling (Dask sends the arguments to its workers pickled):
/// a callable and its arguments.
type Reduced<'py> = (Bound<'py, PyAny>, Bound<'py, PyTuple>);

#[pymodule]
fn _critvel(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add(
        "NumericalError",
        m.py().get_type::<errors::NumericalError>(),
    )?;
    m.add_class::<soil::Layer>()?;
    m.add_class::<soil::HalfSpace>()?;
    m.add_class::<soil::Soil>()?;
    m.add_class::<track::BallastedTrack>()?;
    m.add_class::<track::SlabTrack>()?;
    m.add_class::<track::BeamTrack>()?;
    m.add_class::<train::Train>()?;
    m.add_class::<train::WinklerFoundation>()?;
    m.add_class::<dispersion::DispersionResult>()?;
    m.add_class::<daf::DafResult>()?;
    m.add_function(wrap_pyfunction!(dispersion::critical_speed, m)?)?;
    m.add_function(wrap_pyfunction!(dispersion::speed, m)?)?;
    m.add_function(wrap_pyfunction!(daf::daf, m)?)?;
    m.add_function(wrap_pyfunction!(screen::screen_sites, m)?)?;
    m.add_function(wrap_pyfunction!(study::study_profiles, m)?)?;
    m.add_function(wrap_pyfunction!(run::run, m)?)?;
    Ok(())
}
