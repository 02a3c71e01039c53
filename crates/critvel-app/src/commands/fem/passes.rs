//! The passages of one speed: a single passage with its snapshots, self-weight state, soil
//! records and checkpoints ([`one_pass`]), and the equivalent-linear iteration's passages
//! ([`iterate`]), each stopped by the watch at a step boundary.

use std::path::Path;
use std::time::Instant;

use anyhow::{bail, Context, Result};
use critvel_case::fem::FemCase;
use critvel_core::methods::fem::equivalent_linear::{
    FemEquivalentLinear, FemEquivalentLinearResult,
};
use critvel_core::methods::fem::receivers::Probe;
use critvel_core::methods::fem::spec::{FemPass, FemRun};
use critvel_core::methods::fem::statics::{self, SelfWeight};
use critvel_core::methods::fem::track_model::TrackModel;
use critvel_core::progress::Watch;

use super::checkpoint::{self, Control};
use super::snapshots::Snapshots;
use super::Checkpoints;

/// One passage of `run` (the case's, or a run of the equivalent-linear iteration): the model
/// built (restored from a checkpoint when `checkpoints` resumes one), the self-weight state
/// when asked, the snapshots written into `dir`, the soil recorded, checkpoints written unless
/// `checkpoints` is off;
/// `label` heads the progress bar. Ctrl-C stops it after the step in progress.
pub(super) struct Extras {
    pub snaps: Snapshots,
    pub gravity: Option<SelfWeight>,
    pub setup: f64,
    pub stepping: f64,
    pub stepped: u64,
    /// Why the passage stopped before its end, when it did.
    pub partial: Option<String>,
}

#[allow(clippy::too_many_arguments)]
pub(super) fn one_pass(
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

/// The equivalent-linear iteration of `fem` (`e`, from `from`: another speed's outcome, or
/// small strain), each run a passage into `dir` (its snapshots written over the earlier runs'
/// files); the last run, its extras and the iteration's outcome. A run stopped by the watch
/// ends the iteration: its pass is kept and the outputs are those of that run (no outcome).
pub(super) fn iterate(
    fem: &FemCase,
    e: &FemEquivalentLinear,
    from: Option<&FemEquivalentLinearResult>,
    dir: &Path,
    label: &str,
    watch: &dyn Watch,
) -> Result<(FemPass, Extras, Option<FemEquivalentLinearResult>)> {
    let most = e.settings.max_iterations;
    // The driver keeps the last run's model; its snapshots and the rest are kept here.
    let mut kept: Option<Extras> = None;
    let mut stopped: Option<FemPass> = None;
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
        (Ok((pass, outcome)), _) => Ok((pass, kept.expect("at least one run"), Some(outcome))),
        (Err(_), Some(pass)) => Ok((pass, kept.expect("the stopped run"), None)),
        (Err(e), None) => Err(e),
    }
}
