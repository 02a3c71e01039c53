//! Long computations off the interpreter's thread: the work runs on its own thread without the
//! GIL while the calling thread checks for Ctrl-C (`PyErr::check_signals`) and shows the
//! progress every 100 ms. The work reports to a [`Watch`], the core's
//! [`critvel_core::progress::Watch`]; Ctrl-C asks it to stop, which the work sees at its next
//! unit (each site, profile, speed or 16 time steps) and ends there as the command line's
//! Ctrl-C would (no outputs, or a 3D run's outputs so far marked partial), and the call raises
//! `KeyboardInterrupt`.

use std::io::Write as _;
use std::panic::resume_unwind;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::{Arc, Condvar, Mutex};
use std::time::{Duration, Instant};

use pyo3::prelude::*;

/// How often the calling thread looks for Ctrl-C and redraws the progress.
const TICK: Duration = Duration::from_millis(100);
/// Runs shorter than this show no progress (as the command line's bars).
const QUIET: Duration = Duration::from_secs(1);

/// The state of a run, shared by the work and the calling thread.
#[derive(Default)]
pub struct Watch {
    cancelled: AtomicBool,
    label: Mutex<String>,
    total: AtomicU64,
    done: AtomicU64,
    /// The run's warnings, in order.
    warnings: Mutex<Vec<String>>,
    /// Whether the work has returned (or unwound), and its signal.
    finished: Mutex<bool>,
    finish: Condvar,
}

impl Watch {
    /// The warnings the work has given so far (taken).
    pub fn take_warnings(&self) -> Vec<String> {
        self.warnings
            .lock()
            .map(|mut w| std::mem::take(&mut *w))
            .unwrap_or_default()
    }

    /// Marks the work finished and wakes the calling thread.
    fn set_finished(&self) {
        if let Ok(mut f) = self.finished.lock() {
            *f = true;
        }
        self.finish.notify_all();
    }

    /// Waits up to `timeout` for the work to finish; whether it has.
    fn wait_finished(&self, timeout: Duration) -> bool {
        match self.finished.lock() {
            Ok(f) => self
                .finish
                .wait_timeout_while(f, timeout, |done| !*done)
                .map_or(true, |(done, _)| *done),
            Err(_) => true,
        }
    }

    fn snapshot(&self) -> (String, u64, u64) {
        let label = self.label.lock().map(|l| l.clone()).unwrap_or_default();
        (
            label,
            self.done.load(Ordering::Relaxed),
            self.total.load(Ordering::Relaxed),
        )
    }
}

impl critvel_core::progress::Watch for Watch {
    fn start(&self, label: &str, total: u64) {
        if let Ok(mut l) = self.label.lock() {
            *l = label.to_string();
        }
        self.total.store(total, Ordering::Relaxed);
        self.done.store(0, Ordering::Relaxed);
    }

    fn advance(&self, units: u64) {
        self.done.fetch_add(units, Ordering::Relaxed);
    }

    fn stop_requested(&self) -> bool {
        self.cancelled.load(Ordering::Relaxed)
    }

    fn warn(&self, message: &str) {
        if let Ok(mut w) = self.warnings.lock() {
            w.push(message.to_string());
        }
    }
}

/// The `progress` argument: `True` (the default) a line on `sys.stderr` once a run has lasted
/// a second, `False` or `None` nothing, a callable `f(label, done, total)` called every 100 ms.
#[derive(FromPyObject)]
pub enum ProgressArg {
    Flag(bool),
    Callback(Py<PyAny>),
}

impl Default for ProgressArg {
    fn default() -> Self {
        Self::Flag(true)
    }
}

/// Where the progress goes.
enum Show {
    Nowhere,
    Stderr { drawn: bool },
    Callback(Py<PyAny>),
}

