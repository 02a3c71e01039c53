//! Studies with the dispersion method (thesis §4.4): many soil profiles (random, or given)
//! through one or more tracks, and the statistics of the critical speeds.
//!
//! - [`random_profiles`]: the thesis' random layered profiles, seeded per sample so that the
//!   result does not depend on the thread count;
//! - [`stochastic_site`]: one site with distributed, correlated layer properties;
//! - [`statistics`]: mean, standard deviation and percentiles;
//! - [`critical_speeds`]: the critical speed of every profile under one track, in parallel.

pub mod random_profiles;
pub mod statistics;
pub mod stochastic_site;

use rayon::prelude::*;

use super::dispersion::{critical_speed, Crossing, DispersionOptions};
use crate::physics::soil::Profile;
use crate::physics::track::Track;

/// The critical crossing of each profile (in input order), or why there is none.
pub fn critical_speeds(
    profiles: &[Profile],
    track: &Track,
    frequencies: &[f64],
    options: &DispersionOptions,
) -> Vec<Result<Crossing, String>> {
    profiles
        .par_iter()
        .map(|p| match critical_speed(p, track, frequencies, options) {
            Ok(r) => r
                .critical()
                .ok_or_else(|| "no crossing in the frequency range".to_string()),
            Err(e) => Err(e.to_string()),
        })
        .collect()
}
