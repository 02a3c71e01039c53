//! The fast delta-matrix algorithm (FDMA) with scaling.
//!
//! Buchen, P. W. & Ben-Hador, R. (1996), *Free-mode surface-wave computations*, Geophys. J.
//! Int. 124, 869-887: the 5-component delta vector X, started at the free surface from the top
//! layer, is carried down through each interface by the layer's hyperbolic (or trigonometric)
//! terms and the interface constants, and F = X2 + s X3 - r (X4 + s X5) with the half-space's
//! r = sqrt(1 - c^2/alpha^2), s = sqrt(1 - c^2/beta^2).
//!
//! Every output component of a layer step is bilinear in one P term (cosh, sinh) and one S term,
//! except the constant path of X1. Each layer's terms are therefore multiplied by
//! exp(-k (r + s) h) (cosh and sinh by their own exp(-k r h), exp(-k s h); the constant path by
//! the product), a positive factor, and X is rescaled by an exact power of two whenever its
//! largest component leaves [2^-500, 2^501) after a layer (and once more at the end): the sign
//! of F is kept and nothing can overflow, whatever the depth and frequency.
//!
//! The powers of two are multiplied back at the end, so F is the (smooth) scaled secular
//! function itself, not a renormalised one. This matters for the root search: at a
//! mode the delta vector below some layer is nearly the zero vector (the coefficient of the
//! growing wave vanishes), and renormalising it by its own length would turn the simple zero of
//! F into a jump of F between two values of opposite sign, on which Brent's method can only
//! bisect. Only where the accumulated factor leaves [2^-900, 2^900] (far beyond any realistic
//! profile) is it clamped, continuously, to that range.

use super::{search_range, Profile, SecularFunction};

/// Per-layer constants of the recursion, precomputed once per profile.
#[derive(Debug, Clone, Copy)]
struct LayerTerms {
    thickness: f64,
    inv_alpha2: f64,
    inv_beta2: f64,
    /// 2 (beta^2 - (rho_below / rho) beta_below^2): eta = this / c^2.
    eta_c2: f64,
    /// rho_below / rho.
    density_ratio: f64,
}

/// Scaled fast delta-matrix secular function of a layered profile.
#[derive(Debug, Clone)]
pub struct FastDelta {
    profile: Profile,
    layers: Vec<LayerTerms>,
    top_beta2: f64,
    hs_inv_alpha2: f64,
    hs_inv_beta2: f64,
    /// [`search_range`] of the profile, computed once (it solves a Rayleigh equation per
    /// material, and the mode search asks for it at every frequency).
    range: (f64, f64),
}

impl FastDelta {
    /// The secular function of `profile`.
    pub fn new(profile: &Profile) -> Self {
        let mats: Vec<_> = profile.materials().copied().collect();
        let layers = profile
            .layers()
            .iter()
            .enumerate()
            .map(|(i, l)| {
                let (m, below) = (&l.material, &mats[i + 1]);
                let density_ratio = below.density / m.density;
                LayerTerms {
                    thickness: l.thickness,
                    inv_alpha2: m.p_wave_speed().powi(-2),
                    inv_beta2: m.shear_wave_speed().powi(-2),
                    eta_c2: 2.0
                        * (m.shear_wave_speed().powi(2)
                            - density_ratio * below.shear_wave_speed().powi(2)),
                    density_ratio,
                }
            })
            .collect();
        let hs = profile.half_space_material();
        Self {
            profile: profile.clone(),
            layers,
            top_beta2: mats[0].shear_wave_speed().powi(2),
            hs_inv_alpha2: hs.p_wave_speed().powi(-2),
            hs_inv_beta2: hs.shear_wave_speed().powi(-2),
            range: search_range(profile),
        }
    }
}

/// Scaled terms of one wave type in one layer: (C, r S, S / r, e^-x) where for
/// q = 1 - c^2/v^2 > 0, r = sqrt(q), x = k r h: C = cosh x e^-x, S = sinh x e^-x;
/// for q < 0, r = i sqrt(-q): C = cos x, r S = -sqrt(-q) sin x, S / r = sin x / sqrt(-q),
/// and the scale factor is 1 (x = 0). S / r stays finite (-> k h) as q -> 0.
#[inline]
fn wave_terms(q: f64, k: f64, h: f64) -> (f64, f64, f64, f64) {
    if q > 0.0 {
        let r = q.sqrt();
        let x = k * r * h;
        // e^-x and e^-2x - 1; exp_m1 (twice the cost of exp) only where 1 - e^-2x cancels.
        let (e, em1) = if x > 0.5 {
            let e = (-x).exp();
            (e, e * e - 1.0)
        } else {
            let m = (-x).exp_m1();
            (1.0 + m, m * (2.0 + m))
        };
        let c = 1.0 + 0.5 * em1;
        let s = -0.5 * em1;
        let s_over_r = if x > 1e-12 { s / r } else { k * h };
        (c, r * s, s_over_r, e)
    } else {
        let r = (-q).sqrt();
        let x = k * r * h;
        let (sin, cos) = x.sin_cos();
        let s_over_r = if x > 1e-12 { sin / r } else { k * h };
        (cos, -r * sin, s_over_r, 1.0)
    }
}

