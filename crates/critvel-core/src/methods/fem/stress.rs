//! Strain and stress in the hexahedra of the 3D model (thesis §7.2.1: the stresses and
//! octahedral strains the soil feels under the passing train).
//!
//! **Where.** At the element's centre. For the box element of [`super::hex8`] this is also the
//! mean over its 2x2x2 Gauss points and over its volume, incompatible modes included: the
//! gradient of a trilinear field is linear in each of the other two coordinates, so its mean is
//! its value at the centre, and the gradients of the incompatible modes 1 - xi_d^2 are odd in
//! xi_d, zero at the centre and on average. The centre strain is then
//!
//! du_c / dx_d = (1 / (4 h_d)) sum_a s_d(a) u_{a,c}
//!
//! (h_d the element's size along d, s_d(a) = -1 or +1 the side of node a), and its trace is the
//! element's mean dilatation b . u, on which the projected volumetric term of the element acts:
//! the recovered stress is the one the element's energy is built from, at its centre.
//!
//! **Conventions.** The model's axes: x along the track, y across from its centre, z downward
//! from the top of the model. Strains are `[e_xx, e_yy, e_zz, g_xy, g_yz, g_zx]` with
//! engineering shears (as [`crate::physics::soil::strain`]); [`hooke`] gives stresses **tension
//! positive** (continuum mechanics); the soil-mechanics sign (compression positive) is applied
//! where results are reported (p of [`crate::physics::soil::strain::mean_stress_p`] and the
//! stress outputs of `critvel fem`).

use super::explicit::Explicit;
use super::grid::Grid;

/// The strain at the centre of element (i, j, k) of `grid` from the nodal displacements `u`
/// (m, 3 per node): `[e_xx, e_yy, e_zz, g_xy, g_yz, g_zx]` (-), engineering shears.
pub fn centre_strain(grid: &Grid, u: &[f64], i: usize, j: usize, k: usize) -> [f64; 6] {
    let nodes = grid.element_nodes(i, j, k);
    let size = [grid.x.size(i), grid.y.size(j), grid.z.size(k)];
    // g[c][d] = du_c / dx_d.
    let mut g = [[0.0; 3]; 3];
    for (a, &n) in nodes.iter().enumerate() {
        let ua = &u[3 * n..3 * n + 3];
        for (d, &h) in size.iter().enumerate() {
            let s = if (a >> d) & 1 == 1 { 0.25 } else { -0.25 } / h;
            for c in 0..3 {
                g[c][d] += s * ua[c];
            }
        }
    }
    [
        g[0][0],
        g[1][1],
        g[2][2],
        g[0][1] + g[1][0],
        g[1][2] + g[2][1],
        g[2][0] + g[0][2],
    ]
}

/// Hooke's law, tension positive: the stress (Pa) `[s_xx, s_yy, s_zz, s_xy, s_yz, s_zx]` of the
/// strain `eps` (engineering shears) in an isotropic material of Lamé constants `lambda`, `mu`
/// (Pa): s_ii = lambda tr(e) + 2 mu e_ii, s_ij = mu g_ij.
pub fn hooke(eps: [f64; 6], lambda: f64, mu: f64) -> [f64; 6] {
    let volumetric = lambda * (eps[0] + eps[1] + eps[2]);
    [
        volumetric + 2.0 * mu * eps[0],
        volumetric + 2.0 * mu * eps[1],
        volumetric + 2.0 * mu * eps[2],
        mu * eps[3],
        mu * eps[4],
        mu * eps[5],
    ]
}

impl Explicit {
    /// The Lamé constants (lambda, mu) (Pa) of element `e` (in [`Grid::element`] order), None
    /// for a void element.
    pub fn element_moduli(&self, e: usize) -> Option<(f64, f64)> {
        let m = self.kernel.material_of(e)?;
        let c = self.kernel.constants(m);
        Some((c.lambda_over_mu * c.mu, c.mu))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::methods::fem::grid::Axis;

    #[test]
    fn a_linear_field_gives_its_own_strain_in_a_graded_grid() {
        let grid = Grid {
            x: Axis::new(vec![0.0, 0.3, 0.75, 1.5]).unwrap(),
            y: Axis::new(vec![0.0, 0.2, 0.5]).unwrap(),
            z: Axis::new(vec![0.0, 0.4, 1.2]).unwrap(),
        };
        // u = E x with a general (non-symmetric) gradient E.
        let e = [
            [1e-3, 2e-4, -3e-4],
            [5e-4, -5e-4, 1e-4],
            [-1e-4, 7e-4, 8e-4],
        ];
        let mut u = vec![0.0; 3 * grid.node_count()];
        for (k, &z) in grid.z.nodes().iter().enumerate() {
            for (j, &y) in grid.y.nodes().iter().enumerate() {
                for (i, &x) in grid.x.nodes().iter().enumerate() {
                    let n = grid.node(i, j, k);
                    for c in 0..3 {
                        u[3 * n + c] = e[c][0] * x + e[c][1] * y + e[c][2] * z;
                    }
                }
            }
        }
        let expected = [
            e[0][0],
            e[1][1],
            e[2][2],
            e[0][1] + e[1][0],
            e[1][2] + e[2][1],
            e[2][0] + e[0][2],
        ];
        for (i, j, k) in [(0, 0, 0), (2, 1, 1), (1, 0, 1)] {
            let s = centre_strain(&grid, &u, i, j, k);
            for c in 0..6 {
                assert!((s[c] - expected[c]).abs() < 1e-15, "{c}: {s:?}");
            }
        }
    }

    #[test]
    fn hooke_of_a_uniaxial_strain_gives_the_confined_modulus() {
        let (lambda, mu) = (2e8, 5e6);
        let s = hooke([1e-3, 0.0, 0.0, 0.0, 0.0, 2e-4], lambda, mu);
        assert!((s[0] - (lambda + 2.0 * mu) * 1e-3).abs() < 1e-6);
        assert!((s[1] - lambda * 1e-3).abs() < 1e-6 && (s[2] - s[1]).abs() == 0.0);
        assert!((s[5] - mu * 2e-4).abs() < 1e-9 && s[3] == 0.0 && s[4] == 0.0);
    }
}
