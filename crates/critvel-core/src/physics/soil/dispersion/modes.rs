//! Root search for the Rayleigh modes: every sign change of a [`SecularFunction`] in phase
//! velocity, refined by Brent's method.
//!
//! At the first frequency, and whenever a check fails, the search scans the whole range
//! (c_min, c_max) on a geometric grid of ratio 1 + [`ModeSearch::scan_step`]. At later
//! frequencies each mode is followed inside a small bracket around its expected value, widened
//! until it holds a sign change: [`ModeSearch::follow`] starts from the mode's value at the
//! previous frequency with a bracket of +-0.2 %, growing fourfold; [`ModeSearch::curves`]
//! starts from the straight line through the mode's values at the two previous frequencies,
//! with a first bracket of a quarter of the predicted change, and falls back to the same
//! growing bracket when that misses. Followed roots are accepted only when they pass two
//! checks that a mode jump would fail: the roots are strictly increasing, and the sign of F
//! just below root m equals sign F(c_min) (-1)^m, i.e. exactly m roots lie below it. A new mode
//! (which appears at its cut-off, c = c_max) is detected by the sign of F at c_max.
//!
//! Where no mode is trapped at a frequency (e.g. a stiff crust over a softer half-space at high
//! frequency: the fundamental mode travels faster than the half-space shear wave and leaks),
//! the result is empty.

use super::SecularFunction;
use crate::numerics::roots::{brent, RootError};

/// A failure of the mode search.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum ModeError {
    /// No fundamental mode between c_min and c_max (the profile has no trapped Rayleigh wave
    /// at this frequency, e.g. a top layer faster than the half-space). The search itself
    /// reports this as an empty result; the variant is kept for callers that require a mode.
    #[error("no trapped Rayleigh mode between {c_min:.3} and {c_max:.3} m/s at {frequency:.4} Hz")]
    NoFundamental {
        /// Frequency (Hz).
        frequency: f64,
        /// Lower end of the search (m/s).
        c_min: f64,
        /// Upper end of the search (m/s).
        c_max: f64,
    },
    /// Brent's method failed (NaN from the secular function or no convergence).
    #[error("root refinement failed at {frequency:.4} Hz: {reason:?}")]
    Refinement {
        /// Frequency (Hz).
        frequency: f64,
        /// What went wrong.
        reason: RootError,
    },
}

/// Settings of the mode search.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ModeSearch {
    /// Number of modes wanted: the fundamental and `modes - 1` higher ones (>= 1).
    pub modes: usize,
    /// Relative step of the full scan in c (default 1e-3: roots closer than 0.1 % could be
    /// missed by a full scan, never by following).
    pub scan_step: f64,
    /// Relative tolerance of the refined phase velocities (default 1e-12).
    pub tolerance: f64,
}

impl Default for ModeSearch {
    fn default() -> Self {
        Self {
            modes: 3,
            scan_step: 1e-3,
            tolerance: 1e-12,
        }
    }
}

fn sign(v: f64) -> bool {
    v > 0.0
}

/// Relative half-width of the first bracket around a mode's previous value.
const FOLLOW_WIDTH: f64 = 2e-3;
/// First bracket half-width of a predicted mode, as a fraction of the predicted change.
const PREDICTED_WIDTH: f64 = 0.25;
/// Smallest relative half-width of a predicted mode's first bracket.
const MIN_PREDICTED_WIDTH: f64 = 1e-6;

/// Where the search for a followed mode starts: its expected phase velocity and the half-width
/// of the first bracket around it (m/s).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Seed {
    guess: f64,
    width: f64,
}

impl Seed {
    /// The mode's value at a nearby frequency, with the default bracket.
    pub(crate) fn previous(c: f64) -> Self {
        Self {
            guess: c,
            width: FOLLOW_WIDTH * c,
        }
    }

