//! The 8-node hexahedron of the structured mesh (thesis §6.5.1: "8-noded brick elements"), for
//! axis-aligned boxes dx x dy x dz: trilinear shape functions, lumped mass, and a stiffness
//! K_e = mu k(lambda / mu) free of both kinds of locking.
//!
//! - **Shear locking** (a fully integrated trilinear brick cannot bend without parasitic
//!   shear: a thin stiff layer, the ballast, the embankment or a slab one to four elements
//!   thick, comes out 12-50 % too stiff in bending with the B-bar brick at length / thickness
//!   1.5-3, and 33 % too soft as one long thin element): nine incompatible modes (Wilson et al. 1973; on a box Taylor et al.'s 1976
//!   correction is not needed) phi_d = 1 - xi_d^2 for each displacement component, condensed
//!   out element by element. They let the element bend without parasitic shear.
//! - **Volumetric locking** (Ledsgård's clays: nu = 0.498, lambda / mu = 250): the volumetric
//!   energy lambda (div u)^2 is taken on the divergence projected onto {1, xi, eta, zeta}
//!   (exact 2x2x2 Gauss integration otherwise): its constant and linear parts, the bilinear
//!   ones dropped. With the incompatible modes absorbing the linear parts, only the mean
//!   dilatation b . u stays stiff: k - (lambda / mu) V b b^T has eigenvalues of the shear
//!   scale, so the element does not lock (a nearly incompressible layer in bending keeps a
//!   3-8 % stiffening with two to eight elements through it, 2.5 % with sixteen), does not
//!   shorten the step, and the beta damping of the
//!   shear part alone (`StiffnessDamping::Shear`) is the rank-one correction it was. Keeping the
//!   linear parts matters: dropping them (mean dilatation only, B-bar) with the modes makes
//!   bending up to 2x too soft as nu -> 0.5.
//!
//! The shear energy mu (grad u : grad u + grad u : grad u^T) is integrated exactly (2x2x2
//! Gauss points). The condensed matrix depends on the box and on lambda / mu (so on nu) and
//! is shared by all elements of the same size and Poisson's ratio, scaled by their mu.
//! Checks: rigid-body motions, uniform strain (patch test), symmetry here; a cantilever in
//! bending against Timoshenko's closed form and a nearly incompressible layered block against
//! the thin-layer series in tests/suite/fem_static.rs.
//!
//! Node order: a = ix + 2 iy + 4 iz with ix, iy, iz in {0, 1} the low/high side on each axis;
//! DOF 3a + c for the component c (x, y, z).

/// The condensed stiffness of one box shape and Poisson's ratio (mu factored out).
#[derive(Debug, Clone, PartialEq)]
pub struct BoxElement {
    /// Element size (m) along x, y, z.
    pub size: [f64; 3],
    /// Stiffness per unit shear modulus (m), 24 x 24, row-major, symmetric.
    pub k: Box<[[f64; 24]; 24]>,
    /// Mean divergence operator (1/m): the element's mean div u = b . u_e.
    pub b: [f64; 24],
    /// Volume (m3).
    pub volume: f64,
}

/// Sign (-1 low side, +1 high side) of node `a` on axis `axis`.
fn side(a: usize, axis: usize) -> f64 {
    if (a >> axis) & 1 == 1 {
        1.0
    } else {
        -1.0
    }
}

/// Element DOFs with the incompatible modes: 8 nodes and 3 modes, 3 components each.
const ALL: usize = 33;

