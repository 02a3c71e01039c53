//! What a run will cost, from its layout alone (before the solver is built, so before its
//! memory is taken): the elements and nodes, the soil's stable step, the soil
//! steps of the passage, the element updates (elements x steps, the work of the time loop) and
//! the memory. Callers refuse a run whose cost is beyond reason before anything is allocated.

use super::explicit::Precision;
use super::kernel::ElementKernel;
use super::stability::stable_step;
use super::track_model::{rail_beam, soil_model, TrackModelSpec};
use super::FemError;

/// Memory of a built model per element (bytes): the thesis-sized Ledsgård model (236 973
/// elements, 247 000 nodes) peaks at 65 MB, 274 B per element; rounded up for the receivers,
/// the soil record and the snapshot buffers.
pub const BYTES_PER_ELEMENT: f64 = 320.0;

/// Memory that single precision adds per node (bytes): the f32 copies of u and v, the f32
/// forces and the update's two f32 coefficients, 3 DOFs each (the thesis-sized model peaks
/// at 79 MB in single precision against 69 MB in double, 40 B per node).
pub const SINGLE_BYTES_PER_NODE: f64 = 60.0;

/// The cost of one passage.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cost {
    pub elements: usize,
    /// Elements along, across and in depth.
    pub shape: [usize; 3],
    pub nodes: usize,
    /// The soil's time step (s): the one given, or `safety` times the mesh's stable step, as
    /// the solver computes it before its bodies (sleepers that bend lower it by their own
    /// stiffness, about 2 % on the Ledsgård track: docs/fem.md "The sleepers' bending and
    /// pitch").
    pub time_step: f64,
    /// Soil steps of the passage.
    pub steps: f64,
    /// Rail elements and rail steps per soil step (the rail's step from its own bound with
    /// the railpads and the wheels, their masses on the far side left out).
    pub rail_elements: usize,
    pub substeps: f64,
    /// Memory of the built model (bytes).
    pub bytes: f64,
    /// The element kernel's arithmetic (its rate differs: docs/performance.md).
    pub precision: Precision,
}

impl Cost {
    /// Element updates of the passage: elements x steps.
    pub fn element_updates(&self) -> f64 {
        self.elements as f64 * self.steps
    }

    /// Rail element updates of the passage: rail elements x substeps x steps.
    pub fn rail_updates(&self) -> f64 {
        self.rail_elements as f64 * self.substeps * self.steps
    }
}

/// The cost of a passage of `duration` (s) on the model of `spec`.
pub fn estimate(spec: &TrackModelSpec, duration: f64) -> Result<Cost, FemError> {
    let model = soil_model(spec)?.model;
    model.check()?;
    let time_step = match spec.time_step {
        Some(dt) => dt,
        // The solver's own bound: the element kernel's shapes and materials are a few bytes
        // per element, the fields and masses it does not allocate are the rest.
        None => spec.safety * stable_step(&model, &ElementKernel::new(&model)),
    };
    // The rail's step from a two-element probe of the same section (its bound does not
    // depend on the number of elements).
    let (r, p) = (&spec.rail, &spec.pads);
    let mut probe = rail_beam(spec, 2)?;
    probe.support_nodes(
        p.stiffness + spec.wheel_stiffness,
        p.damping,
        (0.0, 0.0),
        spec.safety,
    );
    let substeps = match spec.substeps {
        Some(m) => m as f64,
        None => (time_step / probe.time_steps().1).ceil().max(1.0),
    };
    let grid = &model.grid;
    Ok(Cost {
        rail_elements: (spec.mesh.length / r.element_length).floor() as usize,
        substeps,
        elements: grid.element_count(),
        shape: grid.shape(),
        nodes: grid.node_count(),
        time_step,
        steps: (duration / time_step).ceil(),
        bytes: BYTES_PER_ELEMENT * grid.element_count() as f64
            + match spec.precision {
                Precision::Double => 0.0,
                Precision::Single => SINGLE_BYTES_PER_NODE * grid.node_count() as f64,
            },
        precision: spec.precision,
    })
}
