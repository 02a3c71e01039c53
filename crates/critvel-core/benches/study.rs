//! Timing of a random-profile study (docs/performance.md): 1000 thesis §4.4 profiles through
//! the Table 4.1 ballasted track, fundamental mode, 200 frequencies, on all cores (rayon); and
//! the computing part of a 10 000-site screening.
//!
//! Run with `cargo bench -p critvel-core --bench study`.

#[path = "../tests/common/mod.rs"]
mod common;

use std::hint::black_box;

use common::table41_ballasted;
use criterion::{criterion_group, criterion_main, Criterion};
use critvel_core::methods::dispersion::{linear_grid, DispersionOptions};
use critvel_core::methods::study::critical_speeds;
use critvel_core::methods::study::random_profiles::ProfileDistribution;
use critvel_core::physics::soil::dispersion::ModeSearch;
use critvel_core::physics::soil::Profile;

fn benches(c: &mut Criterion) {
    let track = table41_ballasted();
    let grid = linear_grid(0.5, 80.0, 200);
    let options = DispersionOptions {
        search: ModeSearch {
            modes: 1,
            ..Default::default()
        },
        ..Default::default()
    };
    let mut group = c.benchmark_group("study");
    group.sample_size(10);
    group.bench_function("generate/1000_profiles", |b| {
        b.iter(|| {
            ProfileDistribution::default()
                .generate(black_box(1000), 42)
                .unwrap()
        })
    });
    let profiles: Vec<Profile> = ProfileDistribution::default()
        .generate(1000, 42)
        .unwrap()
        .into_iter()
        .map(|s| s.profile)
        .collect();
    group.bench_function("critical_speeds/1000_profiles/ballasted", |b| {
        b.iter(|| {
            critical_speeds(
                black_box(&profiles),
                std::slice::from_ref(&track),
                &grid,
                &options,
            )
        })
    });
    // The computing part of a 10 000-site screening (critvel screen): one track, the
    // screening's default grid (0.5-60 Hz, 200 points).
    let sites: Vec<Profile> = ProfileDistribution::default()
        .generate(10_000, 7)
        .unwrap()
        .into_iter()
        .map(|s| s.profile)
        .collect();
    let screen_grid = linear_grid(0.5, 60.0, 200);
    group.bench_function("critical_speeds/10000_sites/ballasted", |b| {
        b.iter(|| {
            critical_speeds(
                black_box(&sites),
                std::slice::from_ref(&track),
                &screen_grid,
                &options,
            )
        })
    });
    group.finish();
}

criterion_group!(study, benches);
criterion_main!(study);
