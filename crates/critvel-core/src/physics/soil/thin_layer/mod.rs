//! Thin-layer method (TLM, Kausel 1981; thesis §5.2, eq. 5.2-5.6) for the surface response of a
//! layered soil in the wavenumber-frequency domain: the vertical surface displacement
//! u_zz(k, omega) under a unit vertical surface point load, over an exact half-space (or a
//! rigid base).
//!
//! For a wave e^{-i k x} (the 3D point-load response depends on (k1, k2) only through
//! k = |k|, with the plane-strain equations) write u_x = i v_x so that every matrix is real
//! (complex with damping) and symmetric. The energy density of one Fourier mode is
//!
//! ```text
//! k^2 [(l + 2m) v_x^2 + m u_z^2] + 2k [l v_x u_z' - m v_x' u_z] + (l + 2m) u_z'^2 + m v_x'^2
//!     - omega^2 rho (v_x^2 + u_z^2)
//! ```
//!
//! (z depth, l and m the Lamé constants, complex with hysteretic damping
//! (1 + 2 i xi sgn omega), eq. 5.5-5.6). Each sublayer is a quadratic element in z (nodes at its
//! top, middle and bottom): K = k^2 A + k B + G - omega^2 M, the thesis' eq. 5.3 written for
//! the radial wavenumber, with the volumetric (lambda) part integrated at two Gauss points
//! (selective reduced integration: without it the element locks as nu -> 0.5). The middle node is condensed out, so the stiffness of the stack is
//! block tridiagonal in 2x2 blocks and one block-Thomas sweep from the bottom up gives the
//! surface displacement: O(number of sublayers) per (k, omega), no global matrix.
//!
//! Sublayer thickness (eq. 5.2 and its wavenumber counterpart): every layer is cut into equal
//! sublayers no thicker than 2 pi / (D max(k, omega / c_s)), i.e. lambda_s / D for the shear
//! wavelength and lambda / D for the wavelength of the load, D = `per_wavelength` (the thesis'
//! Delta_gamma, 8 by default, 4-20 allowed). Quadratic elements at D = 8 err by about 1e-3 (less away from surface-wave poles).
//! Below the depth at which an evanescent wave (k > omega / c_s) has decayed by e^-25 the stack
//! is closed by the half-space stiffness of the material there (its influence on the surface is
//! below e^-50), so short waves cost a bounded number of sublayers.
//!
//! The half-space below the layers is represented exactly by its dynamic stiffness (see
//! `half_space_stiffness`), so no depth of soil needs to be meshed (thesis Appendix A, with the
//! garbled A.1-A.9 replaced by the closed form derived here and checked against the exact
//! Green's function).

mod depth;

pub use depth::DepthResponse;

use num_complex::Complex64 as C64;

use super::{Material, Profile};
use crate::error::ParameterError;
use crate::numerics::principal_decaying;

type M2 = [[C64; 2]; 2];

const ZERO: C64 = C64::new(0.0, 0.0);

/// Decay exponent (int Re nu_s dz) below which the stack is closed by a half-space.
const TRUNCATION_DECAY: f64 = 25.0;

/// What lies under the last layer.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Base {
    /// An elastic half-space (exact dynamic stiffness).
    HalfSpace(Material),
    /// A rigid, bonded base (bedrock): zero displacement.
    Rigid,
}

/// The thin-layer model of a layered soil.
#[derive(Debug, Clone, PartialEq)]
pub struct ThinLayerSoil {
    layers: Vec<(f64, Material)>,
    base: Base,
    per_wavelength: f64,
}

/// The admissible range of the sublayers-per-wavelength factor (thesis eq. 5.2: 4-20).
pub const PER_WAVELENGTH_RANGE: (f64, f64) = (4.0, 20.0);

impl ThinLayerSoil {
    /// The thesis' choice of sublayers per wavelength (eq. 5.2, Delta_gamma = 8).
    pub const DEFAULT_PER_WAVELENGTH: f64 = 8.0;

