//! `critvel fem`: the 3D finite-element model of the track and the ground under a passing
//! train (thesis ch. 6): builds the mesh from the case file, runs the passage with explicit
//! time integration and writes receivers.csv, envelope.csv, VTK snapshots ([`snapshots`], by a
//! writer thread beside the time loop), the receivers' spectra when asked ([`spectra`]),
//! the figures ([`figures`]) and summary.json ([`summary`]). Ctrl-C stops the time loop at a
//! step boundary and the outputs so far are written, marked partial, with a checkpoint
//! ([`checkpoint`]) that `--resume` continues from.

mod checkpoint;
mod figures;
mod passes;
mod snapshots;
mod soil;
mod spectra;
mod speeds;
mod summary;

use std::path::Path;
use std::time::Instant;

use anyhow::{bail, Result};
use critvel_core::methods::fem::equivalent_linear::FemEquivalentLinearResult;
use critvel_core::methods::fem::passage::PassageResult;
use critvel_core::methods::fem::receivers::Probe;
use critvel_core::methods::fem::soil_record::SoilRecord;
use critvel_core::methods::fem::spec::FemPass;
use critvel_core::methods::fem::statics::SelfWeight;
use critvel_core::methods::fem::track_model::TrackModel;

use crate::output::csv_file::CsvFile;
use crate::output::emit_summary;
use crate::output::finite::{first_non_finite, NumericalFailure};
use crate::output::out_dir::OutDir;
use crate::{Outcome, Report};
use checkpoint::Saved;
use critvel_case::fem::{fem_cases, FemCase};
use critvel_case::Case;
use critvel_core::methods::fem::spectra::ReceiverSpectra;
use critvel_core::progress::Watch;
use passes::Extras;

pub(crate) use summary::peaks;

/// The `method` of a single-speed `critvel fem` summary.json (what `critvel compare` tells its
/// folders by).
pub const METHOD: &str = "3D finite elements, explicit (thesis ch. 6)";

/// The `method` of the top summary.json of a `critvel fem` run with `[fem] speeds`.
pub const SPEEDS_METHOD: &str =
    "3D finite elements, explicit (thesis ch. 6): a DAF curve over several speeds";

/// Everything a summary reports on.
pub(super) struct Run<'a> {
    pub fem: &'a FemCase,
    pub model: &'a TrackModel,
    pub result: &'a PassageResult,
    pub stats: &'a RunStats,
    pub gravity: &'a Option<SelfWeight>,
    pub soil: &'a SoilReport,
    /// The receivers' spectra, when asked for.
    pub spectra: Option<&'a ReceiverSpectra>,
    /// Why the run stopped before its end (Ctrl-C), when it did, and whether it wrote a
    /// checkpoint to resume from.
    pub partial: Option<&'a str>,
    pub resumable: bool,
}

/// What the run measured besides the passage itself.
pub(super) struct RunStats {
    /// Seconds: building the model, and the time loop alone (of the last run of the
    /// equivalent-linear iteration), and the whole command.
    pub setup: f64,
    pub stepping: f64,
    pub total: f64,
    /// Soil steps the time loop took in this process (a resumed run: those after the
    /// checkpoint), for the speed.
    pub stepped: u64,
    /// Peak resident memory of the process (bytes), where the OS reports it.
    pub peak_memory: Option<u64>,
}

/// The soil's records and the iteration, as the summary reports them.
pub(super) struct SoilReport {
    pub record: SoilRecord,
    pub depth: Vec<soil::DepthRow>,
    pub equivalent_linear: Option<(FemEquivalentLinearResult, Vec<soil::LayerIterationJson>)>,
}

/// What a speed's run starts from: the model already built from its description (a linear
/// soil), the iteration of the speed below it (`start = "previous_speed"`), or nothing.
pub(super) enum Start<'a> {
    Built(Box<(TrackModel, Vec<Probe>)>),
    Iterated(&'a FemEquivalentLinearResult),
    Fresh,
}

/// Whether a run writes checkpoints, and the one it continues from.
#[derive(Clone, Copy)]
enum Checkpoints<'a> {
    Off,
    On,
    Resume(&'a Saved),
}

