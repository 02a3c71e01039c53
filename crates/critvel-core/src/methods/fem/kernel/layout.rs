//! The data layout the element kernel reads and writes: the raw views of a sweep's fields
//! ([`Fields`]), where a row's node lines start ([`Row`]), and where a DOF lies in the
//! single-precision fields ([`single_index`]).

/// The first element of a row and the first node of each of its four node lines.
pub(super) struct Row {
    pub(super) element: usize,
    pub(super) lines: [usize; 4],
}

/// Raw views of what a sweep reads (u, and v or null for beta = 0) and the force vector it
/// adds into, 3 numbers per node each (f64: x, y, z per node; f32: [`single_index`]): the
/// slabs of a phase read and write disjoint nodes (checked in `ElementKernel::new`), and a
/// slab's completed nodes may be updated by the caller while other slabs are still swept, so
/// no references into these vectors are held.
pub(crate) struct Fields<T = f64> {
    pub(super) u: *const T,
    pub(super) v: *const T,
    pub(super) out: *mut T,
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
