//! critvel's application layer: a case file run through its subcommand ([`commands`]) into
//! its output folder ([`output`]), reporting progress to the caller's [`Watch`]. The `critvel`
//! binary (crate `critvel-cli`) parses its command line, brings a progress bar and the Ctrl-C
//! handler, and calls [`run`]; the Python package calls the same [`run`] for
//! `critvel.run(...)`, so a case file gives the same outputs from either, and neither front
//! end links the other's dependencies. `critvel compare`, which reads earlier runs' output
//! folders instead of a case file, is [`commands::compare::run`] (not a [`Subcommand`], which
//! are the commands of a case file).
//!
//! Exit codes are the binary's business; [`run`] returns an [`Outcome`] and typed errors in the
//! `anyhow` chain ([`output::finite::NumericalFailure`], [`output::StdoutClosed`], the core's
//! errors), which [`failure`] classifies.

pub mod commands;
pub mod cost;
pub mod output;

use std::path::{Path, PathBuf};

use critvel_core::failure::Failure;
use critvel_core::progress::Watch;
use output::out_dir::OutDir;

pub use critvel_case::Subcommand;

/// How a run that did not fail came out.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Outcome {
    /// Every output written.
    Done,
    /// `speed` only: the curves do not cross in the frequency range (outputs written; the
    /// binary exits with 3).
    NoCrossing,
    /// `fem` only: stopped before the end because the watch asked it to (the binary's Ctrl-C
    /// or SIGTERM); the outputs so far are written, marked as partial, with the checkpoint to
    /// resume from (the binary exits with 130).
    Interrupted,
}

/// What a run gives back: how it came out, its summary as summary.json holds it and its text
/// report. The binary prints the report, or the summary with `--json`; the Python package
/// returns the summary.
#[derive(Debug, Clone)]
pub struct Report {
    pub outcome: Outcome,
    pub summary: serde_json::Value,
    /// The text report.
    pub text: String,
}

impl Report {
    /// The summary as summary.json holds it (pretty JSON).
    pub fn json(&self) -> String {
        output::summary_text(&self.summary)
    }

    /// The same report with `outcome`.
    pub fn with_outcome(self, outcome: Outcome) -> Self {
        Self { outcome, ..self }
    }
}

/// The kind of a failed run's error: a number that is not finite reaching an output
/// ([`output::finite::NumericalFailure`]) or a numerical failure of the core is
/// [`Failure::Numerical`], a stop asked for through the watch [`Failure::Stopped`], anything
/// else (bad input, an I/O error) [`Failure::Input`].
pub fn failure(e: &anyhow::Error) -> Failure {
    if e.chain()
        .any(|c| c.is::<output::finite::NumericalFailure>())
    {
        return Failure::Numerical;
    }
    critvel_core::failure::classify_chain(e.chain()).unwrap_or(Failure::Input)
}

/// The output folder of a run of `case` when none is given: `out/<case file stem>/`.
pub fn default_out(case: &Path) -> PathBuf {
    let stem = case
        .file_stem()
        .map_or("case".into(), |s| s.to_string_lossy().into_owned());
    Path::new("out").join(stem)
}

/// How [`run`] runs a case beyond the case file.
#[derive(Debug, Clone, Default)]
pub struct Options {
    /// The output folder ([`default_out`] when `None`).
    pub out: Option<PathBuf>,
    /// `fem` only: the folder of an interrupted run whose checkpoint the run continues from.
    pub resume: Option<PathBuf>,
    /// What the run may cost ([`cost`]).
    pub budget: cost::Budget,
}

/// Runs `command` on the case file at `case_path`: reads and validates the case, checks the
/// output folder (`options.out`, [`default_out`] when `None`) and the run's estimated cost
/// before anything is computed, computes, writes every output into the folder (replacing it
/// as a whole) and returns the run's [`Report`].
/// The long methods report their progress to `watch` and stop when it asks them to: `fem`
/// with its outputs so far ([`Outcome::Interrupted`]), the others with the error
/// [`critvel_core::progress::Stopped`] and nothing written.
pub fn run(
    command: Subcommand,
    case_path: &Path,
    options: &Options,
    watch: &dyn Watch,
) -> anyhow::Result<Report> {
    let Options {
        out,
        resume,
        budget,
    } = options;
    let resume = resume.as_deref();
    if resume.is_some() && command != Subcommand::Fem {
        anyhow::bail!(
            "--resume continues an interrupted critvel fem run; {} has no checkpoints",
            command.name()
        );
    }
    let case = critvel_case::Case::load(case_path)?;
    let resumed: Vec<(&str, std::path::PathBuf)> = resume
        .map(|r| ("folder resumed from (--resume)", r.to_path_buf()))
        .into_iter()
        .collect();
    let out = OutDir::prepare_reading(
        &out.clone().unwrap_or_else(|| default_out(case_path)),
        &case.input_files(case_path),
        &resumed,
    )?;
    cost::check(command, &case, *budget)?;
    match command {
        Subcommand::Speed => commands::speed::run(case_path, &case, out),
        Subcommand::Screen => commands::screen::run(case_path, &case, out, watch),
        Subcommand::Study => commands::study::run(case_path, &case, out, watch),
        Subcommand::Daf => commands::daf::run(case_path, &case, out, watch),
        Subcommand::Fem => commands::fem::run(case_path, &case, out, resume, watch),
    }
}
