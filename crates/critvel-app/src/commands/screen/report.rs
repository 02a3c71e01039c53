//! Text report of `critvel screen` (stdout): counts per track, the smallest margins, the
//! failing rows (at most [`MAX_LISTED`]) and the files written.

use std::fmt::Write as _;
use std::path::Path;

use super::Screening;
use crate::commands::speed::kmh;
use critvel_case::screen::Screen;
use critvel_core::methods::screening::{Row, Status};

/// Failing rows listed in the report; the rest are in `screening.csv` and `summary.json`.
const MAX_LISTED: usize = 20;
/// Rows listed under "smallest margins".
const WORST: usize = 5;

fn cell(v: Option<f64>, width: usize, decimals: usize) -> String {
    v.map_or(format!("{:>width$}", "-"), |v| {
        format!("{v:>width$.decimals$}")
    })
}

fn row_line(s: &Screening<'_>, r: &Row) -> String {
    let site = &s.sites[r.site];
    format!(
        "    {:<12} {:<12} {} {} {} {}",
        site.id,
        s.case.tracks[r.track].name,
        cell(site.chainage, 10, 0),
        cell(r.critical.map(|c| c.speed), 9, 2),
        cell(r.permissible_speed, 9, 2),
        cell(r.margin, 8, 2),
    )
}

fn table_header() -> String {
    format!(
        "    {:<12} {:<12} {:>10} {:>9} {:>9} {:>8}",
        "site", "track", "chainage m", "crit m/s", "perm m/s", "margin"
    )
}

pub(super) fn report(setup: &Screen, s: &Screening<'_>, out: &Path, wall: f64) -> String {
    let mut o = String::new();
    let case = s.case;
    let f = &case.frequencies;
    let _ = writeln!(
        o,
        "critvel screen: dispersion method along a line (thesis ch. 4)  {}",
        case.raw.title.as_deref().unwrap_or("")
    );
    let _ = writeln!(
        o,
        "  {} sites from {} x {} track(s), fundamental mode, {}-{} Hz ({} frequencies)",
        s.sites.len(),
        setup.sites.display(),
        case.tracks.len(),
        f[0],
        f[f.len() - 1],
        f.len()
    );
    let _ = writeln!(
        o,
        "  line speed {:.2} m/s ({:.1} km/h); a site passes when it has a critical speed and the \
         line speed is at most 70 % of it\n",
        s.line_speed,
        kmh(s.line_speed)
    );
    let _ = writeln!(
        o,
        "    {:<12} {:>7} {:>7} {:>7}",
        "track", "passed", "failed", "errors"
    );
    for (t, track) in case.tracks.iter().enumerate() {
        let _ = writeln!(
            o,
            "    {:<12} {:>7} {:>7} {:>7}",
            track.name,
            s.count(Status::Passed, Some(t)),
            s.count(Status::Failed, Some(t)),
            s.count(Status::Error, Some(t))
        );
    }
    let worst = s.by_margin();
    if !worst.is_empty() {
        let _ = writeln!(
            o,
            "\n  smallest margins (permissible - line speed, m/s):\n{}",
            table_header()
        );
        for r in worst.iter().take(WORST) {
            let _ = writeln!(o, "{}", row_line(s, r));
        }
    }
    let failing: Vec<&Row> = s.failing().collect();
    if failing.is_empty() {
        let _ = writeln!(o, "\n  every site passes under every track");
    } else {
        let _ = writeln!(
            o,
            "\n  failing ({} of {} site x track rows{}):\n{}  reason",
            failing.len(),
            s.rows.len(),
            if failing.len() > MAX_LISTED {
                format!(", first {MAX_LISTED}")
            } else {
                String::new()
            },
            table_header()
        );
        for r in failing.iter().take(MAX_LISTED) {
            let _ = writeln!(
                o,
                "{}  {}",
                row_line(s, r),
                r.failure
                    .as_ref()
                    .map_or(String::new(), ToString::to_string)
            );
        }
        if failing.len() > MAX_LISTED {
            let _ = writeln!(
                o,
                "    ... {} more in screening.csv and summary.json",
                failing.len() - MAX_LISTED
            );
        }
    }
    let _ = writeln!(
        o,
        "\n  wrote {}/{{screening.csv, summary.json, screening.png, screening.svg}} in {wall:.2} s",
        out.display()
    );
    o
}
