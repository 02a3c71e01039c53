//! Numerical building blocks used by the physics and the methods.

pub mod roots;
