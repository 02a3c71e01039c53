//! Output files: CSV tables, JSON summaries and plots.

pub mod contour;
pub mod csv_file;
pub mod plot;
pub mod vtu;

use std::path::Path;

use anyhow::{Context, Result};

/// Writes `text` to `path`, naming the file in the error.
pub fn write_file(path: &Path, text: &str) -> Result<()> {
    std::fs::write(path, text).with_context(|| format!("cannot write {}", path.display()))
}

/// Writes `summary` to `out/summary.json`, then prints it on stdout when `json` is set (and
/// nothing else), else the text report that `report` builds.
pub fn emit_summary(
    out: &Path,
    summary: &serde_json::Value,
    json: bool,
    report: impl FnOnce() -> String,
) -> Result<()> {
    let text = serde_json::to_string_pretty(summary)?;
    write_file(&out.join("summary.json"), &text)?;
    if json {
        println!("{text}");
    } else {
        print!("{}", report());
    }
    Ok(())
}

/// A JSON number, or null for NaN / infinity (JSON has no NaN).
pub fn json_number(v: f64) -> serde_json::Value {
    serde_json::Number::from_f64(v).map_or(serde_json::Value::Null, serde_json::Value::Number)
}
