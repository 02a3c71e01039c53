//! The thin-layer solution below the surface: the displacement and its depth derivative at
//! any depth under a unit vertical surface point load, for the ground field and the strains
//! of the semi-analytical method (thesis eq. 5.1, the Green's function u^G at depth).
//!
//! The upward block-Thomas sweep of [`ThinLayerSoil::surface_displacement`] leaves, for every
//! sublayer, the stiffness S of everything below its bottom node; with it the bottom node
//! follows from the top one, u_bottom = -(K_bb + S)^-1 K_bt u_top, so one downward pass from
//! the surface solution gives every node. Inside a sublayer the condensed middle node is
//! recovered from its own equation, u_m = -K_mm^-1 (K_mt u_t + K_mb u_b), and the quadratic
//! shape functions give the displacement and its derivative at the requested depth.
//!
//! The stack is the soil's layers only, the same whatever depths are asked (issue 29: a
//! point's answer must not depend on the other points). Below it lies the half-space (or the
//! material that closes a stack truncated where the wave has decayed by e^-25), whose field
//! is exactly the sum of its two decaying modes, w_P = (k, nu_p) e^{-nu_p z} and
//! w_S = (nu_s, k) e^{-nu_s z} in (v_r, u_z) with z measured from its top: the modes from
//! which its dynamic stiffness is built, so their amplitudes follow from the displacement of
//! the stack's bottom node ([`half_space_below`]). A soil that is only a half-space thus gives
//! its exact Green's function at every depth; below a rigid base the ground is still.

use num_complex::Complex64 as C64;

use super::{condense, inv2, mul, sub, sublayer_matrix, transpose, Base, ThinLayerSoil, M2, ZERO};
use crate::analytical::{damped_lame, principal_decaying};
use crate::physics::soil::Material;

/// The displacement at one depth under a unit vertical surface point load (downward), in the
/// wavenumber-frequency domain, for a wave e^{i (omega t - k r)} along the horizontal
/// direction r of the wave vector: the horizontal displacement along r is u_r = i v_r, the
/// vertical (downward positive) u_z. Units m / N x m^2 (per unit load, per wavenumber
/// area); the slopes are d/dz with z the depth (1 / N x m).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DepthResponse {
    /// v_r, with the horizontal displacement u_r = i v_r along the wave vector.
    pub radial: C64,
    /// u_z, downward positive.
    pub vertical: C64,
    /// d v_r / dz.
    pub radial_slope: C64,
    /// d u_z / dz.
    pub vertical_slope: C64,
}

impl DepthResponse {
    const ZERO: Self = Self {
        radial: ZERO,
        vertical: ZERO,
        radial_slope: ZERO,
        vertical_slope: ZERO,
    };
}

