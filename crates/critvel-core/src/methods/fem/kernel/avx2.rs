//! The row kernel on AVX2 and FMA: four neighbouring elements of a row at once, one per lane
//! of a 4-wide register, in the parity basis (`ParityElement`).
//!
//! The elements of a row along x usually share their shape, so the 72 block coefficients are
//! broadcast and the two Walsh transforms, the blocks and the damping are plain lane-wise
//! arithmetic. The nodes of a row's four node lines are contiguous (x, y, z per node), so the
//! gather reads twelve numbers per line and window and de-interleaves them with six shuffles;
//! the forces of the two windows of a line (nodes i.. and i + 1..) are added in registers
//! (the second shifted by one lane, its last lane carried to the next four elements) and
//! interleaved back, so every node of a line is read and written once per four elements.
//! Four elements whose shapes differ, and the last elements of a row, take the portable path.

use std::arch::x86_64::{
    __m256d, _mm256_add_pd, _mm256_blend_pd, _mm256_fmadd_pd, _mm256_permute4x64_pd,
    _mm256_setzero_pd, _mm256_storeu_pd, _mm256_sub_pd,
};

use super::interleave::{add_nodes, load_nodes};
use super::lanes::{block_constants, element_forces, BlockConstants};
use super::layout::{Fields, Row};
use super::ElementKernel;

impl ElementKernel {
    /// [`ElementKernel::row_forces`] four elements at a time (see the module docs): adds
    /// `sign` K (u + beta v) of row (j, k) into `out`.
    ///
    /// # Safety
    /// The CPU must support AVX2 and FMA; `u`, `v` and `out` hold 3 numbers per node of the
    /// grid, and no other thread writes the nodes of row (j, k) (the slabs).
    #[target_feature(enable = "avx2,fma")]
    pub(super) unsafe fn row_forces_avx2(&self, j: usize, k: usize, fields: Fields, sign: f64) {
        let row = self.row(j, k);
        let ex = self.grid.shape()[0];
        // The forces of each line's second window shifted by one lane; lane 0 belongs to the
        // first node of the next four elements.
        let mut carry = [[_mm256_setzero_pd(); 3]; 4];
        let flush = |carry: &mut [[__m256d; 3]; 4], i: usize| {
            for (line, forces) in row.lines.iter().zip(carry.iter_mut()) {
                for (c, f) in forces.iter_mut().enumerate() {
                    let mut lanes = [0.0; 4];
                    // SAFETY: four numbers into a local array.
                    unsafe { _mm256_storeu_pd(lanes.as_mut_ptr(), *f) };
                    // SAFETY: node line + i of this row (i <= ex: a node of the line).
                    unsafe { *fields.out.add(3 * (line + i) + c) += lanes[0] };
                    *f = _mm256_setzero_pd();
                }
            }
        };
        let mut i = 0;
        while i + 4 <= ex {
            let e = row.element + i;
            let shape = self.element_shape[e];
            if self.element_shape[e + 1..e + 4].iter().any(|&s| s != shape) {
                flush(&mut carry, i);
                for l in i..i + 4 {
                    // SAFETY: the caller's.
                    unsafe { self.element_forces(&row, l, fields, sign) };
                }
            } else {
                // SAFETY: elements i..i + 4 of the row exist; the caller's guarantees.
                unsafe { self.four_elements(&row, i, 0, fields, sign, &mut carry) };
            }
            i += 4;
        }
        flush(&mut carry, i);
        if i == ex {
            return;
        }
        // The last one to three elements: the last four of the row with the lanes already
        // done switched off (zero forces), where the row has four of one shape.
        let start = ex.saturating_sub(4);
        let e = row.element + start;
        if ex >= 4
            && self.element_shape[e + 1..e + 4]
                .iter()
                .all(|&s| s == self.element_shape[e])
        {
            // SAFETY: elements start..ex of the row exist; the caller's guarantees.
            unsafe { self.four_elements(&row, start, i - start, fields, sign, &mut carry) };
            flush(&mut carry, ex);
        } else {
            for l in i..ex {
                // SAFETY: the caller's.
                unsafe { self.element_forces(&row, l, fields, sign) };
            }
        }
    }

    /// Elements `i`..`i + 4` of `row`, of one shape, from lane
    /// `from` on (the lanes before it carry no force): `sign` times their forces from the
    /// fields (u, v) added into the force vector except each line's last node's, which is
    /// left in `carry` (and the previous carry added).
    ///
    /// # Safety
    /// As [`Self::row_forces_avx2`]; i + 4 <= the row's element count.
    #[target_feature(enable = "avx2,fma")]
    unsafe fn four_elements(
        &self,
        row: &Row,
        i: usize,
        from: usize,
        fields: Fields,
        sign: f64,
        carry: &mut [[__m256d; 3]; 4],
    ) {
        let (e, lines) = (row.element + i, &row.lines);
        let shape = &self.parity[self.element_shape[e] as usize];
        // SAFETY: AVX2 and FMA (this function's features).
        let block: BlockConstants<_> =
            unsafe { block_constants(&self.constants, &self.element_material[e..], from, sign) };
        // The gather: w = u + beta v of the 8 nodes (a = dx + 2 L), and the three class-0
        // coefficients of v (the volumetric damping taken out).
        let mut w = [[_mm256_setzero_pd(); 3]; 8];
        let mut dilatation = [_mm256_setzero_pd(); 3];
        let with_velocity = !fields.v.is_null();
        unroll!(l in [0, 1, 2, 3] {
            unroll!(dx in [0, 1] {
                let a = dx + 2 * l;
                let d = 3 * (lines[l] + i + dx);
                // SAFETY: nodes line + i + dx .. + 4 are nodes of this line (i + 4 <= ex).
                let un = unsafe { load_nodes(fields.u.add(d)) };
                if with_velocity {
                    {
                        // SAFETY: v has the length of u.
                        let vn = unsafe { load_nodes(fields.v.add(d)) };
                        unroll!(c in [0, 1, 2] {
                            w[a][c] = _mm256_fmadd_pd(block.beta, vn[c], un[c]);
                            // Sign of node a on mode 1 << c: its bit c.
                            dilatation[c] = if (a >> c) & 1 == 0 {
                                _mm256_add_pd(dilatation[c], vn[c])
                            } else {
                                _mm256_sub_pd(dilatation[c], vn[c])
                            };
                        });
                    }
                } else {
                    w[a] = un;
                }
            });
        });
        // SAFETY: AVX2 and FMA (this function's features).
        let f = unsafe {
            element_forces(
                (&shape.k, shape.b, shape.volume),
                &block,
                with_velocity.then_some(dilatation),
                &mut w,
            )
        };
        // The scatter: per line, window 0 (nodes i..) plus window 1 (nodes i + 1..) shifted
        // by one lane, with the previous four elements' last lane.
        unroll!(l in [0, 1, 2, 3] {
            let mut sum = [_mm256_setzero_pd(); 3];
            unroll!(c in [0, 1, 2] {
                // Lanes 3, 0, 1, 2 of window 1.
                let shifted = _mm256_permute4x64_pd::<0b10_01_00_11>(f[2 * l + 1][c]);
                let previous = _mm256_blend_pd::<0b0001>(shifted, carry[l][c]);
                sum[c] = _mm256_add_pd(f[2 * l][c], previous);
                carry[l][c] = shifted;
            });
            // SAFETY: nodes line + i .. + 4 of this row; the slabs.
            unsafe { add_nodes(fields.out.add(3 * (lines[l] + i)), sum) };
        });
    }
}
