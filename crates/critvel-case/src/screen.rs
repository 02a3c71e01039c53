//! The `[screen]` section of a case file (`critvel screen`): the sites file and the line speed,
//! checked against the rest of the case (at least one track, no `[[soil.layers]]`: the soils
//! come from the sites file, fundamental mode only).

use std::path::{Path, PathBuf};

use anyhow::{bail, Context, Result};
use serde::{Deserialize, Serialize};

use super::{positive, Case};

/// `[screen]`, as written by the user.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct ScreenSection {
    /// Sites file (CSV, one row per layer), relative to the case file's folder.
    pub sites: String,
    /// Line speed, m/s (or the top-level `line_speed`).
    pub line_speed: Option<f64>,
    /// Line speed, km/h (or the top-level `line_speed_kmh`).
    pub line_speed_kmh: Option<f64>,
}

/// A validated screening setup.
#[derive(Debug, Clone)]
pub struct Screen {
    /// The sites file, resolved against the case file's folder.
    pub sites: PathBuf,
    /// Line speed, m/s.
    pub line_speed: f64,
}

impl Screen {
    /// The screening setup of `case`, read from `case_path` (which locates the sites file).
    pub fn from_case(case: &Case, case_path: &Path) -> Result<Self> {
        Self::resolve(case, case_path)
            .with_context(|| format!("in case file {}", case_path.display()))
    }

    fn resolve(case: &Case, case_path: &Path) -> Result<Self> {
        let Some(section) = &case.raw.screen else {
            bail!(
                "critvel screen needs a [screen] table: sites = \"sites.csv\" (the sites file) and \
                 line_speed (m/s) or line_speed_kmh"
            );
        };
        if case.profile.is_some() {
            bail!(
                "[[soil.layers]] is given, but critvel screen takes the soil of every site from the \
                 sites file (screen.sites = \"{}\"): remove [[soil.layers]]",
                section.sites
            );
        }
        if let Some(m) = case.raw.soil.as_ref().and_then(|s| s.modes) {
            if m != 1 {
                bail!(
                    "soil.modes = {m}: critvel screen computes the fundamental mode only (the \
                     critical speed is on it): remove the key or set it to 1"
                );
            }
        }
        if case.tracks.is_empty() {
            bail!("critvel screen needs a track: give [track] or one or more [[tracks]]");
        }
        if section.sites.trim().is_empty() {
            bail!("screen.sites = \"\": give the sites file (CSV), relative to the case file");
        }
        let folder = case_path.parent().unwrap_or(Path::new(""));
        Ok(Self {
            sites: folder.join(&section.sites),
            line_speed: line_speed(case, section)?,
        })
    }
}

/// The line speed (m/s), given exactly once among the top-level keys and `[screen]`.
fn line_speed(case: &Case, section: &ScreenSection) -> Result<f64> {
    let keys = [
        ("line_speed", case.raw.line_speed, 1.0),
        ("line_speed_kmh", case.raw.line_speed_kmh, 1.0 / 3.6),
        ("screen.line_speed", section.line_speed, 1.0),
        ("screen.line_speed_kmh", section.line_speed_kmh, 1.0 / 3.6),
    ];
    let given: Vec<_> = keys
        .iter()
        .filter_map(|&(key, v, to_ms)| Some((key, v?, to_ms)))
        .collect();
    match given.as_slice() {
        [] => bail!(
            "critvel screen needs the line speed: give screen.line_speed (m/s) or \
             screen.line_speed_kmh (km/h)"
        ),
        [(key, v, to_ms)] => Ok(positive(key, *v)? * to_ms),
        [(a, ..), (b, ..), ..] => {
            bail!("the line speed is given twice ({a} and {b}): give it once")
        }
    }
}
