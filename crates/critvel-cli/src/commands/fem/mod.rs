//! `critvel fem`: the 3D finite-element model of the track and the ground under a passing
//! train (thesis ch. 6): builds the mesh from the case file, runs the passage with explicit
//! time integration and writes receivers.csv, envelope.csv, VTK snapshots ([`snapshots`], by a
//! writer thread beside the time loop),
//! the figures ([`figures`]) and summary.json ([`summary`]).

mod figures;
mod snapshots;
mod soil;
mod speeds;
mod summary;

use std::path::Path;
use std::time::Instant;

use anyhow::{anyhow, Result};
use critvel_core::methods::fem::equivalent_linear::FemEquivalentLinearResult;
use critvel_core::methods::fem::passage::{self, PassageResult};
use critvel_core::methods::fem::soil_record::SoilRecord;
use critvel_core::methods::fem::spec::{FemPass, FemRun};
use critvel_core::methods::fem::statics::{self, SelfWeight};
use critvel_core::methods::fem::track_model::TrackModel;

use crate::case::fem::{fem_cases, FemCase};
use crate::case::Case;
use crate::output::csv_file::CsvFile;
use crate::output::emit_summary;
use crate::output::finite::{first_non_finite, NumericalFailure};
use crate::output::out_dir::OutDir;
use crate::progress::Progress;
use snapshots::Snapshots;

/// Everything a summary reports on.
pub(super) struct Run<'a> {
    pub fem: &'a FemCase,
    pub model: &'a TrackModel,
    pub result: &'a PassageResult,
    pub stats: &'a RunStats,
    pub gravity: &'a Option<SelfWeight>,
    pub soil: &'a SoilReport,
}

/// What the run measured besides the passage itself.
pub(super) struct RunStats {
    /// Seconds: building the model, and the time loop alone (of the last run of the
    /// equivalent-linear iteration), and the whole command.
    pub setup: f64,
    pub stepping: f64,
    pub total: f64,
    /// Peak resident memory of the process (bytes), where the OS reports it.
    pub peak_memory: Option<u64>,
}

/// The soil's records and the iteration, as the summary reports them.
pub(super) struct SoilReport {
    pub record: SoilRecord,
    pub depth: Vec<soil::DepthRow>,
    pub equivalent_linear: Option<(FemEquivalentLinearResult, Vec<soil::LayerIterationJson>)>,
}

/// One passage of `run` (the case's, or a run of the equivalent-linear iteration): the model
/// built, the self-weight state when asked, the snapshots written into `dir`, the soil
/// recorded; `label` heads the progress bar.
struct Extras {
    snaps: Snapshots,
    gravity: Option<SelfWeight>,
    setup: f64,
    stepping: f64,
}

fn one_pass(fem: &FemCase, run: &FemRun, dir: &Path, label: &str) -> Result<(FemPass, Extras)> {
    let start = Instant::now();
    let (mut model, probes) = run.build()?;
    let mut recorder = run.recorder(&model)?;
    let gravity = if run.gravity {
        Some(
            statics::self_weight(&model, 1e-8)
                .map_err(|e| anyhow!("the self-weight state: {e}"))?,
        )
    } else {
        None
    };
    let mut snaps = Snapshots::new(
        fem,
        &model,
        dir,
        gravity.as_ref().map(|s| s.displacement.as_slice()),
    )?;
    let setup = start.elapsed().as_secs_f64();
    let dt = model.track.soil().time_step();
    let total = (run.passage.duration / dt).ceil() as u64;
    let progress = Progress::new(total, label);
    let stepping = Instant::now();
    let result = passage::run(
        &mut model,
        &run.passage,
        &probes,
        run.record_every,
        |m, step| {
            snaps.after_step(m, step);
            recorder.after_step(m.track.soil(), step);
            if step.is_multiple_of(16) {
                progress.inc(16);
            }
        },
    );
    progress.finish();
    // Typed (the message is its own): callers tell a numerical failure from bad input.
    let result = result.map_err(anyhow::Error::new)?;
    Ok((
        FemPass {
            model,
            result,
            record: recorder.finish(),
        },
        Extras {
            snaps,
            gravity,
            setup,
            stepping: stepping.elapsed().as_secs_f64(),
        },
    ))
}

/// Runs the 3D model on `case` (each of `speeds` in a subfolder of its own, with peaks.csv
/// and the figure at the top), writes the outputs into `out` and prints the report (or the
/// JSON summary when `json` is set).
pub fn run(case_path: &Path, case: &Case, mut out: OutDir, json: bool) -> Result<()> {
    let start = Instant::now();
    let several = case.raw.fem.as_ref().is_some_and(|f| f.speeds.is_some());
    let cases = fem_cases(case)?;
    // Check the models and their soil records before anything is written.
    for fem in &cases {
        let (model, _) = fem.run.build()?;
        fem.run.recorder(&model)?;
    }
    // Snapshots are written during the run: into the run's own folder, which replaces --out
    // only once everything is written.
    let shown = out.shown().to_path_buf();
    let dir = out.create()?;
    if !several {
        let one = run_speed(case_path, case, &cases[0], &dir, &shown, "fem", start)?;
        return emit_summary(out, &one.summary, json, || one.report);
    }
    speeds::run(case_path, case, &cases, out, &dir, &shown, json, start)
}

