//! `critvel daf`: the semi-analytical moving-train model (thesis ch. 5): rail displacement
//! time histories, peaks and the DAF curve of a train over a list of speeds.
//!
//! [`run`] computes and writes histories.csv, peaks.csv, summary.json ([`summary`]) and the
//! figures ([`figures`]).

mod figures;
mod summary;

use std::path::Path;
use std::time::Instant;

use anyhow::Result;
use critvel_core::analytical::winkler_critical_speed;
use critvel_core::methods::dispersion::{critical_speed, DispersionOptions};
use critvel_core::methods::semi_analytical::DafCurve;
use critvel_core::physics::foundation::Foundation;
use critvel_core::physics::soil::dispersion::ModeSearch;
use critvel_core::physics::track::Track;

use crate::case::daf::{daf_case, DafCase};
use crate::case::Case;
use crate::output::csv_file::CsvFile;
use crate::output::out_dir::OutDir;
use crate::output::{emit_summary, eprint_line};
use crate::progress::Progress;

/// The dispersion-method (ch. 4) critical speed and frequency of the same track and soil (for a
/// beam on a Winkler bed, the closed form), for comparison: `Ok(None)` when the curves do not
/// cross, `Err(reason)` when it does not apply.
pub(crate) type MethodOne = Result<Option<(f64, f64)>, String>;

/// Runs the semi-analytical method on `case`, writes the outputs into `out`, prints the report
/// (or the JSON summary when `json` is set).
pub fn run(case_path: &Path, case: &Case, mut out: OutDir, json: bool) -> Result<()> {
    let start = Instant::now();
    let daf = daf_case(case)?;
    for w in &daf.warnings {
        eprint_line(&format!("warning: {w}"));
    }
    let progress = Progress::new(daf.run.cases.len() as u64, "daf");
    let curve = daf
        .run
        .run(&|| progress.inc(1))
        .map_err(|e| anyhow::anyhow!("daf: {e}"))?;
    progress.finish();
    let method_one = method_one(case, &daf);
    let wall = start.elapsed().as_secs_f64();

    let shown = out.shown().to_path_buf();
    let dir = out.create()?;
    histories_csv(&dir.join("histories.csv"), &curve)?;
    peaks_csv(&dir.join("peaks.csv"), &curve)?;
    figures::histories(&daf, &curve, &dir)?;
    figures::peaks(case, &daf, &curve, &method_one, &dir)?;
    let summary = summary::summary(case_path, case, &daf, &curve, &method_one, wall);
    emit_summary(out, &summary, json, || {
        summary::report(case, &daf, &curve, &method_one, &shown, wall)
    })?;
    Ok(())
}

fn method_one(case: &Case, daf: &DafCase) -> MethodOne {
    let Some(profile) = daf.profile() else {
        // A beam on a Winkler bed has the closed-form critical speed sqrt(2 sqrt(k EI) / m).
        return match (&daf.track.track, &daf.run.reference) {
            (Track::Beam(b), Foundation::Winkler(w)) => {
                let k = w.stiffness + b.foundation_stiffness;
                let c = winkler_critical_speed(k, b.rail_bending_stiffness, b.rail_mass);
                // The phase velocity is least at k1 = (k / EI)^(1/4): f = c k1 / (2 pi).
                let k1 = (k / b.rail_bending_stiffness).powf(0.25);
                Ok(Some((c, c * k1 / (2.0 * std::f64::consts::PI))))
            }
            _ => Err(
                "a Winkler bed has no Rayleigh waves; the closed form covers a bare beam only"
                    .to_string(),
            ),
        };
    };
    let options = DispersionOptions {
        search: ModeSearch {
            modes: case.modes,
            ..Default::default()
        },
        formulation: case.formulation,
    };
    critical_speed(profile, &daf.track.track, &case.frequencies, &options)
        .map(|r| r.critical().map(|c| (c.speed, c.frequency)))
        .map_err(|e| e.to_string())
}

/// `histories.csv`, long format: one row per speed (m/s, as given) and time step (s, 6
/// decimals), the rail's displacement (m, downward +, 6 significant digits).
fn histories_csv(path: &Path, curve: &DafCurve) -> Result<()> {
    let mut csv = CsvFile::create(path, ["speed", "time", "displacement"])?;
    for r in &curve.speeds {
        let speed = r.speed.to_string();
        for (t, u) in r.time().iter().zip(&r.displacement) {
            csv.row([speed.clone(), format!("{t:.6}"), format!("{u:.6e}")])?;
        }
    }
    csv.finish()
}

/// `peaks.csv`: per speed (m/s), the largest deflection and rise of the rail (m) and the DAF.
fn peaks_csv(path: &Path, curve: &DafCurve) -> Result<()> {
    let mut csv = CsvFile::create(path, ["speed", "max_downward", "max_upward", "daf"])?;
    for (r, daf) in curve.speeds.iter().zip(curve.daf()) {
        csv.row([
            r.speed.to_string(),
            format!("{:.6e}", r.max_downward),
            format!("{:.6e}", r.max_upward),
            format!("{daf:.5}"),
        ])?;
    }
    csv.finish()
}
