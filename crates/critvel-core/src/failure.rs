//! What kind of failure an error of the core is, the one classification every front end maps
//! the same way: the command line to its exit codes (1 bad input, 4 numerical failure, 130
//! stopped), the Python package to its exceptions (`ValueError`, `NumericalError`,
//! `KeyboardInterrupt`).

use std::error::Error;

use crate::error::ParameterError;
use crate::methods::dispersion::DispersionError;
use crate::methods::fem::{Diverged, FemError};
use crate::methods::semi_analytical::SemiAnalyticalError;
use crate::methods::study::StudyError;
use crate::physics::soil::dispersion::ModeError;
use crate::progress::Stopped;

/// The kind of a failure.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Failure {
    /// The input breaks a rule: a key, its value and the rule (or a rule with no one number).
    Input,
    /// A method failed numerically on valid input: a mode search that did not converge, a
    /// response that is not finite, an unstable time integration, a static solution that did
    /// not converge.
    Numerical,
    /// The caller asked the method to stop ([`crate::progress::Watch::stop_requested`]).
    Stopped,
}

/// The kind of `error` when it is one of the core's error types; `None` for any other error
/// (a front end's own, an I/O error).
pub fn classify(error: &(dyn Error + 'static)) -> Option<Failure> {
    if error.is::<Stopped>() {
        return Some(Failure::Stopped);
    }
    if error.is::<Diverged>() || error.is::<ModeError>() {
        return Some(Failure::Numerical);
    }
    if error.is::<ParameterError>() {
        return Some(Failure::Input);
    }
    if let Some(e) = error.downcast_ref::<DispersionError>() {
        return Some(dispersion(e));
    }
    if let Some(e) = error.downcast_ref::<SemiAnalyticalError>() {
        return Some(match e {
            SemiAnalyticalError::NotFinite { .. } => Failure::Numerical,
            SemiAnalyticalError::Stopped(_) => Failure::Stopped,
            _ => Failure::Input,
        });
    }
    if let Some(e) = error.downcast_ref::<StudyError>() {
        return Some(match e {
            StudyError::Dispersion(d) => dispersion(d),
            _ => Failure::Input,
        });
    }
    if let Some(e) = error.downcast_ref::<FemError>() {
        return Some(match e {
            FemError::Diverged(_) | FemError::NotConverged { .. } => Failure::Numerical,
            _ => Failure::Input,
        });
    }
    None
}

fn dispersion(e: &DispersionError) -> Failure {
    match e {
        DispersionError::Mode(_) => Failure::Numerical,
        _ => Failure::Input,
    }
}

/// The kind of the first error of the core in a chain of causes (an `anyhow` chain, an error
/// and its sources), outermost first.
pub fn classify_chain<'a>(
    chain: impl IntoIterator<Item = &'a (dyn Error + 'static)>,
) -> Option<Failure> {
    chain.into_iter().find_map(classify)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_error_has_its_kind() {
        let p = ParameterError::new("density", -1.0, "must be > 0");
        assert_eq!(classify(&p), Some(Failure::Input));
        assert_eq!(classify(&Stopped), Some(Failure::Stopped));
        let stopped = SemiAnalyticalError::Stopped(Stopped);
        assert_eq!(classify(&stopped), Some(Failure::Stopped));
        let nan = SemiAnalyticalError::NotFinite { speed: 50.0 };
        assert_eq!(classify(&nan), Some(Failure::Numerical));
        let diverged = Diverged {
            time: 0.1,
            step: 10,
            deflection: 2.0,
            what: "the rail deflection reached 2 m".into(),
        };
        assert_eq!(classify(&diverged), Some(Failure::Numerical));
        assert_eq!(
            classify(&FemError::Diverged(diverged)),
            Some(Failure::Numerical)
        );
        let io = std::io::Error::other("disk full");
        assert_eq!(classify(&io), None);
        let chain: [&(dyn Error + 'static); 2] = [&io, &nan];
        assert_eq!(classify_chain(chain), Some(Failure::Numerical));
    }
}
