//! Root search for the Rayleigh modes: every sign change of a [`SecularFunction`] in phase
//! velocity, refined by Brent's method.
//!
//! At the first frequency, and whenever a check fails, the search scans the whole range
//! (c_min, c_max) on a geometric grid of ratio 1 + [`ModeSearch::scan_step`]. At later
//! frequencies each mode is followed from its value at the previous frequency inside a bracket
//! of +-0.2 % that grows fourfold until it holds a sign change. [`ModeSearch::curves`] first
//! tries a narrow bracket around a prediction from the two or three previous frequencies (the
//! straight line, or the parabola where its correction is small, with a half-width of a
//! quarter of the predicted change or of the quadratic correction); where the curve changes by
//! more than 20 % per step, or the predicted bracket holds no sign change, it falls back to the
//! growing bracket around the previous value. Followed roots are accepted only when they pass
//! two checks that a mode jump would fail: the roots are strictly increasing, and the sign of F
//! just below root m equals sign F(c_min) (-1)^m, i.e. exactly m roots lie below it. New modes
//! (which appear at their cut-off, c = c_max) are looked for by a scan above the highest known
//! mode while fewer than [`ModeSearch::modes`] are known. Every scan also detects pairs of
//! roots closer than its step (see `scan`), and a bracket wider than one step is scanned for its
//! lowest root rather than handed to Brent's method.
//!
//! Where no mode is trapped at a frequency (e.g. a stiff crust over a softer half-space at high
//! frequency: the fundamental mode travels faster than the half-space shear wave and leaks),
//! the result is empty.

use super::SecularFunction;
use crate::numerics::roots::{brent, RootError};

/// A numerical failure of the mode search.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ModeError {
    /// Brent's method failed on a bracketed root (NaN from the secular function or no
    /// convergence).
    #[error("root refinement failed at {frequency:.4} Hz: {reason}")]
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
    /// Relative step of the full scan in c (default 3e-3). Roots further apart are bracketed
    /// by sign changes; closer pairs by the pair detection of the scan, except a pair in the
    /// step next to a third root.
    pub scan_step: f64,
    /// Relative tolerance of the refined phase velocities (default 1e-12).
    pub tolerance: f64,
}

impl Default for ModeSearch {
    fn default() -> Self {
        Self {
            modes: 3,
            scan_step: 3e-3,
            tolerance: 1e-12,
        }
    }
}

fn sign(v: f64) -> bool {
    v > 0.0
}

/// Relative half-width of the first bracket around a mode's previous value.
const FOLLOW_WIDTH: f64 = 2e-3;
/// First bracket half-width of a linearly predicted mode, as a fraction of the predicted change.
const LINEAR_WIDTH: f64 = 0.25;
/// First bracket half-width of a quadratically predicted mode, as a multiple of the quadratic
/// term (the change from the linear prediction).
const QUADRATIC_WIDTH: f64 = 1.0;
/// Smallest relative half-width of a predicted mode's first bracket.
const MIN_PREDICTED_WIDTH: f64 = 1e-7;
/// Largest relative change from the previous value that is predicted; beyond it the curve is
/// not smooth on the grid (e.g. near an osculation) and no prediction is made.
const MAX_PREDICTED_CHANGE: f64 = 0.2;
/// The quadratic term is used only while it is at most this fraction of the linear change.
const MAX_QUADRATIC_TERM: f64 = 0.5;

/// Where the search for a followed mode starts.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Seed {
    /// The mode's value at the nearest frequency where it is known (m/s).
    previous: f64,
    /// Predicted value and half-width of the first bracket around it (m/s), where the curve
    /// is smooth enough on the grid to predict.
    prediction: Option<(f64, f64)>,
}

impl Seed {
    /// The mode's value at a nearby frequency, without a prediction.
    fn previous(c: f64) -> Self {
        Self {
            previous: c,
            prediction: None,
        }
    }

