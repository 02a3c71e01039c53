//! `summary.json` of `critvel screen`: the line speed, the counts (overall and per track), the
//! failing rows, the wall time and the resolved input. Speeds m/s (and km/h where the key
//! says so), frequencies Hz, chainage m.

use std::path::Path;

use critvel_core::methods::dispersion::PERMISSIBLE_FRACTION;
use serde_json::{json, Value};

use super::compute::{Row, Status};
use super::Screening;
use crate::case::screen::Screen;
use crate::commands::speed::kmh;
use crate::commands::speed::summary::track_json;
use crate::output::json_number;

fn number(v: Option<f64>) -> Value {
    v.map_or(Value::Null, json_number)
}

fn status_label(s: Status) -> &'static str {
    match s {
        Status::Passed => "passed",
        Status::Failed => "failed",
        Status::Error => "error",
    }
}

/// A row as JSON (the columns of `screening.csv` plus the status).
fn row_json(s: &Screening<'_>, r: &Row) -> Value {
    let site = &s.sites[r.site];
    json!({
        "site_id": site.id,
        "track": s.case.tracks[r.track].name,
        "chainage": number(site.chainage),
        "critical_speed": number(r.critical.map(|c| c.speed)),
        "critical_frequency": number(r.critical.map(|c| c.frequency)),
        "permissible_speed": number(r.permissible_speed),
        "margin": number(r.margin),
        "status": status_label(r.status),
        "reason": r.reason,
    })
}

/// Counts and extremes of one track.
fn track_summary(s: &Screening<'_>, t: usize) -> Value {
    let track = &s.case.tracks[t];
    let rows = || s.rows.iter().filter(move |r| r.track == t);
    let lowest = rows()
        .filter_map(|r| Some((r, r.critical?)))
        .min_by(|a, b| a.1.speed.total_cmp(&b.1.speed))
        .map(|(r, c)| {
            json!({
                "site_id": s.sites[r.site].id,
                "speed": json_number(c.speed),
                "frequency": json_number(c.frequency),
            })
        });
    json!({
        "name": track.name,
        "kind": track_json(&track.track)["kind"],
        "passed": s.count(Status::Passed, Some(t)),
        "failed": s.count(Status::Failed, Some(t)),
        "errors": s.count(Status::Error, Some(t)),
        "lowest_critical_speed": lowest,
    })
}

pub(super) fn summary(case_path: &Path, setup: &Screen, s: &Screening<'_>, wall: f64) -> Value {
    let case = s.case;
    let tracks_resolved: Vec<Value> = case
        .tracks
        .iter()
        .map(|t| {
            let mut v = track_json(&t.track);
            v["name"] = json!(t.name);
            v
        })
        .collect();
    json!({
        "tool": {"name": "critvel", "version": env!("CARGO_PKG_VERSION"), "command": "screen"},
        "case_file": case_path.display().to_string(),
        "title": case.raw.title,
        "sites_file": setup.sites.display().to_string(),
        "line_speed": json_number(s.line_speed),
        "line_speed_kmh": json_number(kmh(s.line_speed)),
        "permissible_fraction": PERMISSIBLE_FRACTION,
        "pass_rule": "a critical speed is found and line_speed <= permissible_fraction x critical_speed",
        "counts": {
            "sites": s.sites.len(),
            "invalid_sites": s.sites.iter().filter(|x| x.soil.is_err()).count(),
            "tracks": case.tracks.len(),
            "rows": s.rows.len(),
            "passed": s.count(Status::Passed, None),
            "failed": s.count(Status::Failed, None),
            "errors": s.count(Status::Error, None),
        },
        "tracks": (0..case.tracks.len()).map(|t| track_summary(s, t)).collect::<Vec<_>>(),
        "smallest_margins": s.by_margin().into_iter().take(10).map(|r| row_json(s, r)).collect::<Vec<_>>(),
        "failing": s.failing().map(|r| row_json(s, r)).collect::<Vec<_>>(),
        "wall_time_s": wall,
        "input": {
            "case": case.raw,
            "sites_file": setup.sites.display().to_string(),
            "tracks_resolved": tracks_resolved,
            "frequency_count": case.frequencies.len(),
            "frequency_min": case.frequencies.first(),
            "frequency_max": case.frequencies.last(),
            "soil_modes": 1,
            "formulation": format!("{:?}", case.formulation),
        },
    })
}