impl ThinLayerSoil {
    /// The response at each of `depths` (m, >= 0; any order) under a unit vertical surface
    /// point load, at radial wavenumber `k` (rad/m, > 0; or 0 with omega != 0) and angular
    /// frequency `omega` (rad/s, any sign). At depth 0 the vertical component equals
    /// [`ThinLayerSoil::surface_displacement`] exactly, and the response at one depth is the
    /// same whatever other depths are asked (the stack does not depend on them).
    pub fn response_at_depths(&self, k: f64, omega: f64, depths: &[f64]) -> Vec<DepthResponse> {
        let (stack, termination) = self.sublayers(k, omega);
        // Per layer of the stack: the sublayer matrix (shared by its sublayers) and its blocks.
        let elements: Vec<_> = stack
            .iter()
            .map(|&(material, h, n)| {
                let e = sublayer_matrix(&material, h, k, omega);
                let blocks = condense(&e);
                (e, blocks, h, n)
            })
            .collect();
        // Upward sweep: the propagator D = -(K_bb + S)^-1 K_bt of every sublayer, bottom first.
        let mut s: Option<M2> = match termination {
            Base::HalfSpace(m) => {
                let (l, mu) = damped_lame(&m, omega);
                Some(super::half_space_stiffness(l, mu, m.density, k, omega))
            }
            Base::Rigid => None,
        };
        let count: usize = stack.iter().map(|&(_, _, n)| n).sum();
        let mut propagators = Vec::with_capacity(count);
        for (_, (top, off, bottom_block), _, n) in elements.iter().rev() {
            for _ in 0..*n {
                let (d, next) = match s {
                    None => ([[ZERO; 2]; 2], *top),
                    Some(below) => {
                        let inv = inv2(&super::add(bottom_block, &below));
                        let d = neg(&mul(&inv, &transpose(off)));
                        (d, sub(top, &mul(&mul(off, &inv), &transpose(off))))
                    }
                };
                propagators.push(d);
                s = Some(next);
            }
        }
        propagators.reverse();
        let surface = inv2(&s.expect("a rigid base has at least one layer above it"));
        let mut u_top = [surface[0][1], surface[1][1]];
        // Downward pass over the sublayers, answering the depths in increasing order. A depth on
        // a node between two sublayers of one layer takes the mean of their slopes (their
        // leading errors cancel); on an interface between layers, the layer below answers, and
        // on the stack's bottom the half-space below it (a rigid base: the last sublayer).
        let mut order: Vec<usize> = (0..depths.len()).collect();
        order.sort_by(|&a, &b| depths[a].total_cmp(&depths[b]));
        let mut out = vec![DepthResponse::ZERO; depths.len()];
        let mut weight = vec![0.0_f64; depths.len()];
        let rigid = termination == Base::Rigid;
        let (mut first, mut z_top, mut sublayer) = (0, 0.0, 0);
        for (group, (e, _, h, n)) in elements.iter().enumerate() {
            let group_bottom = z_top + *h * *n as f64;
            let last_group = group + 1 == elements.len();
            for _ in 0..*n {
                let u_bottom = apply(&propagators[sublayer], &u_top);
                let z_bottom = z_top + h;
                let eps = 1e-9 * h;
                // Depths on [z_top, z_bottom]; the bottom node only inside the layer (or at
                // the bottom of a stack on a rigid base).
                let closes = |z: f64| {
                    z <= z_bottom + eps && (z < group_bottom - eps || (last_group && rigid))
                };
                let mut j = first;
                while j < order.len() && closes(depths[order[j]]) {
                    let i = order[j];
                    let t = ((depths[i] - z_top) / h).clamp(0.0, 1.0);
                    let r = evaluate(e, &u_top, &u_bottom, t, *h);
                    accumulate(&mut out[i], &mut weight[i], r);
                    j += 1;
                }
                while first < order.len() && depths[order[first]] < z_bottom - eps {
                    first += 1;
                }
                u_top = u_bottom;
                z_top = z_bottom;
                sublayer += 1;
            }
        }
        for (r, w) in out.iter_mut().zip(&weight) {
            if *w > 1.0 {
                r.radial_slope /= *w;
                r.vertical_slope /= *w;
            }
        }
        // Depths not in the stack lie in the half-space under it (`u_top` is now the stack's
        // bottom node, at z_top): its exact modes. Below a rigid base they keep zero.
        if let Base::HalfSpace(material) = termination {
            for (i, &z) in depths.iter().enumerate() {
                if weight[i] == 0.0 {
                    out[i] = half_space_below(&material, k, omega, &u_top, (z - z_top).max(0.0));
                }
            }
        }
        // At the surface the slopes follow exactly from the tractions of the unit load,
        // sigma_rz = mu (v_r' - k u_z) = 0 and sigma_zz = lambda (k v_r + u_z') + 2 mu u_z' = -1.
        let surface_material = match (stack.first(), termination) {
            (Some(&(material, _, _)), _) => Some(material),
            (None, Base::HalfSpace(material)) => Some(material),
            (None, Base::Rigid) => None,
        };
        if let Some(material) = surface_material {
            let (l, mu) = damped_lame(&material, omega);
            for (r, &z) in out.iter_mut().zip(depths) {
                if z == 0.0 {
                    r.radial_slope = k * r.vertical;
                    r.vertical_slope = (-1.0 - l * k * r.radial) / (l + 2.0 * mu);
                }
            }
        }
        out
    }
}

