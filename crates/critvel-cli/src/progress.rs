//! Progress bars for long runs: on stderr, only when stderr is a terminal (never in pipes,
//! files or CI logs), and only once a run has lasted a second (short runs stay quiet).

use std::io::IsTerminal;
use std::sync::Once;
use std::time::{Duration, Instant};

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

/// Runs shorter than this show no bar.
const QUIET: Duration = Duration::from_secs(1);

/// A progress bar, or nothing when stderr is not a terminal.
pub struct Progress(Option<(ProgressBar, Instant, Once)>);

impl Progress {
    /// A bar of `total` steps labelled `label`.
    pub fn new(total: u64, label: &str) -> Self {
        if !std::io::stderr().is_terminal() {
            return Self(None);
        }
        let bar = ProgressBar::with_draw_target(Some(total), ProgressDrawTarget::hidden());
        if let Ok(style) = ProgressStyle::with_template(
            "{prefix} [{bar:40}] {pos}/{len} {elapsed_precise} (eta {eta})",
        ) {
            bar.set_style(style.progress_chars("=> "));
        }
        bar.set_prefix(label.to_string());
        Self(Some((bar, Instant::now(), Once::new())))
    }

    /// Advances by `n` steps (and shows the bar once the run has lasted [`QUIET`]).
    pub fn inc(&self, n: u64) {
        if let Some((b, start, shown)) = &self.0 {
            if start.elapsed() >= QUIET {
                shown.call_once(|| b.set_draw_target(ProgressDrawTarget::stderr()));
            }
            b.inc(n);
        }
    }

    /// Removes the bar.
    pub fn finish(&self) {
        if let Some((b, _, _)) = &self.0 {
            b.finish_and_clear();
        }
    }
}
