//! Bracketed scalar root finding (Brent's method).
//!
//! Brent, R. P. (1973), *Algorithms for Minimization without Derivatives*, ch. 4: inverse
//! quadratic interpolation and secant steps, safeguarded by bisection, so that the bracket
//! always shrinks and convergence is guaranteed for a continuous function with a sign change.

/// Iteration limit of [`brent`] (it converges in far fewer for any continuous function).
const MAX_ITERATIONS: usize = 200;

/// Why a bracketed root search failed.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum RootError {
    /// `f(a)` and `f(b)` have the same sign.
    #[error("f(a) and f(b) have the same sign: no root bracketed")]
    NotBracketed,
    /// The function returned NaN at the given abscissa.
    #[error("the function is NaN at {0}")]
    NotANumber(f64),
    /// The iteration limit (200) was reached before the bracket met the tolerance.
    #[error("no convergence in {MAX_ITERATIONS} iterations")]
    NoConvergence,
}

/// Root of `f` in `[a, b]` where `f(a)` and `f(b)` (passed as `fa`, `fb`, already computed)
/// have opposite signs (or one is zero). Converges to an interval of width below
/// `2 * (4 eps |x| + xtol)`.
pub(crate) fn brent<F: FnMut(f64) -> f64>(
    mut f: F,
    a: f64,
    b: f64,
    fa: f64,
    fb: f64,
    xtol: f64,
) -> Result<f64, RootError> {
    if fa == 0.0 {
        return Ok(a);
    }
    if fb == 0.0 {
        return Ok(b);
    }
    if fa.is_nan() {
        return Err(RootError::NotANumber(a));
    }
    if fb.is_nan() {
        return Err(RootError::NotANumber(b));
    }
    if (fa > 0.0) == (fb > 0.0) {
        return Err(RootError::NotBracketed);
    }
    // b is the best estimate, a the previous one, c the contrapoint (f(b), f(c) differ in sign).
    let (mut a, mut b, mut fa, mut fb) = (a, b, fa, fb);
    let (mut c, mut fc) = (a, fa);
    let mut d = b - a;
    let mut e = d;
    for _ in 0..MAX_ITERATIONS {
        if (fb > 0.0) == (fc > 0.0) {
            c = a;
            fc = fa;
            d = b - a;
            e = d;
        }
        if fc.abs() < fb.abs() {
            a = b;
            b = c;
            c = a;
            fa = fb;
            fb = fc;
            fc = fa;
        }
        let tol = 2.0 * f64::EPSILON * b.abs() + 0.5 * xtol;
        let m = 0.5 * (c - b);
        if m.abs() <= tol || fb == 0.0 {
            return Ok(b);
        }
        if e.abs() >= tol && fa.abs() > fb.abs() {
            // Interpolation step: secant (two points) or inverse quadratic (three).
            let s = fb / fa;
            let (mut p, mut q);
            if a == c {
                p = 2.0 * m * s;
                q = 1.0 - s;
            } else {
                let qa = fa / fc;
                let r = fb / fc;
                p = s * (2.0 * m * qa * (qa - r) - (b - a) * (r - 1.0));
                q = (qa - 1.0) * (r - 1.0) * (s - 1.0);
            }
            if p > 0.0 {
                q = -q;
            } else {
                p = -p;
            }
            if 2.0 * p < (3.0 * m * q - (tol * q).abs()).min((e * q).abs()) {
                e = d;
                d = p / q;
            } else {
                d = m;
                e = m;
            }
        } else {
            d = m;
            e = m;
        }
        a = b;
        fa = fb;
        b += if d.abs() > tol { d } else { tol.copysign(m) };
        fb = f(b);
        if fb.is_nan() {
            return Err(RootError::NotANumber(b));
        }
    }
    Err(RootError::NoConvergence)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_cubic_root_to_tolerance() {
        let f = |x: f64| x * x * x - 2.0 * x - 5.0; // Newton's classic, root 2.0945514815423265
        let r = brent(f, 2.0, 3.0, f(2.0), f(3.0), 1e-14).unwrap();
        assert!((r - 2.094_551_481_542_326_5).abs() < 1e-13);
    }

    #[test]
    fn rejects_unbracketed_interval() {
        let f = |x: f64| x * x + 1.0;
        assert_eq!(
            brent(f, -1.0, 1.0, 2.0, 2.0, 1e-12),
            Err(RootError::NotBracketed)
        );
    }

    #[test]
    fn handles_root_at_end_and_steep_functions() {
        let f = |x: f64| (x - 1.0).powi(11);
        let r = brent(f, 0.0, 3.0, f(0.0), f(3.0), 1e-12).unwrap();
        assert!((r - 1.0).abs() < 0.1, "{r}"); // flat root: only the bracket is guaranteed
        assert_eq!(brent(f, 1.0, 3.0, 0.0, f(3.0), 1e-12), Ok(1.0));
    }
}
