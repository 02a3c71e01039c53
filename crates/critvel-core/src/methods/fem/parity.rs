//! The box element's stiffness in its parity basis: the same 24 x 24 matrix as
//! [`BoxElement`], applied in about a quarter of the operations.
//!
//! An axis-aligned box of an isotropic material is symmetric under the reflections in its
//! three mid-planes, and so is its condensed stiffness (the incompatible modes 1 - xi_d^2 are
//! even). Write each displacement component over the 8 nodes in the Walsh basis
//! H[m][a] = (-1)^popcount(m & a) (node a = ix + 2 iy + 4 iz, mode m = mx + 2 my + 4 mz: the
//! functions 1, xi, eta, xi eta, zeta, ... on the corners). Component c on mode m changes
//! sign under the reflection of axis d by the bit d of m ^ (1 << c), its parity class; the
//! stiffness only couples DOFs of one class, and each of the 8 classes P holds exactly three,
//! (c, P ^ (1 << c)) for c = x, y, z. So
//!
//! ```text
//! K u = H (K_hat (H u)),   K_hat = H K H / 64,   K_hat block-diagonal: 8 blocks of 3 x 3
//! ```
//!
//! (H H = 8 I; H applied per component). A fast Walsh-Hadamard transform of the 8 nodes is
//! 24 additions per component, so one element's force costs two transforms (144 additions)
//! and 72 multiply-adds instead of the dense product's 576. Class 0 holds the three constant
//! normal strains (x on xi, y on eta, z on zeta): the mean divergence b . u is a combination
//! of them only, and so is the volumetric damping correction of `StiffnessDamping::Shear`.
//! [`ParityElement::new`] derives the blocks from the dense matrix and checks that
//! everything outside them vanishes (a box that is not symmetric would fail there).

use super::hex8::BoxElement;

/// One box shape's stiffness in the parity basis (mu factored out, like [`BoxElement`]).
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct ParityElement {
    /// The 3 x 3 block of each class P: `k[P][r][s]` couples component r on mode P ^ (1 << r)
    /// with component s on mode P ^ (1 << s); already divided by 64 (m).
    pub k: [[[f64; 3]; 3]; 8],
    /// The mean divergence: b . u = sum_c `b[c]` (H u)[c][1 << c] (1/m).
    pub b: [f64; 3],
    /// Volume (m3).
    pub volume: f64,
}

/// [`ParityElement`] in single precision, for the single-precision kernel
/// (`Precision::Single`): the same blocks, divergence and volume rounded to f32.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct ParityElement32 {
    pub k: [[[f32; 3]; 3]; 8],
    pub b: [f32; 3],
    pub volume: f32,
}

impl From<&ParityElement> for ParityElement32 {
    fn from(e: &ParityElement) -> Self {
        Self {
            k: e.k.map(|block| block.map(|row| row.map(|x| x as f32))),
            b: e.b.map(|x| x as f32),
            volume: e.volume as f32,
        }
    }
}

/// The fast Walsh-Hadamard transform over the 8 nodes of the 24 element DOFs (3 a + c), in
/// place; its own inverse up to the factor 8.
#[inline(always)]
pub(crate) fn walsh(x: &mut [f64; 24]) {
    for bit in [1, 2, 4] {
        for a in 0..8 {
            if a & bit == 0 {
                for c in 0..3 {
                    let (p, q) = (x[3 * a + c], x[3 * (a | bit) + c]);
                    x[3 * a + c] = p + q;
                    x[3 * (a | bit) + c] = p - q;
                }
            }
        }
    }
}

/// The DOF (3 m + c) of component `c` in class `p`.
#[inline(always)]
pub(crate) const fn class_dof(p: usize, c: usize) -> usize {
    3 * (p ^ (1 << c)) + c
}

