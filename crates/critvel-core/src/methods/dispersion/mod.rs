//! The dispersion method (thesis ch. 4): the critical speed of a track on a layered ground is
//! the phase velocity where the track's dispersion curve (eq. 4.1 / 4.2) meets the soil's
//! Rayleigh-mode curve; the lowest such speed on the fundamental mode is *the* critical speed
//! (thesis §4.2, fig. 4.1b), and 70 % of it the permissible line speed (§4.5).
//!
//! Both curves are computed on a frequency grid; every grid interval where their difference
//! changes sign holds a crossing, which is then located exactly by Brent's method in frequency
//! on the continuous curves (the soil modes are recomputed at each trial frequency, followed
//! from their straight-line interpolation between the grid values on either side; modes
//! entering above them inside the interval are not looked for). Two crossings inside one grid
//! interval cancel and are not seen: refine the grid if the curves run nearly tangent.
//!
//! Thesis Profile 3 under the Table 4.1 ballasted track (Table 4.2: 78.3 m/s):
//!
//! ```
//! use critvel_core::methods::dispersion::{critical_speed, linear_grid, DispersionOptions};
//! use critvel_core::physics::soil::{Layer, Material, Profile};
//! use critvel_core::physics::track::{BallastedTrack, Track};
//!
//! let soil = |e: f64, nu: f64| Material::new(e, nu, 2000.0, 0.0).unwrap(); // Pa, -, kg/m3
//! let profile = Profile::new(
//!     vec![Layer::new(2.0, soil(30e6, 0.35)).unwrap(), Layer::new(4.0, soil(40e6, 0.35)).unwrap()],
//!     soil(75e6, 0.40), // the half-space
//! );
//! let track = Track::Ballasted(BallastedTrack {
//!     rail_bending_stiffness: 12.9e6, // N m2, both rails
//!     rail_mass: 120.0,               // kg/m
//!     railpad_stiffness: 5e8,         // N/m per m
//!     railpad_damping: 2.5e5,
//!     sleeper_mass: 490.0,            // kg/m
//!     ballast_height: 0.35,           // m
//!     ballast_youngs_modulus: 130e6,
//!     ballast_density: 1700.0,
//!     half_width: 1.25,
//!     ballast_alpha: 0.5,
//!     foundation_stiffness: 0.0,
//!     ballast_damping: 0.0,
//! });
//! let frequencies = linear_grid(0.5, 60.0, 200); // Hz
//! let result = critical_speed(&profile, &track, &frequencies, &DispersionOptions::default())?;
//! let c = result.critical().expect("the curves cross");
//! assert!((c.speed - 78.2).abs() < 0.2); // m/s, at c.frequency Hz on soil mode c.soil_mode
//! # Ok::<(), critvel_core::methods::dispersion::DispersionError>(())
//! ```

mod diagnosis;

pub use diagnosis::{DispersionWarning, NoCrossing};

use crate::error::{positive, ParameterError};
use crate::numerics::roots::brent;
use crate::physics::soil::dispersion::modes::Seed;
use crate::physics::soil::dispersion::{
    Compound, FastDelta, Formulation, ModeError, ModeSearch, SecularFunction,
};
use crate::physics::soil::Profile;
use crate::physics::track::{Track, TrackRoots};

/// Fraction of the critical speed allowed as line speed in practice (thesis §4.5).
pub const PERMISSIBLE_FRACTION: f64 = 0.7;

/// Options of the dispersion method.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct DispersionOptions {
    /// Mode search settings (number of soil modes, scan step, tolerance).
    pub search: ModeSearch,
    /// Secular function of the soil.
    pub formulation: Formulation,
}

/// A crossing of a track branch with a soil mode.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Crossing {
    /// Phase velocity at the crossing = train speed that excites it (m/s).
    pub speed: f64,
    /// Frequency (Hz).
    pub frequency: f64,
    /// Soil mode index (0 = fundamental).
    pub soil_mode: usize,
    /// Track branch index (0 = bending wave; see [`TrackRoots`]).
    pub track_branch: usize,
}