/// 2^e for -1022 <= e <= 1023 (exact).
#[inline]
fn pow2(e: i64) -> f64 {
    f64::from_bits(((1023 + e) as u64) << 52)
}

/// Binary exponent of the largest |component| of the delta vector: -1023 for zero (or
/// subnormal), 1024 for a non-finite component.
#[inline]
fn max_exponent(x: &[f64; 5]) -> i64 {
    let m = x.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    ((m.to_bits() >> 52) & 0x7ff) as i64 - 1023
}

/// Divides x by 2^e (exact) and adds e to `exponent`.
#[inline]
fn rescale(x: &mut [f64; 5], exponent: &mut i64, e: i64) {
    let scale = pow2(-e);
    x.iter_mut().for_each(|v| *v *= scale);
    *exponent += e;
}

impl SecularFunction for FastDelta {
    fn value(&self, c: f64, omega: f64) -> f64 {
        let k = omega / c;
        let c2 = c * c;
        let inv_c2 = 1.0 / c2;
        let t = 2.0 - c2 / self.top_beta2;
        // Free-surface start (mu^2 dropped: a positive factor).
        let mut x = [2.0 * t, -t * t, 0.0, 0.0, -4.0];
        // X is kept as x 2^exponent.
        let mut exponent: i64 = 0;
        for l in &self.layers {
            let eps = l.density_ratio;
            let eta = l.eta_c2 * inv_c2;
            let a = eps + eta;
            let ak = a - 1.0;
            let b = 1.0 - eta;
            let bk = b - 1.0;
            let (ca, r_sa, sa_r, fa) = wave_terms(1.0 - c2 * l.inv_alpha2, k, l.thickness);
            let (cb, s_sb, sb_s, fb) = wave_terms(1.0 - c2 * l.inv_beta2, k, l.thickness);
            let x1 = x[0] * (fa * fb);
            let p1 = cb * x[1] + s_sb * x[2];
            let p2 = cb * x[3] + s_sb * x[4];
            let p3 = sb_s * x[1] + cb * x[2];
            let p4 = sb_s * x[3] + cb * x[4];
            let q1 = ca * p1 - r_sa * p2;
            let q2 = -sa_r * p3 + ca * p4;
            let q3 = ca * p3 - r_sa * p4;
            let q4 = -sa_r * p1 + ca * p2;
            let y1 = ak * x1 + a * q1;
            let y2 = a * x1 + ak * q2;
            let z1 = b * x1 + bk * q1;
            let z2 = bk * x1 + b * q2;
            x = [
                bk * y1 + b * y2,
                a * y1 + ak * y2,
                eps * q3,
                eps * q4,
                bk * z1 + b * z2,
            ];
            // Rescale by a power of two (exact) once the largest component leaves
            // [2^-500, 2^501): a single layer cannot move it near over- or underflow, and the
            // rarely taken branch keeps the rescaling off the recursion's critical path.
            let e = max_exponent(&x);
            if (-1022..-500).contains(&e) || (501..=1023).contains(&e) {
                rescale(&mut x, &mut exponent, e);
            }
        }
        // Bring the largest component into [1, 2).
        let e = max_exponent(&x);
        if (-1022..=1023).contains(&e) {
            rescale(&mut x, &mut exponent, e);
        }
        let r = (1.0 - c2 * self.hs_inv_alpha2).max(0.0).sqrt();
        let s = (1.0 - c2 * self.hs_inv_beta2).max(0.0).sqrt();
        let f = x[1] + s * x[2] - r * (x[3] + s * x[4]);
        if (-899..=899).contains(&exponent) {
            return f * pow2(exponent);
        }
        // Clamp the accumulated factor |X| = max|x| 2^exponent continuously to [2^-900, 2^900].
        let norm = x.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
        if norm == 0.0 {
            return f;
        }
        let magnitude = (norm * pow2(exponent.clamp(-1000, 1000))).clamp(pow2(-900), pow2(900));
        f / norm * magnitude
    }

    fn profile(&self) -> &Profile {
        &self.profile
    }

    fn search_range(&self) -> (f64, f64) {
        self.range
    }
}
