//! `critvel speed`: critical speed by the dispersion method (thesis ch. 4).
//!
//! [`run`] computes; [`summary`] builds `summary.json`, [`report`] the text report and
//! [`figure`] the dispersion plot.

mod figure;
mod report;
pub mod summary;

use std::path::Path;
use std::time::Instant;

use anyhow::Result;
use critvel_core::methods::dispersion::{critical_speed, DispersionOptions, DispersionResult};
use critvel_core::physics::soil::dispersion::ModeSearch;
use critvel_core::physics::track::Track;

use crate::output::csv_file::{cell, CsvFile};
use crate::output::emit_summary;
use crate::output::out_dir::OutDir;
use crate::{Outcome, Report};
use critvel_case::Case;

/// Runs the dispersion method on `case`, writes the outputs into `out` and returns the report
/// ([`Outcome::NoCrossing`] when the curves do not cross).
pub fn run(case_path: &Path, case: &Case, mut out: OutDir) -> Result<Report> {
    let start = Instant::now();
    let options = DispersionOptions {
        search: ModeSearch {
            modes: case.modes,
            ..Default::default()
        },
        formulation: case.formulation,
    };
    let profile = case.require_profile("speed")?;
    let track = &case.require_single_track("speed")?.track;
    let result = critical_speed(profile, track, &case.frequencies, &options)?;
    let wall = start.elapsed().as_secs_f64();

    let shown = out.shown().to_path_buf();
    let dir = out.create()?;
    dispersion_csv(&dir.join("dispersion.csv"), &result, track)?;
    figure::plot(
        case,
        track,
        &result,
        &dir.join("dispersion.png"),
        &dir.join("dispersion.svg"),
    )?;
    let summary = summary::summary(case_path, case, profile, track, &result, wall);
    let report = emit_summary(out, &summary, || {
        report::report(case, &result, &summary, &shown)
    })?;
    Ok(report.with_outcome(if result.critical().is_some() {
        Outcome::Done
    } else {
        Outcome::NoCrossing
    }))
}

/// `dispersion.csv`: per grid frequency (Hz), the track's phase velocity (m/s), each soil
/// mode's, and the second track branch's when the track has one; empty where a curve has no
/// value.
fn dispersion_csv(path: &Path, r: &DispersionResult, track: &Track) -> Result<()> {
    let mut header = vec![
        "frequency_hz".to_string(),
        "track_phase_velocity".to_string(),
    ];
    header.extend((0..r.soil.len()).map(|m| format!("soil_mode_{m}")));
    let second_branch = track.branch_count() > 1;
    if second_branch {
        header.push("track_phase_velocity_branch_1".to_string());
    }
    let mut csv = CsvFile::create(path, &header)?;
    for (i, &f) in r.frequencies.iter().enumerate() {
        let mut row = vec![cell(Some(f)), cell(r.track[i][0])];
        row.extend(r.soil.iter().map(|mode| cell(mode[i])));
        if second_branch {
            row.push(cell(r.track[i][1]));
        }
        csv.row(&row)?;
    }
    csv.finish()
}

/// Speed in km/h from m/s.
pub(crate) fn kmh(v: f64) -> f64 {
    v * 3.6
}