    /// The mode at `frequency` from its values `c1` at `f1` and `c0` at `f0` (f0 != f1): the
    /// straight line through them (an extrapolation or an interpolation), with a first bracket
    /// of a fraction of the predicted change from `c1`.
    pub(crate) fn linear(frequency: f64, (f1, c1): (f64, f64), (f0, c0): (f64, f64)) -> Self {
        let guess = c1 + (c1 - c0) * (frequency - f1) / (f1 - f0);
        Self {
            guess,
            width: (PREDICTED_WIDTH * (guess - c1).abs()).max(MIN_PREDICTED_WIDTH * guess.abs()),
        }
    }

    /// Seeds for every mode of `roots1` (at `f1`) at `frequency`: linear through the values at
    /// `f1` and at `f0` (`roots0`) where the mode exists at both, else from `roots1` alone.
    pub(crate) fn all(
        frequency: f64,
        (f1, roots1): (f64, &[f64]),
        other: Option<(f64, &[f64])>,
    ) -> Vec<Self> {
        roots1
            .iter()
            .enumerate()
            .map(|(m, &c1)| match other.and_then(|(f0, r0)| Some((f0, *r0.get(m)?))) {
                Some((f0, c0)) if f0 != f1 && c0.is_finite() => {
                    Self::linear(frequency, (f1, c1), (f0, c0))
                }
                _ => Self::previous(c1),
            })
            .collect()
    }
}

impl ModeSearch {
    /// Phase velocities (m/s) of the modes at frequency `frequency` (Hz), ascending, by a full
    /// scan; at most [`Self::modes`], fewer where higher modes are below their cut-off, none
    /// where no mode is trapped.
    pub fn modes_at<F: SecularFunction + ?Sized>(
        &self,
        func: &F,
        frequency: f64,
    ) -> Result<Vec<f64>, ModeError> {
        let (c_min, c_max) = func.search_range();
        self.scan(func, frequency, c_min, c_max, Vec::new())
    }

    /// Scan (c_lo, c_max) for roots, appending to `roots` until [`Self::modes`] are found.
    fn scan<F: SecularFunction + ?Sized>(
        &self,
        func: &F,
        frequency: f64,
        c_lo: f64,
        c_max: f64,
        mut roots: Vec<f64>,
    ) -> Result<Vec<f64>, ModeError> {
        let omega = 2.0 * std::f64::consts::PI * frequency;
        let f = |c: f64| func.value(c, omega);
        let mut a = c_lo;
        let mut fa = f(a);
        while roots.len() < self.modes && a < c_max {
            let b = (a * (1.0 + self.scan_step)).min(c_max);
            let fb = f(b);
            if fa == 0.0 || sign(fa) != sign(fb) {
                roots.push(self.refine(&f, a, b, fa, fb, frequency)?);
            }
            a = b;
            fa = fb;
        }
        Ok(roots)
    }

    fn refine(
        &self,
        f: &impl Fn(f64) -> f64,
        a: f64,
        b: f64,
        fa: f64,
        fb: f64,
        frequency: f64,
    ) -> Result<f64, ModeError> {
        brent(f, a, b, fa, fb, self.tolerance * b)
            .map_err(|reason| ModeError::Refinement { frequency, reason })
    }

    /// The modes at `frequency` (Hz), followed from `previous` (the modes at a nearby
    /// frequency, ascending). Falls back to a full scan when a check fails (see module docs).
    pub fn follow<F: SecularFunction + ?Sized>(
        &self,
        func: &F,
        frequency: f64,
        previous: &[f64],
    ) -> Result<Vec<f64>, ModeError> {
        let seeds: Vec<Seed> = previous.iter().map(|&c| Seed::previous(c)).collect();
        self.follow_seeded(func, frequency, &seeds)
    }

