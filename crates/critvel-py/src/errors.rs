//! Errors as Python exceptions: `ValueError` for bad input, with the message the command line
//! gives (`poisson_ratio = 0.5: must be >= 0 and < 0.5 ...`) and, where one parameter is at
//! fault, its `key`, `value` and `rule` as attributes; `OSError` for files; and
//! [`NumericalError`] for a method that failed numerically on valid input.

use critvel_core::failure::Failure;
use critvel_core::methods::dispersion::DispersionError;
use critvel_core::methods::semi_analytical::SemiAnalyticalError;
use critvel_core::methods::study::StudyError;
use critvel_core::progress::Stopped;
use critvel_core::ParameterError;
use pyo3::exceptions::{
    PyFileNotFoundError, PyKeyboardInterrupt, PyOSError, PyRuntimeError, PyValueError,
};
use pyo3::prelude::*;

pyo3::create_exception!(
    critvel,
    NumericalError,
    PyRuntimeError,
    "A method failed numerically on valid input: a mode search that did not converge, a \
     response that is not finite (NaN or infinite), an unstable time integration."
);

/// A `ValueError` with `message`, and the parameter's `key`, `value` and `rule` as attributes
/// when one is known.
fn value_error(message: String, parameter: Option<&ParameterError>) -> PyErr {
    let err = PyValueError::new_err(message);
    if let Some(p) = parameter {
        Python::attach(|py| {
            let v = err.value(py);
            // Setting attributes on a fresh ValueError cannot fail.
            let _ = v.setattr("key", &p.name);
            let _ = v.setattr("value", p.value);
            let _ = v.setattr("rule", &p.requirement);
        });
    }
    err
}

/// A parameter out of range: `ValueError("key = value: rule")`.
pub fn parameter(p: &ParameterError) -> PyErr {
    value_error(p.to_string(), Some(p))
}

/// Bad input with no single parameter to name.
pub fn input(message: impl Into<String>) -> PyErr {
    value_error(message.into(), None)
}

/// An error of the core as the core classifies it ([`critvel_core::failure::classify`]): a
/// numerical failure is [`NumericalError`], a stop `KeyboardInterrupt`, bad input `ValueError`
/// (with the parameter, when one is at fault).
fn core(e: &(dyn std::error::Error + 'static), parameter: Option<&ParameterError>) -> PyErr {
    match critvel_core::failure::classify(e) {
        Some(Failure::Numerical) => NumericalError::new_err(e.to_string()),
        Some(Failure::Stopped) => PyKeyboardInterrupt::new_err(e.to_string()),
        _ => value_error(e.to_string(), parameter),
    }
}

/// An error of the dispersion method: the grid and the options are input, the mode search's
/// failures numerical.
pub fn dispersion(e: &DispersionError) -> PyErr {
    match e {
        DispersionError::Parameter(p) => core(e, Some(p)),
        _ => core(e, None),
    }
}

/// An error of the semi-analytical method: a displacement that is not finite is numerical,
/// a stop is `KeyboardInterrupt`, the rest is input.
pub fn semi_analytical(e: &SemiAnalyticalError) -> PyErr {
    match e {
        SemiAnalyticalError::Parameter(p) => core(e, Some(p)),
        _ => core(e, None),
    }
}

/// A method stopped on request (Ctrl-C): `KeyboardInterrupt`.
pub fn stopped(e: &Stopped) -> PyErr {
    core(e, None)
}

/// An error of a study that stops it (drawing the profiles).
pub fn study(e: &StudyError) -> PyErr {
    match e {
        StudyError::Parameter(p) => core(e, Some(p)),
        StudyError::Dispersion(d) => dispersion(d),
        _ => core(e, None),
    }
}

/// [`command`] for an error of a table named `location` (a class's name: `BallastedTrack`):
/// the message names it as the command line names its table, the `key` attribute is the bare
/// keyword argument (`rail_mass`).
pub fn in_table(e: &anyhow::Error, location: &str) -> PyErr {
    let err = command(e);
    if let Some(p) = e.chain().find_map(|c| c.downcast_ref::<ParameterError>()) {
        let bare = p
            .name
            .strip_prefix(&format!("{location}: "))
            .unwrap_or(&p.name);
        Python::attach(|py| {
            let _ = err.value(py).setattr("key", bare);
        });
    }
    err
}

/// An error of the command-line layer (case files, output folders, the subcommands), with the
/// message `critvel` prints (`{e:#}`): a file that cannot be read is `OSError`
/// (`FileNotFoundError` when missing), a result that is not finite or a typed numerical failure
/// of the core (a diverged 3D run among them) [`NumericalError`], anything else `ValueError` (carrying the parameter when a
/// [`ParameterError`] is in the chain).
pub fn command(e: &anyhow::Error) -> PyErr {
    let message = format!("{e:#}");
    for cause in e.chain() {
        if let Some(io) = cause.downcast_ref::<std::io::Error>() {
            return match io.kind() {
                std::io::ErrorKind::NotFound => PyFileNotFoundError::new_err(message),
                _ => PyOSError::new_err(message),
            };
        }
    }
    match critvel_app::failure(e) {
        Failure::Numerical => NumericalError::new_err(message),
        Failure::Stopped => PyKeyboardInterrupt::new_err(message),
        Failure::Input => {
            let p = e.chain().find_map(|c| c.downcast_ref::<ParameterError>());
            value_error(message, p)
        }
    }
}
