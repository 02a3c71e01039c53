//! Explicit central-difference time integration of the structured hexahedral model (thesis
//! eq. 6.1-6.3) with a lumped mass, matrix-free element kernels and Rayleigh damping applied
//! as internal forces (thesis §6.3.1-6.3.2).
//!
//! One step, with v- and v+ the velocities at the half steps before and after:
//!
//! ```text
//! M (v+ - v-) / dt = f_ext - K (u + beta v-) - D (v+ + v-) / 2,   D = alpha M + C_b
//! u += dt v+
//! ```
//!
//! K (u + beta v-) is the internal force of C = alpha M + beta K (eq. 6.7) with the beta K part
//! on the velocity, so it is not lost to row-sum lumping (the row sums of K vanish); C_b are the boundary
//! dashpots. The diagonal damping D is taken at the mean of the two half-step velocities
//! (the centred velocity of the classical central-difference scheme): still explicit, second
//! order, and it does not shorten the stable step, whereas taken at v- the Lysmer dashpots of
//! a nearly incompressible clay (rate 2 c_p / dx) cut the step by a quarter. K is never
//! assembled: the matrix-free element kernel (`kernel`) applies it.
//!
//! The stable step (eq. 6.4-6.5) comes from the mesh (`stability`) times a safety
//! factor; the faces' constraints and dashpots from `boundaries`; the bodies on the nodes
//! from `constraints`, which the solver owns (`Constraints`), and what the track attaches to
//! it (bodies, point masses, the coupling's nudges) in `explicit::constrained`. The step
//! itself, in double and in single precision, is `explicit::step`; the single-precision
//! fields `explicit::single`.

use std::ops::Range;

use super::boundaries::{face_conditions, FaceConditions};
use super::constraints::Constraints;
use super::grid::Grid;
use super::kernel::ElementKernel;
use super::model::Model;
use super::stability::stable_step;
use super::state::{StateError, StateReader, StateWriter};
use crate::error::ParameterError;
use single::SingleFields;

mod constrained;
mod single;
mod step;

/// The arithmetic of the element kernel (`[fem] precision`, docs/fem.md "Precision"). The
/// default is that of a run's spec (`FemSpec`, `critvel fem`): single, which changes the
/// shipped cases' results by about 1e-6 of themselves and runs 1.2-1.7 times as fast
/// (docs/performance.md). [`Explicit::new`] builds a solver in double precision;
/// [`Explicit::set_precision`] changes it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Deserialize, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Precision {
    /// f64 throughout.
    Double,
    /// The element kernel in f32: it reads f32 copies of the displacements and velocities
    /// and adds its forces in f32 (eight elements per AVX2 register instead of four). The
    /// displacements, the velocities, their update, the external loads and everything read
    /// from the solver stay f64, so rounding does not accumulate over a run: each step's
    /// internal forces carry a relative error of about 1e-7 of the element forces.
    #[default]
    Single,
}

impl Precision {
    /// The name a case file and a summary give it: "single" or "double".
    pub fn name(self) -> &'static str {
        match self {
            Self::Single => "single",
            Self::Double => "double",
        }
    }
}

/// What adds the external nodal forces (N, 3 per node) at a time (s) into its argument.
pub(crate) type ExternalLoad<'a> = &'a dyn Fn(f64, &mut [f64]);

/// The explicit solver state.
pub struct Explicit {
    grid: Grid,
    /// The element kernel (shapes, materials, the slabs of rows).
    pub(super) kernel: ElementKernel,
    /// Lumped mass per node (kg).
    mass: Vec<f64>,
    /// The alpha M damping per node (N s/m): sum of alpha rho V / 8 of its elements.
    alpha_mass: Vec<f64>,
    /// Boundary dashpot per DOF (N s/m).
    dashpot: Vec<f64>,
    /// Constrained DOFs.
    fixed: Vec<bool>,
    /// The bodies (sleepers) on the nodes.
    constraints: Constraints,
    /// Per node plane, the runs of its nodes (indices within the plane) that a step without
    /// external loads updates: all but the nodes of void elements only, which are at rest
    /// and never forced (the kernel leaves void rows out), so their update changes nothing.
    moving: Vec<Vec<Range<usize>>>,
    u: Vec<f64>,
    v: Vec<f64>,
    force: Vec<f64>,
    /// The single-precision kernel's fields (None in double precision).
    single: Option<SingleFields>,
    /// Velocity update coefficients per DOF (`refresh_update`).
    keep: Vec<f64>,
    gain: Vec<f64>,
    dt: f64,
    /// The stable step (s): the mesh's (`mesh_stable`), lowered by the bodies' own
    /// stiffness ([`Constraints::omega2`]).
    stable: f64,
    mesh_stable: f64,
    time: f64,
    steps: u64,
}

