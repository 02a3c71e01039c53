//! Output files: CSV tables, JSON summaries and plots.

pub mod contour;
pub mod csv_file;
pub mod plot;
pub mod vtu;

use std::path::Path;

use anyhow::{Context, Result};
use serde::Serialize;

/// Writes `text` to `path`, naming the file in the error.
pub fn write_file(path: &Path, text: &str) -> Result<()> {
    std::fs::write(path, text).with_context(|| format!("cannot write {}", path.display()))
}

/// The `tool` entry of a summary: the program, its version and the subcommand that ran.
#[derive(Serialize)]
pub struct Tool {
    /// "critvel".
    pub name: &'static str,
    /// The crate version.
    pub version: &'static str,
    /// The subcommand: "speed", "screen", "study".
    pub command: &'static str,
}

impl Tool {
    /// This build of critvel running `command`.
    pub fn new(command: &'static str) -> Self {
        Self {
            name: "critvel",
            version: env!("CARGO_PKG_VERSION"),
            command,
        }
    }
}

/// Writes `summary` to `out/summary.json`, then prints it on stdout when `json` is set (and
/// nothing else), else the text report that `report` builds. The summary goes through a
/// `serde_json::Value`, whose objects keep their keys sorted: every object of the file lists
/// its keys in alphabetical order, whatever the order of the struct's fields; NaN and infinity
/// (which JSON lacks) are written as null.
pub fn emit_summary(
    out: &Path,
    summary: &impl Serialize,
    json: bool,
    report: impl FnOnce() -> String,
) -> Result<()> {
    let text = serde_json::to_string_pretty(&serde_json::to_value(summary)?)?;
    write_file(&out.join("summary.json"), &text)?;
    if json {
        println!("{text}");
    } else {
        print!("{}", report());
    }
    Ok(())
}
