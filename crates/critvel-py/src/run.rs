//! `run`: any case file through its `critvel` subcommand, outputs and all, from Python.

use std::path::PathBuf;

use critvel_case::Case;
use critvel_cli::output::captured;
use critvel_cli::{Outcome, Subcommand};
use pyo3::prelude::*;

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
#[pyo3(signature = (case, out=None, *, command=None, progress=ProgressArg::default(), max_minutes=critvel_cli::cost::DEFAULT_MAX_MINUTES, force=false))]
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
    let (outcome, printed) = watched(py, progress, move |w| {
        captured(|| {
            let options = critvel_cli::Options {
                out,
                json: true,
                resume: None,
                budget: critvel_cli::cost::Budget { max_minutes, force },
            };
            critvel_cli::run(command, &case, &options, w)
        })
    })?;
    let warn = py.import("warnings")?.getattr("warn")?;
    for line in &printed.stderr {
        warn.call1((line.trim_start_matches("warning: "),))?;
    }
    if outcome.map_err(|e| errors::command(&e))? == Outcome::NoCrossing {
        warn.call1(("critvel speed: no critical speed found (see the summary's message)",))?;
    }
    py.import("json")?.call_method1("loads", (printed.stdout,))
}
