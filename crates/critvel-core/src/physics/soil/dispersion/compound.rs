//! Compound-matrix secular function, an independent formulation used to check [`super::FastDelta`].
//!
//! The P-SV motion e^{i(k x - omega t)} of a layer obeys d r / dz = A r with
//! r = (u_x, -i u_z, tau_zx, -i tau_zz) and z downward (Aki & Richards 2002, eq. 7.28):
//!
//! ```text
//!     | 0                    k          1/mu   0            |
//! A = | -k lambda/M          0          0      1/M          |   M = lambda + 2 mu,
//!     | k^2 zeta - omega^2 rho 0        0      k lambda/M   |   zeta = 4 mu (lambda + mu) / M
//!     | 0                    -omega^2 rho -k   0            |
//! ```
//!
//! with eigenvalues -+nu_p, -+nu_s (nu^2 = k^2 - omega^2 / v^2) and analytic eigenvectors. In
//! the half-space only the two decaying solutions exist; their 4x2 solution matrix is carried up
//! to the surface through each layer by exp(-A h) = E diag(e^{-lambda_i h}) E^-1. A mode needs a
//! combination with zero surface traction, i.e. a zero 2x2 minor of the traction rows. Carrying
//! the six 2x2 minors (the second compound matrix, C2(E) diag(e^{-(lambda_i + lambda_j) h})
//! C2(E^-1)) instead of the solutions removes the cancellation of growing exponentials; scaling
//! the diagonal by its largest modulus keeps every number bounded. The result is real up to
//! rounding; its real part is returned.

use num_complex::Complex64 as C64;

use super::{Profile, SecularFunction};
use crate::physics::soil::Material;

/// Compound-matrix secular function of a layered profile (complex arithmetic).
#[derive(Debug, Clone)]
pub struct Compound {
    profile: Profile,
}

impl Compound {
    /// The secular function of `profile`.
    pub fn new(profile: &Profile) -> Self {
        Self {
            profile: profile.clone(),
        }
    }
}

/// Index pairs (i, j), i < j, ordering the six 2x2 minors.
const PAIRS: [(usize, usize); 6] = [(0, 1), (0, 2), (0, 3), (1, 2), (1, 3), (2, 3)];

type Mat4 = [[C64; 4]; 4];

/// Eigen-decomposition of A for `material` at (k, omega): eigenvalues
/// [-nu_p, -nu_s, +nu_p, +nu_s] and the eigenvectors as the columns of E.
fn eigensystem(m: &Material, k: f64, omega: f64) -> ([C64; 4], Mat4) {
    let mu = m.shear_modulus();
    let ks2 = omega * omega / m.shear_wave_speed().powi(2);
    let kp2 = omega * omega / m.p_wave_speed().powi(2);
    let nu_p = C64::new(k * k - kp2, 0.0).sqrt();
    let nu_s = C64::new(k * k - ks2, 0.0).sqrt();
    let kc = C64::new(k, 0.0);
    let g = C64::new(-mu * (2.0 * k * k - ks2), 0.0);
    let two_mu_k = 2.0 * mu * k;
    let cols = [
        [kc, nu_p, -nu_p * two_mu_k, g],
        [nu_s, kc, g, -nu_s * two_mu_k],
        [kc, -nu_p, nu_p * two_mu_k, g],
        [-nu_s, kc, g, nu_s * two_mu_k],
    ];
    let mut e = [[C64::new(0.0, 0.0); 4]; 4];
    for (j, col) in cols.iter().enumerate() {
        for i in 0..4 {
            e[i][j] = col[i];
        }
    }
    ([-nu_p, -nu_s, nu_p, nu_s], e)
}

/// Inverse of a 4x4 complex matrix by Gauss-Jordan elimination with partial pivoting.
fn inverse(a: &Mat4) -> Mat4 {
    let mut m = *a;
    let mut inv = [[C64::new(0.0, 0.0); 4]; 4];
    for (i, row) in inv.iter_mut().enumerate() {
        row[i] = C64::new(1.0, 0.0);
    }
    for col in 0..4 {
        let piv = (col..4)
            .max_by(|&x, &y| m[x][col].norm().total_cmp(&m[y][col].norm()))
            .unwrap_or(col);
        m.swap(col, piv);
        inv.swap(col, piv);
        let d = C64::new(1.0, 0.0) / m[col][col];
        for j in 0..4 {
            m[col][j] *= d;
            inv[col][j] *= d;
        }
        for r in 0..4 {
            if r != col {
                let f = m[r][col];
                for j in 0..4 {
                    let (mc, ic) = (m[col][j], inv[col][j]);
                    m[r][j] -= f * mc;
                    inv[r][j] -= f * ic;
                }
            }
        }
    }
    inv
}

