//! The wavenumber grid of the inverse FFT, chosen from the train, the track and the ground.
//!
//! - Window (2 pi / dk): the periodic window of the moving frame must hold the train and the
//!   wake on both sides: at least 4 train lengths and the train plus 300 m (the wake of a
//!   near-critical passage on 5 % damped soil decays over some 100 m).
//! - Largest wavenumber: 8 beta, beta = (k_s / (4 EI_r))^(1/4) the rail's characteristic
//!   wavenumber on its stiffest support k_s (the railpad; a Winkler bed; for a bare beam on soil
//!   the soil's static k_eq at k1 = 1 / b), and at least 2 pi / 0.5 m and 8 pi over the smallest
//!   axle gap, so that the rail's bending and every axle are resolved.
//! - n: the next power of two of 2 k_max / dk (at least 1024).
//!
//! A user may set the window and the largest wavenumber; values that cannot hold the train or
//! resolve its axles are errors.

use super::SemiAnalyticalError;
use crate::error::ParameterError;
use crate::methods::moving_load::WavenumberGrid;
use crate::physics::foundation::Foundation;
use crate::physics::track::Track;
use crate::physics::train::Train;

/// The largest FFT grid (points): 2^22, 64 MB of complex numbers per speed.
pub const MAX_POINTS: usize = 1 << 22;

/// User overrides of the automatic grid.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct GridOverrides {
    /// Window length 2 pi / dk (m).
    pub window_length: Option<f64>,
    /// Largest wavenumber (rad/m).
    pub max_wavenumber: Option<f64>,
}

/// The grid for `train` on `track` over `foundation` (see the module docs): an override out of
/// range is a [`SemiAnalyticalError::Parameter`] naming `window_length` or `max_wavenumber`, a
/// grid of more than [`MAX_POINTS`] points [`SemiAnalyticalError::TooManyPoints`].
pub fn automatic_grid(
    train: &Train,
    track: &Track,
    foundation: &Foundation,
    overrides: GridOverrides,
) -> Result<WavenumberGrid, SemiAnalyticalError> {
    let length = train.length().max(1.0);
    // The train, the lead and tail of the histories and a wake of 100 m must not wrap around.
    let min_window = 2.0 * (length + super::LEAD) + 100.0;
    let window = match overrides.window_length {
        Some(w) => {
            crate::error::positive("window_length", w)?;
            if w < min_window {
                return Err(ParameterError::new(
                    "window_length",
                    w,
                    format!(
                        "the k1 grid is too coarse for the train: the window 2 pi / dk must hold the train ({length:.1} m) and its wake, at least {min_window:.0} m"
                    ),
                )
                .into());
            }
            w
        }
        None => (4.0 * length).max(length + 300.0),
    };
    let gap = train
        .axles()
        .windows(2)
        .map(|w| w[1].position - w[0].position)
        .filter(|&g| g > 0.0)
        .fold(f64::INFINITY, f64::min);
    let resolve_axles = if gap.is_finite() {
        8.0 * std::f64::consts::PI / gap
    } else {
        0.0
    };
    let k_max = match overrides.max_wavenumber {
        Some(k) => {
            crate::error::positive("max_wavenumber", k)?;
            if k < 0.5 * resolve_axles {
                return Err(ParameterError::new(
                    "max_wavenumber",
                    k,
                    format!(
                        "too small to resolve the axles {gap:.2} m apart: needs at least {:.2} rad/m",
                        0.5 * resolve_axles
                    ),
                )
                .into());
            }
            k
        }
        None => {
            let beta = (support_stiffness(track, foundation) / (4.0 * rail_ei(track))).powf(0.25);
            (8.0 * beta)
                .max(2.0 * std::f64::consts::PI / 0.5)
                .max(resolve_axles)
        }
    };
    let dk = 2.0 * std::f64::consts::PI / window;
    let bins = (2.0 * k_max / dk).ceil();
    if !bins.is_finite() || bins > MAX_POINTS as f64 {
        return Err(SemiAnalyticalError::TooManyPoints {
            max_wavenumber: k_max,
            window_length: window,
            points: bins,
        });
    }
    let n = (bins as usize).next_power_of_two().max(1024);
    Ok(WavenumberGrid { n, dk })
}

fn rail_ei(track: &Track) -> f64 {
    match track {
        Track::Ballasted(t) => t.rail_bending_stiffness,
        Track::Slab(t) => t.rail_bending_stiffness,
        Track::Beam(t) => t.rail_bending_stiffness,
    }
}

/// The stiffest support of the rail (N/m per m).
fn support_stiffness(track: &Track, foundation: &Foundation) -> f64 {
    match track {
        Track::Ballasted(t) => t.railpad_stiffness,
        Track::Slab(t) => t.railpad_stiffness,
        Track::Beam(t) => {
            let ground = match foundation {
                Foundation::Winkler(w) => w.stiffness,
                Foundation::Soil(s) => {
                    foundation
                        .equivalent_stiffness(1.0 / s.contact_half_width(), 0.0)
                        .re
                }
            };
            t.foundation_stiffness + ground
        }
    }
}