    /// The profile's layers over its half-space, `per_wavelength` sublayers per wavelength
    /// (eq. 5.2; within [`PER_WAVELENGTH_RANGE`]).
    pub fn new(profile: &Profile, per_wavelength: f64) -> Result<Self, ParameterError> {
        Self::with_base(
            profile,
            Base::HalfSpace(*profile.half_space_material()),
            per_wavelength,
        )
    }

    /// The profile's layers over `base` (the profile's half-space material is ignored for a
    /// rigid base).
    pub fn with_base(
        profile: &Profile,
        base: Base,
        per_wavelength: f64,
    ) -> Result<Self, ParameterError> {
        let (lo, hi) = PER_WAVELENGTH_RANGE;
        if !(lo..=hi).contains(&per_wavelength) {
            return Err(ParameterError::new(
                "layers_per_wavelength",
                per_wavelength,
                "must be between 4 and 20 (thesis eq. 5.2); below 4 the thin layers are too thick for the shear wavelength",
            ));
        }
        if base == Base::Rigid && profile.layers().is_empty() {
            return Err(ParameterError::new(
                "layers",
                0.0,
                "a rigid base needs at least one layer above it",
            ));
        }
        Ok(Self {
            layers: profile
                .layers()
                .iter()
                .map(|l| (l.thickness, l.material))
                .collect(),
            base,
            per_wavelength,
        })
    }

    /// The same soil with at least `per_wavelength` sublayers per wavelength (the ground
    /// field's strains need finer sublayers than the surface displacement, see [`depth`]).
    pub fn at_least(&self, per_wavelength: f64) -> Self {
        Self {
            per_wavelength: self.per_wavelength.max(per_wavelength),
            ..self.clone()
        }
    }

    /// The materials, top first, the half-space's last (none for a rigid base).
    pub fn materials(&self) -> impl Iterator<Item = &Material> {
        let base = match &self.base {
            Base::HalfSpace(m) => Some(m),
            Base::Rigid => None,
        };
        self.layers.iter().map(|(_, m)| m).chain(base)
    }

    /// Sublayer thickness (m) allowed in `material` at radial wavenumber `k` (rad/m) and
    /// angular frequency `omega` (rad/s): 2 pi / (D max(k, |omega| / c_s)).
    fn sublayer_thickness(&self, material: &Material, k: f64, omega: f64) -> f64 {
        let ks = omega.abs() / material.shear_wave_speed();
        2.0 * std::f64::consts::PI / (self.per_wavelength * k.max(ks))
    }

    /// The sublayers at (k, omega), top first, as (material, sublayer thickness, count) per
    /// layer, and what closes the stack: every layer until the wave has decayed by e^-25,
    /// where the material of that depth closes it as a half-space. The stack depends on the
    /// soil and (k, omega) only, never on the depths at which the response is read (those in
    /// the half-space below it follow from its exact modes, [`depth`]), so that a point's
    /// response does not depend on which other points are asked for (issue 29).
    fn sublayers(&self, k: f64, omega: f64) -> (Vec<(Material, f64, usize)>, Base) {
        let mut stack: Vec<(Material, f64, usize)> = Vec::with_capacity(self.layers.len());
        let mut termination = self.base;
        let mut decay = 0.0;
        for &(thickness, material) in &self.layers {
            let ks = omega.abs() / material.shear_wave_speed();
            let nu = (k * k - ks * ks).max(0.0).sqrt();
            let mut used = thickness;
            let truncated = nu > 0.0 && decay + nu * thickness > TRUNCATION_DECAY;
            if truncated {
                used = ((TRUNCATION_DECAY - decay) / nu).max(0.0);
            }
            if used > 0.0 {
                let h_max = self.sublayer_thickness(&material, k, omega);
                let n = (used / h_max).ceil().max(1.0) as usize;
                stack.push((material, used / n as f64, n));
            }
            decay += nu * used;
            if truncated {
                termination = Base::HalfSpace(material);
                break;
            }
        }
        (stack, termination)
    }