impl Show {
    fn from(py: Python<'_>, progress: ProgressArg) -> PyResult<Self> {
        Ok(match progress {
            ProgressArg::Flag(true) => Self::Stderr { drawn: false },
            ProgressArg::Flag(false) => Self::Nowhere,
            ProgressArg::Callback(f) if f.is_none(py) => Self::Nowhere,
            ProgressArg::Callback(f) if f.bind(py).is_callable() => Self::Callback(f),
            ProgressArg::Callback(f) => {
                return Err(pyo3::exceptions::PyTypeError::new_err(format!(
                    "progress is True, False, None or a callable f(label, done, total), not {}",
                    f.bind(py).get_type().name()?
                )))
            }
        })
    }

    fn draw(&mut self, py: Python<'_>, watch: &Watch, elapsed: Duration) -> PyResult<()> {
        let (label, done, total) = watch.snapshot();
        if label.is_empty() {
            // No run has started yet (reading the case, building a model).
            return Ok(());
        }
        match self {
            Self::Nowhere => Ok(()),
            Self::Callback(f) => f.call1(py, (label, done, total)).map(drop),
            Self::Stderr { drawn } => {
                if elapsed < QUIET {
                    return Ok(());
                }
                *drawn = true;
                let width = 30;
                let filled = (done.min(total) * width).checked_div(total).unwrap_or(0) as usize;
                let bar = format!(
                    "{}{}",
                    "=".repeat(filled),
                    " ".repeat(width as usize - filled)
                );
                let line = format!(
                    "\r{label} [{bar}] {done}/{total} {:.0} s",
                    elapsed.as_secs_f64()
                );
                write_stderr(py, &line)
            }
        }
    }

    /// Clears the progress line.
    fn clear(&self, py: Python<'_>) -> PyResult<()> {
        match self {
            Self::Stderr { drawn: true } => write_stderr(py, &format!("\r{:79}\r", "")),
            _ => Ok(()),
        }
    }
}

/// Writes `text` on Python's `sys.stderr` (a notebook shows it) and flushes it.
fn write_stderr(py: Python<'_>, text: &str) -> PyResult<()> {
    let stderr = py.import("sys")?.getattr("stderr")?;
    if stderr.is_none() {
        return Ok(());
    }
    stderr.call_method1("write", (text,))?;
    stderr.call_method0("flush")?;
    let _ = std::io::stderr().flush();
    Ok(())
}

/// Runs `work` on its own thread without the GIL, with its [`Watch`] read by the calling
/// thread, which shows the progress as `progress` says and asks the work to stop on Ctrl-C or
/// when the progress callback raises (that exception is raised then, whatever the work
/// returned).
pub fn watched<R: Send>(
    py: Python<'_>,
    progress: ProgressArg,
    work: impl FnOnce(&Watch) -> R + Send,
) -> PyResult<R> {
    let mut show = Show::from(py, progress)?;
    let watch = Arc::new(Watch::default());
    let start = Instant::now();
    std::thread::scope(|s| {
        let w = watch.clone();
        let handle = s.spawn(move || {
            // Wakes the calling thread also when the work panics.
            struct Finished<'a>(&'a Watch);
            impl Drop for Finished<'_> {
                fn drop(&mut self) {
                    self.0.set_finished();
                }
            }
            let _finished = Finished(&w);
            work(&w)
        });
        let mut raised: Option<PyErr> = None;
        loop {
            if py.detach(|| watch.wait_finished(TICK)) {
                break;
            }
            if raised.is_some() {
                continue;
            }
            let checked = py
                .check_signals()
                .and_then(|()| show.draw(py, &watch, start.elapsed()));
            if let Err(e) = checked {
                watch.cancelled.store(true, Ordering::Relaxed);
                raised = Some(e);
            }
        }
        let outcome = handle
            .join()
            .unwrap_or_else(|payload| resume_unwind(payload));
        show.clear(py)?;
        match raised {
            Some(e) => Err(e),
            None => Ok(outcome),
        }
    })
}
