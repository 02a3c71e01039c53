//! `run`: any case file through its `critvel` subcommand, outputs and all, from Python.

use std::path::PathBuf;

use critvel_app::{Outcome, Subcommand};
use critvel_case::Case;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

use crate::errors;
use crate::watch::{watched, ProgressArg};

/// Runs the case file `case` through `critvel COMMAND` (`command`: "speed", "screen",
/// "study", "daf" or "fem"; by default the one the case file's sections call for) and writes
/// every output into `out` (default `out/<case file stem>/`, relative to the current folder),
/// replacing it as a whole, as `critvel COMMAND case --out out` does. Returns the run's
/// `summary.json` as a dict. Warnings go to Python's `warnings`; `progress` as everywhere.
/// Ctrl-C stops the run at its next progress point (a site, a profile, a speed, 16 time
/// steps of `fem`) and leaves `out` as it was. A run whose cost estimate exceeds
/// `max_minutes` (default 60) is refused with a ValueError naming the keys that drive it,
/// unless `force=True`, as `--max-minutes` and `--force` do.
#[pyfunction]
#[pyo3(signature = (case, out=None, *, command=None, progress=ProgressArg::default(), max_minutes=critvel_app::cost::DEFAULT_MAX_MINUTES, force=false))]
pub fn run<'py>(
    py: Python<'py>,
    case: PathBuf,
    out: Option<PathBuf>,
    command: Option<&str>,
    progress: ProgressArg,
    max_minutes: f64,
    force: bool,
) -> PyResult<Bound<'py, PyAny>> {
    if max_minutes.is_nan() || max_minutes <= 0.0 {
        return Err(errors::input(format!(
            "max_minutes = {max_minutes}: must be a number of minutes > 0"
        )));
    }
    let command = match command {
        Some(name) => Subcommand::from_name(name).map_err(|e| errors::command(&e))?,
        None => {
            let path = case.clone();
            let loaded = py.detach(move || Case::load(&path));
            let loaded = loaded.map_err(|e| errors::command(&e))?;
            loaded.subcommand().map_err(|e| errors::command(&e))?
        }
    };
    let (report, warnings) = watched(py, progress, move |w| {
        let options = critvel_app::Options {
            out,
            resume: None,
            budget: critvel_app::cost::Budget { max_minutes, force },
        };
        let report = critvel_app::run(command, &case, &options, w);
        (report, w.take_warnings())
    })?;
    let warn = py.import("warnings")?.getattr("warn")?;
    for line in &warnings {
        warn.call1((line.as_str(),))?;
    }
    let report = report.map_err(|e| errors::command(&e))?;
    if report.outcome == Outcome::NoCrossing {
        warn.call1(("critvel speed: no critical speed found (see the summary's message)",))?;
    }
    to_python(py, &report.summary)
}

/// A JSON value as the Python value `json.loads` gives for it (dict, list, str, int, float,
/// bool, None).
fn to_python<'py>(py: Python<'py>, value: &serde_json::Value) -> PyResult<Bound<'py, PyAny>> {
    use serde_json::Value;
    Ok(match value {
        Value::Null => py.None().into_bound(py),
        Value::Bool(b) => b.into_pyobject(py)?.to_owned().into_any(),
        Value::Number(n) => match (n.as_i64(), n.as_u64()) {
            (Some(i), _) => i.into_pyobject(py)?.into_any(),
            (None, Some(u)) => u.into_pyobject(py)?.into_any(),
            _ => n.as_f64().unwrap_or(f64::NAN).into_pyobject(py)?.into_any(),
        },
        Value::String(s) => s.into_pyobject(py)?.into_any(),
        Value::Array(items) => {
            let list = PyList::empty(py);
            for item in items {
                list.append(to_python(py, item)?)?;
            }
            list.into_any()
        }
        Value::Object(map) => {
            let dict = PyDict::new(py);
            for (k, v) in map {
                dict.set_item(k, to_python(py, v)?)?;
            }
            dict.into_any()
        }
    })
}
