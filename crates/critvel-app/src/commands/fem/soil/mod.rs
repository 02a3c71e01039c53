//! What `critvel fem` writes about the soil (thesis §7.2.1, fig. 7.1-7.7): the stress points'
//! histories and stress paths, the octahedral strains along the track and with depth, the
//! equivalent-linear iteration, and the per-element fields for ParaView.
//!
//! Stresses are written **compression positive** (soil mechanics: every component is minus the
//! continuum-mechanics stress of the model); strains as the model gives them (extension
//! positive, engineering shears); p (eq. 2.9) compression positive, q (eq. 2.13) >= 0. They are
//! the train's part (the model is linear and starts from rest); with `fem.gravity` the
//! self-weight state's p and q are added in their own columns.
//!
//! The stress points (`stress_points`), the strains (`strains`) and the equivalent-linear
//! iteration (`equivalent_linear`).

mod equivalent_linear;
mod strains;
mod stress_points;

pub(in crate::commands) use equivalent_linear::LayerIterationJson;
pub(super) use equivalent_linear::{equivalent_linear_csv, iteration_rows, mode_name};
pub(in crate::commands) use strains::DepthRow;
pub(super) use strains::{depth_profile, soil_volume, strains_along, strains_depth};
pub(super) use stress_points::{gravity_stresses, stress_points};
