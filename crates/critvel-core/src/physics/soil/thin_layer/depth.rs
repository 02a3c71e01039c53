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
use crate::numerics::principal_decaying;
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
        let elements: Vec<Element> = stack
            .iter()
            .map(|&(material, h, n)| {
                let e = sublayer_matrix(&material, h, k, omega);
                let blocks = condense(&e);
                (e, blocks, h, n)
            })
            .collect();
        let (propagators, surface) = upward_sweep(&elements, termination, k, omega);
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
        surface_slopes(&mut out, depths, &stack, termination, k, omega);
        out
    }
}

/// One layer of the stack in [`ThinLayerSoil::response_at_depths`]: its sublayer matrix, that
/// matrix's condensed blocks (K_tt, K_tb, K_bb), the sublayer thickness (m) and count.
type Element = ([[C64; 6]; 6], (M2, M2, M2), f64, usize);

/// The upward sweep of [`ThinLayerSoil::response_at_depths`] over `elements`: the propagator D = -(K_bb + S)^-1 K_bt of every sublayer, top
/// first, S the stiffness below it, and the surface flexibility (K_tt - K_tb D of the top
/// sublayer)^-1.
fn upward_sweep(elements: &[Element], termination: Base, k: f64, omega: f64) -> (Vec<M2>, M2) {
    let mut s: Option<M2> = match termination {
        Base::HalfSpace(m) => {
            let (l, mu) = m.damped_lame(omega);
            Some(super::half_space_stiffness(l, mu, m.density, k, omega))
        }
        Base::Rigid => None,
    };
    let count: usize = elements.iter().map(|&(_, _, _, n)| n).sum();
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
    (propagators, surface)
}

/// At the surface the slopes of `out` (at `depths`) follow exactly from the tractions of the
/// unit load, sigma_rz = mu (v_r' - k u_z) = 0 and sigma_zz = lambda (k v_r + u_z') + 2 mu u_z'
/// = -1, in the top material of the stack (or the half-space where there is none).
fn surface_slopes(
    out: &mut [DepthResponse],
    depths: &[f64],
    stack: &[(Material, f64, usize)],
    termination: Base,
    k: f64,
    omega: f64,
) {
    let surface_material = match (stack.first(), termination) {
        (Some(&(material, _, _)), _) => Some(material),
        (None, Base::HalfSpace(material)) => Some(material),
        (None, Base::Rigid) => None,
    };
    if let Some(material) = surface_material {
        let (l, mu) = material.damped_lame(omega);
        for (r, &z) in out.iter_mut().zip(depths) {
            if z == 0.0 {
                r.radial_slope = k * r.vertical;
                r.vertical_slope = (-1.0 - l * k * r.radial) / (l + 2.0 * mu);
            }
        }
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
    let (l, mu) = material.damped_lame(omega);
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
mod tests;
