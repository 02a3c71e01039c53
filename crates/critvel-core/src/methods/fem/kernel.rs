//! The matrix-free element kernel of the explicit solver: the internal forces K (u + beta v)
//! of the structured hexahedral mesh, never assembling K.
//!
//! Every element applies its shape's matrix ([`BoxElement`], shared by all elements of the
//! same size and Poisson's ratio, scaled by their mu, in its parity basis `ParityElement`)
//! to its 24 displacements, row by row along x. The element planes (k) are cut into slabs of
//! about equal work, processed in two phases: the even slabs in parallel, and each odd one as
//! soon as the two even ones beside it are done. Two slabs of one phase are separated by a
//! slab of the other, so they share no node and their scatters into the force vector never
//! touch the same entry; an odd slab shares nodes only with its two even neighbours, which it
//! waits for. That disjointness is what makes the unsafe scatter sound, and
//! [`ElementKernel::new`] checks it on the slabs it builds. Within a slab one thread sweeps
//! the rows in memory order, so the node lines a row shares with the next stay in cache (a
//! mesh larger than the cache is read about once per step, where colouring the rows by the
//! parity of j and k read it four times).
//!
//! The sweep runs in double precision on the solver's f64 fields ([`ElementKernel::sweep`];
//! `avx2`, four elements per register) or in single precision on f32 copies laid out by
//! component within each node plane ([`ElementKernel::sweep_single`], [`single_index`];
//! `avx2_single`, eight elements per register); `lanes` holds the element arithmetic both
//! vector kernels share.

use std::collections::HashMap;
use std::ops::Range;
use std::sync::atomic::{AtomicUsize, Ordering};

use super::grid::Grid;
use super::hex8::BoxElement;
use super::model::{Model, StiffnessDamping, VOID};
use super::parity::{ParityElement, ParityElement32};

/// Repeats a block for each listed index (a loop the compiler must unroll: with constant
/// indices the 8 x 3 registers of an element stay registers instead of a stack array).
#[cfg(target_arch = "x86_64")]
macro_rules! unroll {
    ($i:ident in [$($v:literal),*] $body:block) => {
        $({
            let $i: usize = $v;
            $body
        })*
    };
}

#[cfg(target_arch = "x86_64")]
mod avx2;
#[cfg(target_arch = "x86_64")]
pub(super) use avx2::{interleave_nodes, load_nodes};
#[cfg(target_arch = "x86_64")]
mod avx2_single;
#[cfg(target_arch = "x86_64")]
mod lanes;

/// Per material, what the element kernel needs: f = mu k (u + beta v) - lambda_beta_off V b
/// b^T v.
#[derive(Debug, Clone, Copy)]
pub(crate) struct KernelConstants {
    /// Shear modulus (Pa).
    pub mu: f64,
    /// lambda / mu, which selects the element matrix.
    pub lambda_over_mu: f64,
    /// Stiffness-proportional damping (s).
    pub beta: f64,
    /// lambda beta for `StiffnessDamping::Shear` (the volumetric damping taken out), else 0.
    pub lambda_beta_off: f64,
}

/// The element kernel: shapes, per-element shape and material, and the coloured rows.
pub(crate) struct ElementKernel {
    grid: Grid,
    /// Distinct element matrices (box size and Poisson's ratio) and the one of each element.
    shapes: Vec<BoxElement>,
    /// The same matrices in the parity basis (what the loop applies), and rounded to f32
    /// for the single-precision sweep.
    parity: Vec<ParityElement>,
    parity32: Vec<ParityElement32>,
    element_shape: Vec<u32>,
    /// Per material: the kernel's constants; the last entry (all zero) is the void's.
    constants: Vec<KernelConstants>,
    /// Each element's index into `constants` (void mapped to the last).
    element_material: Vec<u16>,
    /// The slabs of each of the two phases.
    phases: [Vec<Slab>; 2],
    /// Whether the CPU has AVX2 and FMA (the vectorised element kernel).
    avx2: bool,
}

