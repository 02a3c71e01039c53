//! The element arithmetic that the two vector row kernels share, written once over a lane
//! type: four f64 lanes (`__m256d`, the double-precision kernel `avx2`) or eight f32 lanes
//! (`__m256`, `avx2_single`), one element per lane. The Walsh-Hadamard transforms over the
//! 8 nodes, the 8 parity blocks of 3 x 3 and the volumetric damping taken out
//! (`ParityElement`); the kernels keep their own gather and scatter.

use super::super::parity::coupled;
use super::KernelConstants;
use std::arch::x86_64::{
    __m256, __m256d, _mm256_add_pd, _mm256_add_ps, _mm256_fmadd_pd, _mm256_fmadd_ps,
    _mm256_fnmadd_pd, _mm256_fnmadd_ps, _mm256_loadu_pd, _mm256_loadu_ps, _mm256_mul_pd,
    _mm256_mul_ps, _mm256_set1_pd, _mm256_set1_ps, _mm256_setzero_pd, _mm256_setzero_ps,
    _mm256_sub_pd, _mm256_sub_ps,
};

/// Lane-wise arithmetic of one AVX register. Every method is an AVX2/FMA instruction: call
/// them only where AVX2 and FMA were detected (they are always inlined into the row
/// kernels, whose target features they take).
pub(super) trait Lanes: Copy {
    /// The number type of one lane.
    type Scalar: Copy;
    /// All lanes zero.
    unsafe fn zero() -> Self;
    /// Lanes per register.
    const LANES: usize;
    /// All lanes `x`.
    unsafe fn splat(x: Self::Scalar) -> Self;
    /// The first [`Self::LANES`] numbers of `x`.
    unsafe fn load(x: &[Self::Scalar; 8]) -> Self;
    /// `x` rounded to the lane type.
    fn scalar(x: f64) -> Self::Scalar;
    unsafe fn add(self, b: Self) -> Self;
    unsafe fn sub(self, b: Self) -> Self;
    unsafe fn mul(self, b: Self) -> Self;
    /// self b + c, fused.
    unsafe fn mul_add(self, b: Self, c: Self) -> Self;
    /// c - self b, fused.
    unsafe fn neg_mul_add(self, b: Self, c: Self) -> Self;
}

/// Implements [`Lanes`] for a register type with its intrinsics.
macro_rules! lanes {
    ($t:ty, $s:ty, $n:literal, $zero:ident, $splat:ident, $load:ident, $add:ident, $sub:ident, $mul:ident, $fma:ident, $fnma:ident) => {
        impl Lanes for $t {
            type Scalar = $s;
            const LANES: usize = $n;
            #[inline(always)]
            unsafe fn load(x: &[$s; 8]) -> Self {
                // SAFETY: the array holds at least the register's lanes.
                unsafe { $load(x.as_ptr()) }
            }
            #[inline(always)]
            fn scalar(x: f64) -> $s {
                x as $s
            }
            #[inline(always)]
            unsafe fn zero() -> Self {
                $zero()
            }
            #[inline(always)]
            unsafe fn splat(x: $s) -> Self {
                $splat(x)
            }
            #[inline(always)]
            unsafe fn add(self, b: Self) -> Self {
                $add(self, b)
            }
            #[inline(always)]
            unsafe fn sub(self, b: Self) -> Self {
                $sub(self, b)
            }
            #[inline(always)]
            unsafe fn mul(self, b: Self) -> Self {
                $mul(self, b)
            }
            #[inline(always)]
            unsafe fn mul_add(self, b: Self, c: Self) -> Self {
                $fma(self, b, c)
            }
            #[inline(always)]
            unsafe fn neg_mul_add(self, b: Self, c: Self) -> Self {
                $fnma(self, b, c)
            }
        }
    };
}

lanes!(
    __m256d,
    f64,
    4,
    _mm256_setzero_pd,
    _mm256_set1_pd,
    _mm256_loadu_pd,
    _mm256_add_pd,
    _mm256_sub_pd,
    _mm256_mul_pd,
    _mm256_fmadd_pd,
    _mm256_fnmadd_pd
);
lanes!(
    __m256,
    f32,
    8,
    _mm256_setzero_ps,
    _mm256_set1_ps,
    _mm256_loadu_ps,
    _mm256_add_ps,
    _mm256_sub_ps,
    _mm256_mul_ps,
    _mm256_fmadd_ps,
    _mm256_fnmadd_ps
);

/// The 8 parity blocks of 3 x 3 of one shape (`ParityElement::k`).
type Blocks<S> = [[[S; 3]; 3]; 8];

/// What a block of elements (one per lane) takes from its materials' kernel constants.
pub(super) struct BlockConstants<V> {
    /// sign mu, beta and sign lambda_beta_off, lane-wise.
    pub mu: V,
    pub beta: V,
    pub off: V,
    /// Whether any lane has lambda_beta_off (the volumetric damping taken out).
    pub damped: bool,
}

