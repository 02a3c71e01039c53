//! The nodal update of the central-difference step (`explicit`): from the net force of a
//! node plane to its new velocities and displacements, with the centred damping's
//! coefficients, and in single precision the f32 copies the kernel reads next
//! (`Precision::Single`).

use std::ops::Range;

/// The centred-damping update of some DOFs: v+ = keep v- + gain f, u += dt v+, and the net
/// force f cleared for the next step.
#[inline]
pub(super) fn update_dofs(
    (u, v, f): (&mut [f64], &mut [f64], &mut [f64]),
    (keep, gain): (&[f64], &[f64]),
    dt: f64,
) {
    for ((((u, v), f), keep), gain) in u.iter_mut().zip(v).zip(f).zip(keep).zip(gain) {
        *v = keep * *v + gain * *f;
        *u += dt * *v;
        *f = 0.0;
    }
}

/// [`update_dofs`] of one node plane in single precision, v+ = v- - damp v- + gain f with
/// the coefficients in f32 (damp = 1 - keep): the net force is the kernel's (`copies.2`,
/// f32, in the layout of `kernel::single_index`: the plane's x components, then its y, then
/// its z) plus the external one (`f`, f64, None for none); both are cleared and the new u
/// and v copied into `copies` ([`single_value`]). Four nodes at a time with AVX2, with the
/// same roundings as the scalar loop (no fused multiply-adds), so both give the same
/// numbers.
///
/// Only the plane's nodes `run` are updated (the others are left as they are).
pub(super) fn update_dofs_single(
    (u, v, f): (&mut [f64], &mut [f64], Option<&mut [f64]>),
    (us, vs, fs): (&mut [f32], &mut [f32], &mut [f32]),
    (damp, gain): (&[f32], &[f32]),
    dt: f64,
    run: Range<usize>,
) {
    let nodes = u.len() / 3;
    assert!(
        [v.len(), damp.len(), gain.len()]
            .iter()
            .chain(&[us.len(), vs.len(), fs.len()])
            .chain(f.as_ref().map(|f| f.len()).as_slice())
            .all(|&n| n == 3 * nodes)
            && run.end <= nodes,
        "the fields of one node plane"
    );
    let dofs = 3 * run.start..3 * run.end;
    let (u, v) = (&mut u[dofs.clone()], &mut v[dofs.clone()]);
    let f = f.map(|f| &mut f[dofs.clone()]);
    let coefficients = (&damp[dofs.clone()], &gain[dofs]);
    let mut copies = Copies {
        u: run_of(us, nodes, &run),
        v: run_of(vs, nodes, &run),
        f: run_of(fs, nodes, &run),
    };
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx2") {
        // SAFETY: AVX2 was detected; the lengths were checked.
        let mut f = f;
        let done = unsafe { avx2::update((u, v, &mut f), &mut copies, coefficients, dt) };
        update_nodes((u, v, f), &mut copies, coefficients, dt, done);
        return;
    }
    update_nodes((u, v, f), &mut copies, coefficients, dt, 0);
}

