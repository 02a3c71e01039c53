//! The f64 fields' layout in AVX2 registers: four consecutive nodes (x y z per node, 12
//! numbers) as their x, y and z components in three registers, and back.

use std::arch::x86_64::{
    __m256d, _mm256_add_pd, _mm256_blend_pd, _mm256_loadu_pd, _mm256_permute2f128_pd,
    _mm256_shuffle_pd, _mm256_storeu_pd,
};

/// The x, y and z components of four consecutive nodes, from the 12 numbers at `p`.
///
/// # Safety
/// `p..p + 12` must be readable; AVX2 must be available.
#[inline(always)]
pub(in crate::methods::fem) unsafe fn load_nodes(p: *const f64) -> [__m256d; 3] {
    // a = x0 y0 z0 x1, b = y1 z1 x2 y2, c = z2 x3 y3 z3.
    let (a, b, c) = unsafe {
        (
            _mm256_loadu_pd(p),
            _mm256_loadu_pd(p.add(4)),
            _mm256_loadu_pd(p.add(8)),
        )
    };
    let zx = _mm256_permute2f128_pd::<0x21>(a, c); // z0 x1 z2 x3
    let xy = _mm256_permute2f128_pd::<0x30>(a, b); // x0 y0 x2 y2
    let yz = _mm256_permute2f128_pd::<0x30>(b, c); // y1 z1 y3 z3
    [
        _mm256_blend_pd::<0b1010>(xy, zx),
        _mm256_shuffle_pd::<0b0101>(xy, yz),
        _mm256_blend_pd::<0b1010>(zx, yz),
    ]
}

/// The 12 numbers (x y z per node) of the x, y and z components `f` of four consecutive
/// nodes, as three registers in memory order (the inverse of [`load_nodes`]).
///
/// # Safety
/// AVX2 must be available.
#[inline(always)]
pub(in crate::methods::fem) unsafe fn interleave_nodes(f: [__m256d; 3]) -> [__m256d; 3] {
    let [x, y, z] = f;
    let xy = _mm256_shuffle_pd::<0b0000>(x, y); // x0 y0 x2 y2
    let zx = _mm256_shuffle_pd::<0b1010>(z, x); // z0 x1 z2 x3
    let yz = _mm256_shuffle_pd::<0b1111>(y, z); // y1 z1 y3 z3
    [
        _mm256_permute2f128_pd::<0x20>(xy, zx),
        _mm256_permute2f128_pd::<0x30>(yz, xy),
        _mm256_permute2f128_pd::<0x31>(zx, yz),
    ]
}

/// Adds the x, y and z components `f` of four consecutive nodes into the 12 numbers at `p`.
///
/// # Safety
/// `p..p + 12` must be writable and not written by another thread; AVX2 must be available.
#[inline(always)]
pub(super) unsafe fn add_nodes(p: *mut f64, f: [__m256d; 3]) {
    // SAFETY: the caller's.
    let parts = unsafe { interleave_nodes(f) };
    for (q, part) in parts.into_iter().enumerate() {
        unsafe {
            let at = p.add(4 * q);
            _mm256_storeu_pd(at, _mm256_add_pd(_mm256_loadu_pd(at), part));
        }
    }
}
