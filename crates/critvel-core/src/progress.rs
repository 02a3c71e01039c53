//! Progress and cancellation of the long methods: a [`Watch`] is what a method reports to and
//! asks of its caller. The method calls [`Watch::start`] with the size of a stage,
//! [`Watch::advance`] as its independent units of work end (a speed, a site, a profile, a
//! block of time steps), and looks at [`Watch::stop_requested`] before it starts the next
//! unit; when a stop is asked for it returns [`Stopped`] (inside its own error type) instead
//! of a result. A front end implements the trait: the command line draws a bar and reads
//! Ctrl-C, the Python package reports to the notebook and reads `KeyboardInterrupt`. The
//! methods keep no global or thread-local state for it, and a method called with
//! [`Unwatched`] runs to its end silently.

/// What a long method reports to and asks of its caller; every method may be called from any
/// thread of the pool, so a watch is `Sync`.
pub trait Watch: Sync {
    /// A stage of `total` units labelled `label` ("daf", "screening sites", ...) starts.
    fn start(&self, label: &str, total: u64) {
        let _ = (label, total);
    }

    /// `units` more units of the current stage are done.
    fn advance(&self, units: u64) {
        let _ = units;
    }

    /// The current stage has ended (a bar may be cleared).
    fn finish(&self) {}

    /// Something the caller should know about the run that does not stop it (a sentence).
    fn warn(&self, message: &str) {
        let _ = message;
    }

    /// Whether the caller asks the method to stop at its next unit boundary.
    fn stop_requested(&self) -> bool {
        false
    }
}

/// The watch of a caller that wants neither progress nor cancellation.
#[derive(Debug, Clone, Copy, Default)]
pub struct Unwatched;

impl Watch for Unwatched {}

/// A method stopped before its end because its caller asked for it ([`Watch::stop_requested`]);
/// no result is returned.
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
#[error("stopped on request before the end")]
pub struct Stopped;

impl Stopped {
    /// `Err(Stopped)` when `watch` asks for a stop: the check a method makes between units.
    pub fn check(watch: &dyn Watch) -> Result<(), Stopped> {
        if watch.stop_requested() {
            Err(Stopped)
        } else {
            Ok(())
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    struct Asking;
    impl Watch for Asking {
        fn stop_requested(&self) -> bool {
            true
        }
    }

    #[test]
    fn the_check_stops_only_when_asked() {
        assert_eq!(Stopped::check(&Unwatched), Ok(()));
        assert_eq!(Stopped::check(&Asking), Err(Stopped));
    }
}
