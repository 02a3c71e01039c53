//! Equivalent stiffness of the ground under a track (thesis eq. 4.3, after Steenbergen &
//! Metrikine 2007): the soil spring k_eq(k1, omega) (N/m per m) that couples a track of contact
//! half-width b to the surface Green's function u_zz of the soil,
//!
//! k_eq(k1, omega) = 2 pi / int_{-inf}^{inf} u_zz(sqrt(k1^2 + k2^2), omega) sinc^2(k2 b) dk2,
//!
//! with sinc x = sin x / x (1 at x = 0). The integrand is even in k2; it is integrated on
//! [0, K] by adaptive Simpson quadrature, split at the Rayleigh pole of the surface wave when
//! it lies on the path (hysteretic damping keeps it finite), plus the tail beyond
//! K = 2000 / b, where u_zz falls like 1/k and sinc^2 averages 1 / (2 (k2 b)^2):
//! int_K^inf ~ u_zz(K) K / (4 b^2 K^2). On a half-space the static k_eq vanishes
//! (logarithmically) as k1 -> 0: k1 = 0 is a regular argument here, not a special case.

use num_complex::Complex64 as C64;

/// sinc x = sin x / x, with sinc 0 = 1.
fn sinc(x: f64) -> f64 {
    if x.abs() < 1e-8 {
        1.0 - x * x / 6.0
    } else {
        x.sin() / x
    }
}

/// k_eq(k1, omega) (N/m per m) for a surface Green's function `u_zz(k)` (m / N x m^2, radial
/// wavenumber k in rad/m, at the frequency of interest), track half-width `b` (m), and the
/// wavenumber `pole` (rad/m) of the dominant surface wave (omega / c_R; 0 for static), to a
/// relative tolerance of about `tolerance`.
pub fn equivalent_stiffness(
    u_zz: impl Fn(f64) -> C64,
    k1: f64,
    b: f64,
    pole: f64,
    tolerance: f64,
) -> C64 {
    let f = |k2: f64| u_zz((k1 * k1 + k2 * k2).sqrt().max(1e-12)) * sinc(k2 * b).powi(2);
    let big = 2000.0 / b;
    let mut breaks = vec![0.0];
    if pole > k1 {
        let at = (pole * pole - k1 * k1).sqrt();
        if at < big {
            breaks.extend([at * 0.9, at, at * 1.1]);
        }
    }
    breaks.push(big);
    let scale = f(0.0).norm().max(f64::MIN_POSITIVE);
    let mut integral = C64::new(0.0, 0.0);
    for w in breaks.windows(2) {
        integral += adaptive_simpson(
            &f,
            w[0],
            w[1],
            tolerance * scale * (w[1] - w[0]).max(1.0 / b),
            60,
        );
    }
    let tail = u_zz((k1 * k1 + big * big).sqrt()) * big / (4.0 * b * b * big * big);
    2.0 * std::f64::consts::PI / (2.0 * (integral + tail))
}

/// Adaptive Simpson quadrature of a complex function on [a, b] to an absolute tolerance.
fn adaptive_simpson(f: &impl Fn(f64) -> C64, a: f64, b: f64, tol: f64, depth: u32) -> C64 {
    let m = 0.5 * (a + b);
    let (fa, fm, fb) = (f(a), f(m), f(b));
    let whole = (b - a) / 6.0 * (fa + 4.0 * fm + fb);
    refine(f, (a, fa), (m, fm), (b, fb), whole, tol, depth)
}

fn refine(
    f: &impl Fn(f64) -> C64,
    (a, fa): (f64, C64),
    (m, fm): (f64, C64),
    (b, fb): (f64, C64),
    whole: C64,
    tol: f64,
    depth: u32,
) -> C64 {
    let (lm, rm) = (0.5 * (a + m), 0.5 * (m + b));
    let (flm, frm) = (f(lm), f(rm));
    let left = (m - a) / 6.0 * (fa + 4.0 * flm + fm);
    let right = (b - m) / 6.0 * (fm + 4.0 * frm + fb);
    let delta = left + right - whole;
    if depth == 0 || delta.norm() <= 15.0 * tol {
        return left + right + delta / 15.0;
    }
    refine(f, (a, fa), (lm, flm), (m, fm), left, 0.5 * tol, depth - 1)
        + refine(f, (m, fm), (rm, frm), (b, fb), right, 0.5 * tol, depth - 1)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analytical::{half_space_static_green, half_space_surface_green};
    use crate::physics::soil::Material;

    #[test]
    fn static_half_space_limits() {
        let m = Material::new(75e6, 0.40, 2000.0, 0.0).unwrap();
        let b = 1.25;
        let u = |k: f64| C64::new(half_space_static_green(&m, k), 0.0);
        // Short waves (k1 b >> 1): the strip sees u(k1) times int sinc^2 = pi / b, so
        // k_eq -> 2 G k1 b / (1 - nu).
        let k1 = 40.0 / b;
        let keq = equivalent_stiffness(u, k1, b, 0.0, 1e-8);
        let asymptote = 2.0 * m.shear_modulus() * k1 * b / (1.0 - m.poisson_ratio);
        assert!(
            (keq.re / asymptote - 1.0).abs() < 0.02,
            "{keq} vs {asymptote}"
        );
        // It varies with k1 and vanishes (slowly) as k1 -> 0.
        let small = equivalent_stiffness(u, 1e-4, b, 0.0, 1e-8).re;
        let smaller = equivalent_stiffness(u, 1e-6, b, 0.0, 1e-8).re;
        let mid = equivalent_stiffness(u, 0.5, b, 0.0, 1e-8).re;
        assert!(
            smaller < small && small < mid && smaller > 0.0,
            "{smaller} {small} {mid}"
        );
        // Logarithmic: 1 / k_eq grows by a constant per decade of k1.
        let tiny = equivalent_stiffness(u, 1e-8, b, 0.0, 1e-8).re;
        let (d1, d2) = (1.0 / smaller - 1.0 / small, 1.0 / tiny - 1.0 / smaller);
        assert!((d1 / d2 - 1.0).abs() < 0.02, "{d1} {d2}");
    }

    #[test]
    fn damped_dynamic_stiffness_is_finite_and_complex() {
        let m = Material::new(75e6, 0.40, 2000.0, 0.05).unwrap();
        let omega = 2.0 * std::f64::consts::PI * 10.0;
        let pole = omega / m.rayleigh_wave_speed();
        let u = |k: f64| half_space_surface_green(&m, k, omega);
        let a = equivalent_stiffness(u, 0.2, 1.25, pole, 1e-7);
        let b = equivalent_stiffness(u, 0.2, 1.25, pole, 1e-9);
        assert!(a.re.is_finite() && a.im.abs() > 0.0, "{a}");
        assert!((a / b - 1.0).norm() < 1e-4, "converged: {a} vs {b}");
    }
}
