//! `critvel fem`: the 3D finite-element model of the track and the ground under a passing
//! train (thesis ch. 6): builds the mesh from the case file, runs the passage with explicit
//! time integration and writes receivers.csv, envelope.csv, VTK snapshots ([`snapshots`], by a
//! writer thread beside the time loop), the receivers' spectra when asked ([`spectra`]),
//! the figures ([`figures`]) and summary.json ([`summary`]). Ctrl-C stops the time loop at a
//! step boundary and the outputs so far are written, marked partial, with a checkpoint
//! ([`checkpoint`]) that `--resume` continues from.

mod checkpoint;
mod figures;
mod snapshots;
mod soil;
mod spectra;
mod speeds;
mod summary;

use std::path::Path;
use std::time::Instant;

use anyhow::{bail, Context, Result};
use critvel_core::methods::fem::equivalent_linear::FemEquivalentLinearResult;
use critvel_core::methods::fem::passage::PassageResult;
use critvel_core::methods::fem::receivers::Probe;
use critvel_core::methods::fem::soil_record::SoilRecord;
use critvel_core::methods::fem::spec::{FemPass, FemRun};
use critvel_core::methods::fem::statics::{self, SelfWeight};
use critvel_core::methods::fem::track_model::TrackModel;

use crate::output::csv_file::CsvFile;
use crate::output::emit_summary;
use crate::output::finite::{first_non_finite, NumericalFailure};
use crate::output::out_dir::OutDir;
use crate::{Outcome, Report};
use checkpoint::{Control, Saved};
use critvel_case::fem::{fem_cases, FemCase};
use critvel_case::Case;
use critvel_core::methods::fem::spectra::ReceiverSpectra;
use critvel_core::progress::Watch;
use snapshots::Snapshots;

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

/// One passage of `run` (the case's, or a run of the equivalent-linear iteration): the model
/// built (restored from a checkpoint when `checkpoints` resumes one), the self-weight state
/// when asked, the snapshots written into `dir`, the soil recorded, checkpoints written unless
/// `checkpoints` is off;
/// `label` heads the progress bar. Ctrl-C stops it after the step in progress.
struct Extras {
    snaps: Snapshots,
    gravity: Option<SelfWeight>,
    setup: f64,
    stepping: f64,
    stepped: u64,
    /// Why the passage stopped before its end, when it did.
    partial: Option<String>,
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

#[allow(clippy::too_many_arguments)]
fn one_pass(
    fem: &FemCase,
    run: &FemRun,
    built: Option<(TrackModel, Vec<Probe>)>,
    dir: &Path,
    label: &str,
    checkpoints: Checkpoints,
    watch: &dyn Watch,
) -> Result<(FemPass, Extras)> {
    let start = Instant::now();
    let (mut model, probes) = match built {
        Some(built) => built,
        None => run.build()?,
    };
    let mut recorder = run.recorder(&model)?;
    let gravity = if run.gravity {
        Some(statics::self_weight(&model, 1e-8).context("the self-weight state")?)
    } else {
        None
    };
    let mut pass = run.passage_run(&model, &probes);
    let mut snaps = match checkpoints {
        Checkpoints::Off | Checkpoints::On => Snapshots::new(
            fem,
            &model,
            dir,
            gravity.as_ref().map(|s| s.displacement.as_slice()),
        )?,
        Checkpoints::Resume(saved) => {
            let mut snaps = Snapshots::resumed(fem, &model, dir)?;
            saved.restore(&mut model, &mut pass, &mut recorder, &mut snaps)?;
            snaps
        }
    };
    let setup = start.elapsed().as_secs_f64();
    let (first, total) = pass.steps();
    watch.start(label, total);
    watch.advance(first);
    let mut control = Control::new(fem, !matches!(checkpoints, Checkpoints::Off))?;
    let stepping = Instant::now();
    let mut partial = None;
    while !pass.is_done() {
        if let Err(e) = pass.step(&mut model) {
            watch.finish();
            // Typed (the message is its own): callers tell a numerical failure from bad input.
            return Err(anyhow::Error::new(e));
        }
        let step = pass.steps().0;
        snaps.after_step(&model, step);
        recorder.after_step(model.track.soil(), step);
        if step.is_multiple_of(16) {
            watch.advance(16);
        }
        if let Some(why) = control.stop(step, watch) {
            if control.enabled() {
                checkpoint::write(dir, fem, &model, &pass, &recorder, &mut snaps)?;
            }
            partial = Some(format!(
                "{why} at soil step {step} of {total}, t = {:.4} s of {:.4} s",
                model.track.soil().time().0,
                run.passage.duration
            ));
            break;
        }
        if control.checkpoint_due() {
            checkpoint::write(dir, fem, &model, &pass, &recorder, &mut snaps)?;
        }
    }
    watch.finish();
    let stepped = pass.steps().0 - first;
    // A complete run whose energy balance does not close is a numerical failure, not a result.
    let result = pass.finish_checked(&model).map_err(anyhow::Error::new)?;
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
            stepped,
            partial,
        },
    ))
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
            let (pass, extras) = one_pass(fem, &fem.run, built, dir, label, checkpoints, watch)?;
            (pass, extras, None)
        }
        Some(e) => {
            let most = e.settings.max_iterations;
            // The driver keeps the last run's model; its snapshots (written over the earlier
            // runs' files) and the rest are kept here. A run stopped by Ctrl-C ends the
            // iteration: its pass is kept apart and the outputs are those of that run.
            let mut kept: Option<Extras> = None;
            let mut stopped: Option<FemPass> = None;
            let from = match &from {
                Start::Iterated(outcome) => Some(*outcome),
                _ => None,
            };
            let iterated = fem
                .run
                .run_equivalent_linear(from, |run, n| -> Result<FemPass> {
                    // The earlier run's snapshot writer finishes before the next run starts.
                    drop(kept.take());
                    let label = format!("{label}, equivalent-linear run {n} (at most {most})");
                    let (pass, mut extras) =
                        one_pass(fem, run, None, dir, &label, Checkpoints::Off, watch)?;
                    extras.partial = extras
                        .partial
                        .map(|why| format!("equivalent-linear run {n}: {why}"));
                    let partial = extras.partial.is_some();
                    kept = Some(extras);
                    if partial {
                        stopped = Some(pass);
                        bail!("stopped");
                    }
                    Ok(pass)
                });
            match (iterated, stopped) {
                (Ok((pass, outcome)), _) => (pass, kept.expect("at least one run"), Some(outcome)),
                (Err(_), Some(pass)) => (pass, kept.expect("the stopped run"), None),
                (Err(e), None) => return Err(e),
            }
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
        stepped,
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