    /// The modes at `frequency` (Hz), followed from `seeds` (one per mode, ascending guesses).
    /// Falls back to a full scan when a check fails (see module docs).
    pub(crate) fn follow_seeded<F: SecularFunction + ?Sized>(
        &self,
        func: &F,
        frequency: f64,
        seeds: &[Seed],
    ) -> Result<Vec<f64>, ModeError> {
        if seeds.is_empty() {
            return self.modes_at(func, frequency);
        }
        match self.try_follow(func, frequency, seeds)? {
            Some(roots) => Ok(roots),
            None => self.modes_at(func, frequency),
        }
    }

    fn try_follow<F: SecularFunction + ?Sized>(
        &self,
        func: &F,
        frequency: f64,
        seeds: &[Seed],
    ) -> Result<Option<Vec<f64>>, ModeError> {
        let omega = 2.0 * std::f64::consts::PI * frequency;
        let f = |c: f64| func.value(c, omega);
        let (c_min, c_max) = func.search_range();
        let s0 = sign(f(c_min));
        let mut roots = Vec::with_capacity(self.modes);
        let mut lower = c_min;
        for (m, seed) in seeds.iter().take(self.modes).enumerate() {
            // Expected sign just below root m: s0 flipped m times.
            let below = s0 ^ (m % 2 == 1);
            let guess = seed.guess.clamp(lower, c_max);
            let mut w = seed.width;
            let mut widened = false;
            let found = loop {
                let a = (guess - w).max(lower);
                let b = (guess + w).min(c_max);
                let (fa, fb) = (f(a), f(b));
                if sign(fa) != sign(fb) || fa == 0.0 {
                    break Some((a, b, fa, fb));
                }
                if a <= lower && b >= c_max {
                    break None;
                }
                // First miss: continue with the default growing bracket.
                w = if widened {
                    4.0 * w
                } else {
                    (4.0 * w).max(FOLLOW_WIDTH * guess)
                };
                widened = true;
            };
            let Some((a, b, fa, fb)) = found else {
                // The mode left the range (above its cut-off as frequency falls): stop here.
                break;
            };
            if fa != 0.0 && sign(fa) != below {
                return Ok(None);
            }
            let root = self.refine(&f, a, b, fa, fb, frequency)?;
            if root <= lower && m > 0 {
                return Ok(None);
            }
            roots.push(root);
            lower = root * (1.0 + 1e-10);
        }
        if roots.is_empty() {
            return Ok(None);
        }
        // A new mode entering at its cut-off flips the sign of F at c_max.
        if roots.len() < self.modes {
            let at_max = s0 ^ (roots.len() % 2 == 1);
            if sign(f(c_max)) != at_max {
                return self.scan(func, frequency, lower, c_max, roots).map(Some);
            }
        }
        Ok(Some(roots))
    }

    /// Modes on a frequency grid (Hz, ascending): `result[m][i]` is mode m at `frequencies[i]`,
    /// `None` below its cut-off (and for every mode where none is trapped). Each mode is
    /// predicted from its values at the two previous frequencies (see module docs).
    pub fn curves<F: SecularFunction + ?Sized>(
        &self,
        func: &F,
        frequencies: &[f64],
    ) -> Result<Vec<Vec<Option<f64>>>, ModeError> {
        let mut out = vec![vec![None; frequencies.len()]; self.modes];
        let mut previous: Option<(f64, Vec<f64>)> = None;
        let mut before: Option<(f64, Vec<f64>)> = None;
        for (i, &fr) in frequencies.iter().enumerate() {
            let seeds = match &previous {
                Some((f1, r1)) => Seed::all(
                    fr,
                    (*f1, r1),
                    before.as_ref().map(|(f0, r0)| (*f0, r0.as_slice())),
                ),
                None => Vec::new(),
            };
            let roots = self.follow_seeded(func, fr, &seeds)?;
            for (m, &c) in roots.iter().enumerate() {
                out[m][i] = Some(c);
            }
            before = previous.replace((fr, roots));
        }
        Ok(out)
    }
}