/// One speed's run: its summary (checked finite) and text report, and its peaks.
pub(super) struct SpeedRun {
    pub summary: serde_json::Value,
    pub report: String,
    pub max_downward: f64,
    pub max_upward: f64,
    /// With the iteration: whether it converged, and the runs it made.
    pub iterations: Option<(bool, usize)>,
}

/// Runs `fem` (one speed, the equivalent-linear iteration when asked) writing every output
/// but summary.json into `dir`; `label` heads the progress bars.
pub(super) fn run_speed(
    case_path: &Path,
    case: &Case,
    fem: &FemCase,
    dir: &Path,
    shown: &Path,
    label: &str,
    start: Instant,
) -> Result<SpeedRun> {
    let (last, extras, eql) = match fem.run.equivalent_linear {
        None => {
            let (pass, extras) = one_pass(fem, &fem.run, dir, label)?;
            (pass, extras, None)
        }
        Some(e) => {
            let most = e.settings.max_iterations;
            // The driver keeps the last run's model; its snapshots (written over the earlier
            // runs' files) and the rest are kept here.
            let mut kept: Option<Extras> = None;
            let (pass, outcome) = fem.run.run_equivalent_linear(|run, n| -> Result<FemPass> {
                // The earlier run's snapshot writer finishes before the next run starts.
                drop(kept.take());
                let label = format!("{label}, equivalent-linear run {n} (at most {most})");
                let (pass, extras) = one_pass(fem, run, dir, &label)?;
                kept = Some(extras);
                Ok(pass)
            })?;
            (pass, kept.expect("at least one run"), Some(outcome))
        }
    };
    let FemPass {
        model,
        result,
        record,
    } = last;
    let Extras {
        mut snaps,
        gravity,
        setup,
        stepping,
    } = extras;
    receivers_csv(&dir.join("receivers.csv"), fem, &result)?;
    envelope_csv(&dir.join("envelope.csv"), &model, &result)?;
    figures::rail_history(fem, &result, dir)?;
    let gravity_stress = gravity
        .as_ref()
        .map(|g| soil::gravity_stresses(&record, &model, &g.displacement));
    soil::stress_points(dir, fem, &record, gravity_stress.as_deref())?;
    soil::strains_along(dir, fem, &record)?;
    let depth = soil::depth_profile(fem, &model, &record);
    soil::strains_depth(dir, fem, &depth)?;
    soil::soil_volume(dir, &model, &record, eql.as_ref())?;
    let equivalent_linear = match eql {
        None => None,
        Some(outcome) => {
            let rows = soil::iteration_rows(fem, &outcome);
            soil::equivalent_linear_csv(dir, &rows)?;
            Some((outcome, rows))
        }
    };
    snaps.finish(fem, &model)?;
    let stats = RunStats {
        setup,
        stepping,
        total: start.elapsed().as_secs_f64(),
        peak_memory: peak_memory(),
    };
    let soil_report = SoilReport {
        record,
        depth,
        equivalent_linear,
    };
    let run = Run {
        fem,
        model: &model,
        result: &result,
        stats: &stats,
        gravity: &gravity,
        soil: &soil_report,
    };
    let summary = summary::summary(case_path, case, &run, &snaps);
    if let Some(at) = first_non_finite(&summary) {
        return Err(NumericalFailure(format!("summary.json: {at}")).into());
    }
    Ok(SpeedRun {
        summary: serde_json::to_value(&summary)?,
        report: summary::report(case, &run, shown),
        max_downward: result.max_downward,
        max_upward: result.max_upward,
        iterations: soil_report
            .equivalent_linear
            .as_ref()
            .map(|(o, _)| (o.result.converged, o.result.iterations.len())),
    })
}

/// `receivers.csv`, wide format: the time (s), then one column `<name>_m` per receiver (its
/// vertical displacement, m, downward +); any name is quoted as CSV needs.
fn receivers_csv(path: &Path, fem: &FemCase, r: &PassageResult) -> Result<()> {
    let header = std::iter::once("time_s".to_string()).chain(
        fem.run
            .receivers
            .iter()
            .map(|(name, _)| format!("{name}_m")),
    );
    let mut csv = CsvFile::create(path, header)?;
    for (i, t) in r.times.iter().enumerate() {
        let row = std::iter::once(format!("{t:.6}"))
            .chain(r.histories.iter().map(|h| format!("{:.6e}", h[i])));
        csv.row(row)?;
    }
    csv.finish()
}

/// `envelope.csv`: per rail node, its position x (m) and the rail's largest deflection and
/// rise there (m).
fn envelope_csv(path: &Path, model: &TrackModel, r: &PassageResult) -> Result<()> {
    let h = model.track.rail().element_length();
    let mut csv = CsvFile::create(path, ["x_m", "max_downward_m", "max_upward_m"])?;
    for (i, (down, up)) in r.envelope.iter().enumerate() {
        csv.row([
            format!("{:.4}", i as f64 * h),
            format!("{down:.6e}"),
            format!("{up:.6e}"),
        ])?;
    }
    csv.finish()
}

/// The peak resident memory (VmHWM of /proc/self/status, Linux), bytes.
fn peak_memory() -> Option<u64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kb: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb * 1024)
}