impl Explicit {
    /// The solver for `model` with time step `safety` (0 < safety <= 1) times the stable step,
    /// in double precision.
    pub fn new(model: &Model, safety: f64) -> Result<Self, ParameterError> {
        if !(safety > 0.0 && safety <= 1.0) {
            return Err(ParameterError::new(
                "time_step_safety",
                safety,
                "must be in (0, 1]: the central-difference step is stable only below 2 / omega_max",
            ));
        }
        model.check()?;
        let g = &model.grid;
        let kernel = ElementKernel::new(model);
        let (mut mass, alpha_mass) = lumped_mass(model, &kernel);
        let stable = stable_step(model, &kernel);
        let FaceConditions { mut fixed, dashpot } = face_conditions(model, &kernel);
        // Per node plane, the runs of nodes with mass: the others are nodes of void elements
        // only, held at rest below (a unit mass keeps the arithmetic finite).
        let plane = g.x.nodes().len() * g.y.nodes().len();
        let moving = mass
            .chunks(plane)
            .map(|masses| {
                let mut runs: Vec<Range<usize>> = Vec::new();
                for (q, _) in masses.iter().enumerate().filter(|(_, &m)| m > 0.0) {
                    match runs.last_mut() {
                        Some(run) if run.end == q => run.end += 1,
                        _ => runs.push(q..q + 1),
                    }
                }
                runs
            })
            .collect();
        for (n, m) in mass.iter_mut().enumerate() {
            if *m == 0.0 {
                *m = 1.0;
                fixed[3 * n..3 * n + 3].fill(true);
            }
        }
        let dofs = 3 * g.node_count();
        let mut solver = Self {
            grid: g.clone(),
            kernel,
            mass,
            alpha_mass,
            dashpot,
            fixed,
            constraints: Constraints::new(g.z.nodes().len(), plane),
            moving,
            u: vec![0.0; dofs],
            v: vec![0.0; dofs],
            force: vec![0.0; dofs],
            single: None,
            keep: vec![0.0; dofs],
            gain: vec![0.0; dofs],
            dt: safety * stable,
            stable,
            mesh_stable: stable,
            time: 0.0,
            steps: 0,
        };
        solver.refresh_update();
        Ok(solver)
    }

    /// Constrains component `c` (0 = x, 1 = y, 2 = z) at every node (for one- and
    /// two-dimensional checks and plane models).
    pub fn fix_component(&mut self, c: usize) {
        for n in 0..self.mass.len() {
            self.fixed[3 * n + c] = true;
            self.u[3 * n + c] = 0.0;
            self.v[3 * n + c] = 0.0;
        }
        self.constraints.refix(&self.fixed);
        self.refresh_update();
        self.mirror_all();
    }

    /// Sets the arithmetic of the element kernel (a solver from [`Self::new`] is double).
    pub fn set_precision(&mut self, precision: Precision) {
        let dofs = self.u.len();
        self.single = match precision {
            Precision::Double => None,
            Precision::Single => Some(SingleFields::new(dofs)),
        };
        self.refresh_update();
        self.mirror_all();
    }