/// Runs the 3D model on `case` (each of `speeds` in a subfolder of its own, with peaks.csv
/// and the figure at the top), from the checkpoint in `resume` when given, writes the outputs
/// into `out` and returns the report: [`Outcome::Interrupted`] when `watch` asked it to stop (the outputs so far written, marked
/// partial).
pub fn run(
    case_path: &Path,
    case: &Case,
    mut out: OutDir,
    resume: Option<&Path>,
    watch: &dyn Watch,
) -> Result<Report> {
    let start = Instant::now();
    let several = case.raw.fem.as_ref().is_some_and(|f| f.speeds.is_some());
    let cases = fem_cases(case)?;
    // Only a single-speed run on a linear soil writes checkpoints and resumes.
    let resumable = !several && cases[0].run.equivalent_linear.is_none();
    let saved = match resume {
        None => None,
        Some(_) if !resumable => bail!(
            "--resume continues a single-speed run without [fem.equivalent_linear]; this case has {}: run it again from the start",
            if several { "[fem] speeds" } else { "[fem.equivalent_linear]" }
        ),
        Some(from) => Some(Saved::read(from, &cases[0])?),
    };
    // Check the models and their soil records before anything is written. The speeds of a
    // curve share one model description: one model is built, each speed's passage checked on
    // it; that model then serves the first passage (one speed) or the quasi-static line.
    let built = cases[0].run.build()?;
    cases[0].run.recorder(&built.0)?;
    for fem in &cases[1..] {
        if fem.run.spec == cases[0].run.spec {
            fem.run.check_passage(&built.0)?;
        } else {
            let (model, _) = fem.run.build()?;
            fem.run.recorder(&model)?;
        }
    }
    // Snapshots are written during the run: into the run's own folder, which replaces --out
    // only once everything is written.
    let shown = out.shown().to_path_buf();
    let dir = out.create()?;
    if !several {
        let fem = &cases[0];
        let checkpoints = match (&saved, resumable) {
            (_, false) => Checkpoints::Off,
            (None, true) => Checkpoints::On,
            (Some(saved), true) => Checkpoints::Resume(saved),
        };
        let one = run_speed(
            case_path,
            case,
            fem,
            Start::Built(Box::new(built)),
            &dir,
            &shown,
            "fem",
            start,
            checkpoints,
            watch,
        )?;
        let outcome = match one.partial {
            None => Outcome::Done,
            Some(_) => Outcome::Interrupted,
        };
        let report = emit_summary(out, &one.summary, || one.report)?;
        return Ok(report.with_outcome(outcome));
    }
    speeds::run(
        case_path, case, &cases, built, out, &dir, &shown, start, watch,
    )
}

/// One speed's run: its summary (checked finite) and text report, and its peaks.
pub(super) struct SpeedRun {
    pub summary: serde_json::Value,
    pub report: String,
    pub max_downward: f64,
    pub max_upward: f64,
    /// With the iteration: its outcome (a start for the next speed).
    pub outcome: Option<FemEquivalentLinearResult>,
    /// Why the run stopped before its end (Ctrl-C), when it did.
    pub partial: Option<String>,
}

