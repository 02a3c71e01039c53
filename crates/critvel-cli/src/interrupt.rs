//! Ctrl-C (SIGINT) and SIGTERM during `critvel fem`: the first one asks the run to stop at
//! the next step boundary and write what it has computed, marked as partial, with a
//! checkpoint to continue from (`critvel fem CASE --resume DIR`); a second one ends the process
//! at once with the same exit code, leaving `<out>.partial-<pid>` behind.
//!
//! The binary installs the handler ([`install`]) for `fem` only: the other subcommands have no
//! step boundary to stop at and keep the default behaviour (they end at once). The request
//! reaches the run through the flag [`install`] returns, which the binary hands to its
//! [`crate::terminal::Terminal`] watch; a library caller brings its own watch. A module of the
//! binary: the library and the Python package link no `ctrlc`.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

use critvel_app::output::eprint_line;

/// The exit code of a run stopped by Ctrl-C or SIGTERM: 128 + 2 (SIGINT), what a shell
/// reports for a process that SIGINT ended, so that scripts see an interruption whichever way
/// it ended (the handler cannot tell SIGINT from SIGTERM, and either means "the user stopped
/// it").
pub const EXIT_CODE: u8 = 130;

/// Installs the SIGINT/SIGTERM handler: the first signal sets the returned flag, the second
/// exits.
pub fn install() -> Result<Arc<AtomicBool>, ctrlc::Error> {
    let requested = Arc::new(AtomicBool::new(false));
    let flag = requested.clone();
    ctrlc::set_handler(move || {
        if flag.swap(true, Ordering::SeqCst) {
            eprint_line("critvel: interrupted again: stopping now, without outputs");
            std::process::exit(EXIT_CODE.into());
        }
        eprint_line(
            "critvel: interrupted: stopping at the next step and writing the outputs so far (interrupt again to stop at once)",
        );
    })?;
    Ok(requested)
}