/// The first element of a row and the first node of each of its four node lines.
struct Row {
    element: usize,
    lines: [usize; 4],
}

/// A slab: its element planes (k) and their non-void rows (j, k) in memory order.
struct Slab {
    planes: Range<usize>,
    rows: Vec<(usize, usize)>,
}

/// Raw views of what a sweep reads (u, and v or null for beta = 0) and the force vector it
/// adds into, 3 numbers per node each (f64: x, y, z per node; f32: [`single_index`]): the
/// slabs of a phase read and write disjoint nodes (checked in `ElementKernel::new`), and a
/// slab's completed nodes may be updated by the caller while other slabs are still swept, so
/// no references into these vectors are held.
pub(crate) struct Fields<T = f64> {
    u: *const T,
    v: *const T,
    out: *mut T,
}
impl<T> Fields<T> {
    /// The views of u, v (null for beta = 0) and the force vector.
    pub fn new(u: *const T, v: *const T, out: *mut T) -> Self {
        Self { u, v, out }
    }
}
impl<T> Clone for Fields<T> {
    fn clone(&self) -> Self {
        *self
    }
}
impl<T> Copy for Fields<T> {}

// SAFETY: see the type's docs: concurrent slabs touch disjoint nodes.
unsafe impl<T> Send for Fields<T> {}
unsafe impl<T> Sync for Fields<T> {}

/// Where DOF `d` (3 n + c) lies in the single-precision fields of a grid with `plane` nodes
/// per node plane (k): each node plane holds its x components, then its y, then its z ones,
/// so a node line's components are contiguous (the eight-lane kernel loads them without
/// shuffles) and node plane p still spans the DOFs 3 p plane .. 3 (p + 1) plane.
#[inline(always)]
pub(crate) fn single_index(plane: usize, d: usize) -> usize {
    let (n, c) = (d / 3, d % 3);
    n + (2 * (n / plane) + c) * plane
}

impl ElementKernel {
    /// The element kernel's code path on this CPU: "avx2-fma" (the vectorised kernel) or
    /// "portable".
    pub(crate) fn path(&self) -> &'static str {
        if self.avx2 {
            "avx2-fma"
        } else {
            "portable"
        }
    }
}

/// Whether the vectorised element kernel can run on this CPU.
fn avx2_available() -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        std::arch::is_x86_feature_detected!("avx2") && std::arch::is_x86_feature_detected!("fma")
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        false
    }
}

impl ElementKernel {
    /// The kernel of `model` (checked with [`Model::check`] before).
    pub fn new(model: &Model) -> Self {
        let g = &model.grid;
        // The kernel's constants per material, then zeros for the void.
        let void = model.materials.len() as u16;
        let mut constants: Vec<_> = model
            .materials
            .iter()
            .map(|m| {
                let lambda = m.elastic.lame_lambda();
                let mu = m.elastic.shear_modulus();
                KernelConstants {
                    mu,
                    lambda_over_mu: lambda / mu,
                    beta: m.beta,
                    lambda_beta_off: match m.stiffness_damping {
                        StiffnessDamping::Full => 0.0,
                        StiffnessDamping::Shear => lambda * m.beta,
                    },
                }
            })
            .collect();
        constants.push(KernelConstants {
            mu: 0.0,
            lambda_over_mu: 0.0,
            beta: 0.0,
            lambda_beta_off: 0.0,
        });
        let element_material: Vec<u16> = model
            .element_material
            .iter()
            .map(|&m| if m == VOID { void } else { m })
            .collect();
        let [ex, ey, ez] = g.shape();
        let mut keys: HashMap<([u64; 3], u64), u32> = HashMap::new();
        let mut shapes = Vec::new();
        let mut element_shape = vec![0; g.element_count()];
        for k in 0..ez {
            for j in 0..ey {
                for i in 0..ex {
                    let size = [g.x.size(i), g.y.size(j), g.z.size(k)];
                    let e = g.element(i, j, k);
                    let ratio = constants[element_material[e] as usize].lambda_over_mu;
                    // Sizes equal to 1e-9 m share a shape (axes computed as start + L i / n
                    // differ in their last bits), and lambda / mu to 1e-9 (the same nu gives
                    // values a last bit apart).
                    let key = (
                        size.map(|s| (s * 1e9).round() as u64),
                        (ratio * 1e9).round() as u64,
                    );
                    element_shape[e] = *keys.entry(key).or_insert_with(|| {
                        shapes.push(BoxElement::new(size, ratio));
                        (shapes.len() - 1) as u32
                    });
                }
            }
        }
        let phases = slabs(g, |j, k| {
            // Rows of void elements only carry no force and are left out.
            let first = g.element(0, j, k);
            element_material[first..first + ex]
                .iter()
                .any(|&m| m != void)
        });
        let parity: Vec<_> = shapes.iter().map(ParityElement::new).collect();
        let kernel = Self {
            grid: g.clone(),
            parity32: parity.iter().map(ParityElement32::from).collect(),
            parity,
            shapes,
            element_shape,
            constants,
            element_material,
            phases,
            avx2: avx2_available(),
        };
        kernel.check_slabs();
        kernel
    }