/// The field at depth `z` (m) below the top of a half-space of `material`, whose top moves
/// by `top` = (v_r, u_z), at radial wavenumber `k` and angular frequency `omega`: the sum
/// a w_P + b w_S of its decaying modes with a w_P(0) + b w_S(0) = top. Eliminating a and b,
///
/// ```text
/// v_r(z) = v_0 E_p + nu_s (nu_p v_0 - k w_0) R,   u_z(z) = w_0 E_s - nu_p (nu_s w_0 - k v_0) R,
/// E_p = e^{-nu_p z},  E_s = e^{-nu_s z},  R = (E_p - E_s) / (k^2 - nu_p nu_s),
/// ```
///
/// with nu = sqrt(k^2 - omega^2 rho / M) (M = lambda + 2 mu for P, mu for S; Re nu >= 0), and
/// dR/dz = -nu_p R - E_s (nu_p - nu_s) / (k^2 - nu_p nu_s). As omega -> 0 the two modes
/// coincide and R is 0 / 0: there both of its factors are divided by nu_p - nu_s, the
/// numerator as -z E_s (1 - e^{-x}) / x with x = (nu_p - nu_s) z (a series for small x), the
/// denominator rationalised, (k^2 - nu_p nu_s) / (nu_p - nu_s) =
/// [k^2 (M_p + mu) - omega^2 rho] / (M_p - mu) (nu_p + nu_s) / (k^2 + nu_p nu_s), whose static
/// value k (lambda + 3 mu) / (lambda + mu) gives Boussinesq's [2 (1 - nu) + k z] e^{-kz} / (2 G k)
/// (`analytical::half_space_static_green_at_depth`).
fn half_space_below(
    material: &Material,
    k: f64,
    omega: f64,
    top: &[C64; 2],
    z: f64,
) -> DepthResponse {
    let (l, mu) = damped_lame(material, omega);
    let p = l + 2.0 * mu;
    let w2 = omega * omega * material.density;
    let nu_p = principal_decaying(k * k - w2 / p);
    let nu_s = principal_decaying(k * k - w2 / mu);
    let (e_p, e_s) = ((-nu_p * z).exp(), (-nu_s * z).exp());
    let diff = nu_p - nu_s;
    let det = k * k - nu_p * nu_s;
    // (r, 1 / q): R and (nu_p - nu_s) / (k^2 - nu_p nu_s).
    let (r, inv_q) = if diff.norm() > 0.1 * (nu_p.norm() + nu_s.norm()) {
        // Distinct modes (their wavenumbers differ by at least 10 %): no cancellation.
        ((e_p - e_s) / det, diff / det)
    } else {
        let q = (k * k * (p + mu) - w2) / (p - mu) * (nu_p + nu_s) / (k * k + nu_p * nu_s);
        let x = diff * z;
        let divided = if x.norm() < 0.5 {
            // (1 - e^{-x}) / x = sum (-x)^n / (n + 1)!, 20 terms (|x|^21 / 22! < 1e-27).
            let (mut term, mut sum) = (C64::new(1.0, 0.0), C64::new(1.0, 0.0));
            for n in 1..21 {
                term *= -x / (n + 1) as f64;
                sum += term;
            }
            -z * e_s * sum
        } else {
            (e_p - e_s) / diff
        };
        (divided / q, 1.0 / q)
    };
    let dr = -nu_p * r - e_s * inv_q;
    let (v0, w0) = (top[0], top[1]);
    let a = nu_s * (nu_p * v0 - k * w0);
    let b = nu_p * (nu_s * w0 - k * v0);
    DepthResponse {
        radial: v0 * e_p + a * r,
        vertical: w0 * e_s - b * r,
        radial_slope: -nu_p * v0 * e_p + a * dr,
        vertical_slope: -nu_s * w0 * e_s - b * dr,
    }
}

