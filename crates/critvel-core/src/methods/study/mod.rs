//! Studies with the dispersion method (thesis §4.4): many soil profiles (random, or given)
//! through one or more tracks, and the statistics of the critical speeds.
//!
//! - [`random_profiles`]: the thesis' random layered profiles, seeded per sample so that the
//!   result does not depend on the thread count;
//! - [`stochastic_site`]: one site with distributed, correlated layer properties;
//! - [`statistics`]: mean, standard deviation and percentiles;
//! - [`critical_speeds`]: the critical speed of every profile under every track, in parallel,
//!   with one soil computation per profile.

pub mod random_profiles;
pub mod statistics;
pub mod stochastic_site;

use rayon::prelude::*;

use super::dispersion::{Crossing, DispersionError, DispersionOptions, SoilDispersion};
use crate::error::ParameterError;
use crate::physics::soil::Profile;
use crate::physics::track::Track;

/// Errors of a study: why a profile has no critical speed, or why no profiles could be drawn.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum StudyError {
    /// The track curve does not cross the fundamental soil mode in the frequency range.
    #[error("no crossing in the frequency range")]
    NoCrossing,
    /// The dispersion method failed for this profile (grid, options, or a numerical failure of
    /// the mode search).
    #[error(transparent)]
    Dispersion(#[from] DispersionError),
    /// A parameter of the profile distribution or of the stochastic site is out of range.
    #[error(transparent)]
    Parameter(#[from] ParameterError),
    /// Every draw for one profile was rejected: the distribution gives no admissible profile.
    #[error("profile {}: all {tries} draws were rejected: the distribution gives no admissible profile", .sample + 1)]
    NoAdmissibleProfile {
        /// Index of the profile (from 0) whose draws were all rejected.
        sample: usize,
        /// Number of draws tried.
        tries: usize,
    },
}

/// The critical crossing of each profile under each track, or why there is none:
/// `result[t][p]` for track t and profile p (input order). Each profile's soil curves are
/// computed once and shared by all tracks; the profiles run in parallel.
pub fn critical_speeds(
    profiles: &[Profile],
    tracks: &[Track],
    frequencies: &[f64],
    options: &DispersionOptions,
) -> Vec<Vec<Result<Crossing, StudyError>>> {
    let by_profile: Vec<Vec<Result<Crossing, StudyError>>> = profiles
        .par_iter()
        .map(|p| match SoilDispersion::new(p, frequencies, options) {
            Ok(soil) => tracks
                .iter()
                .map(|t| match soil.with_track(t) {
                    Ok(r) => r.critical().ok_or(StudyError::NoCrossing),
                    Err(e) => Err(e.into()),
                })
                .collect(),
            Err(e) => vec![Err(e.into()); tracks.len()],
        })
        .collect();
    (0..tracks.len())
        .map(|t| by_profile.iter().map(|row| row[t].clone()).collect())
        .collect()
}

#[cfg(test)]
mod tests {
    use super::random_profiles::ProfileDistribution;
    use super::*;
    use crate::methods::dispersion::GridError;
    use crate::physics::soil::Material;
    use crate::physics::track::BeamTrack;

    #[test]
    fn each_outcome_says_why_there_is_no_critical_speed() {
        let soil = Profile::half_space(Material::new(75e6, 0.40, 2000.0, 0.0).unwrap());
        let beam = Track::Beam(BeamTrack {
            rail_bending_stiffness: 12.9e6,
            rail_mass: 120.0,
            foundation_stiffness: 0.0,
        });
        let options = DispersionOptions::default();
        // The free beam's phase velocity (EI / m)^(1/4) sqrt(2 pi f) is 32 m/s at 0.5 Hz and
        // reaches the soil's Rayleigh speed (109 m/s) only near 5.8 Hz: no crossing below.
        let one = |frequencies: &[f64]| {
            critical_speeds(
                std::slice::from_ref(&soil),
                &[beam.clone(), beam.clone()],
                frequencies,
                &options,
            )
        };
        let r = one(&[0.2, 0.5]);
        assert_eq!(r[0][0], Err(StudyError::NoCrossing));
        assert_eq!(
            r[0][0].as_ref().unwrap_err().to_string(),
            "no crossing in the frequency range"
        );
        assert_eq!(r[1][0], Err(StudyError::NoCrossing));
        for per_track in one(&[]) {
            assert_eq!(
                per_track,
                [Err(StudyError::Dispersion(DispersionError::Grid(
                    GridError::Empty
                )))]
            );
        }
    }

    #[test]
    fn an_impossible_distribution_is_its_own_error() {
        let d = ProfileDistribution {
            youngs_modulus_min: 1e12,
            ..Default::default()
        };
        let e = d.generate(3, 1).unwrap_err();
        assert!(
            matches!(e, StudyError::NoAdmissibleProfile { tries: 10_000, .. }),
            "{e}"
        );
        let bad = ProfileDistribution {
            max_layers: 0,
            ..Default::default()
        };
        match bad.generate(3, 1).unwrap_err() {
            StudyError::Parameter(p) => assert_eq!(p.name, "max_layers"),
            e => panic!("{e}"),
        }
    }
}