/// Whether entry (r, s) of parity block `p` can be non-zero in a box of an isotropic
/// material (45 of the 72 can). It vanishes in every such box where
/// - component r or s lies on mode 0, a translation, which strains nothing (classes 1, 2
///   and 4 are 2 x 2 blocks);
/// - in classes 3, 5 and 6, r and s differ and one of them lies on mode 7 (xi eta zeta):
///   the other two components there are the constant shears of one plane (class 3: x on eta
///   and y on xi, gamma_xy), while that mode strains only eps_zz, gamma_xz and gamma_yz (for
///   z; by symmetry in the other two), with neither trace nor a common shear to couple
///   through. These classes hold no incompatible mode (those lie in classes 1, 2 and 4, with
///   the translations), so the condensed matrix keeps the zeros of the trilinear one.
///
/// [`ParityElement::new`] checks them on every shape it builds.
#[inline(always)]
pub(crate) const fn coupled(p: usize, r: usize, s: usize) -> bool {
    let (mr, ms) = (p ^ (1 << r), p ^ (1 << s));
    mr != 0 && ms != 0 && (r == s || !matches!(p, 3 | 5 | 6) || (mr != 7 && ms != 7))
}

impl ParityElement {
    /// The parity blocks of `element`.
    ///
    /// # Panics
    /// If the dense matrix couples two classes by more than 1e-10 of its largest entry: it is
    /// then not the matrix of a symmetric box.
    pub fn new(element: &BoxElement) -> Self {
        // K_hat = H K H / 64: transform the columns, then the rows.
        let mut kh = [[0.0; 24]; 24];
        for (j, col) in kh.iter_mut().enumerate() {
            let mut x: [f64; 24] = std::array::from_fn(|i| element.k[i][j]);
            walsh(&mut x);
            *col = x;
        }
        // kh[j] is now column j of H K (stored as a row); transform over j.
        let mut full = [[0.0; 24]; 24];
        for i in 0..24 {
            let mut x: [f64; 24] = std::array::from_fn(|j| kh[j][i]);
            walsh(&mut x);
            for j in 0..24 {
                full[i][j] = x[j] / 64.0;
            }
        }
        let scale = full.iter().flatten().fold(0.0_f64, |m, v| m.max(v.abs()));
        let class = |d: usize| (d / 3) ^ (1 << (d % 3));
        for (i, row) in full.iter().enumerate() {
            for (j, v) in row.iter().enumerate() {
                assert!(
                    class(i) == class(j) || v.abs() <= 1e-10 * scale,
                    "the box element couples parity classes {} and {}: {v:e} of {scale:e}",
                    class(i),
                    class(j)
                );
            }
        }
        let k: [[[f64; 3]; 3]; 8] = std::array::from_fn(|p| {
            std::array::from_fn(|r| std::array::from_fn(|s| full[class_dof(p, r)][class_dof(p, s)]))
        });
        for (p, block) in k.iter().enumerate() {
            for (r, row) in block.iter().enumerate() {
                for (s, v) in row.iter().enumerate() {
                    assert!(
                        coupled(p, r, s) || v.abs() <= 1e-10 * scale,
                        "entry ({r}, {s}) of parity block {p} does not vanish: {v:e} of {scale:e}"
                    );
                }
            }
        }
        // b . u = b . (H (H u) / 8): the coefficient of (H u)[c][m] is (H b)[c][m] / 8.
        let mut hb = element.b;
        walsh(&mut hb);
        let bscale = hb.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
        for (d, v) in hb.iter().enumerate() {
            assert!(
                class(d) == 0 || v.abs() <= 1e-10 * bscale,
                "the mean divergence is not in parity class 0"
            );
        }
        Self {
            k,
            b: std::array::from_fn(|c| hb[class_dof(0, c)] / 8.0),
            volume: element.volume,
        }
    }

    /// f = mu K w - lambda_beta_off V b (b . v) of an element: `w` = u + beta v and, for the
    /// volumetric damping taken out, `v_dilatation` = b . v; `w` is overwritten.
    #[inline(always)]
    pub fn force(&self, mu: f64, w: &mut [f64; 24], damping_off: f64, f: &mut [f64; 24]) {
        walsh(w);
        for (p, block) in self.k.iter().enumerate() {
            let x = [w[class_dof(p, 0)], w[class_dof(p, 1)], w[class_dof(p, 2)]];
            for (r, row) in block.iter().enumerate() {
                let sum = (0..3)
                    .filter(|&s| coupled(p, r, s))
                    .map(|s| row[s] * x[s])
                    .sum::<f64>();
                f[class_dof(p, r)] = mu * sum;
            }
        }
        if damping_off != 0.0 {
            for c in 0..3 {
                f[class_dof(0, c)] -= damping_off * self.b[c];
            }
        }
        walsh(f);
    }

