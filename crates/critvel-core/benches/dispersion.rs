//! Timings of the dispersion method (docs/performance.md): the critical speed on a 200-point
//! grid for a deep 7-layer profile and for thesis Profile 3, the soil fundamental mode alone,
//! and one evaluation of the secular function. The code is single-threaded.
//!
//! Run with `cargo bench -p critvel-core --bench dispersion`.
//!
//! The profiles and the track are those of the verification tests (`tests/common/mod.rs`).

#[path = "../tests/common/mod.rs"]
mod common;

use std::hint::black_box;

use common::{profile3, seven_layers, table41_ballasted};
use criterion::{criterion_group, criterion_main, Criterion};
use critvel_core::methods::dispersion::{critical_speed, linear_grid, DispersionOptions};
use critvel_core::physics::soil::dispersion::{FastDelta, ModeSearch, SecularFunction};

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
