//! The 3D finite-element method (thesis ch. 6): explicit time integration of a structured
//! hexahedral model of the track and the layered ground. The stages are separate modules:
//!
//! - the **model** a run works on: [`grid`] (structured grids of boxes with independently
//!   graded axes), [`model`] (materials with Rayleigh damping, face conditions, void, the
//!   model description the solver reads), [`mesh`] (the half-model mesh generator from layers
//!   graded with depth and width, and box regions with their own material), [`columns`]
//!   (ground-improvement column layouts as such regions, thesis §7.3.2);
//! - the **solver**: [`hex8`] (the 8-node box element with incompatible modes and a projected
//!   volumetric term: no shear locking in bending, no volumetric locking as nu -> 0.5),
//!   `parity` (the box element's matrix in its parity basis: 8 blocks of 3 x 3), `kernel`
//!   (the matrix-free element loop in slabs, with its AVX2 paths in double and in single
//!   precision), [`explicit`] (central differences with Rayleigh damping as internal
//!   forces; [`Precision`]; point masses and the coupling's nudges), `nodal` (the nodal update
//!   of a step), `boundaries` (fixed, roller and Lysmer-absorbing faces), `constraints` (the
//!   bodies on generalized coordinates, [`Constraints`], which the solver owns),
//!   `stability` (the stable step from the elements, eq. 6.4-6.5), [`statics`] (static
//!   solutions by preconditioned conjugate gradients on the same kernel);
//! - the **track and train** on it: [`beam`] (the rail as an Euler-Bernoulli beam, Hermite
//!   elements), [`coupled`] (the rail on railpads on the hexahedral model, subcycled),
//!   [`sleepers`] (embedded and flexible sleepers), [`track_model`] (the coupled half model of
//!   §6.2 from one description), [`vehicle`] (the quarter car with Hertz contact), [`passage`]
//!   (the train's passage and the energy balance), [`receivers`] (where histories are read)
//!   and [`speed_curve`] (a DAF curve over several speeds against the quasi-static reference,
//!   fig. 6.20);
//! - the **soil's response**: [`stress`] (strain and stress recovered in the elements),
//!   [`soil_record`] (stress points, the largest octahedral strains, strains along the track)
//!   and [`equivalent_linear`] (the soil's moduli and damping iterated to the strains, §6.5.1);
//! - [`cost`]: what a run will cost (elements, steps, memory) before it is built;
//! - [`state`]: a run's evolving state as bytes, for checkpoints that continue a run bit for bit.

pub mod beam;
mod boundaries;
pub mod columns;
mod constraints;
pub mod cost;
pub mod coupled;
pub mod equivalent_linear;
mod error;
pub mod explicit;
pub mod grid;
pub mod hex8;
mod kernel;
pub mod mesh;
pub mod model;
mod nodal;
mod parity;
pub mod passage;
pub mod receivers;
pub mod sleeper_beam;
pub mod sleepers;
pub mod soil_record;
pub mod spec;
pub mod spectra;
pub mod speed_curve;
mod stability;
pub mod state;
pub mod statics;
pub mod stress;
pub mod track_model;
pub mod vehicle;

pub use constraints::{BodyShape, Constraints};
pub use error::{Diverged, FemError};
pub use explicit::{Explicit, Precision};
pub use model::{Face, Faces, FemMaterial, Model, StiffnessDamping, VOID};