impl BoxElement {
    /// The element of a dx x dy x dz box (m, > 0) of a material with lambda / mu =
    /// `lambda_over_mu` (= 2 nu / (1 - 2 nu), >= 0).
    pub fn new(size: [f64; 3], lambda_over_mu: f64) -> Self {
        let volume = size[0] * size[1] * size[2];
        // At the 2x2x2 Gauss points (natural coordinates +-1/sqrt 3, weight volume / 8): the
        // gradients of the 8 shape functions and of the 3 incompatible modes.
        let g = 1.0 / 3.0_f64.sqrt();
        let mut k = Box::new([[0.0; ALL]; ALL]);
        // Projections of div u onto 1, xi/g, eta/g, zeta/g (orthonormal at the points).
        let mut div = [[0.0; ALL]; 4];
        for p in 0..8 {
            let xi = [side(p, 0) * g, side(p, 1) * g, side(p, 2) * g];
            let mut grad = [[0.0; 3]; 11];
            for (a, ga) in grad.iter_mut().take(8).enumerate() {
                let s = [side(a, 0), side(a, 1), side(a, 2)];
                let f = [
                    0.5 * (1.0 + s[0] * xi[0]),
                    0.5 * (1.0 + s[1] * xi[1]),
                    0.5 * (1.0 + s[2] * xi[2]),
                ];
                // d/dx of the product, natural -> physical: d xi / dx = 2 / dx.
                ga[0] = s[0] / size[0] * f[1] * f[2];
                ga[1] = s[1] / size[1] * f[0] * f[2];
                ga[2] = s[2] / size[2] * f[0] * f[1];
            }
            for d in 0..3 {
                // d(1 - xi_d^2)/dx_d = -2 xi_d (2 / size_d).
                grad[8 + d][d] = -4.0 * xi[d] / size[d];
            }
            let w = volume / 8.0;
            for a in 0..11 {
                for b in 0..11 {
                    let dot: f64 = (0..3).map(|e| grad[a][e] * grad[b][e]).sum();
                    for c in 0..3 {
                        for d in 0..3 {
                            let diag = if c == d { dot } else { 0.0 };
                            k[3 * a + c][3 * b + d] += w * (diag + grad[a][d] * grad[b][c]);
                        }
                    }
                }
                for c in 0..3 {
                    let dv = grad[a][c] / 8.0;
                    div[0][3 * a + c] += dv;
                    for q in 0..3 {
                        div[1 + q][3 * a + c] += side(p, q) * dv;
                    }
                }
            }
        }
        for d in &div {
            for i in 0..ALL {
                for j in 0..ALL {
                    k[i][j] += lambda_over_mu * volume * d[i] * d[j];
                }
            }
        }
        let mut b = [0.0; 24];
        b.copy_from_slice(&div[0][..24]);
        Self {
            size,
            k: condense(&k),
            b,
            volume,
        }
    }
    /// Internal force f = mu k u of the element's displacement `u`.
    ///
    /// The dense product (the reference; the explicit solver's kernel applies the same matrix
    /// in its parity basis). k is symmetric, so f is accumulated as the sum of its rows scaled
    /// by the entries of u: 24 axpys on six 4-wide lanes, which vectorise.
    #[inline(always)]
    pub fn force(&self, mu: f64, u: &[f64; 24], f: &mut [f64; 24]) {
        let mut acc = [[0.0; 4]; 6];
        for (row, &uc) in self.k.iter().zip(u) {
            for (q, lane) in acc.iter_mut().enumerate() {
                for (l, a) in lane.iter_mut().enumerate() {
                    *a += row[4 * q + l] * uc;
                }
            }
        }
        for (r, fr) in f.iter_mut().enumerate() {
            *fr = mu * acc[r / 4][r % 4];
        }
    }

    /// Largest eigenvalue omega_max^2 (rad2/s2) of M^-1 (mu k - lambda_off V b b^T) for the
    /// lumped mass rho V / 8 per node, exact: the dense 24 x 24 generalized problem by Jacobi
    /// (`numerics::symmetric_eigen`, a safe upper bound above the exact value by about 1e-12
    /// relative). With `lambda_off` = 0 the element's own (the whole mesh's is at most the
    /// largest element's, so the stable step of eq. 6.4 is 2 / omega_max); with `lambda_off` =
    /// lambda the shear part that `StiffnessDamping::Shear` damps.
    pub(crate) fn max_eigenvalue(&self, mu: f64, lambda_off: f64, rho: f64) -> f64 {
        let m = rho * self.volume / 8.0;
        let off = lambda_off * self.volume;
        let mut k = vec![0.0; 24 * 24];
        for (i, row) in self.k.iter().enumerate() {
            for (j, kij) in row.iter().enumerate() {
                k[24 * i + j] = mu * kij - off * self.b[i] * self.b[j];
            }
        }
        crate::numerics::symmetric_eigen::largest_generalized_eigenvalue_bound(&k, &[m; 24])
    }
}

/// Static condensation of the incompatible modes (DOFs 24..33) out of the 33 x 33 `k`:
/// k_cc - k_ci k_ii^-1 k_ic (Cholesky of the positive definite 9 x 9 k_ii), symmetrised.
fn condense(k: &[[f64; ALL]; ALL]) -> Box<[[f64; 24]; 24]> {
    const I: usize = ALL - 24;
    // Cholesky k_ii = L L^T.
    let mut l = [[0.0; I]; I];
    for i in 0..I {
        for j in 0..=i {
            let s = k[24 + i][24 + j] - (0..j).map(|m| l[i][m] * l[j][m]).sum::<f64>();
            l[i][j] = if i == j { s.sqrt() } else { s / l[j][j] };
        }
    }
    // Y = L^-1 k_ic (9 x 24); then k_ci k_ii^-1 k_ic = Y^T Y.
    let mut y = [[0.0; 24]; I];
    for c in 0..24 {
        for i in 0..I {
            let s = k[24 + i][c] - (0..i).map(|m| l[i][m] * y[m][c]).sum::<f64>();
            y[i][c] = s / l[i][i];
        }
    }
    let mut out = Box::new([[0.0; 24]; 24]);
    for i in 0..24 {
        for j in 0..24 {
            let yy: f64 = (0..I).map(|m| y[m][i] * y[m][j]).sum();
            out[i][j] = 0.5 * (k[i][j] + k[j][i]) - yy;
        }
    }
    out
}

#[cfg(test)]
#[inline(always)]
fn dot24(a: &[f64; 24], b: &[f64; 24]) -> f64 {
    let mut s = [0.0; 4];
    for i in 0..6 {
        for j in 0..4 {
            s[j] += a[4 * i + j] * b[4 * i + j];
        }
    }
    (s[0] + s[1]) + (s[2] + s[3])
}

