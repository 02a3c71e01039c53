//! Output files: CSV tables, JSON summaries and plots.

pub mod contour;
pub mod csv_file;
pub mod finite;
pub mod out_dir;
pub mod plot;
pub mod vtk;

use std::io::Write;
use std::path::Path;

use anyhow::{anyhow, Context, Result};
use serde::Serialize;

use crate::{Outcome, Report};
use finite::{first_non_finite, NumericalFailure};
use out_dir::OutDir;

/// Writes `text` to `path`, naming the file in the error.
pub fn write_file(path: &Path, text: &str) -> Result<()> {
    std::fs::write(path, text).with_context(|| format!("cannot write {}", path.display()))
}

/// The `provenance` entry of every summary: what ran, on what, and for how long.
#[derive(Serialize)]
pub struct Provenance {
    /// "critvel".
    pub tool: &'static str,
    /// The crate version.
    pub version: &'static str,
    /// The subcommand: "speed", "screen", "study", "daf", "fem", "compare".
    pub command: &'static str,
    /// The threads of the computation (rayon's pool).
    pub threads: usize,
    /// Seconds from reading the case to the summary.
    pub wall_time_s: f64,
    /// When the run finished, UTC, ISO 8601 to the second.
    pub finished_utc: String,
    /// The 3D element kernel's arithmetic, "single" or "double"; null for the other methods.
    pub precision: Option<&'static str>,
    /// The 3D element kernel's code path on this CPU, "avx2-fma" or "portable"; null for the
    /// other methods.
    pub kernel: Option<&'static str>,
}

impl Provenance {
    /// This build of critvel running `command`, which took `wall_time_s` seconds.
    pub fn new(command: &'static str, wall_time_s: f64) -> Self {
        Self {
            tool: "critvel",
            version: env!("CARGO_PKG_VERSION"),
            command,
            threads: rayon::current_num_threads(),
            wall_time_s,
            finished_utc: utc_now(),
            precision: None,
            kernel: None,
        }
    }

    /// The same, for a 3D run with its kernel's `precision` and code path `kernel`.
    pub fn with_kernel(self, precision: &'static str, kernel: &'static str) -> Self {
        Self {
            precision: Some(precision),
            kernel: Some(kernel),
            ..self
        }
    }
}

/// The time now, UTC, as `YYYY-MM-DDThh:mm:ssZ`: the days since 1970-01-01 turned into a civil
/// date by H. Hinnant's `civil_from_days` (proleptic Gregorian calendar,
/// <https://howardhinnant.github.io/date_algorithms.html>).
fn utc_now() -> String {
    let secs = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_secs());
    utc(secs)
}

/// [`utc_now`] for `secs` seconds after 1970-01-01T00:00:00Z.
fn utc(secs: u64) -> String {
    let (days, rest) = ((secs / 86_400) as i64, secs % 86_400);
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z - era * 146_097;
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let day = doy - (153 * mp + 2) / 5 + 1;
    let month = if mp < 10 { mp + 3 } else { mp - 9 };
    let year = yoe + era * 400 + i64::from(month <= 2);
    format!(
        "{year:04}-{month:02}-{day:02}T{:02}:{:02}:{:02}Z",
        rest / 3600,
        rest % 3600 / 60,
        rest % 60
    )
}

/// Writes `summary` to `summary.json` in the run's output folder, replaces `--out` with that
/// folder ([`OutDir::commit`]) and returns the run's [`Report`]: the summary and the text report
/// that `report` builds. The summary goes through a `serde_json::Value`, whose objects keep
/// their keys sorted: every object of the file lists its keys in alphabetical order, whatever
/// the order of the struct's fields. A NaN or an infinity anywhere in the summary (which JSON
/// lacks, and serde_json would write as null) is a [`NumericalFailure`]: nothing is committed;
/// `None` is written as null.
pub fn emit_summary(
    mut out: OutDir,
    summary: &impl Serialize,
    report: impl FnOnce() -> String,
) -> Result<Report> {
    if let Some(at) = first_non_finite(summary) {
        return Err(NumericalFailure(format!("summary.json: {at}")).into());
    }
    let value = serde_json::to_value(summary)?;
    let dir = out.create()?;
    write_file(&dir.join("summary.json"), &summary_text(&value))?;
    out.commit()?;
    Ok(Report {
        outcome: Outcome::Done,
        summary: value,
        text: report(),
    })
}

/// A summary's text as summary.json holds it: pretty JSON (a `Value`'s keys are strings, so
/// it always serialises).
pub fn summary_text(summary: &serde_json::Value) -> String {
    serde_json::to_string_pretty(summary).unwrap_or_default()
}

/// Stdout was closed by its reader (a broken pipe, `critvel ... | head -1`): `main` ends the
/// run quietly with exit code 0 (the outputs are written by then).
#[derive(Debug)]
pub struct StdoutClosed;

impl std::fmt::Display for StdoutClosed {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("standard output was closed")
    }
}

impl std::error::Error for StdoutClosed {}

/// Writes `text` on stdout and flushes it: a broken pipe is [`StdoutClosed`], any other failure
/// (a full disk) an error saying so.
pub fn print_stdout(text: &str) -> Result<()> {
    let mut stdout = std::io::stdout().lock();
    match stdout
        .write_all(text.as_bytes())
        .and_then(|()| stdout.flush())
    {
        Ok(()) => Ok(()),
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => Err(StdoutClosed.into()),
        Err(e) => Err(anyhow!("cannot write to standard output: {e}")),
    }
}

/// Writes one line on stderr (a warning, an error), ignoring a failure to write it: there is
/// nowhere left to report that.
pub fn eprint_line(line: &str) {
    let _ = writeln!(std::io::stderr().lock(), "{line}");
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn utc_dates_follow_the_calendar() {
        assert_eq!(utc(0), "1970-01-01T00:00:00Z");
        // A leap day of a century year divisible by 400 (951 782 400 s, from Python's
        // datetime) and the last second of 2026 (20 818 days after 1970-01-01).
        assert_eq!(utc(951_782_400), "2000-02-29T00:00:00Z");
        assert_eq!(utc(20_818 * 86_400 + 86_399), "2026-12-31T23:59:59Z");
    }
}
