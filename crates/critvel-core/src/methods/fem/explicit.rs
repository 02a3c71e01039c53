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
//! factor; the faces' constraints and dashpots from `boundaries`; rigid bodies and
//! point masses from `constraints`.

use std::ops::Range;

use rayon::prelude::*;

use super::boundaries::{face_conditions, FaceConditions};
use super::constraints::{Body, NO_BODY};
use super::grid::Grid;
use super::kernel::{single_index, ElementKernel, Fields};
use super::model::Model;
use super::nodal::{add_single_forces, single_value, update_dofs, update_dofs_single};
use super::stability::stable_step;
use super::state::{StateError, StateReader, StateWriter};
use crate::error::ParameterError;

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

/// The f32 copies of u and v that the single-precision kernel reads and the f32 forces it
/// adds into, in the layout of `kernel::single_index`: written by the nodal update (and
/// wherever u or v change outside it), so they equal u and v rounded at every step.
struct SingleFields {
    u: Vec<f32>,
    v: Vec<f32>,
    force: Vec<f32>,
    /// The update's coefficients per DOF (x y z per node) for v+ = v- - damp v- + gain f:
    /// damp = 1 - keep and gain (`Explicit::update_coefficients`) rounded to f32, which
    /// halves what the update reads for them and changes the damping rate by about 1e-7
    /// of itself.
    damp: Vec<f32>,
    gain: Vec<f32>,
}

/// What adds the external nodal forces (N, 3 per node) at a time (s) into its argument.
pub(crate) type ExternalLoad<'a> = &'a dyn Fn(f64, &mut [f64]);

