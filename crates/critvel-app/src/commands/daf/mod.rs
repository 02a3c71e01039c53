//! `critvel daf`: the semi-analytical moving-train model (thesis ch. 5): rail displacement
//! time histories, peaks and the DAF curve of a train over a list of speeds.
//!
//! [`run`] computes and writes histories.csv, peaks.csv, summary.json ([`summary`]) and the
//! figures ([`figures`]).

mod field;
mod figures;
mod summary;

use std::path::Path;
use std::time::Instant;

use anyhow::{Context, Result};
use critvel_core::analytical::winkler_critical_speed;
use critvel_core::methods::dispersion::{critical_speed, DispersionOptions};
use critvel_core::methods::semi_analytical::{DafCurve, LEAD};
use critvel_core::physics::foundation::Foundation;
use critvel_core::physics::soil::dispersion::ModeSearch;
use critvel_core::physics::track::Track;

use crate::output::csv_file::CsvFile;
use crate::output::emit_summary;
use crate::output::out_dir::OutDir;
use crate::Report;
use critvel_case::daf::{daf_case, DafCase};
use critvel_case::Case;
use critvel_core::progress::Watch;

/// The `method` of a `critvel daf` summary.json (what `critvel compare` tells its folders by).
pub const METHOD: &str = "semi-analytical (thesis ch. 5)";

/// The dispersion-method (ch. 4) critical speed and frequency of the same track and soil (for a
/// beam on a Winkler bed, the closed form), for comparison: `Ok(None)` when the curves do not
/// cross, `Err(reason)` when it does not apply.
pub(crate) type MethodOne = Result<Option<(f64, f64)>, String>;

/// Runs the semi-analytical method on `case` (its warnings to `watch`), writes the outputs into
/// `out` and returns the report.
pub fn run(case_path: &Path, case: &Case, mut out: OutDir, watch: &dyn Watch) -> Result<Report> {
    let start = Instant::now();
    let daf = daf_case(case)?;
    for w in &daf.warnings {
        watch.warn(w);
    }
    // Typed in the chain: a front end tells a numerical failure or a stop from bad input.
    let curve = daf.run.run(watch).context("daf")?;
    let method_one = method_one(case, &daf);
    let wall = start.elapsed().as_secs_f64();

    let shown = out.shown().to_path_buf();
    let dir = out.create()?;
    histories_csv(&dir.join("histories.csv"), &curve)?;
    peaks_csv(&dir.join("peaks.csv"), &curve)?;
    if !curve.equivalent_linear.is_empty() {
        equivalent_linear_csv(&dir.join("equivalent_linear.csv"), case, &curve)?;
    }
    if !curve.ground.is_empty() {
        ground_csv(&dir.join("ground_histories.csv"), &daf, &curve)?;
    }
    if let Some(f) = &curve.field {
        field::write(case, &daf, f, &dir)?;
    }
    figures::histories(&daf, &curve, &dir)?;
    figures::peaks(case, &daf, &curve, &method_one, &dir)?;
    let summary = summary::summary(case_path, case, &daf, &curve, &method_one, wall);
    emit_summary(out, &summary, || {
        summary::report(case, &daf, &curve, &method_one, &shown, wall)
    })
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

/// `equivalent_linear.csv`: per speed (m/s), run (1 = the first: on the small-strain soil, or
/// on the speed below's final proposals, `[daf.equivalent_linear] start`) and soil layer (1 =
/// top, the half-space last, with its name), the largest octahedral shear strain of that run
/// and the effective strain (-, eq. 6.19), the G/G_max and damping ratio the run used and those
/// its strain proposes, and the relative change of G/G_max.
fn equivalent_linear_csv(path: &Path, case: &Case, curve: &DafCurve) -> Result<()> {
    let mut csv = CsvFile::create(
        path,
        [
            "speed",
            "iteration",
            "layer",
            "name",
            "max_octahedral_strain",
            "effective_strain",
            "g_ratio_used",
            "damping_used",
            "g_ratio_proposed",
            "damping_proposed",
            "change",
        ],
    )?;
    let names = layer_names(case);
    for e in &curve.equivalent_linear {
        for (i, it) in e.result.iterations.iter().enumerate() {
            for (l, (state, layer)) in it.states.iter().zip(&it.layers).enumerate() {
                csv.row([
                    e.speed.to_string(),
                    (i + 1).to_string(),
                    (l + 1).to_string(),
                    names[l].clone(),
                    format!("{:.6e}", layer.max_strain),
                    format!("{:.6e}", layer.effective_strain),
                    format!("{:.5}", state.modulus_factor),
                    format!("{:.5}", state.damping),
                    format!("{:.5}", layer.g_ratio),
                    format!("{:.5}", layer.damping),
                    format!("{:.5}", layer.change),
                ])?;
            }
        }
    }
    csv.finish()
}

/// `ground_histories.csv`: per speed (m/s) and time (s), each receiver's displacement (m):
/// `<name>_x` along the track (direction of travel +), `<name>_y` across, `<name>_z`
/// downward +.
fn ground_csv(path: &Path, daf: &DafCase, curve: &DafCurve) -> Result<()> {
    let mut header = vec!["speed".to_string(), "time".to_string()];
    for n in &daf.receiver_names {
        header.extend(["x", "y", "z"].map(|c| format!("{n}_{c}")));
    }
    let mut csv = CsvFile::create(path, header)?;
    for g in &curve.ground {
        let speed = g.speed.to_string();
        for (m, xi) in g.xi.iter().enumerate() {
            let t = (LEAD - xi) / g.speed;
            let mut row = vec![speed.clone(), format!("{t:.6}")];
            for p in &g.points {
                row.extend(p.displacement.iter().map(|u| format!("{:.6e}", u[m])));
            }
            csv.row(row)?;
        }
    }
    csv.finish()
}

/// The soil layers' names (`soil.layers[i].name`, else "layer i", the last "half-space").
pub(crate) fn layer_names(case: &Case) -> Vec<String> {
    let layers = case
        .raw
        .soil
        .as_ref()
        .map(|s| s.layers.as_slice())
        .unwrap_or_default();
    layers
        .iter()
        .enumerate()
        .map(|(i, l)| match &l.name {
            Some(n) => n.clone(),
            None if i + 1 == layers.len() => "half-space".to_string(),
            None => format!("layer {}", i + 1),
        })
        .collect()
}