/// Second compound matrix of a 4x4 matrix: element ((i,j),(k,l)) = a_ik a_jl - a_il a_jk.
fn compound2(a: &Mat4) -> [[C64; 6]; 6] {
    let mut c = [[C64::new(0.0, 0.0); 6]; 6];
    for (p, &(i, j)) in PAIRS.iter().enumerate() {
        for (q, &(k, l)) in PAIRS.iter().enumerate() {
            c[p][q] = a[i][k] * a[j][l] - a[i][l] * a[j][k];
        }
    }
    c
}

fn mat_vec6(a: &[[C64; 6]; 6], v: &[C64; 6]) -> [C64; 6] {
    let mut out = [C64::new(0.0, 0.0); 6];
    for (o, row) in out.iter_mut().zip(a) {
        *o = row.iter().zip(v).map(|(x, y)| x * y).sum();
    }
    out
}

impl SecularFunction for Compound {
    fn value(&self, c: f64, omega: f64) -> f64 {
        let k = omega / c;
        // Decaying half-space solutions: the first two eigenvectors.
        let (_, e) = eigensystem(self.profile.half_space_material(), k, omega);
        let mut minors = [C64::new(0.0, 0.0); 6];
        for (p, &(i, j)) in PAIRS.iter().enumerate() {
            minors[p] = e[i][0] * e[j][1] - e[j][0] * e[i][1];
        }
        for layer in self.profile.layers().iter().rev() {
            let h = layer.thickness;
            let (lambda, e) = eigensystem(&layer.material, k, omega);
            let c_e = compound2(&e);
            let c_einv = compound2(&inverse(&e));
            // diag(exp(-(lambda_i + lambda_j) h)) scaled by its largest modulus.
            let expo: Vec<C64> = PAIRS
                .iter()
                .map(|&(i, j)| -(lambda[i] + lambda[j]) * h)
                .collect();
            let top = expo.iter().map(|z| z.re).fold(f64::NEG_INFINITY, f64::max);
            let mut v = mat_vec6(&c_einv, &minors);
            for (vp, z) in v.iter_mut().zip(&expo) {
                *vp *= (z - top).exp();
            }
            minors = mat_vec6(&c_e, &v);
            let norm = minors.iter().fold(0.0_f64, |m, z| m.max(z.norm()));
            if norm > 0.0 {
                minors.iter_mut().for_each(|z| *z /= norm);
            }
        }
        // Minor of the traction rows (2, 3).
        minors[5].re
    }

    fn profile(&self) -> &Profile {
        &self.profile
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn eigenvectors_satisfy_the_first_order_system() {
        let m = Material::new(40e6, 0.35, 2000.0, 0.0).unwrap();
        let (k, omega) = (0.9, 2.0 * std::f64::consts::PI * 12.0);
        let (mu, lam) = (m.shear_modulus(), m.lame_lambda());
        let big_m = lam + 2.0 * mu;
        let zeta = 4.0 * mu * (lam + mu) / big_m;
        let rho = m.density;
        let a = [
            [0.0, k, 1.0 / mu, 0.0],
            [-k * lam / big_m, 0.0, 0.0, 1.0 / big_m],
            [
                k * k * zeta - omega * omega * rho,
                0.0,
                0.0,
                k * lam / big_m,
            ],
            [0.0, -omega * omega * rho, -k, 0.0],
        ];
        let (lambda, e) = eigensystem(&m, k, omega);
        for j in 0..4 {
            for i in 0..4 {
                let av: C64 = (0..4).map(|l| e[l][j] * a[i][l]).sum();
                let scale: f64 = (0..4).map(|l| e[l][j].norm() * a[i][l].abs()).sum::<f64>() + 1.0;
                assert!(
                    (av - lambda[j] * e[i][j]).norm() < 1e-12 * scale,
                    "row {i} col {j}"
                );
            }
        }
    }
}