    /// Asserts that no node belongs to two slabs of one phase (the soundness of the unsafe
    /// scatter), one pass over the slabs' nodes per phase, and that the slabs complete every
    /// node plane once.
    fn check_slabs(&self) {
        let g = &self.grid;
        let line = g.x.nodes().len();
        let last = g.shape()[2];
        let mut updates = vec![0; last + 1];
        for (phase, slabs) in self.phases.iter().enumerate() {
            let mut owner = vec![usize::MAX; g.node_count()];
            for (s, slab) in slabs.iter().enumerate() {
                for p in completed_planes(&slab.planes, phase, last) {
                    updates[p] += 1;
                }
                for &(j, k) in &slab.rows {
                    for (dj, dk) in [(0, 0), (1, 0), (0, 1), (1, 1)] {
                        let first = g.node(0, j + dj, k + dk);
                        for n in &mut owner[first..first + line] {
                            assert!(
                                *n == usize::MAX || *n == s,
                                "two slabs of one phase share a node: the scatter would race"
                            );
                            *n = s;
                        }
                    }
                }
            }
        }
        assert!(
            updates.iter().all(|&n| n == 1),
            "every node plane is completed once: {updates:?}"
        );
    }

    /// The distinct element shapes.
    pub fn shapes(&self) -> &[BoxElement] {
        &self.shapes
    }

    /// The shape index of element `e`.
    pub fn shape_of(&self, e: usize) -> usize {
        self.element_shape[e] as usize
    }

    /// The material index of element `e` into the model's materials, None for the void.
    pub fn material_of(&self, e: usize) -> Option<usize> {
        let m = self.element_material[e] as usize;
        (m + 1 < self.constants.len()).then_some(m)
    }

    /// The kernel constants of material `m`.
    pub fn constants(&self, m: usize) -> &KernelConstants {
        &self.constants[m]
    }

    /// The diagonal of K (N/m), 3 per node.
    pub fn stiffness_diagonal(&self) -> Vec<f64> {
        let g = &self.grid;
        let [ex, ey, ez] = g.shape();
        let mut d = vec![0.0; 3 * g.node_count()];
        for k in 0..ez {
            for j in 0..ey {
                for i in 0..ex {
                    let e = g.element(i, j, k);
                    let shape = &self.shapes[self.element_shape[e] as usize];
                    let mu = self.constants[self.element_material[e] as usize].mu;
                    for (a, n) in g.element_nodes(i, j, k).into_iter().enumerate() {
                        for c in 0..3 {
                            d[3 * n + c] += mu * shape.k[3 * a + c][3 * a + c];
                        }
                    }
                }
            }
        }
        d
    }