    /// b . v of the element's nodal velocities `v` (3 a + c), from its three class-0
    /// coefficients (the differences across the box along each axis).
    #[inline(always)]
    pub fn dilatation(&self, v: &[f64; 24]) -> f64 {
        let mut s = 0.0;
        for c in 0..3 {
            let m: usize = 1 << c;
            let mut coefficient = 0.0;
            for a in 0..8 {
                let sign = if (m & a).count_ones().is_multiple_of(2) {
                    1.0
                } else {
                    -1.0
                };
                coefficient += sign * v[3 * a + c];
            }
            s += self.b[c] * coefficient;
        }
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn dot(a: &[f64; 24], b: &[f64; 24]) -> f64 {
        a.iter().zip(b).map(|(x, y)| x * y).sum()
    }

    #[test]
    fn parity_force_equals_the_dense_product() {
        for (size, ratio) in [
            ([0.3, 0.25, 0.2], 250.0),
            ([0.6, 0.6, 0.6], 0.0),
            ([0.3, 1.2, 0.5], 2.0),
            ([1.7, 0.05, 0.4], 1e3),
        ] {
            let dense = BoxElement::new(size, ratio);
            let parity = ParityElement::new(&dense);
            for seed in 0..5 {
                let u: [f64; 24] =
                    std::array::from_fn(|i| ((i * 37 + seed * 11) % 17) as f64 / 17.0 - 0.4);
                let mut reference = [0.0; 24];
                dense.force(3e6, &u, &mut reference);
                let mut w = u;
                let mut f = [0.0; 24];
                parity.force(3e6, &mut w, 0.0, &mut f);
                let scale = reference.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
                for (a, b) in reference.iter().zip(&f) {
                    assert!((a - b).abs() <= 1e-12 * scale, "{size:?}: {a} vs {b}");
                }
            }
        }
    }

    #[test]
    fn the_blocks_vanish_outside_the_coupled_entries_in_any_box() {
        let count = (0..8)
            .flat_map(|p| (0..3).flat_map(move |r| (0..3).map(move |s| (p, r, s))))
            .filter(|&(p, r, s)| coupled(p, r, s))
            .count();
        assert_eq!(count, 45);
        // Boxes from cubes to 40:1 slabs, from nu = 0 to nu = 0.4999 (lambda / mu 0 to
        // 1e4): `new` asserts the zeros to 1e-10 of the largest entry.
        for (i, size) in [
            [0.3, 0.25, 0.2],
            [1.0, 1.0, 1.0],
            [2.0, 0.05, 0.7],
            [0.1, 4.0, 0.3],
        ]
        .into_iter()
        .enumerate()
        {
            for ratio in [0.0, 0.43, 2.0, 49.0, 1e4] {
                let parity = ParityElement::new(&BoxElement::new(size, ratio));
                // And the entries kept are not all zero (a block of zeros would pass).
                let kept = parity.k.iter().enumerate().all(|(p, block)| {
                    (0..3).all(|r| (0..3).all(|s| !coupled(p, r, s) || block[r][s] != 0.0))
                });
                assert!(kept || ratio == 0.0, "box {i}, lambda / mu {ratio}");
            }
        }
    }

    #[test]
    fn dilatation_is_the_mean_divergence_and_its_damping_the_rank_one_term() {
        let dense = BoxElement::new([0.3, 0.4, 0.2], 30.0);
        let parity = ParityElement::new(&dense);
        let v: [f64; 24] = std::array::from_fn(|i| ((i * 5) % 7) as f64 - 2.5);
        let bv = dot(&dense.b, &v);
        assert!((parity.dilatation(&v) - bv).abs() <= 1e-13 * bv.abs().max(1.0));
        // f = -s b for w = 0 and a damping term s.
        let s = 2.5;
        let mut w = [0.0; 24];
        let mut f = [0.0; 24];
        parity.force(1.0, &mut w, s, &mut f);
        for (a, b) in f.iter().zip(&dense.b) {
            assert!(
                (a + s * b).abs() <= 1e-12 * s * b.abs().max(1.0),
                "{a} vs {}",
                -s * b
            );
        }
    }
}
