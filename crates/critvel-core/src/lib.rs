//! # critvel-core
//!
//! Physics and methods for the critical velocity of railway lines, after the thesis
//! *Critical Velocity Modelling of High-Speed Rail Lines* (cited as "thesis" with its equation
//! numbers). This crate does no I/O: it takes validated physical objects and returns owned
//! results. The `critvel` binary (crate `critvel-cli`) reads case files and writes reports.
//!
//! Layout:
//! - [`physics`]: the soil ([`physics::soil`]: materials, layered profiles, Rayleigh modes) and
//!   the track ([`physics::track`]: ballasted eq. 4.1 and slab eq. 4.2 dispersion);
//! - [`methods`]: the thesis' methods built on the physics — the dispersion method for the
//!   critical speed (ch. 4) and the quick indicators of ch. 2;
//! - [`numerics`]: small numerical building blocks (bracketed root finding);
//! - [`analytical`]: closed-form references (half-space Green's function, Boussinesq,
//!   Winkler beam) for the tests and the validation record.
//!
//! Units are SI throughout: m, s, kg, N, Pa; frequencies in Hz at the interfaces (`omega` in
//! rad/s only where a function says so); speeds in m/s.

pub mod analytical;
pub mod error;
pub mod methods;
pub mod numerics;
pub mod physics;

pub use error::ParameterError;
