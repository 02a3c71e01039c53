//! Thin-layer method (TLM, Kausel 1981) for the surface response of a layered half-space in the
//! wavenumber-frequency domain: the vertical surface displacement u_zz(k, omega) under a unit
//! vertical surface point load (thesis §5.2, SPEC §4), groundwork for the semi-analytical method.
//!
//! For a wave e^{-i k x} in plane strain (the 3D point-load response depends on (k1, k2) only
//! through k = |k|, with the same equations) write u_x = i v_x so that every matrix is real
//! (complex with damping) and symmetric. The energy density of one Fourier mode is
//!
//! ```text
//! k^2 [(l + 2m) v_x^2 + m u_z^2] + 2k [l v_x u_z' - m v_x' u_z] + (l + 2m) u_z'^2 + m v_x'^2
//!     - omega^2 rho (v_x^2 + u_z^2)
//! ```
//!
//! (l, m the Lamé constants, complex with hysteretic damping, eq. 5.5-5.6). Each sublayer is a
//! linear element in z (nodes at its top and bottom), giving K = k^2 A + k B + G - omega^2 M;
//! the half-space below is represented exactly by its dynamic stiffness (see
//! `half_space_stiffness`). The stiffness matrix is block tridiagonal; one block-Thomas solve
//! per (k, omega) gives the surface displacement.

use num_complex::Complex64 as C64;

use super::Profile;
use crate::analytical::{damped_lame, principal_decaying};

type M2 = [[C64; 2]; 2];

const ZERO: C64 = C64::new(0.0, 0.0);

/// A sublayer: thickness (m) and complex (lambda, mu), density.
#[derive(Debug, Clone, Copy)]
struct Sublayer {
    h: f64,
    lambda: C64,
    mu: C64,
    rho: f64,
}

/// The thin-layer model of a profile at one angular frequency.
#[derive(Debug, Clone)]
pub struct ThinLayerModel {
    sublayers: Vec<Sublayer>,
    half_space: (C64, C64, f64),
    omega: f64,
}

impl ThinLayerModel {
    /// The profile's layers cut into sublayers no thicker than `max_thickness` (m), at
    /// angular frequency `omega` (rad/s) (damping from each material's `damping`).
    pub fn new(profile: &Profile, omega: f64, max_thickness: f64) -> Self {
        let mut sublayers = Vec::new();
        for l in profile.layers() {
            let n = (l.thickness / max_thickness).ceil().max(1.0) as usize;
            let (lambda, mu) = damped_lame(&l.material, omega);
            for _ in 0..n {
                sublayers.push(Sublayer {
                    h: l.thickness / n as f64,
                    lambda,
                    mu,
                    rho: l.material.density,
                });
            }
        }
        let hs = profile.half_space_material();
        let (lambda, mu) = damped_lame(hs, omega);
        Self {
            sublayers,
            half_space: (lambda, mu, hs.density),
            omega,
        }
    }

    /// Vertical surface displacement under a unit vertical surface point load at radial
    /// wavenumber `k` (rad/m, > 0), m / (N x m^2): compare
    /// [`crate::analytical::half_space_surface_green`].
    pub fn surface_displacement(&self, k: f64) -> C64 {
        let n = self.sublayers.len();
        // Diagonal blocks d[i] (node i) and off-diagonal blocks o[i] (nodes i, i + 1).
        let mut d = vec![[[ZERO; 2]; 2]; n + 1];
        let mut o = vec![[[ZERO; 2]; 2]; n];
        for (i, s) in self.sublayers.iter().enumerate() {
            let (top, off, bottom) = sublayer_blocks(s, k, self.omega);
            add(&mut d[i], &top);
            add(&mut d[i + 1], &bottom);
            o[i] = off;
        }
        let (l, m, rho) = self.half_space;
        add(&mut d[n], &half_space_stiffness(l, m, rho, k, self.omega));
        // Block Thomas from the bottom up, eliminating towards node 0 (the surface).
        let mut s = d[n];
        for i in (0..n).rev() {
            // Schur complement: d[i] - o[i] s^-1 o[i]^T.
            let inv = inv2(&s);
            let t = mul(&mul(&o[i], &inv), &transpose(&o[i]));
            s = sub(&d[i], &t);
        }
        // Surface: s u = (0, 1) -> u_z = (s^-1)_{zz}.
        inv2(&s)[1][1]
    }
}

/// The element blocks of a linear sublayer: (top-top, top-bottom, bottom-bottom), DOFs (v_x, u_z).
fn sublayer_blocks(s: &Sublayer, k: f64, omega: f64) -> (M2, M2, M2) {
    let (l, m, h) = (s.lambda, s.mu, s.h);
    let p = l + 2.0 * m;
    let w2 = omega * omega * s.rho;
    // Shape functions N1 = 1 - z/h, N2 = z/h: int N_a N_b = h/6 [2 1; 1 2], int N_a' N_b' = 1/h
    // [1 -1; -1 1], int N_a N_b' = 1/2 [-1 1; -1 1].
    let nn = |a: usize, b: usize| if a == b { h / 3.0 } else { h / 6.0 };
    let dd = |a: usize, b: usize| if a == b { 1.0 / h } else { -1.0 / h };
    let nd = |_a: usize, b: usize| if b == 0 { -0.5 } else { 0.5 };
    let block = |a: usize, b: usize| -> M2 {
        let xx = (k * k * p - w2) * nn(a, b) + m * dd(a, b);
        let zz = (k * k * m - w2) * nn(a, b) + p * dd(a, b);
        // Coupling 2k [l v_x u_z' - m v_x' u_z], symmetrised: (x of a, z of b).
        let xz = k * (l * nd(a, b) - m * nd(b, a));
        let zx = k * (l * nd(b, a) - m * nd(a, b));
        [[xx, xz], [zx, zz]]
    };
    (block(0, 0), block(0, 1), block(1, 1))
}

