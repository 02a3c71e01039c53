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
//! vector kernels share, `portable` the path one element at a time (CPUs without AVX2 and
//! the rows' last elements), `slabs` the schedule of the two phases, and `layout` and
//! `interleave` where the fields' numbers lie (in memory and in AVX2 registers).

use std::collections::HashMap;
use std::ops::Range;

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
mod avx2_single;
#[cfg(target_arch = "x86_64")]
mod interleave;
#[cfg(target_arch = "x86_64")]
mod lanes;
mod layout;
mod portable;
mod slabs;

#[cfg(target_arch = "x86_64")]
pub(super) use interleave::{interleave_nodes, load_nodes};
pub(crate) use layout::{single_index, Fields};
use slabs::Slabs;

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
    /// The slabs of the sweep's two phases.
    slabs: Slabs,
    /// Whether the CPU has AVX2 and FMA (the vectorised element kernel).
    avx2: bool,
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
        let slabs = Slabs::new(g, |j, k| {
            // Rows of void elements only carry no force and are left out.
            let first = g.element(0, j, k);
            element_material[first..first + ex]
                .iter()
                .any(|&m| m != void)
        });
        let parity: Vec<_> = shapes.iter().map(ParityElement::new).collect();
        Self {
            grid: g.clone(),
            parity32: parity.iter().map(ParityElement32::from).collect(),
            parity,
            shapes,
            element_shape,
            constants,
            element_material,
            slabs,
            avx2: avx2_available(),
        }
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
        self.slabs.sweep(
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
        self.slabs.sweep(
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
}

#[cfg(test)]
mod tests;