/// Both dispersion curves on the frequency grid and every crossing.
#[derive(Debug, Clone, PartialEq)]
pub struct DispersionResult {
    /// The grid (Hz), ascending.
    pub frequencies: Vec<f64>,
    /// Track phase velocities (m/s) per grid frequency, per branch.
    pub track: Vec<TrackRoots>,
    /// Soil modes: `soil[m][i]` is mode m at `frequencies[i]` (m/s), `None` below cut-off.
    pub soil: Vec<Vec<Option<f64>>>,
    /// Every crossing found, sorted by speed.
    pub crossings: Vec<Crossing>,
    /// Grid intervals whose end points bracket a crossing that the root search could not
    /// locate (a curve ends inside the interval, e.g. at a stop band or a mode cut-off).
    pub unlocated: Vec<Unlocated>,
    /// The followed soil curves failed the check at the critical crossing (a lower root exists
    /// below it) and were recomputed by a full scan at every frequency.
    pub rescanned: bool,
}

/// A crossing bracketed by the grid but not located exactly.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Unlocated {
    /// The grid interval (Hz).
    pub frequency_range: (f64, f64),
    /// Soil mode index.
    pub soil_mode: usize,
    /// Track branch index.
    pub track_branch: usize,
}

impl DispersionResult {
    /// The critical crossing: the lowest-speed crossing on the fundamental soil mode.
    pub fn critical(&self) -> Option<Crossing> {
        self.crossings
            .iter()
            .filter(|c| c.soil_mode == 0)
            .min_by(|a, b| a.speed.total_cmp(&b.speed))
            .copied()
    }

    /// Grid frequencies (Hz) where the fundamental soil mode is not trapped (no root below the
    /// half-space shear-wave speed): the soil curve is absent there and no crossing can be found.
    pub fn untrapped_frequencies(&self) -> Vec<f64> {
        self.frequencies
            .iter()
            .zip(&self.soil[0])
            .filter(|(_, c)| c.is_none())
            .map(|(f, _)| *f)
            .collect()
    }
}