    /// The mode at `frequency` from its value `c0` at `f0`, the nearest frequency where it is
    /// known, and its values `others` (frequency, phase velocity) at up to two more distinct
    /// frequencies, nearer first: the polynomial through them (an extrapolation or an
    /// interpolation), with a first bracket sized by its highest-order term. The quadratic is
    /// used only where its correction to the straight line is small, and nothing is predicted
    /// where the change from `c0` would exceed [`MAX_PREDICTED_CHANGE`].
    fn predicted(frequency: f64, (f0, c0): (f64, f64), others: &[(f64, f64)]) -> Self {
        let Some(&(f1, c1)) = others.first() else {
            return Self::previous(c0);
        };
        let trusted = |guess: f64, width: f64| {
            ((guess - c0).abs() <= MAX_PREDICTED_CHANGE * c0.abs())
                .then(|| (guess, width.max(MIN_PREDICTED_WIDTH * c0.abs())))
        };
        // Newton's divided differences.
        let d01 = (c1 - c0) / (f1 - f0);
        let linear = c0 + d01 * (frequency - f0);
        let step = (linear - c0).abs();
        let quadratic = others.get(1).and_then(|&(f2, c2)| {
            let d012 = ((c2 - c1) / (f2 - f1) - d01) / (f2 - f0);
            let term = d012 * (frequency - f0) * (frequency - f1);
            (term.abs() <= MAX_QUADRATIC_TERM * step)
                .then(|| trusted(linear + term, QUADRATIC_WIDTH * term.abs()))
                .flatten()
        });
        Self {
            previous: c0,
            prediction: quadratic.or_else(|| trusted(linear, LINEAR_WIDTH * step)),
        }
    }

