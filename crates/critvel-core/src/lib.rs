//! # critvel-core
//!
//! Physics and methods for the critical velocity of railway lines, after the thesis
//! *Critical Velocity Modelling of High-Speed Rail Lines* (cited as "thesis" with its equation
//! numbers). This crate does no I/O: it takes validated physical objects and returns owned
//! results. The `critvel` binary (crate `critvel-cli`) reads case files and writes reports.
//!
//! Layout:
//! - [`physics`]: the soil ([`physics::soil`]: materials, layered profiles, Rayleigh modes,
//!   thin-layer Green's functions, the equivalent stiffness of eq. 4.3), the track
//!   ([`physics::track`]: ballasted eq. 4.1, slab eq. 4.2 and a bare rail beam, dispersion and
//!   receptance), the ground under it ([`physics::foundation`]) and the train
//!   ([`physics::train`]);
//! - [`methods`]: the thesis' three methods built on the physics, each with an example in
//!   its module docs:
//!   - [`methods::dispersion`]: the critical speed where the track and soil dispersion
//!     curves cross (ch. 4), with [`methods::study`] for many profiles (§4.4) and
//!     [`methods::indicators`] for the quick indicators of ch. 2;
//!   - [`methods::semi_analytical`]: the moving train on the analytical track on thin-layer
//!     soil, time histories and DAF curves (ch. 5);
//!   - [`methods::fem`]: the 3D explicit finite-element model of track and ground (ch. 6),
//!     a run described by [`methods::fem::spec::FemSpec`];
//! - [`numerics`]: small numerical building blocks (bracketed root finding, the eigenvalues
//!   of small symmetric matrices for the stable time steps);
//! - [`domain`]: the trusted range of every input quantity, checked by the input objects;
//! - [`progress`]: the [`progress::Watch`] through which the long methods report progress and
//!   are asked to stop;
//! - [`analytical`]: closed-form references (half-space Green's function, Boussinesq,
//!   Winkler beam) for the tests and the validation record.
//!
//! Units are SI throughout: m, s, kg, N, Pa; frequencies in Hz at the interfaces (`omega` in
//! rad/s only where a function says so); speeds in m/s.
//!
//! Errors are typed: [`ParameterError`] (a key, its value and the rule it breaks) for inputs,
//! and per method a `#[non_exhaustive]` enum that adds its numerical failures
//! ([`methods::dispersion::DispersionError`], [`methods::study::StudyError`],
//! [`methods::semi_analytical::SemiAnalyticalError`], [`methods::fem::FemError`]);
//! [`failure::classify`] tells bad input from a numerical failure and from a stop the caller
//! asked for, the same for every front end.

pub mod analytical;
pub mod domain;
pub mod error;
pub mod failure;
pub mod methods;
pub mod numerics;
pub mod physics;
pub mod progress;

pub use error::ParameterError;
