//! Small dense symmetric positive-definite matrices (n up to about 10, row-major): the
//! Cholesky factor, the inverse, and a safe bound of the largest generalized eigenvalue of a
//! pair (K, M), for the generalized coordinates of the finite-element model's bodies.

use super::symmetric_eigen::largest_eigenvalue_bound;

/// The lower Cholesky factor L (n x n row-major, zeros above the diagonal) of the symmetric
/// positive-definite `a`, A = L L^T; None if a pivot is not positive (A not positive
/// definite to rounding).
pub fn cholesky(a: &[f64], n: usize) -> Option<Vec<f64>> {
    assert_eq!(a.len(), n * n, "A needs n^2 entries");
    let mut l = vec![0.0; n * n];
    for i in 0..n {
        for j in 0..=i {
            let s: f64 = a[i * n + j] - (0..j).map(|k| l[i * n + k] * l[j * n + k]).sum::<f64>();
            if i == j {
                if s.is_nan() || s <= 0.0 {
                    return None;
                }
                l[i * n + i] = s.sqrt();
            } else {
                l[i * n + j] = s / l[j * n + j];
            }
        }
    }
    Some(l)
}

/// L^-1 of a lower-triangular `l` (n x n row-major), by forward substitution.
fn lower_inverse(l: &[f64], n: usize) -> Vec<f64> {
    let mut inv = vec![0.0; n * n];
    for c in 0..n {
        for i in c..n {
            let rhs = if i == c { 1.0 } else { 0.0 };
            let s: f64 = (c..i).map(|k| l[i * n + k] * inv[k * n + c]).sum();
            inv[i * n + c] = (rhs - s) / l[i * n + i];
        }
    }
    inv
}

/// The inverse of the symmetric positive-definite `a` (n x n row-major), A^-1 = L^-T L^-1;
/// None if A is not positive definite.
pub fn spd_inverse(a: &[f64], n: usize) -> Option<Vec<f64>> {
    let li = lower_inverse(&cholesky(a, n)?, n);
    Some(
        (0..n * n)
            .map(|ij| {
                let (i, j) = (ij / n, ij % n);
                (i.max(j)..n).map(|k| li[k * n + i] * li[k * n + j]).sum()
            })
            .collect(),
    )
}

/// A safe upper bound of the largest lambda of K x = lambda M x, K symmetric and M symmetric
/// positive definite (n x n row-major): the largest eigenvalue of L^-1 K L^-T (M = L L^T) by
/// [`largest_eigenvalue_bound`]; None if M is not positive definite. For a stiffness and a
/// mass it is omega_max^2 (rad2/s2).
pub fn largest_generalized_bound(k: &[f64], m: &[f64], n: usize) -> Option<f64> {
    let li = lower_inverse(&cholesky(m, n)?, n);
    // C = L^-1 K L^-T, symmetrised against rounding.
    let lk: Vec<f64> = (0..n * n)
        .map(|ij| {
            let (i, j) = (ij / n, ij % n);
            (0..=i).map(|p| li[i * n + p] * k[p * n + j]).sum()
        })
        .collect();
    let mut c: Vec<f64> = (0..n * n)
        .map(|ij| {
            let (i, j) = (ij / n, ij % n);
            (0..=j).map(|p| lk[i * n + p] * li[j * n + p]).sum()
        })
        .collect();
    for i in 0..n {
        for j in 0..i {
            let mean = 0.5 * (c[i * n + j] + c[j * n + i]);
            c[i * n + j] = mean;
            c[j * n + i] = mean;
        }
    }
    Some(largest_eigenvalue_bound(&c, n))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A well-conditioned SPD matrix: B^T B + n I of a fixed B.
    fn spd(n: usize) -> Vec<f64> {
        let b: Vec<f64> = (0..n * n)
            .map(|ij| ((ij * 7 + 3) % 11) as f64 / 11.0 - 0.4)
            .collect();
        (0..n * n)
            .map(|ij| {
                let (i, j) = (ij / n, ij % n);
                (0..n).map(|k| b[k * n + i] * b[k * n + j]).sum::<f64>()
                    + if i == j { n as f64 } else { 0.0 }
            })
            .collect()
    }

    #[test]
    fn the_inverse_times_the_matrix_is_the_identity() {
        for n in 1..=8 {
            let a = spd(n);
            let inv = spd_inverse(&a, n).unwrap();
            for i in 0..n {
                for j in 0..n {
                    let p: f64 = (0..n).map(|k| a[i * n + k] * inv[k * n + j]).sum();
                    let expected = if i == j { 1.0 } else { 0.0 };
                    assert!((p - expected).abs() < 1e-13, "n {n} ({i}, {j}): {p}");
                }
            }
        }
    }

    #[test]
    fn an_indefinite_matrix_has_no_factor() {
        assert!(cholesky(&[1.0, 2.0, 2.0, 1.0], 2).is_none());
        assert!(spd_inverse(&[0.0], 1).is_none());
    }

    #[test]
    fn the_generalized_bound_is_the_two_mass_oscillator_frequency() {
        // Two masses m1, m2 joined by a spring k: omega^2 = k (1/m1 + 1/m2), given with a
        // non-diagonal M (the coordinates x1 and x1 + x2).
        let (k, m1, m2) = (3.0e6, 20.0, 50.0);
        // In (x1, x2): K = k [[1, -1], [-1, 1]], M = diag(m1, m2); with y = (x1, x2 - x1):
        // x = T y, T = [[1, 0], [1, 1]]: K_y = T^T K T, M_y = T^T M T.
        let ky = [0.0, 0.0, 0.0, k];
        let my = [m1 + m2, m2, m2, m2];
        let bound = largest_generalized_bound(&ky, &my, 2).unwrap();
        let exact = k * (1.0 / m1 + 1.0 / m2);
        assert!(
            bound >= exact && (bound - exact) / exact < 1e-11,
            "{bound} {exact}"
        );
    }
}
