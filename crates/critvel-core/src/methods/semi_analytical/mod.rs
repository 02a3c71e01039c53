//! The semi-analytical method (thesis ch. 5): an analytical track (eq. 4.1 ballasted, eq. 4.2
//! slab, or a bare rail beam) on the ground's equivalent stiffness k_eq(k1, omega) (eq. 4.3,
//! thin-layer Green's functions of the layered soil, or a Winkler bed), loaded by the constant
//! axle loads of a train moving at speed c (eq. 5.7 with Omega = 0), solved in the
//! wavenumber domain and brought to the moving frame and to time histories by inverse FFT.
//!
//! Per speed: the ground is tabulated along the ray omega = k1 c (`ray_table`), the rail
//! receptance H(k1, k1 c) is evaluated on every FFT bin of the automatic grid ([`grid`]), the
//! train's forcing applied and the moving-frame displacement u(xi) computed
//! ([`crate::methods::moving_load`]). The time history at a fixed point is u(t) = u(lead - c t):
//! time 0 is when the front of the train is `LEAD` m before the point. Speeds run in parallel.
//!
//! The quasi-static reference is the same calculation at `QUASI_STATIC_SPEED`: the DAF of a
//! speed is its largest downward displacement over the quasi-static one. (Hysteretic damping
//! (1 + 2 i xi sgn omega) acts at any omega != 0, so a slowly moving load sees moduli of
//! magnitude |1 + 2 i xi| and settles by about 4 xi^2 less than the undamped elastic static
//! solution at omega = 0, 1 % for xi = 0.05: the reference is the limit c -> 0+, so that the
//! DAF tends to 1.)
//!
//! A 100 kN load on a rail beam on a Winkler bed at half its critical speed (closed form
//! DAF 1 / sqrt(1 - 0.5^2) = 1.155):
//!
//! ```
//! use critvel_core::analytical::winkler_critical_speed;
//! use critvel_core::methods::semi_analytical::grid::{automatic_grid, GridOverrides};
//! use critvel_core::methods::semi_analytical::{daf_curve, SpeedCase};
//! use critvel_core::physics::foundation::{Foundation, WinklerFoundation};
//! use critvel_core::physics::track::{BeamTrack, Track};
//! use critvel_core::physics::train::{Axle, Train};
//! use critvel_core::progress::Unwatched;
//!
//! let track = Track::Beam(BeamTrack {
//!     rail_bending_stiffness: 12.9e6, // N m2
//!     rail_mass: 610.0,               // kg/m
//!     foundation_stiffness: 0.0,
//! });
//! let bed = Foundation::Winkler(WinklerFoundation::new(40e6, 0.0)?); // N/m per m, N s/m2
//! let train = Train::new(vec![Axle { position: 0.0, load: 100e3 }])?; // m, N
//! let grid = automatic_grid(&train, &track, &bed, GridOverrides::default())?;
//! let speed = 0.5 * winkler_critical_speed(40e6, 12.9e6, 610.0); // m/s
//! let cases = [SpeedCase { speed, foundation: bed.clone() }];
//! let curve = daf_curve(&track, &train, &bed, &cases, grid, &Unwatched)?; // no progress, no cancellation
//! assert!((curve.daf()[0] - 1.155).abs() < 0.01);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

pub mod equivalent_linear;
pub mod field;
pub mod grid;
pub mod ground;
mod ray_table;
pub mod spec;

use num_complex::Complex64 as C64;
use rayon::prelude::*;

use crate::error::ParameterError;
use crate::methods::moving_load::{moving_frame_response, MovingFrameResponse, WavenumberGrid};
use crate::physics::foundation::Foundation;
use crate::physics::track::Track;
use crate::physics::train::Train;
use crate::progress::{Stopped, Watch};
use equivalent_linear::SpeedEquivalentLinear;
use ground::GroundResponse;
use ray_table::RayTable;

/// Speed of the quasi-static reference (m/s): at 1 mm/s the largest frequency of the grid is
/// below 0.01 Hz.
pub const QUASI_STATIC_SPEED: f64 = 1e-3;

/// Distance (m) of the train front before the observation point at time 0; the histories
/// end when the rear is as far past it.
pub const LEAD: f64 = 30.0;

