//! The command line's [`Watch`]: a progress bar on stderr, only when stderr is a terminal
//! (never in pipes, files or CI logs) and only once a stage has lasted a second (short runs
//! stay quiet), and the stop request of Ctrl-C or SIGTERM ([`crate::interrupt`]), which the
//! methods read at their next unit boundary. Warnings go to stderr as `warning: ...`. A module
//! of the binary: the library and the Python package link no `indicatif`.

use std::io::IsTerminal;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex, Once};
use std::time::{Duration, Instant};

use critvel_core::progress::Watch;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

use critvel_app::output::eprint_line;

/// Stages shorter than this show no bar.
const QUIET: Duration = Duration::from_secs(1);

/// A stage's bar, hidden until the stage has lasted [`QUIET`].
struct Bar {
    bar: ProgressBar,
    start: Instant,
    shown: Once,
}

/// The watch of a run on the command line.
pub struct Terminal {
    /// Whether bars are drawn (stderr is a terminal).
    draw: bool,
    /// The current stage's bar.
    bar: Mutex<Option<Arc<Bar>>>,
    /// Set by Ctrl-C or SIGTERM, when the handler is installed.
    stop: Option<Arc<AtomicBool>>,
}

impl Terminal {
    /// Bars where stderr is a terminal; stops asked for through `stop` when given (the flag
    /// of [`crate::interrupt::install`]).
    pub fn new(stop: Option<Arc<AtomicBool>>) -> Self {
        Self {
            draw: std::io::stderr().is_terminal(),
            bar: Mutex::new(None),
            stop,
        }
    }

    fn current(&self) -> Option<Arc<Bar>> {
        self.bar.lock().ok().and_then(|b| b.clone())
    }
}

impl Watch for Terminal {
    fn start(&self, label: &str, total: u64) {
        if !self.draw {
            return;
        }
        let bar = ProgressBar::with_draw_target(Some(total), ProgressDrawTarget::hidden());
        if let Ok(style) = ProgressStyle::with_template(
            "{prefix} [{bar:40}] {pos}/{len} {elapsed_precise} (eta {eta})",
        ) {
            bar.set_style(style.progress_chars("=> "));
        }
        bar.set_prefix(label.to_string());
        let bar = Arc::new(Bar {
            bar,
            start: Instant::now(),
            shown: Once::new(),
        });
        if let Ok(mut current) = self.bar.lock() {
            if let Some(previous) = current.replace(bar) {
                previous.bar.finish_and_clear();
            }
        }
    }

    fn advance(&self, units: u64) {
        if let Some(b) = self.current() {
            if b.start.elapsed() >= QUIET {
                b.shown
                    .call_once(|| b.bar.set_draw_target(ProgressDrawTarget::stderr()));
            }
            b.bar.inc(units);
        }
    }

    fn finish(&self) {
        if let Some(b) = self.bar.lock().ok().and_then(|mut b| b.take()) {
            b.bar.finish_and_clear();
        }
    }

    fn stop_requested(&self) -> bool {
        self.stop.as_ref().is_some_and(|s| s.load(Ordering::SeqCst))
    }

    /// `warning: message` on stderr, above the bar when one is drawn.
    fn warn(&self, message: &str) {
        let line = format!("warning: {message}");
        match self.current() {
            Some(b) => b.bar.suspend(|| eprint_line(&line)),
            None => eprint_line(&line),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_stop_is_asked_for_only_through_the_flag() {
        let flag = Arc::new(AtomicBool::new(false));
        let watch = Terminal::new(Some(flag.clone()));
        watch.start("run", 3);
        watch.advance(1);
        assert!(!watch.stop_requested());
        flag.store(true, Ordering::SeqCst);
        assert!(watch.stop_requested());
        watch.finish();
        assert!(!Terminal::new(None).stop_requested());
    }
}
