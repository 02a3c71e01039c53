//! Numerical building blocks used by the physics and the methods.

pub mod roots;
pub mod small_dense;
pub mod spectrum;
pub mod symmetric_eigen;