    /// The element kernel's code path on this CPU: "avx2-fma" (AVX2 and FMA detected at run
    /// time: the vectorised kernel) or "portable".
    pub fn kernel_path(&self) -> &'static str {
        self.kernel.path()
    }

    /// The arithmetic of the element kernel.
    pub fn precision(&self) -> Precision {
        if self.single.is_some() {
            Precision::Single
        } else {
            Precision::Double
        }
    }

    /// Nodes per node plane (k).
    fn plane_nodes(&self) -> usize {
        self.grid.x.nodes().len() * self.grid.y.nodes().len()
    }

    /// Copies u and v into the single-precision fields, if any.
    fn mirror_all(&mut self) {
        let nodes = self.plane_nodes();
        if let Some(single) = &mut self.single {
            for p in 0..self.grid.z.nodes().len() {
                single.mirror_plane(nodes, p, &self.u, &self.v);
            }
        }
    }

    /// Copies u and v of DOF `d` into the single-precision fields, if any (after a change
    /// outside the nodal update).
    fn mirror_dof(&mut self, d: usize) {
        let plane = self.plane_nodes();
        if let Some(single) = &mut self.single {
            single.mirror_dof(plane, d, &self.u, &self.v);
        }
    }

    /// Whether each DOF is constrained (3 per node).
    pub fn constrained(&self) -> &[bool] {
        &self.fixed
    }

    /// The diagonal of K (N/m), 3 per node, for preconditioning.
    pub(crate) fn stiffness_diagonal(&self) -> Vec<f64> {
        self.kernel.stiffness_diagonal()
    }

    /// The stable step of the mesh (s; eq. 6.5 with the stiffness damping), before the safety
    /// factor.
    pub fn stable_step(&self) -> f64 {
        self.stable
    }

    /// The time step in use (s).
    pub fn time_step(&self) -> f64 {
        self.dt
    }

    /// Sets the time step (s); an error above the stable step.
    pub fn set_time_step(&mut self, dt: f64) -> Result<(), ParameterError> {
        if !(dt > 0.0 && dt <= self.stable) {
            return Err(ParameterError::new(
                "time_step",
                dt,
                format!(
                    "must be > 0 and at most the stable step {:.4e} s of this mesh (eq. 6.4-6.5): the run would be unstable",
                    self.stable
                ),
            ));
        }
        self.dt = dt;
        self.refresh_update();
        Ok(())
    }

    /// Time reached (s) and steps taken.
    pub fn time(&self) -> (f64, u64) {
        (self.time, self.steps)
    }

    /// Saves what a step changes: displacements (m), velocities (m/s), the clock (s) and the
    /// steps taken (the force vector is all zero between steps).
    pub(crate) fn save_state(&self, w: &mut StateWriter) {
        w.f64s(&self.u);
        w.f64s(&self.v);
        w.f64s(&self.constraints.state());
        w.f64(self.time);
        w.u64(self.steps);
    }

    /// Restores a state saved by [`Self::save_state`] on the same model.
    pub(crate) fn load_state(&mut self, r: &mut StateReader) -> Result<(), StateError> {
        r.f64s_into("the soil's displacements", &mut self.u)?;
        r.f64s_into("the soil's velocities", &mut self.v)?;
        let mut bodies = self.constraints.state();
        r.f64s_into("the bodies' coordinates", &mut bodies)?;
        self.constraints
            .set_state(&bodies, &mut self.u, &mut self.v);
        self.time = r.f64("the soil's time")?;
        self.steps = r.u64("the soil's steps")?;
        self.mirror_all();
        Ok(())
    }

    /// The grid.
    pub fn grid(&self) -> &Grid {
        &self.grid
    }

    /// Displacements (m), 3 per node (x, y, z; z downward).
    pub fn displacements(&self) -> &[f64] {
        &self.u
    }

    /// Velocities at the last half step (m/s), 3 per node.
    pub fn velocities(&self) -> &[f64] {
        &self.v
    }

    /// Lumped nodal masses (kg).
    pub fn masses(&self) -> &[f64] {
        &self.mass
    }

    /// Sets initial displacements (m), 3 per node; constrained DOFs stay zero.
    pub fn set_displacements(&mut self, u: &[f64]) {
        for (i, (d, &s)) in self.u.iter_mut().zip(u).enumerate() {
            *d = if self.fixed[i] { 0.0 } else { s };
        }
        self.mirror_all();
        self.constraints.fit(&mut self.u, &mut self.v, &self.mass);
        self.mirror_bodies();
    }

    /// K w for a field `w` (3 per node), the elastic internal force (N).
    pub fn stiffness_times(&self, w: &[f64]) -> Vec<f64> {
        let mut out = vec![0.0; w.len()];
        self.kernel.add_forces(w, None, &mut out);
        out
    }

    /// The velocity update coefficients per DOF for the current step: v+ = keep v- + gain f
    /// (f the net force) with keep = (m - h) / (m + h), gain = dt / (m + h), h = dt c / 2
    /// (centred damping); zero
    /// for constrained DOFs and nodes of rigid bodies (updated as bodies).
    fn refresh_update(&mut self) {
        for d in 0..self.fixed.len() {
            self.update_coefficients(d);
        }
        let (dt, alpha_mass, dashpot) = (self.dt, &self.alpha_mass, &self.dashpot);
        self.constraints.refresh(dt, alpha_mass, dashpot);
    }

    /// The velocity update coefficients of DOF `d` (see `refresh_update`).
    fn update_coefficients(&mut self, d: usize) {
        let n = d / 3;
        if self.fixed[d] || self.constraints.node_in_body(n) {
            self.keep[d] = 0.0;
            self.gain[d] = 0.0;
        } else {
            let m = self.mass[n];
            let h = 0.5 * self.dt * (self.alpha_mass[n] + self.dashpot[d]);
            self.keep[d] = (m - h) / (m + h);
            self.gain[d] = self.dt / (m + h);
        }
        if let Some(single) = &mut self.single {
            single.set_coefficients(d, self.keep[d], self.gain[d]);
        }
    }
}

/// The lumped mass rho V / 8 per node of its elements (kg) and the alpha M damping per node
/// (N s/m), summed over the elements in grid order.
fn lumped_mass(model: &Model, kernel: &ElementKernel) -> (Vec<f64>, Vec<f64>) {
    let g = &model.grid;
    let [ex, ey, ez] = g.shape();
    let mut mass = vec![0.0; g.node_count()];
    let mut alpha_mass = vec![0.0; g.node_count()];
    for k in 0..ez {
        for j in 0..ey {
            for i in 0..ex {
                let e = g.element(i, j, k);
                let Some(mat) = kernel.material_of(e) else {
                    continue;
                };
                let m = &model.materials[mat];
                let node_mass =
                    m.elastic.density * kernel.shapes()[kernel.shape_of(e)].volume / 8.0;
                for n in g.element_nodes(i, j, k) {
                    mass[n] += node_mass;
                    alpha_mass[n] += m.alpha * node_mass;
                }
            }
        }
    }
    (mass, alpha_mass)
}

#[cfg(test)]
mod tests;