    /// Seeds at `frequency` for every mode found at the frequency `history[0]`, from the modes
    /// at up to three nearby frequencies (`history`: frequency and ascending modes, distinct
    /// frequencies, nearest first); each mode is predicted from the frequencies where it exists.
    pub(crate) fn all(frequency: f64, history: &[(f64, &[f64])]) -> Vec<Self> {
        let Some((&(f0, first), rest)) = history.split_first() else {
            return Vec::new();
        };
        first
            .iter()
            .enumerate()
            .map(|(m, &c0)| {
                let others: Vec<(f64, f64)> = rest
                    .iter()
                    .take(2)
                    .map_while(|(f, roots)| Some((*f, *roots.get(m)?)))
                    .collect();
                Self::predicted(frequency, (f0, c0), &others)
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
        self.scan(func, frequency, func.search_range(), Vec::new(), self.modes)
    }

    /// Scan (c_lo, c_hi) for roots, appending to `roots` until it holds `max_roots`.
    ///
    /// The step is the smaller of [`Self::scan_step`] and the step over which the vertical phase
    /// of a P or S wave in any layer advances by [`PHASE_STEP`] (see [`PhaseLimit`]): where
    /// c exceeds a soft layer's wave speed at high frequency, modes trapped in it crowd
    /// together, about pi apart in that phase.
    ///
    /// Besides sign changes between scan points, a local minimum of |F| between three points of
    /// one sign is examined: F is minimised (golden section, in the direction of its sign) on
    /// the two steps around it, and where it changes sign there, the pair of close roots the
    /// coarse grid stepped over (two modes osculating, channel waves of a buried soft layer) is
    /// bracketed and refined; so is a fall of |F| over the last step, towards `c_hi`.
    fn scan<F: SecularFunction + ?Sized>(
        &self,
        func: &F,
        frequency: f64,
        (c_lo, c_hi): (f64, f64),
        mut roots: Vec<f64>,
        max_roots: usize,
    ) -> Result<Vec<f64>, ModeError> {
        let omega = 2.0 * std::f64::consts::PI * frequency;
        let f = |c: f64| func.value(c, omega);
        let limit = PhaseLimit::new(func.profile(), omega, c_hi);
        let mut before: Option<(f64, f64)> = None;
        let mut a = c_lo;
        let mut fa = f(a);
        while roots.len() < max_roots && a < c_hi {
            let b = (a * (1.0 + self.scan_step)).min(limit.next(a)).min(c_hi);
            let fb = f(b);
            if fa == 0.0 || sign(fa) != sign(fb) {
                roots.push(self.refine(&f, a, b, fa, fb, frequency)?);
                before = None;
            } else {
                if let Some((p, fp)) = before {
                    let dip = sign(fp) == sign(fa) && fa.abs() < fp.abs() && fa.abs() < fb.abs();
                    if let Some((x, fx)) = dip.then(|| opposite_sign_point(&f, p, b, fa)).flatten()
                    {
                        roots.push(self.refine(&f, p, x, fp, fx, frequency)?);
                        roots.push(self.refine(&f, x, b, fx, fb, frequency)?);
                    }
                }
                before = Some((a, fa));
            }
            a = b;
            fa = fb;
        }
        // The last step has no point beyond it: a pair there shows as |F| falling towards c_hi.
        if let Some((p, fp)) = before.filter(|_| roots.len() < max_roots) {
            if sign(fp) == sign(fa) && fa.abs() < fp.abs() {
                if let Some((x, fx)) = opposite_sign_point(&f, p, a, fa) {
                    roots.push(self.refine(&f, p, x, fp, fx, frequency)?);
                    roots.push(self.refine(&f, x, a, fx, fa, frequency)?);
                }
            }
        }
        roots.truncate(max_roots);
        Ok(roots)
    }

    /// The lowest mode at `frequency` (Hz) below `c_limit` (m/s), by a full scan from c_min with
    /// pair detection; `None` if there is none. Used to verify a followed fundamental mode.
    pub(crate) fn lowest_below<F: SecularFunction + ?Sized>(
        &self,
        func: &F,
        frequency: f64,
        c_limit: f64,
    ) -> Result<Option<f64>, ModeError> {
        let (c_min, c_max) = func.search_range();
        let roots = self.scan(func, frequency, (c_min, c_limit.min(c_max)), Vec::new(), 1)?;
        Ok(roots.first().copied())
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
            // The predicted bracket, if any and if it holds a sign change.
            let predicted = seed.prediction.and_then(|(guess, w)| {
                let a = (guess - w).max(lower);
                let b = (guess + w).min(c_max);
                // Also rejects NaN.
                if a.partial_cmp(&b) != Some(std::cmp::Ordering::Less) {
                    return None;
                }
                let (fa, fb) = (f(a), f(b));
                (sign(fa) != sign(fb) || fa == 0.0).then_some((a, b, fa, fb))
            });
            // Else a growing bracket around the previous value.
            let found = predicted.or_else(|| {
                let guess = seed.previous;
                let mut w = FOLLOW_WIDTH * guess;
                loop {
                    let a = (guess - w).max(lower);
                    let b = (guess + w).min(c_max);
                    let (fa, fb) = (f(a), f(b));
                    if sign(fa) != sign(fb) || fa == 0.0 {
                        break Some((a, b, fa, fb));
                    }
                    if a <= lower && b >= c_max {
                        break None;
                    }
                    w *= 4.0;
                }
            });
            let Some((a, b, fa, fb)) = found else {
                // The mode left the range (above its cut-off as frequency falls): stop here.
                break;
            };
            if fa != 0.0 && sign(fa) != below {
                return Ok(None);
            }
            // A bracket wider than one scan step may hold several roots: take its lowest.
            let root = if b > a * (1.0 + self.scan_step) {
                match self.scan(func, frequency, (a, b), Vec::new(), 1)?.first() {
                    Some(&r) => r,
                    None => return Ok(None),
                }
            } else {
                self.refine(&f, a, b, fa, fb, frequency)?
            };
            if root <= lower && m > 0 {
                return Ok(None);
            }
            roots.push(root);
            lower = root * (1.0 + 1e-10);
        }
        if roots.is_empty() {
            return Ok(None);
        }
        // Modes enter at their cut-off, c = c_max: while fewer than wanted are known, scan above
        // the highest one (an odd number entering would also flip the sign of F at c_max, an
        // even number would not).
        if roots.len() < self.modes {
            return self
                .scan(func, frequency, (lower, c_max), roots, self.modes)
                .map(Some);
        }
        Ok(Some(roots))
    }

    /// Modes on a frequency grid (Hz, ascending): `result[m][i]` is mode m at `frequencies[i]`,
    /// `None` below its cut-off (and for every mode where none is trapped). Each mode is
    /// predicted from its values at the two or three previous frequencies (see module docs).
    pub fn curves<F: SecularFunction + ?Sized>(
        &self,
        func: &F,
        frequencies: &[f64],
    ) -> Result<Vec<Vec<Option<f64>>>, ModeError> {
        let mut out = vec![vec![None; frequencies.len()]; self.modes];
        // The modes at the (up to) three previous frequencies, nearest first.
        let mut history: Vec<(f64, Vec<f64>)> = Vec::with_capacity(4);
        for (i, &fr) in frequencies.iter().enumerate() {
            let past: Vec<(f64, &[f64])> =
                history.iter().map(|(f, r)| (*f, r.as_slice())).collect();
            let roots = self.follow_seeded(func, fr, &Seed::all(fr, &past))?;
            for (m, &c) in roots.iter().enumerate() {
                out[m][i] = Some(c);
            }
            history.insert(0, (fr, roots));
            history.truncate(3);
        }
        Ok(out)
    }
}

/// Largest phase advance (rad) of any layer's vertical P or S wave over one scan step.
const PHASE_STEP: f64 = std::f64::consts::FRAC_PI_4;

/// Limits the scan step by the vertical phases x = omega h sqrt(1/v^2 - 1/c^2) of the P and S
/// waves of every layer (real for c > v): the next point is the first c where some layer's
/// phase has advanced by [`PHASE_STEP`].
struct PhaseLimit {
    /// (omega h, 1 / v^2) per layer and wave type.
    terms: Vec<(f64, f64)>,
}

impl PhaseLimit {
    /// The limits of `profile`'s layers at `omega` for a scan up to `c_hi`: only waves slower
    /// than `c_hi` whose phase can reach [`PHASE_STEP`] (omega h / v > PHASE_STEP) ever bind.
    fn new(profile: &super::Profile, omega: f64, c_hi: f64) -> Self {
        let terms = profile
            .layers()
            .iter()
            .flat_map(|l| {
                let m = &l.material;
                [m.p_wave_speed(), m.shear_wave_speed()].map(|v| (omega * l.thickness, v))
            })
            .filter(|&(wh, v)| v < c_hi && wh / v > PHASE_STEP)
            .map(|(wh, v)| (wh, v.powi(-2)))
            .collect();
        Self { terms }
    }