/// The response at the fraction `t` of a sublayer of thickness `h` with matrix `e`, from its
/// top and bottom nodes: the middle node from its own equation, then the quadratic shape
/// functions (nodes at t = 0, 1/2, 1).
fn evaluate(e: &[[C64; 6]; 6], top: &[C64; 2], bottom: &[C64; 2], t: f64, h: f64) -> DepthResponse {
    let kmm = [[e[2][2], e[2][3]], [e[3][2], e[3][3]]];
    let rhs = [0, 1].map(|r| {
        -(e[2 + r][0] * top[0]
            + e[2 + r][1] * top[1]
            + e[2 + r][4] * bottom[0]
            + e[2 + r][5] * bottom[1])
    });
    let middle = apply(&inv2(&kmm), &rhs);
    let n = [
        1.0 - 3.0 * t + 2.0 * t * t,
        4.0 * t - 4.0 * t * t,
        -t + 2.0 * t * t,
    ];
    let d = [-3.0 + 4.0 * t, 4.0 - 8.0 * t, -1.0 + 4.0 * t].map(|v| v / h);
    let nodes = [top, &middle, bottom];
    let at = |w: &[f64; 3], c: usize| -> C64 { (0..3).map(|a| nodes[a][c] * w[a]).sum() };
    DepthResponse {
        radial: at(&n, 0),
        vertical: at(&n, 1),
        radial_slope: at(&d, 0),
        vertical_slope: at(&d, 1),
    }
}

/// Adds `r` to `sum` (displacements set once, slopes summed for the mean).
fn accumulate(sum: &mut DepthResponse, weight: &mut f64, r: DepthResponse) {
    if *weight == 0.0 {
        *sum = r;
    } else {
        sum.radial_slope += r.radial_slope;
        sum.vertical_slope += r.vertical_slope;
    }
    *weight += 1.0;
}

fn apply(a: &M2, u: &[C64; 2]) -> [C64; 2] {
    [
        a[0][0] * u[0] + a[0][1] * u[1],
        a[1][0] * u[0] + a[1][1] * u[1],
    ]
}

