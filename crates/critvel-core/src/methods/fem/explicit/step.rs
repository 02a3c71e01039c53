//! One central-difference step of the solver (module docs of [`super`]): the kernel's sweep
//! with the nodal update of each node plane it completes, in double or in single precision,
//! then the bodies of the constraints and their planes.

use std::ops::Range;

use rayon::prelude::*;

use super::super::kernel::Fields;
use super::super::nodal::{add_single_forces, update_dofs, update_dofs_single};
use super::{Explicit, ExternalLoad};

impl Explicit {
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
        let dt = self.dt;
        let held: Vec<(usize, f64)> = hold.iter().map(|&d| (d, self.u[d])).collect();
        self.sweep_and_update(&mut f, load.is_some());
        // The bodies (from their velocities before the step): their nodes' net forces and
        // dampers projected on their coordinates.
        self.constraints.update_velocities(&f);
        self.update_body_planes(&mut f);
        self.force = f;
        self.constraints.advance(dt, &mut self.u, &mut self.v);
        self.mirror_bodies();
        for &(d, u) in &held {
            self.u[d] = u;
            self.mirror_dof(d);
        }
        self.time += dt;
        self.steps += 1;
    }

    /// The kernel's sweep adding -K (u + beta v) into the net force `f`, with the
    /// centred-damping update of every node plane that it completes (coefficients of
    /// `refresh_update`) while the plane is in cache; planes with nodes of rigid bodies wait
    /// for the bodies (in single precision the kernel's part of their force is added into
    /// `f`). `loaded`: whether external loads stand in `f` (which the update clears), so
    /// that every node is updated, not only the moving ones.
    fn sweep_and_update(&mut self, f: &mut [f64], loaded: bool) {
        let dt = self.dt;
        let nodes = self.plane_nodes();
        let plane = 3 * nodes;
        let nodal = Nodal::new(&mut self.u, &mut self.v, f);
        let (keep, gain) = (&self.keep, &self.gain);
        let body_planes = self.constraints.body_planes();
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
    }

    /// The update of the node planes with nodes of rigid bodies, after the bodies took their
    /// share of the net force `f`: the bodies' nodes (keep = gain = 0) come to rest, in
    /// parallel over the planes; in single precision by the update of the other planes,
    /// with `f` as the whole net force (the kernel's part was added into it).
    fn update_body_planes(&mut self, f: &mut [f64]) {
        let dt = self.dt;
        let nodes = self.plane_nodes();
        let plane = 3 * nodes;
        let body_planes = self.constraints.body_planes();
        let body_planes = || {
            (0..body_planes.len())
                .into_par_iter()
                .filter(|&p| body_planes[p])
        };
        let nodal = Nodal::new(&mut self.u, &mut self.v, f);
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

// SAFETY: the sweep hands each node plane to one thread (see `Explicit::sweep_and_update`).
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