#[cfg(test)]
mod tests {
    use super::*;

    fn node_position(e: &BoxElement, a: usize) -> [f64; 3] {
        [
            (side(a, 0) + 1.0) * 0.5 * e.size[0],
            (side(a, 1) + 1.0) * 0.5 * e.size[1],
            (side(a, 2) + 1.0) * 0.5 * e.size[2],
        ]
    }

    fn field(e: &BoxElement, u: impl Fn([f64; 3]) -> [f64; 3]) -> [f64; 24] {
        let mut out = [0.0; 24];
        for a in 0..8 {
            let v = u(node_position(e, a));
            out[3 * a..3 * a + 3].copy_from_slice(&v);
        }
        out
    }

    #[test]
    fn rigid_body_motions_cost_no_force() {
        let e = BoxElement::new([0.6, 0.4, 0.25], 250.0);
        let motions: [fn([f64; 3]) -> [f64; 3]; 6] = [
            |_| [1.0, 0.0, 0.0],
            |_| [0.0, 1.0, 0.0],
            |_| [0.0, 0.0, 1.0],
            |x| [-x[1], x[0], 0.0],
            |x| [0.0, -x[2], x[1]],
            |x| [x[2], 0.0, -x[0]],
        ];
        let mut f = [0.0; 24];
        for m in motions {
            e.force(3e6, &field(&e, m), &mut f);
            let norm = f.iter().map(|v| v * v).sum::<f64>().sqrt();
            assert!(norm < 1e-6, "{norm}");
        }
    }

    #[test]
    fn uniform_strain_energy_is_exact_and_the_matrix_symmetric() {
        // u = E x with a symmetric E: energy V (mu E:E + lambda (tr E)^2 / 2).
        let (mu, lambda) = (5e6, 2e8);
        let e = BoxElement::new([0.6, 0.4, 0.25], lambda / mu);
        let strain = [
            [1e-3, 2e-4, -3e-4],
            [2e-4, -5e-4, 1e-4],
            [-3e-4, 1e-4, 8e-4],
        ];
        let u = field(&e, |x| {
            let mut v = [0.0; 3];
            for (c, vc) in v.iter_mut().enumerate() {
                *vc = (0..3).map(|d| strain[c][d] * x[d]).sum();
            }
            v
        });
        let mut f = [0.0; 24];
        e.force(mu, &u, &mut f);
        let energy = 0.5 * dot24(&u, &f);
        let ee: f64 = strain.iter().flatten().map(|s| s * s).sum();
        let tr = strain[0][0] + strain[1][1] + strain[2][2];
        let exact = e.volume * (mu * ee + 0.5 * lambda * tr * tr);
        assert!((energy / exact - 1.0).abs() < 1e-12, "{energy} vs {exact}");
        for i in 0..24 {
            for j in 0..24 {
                assert!((e.k[i][j] - e.k[j][i]).abs() < 1e-12 * e.k[i][i]);
            }
        }
    }

    #[test]
    fn stable_frequency_is_bounded_by_the_p_wave_estimate() {
        // Lumped-mass box: omega_max <= 2 c_p sqrt(1/dx^2 + 1/dy^2 + 1/dz^2) (eq. 6.6 with its
        // 3D factor); a cube of side h has omega_max close to 2 sqrt 3 c_p / h.
        let (mu, lambda, rho): (f64, f64, f64) = (10e6, 20e6, 2000.0);
        let cp = ((lambda + 2.0 * mu) / rho).sqrt();
        let h = 0.5;
        let e = BoxElement::new([h, h, h], lambda / mu);
        let w = e.max_eigenvalue(mu, 0.0, rho).sqrt();
        let bound = 2.0 * cp * (3.0 / (h * h)).sqrt();
        assert!(
            w <= bound * (1.0 + 1e-9) && w > 0.5 * bound,
            "{w} vs {bound}"
        );
    }

    #[test]
    fn only_the_mean_dilatation_is_stiff_at_nu_0_498() {
        // lambda / mu = 250: with the mean dilatation taken out, the element is as soft as one
        // with lambda = 0 (no other volumetric constraint, so no locking and no shorter step
        // for the shear damping); the full element's top mode is the mean dilatation.
        for size in [[0.3, 0.25, 0.2], [0.6, 0.6, 0.6], [0.3, 1.2, 0.5]] {
            let (mu, rho) = (2e6, 1250.0);
            let stiff = BoxElement::new(size, 250.0);
            let shear_only = BoxElement::new(size, 0.0);
            let rest = stiff.max_eigenvalue(mu, 250.0 * mu, rho);
            let reference = shear_only.max_eigenvalue(mu, 0.0, rho);
            assert!(rest <= 1.05 * reference, "{size:?}: {rest} vs {reference}");
            let full = stiff.max_eigenvalue(mu, 0.0, rho);
            let b2 = dot24(&stiff.b, &stiff.b);
            let dilatation = 250.0 * mu * stiff.volume * b2 / (rho * stiff.volume / 8.0);
            assert!(
                full >= dilatation && full <= dilatation + 1.05 * reference,
                "{size:?}: {full} vs {dilatation}"
            );
        }
    }
}
