//! Numerical building blocks used by the physics and the methods.

use num_complex::Complex64;

pub mod roots;
pub mod small_dense;
pub mod spectrum;
pub mod symmetric_eigen;

/// (min, max) of `values`, `None` when there are none.
pub fn span(values: impl Iterator<Item = f64>) -> Option<(f64, f64)> {
    values.fold(None, |acc, v| match acc {
        None => Some((v, v)),
        Some((a, b)) => Some((a.min(v), b.max(v))),
    })
}

/// sqrt with Re >= 0 (the root decaying with depth); for a negative real argument (undamped,
/// propagating) the root on the positive imaginary axis.
pub(crate) fn principal_decaying(z: Complex64) -> Complex64 {
    let r = z.sqrt();
    if r.re < 0.0 {
        -r
    } else {
        r
    }
}
