//! The ground field of a strip load (thesis eq. 5.1, 5.8 at any (y, z); module
//! `physics::soil::strip_field`): consistency checks that follow from its definition — the
//! strip-average of the surface displacement is the strip displacement, and the strains are the
//! derivatives of the displacements.

use critvel_core::physics::soil::strip_field::{strip_field, FieldPoint};
use critvel_core::physics::soil::thin_layer::ThinLayerSoil;
use critvel_core::physics::soil::{Layer, Material, Profile};
use num_complex::Complex64 as C64;
use std::f64::consts::PI;

fn soil() -> ThinLayerSoil {
    let m = |e, nu, rho| Material::new(e, nu, rho, 0.05).unwrap();
    let p = Profile::new(
        vec![
            Layer::new(1.0, m(60e6, 0.35, 1900.0)).unwrap(),
            Layer::new(3.0, m(20e6, 0.45, 1700.0)).unwrap(),
        ],
        m(90e6, 0.4, 2000.0),
    );
    ThinLayerSoil::new(&p, 16.0).unwrap()
}

/// The radial wavenumbers of the materials' waves at omega (the k_eq quadrature's features).
fn features(omega: f64) -> Vec<f64> {
    [
        (60e6, 0.35, 1900.0),
        (20e6, 0.45, 1700.0),
        (90e6, 0.4, 2000.0),
    ]
    .iter()
    .flat_map(|&(e, nu, rho)| {
        let m = Material::new(e, nu, rho, 0.05).unwrap();
        [
            omega / m.shear_wave_speed(),
            omega / m.p_wave_speed(),
            omega / m.rayleigh_wave_speed(),
        ]
    })
    .collect()
}

#[test]
fn the_surface_displacement_averaged_over_the_strip_is_the_strip_displacement() {
    // (1 / 2b) int_{-b}^{b} T_z(y, 0) dy = 1 by definition of the strip displacement; the
    // surface field is even in y with a (b - y) ln(b - y) edge singularity, integrated here by
    // the trapezoidal rule on 81 points (error ~ h^2 ln h, at most 1e-3 at h = b / 40; the
    // quadratures' tolerance is 1e-5; measured 4e-5).
    let (b, k1, omega) = (1.5, 0.6, 2.0 * PI * 8.0);
    let n = 80;
    let points: Vec<FieldPoint> = (0..=n)
        .map(|i| FieldPoint {
            y: -b + 2.0 * b * i as f64 / n as f64,
            depth: 0.0,
        })
        .collect();
    let t = strip_field(&soil(), b, &features(omega), k1, omega, &points, 1e-5);
    let h = 2.0 * b / n as f64;
    let integral: C64 = t
        .iter()
        .enumerate()
        .map(|(i, f)| f.displacement[2] * if i == 0 || i == n { 0.5 } else { 1.0 })
        .sum::<C64>()
        * h;
    let mean = integral / (2.0 * b);
    assert!((mean - 1.0).norm() < 5e-4, "{mean}");
    // Off the strip the ground moves less than under it, and the centre more than the mean.
    let far = strip_field(
        &soil(),
        b,
        &features(omega),
        k1,
        omega,
        &[FieldPoint { y: 6.0, depth: 0.0 }],
        1e-5,
    );
    assert!(far[0].displacement[2].norm() < 0.7 && t[n / 2].displacement[2].norm() > 1.0);
}

#[test]
fn strains_are_the_derivatives_of_the_displacements() {
    // Central differences of the computed displacements (in y and in depth, h = 1e-3 m, all
    // points in one call so that they share the quadrature panels) and -i k1 for d/dx: the
    // strains must agree to the differences' truncation, h^2 k^2 / 6 ~ 1e-6, and to the
    // slopes' averaging where a difference straddles two sublayers (measured 2e-8 here).
    let (b, k1, omega) = (1.5, 0.9, 2.0 * PI * 12.0);
    let (y, z, h) = (0.8, 1.6, 1e-3);
    let points = [
        FieldPoint { y, depth: z },
        FieldPoint { y: y + h, depth: z },
        FieldPoint { y: y - h, depth: z },
        FieldPoint { y, depth: z + h },
        FieldPoint { y, depth: z - h },
    ];
    let t = strip_field(&soil(), b, &features(omega), k1, omega, &points, 1e-5);
    let u = |p: usize, c: usize| t[p].displacement[c];
    let dy = |c: usize| (u(1, c) - u(2, c)) / (2.0 * h);
    let dz = |c: usize| (u(3, c) - u(4, c)) / (2.0 * h);
    let dx = |c: usize| C64::new(0.0, -k1) * u(0, c);
    let e = t[0].strain;
    let expected = [
        dx(0),
        dy(1),
        dz(2),
        dy(0) + dx(1),
        dz(1) + dy(2),
        dz(0) + dx(2),
    ];
    let scale = e.iter().fold(0.0_f64, |a, s| a.max(s.norm()));
    for (j, (s, d)) in e.iter().zip(&expected).enumerate() {
        assert!(
            (s - d).norm() < 1e-4 * scale,
            "strain {j}: {s} vs {d} (scale {scale})"
        );
    }
    // Every component is present off the centre line.
    assert!(e.iter().all(|s| s.norm() > 1e-3 * scale), "{e:?}");
}