/// The explicit solver state.
pub struct Explicit {
    pub(super) grid: Grid,
    /// The element kernel (shapes, materials, the slabs of rows).
    pub(super) kernel: ElementKernel,
    /// Lumped mass per node (kg).
    pub(super) mass: Vec<f64>,
    /// The alpha M damping per node (N s/m): sum of alpha rho V / 8 of its elements.
    pub(super) alpha_mass: Vec<f64>,
    /// Boundary dashpot per DOF (N s/m).
    pub(super) dashpot: Vec<f64>,
    /// Constrained DOFs.
    pub(super) fixed: Vec<bool>,
    /// Bodies (sleepers) and the body of each node (`NO_BODY` for none).
    pub(super) bodies: Vec<Body>,
    pub(super) node_body: Vec<u32>,
    /// Node planes (k) with nodes of rigid bodies: updated after the bodies, not in the sweep.
    pub(super) body_planes: Vec<bool>,
    /// Per node plane, the runs of its nodes (indices within the plane) that a step without
    /// external loads updates: all but the nodes of void elements only, which are at rest
    /// and never forced (the kernel leaves void rows out), so their update changes nothing.
    moving: Vec<Vec<Range<usize>>>,
    pub(super) u: Vec<f64>,
    pub(super) v: Vec<f64>,
    force: Vec<f64>,
    /// The single-precision kernel's fields (None in double precision).
    single: Option<SingleFields>,
    /// Velocity update coefficients per DOF (`refresh_update`).
    pub(super) keep: Vec<f64>,
    pub(super) gain: Vec<f64>,
    pub(super) dt: f64,
    /// The stable step (s): the mesh's (`mesh_stable`), lowered by the bodies' own
    /// stiffness, the largest omega^2 of which is `body_omega2` (rad2/s2).
    pub(super) stable: f64,
    pub(super) mesh_stable: f64,
    pub(super) body_omega2: f64,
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
            bodies: Vec::new(),
            node_body: vec![NO_BODY; g.node_count()],
            body_planes: vec![false; g.z.nodes().len()],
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
            body_omega2: 0.0,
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
        self.refix_bodies();
        self.refresh_update();
        self.mirror_all();
    }

    /// Sets the arithmetic of the element kernel (a solver from [`Self::new`] is double).
    pub fn set_precision(&mut self, precision: Precision) {
        let dofs = self.u.len();
        self.single = match precision {
            Precision::Double => None,
            Precision::Single => Some(SingleFields {
                u: vec![0.0; dofs],
                v: vec![0.0; dofs],
                force: vec![0.0; dofs],
                damp: vec![0.0; dofs],
                gain: vec![0.0; dofs],
            }),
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
        for p in 0..self.body_planes.len() {
            self.mirror_plane(p);
        }
    }

    /// Copies u and v of node plane `p` into the single-precision fields, if any.
    fn mirror_plane(&mut self, p: usize) {
        let nodes = self.plane_nodes();
        if let Some(single) = &mut self.single {
            let dofs = 3 * p * nodes..3 * (p + 1) * nodes;
            let (u, v) = (&self.u[dofs.clone()], &self.v[dofs.clone()]);
            let (us, vs) = (&mut single.u[dofs.clone()], &mut single.v[dofs]);
            for c in 0..3 {
                let copies = us[c * nodes..(c + 1) * nodes]
                    .iter_mut()
                    .zip(&mut vs[c * nodes..(c + 1) * nodes]);
                for (q, (us, vs)) in copies.enumerate() {
                    *us = single_value(u[3 * q + c]);
                    *vs = single_value(v[3 * q + c]);
                }
            }
        }
    }

    /// Copies u and v of DOF `d` into the single-precision fields, if any (after a change
    /// outside the nodal update).
    pub(super) fn mirror_dof(&mut self, d: usize) {
        let plane = self.plane_nodes();
        if let Some(single) = &mut self.single {
            let i = single_index(plane, d);
            single.u[i] = single_value(self.u[d]);
            single.v[i] = single_value(self.v[d]);
        }
    }

    /// [`Self::mirror_dof`] of the three DOFs of node `n`.
    pub(super) fn mirror_node(&mut self, n: usize) {
        let plane = self.plane_nodes();
        if let Some(single) = &mut self.single {
            let x = single_index(plane, 3 * n);
            for c in 0..3 {
                single.u[x + c * plane] = single_value(self.u[3 * n + c]);
                single.v[x + c * plane] = single_value(self.v[3 * n + c]);
            }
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
        w.f64s(&self.body_state());
        w.f64(self.time);
        w.u64(self.steps);
    }

    /// Restores a state saved by [`Self::save_state`] on the same model.
    pub(crate) fn load_state(&mut self, r: &mut StateReader) -> Result<(), StateError> {
        r.f64s_into("the soil's displacements", &mut self.u)?;
        r.f64s_into("the soil's velocities", &mut self.v)?;
        let mut bodies = self.body_state();
        r.f64s_into("the bodies' coordinates", &mut bodies)?;
        self.set_body_state(&bodies);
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
        self.fit_bodies();
    }

    /// K w for a field `w` (3 per node), the elastic internal force (N).
    pub fn stiffness_times(&self, w: &[f64]) -> Vec<f64> {
        let mut out = vec![0.0; w.len()];
        self.kernel.add_forces(w, None, &mut out);
        out
    }

    /// One central-difference step with the external nodal forces that `load` adds into its
    /// argument (N, 3 per node, zeroed before) at the current time.
    pub fn step(&mut self, load: impl Fn(f64, &mut [f64])) {
        self.step_holding(Some(&load), &[]);
    }

    /// One step, M (v+ - v-) / dt = f_ext - K (u + beta v-) - D (v+ + v-) / 2 at the current
    /// displacements (D = alpha M + C_b; constrained DOFs stay at rest) and u += dt v+, except
    /// that the DOFs `hold` keep their displacement (DOFs the caller moves itself within
    /// substeps, after this velocity kick); the clock advances by dt. Without `load` there
    /// are no external forces (the single-precision update then reads no f64 forces outside
    /// the rigid bodies' planes).
    pub(crate) fn step_holding(&mut self, load: Option<ExternalLoad>, hold: &[usize]) {
        // The net force f_ext - K (u + beta v); the vector is all zero between steps (the
        // update clears what it reads).
        let mut f = std::mem::take(&mut self.force);
        if let Some(load) = load {
            load(self.time, &mut f);
        }
        let loaded = load.is_some();
        let dt = self.dt;
        let held: Vec<(usize, f64)> = hold.iter().map(|&d| (d, self.u[d])).collect();
        // The kernel's sweep, with the centred-damping update of every node plane that it
        // completes (coefficients of `refresh_update`) while the plane is in cache; planes
        // with nodes of rigid bodies wait for the bodies.
        let nodes = self.plane_nodes();
        let plane = 3 * nodes;
        let nodal = Nodal::new(&mut self.u, &mut self.v, &mut f);
        let (keep, gain, body_planes) = (&self.keep, &self.gain, &self.body_planes);
        // The runs of plane p's nodes to update: all of them where external loads (which
        // the update clears) may stand anywhere.
        let all = 0..nodes;
        let runs = |p: usize| {
            if loaded {
                std::slice::from_ref(&all)
            } else {
                &self.moving[p][..]
            }
        };
        match &mut self.single {
            None => {
                let update = |planes: Range<usize>| {
                    for p in planes.filter(|&p| !body_planes[p]) {
                        for run in runs(p) {
                            let dofs = p * plane + 3 * run.start..p * plane + 3 * run.end;
                            // SAFETY: node plane p is complete and no other thread touches
                            // it until the sweep ends (`ElementKernel::sweep`); the range
                            // lies within the vectors.
                            let fields = unsafe { nodal.plane(dofs.start, dofs.len()) };
                            update_dofs(fields, (&keep[dofs.clone()], &gain[dofs]), dt);
                        }
                    }
                };
                // SAFETY: u, v and f hold 3 numbers per node; no reference into them is
                // used until the sweep returns, and `update` writes only the planes the
                // sweep hands it.
                unsafe { self.kernel.sweep(nodal.fields(), -1.0, update) };
            }
            Some(single) => {
                let (single_damp, single_gain) = (&single.damp, &single.gain);
                let copies = Nodal::new(&mut single.u, &mut single.v, &mut single.force);
                let update = |planes: Range<usize>| {
                    for p in planes {
                        let dofs = p * plane..(p + 1) * plane;
                        // SAFETY: as above, for both the f64 fields and their f32 copies.
                        let (fields, copies) = unsafe {
                            (
                                nodal.plane(dofs.start, plane),
                                copies.plane(dofs.start, plane),
                            )
                        };
                        if body_planes[p] {
                            // The bodies read the net force: the kernel's part into f.
                            add_single_forces(fields.2, copies.2);
                        } else {
                            let (u, v, f) = fields;
                            let mut f = loaded.then_some(f);
                            let (us, vs, fs) = copies;
                            for run in runs(p) {
                                update_dofs_single(
                                    (u, v, f.as_deref_mut()),
                                    (us, vs, fs),
                                    (&single_damp[dofs.clone()], &single_gain[dofs.clone()]),
                                    dt,
                                    run.clone(),
                                );
                            }
                        }
                    }
                };
                // SAFETY: as above; the copies hold 3 numbers per node.
                unsafe { self.kernel.sweep_single(copies.fields(), -1.0, update) };
            }
        }
        // The bodies (from their velocities before the step): their nodes' net forces and
        // dampers projected on their coordinates.
        self.body_velocities(&f);
        // Then their planes' update, where the bodies' nodes (keep = gain = 0) come to rest,
        // in parallel over the planes; in single precision by the update of the other
        // planes, with f as the whole net force (the kernel's part was added into it).
        let body_planes = &self.body_planes;
        let body_planes = || {
            (0..body_planes.len())
                .into_par_iter()
                .filter(|&p| body_planes[p])
        };
        let nodal = Nodal::new(&mut self.u, &mut self.v, &mut f);
        match &mut self.single {
            None => {
                let (keep, gain) = (&self.keep, &self.gain);
                body_planes().for_each(|p| {
                    let dofs = p * plane..(p + 1) * plane;
                    // SAFETY: each plane once, within the vectors, no other reference.
                    let fields = unsafe { nodal.plane(dofs.start, plane) };
                    update_dofs(fields, (&keep[dofs.clone()], &gain[dofs]), dt);
                });
            }
            Some(single) => {
                let (single_damp, single_gain) = (&single.damp, &single.gain);
                let copies = Nodal::new(&mut single.u, &mut single.v, &mut single.force);
                body_planes().for_each(|p| {
                    let dofs = p * plane..(p + 1) * plane;
                    // SAFETY: as above, for the f64 fields and their copies.
                    let ((u, v, f), copies) = unsafe {
                        (
                            nodal.plane(dofs.start, plane),
                            copies.plane(dofs.start, plane),
                        )
                    };
                    update_dofs_single(
                        (u, v, Some(f)),
                        copies,
                        (&single_damp[dofs.clone()], &single_gain[dofs]),
                        dt,
                        0..nodes,
                    );
                });
            }
        }
        self.force = f;
        self.move_bodies(dt);
        for &(d, u) in &held {
            self.u[d] = u;
            self.mirror_dof(d);
        }
        self.time += dt;
        self.steps += 1;
    }

    /// The velocity update coefficients per DOF for the current step: v+ = keep v- + gain f
    /// (f the net force) with keep = (m - h) / (m + h), gain = dt / (m + h), h = dt c / 2
    /// (centred damping); zero
    /// for constrained DOFs and nodes of rigid bodies (updated as bodies).
    pub(super) fn refresh_update(&mut self) {
        for d in 0..self.fixed.len() {
            self.update_coefficients(d);
        }
        self.refresh_bodies();
    }

    /// The velocity update coefficients of DOF `d` (see `refresh_update`).
    pub(super) fn update_coefficients(&mut self, d: usize) {
        let n = d / 3;
        if self.fixed[d] || self.node_body[n] != NO_BODY {
            self.keep[d] = 0.0;
            self.gain[d] = 0.0;
        } else {
            let m = self.mass[n];
            let h = 0.5 * self.dt * (self.alpha_mass[n] + self.dashpot[d]);
            self.keep[d] = (m - h) / (m + h);
            self.gain[d] = self.dt / (m + h);
        }
        if let Some(single) = &mut self.single {
            // 1 - keep in f64 loses about 1e-16 / (1 - keep) of itself (1e-12 for the
            // smallest damping here), far below its f32 rounding.
            single.damp[d] = (1.0 - self.keep[d]) as f32;
            single.gain[d] = self.gain[d] as f32;
        }
    }
}

/// Raw pointers to u, v and f (or their f32 copies) for the kernel's sweep and the updates
/// inside it (each node plane updated once, by one thread, after the kernel is done with it).
struct Nodal<T> {
    u: *mut T,
    v: *mut T,
    f: *mut T,
}
impl<T> Clone for Nodal<T> {
    fn clone(&self) -> Self {
        *self
    }
}
impl<T> Copy for Nodal<T> {}

// SAFETY: the sweep hands each node plane to one thread (see `step_holding`).
unsafe impl<T> Send for Nodal<T> {}
unsafe impl<T> Sync for Nodal<T> {}

impl<T> Nodal<T> {
    fn new(u: &mut [T], v: &mut [T], f: &mut [T]) -> Self {
        Self {
            u: u.as_mut_ptr(),
            v: v.as_mut_ptr(),
            f: f.as_mut_ptr(),
        }
    }

    /// The kernel's view: it reads u and v and adds into f.
    fn fields(&self) -> Fields<T> {
        Fields::new(self.u, self.v, self.f)
    }

    /// u, v and f of `len` DOFs from `start`.
    ///
    /// # Safety
    /// The range lies within the vectors and nothing else reads or writes it meanwhile.
    #[allow(clippy::mut_from_ref, clippy::type_complexity)]
    unsafe fn plane(&self, start: usize, len: usize) -> (&mut [T], &mut [T], &mut [T]) {
        // SAFETY: the caller's.
        unsafe {
            (
                std::slice::from_raw_parts_mut(self.u.add(start), len),
                std::slice::from_raw_parts_mut(self.v.add(start), len),
                std::slice::from_raw_parts_mut(self.f.add(start), len),
            )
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
