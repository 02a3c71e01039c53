//! The single-precision kernel's fields ([`super::Precision::Single`]): f32 copies of the
//! displacements and velocities, the f32 forces the kernel adds into, and the update's
//! coefficients rounded to f32.

use super::super::kernel::single_index;
use super::super::nodal::single_value;

/// The f32 copies of u and v that the single-precision kernel reads and the f32 forces it
/// adds into, in the layout of `kernel::single_index`: written by the nodal update (and
/// wherever u or v change outside it), so they equal u and v rounded at every step.
pub(super) struct SingleFields {
    pub(super) u: Vec<f32>,
    pub(super) v: Vec<f32>,
    pub(super) force: Vec<f32>,
    /// The update's coefficients per DOF (x y z per node) for v+ = v- - damp v- + gain f:
    /// damp = 1 - keep and gain (`Explicit::update_coefficients`) rounded to f32, which
    /// halves what the update reads for them and changes the damping rate by about 1e-7
    /// of itself.
    pub(super) damp: Vec<f32>,
    pub(super) gain: Vec<f32>,
}

impl SingleFields {
    /// All zero, for `dofs` DOFs.
    pub(super) fn new(dofs: usize) -> Self {
        Self {
            u: vec![0.0; dofs],
            v: vec![0.0; dofs],
            force: vec![0.0; dofs],
            damp: vec![0.0; dofs],
            gain: vec![0.0; dofs],
        }
    }

    /// Copies u and v (3 per node) of node plane `p` of a grid of `nodes` nodes per plane.
    pub(super) fn mirror_plane(&mut self, nodes: usize, p: usize, u: &[f64], v: &[f64]) {
        let dofs = 3 * p * nodes..3 * (p + 1) * nodes;
        let (u, v) = (&u[dofs.clone()], &v[dofs.clone()]);
        let (us, vs) = (&mut self.u[dofs.clone()], &mut self.v[dofs]);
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

    /// Copies u and v of DOF `d` (a grid of `plane` nodes per node plane).
    pub(super) fn mirror_dof(&mut self, plane: usize, d: usize, u: &[f64], v: &[f64]) {
        let i = single_index(plane, d);
        self.u[i] = single_value(u[d]);
        self.v[i] = single_value(v[d]);
    }

    /// [`Self::mirror_dof`] of the three DOFs of node `n`.
    pub(super) fn mirror_node(&mut self, plane: usize, n: usize, u: &[f64], v: &[f64]) {
        let x = single_index(plane, 3 * n);
        for c in 0..3 {
            self.u[x + c * plane] = single_value(u[3 * n + c]);
            self.v[x + c * plane] = single_value(v[3 * n + c]);
        }
    }

    /// The update's coefficients of DOF `d` from the f64 ones, v+ = keep v- + gain f.
    pub(super) fn set_coefficients(&mut self, d: usize, keep: f64, gain: f64) {
        // 1 - keep in f64 loses about 1e-16 / (1 - keep) of itself (1e-12 for the
        // smallest damping here), far below its f32 rounding.
        self.damp[d] = (1.0 - keep) as f32;
        self.gain[d] = gain as f32;
    }
}