/// Runs `fem` (one speed, the equivalent-linear iteration when asked, from `from`: another
/// speed's outcome, or small strain) writing every output but summary.json into `dir`, with
/// `checkpoints` (a linear soil only; the iteration's runs write none); `label` heads the
/// progress bars. Stopped by Ctrl-C, it writes the outputs so far.
#[allow(clippy::too_many_arguments)]
fn run_speed(
    case_path: &Path,
    case: &Case,
    fem: &FemCase,
    from: Start,
    dir: &Path,
    shown: &Path,
    label: &str,
    start: Instant,
    checkpoints: Checkpoints,
    watch: &dyn Watch,
) -> Result<SpeedRun> {
    let (last, extras, eql) = match fem.run.equivalent_linear {
        None => {
            let built = match from {
                Start::Built(built) => Some(*built),
                _ => None,
            };
            let (pass, extras) =
                passes::one_pass(fem, &fem.run, built, dir, label, checkpoints, watch)?;
            (pass, extras, None)
        }
        Some(e) => {
            let from = match &from {
                Start::Iterated(outcome) => Some(*outcome),
                _ => None,
            };
            let (pass, extras, outcome) = passes::iterate(fem, &e, from, dir, label, watch)?;
            (pass, extras, outcome)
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
        stepped,
        partial,
    } = extras;
    if partial.is_none() {
        // Nothing is left to resume.
        checkpoint::remove(dir)?;
    }
    receivers_csv(&dir.join("receivers.csv"), fem, &result)?;
    envelope_csv(&dir.join("envelope.csv"), &model, &result)?;
    figures::rail_history(fem, &result, dir)?;
    let spectra = spectra::of(fem, &model, &result)?;
    if let Some(s) = &spectra {
        spectra::write(s, fem, dir)?;
    }
    let soil_report = soil_outputs(dir, fem, &model, record, gravity.as_ref(), eql)?;
    snaps.finish(fem, &model)?;
    let stats = RunStats {
        setup,
        stepping,
        total: start.elapsed().as_secs_f64(),
        stepped,
        peak_memory: peak_memory(),
    };
    let run = Run {
        fem,
        model: &model,
        result: &result,
        stats: &stats,
        gravity: &gravity,
        soil: &soil_report,
        spectra: spectra.as_ref(),
        partial: partial.as_deref(),
        resumable: !matches!(checkpoints, Checkpoints::Off),
    };
    let summary = summary::summary(case_path, case, &run, &snaps);
    if let Some(at) = first_non_finite(&summary) {
        return Err(NumericalFailure(format!("summary.json: {at}")).into());
    }
    Ok(SpeedRun {
        summary: serde_json::to_value(&summary)?,
        report: summary::report(case_path, case, &run, shown),
        max_downward: result.max_downward,
        max_upward: result.max_upward,
        outcome: soil_report.equivalent_linear.map(|(o, _)| o),
        partial,
    })
}

/// The soil's outputs of a run into `dir` (stress points, strains along the track and with
/// depth, the soil volume, the iteration's table) and what the summary reports of them.
fn soil_outputs(
    dir: &Path,
    fem: &FemCase,
    model: &TrackModel,
    record: SoilRecord,
    gravity: Option<&SelfWeight>,
    eql: Option<FemEquivalentLinearResult>,
) -> Result<SoilReport> {
    let gravity_stress = gravity.map(|g| soil::gravity_stresses(&record, model, &g.displacement));
    soil::stress_points(dir, fem, &record, gravity_stress.as_deref())?;
    soil::strains_along(dir, fem, &record)?;
    let depth = soil::depth_profile(fem, model, &record);
    soil::strains_depth(dir, fem, &depth)?;
    soil::soil_volume(dir, model, &record, eql.as_ref())?;
    let equivalent_linear = match eql {
        None => None,
        Some(outcome) => {
            let rows = soil::iteration_rows(fem, &outcome);
            soil::equivalent_linear_csv(dir, &rows)?;
            Some((outcome, rows))
        }
    };
    Ok(SoilReport {
        record,
        depth,
        equivalent_linear,
    })
}

/// `receivers.csv`, wide format: the time (s), then one column `<name>_m` per receiver (its
/// vertical displacement, m, downward +) and, with `[fem.output] velocities`, one column
/// `<name>_m_s` per receiver after them (its vertical velocity, m/s, downward +); any name is
/// quoted as CSV needs. A velocity column ends in `_s`, a displacement column in `_m`, so
/// unique receiver names give unique columns.
fn receivers_csv(path: &Path, fem: &FemCase, r: &PassageResult) -> Result<()> {
    let names = || fem.run.receivers.iter().map(|(name, _)| name);
    let header = std::iter::once("time_s".to_string())
        .chain(names().map(|name| format!("{name}_m")))
        .chain(
            names()
                .take(r.velocities.len())
                .map(|name| format!("{name}_m_s")),
        );
    let mut csv = CsvFile::create(path, header)?;
    for (i, t) in r.times.iter().enumerate() {
        let row = std::iter::once(format!("{t:.6}")).chain(
            r.histories
                .iter()
                .chain(&r.velocities)
                .map(|h| format!("{:.6e}", h[i])),
        );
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
