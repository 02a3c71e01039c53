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
//! the product), a positive factor, and X is renormalised by its largest component after every
//! layer: the sign of F is kept and nothing can overflow, whatever the depth and frequency.

use super::{Profile, SecularFunction};

/// Per-layer constants of the recursion, precomputed once per profile.
#[derive(Debug, Clone, Copy)]
struct LayerTerms {
    thickness: f64,
    inv_alpha2: f64,
    inv_beta2: f64,
    beta2: f64,
    /// beta^2 of the material below.
    beta2_below: f64,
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
                LayerTerms {
                    thickness: l.thickness,
                    inv_alpha2: m.p_wave_speed().powi(-2),
                    inv_beta2: m.shear_wave_speed().powi(-2),
                    beta2: m.shear_wave_speed().powi(2),
                    beta2_below: below.shear_wave_speed().powi(2),
                    density_ratio: below.density / m.density,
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
        }
    }
}

/// Scaled terms of one wave type in one layer: (C, r S, S / r, exponent) where for
/// q = 1 - c^2/v^2 > 0, r = sqrt(q), x = k r h: C = cosh x e^-x, S = sinh x e^-x, exponent = x;
/// for q < 0, r = i sqrt(-q): C = cos x, r S = -sqrt(-q) sin x, S / r = sin x / sqrt(-q),
/// exponent 0. S / r stays finite (-> k h) as q -> 0.
#[inline]
fn wave_terms(q: f64, k: f64, h: f64) -> (f64, f64, f64, f64) {
    if q > 0.0 {
        let r = q.sqrt();
        let x = k * r * h;
        let em1 = (-2.0 * x).exp_m1(); // e^-2x - 1, accurate for small x
        let c = 1.0 + 0.5 * em1;
        let s = -0.5 * em1;
        let s_over_r = if x > 1e-12 { k * h * s / x } else { k * h };
        (c, r * s, s_over_r, x)
    } else {
        let r = (-q).sqrt();
        let x = k * r * h;
        let (sin, cos) = x.sin_cos();
        let s_over_r = if x > 1e-12 { k * h * sin / x } else { k * h };
        (cos, -r * sin, s_over_r, 0.0)
    }
}

impl SecularFunction for FastDelta {
    fn value(&self, c: f64, omega: f64) -> f64 {
        let k = omega / c;
        let c2 = c * c;
        let t = 2.0 - c2 / self.top_beta2;
        // Free-surface start (mu^2 dropped: a positive factor).
        let mut x = [2.0 * t, -t * t, 0.0, 0.0, -4.0];
        for l in &self.layers {
            let gamma1 = l.beta2 / c2;
            let gamma2 = l.beta2_below / c2;
            let eps = l.density_ratio;
            let eta = 2.0 * (gamma1 - eps * gamma2);
            let a = eps + eta;
            let ak = a - 1.0;
            let b = 1.0 - eta;
            let bk = b - 1.0;
            let (ca, r_sa, sa_r, ea) = wave_terms(1.0 - c2 * l.inv_alpha2, k, l.thickness);
            let (cb, s_sb, sb_s, eb) = wave_terms(1.0 - c2 * l.inv_beta2, k, l.thickness);
            let x1 = x[0] * (-(ea + eb)).exp();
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
            let norm = x.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
            if norm > 0.0 {
                let inv = 1.0 / norm;
                x.iter_mut().for_each(|v| *v *= inv);
            }
        }
        let r = (1.0 - c2 * self.hs_inv_alpha2).max(0.0).sqrt();
        let s = (1.0 - c2 * self.hs_inv_beta2).max(0.0).sqrt();
        x[1] + s * x[2] - r * (x[3] + s * x[4])
    }

    fn profile(&self) -> &Profile {
        &self.profile
    }
}
