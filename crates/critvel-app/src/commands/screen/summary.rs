//! `summary.json` of `critvel screen`: the line speed, the counts (overall and per track), the
//! failing rows, the wall time and the resolved input. Speeds m/s (and km/h where the key
//! says so), frequencies Hz, chainage m.

use std::path::Path;

use critvel_core::methods::dispersion::PERMISSIBLE_FRACTION;
use serde::Serialize;

use super::Screening;
use crate::commands::speed::kmh;
use crate::commands::speed::summary::TrackJson;
use crate::output::Provenance;
use critvel_case::screen::Screen;
use critvel_case::CaseFile;
use critvel_core::methods::screening::{Row, Status};

/// `summary.json` of `critvel screen`.
#[derive(Serialize)]
pub(super) struct ScreenSummary<'a> {
    /// What ran, on what, for how long.
    pub provenance: Provenance,
    /// The case file, as given on the command line.
    pub case_file: String,
    pub title: &'a Option<String>,
    /// The sites file, resolved against the case file's folder.
    pub sites_file: String,
    /// m/s and km/h.
    pub line_speed: f64,
    pub line_speed_kmh: f64,
    /// The permissible fraction of the critical speed (0.7).
    pub permissible_fraction: f64,
    pub pass_rule: &'static str,
    pub counts: Counts,
    /// Per track, in case order.
    pub tracks: Vec<TrackCounts<'a>>,
    /// The ten rows with the smallest margins, smallest first.
    pub smallest_margins: Vec<RowJson<'a>>,
    /// Every row that does not pass, in file order.
    pub failing: Vec<RowJson<'a>>,
    pub input: ScreenInput<'a>,
}

/// Sites, invalid sites, tracks, rows, and the rows that passed, failed or are errors.
#[derive(Serialize)]
pub(super) struct Counts {
    pub sites: usize,
    pub invalid_sites: usize,
    pub tracks: usize,
    pub rows: usize,
    pub passed: usize,
    pub failed: usize,
    pub errors: usize,
}

/// Counts and the lowest critical speed of one track.
#[derive(Serialize)]
pub(super) struct TrackCounts<'a> {
    pub name: &'a str,
    /// "ballasted", "slab" or "beam".
    pub kind: &'static str,
    pub passed: usize,
    pub failed: usize,
    pub errors: usize,
    /// Null when no site has a critical speed under the track.
    pub lowest_critical_speed: Option<Lowest<'a>>,
}

/// The site with the lowest critical speed (m/s) and its frequency (Hz).
#[derive(Serialize)]
pub(super) struct Lowest<'a> {
    pub site_id: &'a str,
    pub speed: f64,
    pub frequency: f64,
}

/// A row: the columns of `screening.csv` plus the status; null where there is no value.
#[derive(Serialize)]
pub(super) struct RowJson<'a> {
    pub site_id: &'a str,
    pub track: &'a str,
    /// m.
    pub chainage: Option<f64>,
    /// m/s, Hz, m/s.
    pub critical_speed: Option<f64>,
    pub critical_frequency: Option<f64>,
    pub permissible_speed: Option<f64>,
    /// Permissible minus line speed (m/s).
    pub margin: Option<f64>,
    /// "passed", "failed" or "error".
    pub status: &'static str,
    /// Why the row does not pass; null when it passes.
    pub reason: Option<String>,
}

/// A resolved track with its name.
#[derive(Serialize)]
pub(super) struct NamedTrackJson<'a> {
    pub name: &'a str,
    #[serde(flatten)]
    pub track: TrackJson<'a>,
}

/// The resolved input of `critvel screen`.
#[derive(Serialize)]
pub(super) struct ScreenInput<'a> {
    /// The case file as read.
    pub case: &'a CaseFile,
    pub sites_file: String,
    pub tracks_resolved: Vec<NamedTrackJson<'a>>,
    /// The frequency grid: points, lowest and highest (Hz).
    pub frequency_count: usize,
    pub frequency_min: Option<f64>,
    pub frequency_max: Option<f64>,
    /// Soil modes computed (1: the fundamental).
    pub soil_modes: usize,
    /// The secular function ("FastDelta" or "Compound").
    pub formulation: String,
}

fn status_label(s: Status) -> &'static str {
    match s {
        Status::Passed => "passed",
        Status::Failed => "failed",
        Status::Error => "error",
    }
}

fn row_json<'a>(s: &'a Screening<'_>, r: &'a Row) -> RowJson<'a> {
    let site = &s.sites[r.site];
    RowJson {
        site_id: &site.id,
        track: &s.case.tracks[r.track].name,
        chainage: site.chainage,
        critical_speed: r.critical.map(|c| c.speed),
        critical_frequency: r.critical.map(|c| c.frequency),
        permissible_speed: r.permissible_speed,
        margin: r.margin,
        status: status_label(r.status()),
        reason: r.failure.as_ref().map(ToString::to_string),
    }
}

/// Counts and extremes of track `t`.
fn track_counts<'a>(s: &'a Screening<'_>, t: usize) -> TrackCounts<'a> {
    let track = &s.case.tracks[t];
    let lowest = s
        .rows
        .iter()
        .filter(|r| r.track == t)
        .filter_map(|r| Some((r, r.critical?)))
        .min_by(|a, b| a.1.speed.total_cmp(&b.1.speed))
        .map(|(r, c)| Lowest {
            site_id: &s.sites[r.site].id,
            speed: c.speed,
            frequency: c.frequency,
        });
    TrackCounts {
        name: &track.name,
        kind: TrackJson::from(&track.track).kind,
        passed: s.count(Status::Passed, Some(t)),
        failed: s.count(Status::Failed, Some(t)),
        errors: s.count(Status::Error, Some(t)),
        lowest_critical_speed: lowest,
    }
}

pub(super) fn summary<'a>(
    case_path: &Path,
    setup: &Screen,
    s: &'a Screening<'a>,
    wall: f64,
) -> ScreenSummary<'a> {
    let case = s.case;
    ScreenSummary {
        provenance: Provenance::new("screen", wall),
        case_file: case_path.display().to_string(),
        title: &case.raw.title,
        sites_file: setup.sites.display().to_string(),
        line_speed: s.line_speed,
        line_speed_kmh: kmh(s.line_speed),
        permissible_fraction: PERMISSIBLE_FRACTION,
        pass_rule:
            "a critical speed is found and line_speed <= permissible_fraction x critical_speed",
        counts: Counts {
            sites: s.sites.len(),
            invalid_sites: s.sites.iter().filter(|x| x.soil.is_err()).count(),
            tracks: case.tracks.len(),
            rows: s.rows.len(),
            passed: s.count(Status::Passed, None),
            failed: s.count(Status::Failed, None),
            errors: s.count(Status::Error, None),
        },
        tracks: (0..case.tracks.len()).map(|t| track_counts(s, t)).collect(),
        smallest_margins: s
            .by_margin()
            .into_iter()
            .take(10)
            .map(|r| row_json(s, r))
            .collect(),
        failing: s.failing().map(|r| row_json(s, r)).collect(),
        input: ScreenInput {
            case: &case.raw,
            sites_file: setup.sites.display().to_string(),
            tracks_resolved: case
                .tracks
                .iter()
                .map(|t| NamedTrackJson {
                    name: &t.name,
                    track: (&t.track).into(),
                })
                .collect(),
            frequency_count: case.frequencies.len(),
            frequency_min: case.frequencies.first().copied(),
            frequency_max: case.frequencies.last().copied(),
            soil_modes: 1,
            formulation: format!("{:?}", case.formulation),
        },
    }
}
