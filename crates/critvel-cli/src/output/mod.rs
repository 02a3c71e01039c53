//! Output files: CSV tables, JSON summaries and plots.

pub mod contour;
pub mod plot;
pub mod vtu;

use std::fmt::Write as _;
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

/// A CSV table: a header row and rows of optional numbers (empty cell for `None`).
pub fn csv_table(header: &[String], rows: impl Iterator<Item = Vec<Option<f64>>>) -> String {
    let mut out = header.join(",");
    out.push('\n');
    for row in rows {
        for (i, v) in row.iter().enumerate() {
            if i > 0 {
                out.push(',');
            }
            if let Some(v) = v {
                let _ = write!(out, "{v}");
            }
        }
        out.push('\n');
    }
    out
}

/// A JSON number, or null for NaN / infinity (JSON has no NaN).
pub fn json_number(v: f64) -> serde_json::Value {
    serde_json::Number::from_f64(v).map_or(serde_json::Value::Null, serde_json::Value::Number)
}
