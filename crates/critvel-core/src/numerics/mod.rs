//! Numerical building blocks used by the physics and the methods.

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