    /// The next scan point after `a` (m/s); infinite where no phase limits it.
    fn next(&self, a: f64) -> f64 {
        let inv_a2 = 1.0 / (a * a);
        let mut b = f64::INFINITY;
        for &(wh, inv_v2) in &self.terms {
            let x = if inv_a2 < inv_v2 {
                wh * (inv_v2 - inv_a2).sqrt()
            } else {
                0.0
            };
            let q = (x + PHASE_STEP) / wh;
            let inv_b2 = inv_v2 - q * q;
            if inv_b2 > 0.0 {
                b = b.min(1.0 / inv_b2.sqrt());
            }
        }
        b
    }
}

/// A point in (a, b) where `f` has the sign opposite to `f_mid` (the value at a local minimum
/// of |f| inside), found by golden-section search for the extremum of `f`; `None` if the
/// extremum does not cross zero (to 1e-13 relative in the abscissa).
fn opposite_sign_point(f: &impl Fn(f64) -> f64, a: f64, b: f64, f_mid: f64) -> Option<(f64, f64)> {
    const INV_PHI: f64 = 0.618_033_988_749_894_8;
    let toward_zero = |v: f64| if f_mid > 0.0 { v } else { -v };
    let (mut lo, mut hi) = (a, b);
    let mut x1 = hi - INV_PHI * (hi - lo);
    let mut x2 = lo + INV_PHI * (hi - lo);
    let (mut g1, mut g2) = (toward_zero(f(x1)), toward_zero(f(x2)));
    while hi - lo > 1e-13 * hi {
        if g1 < 0.0 {
            return Some((x1, f(x1)));
        }
        if g2 < 0.0 {
            return Some((x2, f(x2)));
        }
        if g1 < g2 {
            hi = x2;
            x2 = x1;
            g2 = g1;
            x1 = hi - INV_PHI * (hi - lo);
            g1 = toward_zero(f(x1));
        } else {
            lo = x1;
            x1 = x2;
            g1 = g2;
            x2 = lo + INV_PHI * (hi - lo);
            g2 = toward_zero(f(x2));
        }
    }
    None
}