    /// The number of thin sublayers of one solve at radial wavenumber `k` (rad/m) and angular
    /// frequency `omega` (rad/s): the size of the stack the solve condenses (cost estimates).
    pub fn sublayer_count(&self, k: f64, omega: f64) -> usize {
        self.sublayers(k, omega).0.iter().map(|s| s.2).sum()
    }

    /// Vertical surface displacement under a unit vertical surface point load (m / N x m^2)
    /// at radial wavenumber `k` (rad/m, > 0; or 0 with omega != 0) and angular frequency
    /// `omega` (rad/s, any sign): compare [`crate::analytical::half_space_surface_green`].
    /// u(k, -omega) = conj u(k, omega).
    pub fn surface_displacement(&self, k: f64, omega: f64) -> C64 {
        let (stack, termination) = self.sublayers(k, omega);
        let mut s: Option<M2> = match termination {
            Base::HalfSpace(m) => {
                let (l, mu) = m.damped_lame(omega);
                Some(half_space_stiffness(l, mu, m.density, k, omega))
            }
            Base::Rigid => None,
        };
        for &(material, h, n) in stack.iter().rev() {
            let (top, off, bottom) = condensed_sublayer(&material, h, k, omega);
            for _ in 0..n {
                s = Some(match s {
                    // A rigid base: the bottom node is fixed and drops out.
                    None => top,
                    // Schur complement of the bottom node: top - off (bottom + s)^-1 off^T.
                    Some(below) => {
                        let inv = inv2(&add(&bottom, &below));
                        sub(&top, &mul(&mul(&off, &inv), &transpose(&off)))
                    }
                });
            }
        }
        let surface = s.expect("a rigid base has at least one layer above it");
        // Surface: s u = (0, 1) -> u_z = (s^-1)_zz.
        inv2(&surface)[1][1]
    }
}

/// The element blocks of a quadratic sublayer of thickness `h` after condensing its middle
/// node: (top-top, top-bottom, bottom-bottom), DOFs (v_x, u_z) at each node.
fn condensed_sublayer(material: &Material, h: f64, k: f64, omega: f64) -> (M2, M2, M2) {
    condense(&sublayer_matrix(material, h, k, omega))
}

