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

use super::dispersion::{Crossing, DispersionOptions, SoilDispersion};
use crate::physics::soil::Profile;
use crate::physics::track::Track;

/// The critical crossing of each profile under each track, or why there is none:
/// `result[t][p]` for track t and profile p (input order). Each profile's soil curves are
/// computed once and shared by all tracks; the profiles run in parallel.
pub fn critical_speeds(
    profiles: &[Profile],
    tracks: &[Track],
    frequencies: &[f64],
    options: &DispersionOptions,
) -> Vec<Vec<Result<Crossing, String>>> {
    let by_profile: Vec<Vec<Result<Crossing, String>>> = profiles
        .par_iter()
        .map(|p| match SoilDispersion::new(p, frequencies, options) {
            Ok(soil) => tracks
                .iter()
                .map(|t| match soil.with_track(t) {
                    Ok(r) => r
                        .critical()
                        .ok_or_else(|| "no crossing in the frequency range".to_string()),
                    Err(e) => Err(e.to_string()),
                })
                .collect(),
            Err(e) => vec![Err(e.to_string()); tracks.len()],
        })
        .collect();
    (0..tracks.len())
        .map(|t| by_profile.iter().map(|row| row[t].clone()).collect())
        .collect()
}