/// Errors of the semi-analytical method.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum SemiAnalyticalError {
    /// An input is out of range: no speed, a speed <= 0, a window or largest wavenumber that
    /// cannot hold the train or resolve its axles.
    #[error(transparent)]
    Parameter(#[from] ParameterError),
    /// The wavenumber grid would need more than [`grid::MAX_POINTS`] FFT points.
    #[error("max_wavenumber = {max_wavenumber}: with a {window_length:.0} m window this needs {points:.3e} FFT points, more than {}: lower max_wavenumber or window_length (axles closer than a few cm also raise the automatic wavenumber)", grid::MAX_POINTS)]
    TooManyPoints {
        /// Largest wavenumber k_max of the grid (rad/m).
        max_wavenumber: f64,
        /// Window length 2 pi / dk (m).
        window_length: f64,
        /// Bins 2 k_max / dk that the grid would need (not finite when k_max is not).
        points: f64,
    },
    /// An input that breaks a rule with no single number to show (keys that exclude each
    /// other, a list of the wrong length): `"{key} {rule}"`.
    #[error("{key} {rule}")]
    Input {
        /// The case-file key (`daf.contact_half_width`).
        key: String,
        /// What is wrong, as a phrase that follows the key.
        rule: String,
    },
    /// The rail displacement at a speed is not finite (NaN or infinite: a receptance pole on
    /// the grid, e.g. an undamped track at or above its critical speed, or a failed ground
    /// evaluation).
    #[error("speed {speed} m/s: the rail displacement is not finite (undamped resonance or a failed ground evaluation)")]
    NotFinite {
        /// The train speed (m/s); [`QUASI_STATIC_SPEED`] for the reference.
        speed: f64,
    },
    /// The caller asked the run to stop ([`crate::progress::Watch::stop_requested`]).
    #[error(transparent)]
    Stopped(#[from] Stopped),
}

/// One speed and the ground the train runs on at that speed (its moduli possibly reduced).
#[derive(Debug, Clone, PartialEq)]
pub struct SpeedCase {
    /// Train speed (m/s), > 0.
    pub speed: f64,
    /// The ground at this speed.
    pub foundation: Foundation,
}

/// The rail's response to the train at one speed.
#[derive(Debug, Clone, PartialEq)]
pub struct SpeedResponse {
    /// Train speed (m/s); 0 for the undamped elastic static solution.
    pub speed: f64,
    /// Moving-frame positions (m, from `LEAD` ahead of the front down to `LEAD` behind the
    /// rear; descending, i.e. in the order a fixed point sees them).
    pub xi: Vec<f64>,
    /// Rail displacement at those positions (m, downward positive).
    pub displacement: Vec<f64>,
    /// Largest downward displacement (m).
    pub max_downward: f64,
    /// Largest upward displacement (m, positive when the rail rises above its rest position).
    pub max_upward: f64,
    /// Number of k_eq evaluations (each a k2 quadrature of thin-layer solves).
    pub ground_evaluations: usize,
}

impl SpeedResponse {
    /// Times (s) at the fixed point for each `xi`: (LEAD - xi) / c (undefined for static).
    pub fn time(&self) -> Vec<f64> {
        self.xi.iter().map(|x| (LEAD - x) / self.speed).collect()
    }
}

/// A DAF curve: the static reference and one response per speed.
#[derive(Debug, Clone, PartialEq)]
pub struct DafCurve {
    /// The wavenumber grid used for every speed.
    pub grid: WavenumberGrid,
    /// The quasi-static solution (at `QUASI_STATIC_SPEED`).
    pub reference: SpeedResponse,
    /// One response per speed, in the order given.
    pub speeds: Vec<SpeedResponse>,
    /// With equivalent-linear soil: one iteration per speed, in the order given (else empty).
    pub equivalent_linear: Vec<SpeedEquivalentLinear>,
    /// With ground receivers: their histories per speed, in the order given (else empty).
    pub ground: Vec<GroundResponse>,
    /// With `[daf.field]`: the ground's displacement on its plane.
    pub field: Option<field::PlaneField>,
}

impl DafCurve {
    /// DAF of each speed: max downward / static max downward.
    pub fn daf(&self) -> Vec<f64> {
        self.speeds
            .iter()
            .map(|s| s.max_downward / self.reference.max_downward)
            .collect()
    }
}

/// The rail response to `train` moving at `speed` (m/s; 0 = static) on `track` over
/// `foundation`, on `grid`.
pub fn respond(
    track: &Track,
    train: &Train,
    foundation: &Foundation,
    speed: f64,
    grid: WavenumberGrid,
) -> SpeedResponse {
    let ks = grid.nonnegative_wavenumbers();
    // A soil's k_eq costs a quadrature per (k1, omega): tabulate it along the ray.
    let (receptance, evaluations): (Vec<C64>, usize) = if let Foundation::Soil(_) = foundation {
        let table = RayTable::new(foundation, track, speed, ks[0], ks[ks.len() - 1]);
        let h = ks
            .par_iter()
            .map(|&k| track.rail_receptance(k, k * speed, table.at(k)))
            .collect();
        (h, table.len())
    } else {
        let h = ks
            .iter()
            .map(|&k| {
                let omega = k * speed;
                track.rail_receptance(k, omega, foundation.equivalent_stiffness(k, omega))
            })
            .collect();
        (h, 0)
    };
    rail_response(train, speed, grid, &receptance, evaluations)
}

/// The rail's response from its receptance on every bin of `grid`.
fn rail_response(
    train: &Train,
    speed: f64,
    grid: WavenumberGrid,
    receptance: &[C64],
    evaluations: usize,
) -> SpeedResponse {
    let loads: Vec<(f64, f64)> = train.axles().iter().map(|a| (a.position, a.load)).collect();
    let (xi, displacement) = in_window(train, moving_frame_response(receptance, &loads, grid));
    let max_downward = displacement.iter().copied().fold(f64::MIN, f64::max);
    let max_upward = displacement.iter().map(|u| -u).fold(f64::MIN, f64::max);
    SpeedResponse {
        speed,
        xi,
        displacement,
        max_downward,
        max_upward,
        ground_evaluations: evaluations,
    }
}

/// The part of a moving-frame response from `LEAD` ahead of the train's front down to `LEAD`
/// behind its rear, in descending xi (the order a fixed point sees it): (xi, values).
fn in_window(train: &Train, r: MovingFrameResponse) -> (Vec<f64>, Vec<f64>) {
    let rear = -(train.length() + LEAD);
    let (mut xi, mut values): (Vec<f64>, Vec<f64>) =
        r.xi.iter()
            .zip(&r.displacement)
            .filter(|(&x, _)| (rear..=LEAD).contains(&x))
            .map(|(&x, &u)| (x, u))
            .unzip();
    xi.reverse();
    values.reverse();
    (xi, values)
}

/// The DAF curve of `train` on `track`: the quasi-static solution over `reference` and one response
/// per entry of `cases`, computed in parallel; `watch` advances by one after each speed and is
/// asked before each whether to stop ([`SemiAnalyticalError::Stopped`]). A response that is
/// not finite is an error ([`SemiAnalyticalError::NotFinite`]).
pub fn daf_curve(
    track: &Track,
    train: &Train,
    reference: &Foundation,
    cases: &[SpeedCase],
    grid: WavenumberGrid,
    watch: &dyn Watch,
) -> Result<DafCurve, SemiAnalyticalError> {
    if cases.is_empty() {
        return Err(ParameterError::new("speeds", 0.0, "give at least one speed (m/s)").into());
    }
    for (i, c) in cases.iter().enumerate() {
        crate::error::positive(&format!("speeds[{}]", i + 1), c.speed)?;
    }
    let reference = finite(respond(track, train, reference, QUASI_STATIC_SPEED, grid))?;
    let speeds = cases
        .par_iter()
        .map(|c| {
            Stopped::check(watch)?;
            let r = respond(track, train, &c.foundation, c.speed, grid);
            watch.advance(1);
            finite(r)
        })
        .collect::<Result<_, _>>()?;
    Ok(DafCurve {
        grid,
        reference,
        speeds,
        equivalent_linear: Vec::new(),
        ground: Vec::new(),
        field: None,
    })
}

/// `response`, or [`SemiAnalyticalError::NotFinite`] if a displacement is NaN or infinite.
pub(crate) fn finite(response: SpeedResponse) -> Result<SpeedResponse, SemiAnalyticalError> {
    if response.displacement.iter().all(|u| u.is_finite()) {
        Ok(response)
    } else {
        Err(SemiAnalyticalError::NotFinite {
            speed: response.speed,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::grid::{automatic_grid, GridOverrides};
    use super::*;
    use crate::physics::foundation::WinklerFoundation;
    use crate::physics::track::BeamTrack;
    use crate::physics::train::Axle;
    use crate::progress::Unwatched;

    fn beam(rail_mass: f64) -> Track {
        Track::Beam(BeamTrack {
            rail_bending_stiffness: 12.9e6,
            rail_mass,
            foundation_stiffness: 0.0,
        })
    }

    fn bed() -> Foundation {
        Foundation::Winkler(WinklerFoundation::new(40e6, 0.0).unwrap())
    }

    fn one_axle() -> Train {
        Train::new(vec![Axle {
            position: 0.0,
            load: 100e3,
        }])
        .unwrap()
    }

    fn at(speeds: &[f64]) -> Vec<SpeedCase> {
        speeds
            .iter()
            .map(|&speed| SpeedCase {
                speed,
                foundation: bed(),
            })
            .collect()
    }

    #[test]
    fn inputs_numerical_failures_and_grid_size_are_told_apart() {
        let grid = WavenumberGrid { n: 1024, dk: 0.02 };
        let run = |track: &Track, speeds: &[f64]| {
            daf_curve(track, &one_axle(), &bed(), &at(speeds), grid, &Unwatched).unwrap_err()
        };
        let key = |e: SemiAnalyticalError| match e {
            SemiAnalyticalError::Parameter(p) => p.name,
            e => panic!("not a parameter error: {e}"),
        };
        assert_eq!(key(run(&beam(610.0), &[])), "speeds");
        assert_eq!(key(run(&beam(610.0), &[20.0, -1.0])), "speeds[2]");
        // A rail mass of NaN makes every receptance NaN: a numerical failure, not a panic.
        assert_eq!(
            run(&beam(f64::NAN), &[20.0]),
            SemiAnalyticalError::NotFinite {
                speed: QUASI_STATIC_SPEED
            }
        );
        let huge = GridOverrides {
            max_wavenumber: Some(1e300),
            ..Default::default()
        };
        let e = automatic_grid(&one_axle(), &beam(610.0), &bed(), huge).unwrap_err();
        assert!(
            matches!(e, SemiAnalyticalError::TooManyPoints { max_wavenumber, .. } if max_wavenumber == 1e300),
            "{e}"
        );
        assert!(e.to_string().starts_with("max_wavenumber = 1000"), "{e}");
        assert!(
            e.to_string().contains("FFT points, more than 4194304"),
            "{e}"
        );
    }
}