    /// Adds K (u + beta v) into `out` (beta per element's material; `v` None for beta = 0).
    pub fn add_forces(&self, u: &[f64], v: Option<&[f64]>, out: &mut [f64]) {
        let dofs = 3 * self.grid.node_count();
        assert_eq!(out.len(), dofs, "force vector length");
        assert_eq!(u.len(), dofs, "displacement vector length");
        let v = v.map_or(std::ptr::null(), |v| {
            assert_eq!(v.len(), dofs, "velocity vector length");
            v.as_ptr()
        });
        let fields = Fields::new(u.as_ptr(), v, out.as_mut_ptr());
        // SAFETY: the lengths were checked; the borrows keep the vectors alive and unaliased.
        unsafe { self.sweep(fields, 1.0, |_| {}) };
    }

    /// Adds `sign` K (u + beta v) into the force vector of `fields`, slab by slab, and calls
    /// `completed(nodes)` after each slab with the node planes (k) whose forces that slab
    /// completed: every node plane once, after every element touching it, while the slabs of
    /// the phase that do not touch it may still be running (the caller may update those
    /// nodes there, while they are in cache).
    ///
    /// # Safety
    /// The pointers of `fields` hold 3 numbers per node of the grid (v may be null) and stay
    /// valid; nothing else reads or writes them during the call except `completed` on the
    /// nodes it is given.
    pub unsafe fn sweep(&self, fields: Fields, sign: f64, completed: impl Fn(Range<usize>) + Sync) {
        self.sweep_rows(
            |j, k| {
                #[cfg(target_arch = "x86_64")]
                if self.avx2 {
                    // SAFETY: `avx2` is set only where AVX2 and FMA were detected; the
                    // caller's guarantees.
                    unsafe { self.row_forces_avx2(j, k, fields, sign) };
                    return;
                }
                // SAFETY: the caller's guarantees.
                unsafe { self.row_forces(j, k, fields, sign) };
            },
            completed,
        );
    }

    /// [`Self::sweep`] in single precision: the fields are f32 in the layout of
    /// [`single_index`], the element arithmetic f32 (eight elements per register with AVX2;
    /// the portable path in f64 on the f32 values).
    ///
    /// # Safety
    /// As [`Self::sweep`].
    pub unsafe fn sweep_single(
        &self,
        fields: Fields<f32>,
        sign: f32,
        completed: impl Fn(Range<usize>) + Sync,
    ) {
        self.sweep_rows(
            |j, k| {
                #[cfg(target_arch = "x86_64")]
                if self.avx2 {
                    // SAFETY: as in `sweep`.
                    unsafe { self.row_forces_avx2_single(j, k, fields, sign) };
                    return;
                }
                // SAFETY: the caller's guarantees.
                unsafe { self.row_forces_single(j, k, fields, sign.into()) };
            },
            completed,
        );
    }

    /// The two phases of slabs: `row(j, k)` for each row of a slab in memory order, then
    /// `completed` with the node planes the slab completed (see [`Self::sweep`]). A slab of
    /// the second phase starts as soon as the two of the first beside it are done (it shares
    /// nodes with no other), not after the whole first phase: no thread waits at the phase
    /// boundary while another finishes the first phase's last slab.
    fn sweep_rows(
        &self,
        row: impl Fn(usize, usize) + Sync,
        completed: impl Fn(Range<usize>) + Sync,
    ) {
        let last = self.grid.shape()[2];
        let [first, second] = &self.phases;
        let run = |slab: &Slab, phase: usize| {
            for &(j, k) in &slab.rows {
                row(j, k);
            }
            completed(completed_planes(&slab.planes, phase, last));
        };
        // Second-phase slab s lies between first-phase slabs s and s + 1 (`slabs`): how many
        // of them are still running.
        let waiting: Vec<AtomicUsize> = (0..second.len())
            .map(|s| AtomicUsize::new(1 + usize::from(s + 1 < first.len())))
            .collect();
        let (run, waiting) = (&run, &waiting);
        rayon::scope(|scope| {
            for (s, slab) in first.iter().enumerate() {
                scope.spawn(move |scope| {
                    run(slab, 0);
                    for t in [s.checked_sub(1), Some(s)].into_iter().flatten() {
                        // The last of a slab's two neighbours to finish starts it (AcqRel:
                        // it sees both neighbours' writes).
                        if t < second.len() && waiting[t].fetch_sub(1, Ordering::AcqRel) == 1 {
                            scope.spawn(move |_| run(&second[t], 1));
                        }
                    }
                });
            }
        });
    }

