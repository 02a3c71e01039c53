//! The single-precision row kernel on AVX2 and FMA (`Precision::Single`): eight neighbouring
//! elements of a row at once, one per lane of an 8-wide f32 register, in the parity basis
//! (`ParityElement32`).
//!
//! It is the four-lane f64 kernel (`avx2`) with twice the lanes, on fields laid out by
//! [`super::single_index`]: a node line's x, y and z components are each contiguous, so the
//! gather is one unaligned load per component and window (nodes i.. and i + 1..) and needs
//! no de-interleaving, and the scatter adds each line's two windows in registers (the second
//! rotated by one lane, its last lane carried to the next eight elements) before one
//! load-add-store per component. Eight elements whose shapes differ, and the rows' last
//! elements where a row has fewer than eight of one shape, take the portable path.

use std::arch::x86_64::{
    __m256, _mm256_add_ps, _mm256_blend_ps, _mm256_cvtss_f32, _mm256_fmadd_ps, _mm256_loadu_ps,
    _mm256_permutevar8x32_ps, _mm256_setr_epi32, _mm256_setzero_ps, _mm256_storeu_ps,
    _mm256_sub_ps,
};

use super::lanes::{block_constants, element_forces, BlockConstants};
use super::layout::{Fields, Row};
use super::ElementKernel;

impl ElementKernel {
    /// [`ElementKernel::row_forces_single`] eight elements at a time (see the module docs):
    /// adds `sign` K (u + beta v) of row (j, k) into `out`.
    ///
    /// # Safety
    /// The CPU must support AVX2 and FMA; `u`, `v` and `out` hold 3 numbers per node of the
    /// grid in the layout of `single_index`, and no other thread writes the nodes of row
    /// (j, k) (the slabs).
    #[target_feature(enable = "avx2,fma")]
    pub(super) unsafe fn row_forces_avx2_single(
        &self,
        j: usize,
        k: usize,
        fields: Fields<f32>,
        sign: f32,
    ) {
        let row = self.row(j, k);
        let lines = self.single_lines(&row, k);
        let ex = self.grid.shape()[0];
        let same_shape = |e: usize| {
            self.element_shape[e + 1..e + 8]
                .iter()
                .all(|&s| s == self.element_shape[e])
        };
        // The forces of each line's second window rotated by one lane; lane 0 belongs to
        // the first node of the next eight elements.
        let mut carry = [[_mm256_setzero_ps(); 3]; 4];
        let flush = |carry: &mut [[__m256; 3]; 4], i: usize| {
            for (line, forces) in lines.iter().zip(carry.iter_mut()) {
                for (&start, f) in line.iter().zip(forces.iter_mut()) {
                    // SAFETY: node i (<= ex) of this line.
                    unsafe { *fields.out.add(start + i) += _mm256_cvtss_f32(*f) };
                    *f = _mm256_setzero_ps();
                }
            }
        };
        let mut i = 0;
        while i + 8 <= ex {
            if same_shape(row.element + i) {
                // SAFETY: elements i..i + 8 of the row exist; the caller's guarantees.
                unsafe { self.eight_elements(&row, &lines, i, 0, fields, sign, &mut carry) };
            } else {
                flush(&mut carry, i);
                for l in i..i + 8 {
                    // SAFETY: the caller's.
                    unsafe { self.element_forces_single(&row, &lines, l, fields, sign.into()) };
                }
            }
            i += 8;
        }
        flush(&mut carry, i);
        if i == ex {
            return;
        }
        // The last one to seven elements: the last eight of the row with the lanes already
        // done switched off (zero forces), where the row has eight of one shape.
        let start = ex.saturating_sub(8);
        if ex >= 8 && same_shape(row.element + start) {
            // SAFETY: elements start..ex of the row exist; the caller's guarantees.
            unsafe {
                self.eight_elements(&row, &lines, start, i - start, fields, sign, &mut carry)
            };
            flush(&mut carry, ex);
        } else {
            for l in i..ex {
                // SAFETY: the caller's.
                unsafe { self.element_forces_single(&row, &lines, l, fields, sign.into()) };
            }
        }
    }

    /// Elements `i`..`i + 8` of `row`, of one shape, from lane `from` on (the lanes before
    /// it carry no force): `sign` times their forces from the fields (u, v) added into the
    /// force vector except each line's last node's, which is left in `carry` (and the
    /// previous carry added). `lines` as `single_lines`.
    ///
    /// # Safety
    /// As [`Self::row_forces_avx2_single`]; i + 8 <= the row's element count.
    #[allow(clippy::too_many_arguments)]
    #[target_feature(enable = "avx2,fma")]
    unsafe fn eight_elements(
        &self,
        row: &Row,
        lines: &[[usize; 3]; 4],
        i: usize,
        from: usize,
        fields: Fields<f32>,
        sign: f32,
        carry: &mut [[__m256; 3]; 4],
    ) {
        let e = row.element + i;
        let shape = &self.parity32[self.element_shape[e] as usize];
        // SAFETY: AVX2 and FMA (this function's features).
        let block: BlockConstants<_> =
            unsafe { block_constants(&self.constants, &self.element_material[e..], from, sign) };
        // The gather: w = u + beta v of the 8 nodes (a = dx + 2 L), and the three class-0
        // coefficients of v (the volumetric damping taken out).
        let mut w = [[_mm256_setzero_ps(); 3]; 8];
        let mut dilatation = [_mm256_setzero_ps(); 3];
        let with_velocity = !fields.v.is_null();
        unroll!(l in [0, 1, 2, 3] {
            unroll!(dx in [0, 1] {
                let a = dx + 2 * l;
                unroll!(c in [0, 1, 2] {
                    let at = lines[l][c] + i + dx;
                    // SAFETY: nodes i + dx .. + 8 of this line (i + 8 <= ex).
                    let un = unsafe { _mm256_loadu_ps(fields.u.add(at)) };
                    w[a][c] = if with_velocity {
                        // SAFETY: v has the length and layout of u.
                        let vn = unsafe { _mm256_loadu_ps(fields.v.add(at)) };
                        // Sign of node a on mode 1 << c: its bit c.
                        dilatation[c] = if (a >> c) & 1 == 0 {
                            _mm256_add_ps(dilatation[c], vn)
                        } else {
                            _mm256_sub_ps(dilatation[c], vn)
                        };
                        _mm256_fmadd_ps(block.beta, vn, un)
                    } else {
                        un
                    };
                });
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
        // The scatter: per line, window 0 (nodes i..) plus window 1 (nodes i + 1..) rotated
        // by one lane, with the previous eight elements' last lane.
        let rotate = _mm256_setr_epi32(7, 0, 1, 2, 3, 4, 5, 6);
        unroll!(l in [0, 1, 2, 3] {
            unroll!(c in [0, 1, 2] {
                // Lanes 7, 0, 1, ..., 6 of window 1.
                let shifted = _mm256_permutevar8x32_ps(f[2 * l + 1][c], rotate);
                let previous = _mm256_blend_ps::<0b0000_0001>(shifted, carry[l][c]);
                carry[l][c] = shifted;
                // SAFETY: nodes i .. i + 8 of this line; the slabs.
                unsafe {
                    let at = fields.out.add(lines[l][c] + i);
                    let sum = _mm256_add_ps(f[2 * l][c], previous);
                    _mm256_storeu_ps(at, _mm256_add_ps(_mm256_loadu_ps(at), sum));
                }
            });
        });
    }
}