fn neg(a: &M2) -> M2 {
    [[-a[0][0], -a[0][1]], [-a[1][0], -a[1][1]]]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analytical::{half_space_static_green_at_depth, principal_decaying};
    use crate::physics::soil::{Layer, Material, Profile};
    use std::f64::consts::PI;

    fn layered() -> Profile {
        let m = |e, nu, rho| Material::new(e, nu, rho, 0.05).unwrap();
        Profile::new(
            vec![
                Layer::new(1.0, m(60e6, 0.35, 1900.0)).unwrap(),
                Layer::new(3.0, m(20e6, 0.45, 1700.0)).unwrap(),
            ],
            m(90e6, 0.4, 2000.0),
        )
    }

    #[test]
    fn static_half_space_at_depth_has_the_closed_form() {
        // Homogeneous stack over its own half-space, static: the Hankel transforms of
        // Boussinesq's displacements, u_z = [2 (1 - nu) + k z] e^{-kz} / (2 G k) and
        // v_r = -[(1 - 2 nu) - k z] e^{-kz} / (2 G k), at depths in the layers and in the
        // half-space (the surface, inside sublayers, on a layer interface), with 16 sublayers
        // per wavelength (the ground field's setting).
        let m = Material::new(75e6, 0.3, 2000.0, 0.0).unwrap();
        let p = Profile::new(vec![Layer::new(2.0, m).unwrap()], m);
        let soil = ThinLayerSoil::new(&p, 16.0).unwrap();
        let mut worst = [0.0_f64; 4];
        for k in [0.3, 1.0, 2.5] {
            let depths = [0.0, 0.4, 1.3, 2.0, 3.1, 4.5];
            let r = soil.response_at_depths(k, 0.0, &depths);
            let scale = half_space_static_green_at_depth(&m, k, 0.0).1;
            for (z, r) in depths.iter().zip(&r) {
                let (radial, vertical, radial_slope, vertical_slope) =
                    half_space_static_green_at_depth(&m, k, *z);
                let pairs = [
                    (r.radial, radial),
                    (r.vertical, vertical),
                    (r.radial_slope / k, radial_slope / k),
                    (r.vertical_slope / k, vertical_slope / k),
                ];
                for (w, (a, b)) in worst.iter_mut().zip(pairs) {
                    assert!(a.im.abs() < 1e-12 * scale, "static is real: {a}");
                    *w = w.max((a.re - b).abs() / scale);
                }
            }
        }
        // Nodal displacements of quadratic elements converge at fourth order (3.7e-4 measured at
        // D = 16); the derivative inside an element at second order, at most (k h)^2 / 6 =
        // 2.6 % for k h = 2 pi / 16 (1.1 % measured).
        assert!(worst[0] < 1e-3 && worst[1] < 1e-3, "{worst:?}");
        assert!(worst[2] < 2e-2 && worst[3] < 2e-2, "{worst:?}");
    }

    #[test]
    fn a_half_space_alone_gives_its_exact_green_function_at_every_depth() {
        // No layer (issue 29: the stack was empty and the surface read zero): static, nearly
        // static (omega = k x 1 mm/s, where the two modes nearly coincide) and dynamic, against
        // Boussinesq's transforms and the modes of the half-space's own stiffness; the surface
        // alone included.
        let m = Material::new(75e6, 0.3, 2000.0, 0.0).unwrap();
        let soil = ThinLayerSoil::new(&Profile::half_space(m), 8.0).unwrap();
        for k in [0.05, 1.0, 7.0] {
            let scale = half_space_static_green_at_depth(&m, k, 0.0).1;
            for omega in [0.0, k * 1e-3] {
                let depths = [0.0, 0.3, 2.0, 11.0];
                let r = soil.response_at_depths(k, omega, &depths);
                assert_eq!(soil.response_at_depths(k, omega, &[0.0])[0], r[0]);
                for (z, r) in depths.iter().zip(&r) {
                    let (radial, vertical, radial_slope, vertical_slope) =
                        half_space_static_green_at_depth(&m, k, *z);
                    let pairs = [
                        (r.radial, radial),
                        (r.vertical, vertical),
                        (r.radial_slope / k, radial_slope / k),
                        (r.vertical_slope / k, vertical_slope / k),
                    ];
                    for (a, b) in pairs {
                        assert!((a - b).norm() < 1e-9 * scale, "k {k} z {z}: {a} vs {b}");
                    }
                }
            }
        }
        let damped = Material::new(75e6, 0.35, 2000.0, 0.05).unwrap();
        let alone = ThinLayerSoil::new(&Profile::half_space(damped), 8.0).unwrap();
        for (k, f) in [(0.5, 5.0), (1.0, 20.0), (0.2, 12.0), (0.0, 3.0)] {
            let omega = 2.0 * PI * f;
            let r = alone.response_at_depths(k, omega, &[0.0]);
            let exact = crate::analytical::half_space_surface_green(&damped, k, omega);
            assert!(
                (r[0].vertical / exact - 1.0).norm() < 1e-9,
                "{} vs {exact}",
                r[0].vertical
            );
        }
    }

    #[test]
    fn a_depth_reads_the_same_whatever_other_depths_are_asked() {
        // The stack does not depend on the depths asked, so each depth's response is the same
        // number alone or beside others (in the layers, on an interface, in the half-space).
        let soil = ThinLayerSoil::new(&layered(), 16.0).unwrap();
        for (k, f) in [(0.4, 6.0), (1.5, 15.0), (0.8, 0.0)] {
            let omega = 2.0 * PI * f;
            let all = [0.0, 0.01, 0.7, 1.0, 2.5, 4.0, 6.3, 40.0];
            let together = soil.response_at_depths(k, omega, &all);
            for (z, r) in all.iter().zip(&together) {
                assert_eq!(soil.response_at_depths(k, omega, &[*z])[0], *r, "z {z}");
            }
        }
    }

    #[test]
    fn dynamic_half_space_at_depth_follows_its_decaying_modes() {
        // Below the surface of a homogeneous half-space the field is a sum of the two decaying
        // modes w_P = (k, nu_p) e^{-nu_p z} and w_S = (nu_s, k) e^{-nu_s z} (in (v_r, u_z));
        // their amplitudes from the thin-layer surface values, the field at depth must follow.
        let m = Material::new(75e6, 0.35, 2000.0, 0.05).unwrap();
        let p = Profile::new(vec![Layer::new(6.0, m).unwrap()], m);
        let soil = ThinLayerSoil::new(&p, 16.0).unwrap();
        let mut worst = [0.0_f64; 3];
        for (k, f) in [(0.5, 5.0), (1.0, 20.0), (0.2, 12.0)] {
            let omega = 2.0 * PI * f;
            let (l, mu) = damped_lame(&m, omega);
            let nu_p = principal_decaying(k * k - omega * omega * m.density / (l + 2.0 * mu));
            let nu_s = principal_decaying(k * k - omega * omega * m.density / mu);
            let depths = [0.0, 0.7, 2.0, 4.0, 7.5];
            let r = soil.response_at_depths(k, omega, &depths);
            // (a, b) from u(0) = a (k, nu_p) + b (nu_s, k).
            let det = k * k - nu_p * nu_s;
            let (u0, w0) = (r[0].radial, r[0].vertical);
            let a = (u0 * k - nu_s * w0) / det;
            let b = (k * w0 - nu_p * u0) / det;
            for (z, r) in depths.iter().zip(&r) {
                let (ep, es) = ((-nu_p * *z).exp(), (-nu_s * *z).exp());
                let radial = a * k * ep + b * nu_s * es;
                let vertical = a * nu_p * ep + b * k * es;
                let slope = -(a * nu_p * nu_p * ep + b * nu_s * k * es);
                let scale = w0.norm();
                worst[0] = worst[0].max((r.radial - radial).norm() / scale);
                worst[1] = worst[1].max((r.vertical - vertical).norm() / scale);
                worst[2] = worst[2].max((r.vertical_slope - slope).norm() / (k * scale));
            }
        }
        // As in the static test (measured 3.7e-4, 2.2e-4, 7.0e-3).
        assert!(
            worst[0] < 1e-3 && worst[1] < 1e-3 && worst[2] < 2e-2,
            "{worst:?}"
        );
    }

    /// The stack's whole dynamic stiffness at (k, omega), assembled from the uncondensed
    /// sublayer matrices (nodes top to bottom, DOFs (v_r, u_z) each), the half-space's
    /// stiffness on the last node, and the depth of each node.
    fn assembled(soil: &ThinLayerSoil, k: f64, omega: f64) -> (Vec<Vec<C64>>, Vec<f64>) {
        let (stack, termination) = soil.sublayers(k, omega);
        let count: usize = stack.iter().map(|s| s.2).sum();
        let nodes = 2 * count + 1;
        let mut a = vec![vec![ZERO; 2 * nodes]; 2 * nodes];
        let mut depth = vec![0.0; nodes];
        let (mut first, mut z) = (0, 0.0);
        for &(material, h, n) in &stack {
            let e = sublayer_matrix(&material, h, k, omega);
            for _ in 0..n {
                for (i, row) in e.iter().enumerate() {
                    for (j, v) in row.iter().enumerate() {
                        a[2 * first + i][2 * first + j] += v;
                    }
                }
                depth[first + 1] = z + h / 2.0;
                depth[first + 2] = z + h;
                first += 2;
                z += h;
            }
        }
        if let Base::HalfSpace(m) = termination {
            let (l, mu) = damped_lame(&m, omega);
            let s = super::super::half_space_stiffness(l, mu, m.density, k, omega);
            let last = 2 * (nodes - 1);
            for i in 0..2 {
                for j in 0..2 {
                    a[last + i][last + j] += s[i][j];
                }
            }
        }
        (a, depth)
    }

    /// x with a x = b, Gaussian elimination with partial pivoting.
    fn solve(mut a: Vec<Vec<C64>>, mut b: Vec<C64>) -> Vec<C64> {
        let n = b.len();
        for c in 0..n {
            let p = (c..n)
                .max_by(|&i, &j| a[i][c].norm().total_cmp(&a[j][c].norm()))
                .unwrap();
            a.swap(c, p);
            b.swap(c, p);
            let pivot = a[c].clone();
            for r in c + 1..n {
                let f = a[r][c] / pivot[c];
                for (x, v) in a[r][c..].iter_mut().zip(&pivot[c..]) {
                    *x -= f * v;
                }
                let v = b[c];
                b[r] -= f * v;
            }
        }
        let mut x = vec![ZERO; n];
        for r in (0..n).rev() {
            let s: C64 = (r + 1..n).map(|j| a[r][j] * x[j]).sum();
            x[r] = (b[r] - s) / a[r][r];
        }
        x
    }

    #[test]
    fn the_field_at_depth_is_reciprocal_and_equals_the_assembled_solution() {
        // Betti: the vertical displacement at depth d under a unit vertical surface load equals
        // the surface's vertical displacement under a unit vertical load at depth d (the
        // stiffness is complex symmetric); and the sweep's nodal values equal the assembled
        // system's solution. Layered and damped, static and dynamic, nodes in the layers, on
        // their interfaces and on the half-space's top.
        let soil = ThinLayerSoil::new(&layered(), 8.0).unwrap();
        let mut worst = [0.0_f64; 3];
        for (k, f) in [(0.4, 6.0), (1.5, 15.0), (0.8, 0.0)] {
            let omega = 2.0 * PI * f;
            let (a, depth) = assembled(&soil, k, omega);
            let n = a.len();
            let unit = |dof: usize| {
                (0..n)
                    .map(|i| if i == dof { C64::new(1.0, 0.0) } else { ZERO })
                    .collect()
            };
            let from_surface = solve(a.clone(), unit(1));
            let sweep = soil.response_at_depths(k, omega, &depth);
            let scale = from_surface[1].norm();
            for (node, r) in sweep.iter().enumerate() {
                let at_depth = solve(a.clone(), unit(2 * node + 1));
                worst[0] = worst[0].max((at_depth[1] - r.vertical).norm() / scale);
                worst[1] = worst[1].max((from_surface[2 * node + 1] - r.vertical).norm() / scale);
                worst[2] = worst[2].max((from_surface[2 * node] - r.radial).norm() / scale);
            }
        }
        // Both hold to the roundoff of two solves (1.4e-13 measured; bound 14 times that).
        assert!(worst.iter().all(|&w| w < 2e-12), "{worst:?}");
    }

    #[test]
    fn the_surface_value_is_the_surface_displacement() {
        let soil = ThinLayerSoil::new(&layered(), 8.0).unwrap();
        for (k, f) in [(0.4, 6.0), (1.5, 15.0), (3.0, 0.0)] {
            let omega = 2.0 * PI * f;
            let r = soil.response_at_depths(k, omega, &[0.0, 2.5]);
            let u = soil.surface_displacement(k, omega);
            assert!(
                (r[0].vertical / u - 1.0).norm() < 1e-12,
                "{} vs {u}",
                r[0].vertical
            );
        }
    }

    #[test]
    fn displacement_is_continuous_across_interfaces_and_its_slope_is_consistent() {
        // The slope d u / dz against a central difference of the displacement, inside the soft
        // layer and in the half-space (exact within a quadratic sublayer; the 1e-3 m step may
        // straddle two sublayers, whose slopes differ by the discretisation error, 1e-3);
        // continuity across the layer interface at 1 m.
        let soil = ThinLayerSoil::new(&layered(), 12.0).unwrap();
        let (k, omega) = (0.8, 2.0 * PI * 10.0);
        let dz = 1e-3;
        for z in [0.55, 2.2, 5.3] {
            let r = soil.response_at_depths(k, omega, &[z - dz, z, z + dz]);
            let fd = (r[2].vertical - r[0].vertical) / (2.0 * dz);
            let fdr = (r[2].radial - r[0].radial) / (2.0 * dz);
            assert!(
                (r[1].vertical_slope - fd).norm() < 5e-3 * r[1].vertical_slope.norm().max(1e-12),
                "z {z}: {} vs {fd}",
                r[1].vertical_slope
            );
            assert!((r[1].radial_slope - fdr).norm() < 5e-3 * r[1].radial_slope.norm().max(1e-12));
        }
        let r = soil.response_at_depths(k, omega, &[1.0 - 1e-9, 1.0 + 1e-9]);
        assert!((r[0].vertical - r[1].vertical).norm() < 1e-6 * r[0].vertical.norm());
    }

    #[test]
    fn a_rigid_base_holds_the_bottom_still() {
        let m = Material::new(30e6, 0.3, 1900.0, 0.04).unwrap();
        let p = Profile::new(vec![Layer::new(6.0, m).unwrap()], m);
        let soil = ThinLayerSoil::with_base(&p, Base::Rigid, 8.0).unwrap();
        let r = soil.response_at_depths(0.5, 2.0 * PI * 3.0, &[6.0, 3.0]);
        assert!(r[0].vertical.norm() < 1e-12 * r[1].vertical.norm());
        assert!(r[0].radial.norm() < 1e-12 * r[1].vertical.norm());
    }
}
