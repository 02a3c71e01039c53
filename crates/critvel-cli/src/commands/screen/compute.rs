//! The screening computation: the critical speed (m/s) of every site under every track, in
//! parallel over the sites. Each site is computed on one thread and the rows are collected in
//! input order, so the results do not depend on the thread count.

use critvel_core::methods::dispersion::{
    Crossing, DispersionOptions, SoilDispersion, PERMISSIBLE_FRACTION,
};
use critvel_core::physics::soil::dispersion::{Formulation, ModeSearch};
use critvel_core::physics::track::Track;
use rayon::prelude::*;

use crate::commands::speed::summary::{no_crossing_message, warnings};
use crate::progress::Progress;
use critvel_case::sites::Site;
use critvel_case::NamedTrack;

/// How a row came out.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Status {
    /// A critical speed was found and the line speed is at most 70 % of it.
    Passed,
    /// A critical speed was found, but the line speed is above 70 % of it.
    Failed,
    /// No critical speed: invalid site data, no crossing in the frequency range, or a failure
    /// of the method.
    Error,
}

/// One site under one track.
#[derive(Debug, Clone)]
pub struct Row {
    /// Index of the site, in the order of the sites file.
    pub site: usize,
    /// Index of the track in the case's tracks.
    pub track: usize,
    /// The critical crossing: speed (m/s) and frequency (Hz) on the fundamental mode.
    pub critical: Option<Crossing>,
    /// 70 % of the critical speed (m/s).
    pub permissible_speed: Option<f64>,
    /// Permissible speed minus line speed (m/s); negative when the site fails.
    pub margin: Option<f64>,
    /// Passed, failed or error.
    pub status: Status,
    /// Why the row does not pass; `None` when it passes.
    pub reason: Option<String>,
}

impl Row {
    fn new(site: usize, track: usize, critical: Result<Crossing, String>, line_speed: f64) -> Self {
        let (critical, reason) = match critical {
            Ok(c) => (Some(c), None),
            Err(reason) => (None, Some(reason)),
        };
        let permissible_speed = critical.map(|c| PERMISSIBLE_FRACTION * c.speed);
        let margin = permissible_speed.map(|p| p - line_speed);
        let (status, reason) = match (permissible_speed, margin) {
            (Some(_), Some(m)) if m >= 0.0 => (Status::Passed, None),
            (Some(p), Some(_)) => (
                Status::Failed,
                Some(format!(
                    "line speed {line_speed:.2} m/s > permissible {p:.2} m/s (70 % of critical)"
                )),
            ),
            _ => (Status::Error, reason),
        };
        Self {
            site,
            track,
            critical,
            permissible_speed,
            margin,
            status,
            reason,
        }
    }
}

/// Screens `sites` under `tracks` on the frequency grid (Hz) against `line_speed` (m/s): one
/// row per site and track, site by site in file order, tracks in case order.
pub fn screen(
    sites: &[Site],
    tracks: &[NamedTrack],
    frequencies: &[f64],
    formulation: Formulation,
    line_speed: f64,
) -> Vec<Row> {
    let options = DispersionOptions {
        search: ModeSearch {
            modes: 1,
            ..Default::default()
        },
        formulation,
    };
    let progress = Progress::new(sites.len() as u64, "screening sites");
    let rows = sites
        .par_iter()
        .enumerate()
        .flat_map_iter(|(i, site)| {
            // The site's soil curves, computed once for all tracks.
            let soil = site
                .soil
                .as_ref()
                .map_err(|e| format!("invalid site: {e}"))
                .and_then(|p| {
                    SoilDispersion::new(p, frequencies, &options)
                        .map_err(|e| format!("dispersion method failed: {e}"))
                });
            let rows: Vec<Row> = tracks
                .iter()
                .enumerate()
                .map(|(t, track)| Row::new(i, t, critical(&soil, &track.track), line_speed))
                .collect();
            progress.inc(1);
            rows
        })
        .collect();
    progress.finish();
    rows
}

/// The critical crossing of `track` on the site's soil, or why there is none (with the
/// warnings of `critvel speed`, e.g. where the soil mode is not trapped).
fn critical(soil: &Result<SoilDispersion, String>, track: &Track) -> Result<Crossing, String> {
    let soil = soil.as_ref().map_err(String::clone)?;
    let result = soil
        .with_track(track)
        .map_err(|e| format!("dispersion method failed: {e}"))?;
    result.critical().ok_or_else(|| {
        std::iter::once(no_crossing_message(&result))
            .chain(warnings(&result))
            .collect::<Vec<_>>()
            .join("; ")
    })
}