/// Exact dynamic stiffness of the half-space top for DOFs (v_x, u_z): with its decaying
/// solutions w_P = (k, nu_p) e^{-nu_p z}, w_S = (nu_s, k) e^{-nu_s z} as the displacement
/// shapes, K_hs = -S W^-1 (S: the modes' conjugate stresses at z = 0, W: their displacements),
/// written without the cancellation of W^-1 near omega = 0:
/// K_hs = mu [[nu_p Q, k (2 - Q)], [k (2 - Q), nu_s Q]],
/// Q = (k^2 + nu_p nu_s) / (k^2 (1 + kappa) - kappa k_s^2), kappa = mu / (lambda + 2 mu).
/// Static limit: Q = 2 / (1 + kappa), whose vertical compliance is (1 - nu) / (G k).
fn half_space_stiffness(l: C64, m: C64, rho: f64, k: f64, omega: f64) -> M2 {
    let p = l + 2.0 * m;
    let ks2 = omega * omega * rho / m;
    let nu_p = principal_decaying(k * k - omega * omega * rho / p);
    let nu_s = principal_decaying(k * k - ks2);
    let kappa = m / p;
    let q = (k * k + nu_p * nu_s) / (k * k * (1.0 + kappa) - kappa * ks2);
    let off = m * k * (2.0 - q);
    [[m * nu_p * q, off], [off, m * nu_s * q]]
}

fn add(a: &mut M2, b: &M2) {
    for i in 0..2 {
        for j in 0..2 {
            a[i][j] += b[i][j];
        }
    }
}

fn sub(a: &M2, b: &M2) -> M2 {
    [
        [a[0][0] - b[0][0], a[0][1] - b[0][1]],
        [a[1][0] - b[1][0], a[1][1] - b[1][1]],
    ]
}

fn mul(a: &M2, b: &M2) -> M2 {
    let mut c = [[ZERO; 2]; 2];
    for i in 0..2 {
        for j in 0..2 {
            c[i][j] = a[i][0] * b[0][j] + a[i][1] * b[1][j];
        }
    }
    c
}

fn transpose(a: &M2) -> M2 {
    [[a[0][0], a[1][0]], [a[0][1], a[1][1]]]
}

fn inv2(a: &M2) -> M2 {
    let det = a[0][0] * a[1][1] - a[0][1] * a[1][0];
    [
        [a[1][1] / det, -a[0][1] / det],
        [-a[1][0] / det, a[0][0] / det],
    ]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analytical::half_space_surface_green;
    use crate::physics::soil::{Layer, Material};

    #[test]
    fn homogeneous_stack_over_its_own_half_space_equals_the_closed_form() {
        let m = Material::new(75e6, 0.40, 2000.0, 0.05).unwrap();
        let pure = Profile::half_space(m);
        let stacked = Profile::new(
            vec![Layer::new(3.0, m).unwrap(), Layer::new(5.0, m).unwrap()],
            m,
        );
        for (k, f) in [
            (0.5, 5.0),
            (1.0, 20.0),
            (2.0, 10.0),
            (0.2, 40.0),
            (1.5, 1e-3),
        ] {
            let omega = 2.0 * std::f64::consts::PI * f;
            let exact = half_space_surface_green(&m, k, omega);
            let only_hs = ThinLayerModel::new(&pure, omega, 0.1).surface_displacement(k);
            assert!(
                (only_hs / exact - 1.0).norm() < 1e-9,
                "k {k} f {f}: {only_hs} vs {exact}"
            );
            let tlm = ThinLayerModel::new(&stacked, omega, 0.05).surface_displacement(k);
            assert!(
                (tlm / exact - 1.0).norm() < 5e-3,
                "k {k} f {f}: {tlm} vs {exact}"
            );
        }
    }

    #[test]
    fn linear_sublayers_converge_at_second_order() {
        // Halving the sublayer thickness divides the error by about 4.
        let m = Material::new(40e6, 0.35, 1900.0, 0.03).unwrap();
        let stacked = Profile::new(vec![Layer::new(4.0, m).unwrap()], m);
        let (k, omega) = (1.2, 2.0 * std::f64::consts::PI * 15.0);
        let exact = half_space_surface_green(&m, k, omega);
        let err = |h: f64| {
            (ThinLayerModel::new(&stacked, omega, h).surface_displacement(k) / exact - 1.0).norm()
        };
        let (e1, e2) = (err(0.2), err(0.1));
        assert!(e1 > 0.0 && (3.0..5.0).contains(&(e1 / e2)), "{e1} {e2}");
    }

    #[test]
    fn layered_static_response_is_stiffer_over_a_stiff_half_space() {
        // A soft layer over a stiff half-space settles less than the soft half-space and more
        // than the stiff one (static, long wavelength: kH ~ 1).
        let soft = Material::new(20e6, 0.3, 1800.0, 0.0).unwrap();
        let stiff = Material::new(200e6, 0.3, 2000.0, 0.0).unwrap();
        let layered = Profile::new(vec![Layer::new(2.0, soft).unwrap()], stiff);
        let (k, omega) = (0.5, 1e-6);
        let u = ThinLayerModel::new(&layered, omega, 0.05)
            .surface_displacement(k)
            .re;
        let (us, uh) = (
            half_space_surface_green(&soft, k, omega).re,
            half_space_surface_green(&stiff, k, omega).re,
        );
        assert!(uh < u && u < us, "{uh} < {u} < {us}");
    }
}