/// Errors of the dispersion method.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum DispersionError {
    /// The frequency grid is empty, not finite, not positive or not strictly increasing.
    #[error("frequency grid: {0}")]
    Grid(GridError),
    /// An option of the mode search is out of range (`modes`, `scan_step`, `tolerance`).
    #[error(transparent)]
    Parameter(#[from] ParameterError),
    /// The soil mode search failed (a numerical failure: NaN or no convergence).
    #[error(transparent)]
    Mode(#[from] ModeError),
}

/// What is wrong with a frequency grid (Hz).
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum GridError {
    /// The grid has no frequency.
    #[error("no frequencies")]
    Empty,
    /// The frequency at `index` (from 0) is not a finite number > 0.
    #[error("frequency {frequency} Hz is not a finite number > 0")]
    NotPositive {
        /// Position in the grid, from 0.
        index: usize,
        /// The rejected frequency (Hz).
        frequency: f64,
    },
    /// The frequency at `index` (from 1) is not above the one before it.
    #[error("frequencies must be strictly increasing ({previous} Hz then {next} Hz)")]
    NotIncreasing {
        /// Position of `next` in the grid, from 1.
        index: usize,
        /// The frequency before it (Hz).
        previous: f64,
        /// The frequency at `index` (Hz), <= `previous`.
        next: f64,
    },
}

/// Runs the dispersion method for `track` on `profile` over `frequencies` (Hz, ascending).
/// For several tracks on one soil, build a [`SoilDispersion`] once and call
/// [`SoilDispersion::with_track`] for each.
pub fn critical_speed(
    profile: &Profile,
    track: &Track,
    frequencies: &[f64],
    options: &DispersionOptions,
) -> Result<DispersionResult, DispersionError> {
    SoilDispersion::new(profile, frequencies, options)?.with_track(track)
}

/// The secular function of the chosen formulation.
#[derive(Debug, Clone)]
enum SoilFunction {
    FastDelta(FastDelta),
    Compound(Compound),
}

impl SecularFunction for SoilFunction {
    fn value(&self, c: f64, omega: f64) -> f64 {
        match self {
            Self::FastDelta(f) => f.value(c, omega),
            Self::Compound(f) => f.value(c, omega),
        }
    }

    fn profile(&self) -> &Profile {
        match self {
            Self::FastDelta(f) => f.profile(),
            Self::Compound(f) => f.profile(),
        }
    }

    fn search_range(&self) -> (f64, f64) {
        match self {
            Self::FastDelta(f) => f.search_range(),
            Self::Compound(f) => f.search_range(),
        }
    }
}

/// The soil half of the dispersion method for one profile: its secular function and its
/// Rayleigh-mode curves on a frequency grid. The soil does not depend on the track (ch. 4 is
/// uncoupled), so the curves are computed once and shared by every track and track variant.
#[derive(Debug, Clone)]
pub struct SoilDispersion {
    func: SoilFunction,
    frequencies: Vec<f64>,
    search: ModeSearch,
    curves: Vec<Vec<Option<f64>>>,
}

impl SoilDispersion {
    /// The Rayleigh-mode curves of `profile` on `frequencies` (Hz, strictly increasing).
    pub fn new(
        profile: &Profile,
        frequencies: &[f64],
        options: &DispersionOptions,
    ) -> Result<Self, DispersionError> {
        check_grid(frequencies).map_err(DispersionError::Grid)?;
        check_search(&options.search)?;
        let func = match options.formulation {
            Formulation::FastDelta => SoilFunction::FastDelta(FastDelta::new(profile)),
            Formulation::Compound => SoilFunction::Compound(Compound::new(profile)),
        };
        let curves = options.search.curves(&func, frequencies)?;
        Ok(Self {
            func,
            frequencies: frequencies.to_vec(),
            search: options.search,
            curves,
        })
    }

    /// The mode curves: `curves()[m][i]` is mode m at grid frequency i (m/s), `None` below
    /// its cut-off.
    pub fn curves(&self) -> &[Vec<Option<f64>>] {
        &self.curves
    }

    /// The dispersion method for `track` on this soil.
    pub fn with_track(&self, track: &Track) -> Result<DispersionResult, DispersionError> {
        run(
            &self.func,
            track,
            &self.frequencies,
            &self.search,
            &self.curves,
        )
    }
}

fn check_grid(frequencies: &[f64]) -> Result<(), GridError> {
    if frequencies.is_empty() {
        return Err(GridError::Empty);
    }
    if let Some((index, &frequency)) = frequencies
        .iter()
        .enumerate()
        .find(|(_, f)| !(f.is_finite() && **f > 0.0))
    {
        return Err(GridError::NotPositive { index, frequency });
    }
    if let Some((i, w)) = frequencies
        .windows(2)
        .enumerate()
        .find(|(_, w)| w[1] <= w[0])
    {
        return Err(GridError::NotIncreasing {
            index: i + 1,
            previous: w[0],
            next: w[1],
        });
    }
    Ok(())
}

/// Checks the mode search settings: at least one mode, a finite scan step in (0, 1) and a
/// finite tolerance > 0 (a zero step would never end the scan).
fn check_search(search: &ModeSearch) -> Result<(), ParameterError> {
    if search.modes == 0 {
        return Err(ParameterError::new("modes", 0.0, "must be at least 1"));
    }
    if !(search.scan_step.is_finite() && search.scan_step > 0.0 && search.scan_step < 1.0) {
        return Err(ParameterError::new(
            "scan_step",
            search.scan_step,
            "must be a finite number in (0, 1) (a relative step in phase velocity)",
        ));
    }
    positive("tolerance", search.tolerance)?;
    Ok(())
}

fn run<F: SecularFunction>(
    func: &F,
    track: &Track,
    frequencies: &[f64],
    search: &ModeSearch,
    soil: &[Vec<Option<f64>>],
) -> Result<DispersionResult, DispersionError> {
    let track_curve: Vec<TrackRoots> = frequencies
        .iter()
        .map(|&f| track.phase_velocities(f))
        .collect();
    let soil = soil.to_vec();
    let (crossings, unlocated) =
        locate_crossings(func, track, frequencies, search, &track_curve, &soil);
    let mut result = DispersionResult {
        frequencies: frequencies.to_vec(),
        track: track_curve,
        soil,
        crossings,
        unlocated,
        rescanned: false,
    };
    // Verify the fundamental mode where it matters: no root below the critical crossing. A
    // followed curve that jumped modes fails this; then every frequency is scanned in full.
    if let Some(c) = result.critical() {
        if search
            .lowest_below(func, c.frequency, c.speed * (1.0 - 1e-7))?
            .is_some()
        {
            let soil = frequencies
                .iter()
                .map(|&f| search.modes_at(func, f))
                .collect::<Result<Vec<_>, _>>()?;
            let mut by_mode = vec![vec![None; frequencies.len()]; search.modes];
            for (i, roots) in soil.iter().enumerate() {
                for (m, &c) in roots.iter().enumerate() {
                    by_mode[m][i] = Some(c);
                }
            }
            let (crossings, unlocated) =
                locate_crossings(func, track, frequencies, search, &result.track, &by_mode);
            result.soil = by_mode;
            result.crossings = crossings;
            result.unlocated = unlocated;
            result.rescanned = true;
        }
    }
    Ok(result)
}

/// Every crossing of every track branch with every soil mode on the grid, located by Brent's
/// method in frequency; and the bracketed crossings that could not be located.
fn locate_crossings<F: SecularFunction>(
    func: &F,
    track: &Track,
    frequencies: &[f64],
    search: &ModeSearch,
    track_curve: &[TrackRoots],
    soil: &[Vec<Option<f64>>],
) -> (Vec<Crossing>, Vec<Unlocated>) {
    // The modes found at each grid point (ascending: mode m exists only where all below do).
    let grid_roots: Vec<Vec<f64>> = (0..frequencies.len())
        .map(|i| soil.iter().map_while(|mode| mode[i]).collect())
        .collect();
    let mut crossings = Vec::new();
    let mut unlocated = Vec::new();
    for branch in 0..track.branch_count() {
        for (m, mode) in soil.iter().enumerate() {
            // Difference of the curves at the grid points, None where either is absent.
            let diff: Vec<Option<f64>> = track_curve
                .iter()
                .zip(mode)
                .map(|(t, s)| Some(t[branch]? - (*s)?))
                .collect();
            let at = |frequency: f64, speed: f64| Crossing {
                speed,
                frequency,
                soil_mode: m,
                track_branch: branch,
            };
            for (i, d) in diff.iter().enumerate() {
                if *d == Some(0.0) {
                    crossings.push(at(frequencies[i], mode[i].unwrap_or(f64::NAN)));
                }
            }
            for (i, w) in diff.windows(2).enumerate() {
                let (Some(gi), Some(gj)) = (w[0], w[1]) else {
                    continue;
                };
                if gi == 0.0 || gj == 0.0 || (gi > 0.0) == (gj > 0.0) {
                    continue;
                }
                let (fa, fb) = (frequencies[i], frequencies[i + 1]);
                let (lo, hi) = (grid_roots[i].as_slice(), grid_roots[i + 1].as_slice());
                // Every mode found at fa is followed (the checks on the higher ones also catch
                // a jump of mode m), but no mode entering above them is looked for.
                let followed = ModeSearch {
                    modes: lo.len(),
                    ..*search
                };
                let g = |f: f64| -> f64 {
                    let t = track.phase_velocities(f)[branch];
                    let seeds = Seed::all(f, &[(fa, lo), (fb, hi)]);
                    let s = followed
                        .follow_seeded(func, f, &seeds)
                        .ok()
                        .and_then(|r| r.get(m).copied());
                    match (t, s) {
                        (Some(t), Some(s)) => t - s,
                        _ => f64::NAN,
                    }
                };
                let located = brent(g, fa, fb, gi, gj, 1e-12 * fb)
                    .ok()
                    .and_then(|fc| Some(at(fc, track.phase_velocities(fc)[branch]?)));
                match located {
                    Some(c) => crossings.push(c),
                    None => unlocated.push(Unlocated {
                        frequency_range: (fa, fb),
                        soil_mode: m,
                        track_branch: branch,
                    }),
                }
            }
        }
    }
    crossings.sort_by(|a, b| a.speed.total_cmp(&b.speed));
    (crossings, unlocated)
}

/// Evenly spaced frequency grid from `min` to `max` (Hz) with `count` >= 2 points.
pub fn linear_grid(min: f64, max: f64, count: usize) -> Vec<f64> {
    let step = (max - min) / (count.max(2) - 1) as f64;
    (0..count).map(|i| min + step * i as f64).collect()
}

#[cfg(test)]
mod tests;
