//! Screening of many sites along a line by the dispersion method (thesis §4.5): the critical
//! speed (m/s) of every site under every track, and the line speed against the permissible
//! 70 % of it. A site without a critical speed is a row with its [`ScreenFailure`], never an
//! error of the whole screening. The sites are computed in parallel, each on one thread, and
//! the rows come in input order, so the result does not depend on the thread count.

use std::fmt;

use rayon::prelude::*;

use super::dispersion::{
    Crossing, DispersionError, DispersionOptions, DispersionWarning, NoCrossing, SoilDispersion,
    PERMISSIBLE_FRACTION,
};
use crate::physics::soil::dispersion::{Formulation, ModeSearch};
use crate::physics::soil::Profile;
use crate::physics::track::Track;
use crate::progress::{Stopped, Watch};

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

/// Why a row does not pass.
#[derive(Debug, Clone, PartialEq)]
pub enum ScreenFailure {
    /// The line speed is above the permissible speed (both m/s).
    TooFast {
        /// The line speed (m/s).
        line_speed: f64,
        /// 70 % of the critical speed (m/s).
        permissible: f64,
    },
    /// The site's data is invalid: the reader's sentence, naming the layer, key and value.
    InvalidSite(String),
    /// The dispersion method failed on the site's soil or under the track.
    Method(DispersionError),
    /// The curves do not cross in the frequency range, with the result's warnings.
    NoCrossing(NoCrossing, Vec<DispersionWarning>),
}

impl ScreenFailure {
    /// The row's status for this failure.
    pub fn status(&self) -> Status {
        match self {
            Self::TooFast { .. } => Status::Failed,
            _ => Status::Error,
        }
    }
}

impl fmt::Display for ScreenFailure {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::TooFast {
                line_speed,
                permissible,
            } => write!(
                f,
                "line speed {line_speed:.2} m/s > permissible {permissible:.2} m/s (70 % of critical)"
            ),
            Self::InvalidSite(e) => write!(f, "invalid site: {e}"),
            Self::Method(e) => write!(f, "dispersion method failed: {e}"),
            Self::NoCrossing(why, warnings) => {
                write!(f, "{why}")?;
                warnings.iter().try_for_each(|w| write!(f, "; {w}"))
            }
        }
    }
}

/// One site under one track.
#[derive(Debug, Clone, PartialEq)]
pub struct Row {
    /// Index of the site, in input order.
    pub site: usize,
    /// Index of the track.
    pub track: usize,
    /// The critical crossing: speed (m/s) and frequency (Hz) on the fundamental mode.
    pub critical: Option<Crossing>,
    /// 70 % of the critical speed (m/s).
    pub permissible_speed: Option<f64>,
    /// Permissible speed minus line speed (m/s); negative when the site fails.
    pub margin: Option<f64>,
    /// Why the row does not pass; `None` when it passes.
    pub failure: Option<ScreenFailure>,
}

impl Row {
    fn new(
        site: usize,
        track: usize,
        critical: Result<Crossing, ScreenFailure>,
        line_speed: f64,
    ) -> Self {
        let (critical, reason) = match critical {
            Ok(c) => (Some(c), None),
            Err(e) => (None, Some(e)),
        };
        let permissible_speed = critical.map(|c| PERMISSIBLE_FRACTION * c.speed);
        let failure = reason.or_else(|| {
            let permissible = permissible_speed.filter(|&p| line_speed > p)?;
            Some(ScreenFailure::TooFast {
                line_speed,
                permissible,
            })
        });
        Self {
            site,
            track,
            critical,
            permissible_speed,
            margin: permissible_speed.map(|p| p - line_speed),
            failure,
        }
    }

    /// Passed, failed or error.
    pub fn status(&self) -> Status {
        self.failure
            .as_ref()
            .map_or(Status::Passed, ScreenFailure::status)
    }
}

/// Screens the sites' soils (`soils`: each site's profile, or why its data is invalid) under
/// `tracks` on the frequency grid (Hz) against `line_speed` (m/s): one row per site and track,
/// site by site in input order, tracks in the given order. `watch` gets a stage "screening
/// sites" of one unit per site and is asked before each site whether to stop.
pub fn screen(
    soils: &[Result<&Profile, &str>],
    tracks: &[&Track],
    frequencies: &[f64],
    formulation: Formulation,
    line_speed: f64,
    watch: &dyn Watch,
) -> Result<Vec<Row>, Stopped> {
    let options = DispersionOptions {
        search: ModeSearch {
            modes: 1,
            ..Default::default()
        },
        formulation,
    };
    watch.start("screening sites", soils.len() as u64);
    let rows: Result<Vec<Vec<Row>>, Stopped> = soils
        .par_iter()
        .enumerate()
        .map(|(i, soil)| {
            Stopped::check(watch)?;
            // The site's soil curves, computed once for all tracks.
            let soil = soil
                .map_err(|e| ScreenFailure::InvalidSite(e.to_string()))
                .and_then(|p| {
                    SoilDispersion::new(p, frequencies, &options).map_err(ScreenFailure::Method)
                });
            let rows = tracks
                .iter()
                .enumerate()
                .map(|(t, track)| Row::new(i, t, critical(&soil, track), line_speed))
                .collect();
            watch.advance(1);
            Ok(rows)
        })
        .collect();
    watch.finish();
    Ok(rows?.into_iter().flatten().collect())
}

/// The critical crossing of `track` on the site's soil, or why there is none.
fn critical(
    soil: &Result<SoilDispersion, ScreenFailure>,
    track: &Track,
) -> Result<Crossing, ScreenFailure> {
    let soil = soil.as_ref().map_err(Clone::clone)?;
    let result = soil.with_track(track).map_err(ScreenFailure::Method)?;
    result
        .critical()
        .ok_or_else(|| ScreenFailure::NoCrossing(result.curve_ranges(), result.warnings()))
}
