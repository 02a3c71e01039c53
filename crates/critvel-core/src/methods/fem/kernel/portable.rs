//! The portable path of the element kernel: one element at a time, in f64 (on the f32
//! values of the single-precision fields there), and the element force both paths and the
//! vector kernels' last elements share.

use super::layout::{Fields, Row};
use super::{ElementKernel, KernelConstants};

impl ElementKernel {
    /// Adds `sign` times the forces of the elements of row (j, k) into the force vector,
    /// one element at a time (the portable path).
    ///
    /// # Safety
    /// As [`Self::sweep`]; no other thread touches the nodes of the row.
    pub(super) unsafe fn row_forces(&self, j: usize, k: usize, fields: Fields, sign: f64) {
        let row = self.row(j, k);
        for i in 0..self.grid.shape()[0] {
            // SAFETY: the caller's.
            unsafe { self.element_forces(&row, i, fields, sign) };
        }
    }

    /// Where row (j, k) starts: its first element, and the first node of each of its four
    /// node lines along x (line L = dy + 2 dz holds the element's nodes 2 L and 2 L + 1).
    pub(super) fn row(&self, j: usize, k: usize) -> Row {
        let g = &self.grid;
        let (nx, ny) = (g.x.nodes().len(), g.y.nodes().len());
        let first = g.node(0, j, k);
        Row {
            element: g.element(0, j, k),
            lines: std::array::from_fn(|l| first + nx * (l & 1) + nx * ny * (l >> 1)),
        }
    }

    /// Where the components of row (j, k)'s four node lines start in the single-precision
    /// fields ([`single_index`](super::single_index)): `[line][component]`.
    pub(super) fn single_lines(&self, row: &Row, k: usize) -> [[usize; 3]; 4] {
        let plane = self.grid.x.nodes().len() * self.grid.y.nodes().len();
        std::array::from_fn(|l| {
            std::array::from_fn(|c| row.lines[l] + (2 * (k + (l >> 1)) + c) * plane)
        })
    }

    /// Adds `sign` times the forces of element `i` of `row` into the force vector (the
    /// portable path).
    ///
    /// # Safety
    /// As [`Self::row_forces`].
    #[inline(always)]
    pub(super) unsafe fn element_forces(&self, row: &Row, i: usize, fields: Fields, sign: f64) {
        let damped = !fields.v.is_null();
        // DOF of the element's node a (a = dx + 2 L).
        let dof = |a: usize| 3 * (row.lines[a >> 1] + i + (a & 1));
        let mut we = [0.0; 24];
        let mut ve = [0.0; 24];
        for a in 0..8 {
            let d = dof(a);
            // SAFETY: node a of an element of the grid: d + 3 <= 3 x nodes.
            unsafe {
                std::ptr::copy_nonoverlapping(fields.u.add(d), we.as_mut_ptr().add(3 * a), 3);
                if damped {
                    std::ptr::copy_nonoverlapping(fields.v.add(d), ve.as_mut_ptr().add(3 * a), 3);
                }
            }
        }
        let fe = self.element_force(row.element + i, sign, &mut we, damped.then_some(&ve));
        for a in 0..8 {
            let d = dof(a);
            for c in 0..3 {
                // SAFETY: as the gather; no other thread touches the row's nodes.
                unsafe { *fields.out.add(d + c) += fe[3 * a + c] };
            }
        }
    }

    /// [`Self::row_forces`] on the single-precision fields, one element at a time in f64.
    ///
    /// # Safety
    /// As [`Self::sweep_single`]; no other thread touches the nodes of the row.
    pub(super) unsafe fn row_forces_single(
        &self,
        j: usize,
        k: usize,
        fields: Fields<f32>,
        sign: f64,
    ) {
        let row = self.row(j, k);
        let lines = self.single_lines(&row, k);
        for i in 0..self.grid.shape()[0] {
            // SAFETY: the caller's.
            unsafe { self.element_forces_single(&row, &lines, i, fields, sign) };
        }
    }

    /// [`Self::element_forces`] on the single-precision fields (`lines` of
    /// [`Self::single_lines`]), the arithmetic in f64.
    ///
    /// # Safety
    /// As [`Self::row_forces_single`].
    #[inline(always)]
    pub(super) unsafe fn element_forces_single(
        &self,
        row: &Row,
        lines: &[[usize; 3]; 4],
        i: usize,
        fields: Fields<f32>,
        sign: f64,
    ) {
        let damped = !fields.v.is_null();
        // Where component c of the element's node a (a = dx + 2 L) lies.
        let at = |a: usize, c: usize| lines[a >> 1][c] + i + (a & 1);
        let mut we = [0.0; 24];
        let mut ve = [0.0; 24];
        for a in 0..8 {
            for c in 0..3 {
                // SAFETY: a node of an element of the grid, in the single fields' layout.
                unsafe {
                    we[3 * a + c] = f64::from(*fields.u.add(at(a, c)));
                    if damped {
                        ve[3 * a + c] = f64::from(*fields.v.add(at(a, c)));
                    }
                }
            }
        }
        let fe = self.element_force(row.element + i, sign, &mut we, damped.then_some(&ve));
        for a in 0..8 {
            for c in 0..3 {
                // SAFETY: as the gather; no other thread touches the row's nodes.
                unsafe { *fields.out.add(at(a, c)) += fe[3 * a + c] as f32 };
            }
        }
    }

    /// `sign` (K w + beta K v) - lambda_beta_off V b (b . v) of element `e` in the parity
    /// basis (`ParityElement`) from its nodal displacements `we` (overwritten) and velocities
    /// `ve` (None for beta = 0).
    #[inline(always)]
    pub(super) fn element_force(
        &self,
        e: usize,
        sign: f64,
        we: &mut [f64; 24],
        ve: Option<&[f64; 24]>,
    ) -> [f64; 24] {
        let shape = &self.parity[self.element_shape[e] as usize];
        let KernelConstants {
            mu,
            beta,
            lambda_beta_off,
            ..
        } = self.constants[self.element_material[e] as usize];
        let mut damping_off = 0.0;
        if let Some(ve) = ve {
            for (w, x) in we.iter_mut().zip(ve) {
                *w += beta * x;
            }
            if lambda_beta_off != 0.0 {
                // The volumetric damping taken out (StiffnessDamping::Shear).
                damping_off = sign * lambda_beta_off * shape.volume * shape.dilatation(ve);
            }
        }
        let mut fe = [0.0; 24];
        shape.force(sign * mu, we, damping_off, &mut fe);
        fe
    }
}
