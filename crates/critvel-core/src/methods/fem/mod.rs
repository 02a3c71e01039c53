//! The 3D finite-element method (thesis ch. 6): explicit time integration of a structured
//! hexahedral model of the track and the layered ground.
//!
//! Built so far (the first steps of the design record in `docs/fem.md`):
//! - [`grid`]: structured grids of boxes with independently graded axes;
//! - [`mesh`]: the half-model mesh generator from layers (graded with depth and width) and box
//!   regions with their own material;
//! - [`hex8`]: the 8-node box element with incompatible modes and a projected volumetric
//!   term (no shear locking in bending, no volumetric locking as nu -> 0.5) and lumped mass;
//! - [`explicit`]: matrix-free central differences with Rayleigh damping as internal forces,
//!   fixed / roller / Lysmer-absorbing faces and the stable step from the mesh;
//! - [`beam`]: the rail as an Euler-Bernoulli beam (Hermite elements, lumped mass) under moving
//!   point loads, on a Winkler bed for the closed-form check;
//! - [`coupled`]: the rail on railpads on the hexahedral model, the rail subcycled (multi-rate);
//! - [`vehicle`]: the quarter-car vehicle per wheel with Hertz contact and loss of contact;
//! - [`statics`]: static solutions by preconditioned conjugate gradients on the same kernel.

pub mod beam;
pub mod coupled;
pub mod explicit;
pub mod grid;
pub mod hex8;
pub mod mesh;
pub mod passage;
pub mod statics;
pub mod track_model;
pub mod vehicle;