/// The 6 x 6 dynamic stiffness of a quadratic sublayer of thickness `h`: DOF 2a = v_x and
/// 2a + 1 = u_z of node a (top, middle, bottom).
fn sublayer_matrix(material: &Material, h: f64, k: f64, omega: f64) -> [[C64; 6]; 6] {
    // Integrals of the quadratic shape functions on [0, h] (nodes top, middle, bottom):
    // int N_a N_b = h NN, int N_a' N_b' = DD / h, int N_a N_b' = ND.
    const NN: [[f64; 3]; 3] = [
        [2.0 / 15.0, 1.0 / 15.0, -1.0 / 30.0],
        [1.0 / 15.0, 8.0 / 15.0, 1.0 / 15.0],
        [-1.0 / 30.0, 1.0 / 15.0, 2.0 / 15.0],
    ];
    const DD: [[f64; 3]; 3] = [
        [7.0 / 3.0, -8.0 / 3.0, 1.0 / 3.0],
        [-8.0 / 3.0, 16.0 / 3.0, -8.0 / 3.0],
        [1.0 / 3.0, -8.0 / 3.0, 7.0 / 3.0],
    ];
    // Shape functions N and their derivatives dN/d(z/h) at the two Gauss points
    // z/h = 1/2 -+ 1/(2 sqrt 3) (weights 1/2).
    const G1: f64 = 0.5 - 0.288_675_134_594_812_9;
    const G2: f64 = 0.5 + 0.288_675_134_594_812_9;
    const GAUSS_N: [[f64; 3]; 2] = [
        [
            1.0 - 3.0 * G1 + 2.0 * G1 * G1,
            4.0 * G1 - 4.0 * G1 * G1,
            -G1 + 2.0 * G1 * G1,
        ],
        [
            1.0 - 3.0 * G2 + 2.0 * G2 * G2,
            4.0 * G2 - 4.0 * G2 * G2,
            -G2 + 2.0 * G2 * G2,
        ],
    ];
    const GAUSS_D: [[f64; 3]; 2] = [
        [-3.0 + 4.0 * G1, 4.0 - 8.0 * G1, -1.0 + 4.0 * G1],
        [-3.0 + 4.0 * G2, 4.0 - 8.0 * G2, -1.0 + 4.0 * G2],
    ];
    const ND: [[f64; 3]; 3] = [
        [-0.5, 2.0 / 3.0, -1.0 / 6.0],
        [-2.0 / 3.0, 0.0, 2.0 / 3.0],
        [1.0 / 6.0, -2.0 / 3.0, 0.5],
    ];
    let (l, m) = material.damped_lame(omega);
    let w2 = omega * omega * material.density;
    // Full 6x6 element matrix, DOF 2a = v_x and 2a + 1 = u_z of node a. Shear and inertia
    // terms integrated exactly:
    // k^2 [2m v_x^2 + m u_z^2] - 2k m v_x' u_z + 2m u_z'^2 + m v_x'^2 - omega^2 rho |u|^2.
    let mut e = [[ZERO; 6]; 6];
    for a in 0..3 {
        for b in 0..3 {
            let (nn, dd) = (h * NN[a][b], DD[a][b] / h);
            e[2 * a][2 * b] = (2.0 * k * k * m - w2) * nn + m * dd;
            e[2 * a + 1][2 * b + 1] = (k * k * m - w2) * nn + 2.0 * m * dd;
            // -2k m v_x' u_z, symmetrised: (x of a, z of b) and (z of a, x of b).
            e[2 * a][2 * b + 1] = -k * m * ND[b][a];
            e[2 * a + 1][2 * b] = -k * m * ND[a][b];
        }
    }
    // The volumetric term l (k v_x + u_z')^2 by two-point Gauss quadrature (selective reduced
    // integration): exact integration locks the element as nu -> 0.5 (Ledsgård's clays have
    // nu = 0.498), because v_x is quadratic and u_z' linear in z.
    for g in 0..2 {
        let row = |a: usize| [k * GAUSS_N[g][a], GAUSS_D[g][a] / h];
        for a in 0..3 {
            for b in 0..3 {
                let (ra, rb) = (row(a), row(b));
                for i in 0..2 {
                    for j in 0..2 {
                        e[2 * a + i][2 * b + j] += l * (0.5 * h * ra[i] * rb[j]);
                    }
                }
            }
        }
    }
    e
}

/// The middle node condensed out of a sublayer matrix `e`: K_rr - K_rm K_mm^-1 K_mr for r in
/// {top, bottom}, as (top-top, top-bottom, bottom-bottom) blocks.
fn condense(e: &[[C64; 6]; 6]) -> (M2, M2, M2) {
    // The middle node is DOFs 2, 3.
    let kmm = [[e[2][2], e[2][3]], [e[3][2], e[3][3]]];
    let inv = inv2(&kmm);
    let outer = [0, 1, 4, 5];
    let mut c = [[ZERO; 4]; 4];
    for (i, &r) in outer.iter().enumerate() {
        // row r of K_rm K_mm^-1
        let g = [
            e[r][2] * inv[0][0] + e[r][3] * inv[1][0],
            e[r][2] * inv[0][1] + e[r][3] * inv[1][1],
        ];
        for (j, &s) in outer.iter().enumerate() {
            c[i][j] = e[r][s] - (g[0] * e[2][s] + g[1] * e[3][s]);
        }
    }
    let block = |i: usize, j: usize| [[c[i][j], c[i][j + 1]], [c[i + 1][j], c[i + 1][j + 1]]];
    (block(0, 0), block(0, 2), block(2, 2))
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

fn add(a: &M2, b: &M2) -> M2 {
    [
        [a[0][0] + b[0][0], a[0][1] + b[0][1]],
        [a[1][0] + b[1][0], a[1][1] + b[1][1]],
    ]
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
mod tests;