    /// Adds `sign` times the forces of the elements of row (j, k) into the force vector,
    /// one element at a time (the portable path).
    ///
    /// # Safety
    /// As [`Self::sweep`]; no other thread touches the nodes of the row.
    unsafe fn row_forces(&self, j: usize, k: usize, fields: Fields, sign: f64) {
        let row = self.row(j, k);
        for i in 0..self.grid.shape()[0] {
            // SAFETY: the caller's.
            unsafe { self.element_forces(&row, i, fields, sign) };
        }
    }

    /// Where row (j, k) starts: its first element, and the first node of each of its four
    /// node lines along x (line L = dy + 2 dz holds the element's nodes 2 L and 2 L + 1).
    fn row(&self, j: usize, k: usize) -> Row {
        let g = &self.grid;
        let (nx, ny) = (g.x.nodes().len(), g.y.nodes().len());
        let first = g.node(0, j, k);
        Row {
            element: g.element(0, j, k),
            lines: std::array::from_fn(|l| first + nx * (l & 1) + nx * ny * (l >> 1)),
        }
    }

    /// Where the components of row (j, k)'s four node lines start in the single-precision
    /// fields ([`single_index`]): `[line][component]`.
    fn single_lines(&self, row: &Row, k: usize) -> [[usize; 3]; 4] {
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
    unsafe fn element_forces(&self, row: &Row, i: usize, fields: Fields, sign: f64) {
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
    unsafe fn row_forces_single(&self, j: usize, k: usize, fields: Fields<f32>, sign: f64) {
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
    unsafe fn element_forces_single(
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
    fn element_force(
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

/// The node planes whose forces slab `planes` of `phase` completes, of a grid of `last`
/// element planes: the first phase's slabs their inner planes (and the grid's first and last
/// plane), the second phase's, which see their neighbours done, all theirs.
fn completed_planes(planes: &Range<usize>, phase: usize, last: usize) -> Range<usize> {
    if phase == 1 {
        planes.start..planes.end + 1
    } else {
        let start = if planes.start == 0 {
            0
        } else {
            planes.start + 1
        };
        let end = if planes.end == last {
            last + 1
        } else {
            planes.end
        };
        start..end.max(start)
    }
}

/// The element rows that `keep` keeps, in slabs of whole element planes for the two phases
/// (slabs 0, 2, ... in the first; every slab at least one plane, so two slabs of one phase are
/// never adjacent): about four slabs per thread and phase, cut where the rows' work (their
/// count) is about equal.
fn slabs(g: &Grid, keep: impl Fn(usize, usize) -> bool) -> [Vec<Slab>; 2] {
    let [_, ey, ez] = g.shape();
    let planes: Vec<Vec<(usize, usize)>> = (0..ez)
        .map(|k| (0..ey).filter(|&j| keep(j, k)).map(|j| (j, k)).collect())
        .collect();
    let total: usize = planes.iter().map(Vec::len).sum();
    let count = (8 * rayon::current_num_threads()).min(ez);
    let mut phases = [Vec::new(), Vec::new()];
    let (mut rows, mut start, mut done) = (Vec::new(), 0, 0);
    for (k, plane) in planes.into_iter().enumerate() {
        done += plane.len();
        rows.extend(plane);
        let closed = phases[0].len() + phases[1].len();
        if k + 1 == ez || done * count >= (closed + 1) * total {
            phases[closed % 2].push(Slab {
                planes: start..k + 1,
                rows: std::mem::take(&mut rows),
            });
            start = k + 1;
        }
    }
    phases
}

#[cfg(test)]
mod tests;
