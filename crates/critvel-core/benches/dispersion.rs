//! Timings of the dispersion method (docs/performance.md): the critical speed on a 200-point
//! grid for a deep 7-layer profile and for thesis Profile 3, the soil fundamental mode alone,
//! and one evaluation of the secular function. The code is single-threaded.
//!
//! Run with `cargo bench -p critvel-core --bench dispersion`.
//!
//! The profiles and the track are copies of those in `tests/common/mod.rs` (a bench cannot
//! import the integration tests' module); keep them in step.

use std::hint::black_box;

use criterion::{criterion_group, criterion_main, Criterion};
use critvel_core::methods::dispersion::{critical_speed, linear_grid, DispersionOptions};
use critvel_core::physics::soil::dispersion::{FastDelta, ModeSearch, SecularFunction};
use critvel_core::physics::soil::{Layer, Material, Profile};
use critvel_core::physics::track::{BallastedTrack, Track};

fn mat(e: f64, nu: f64, rho: f64) -> Material {
    Material::new(e, nu, rho, 0.0).unwrap()
}

fn layered(layers: &[(f64, f64, f64, f64)], hs: (f64, f64, f64)) -> Profile {
    Profile::new(
        layers
            .iter()
            .map(|&(h, e, nu, rho)| Layer::new(h, mat(e, nu, rho)).unwrap())
            .collect(),
        mat(hs.0, hs.1, hs.2),
    )
}

/// Thesis Profile 3 (as `tests/common::profile3`).
fn profile3() -> Profile {
    layered(
        &[(2.0, 30e6, 0.35, 2000.0), (4.0, 40e6, 0.35, 2000.0)],
        (75e6, 0.40, 2000.0),
    )
}

/// Seven-layer normally dispersive profile (as `tests/common::seven_layers`).
fn seven_layers() -> Profile {
    layered(
        &[
            (1.5, 25e6, 0.33, 1800.0),
            (2.0, 40e6, 0.33, 1850.0),
            (2.5, 60e6, 0.35, 1900.0),
            (3.0, 90e6, 0.35, 1950.0),
            (3.0, 130e6, 0.38, 2000.0),
            (4.0, 180e6, 0.40, 2050.0),
            (4.0, 250e6, 0.40, 2100.0),
        ],
        (400e6, 0.42, 2200.0),
    )
}

/// Thesis Table 4.1 ballasted track (as `tests/common::table41_ballasted`).
fn table41_ballasted() -> Track {
    Track::Ballasted(BallastedTrack {
        rail_bending_stiffness: 12.9e6,
        rail_mass: 120.0,
        railpad_stiffness: 500e6,
        railpad_damping: 0.25e6,
        sleeper_mass: 490.0,
        ballast_height: 0.35,
        ballast_youngs_modulus: 130e6,
        ballast_density: 1700.0,
        half_width: 1.25,
        ballast_alpha: 0.5,
        foundation_stiffness: 0.0,
    })
}

fn benches(c: &mut Criterion) {
    let track = table41_ballasted();
    let grid200 = linear_grid(0.5, 60.0, 200);
    let options = DispersionOptions::default();

    let seven = seven_layers();
    c.bench_function("critical_speed/7_layers/200_freqs/3_modes", |b| {
        b.iter(|| {
            critical_speed(
                black_box(&seven),
                black_box(&track),
                black_box(&grid200),
                &options,
            )
            .unwrap()
        })
    });

    let grid100 = linear_grid(0.5, 60.0, 100);
    let fundamental = ModeSearch {
        modes: 1,
        ..Default::default()
    };
    let fd7 = FastDelta::new(&seven);
    c.bench_function("soil_fundamental/7_layers/100_freqs", |b| {
        b.iter(|| {
            fundamental
                .curves(black_box(&fd7), black_box(&grid100))
                .unwrap()
        })
    });

    // One evaluation near the fundamental mode at 20 Hz (a typical point of the search).
    let omega = 2.0 * std::f64::consts::PI * 20.0;
    let c20 = fundamental.modes_at(&fd7, 20.0).unwrap()[0];
    c.bench_function("fast_delta_value/7_layers", |b| {
        b.iter(|| fd7.value(black_box(c20 * 1.001), black_box(omega)))
    });

    let p3 = profile3();
    c.bench_function("critical_speed/profile3/200_freqs/3_modes", |b| {
        b.iter(|| {
            critical_speed(
                black_box(&p3),
                black_box(&track),
                black_box(&grid200),
                &options,
            )
            .unwrap()
        })
    });
}

criterion_group!(dispersion, benches);
criterion_main!(dispersion);