/// The [`BlockConstants`] of the elements of materials `materials` (the first
/// [`Lanes::LANES`] of them; the lanes before `from` get the void's, the last of
/// `constants`) times `sign`. A block of one material, the common case, broadcasts its
/// constants.
///
/// # Safety
/// AVX2 and FMA must be available.
#[inline(always)]
pub(super) unsafe fn block_constants<V: Lanes>(
    constants: &[KernelConstants],
    materials: &[u16],
    from: usize,
    sign: V::Scalar,
) -> BlockConstants<V> {
    let materials = &materials[..V::LANES];
    // SAFETY (the function): the caller's.
    unsafe {
        let sign = V::splat(sign);
        if from == 0 && materials.iter().all(|&m| m == materials[0]) {
            let c = &constants[materials[0] as usize];
            return BlockConstants {
                mu: sign.mul(V::splat(V::scalar(c.mu))),
                beta: V::splat(V::scalar(c.beta)),
                off: sign.mul(V::splat(V::scalar(c.lambda_beta_off))),
                damped: c.lambda_beta_off != 0.0,
            };
        }
        let void = constants.len() - 1;
        let lane = |l: usize| {
            &constants[if l < from {
                void
            } else {
                materials[l] as usize
            }]
        };
        let lanes = |f: fn(&KernelConstants) -> f64| {
            let mut values = [V::scalar(0.0); 8];
            for (l, x) in values.iter_mut().take(V::LANES).enumerate() {
                *x = V::scalar(f(lane(l)));
            }
            V::load(&values)
        };
        BlockConstants {
            mu: sign.mul(lanes(|c| c.mu)),
            beta: lanes(|c| c.beta),
            off: sign.mul(lanes(|c| c.lambda_beta_off)),
            damped: (0..V::LANES).any(|l| lane(l).lambda_beta_off != 0.0),
        }
    }
}

/// The forces of a block's elements (one per lane) at their 8 nodes from their gathered
/// w = u + beta v (overwritten): the Walsh transform, the parity blocks `k` times
/// `block.mu`, the volumetric damping (b, V) taken out where a lane is damped and the class-0
/// coefficients of v (`dilatation`) are given, and the transform back.
///
/// # Safety
/// AVX2 and FMA must be available.
#[inline(always)]
pub(super) unsafe fn element_forces<V: Lanes>(
    (k, b, volume): (&Blocks<V::Scalar>, [V::Scalar; 3], V::Scalar),
    block: &BlockConstants<V>,
    dilatation: Option<[V; 3]>,
    w: &mut [[V; 3]; 8],
) -> [[V; 3]; 8] {
    // SAFETY (the function): the caller's.
    unsafe {
        walsh(w);
        let mut f = parity_blocks(k, block.mu, w);
        if let Some(dilatation) = dilatation.filter(|_| block.damped) {
            take_out_volumetric_damping((b, volume), block.off, dilatation, &mut f);
        }
        walsh(&mut f);
        f
    }
}

/// The fast Walsh-Hadamard transform over the 8 nodes, lane-wise, in place.
///
/// # Safety
/// AVX2 and FMA must be available.
#[inline(always)]
unsafe fn walsh<V: Lanes>(x: &mut [[V; 3]; 8]) {
    unroll!(bit in [1, 2, 4] {
        unroll!(a in [0, 1, 2, 3, 4, 5, 6, 7] {
            if a & bit == 0 {
                unroll!(c in [0, 1, 2] {
                    let (p, q) = (x[a][c], x[a | bit][c]);
                    // SAFETY: the caller's.
                    unsafe {
                        x[a][c] = p.add(q);
                        x[a | bit][c] = p.sub(q);
                    }
                });
            }
        });
    });
}

/// The element forces in the parity basis from the transformed displacements `w`: class p
/// applies block `k[p]` to component r on mode p ^ (1 << r), times `mu` (lane-wise), skipping
/// the entries that vanish in every box ([`super::super::parity::coupled`]: 45 of the 72).
///
/// # Safety
/// AVX2 and FMA must be available.
#[inline(always)]
unsafe fn parity_blocks<V: Lanes>(k: &Blocks<V::Scalar>, mu: V, w: &[[V; 3]; 8]) -> [[V; 3]; 8] {
    // SAFETY (the function): the caller's.
    unsafe {
        let mut f = [[V::zero(); 3]; 8];
        unroll!(p in [0, 1, 2, 3, 4, 5, 6, 7] {
            let block = &k[p];
            // Component s on mode p ^ (1 << s), times mu (a translation, mode 0, is never
            // read).
            let mut x = [V::zero(); 3];
            unroll!(s in [0, 1, 2] {
                if p ^ (1 << s) != 0 {
                    x[s] = mu.mul(w[p ^ (1 << s)][s]);
                }
            });
            unroll!(r in [0, 1, 2] {
                // (Resolved at compile time: p, r and s are constants.)
                let mut y: Option<V> = None;
                unroll!(s in [0, 1, 2] {
                    if coupled(p, r, s) {
                        let c = V::splat(block[r][s]);
                        y = Some(match y {
                            None => c.mul(x[s]),
                            Some(y) => c.mul_add(x[s], y),
                        });
                    }
                });
                f[p ^ (1 << r)][r] = y.unwrap_or(V::zero());
            });
        });
        f
    }
}

/// Takes the volumetric damping out of the parity-basis forces `f` (`StiffnessDamping::Shear`):
/// f[1 << c][c] -= off V (b . dilatation) b[c], with `off` = sign lambda beta lane-wise and
/// `dilatation` the three class-0 coefficients of the velocities.
///
/// # Safety
/// AVX2 and FMA must be available.
#[inline(always)]
unsafe fn take_out_volumetric_damping<V: Lanes>(
    (b, volume): ([V::Scalar; 3], V::Scalar),
    off: V,
    dilatation: [V; 3],
    f: &mut [[V; 3]; 8],
) {
    // SAFETY (the function): the caller's.
    unsafe {
        let bv = V::splat(b[0]).mul(dilatation[0]);
        let bv = V::splat(b[1]).mul_add(dilatation[1], bv);
        let bv = V::splat(b[2]).mul_add(dilatation[2], bv);
        let s = off.mul(V::splat(volume)).mul(bv);
        unroll!(c in [0, 1, 2] {
            f[1 << c][c] = s.neg_mul_add(V::splat(b[c]), f[1 << c][c]);
        });
    }
}
