//! What a run will cost, from its layout alone (before the solver is built, so before its
//! memory is taken): the elements and nodes, the soil's stable step, the soil
//! steps of the passage, the element updates (elements x steps, the work of the time loop) and
//! the memory. Callers refuse a run whose cost is beyond reason before anything is allocated.

use super::kernel::ElementKernel;
use super::stability::stable_step;
use super::track_model::{soil_model, TrackModelSpec};
use super::FemError;

/// Memory of a built model per element (bytes): the thesis-sized Ledsgård model (236 973
/// elements, 247 000 nodes) peaks at 65 MB, 274 B per element; rounded up for the receivers,
/// the soil record and the snapshot buffers.
pub const BYTES_PER_ELEMENT: f64 = 320.0;

/// The cost of one passage.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cost {
    pub elements: usize,
    /// Elements along, across and in depth.
    pub shape: [usize; 3],
    pub nodes: usize,
    /// The soil's time step (s): the one given, or `safety` times the stable step, as the
    /// solver computes it.
    pub time_step: f64,
    /// Soil steps of the passage.
    pub steps: f64,
    /// Memory of the built model (bytes).
    pub bytes: f64,
}

impl Cost {
    /// Element updates of the passage: elements x steps.
    pub fn element_updates(&self) -> f64 {
        self.elements as f64 * self.steps
    }
}

/// The cost of a passage of `duration` (s) on the model of `spec`.
pub fn estimate(spec: &TrackModelSpec, duration: f64) -> Result<Cost, FemError> {
    let (model, _, _) = soil_model(spec)?;
    model.check()?;
    let time_step = match spec.time_step {
        Some(dt) => dt,
        // The solver's own bound: the element kernel's shapes and materials are a few bytes
        // per element, the fields and masses it does not allocate are the rest.
        None => spec.safety * stable_step(&model, &ElementKernel::new(&model)),
    };
    let grid = &model.grid;
    Ok(Cost {
        elements: grid.element_count(),
        shape: grid.shape(),
        nodes: grid.node_count(),
        time_step,
        steps: (duration / time_step).ceil(),
        bytes: BYTES_PER_ELEMENT * grid.element_count() as f64,
    })
}
