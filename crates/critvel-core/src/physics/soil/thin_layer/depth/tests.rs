use super::*;
use crate::analytical::half_space_static_green_at_depth;
use crate::numerics::principal_decaying;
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
        let (l, mu) = m.damped_lame(omega);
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
        let (l, mu) = m.damped_lame(omega);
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
