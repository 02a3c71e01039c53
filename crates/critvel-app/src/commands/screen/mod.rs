//! `critvel screen`: the dispersion method (thesis ch. 4) for many sites along a line, each
//! under every track of the case, against the line speed and the permissible 70 % (§4.5).
//!
//! The case crate's `sites` reads the sites file, the core's
//! [`critvel_core::methods::screening`] runs the sites in parallel; [`summary`] builds
//! `summary.json`, [`report`] the text report and [`figure`] the plot along the line.

mod figure;
mod report;
mod summary;

use std::path::Path;
use std::time::Instant;

use anyhow::Result;

use crate::output::csv_file::{cell, CsvFile};
use crate::output::emit_summary;
use crate::output::out_dir::OutDir;
use crate::Report;
use critvel_case::screen::Screen;
use critvel_case::sites::{self, Site};
use critvel_case::Case;
use critvel_core::methods::screening::{screen, Row, Status};
use critvel_core::progress::Watch;

/// The screening of one case: its sites, line speed and rows.
pub struct Screening<'a> {
    /// The sites, in file order.
    pub sites: Vec<Site>,
    /// The case: tracks, frequency grid, title.
    pub case: &'a Case,
    /// Line speed, m/s.
    pub line_speed: f64,
    /// One row per site and track, site by site.
    pub rows: Vec<Row>,
}

impl Screening<'_> {
    /// Number of rows with `status`, over all tracks or for track `track` only.
    fn count(&self, status: Status, track: Option<usize>) -> usize {
        self.rows
            .iter()
            .filter(|r| r.status() == status && track.is_none_or(|t| r.track == t))
            .count()
    }

    /// Rows that do not pass, in file order.
    fn failing(&self) -> impl Iterator<Item = &Row> {
        self.rows.iter().filter(|r| r.status() != Status::Passed)
    }

    /// Rows with a margin, smallest margin first (ties in file order).
    fn by_margin(&self) -> Vec<&Row> {
        let mut rows: Vec<&Row> = self.rows.iter().filter(|r| r.margin.is_some()).collect();
        rows.sort_by(|a, b| a.margin.unwrap_or(0.0).total_cmp(&b.margin.unwrap_or(0.0)));
        rows
    }
}

/// Screens every site of the case's sites file, writes the outputs into `out` and returns the
/// report.
pub fn run(case_path: &Path, case: &Case, mut out: OutDir, watch: &dyn Watch) -> Result<Report> {
    let start = Instant::now();
    let setup = Screen::from_case(case, case_path)?;
    let sites = sites::read(&setup.sites)?;
    let soils: Vec<_> = sites.iter().map(Site::soil).collect();
    let tracks: Vec<_> = case.tracks.iter().map(|t| &t.track).collect();
    let rows = screen(
        &soils,
        &tracks,
        &case.frequencies,
        case.formulation,
        setup.line_speed,
        watch,
    )?;
    let screening = Screening {
        sites,
        case,
        line_speed: setup.line_speed,
        rows,
    };
    let wall = start.elapsed().as_secs_f64();

    let shown = out.shown().to_path_buf();
    let dir = out.create()?;
    screening_csv(&dir.join("screening.csv"), &screening)?;
    figure::plot(
        &screening,
        &dir.join("screening.png"),
        &dir.join("screening.svg"),
    )?;
    let summary = summary::summary(case_path, &setup, &screening, wall);
    emit_summary(out, &summary, || {
        report::report(&setup, &screening, &shown, wall)
    })
}

/// `screening.csv`: one row per site and track; speeds m/s, frequency Hz, chainage m; empty
/// cells where there is no value.
fn screening_csv(path: &Path, s: &Screening<'_>) -> Result<()> {
    let mut csv = CsvFile::create(
        path,
        [
            "site_id",
            "critical_speed",
            "critical_frequency",
            "permissible_speed",
            "pass",
            "track",
            "chainage_m",
            "margin_m_s",
            "reason",
        ],
    )?
    .text_columns(&["site_id", "pass", "track", "reason"]);
    for r in &s.rows {
        let site = &s.sites[r.site];
        csv.row([
            site.id.as_str(),
            &cell(r.critical.map(|c| c.speed)),
            &cell(r.critical.map(|c| c.frequency)),
            &cell(r.permissible_speed),
            if r.status() == Status::Passed {
                "true"
            } else {
                "false"
            },
            &s.case.tracks[r.track].name,
            &cell(site.chainage),
            &cell(r.margin),
            &r.failure
                .as_ref()
                .map_or(String::new(), ToString::to_string),
        ])?;
    }
    csv.finish()
}
