//! Progress of long runs: a bar on stderr, only when stderr is a terminal (never in pipes,
//! files or CI logs), and only once a run has lasted a second (short runs stay quiet); or,
//! inside [`observed`], reports to an [`Observer`] instead (the Python package shows them
//! in the notebook or terminal and stops a run on Ctrl-C).

use std::cell::RefCell;
use std::io::IsTerminal;
use std::sync::{Arc, Once};
use std::time::{Duration, Instant};

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

/// Runs shorter than this show no bar.
const QUIET: Duration = Duration::from_secs(1);

/// Receives the progress of the runs started inside [`observed`], from any thread the run
/// uses.
pub trait Observer: Send + Sync {
    /// A run of `total` steps labelled `label` starts.
    fn start(&self, label: &str, total: u64);
    /// `steps` more steps are done. A run stops early only by unwinding out of this call
    /// (`std::panic::resume_unwind`): the output folder is left as it was.
    fn advance(&self, steps: u64);
}

thread_local! {
    static OBSERVER: RefCell<Option<Arc<dyn Observer>>> = const { RefCell::new(None) };
}

/// Runs `f` with every [`Progress`] created on this thread reporting to `observer` (and no bar
/// drawn); the previous observer is back afterwards, also when `f` unwinds.
pub fn observed<R>(observer: Arc<dyn Observer>, f: impl FnOnce() -> R) -> R {
    struct Restore(Option<Arc<dyn Observer>>);
    impl Drop for Restore {
        fn drop(&mut self) {
            let previous = self.0.take();
            OBSERVER.with(|o| *o.borrow_mut() = previous);
        }
    }
    let _restore = Restore(OBSERVER.with(|o| o.borrow_mut().replace(observer)));
    f()
}

/// Where a [`Progress`] reports.
enum Sink {
    /// Nowhere: stderr is not a terminal.
    Hidden,
    /// A bar on stderr, shown once the run has lasted [`QUIET`].
    Bar(ProgressBar, Instant, Once),
    /// The observer of [`observed`].
    Observer(Arc<dyn Observer>),
}

/// A progress bar, an observer's report, or nothing when stderr is not a terminal.
pub struct Progress(Sink);

impl Progress {
    /// A bar of `total` steps labelled `label`.
    pub fn new(total: u64, label: &str) -> Self {
        if let Some(observer) = OBSERVER.with(|o| o.borrow().clone()) {
            observer.start(label, total);
            return Self(Sink::Observer(observer));
        }
        if !std::io::stderr().is_terminal() {
            return Self(Sink::Hidden);
        }
        let bar = ProgressBar::with_draw_target(Some(total), ProgressDrawTarget::hidden());
        if let Ok(style) = ProgressStyle::with_template(
            "{prefix} [{bar:40}] {pos}/{len} {elapsed_precise} (eta {eta})",
        ) {
            bar.set_style(style.progress_chars("=> "));
        }
        bar.set_prefix(label.to_string());
        Self(Sink::Bar(bar, Instant::now(), Once::new()))
    }

    /// Advances by `n` steps (and shows the bar once the run has lasted [`QUIET`]).
    pub fn inc(&self, n: u64) {
        match &self.0 {
            Sink::Hidden => {}
            Sink::Bar(b, start, shown) => {
                if start.elapsed() >= QUIET {
                    shown.call_once(|| b.set_draw_target(ProgressDrawTarget::stderr()));
                }
                b.inc(n);
            }
            Sink::Observer(o) => o.advance(n),
        }
    }

    /// Removes the bar.
    pub fn finish(&self) {
        if let Sink::Bar(b, _, _) = &self.0 {
            b.finish_and_clear();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::Mutex;

    #[derive(Default)]
    struct Record(Mutex<Vec<(String, u64)>>);

    impl Observer for Record {
        fn start(&self, label: &str, total: u64) {
            self.0.lock().unwrap().push((label.to_string(), total));
        }
        fn advance(&self, steps: u64) {
            self.0.lock().unwrap().push(("+".to_string(), steps));
        }
    }

    #[test]
    fn an_observer_sees_the_runs_of_its_thread_only_while_observing() {
        let record = Arc::new(Record::default());
        observed(record.clone(), || {
            let p = Progress::new(10, "run");
            // From another thread too: the sink travels with the progress.
            std::thread::scope(|s| {
                s.spawn(|| p.inc(3));
            });
            p.inc(7);
        });
        Progress::new(5, "after").inc(5);
        assert_eq!(
            *record.0.lock().unwrap(),
            [
                ("run".to_string(), 10),
                ("+".to_string(), 3),
                ("+".to_string(), 7)
            ]
        );
        // Restored when the run unwinds.
        let unwound = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
            observed(record.clone(), || std::panic::resume_unwind(Box::new(())))
        }));
        assert!(unwound.is_err());
        assert!(OBSERVER.with(|o| o.borrow().is_none()));
    }
}