/// The x, y and z parts of a node plane's single-precision copies.
struct Copies<'a> {
    u: [&'a mut [f32]; 3],
    v: [&'a mut [f32]; 3],
    f: [&'a mut [f32]; 3],
}

/// The scalar update (see [`update_dofs_single`]) of the plane's nodes from `from` on.
fn update_nodes(
    (u, v, mut f): (&mut [f64], &mut [f64], Option<&mut [f64]>),
    copies: &mut Copies,
    (damp, gain): (&[f32], &[f32]),
    dt: f64,
    from: usize,
) {
    let nodes = u.len() / 3;
    for q in from..nodes {
        for c in 0..3 {
            let d = 3 * q + c;
            let kernel = f64::from(copies.f[c][q]);
            let force = match &mut f {
                Some(f) => std::mem::take(&mut f[d]) + kernel,
                None => kernel,
            };
            v[d] = v[d] - f64::from(damp[d]) * v[d] + f64::from(gain[d]) * force;
            u[d] += dt * v[d];
            copies.f[c][q] = 0.0;
            copies.u[c][q] = single_value(u[d]);
            copies.v[c][q] = single_value(v[d]);
        }
    }
}

/// Adds the kernel's forces of a node plane (`fs`, f32 in the layout of
/// `kernel::single_index`) into its net forces `f` (f64, x y z per node) and clears them.
pub(super) fn add_single_forces(f: &mut [f64], fs: &mut [f32]) {
    let nodes = f.len() / 3;
    for (c, fs) in components(fs, nodes).into_iter().enumerate() {
        for (q, g) in fs.iter_mut().enumerate() {
            f[3 * q + c] += f64::from(*g);
            *g = 0.0;
        }
    }
}

/// `x` rounded to f32, and zero below 1e-30 in magnitude: the field ahead of a wave front
/// decays to numbers that f32 holds only as subnormals, on which the processor's arithmetic
/// is many times slower; 1e-30 (of metres or metres per second) is far below the rounding
/// of any field that matters (1e-7 of it), and the kernel's sums and differences of such
/// numbers stay normal. NaN stays NaN.
#[inline(always)]
pub(super) fn single_value(x: f64) -> f32 {
    let y = x as f32;
    if y.abs() < 1e-30 {
        0.0
    } else {
        y
    }
}

/// The x, y and z parts of the nodes `run` of a node plane's single-precision copies.
fn run_of<'a>(x: &'a mut [f32], nodes: usize, run: &Range<usize>) -> [&'a mut [f32]; 3] {
    components(x, nodes).map(|c| &mut c[run.clone()])
}

/// The x, y and z parts of a node plane's single-precision copies (`nodes` each).
fn components(x: &mut [f32], nodes: usize) -> [&mut [f32]; 3] {
    let (x, rest) = x.split_at_mut(nodes);
    let (y, z) = rest.split_at_mut(nodes);
    [x, y, z]
}

#[cfg(target_arch = "x86_64")]
mod avx2 {
    use std::arch::x86_64::{
        __m128, __m256d, _mm256_add_pd, _mm256_cvtpd_ps, _mm256_cvtps_pd, _mm256_loadu_pd,
        _mm256_mul_pd, _mm256_set1_pd, _mm256_setzero_pd, _mm256_storeu_pd, _mm256_sub_pd,
        _mm_andnot_ps, _mm_cmp_ps, _mm_loadu_ps, _mm_set1_ps, _mm_setzero_ps, _mm_storeu_ps,
        _CMP_LT_OQ,
    };

    use super::Copies;
    use crate::methods::fem::kernel::{interleave_nodes, load_nodes};

    /// `single_value` of four numbers.
    ///
    /// # Safety
    /// AVX must be available (always inlined into `update`).
    #[inline(always)]
    unsafe fn single_values(x: __m256d) -> __m128 {
        let y = _mm256_cvtpd_ps(x);
        let small =
            _mm_cmp_ps::<_CMP_LT_OQ>(_mm_andnot_ps(_mm_set1_ps(-0.0), y), _mm_set1_ps(1e-30));
        _mm_andnot_ps(small, y)
    }

    /// The update of the plane's first nodes, four at a time (see `update_dofs_single`):
    /// returns how many nodes it updated.
    ///
    /// # Safety
    /// AVX2 must be available; every field holds 3 numbers per node of the plane (the
    /// copies one per node and component).
    #[target_feature(enable = "avx2")]
    pub(super) unsafe fn update(
        (u, v, f): (&mut [f64], &mut [f64], &mut Option<&mut [f64]>),
        copies: &mut Copies,
        (damp, gain): (&[f32], &[f32]),
        dt: f64,
    ) -> usize {
        let done = u.len() / 3 / 4 * 4;
        let dt = _mm256_set1_pd(dt);
        for q in (0..done).step_by(4) {
            let d = 3 * q;
            // SAFETY (the block): nodes q..q + 4 of the plane, DOFs 3 q..3 q + 12, and
            // AVX2 (this function's features).
            unsafe {
                // The kernel's forces of the four nodes, x y z per node.
                let forces = interleave_nodes([
                    _mm256_cvtps_pd(_mm_loadu_ps(copies.f[0].as_ptr().add(q))),
                    _mm256_cvtps_pd(_mm_loadu_ps(copies.f[1].as_ptr().add(q))),
                    _mm256_cvtps_pd(_mm_loadu_ps(copies.f[2].as_ptr().add(q))),
                ]);
                for (p, kernel) in forces.into_iter().enumerate() {
                    let at = d + 4 * p;
                    let force = match f {
                        Some(f) => {
                            let external = _mm256_loadu_pd(f.as_ptr().add(at));
                            _mm256_storeu_pd(f.as_mut_ptr().add(at), _mm256_setzero_pd());
                            _mm256_add_pd(external, kernel)
                        }
                        None => kernel,
                    };
                    let v0 = _mm256_loadu_pd(v.as_ptr().add(at));
                    let damp = _mm256_cvtps_pd(_mm_loadu_ps(damp.as_ptr().add(at)));
                    let gain = _mm256_cvtps_pd(_mm_loadu_ps(gain.as_ptr().add(at)));
                    let velocity = _mm256_add_pd(
                        _mm256_sub_pd(v0, _mm256_mul_pd(damp, v0)),
                        _mm256_mul_pd(gain, force),
                    );
                    let displacement = _mm256_add_pd(
                        _mm256_loadu_pd(u.as_ptr().add(at)),
                        _mm256_mul_pd(dt, velocity),
                    );
                    _mm256_storeu_pd(v.as_mut_ptr().add(at), velocity);
                    _mm256_storeu_pd(u.as_mut_ptr().add(at), displacement);
                }
                let (un, vn) = (load_nodes(u.as_ptr().add(d)), load_nodes(v.as_ptr().add(d)));
                for c in 0..3 {
                    _mm_storeu_ps(copies.u[c].as_mut_ptr().add(q), single_values(un[c]));
                    _mm_storeu_ps(copies.v[c].as_mut_ptr().add(q), single_values(vn[c]));
                    _mm_storeu_ps(copies.f[c].as_mut_ptr().add(q), _mm_setzero_ps());
                }
            }
        }
        done
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The single-precision update, with AVX2 where there is one, equals the scalar loop bit
    /// for bit on a plane of 11 nodes (two four-node blocks and three left), with and
    /// without external forces, including a value below the flush threshold, a negative
    /// zero and a NaN.
    #[test]
    fn the_vector_update_equals_the_scalar_one() {
        let nodes = 11;
        let dofs = 3 * nodes;
        let field = |seed: usize, scale: f64| -> Vec<f64> {
            (0..dofs)
                .map(|i| scale * (((i * 7919 + seed * 104729) % 1009) as f64 / 1009.0 - 0.5))
                .collect()
        };
        let single = |x: Vec<f64>| -> Vec<f32> { x.iter().map(|&x| x as f32).collect() };
        let (mut u, mut v, f) = (field(1, 1e-3), field(2, 1e-2), field(3, 1e3));
        // DOF 4 (node 1, y) stays at 1e-35 m: its copy is flushed to zero.
        let (damp, mut gain) = (single(field(4, 1e-3)), single(field(5, 1e-6)));
        (u[4], v[4], gain[4]) = (1e-35, 0.0, 0.0);
        v[5] = -0.0;
        let mut fs = single(field(6, 1e4));
        fs[2 * nodes + 2] = f32::NAN;
        let (us, vs) = (vec![0.0_f32; dofs], vec![0.0_f32; dofs]);
        let run = |vector: bool, loaded: bool| {
            let (mut u, mut v, mut f) = (u.clone(), v.clone(), f.clone());
            let (mut us, mut vs, mut fs) = (us.clone(), vs.clone(), fs.clone());
            let mut c = Copies {
                u: components(&mut us, nodes),
                v: components(&mut vs, nodes),
                f: components(&mut fs, nodes),
            };
            let mut external = loaded.then_some(f.as_mut_slice());
            let mut done = 0;
            #[cfg(target_arch = "x86_64")]
            if vector && std::arch::is_x86_feature_detected!("avx2") {
                // SAFETY: AVX2 was detected; every field holds the plane's 3 x 11 numbers.
                done = unsafe {
                    avx2::update(
                        (&mut u, &mut v, &mut external),
                        &mut c,
                        (&damp, &gain),
                        1e-4,
                    )
                };
                assert_eq!(done, 8);
            }
            update_nodes(
                (&mut u, &mut v, external),
                &mut c,
                (&damp, &gain),
                1e-4,
                done,
            );
            let bits = |x: &[f64]| x.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
            let bits32 = |x: &[f32]| x.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
            (
                bits(&u),
                bits(&v),
                bits(&f),
                bits32(&us),
                bits32(&vs),
                bits32(&fs),
            )
        };
        for loaded in [true, false] {
            let (scalar, vector) = (run(false, loaded), run(true, loaded));
            assert_eq!(scalar, vector, "with external forces: {loaded}");
            // The flush, the NaN (DOF 8: node 2, z) and the cleared forces.
            let (u, _, f, us, _, fs) = scalar;
            assert_eq!(f64::from_bits(u[4]), 1e-35);
            assert_eq!(us[nodes + 1], 0, "the copy of 1e-35 m");
            assert!(
                f32::from_bits(us[2 * nodes + 2]).is_nan(),
                "the NaN of DOF 8"
            );
            assert!(fs.iter().all(|&b| b == 0));
            assert_eq!(
                f.iter().all(|&b| b == 0),
                loaded,
                "the external forces read"
            );
        }
    }
}
