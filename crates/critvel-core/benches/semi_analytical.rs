//! Timing of the semi-analytical method (docs/performance.md): the 20-axle X2000 over the
//! Ledsgård ballasted track on its thin-layer soil, one speed near the site's critical speed
//! and the 30-speed DAF curve of examples/ledsgard.toml, on all cores (rayon); the ground's
//! strains and receivers; the equivalent-linear iteration of five neighbouring speeds, each
//! from the one below it and all from small strain; and the two kernels, one thin-layer solve
//! and one equivalent stiffness.
//!
//! Run with `cargo bench -p critvel-core --bench semi_analytical`.

#[path = "../tests/common/mod.rs"]
mod common;

use std::hint::black_box;

use common::{ledsgard_profile, ledsgard_soil_foundation, ledsgard_track};
use criterion::{criterion_group, criterion_main, Criterion};
use critvel_core::methods::equivalent_linear::{EquivalentLinearSettings, IterationStart};
use critvel_core::methods::semi_analytical::equivalent_linear::{
    equivalent_linear_curve, strain_points, DafEquivalentLinear,
};
use critvel_core::methods::semi_analytical::grid::{automatic_grid, GridOverrides};
use critvel_core::methods::semi_analytical::ground::ground_response;
use critvel_core::methods::semi_analytical::{daf_curve, respond, SpeedCase};
use critvel_core::physics::foundation::Foundation;
use critvel_core::physics::soil::modulus_reduction::{DarendeliInputs, ModulusCurve};
use critvel_core::physics::soil::strip_field::FieldPoint;
use critvel_core::physics::soil::thin_layer::ThinLayerSoil;
use critvel_core::physics::train::Train;
use critvel_core::progress::Unwatched;

/// The speeds of examples/ledsgard.toml (m/s).
const SPEEDS: [f64; 30] = [
    10.0, 19.0, 25.0, 30.0, 33.0, 36.0, 38.9, 41.0, 44.4, 46.0, 47.8, 49.7, 50.0, 51.1, 51.4, 52.5,
    53.5, 54.5, 55.3, 56.0, 56.7, 56.9, 58.0, 59.5, 61.0, 63.0, 65.0, 67.5, 70.0, 75.0,
];

fn benches(c: &mut Criterion) {
    let track = ledsgard_track();
    let train = Train::x2000();
    let ground = ledsgard_soil_foundation(&ledsgard_profile(), 1.65, 8.0);
    let grid = automatic_grid(&train, &track, &ground, GridOverrides::default()).unwrap();
    let cases: Vec<SpeedCase> = SPEEDS
        .iter()
        .map(|&speed| SpeedCase {
            speed,
            foundation: ground.clone(),
        })
        .collect();
    let mut group = c.benchmark_group("semi_analytical");
    // The kernels: one thin-layer surface solve and one k_eq (k2 quadrature) at 56 m/s,
    // k1 = 0.5 rad/m (omega = 28 rad/s, 4.5 Hz).
    let soil = ThinLayerSoil::new(&ledsgard_profile(), 8.0).unwrap();
    group.bench_function("thin_layer_u_zz", |b| {
        b.iter(|| black_box(soil.surface_displacement(black_box(0.6), 28.0)))
    });
    group.bench_function("equivalent_stiffness", |b| {
        b.iter(|| black_box(ground.equivalent_stiffness(black_box(0.5), 28.0)))
    });
    group.sample_size(10);
    group.bench_function("x2000_ledsgard_one_speed_56", |b| {
        b.iter(|| black_box(respond(&track, &train, &ground, 56.0, grid)))
    });
    group.bench_function("x2000_ledsgard_daf_30_speeds", |b| {
        b.iter(|| black_box(daf_curve(&track, &train, &ground, &cases, grid, &Unwatched).unwrap()))
    });
    // The ground: the linear run of the equivalent-linear iteration at 56 m/s (the rail and
    // the strains at the 32 sample points of the Ledsgård layers), and two displacement
    // receivers.
    let Foundation::Soil(soil_ground) = &ground else {
        unreachable!("the Ledsgård ground is a soil")
    };
    let strain_points: Vec<FieldPoint> = strain_points(&ledsgard_profile(), 1.65, 4)
        .into_iter()
        .map(|(_, p)| p)
        .collect();
    group.bench_function("x2000_ledsgard_ground_strains_56", |b| {
        b.iter(|| {
            black_box(
                ground_response(
                    &track,
                    &train,
                    soil_ground,
                    56.0,
                    grid,
                    &strain_points,
                    true,
                )
                .unwrap(),
            )
        })
    });
    let receivers = [
        FieldPoint { y: 0.0, depth: 2.0 },
        FieldPoint {
            y: 10.0,
            depth: 0.0,
        },
    ];
    group.bench_function("x2000_ledsgard_ground_receivers_56", |b| {
        b.iter(|| {
            black_box(
                ground_response(&track, &train, soil_ground, 56.0, grid, &receivers, false)
                    .unwrap(),
            )
        })
    });
    // The equivalent-linear iteration of examples/ledsgard-eql.toml (its curves, R = 0.2) at
    // five speeds around the site's critical speed.
    let darendeli = |plasticity_index: f64, ocr: f64, mean_effective_stress: f64| {
        ModulusCurve::darendeli(DarendeliInputs {
            plasticity_index,
            ocr,
            mean_effective_stress,
            frequency: DarendeliInputs::DEFAULT_FREQUENCY,
            cycles: DarendeliInputs::DEFAULT_CYCLES,
        })
        .unwrap()
    };
    let curves = vec![
        Some(ModulusCurve::hyperbolic(4e-4, Some(0.2)).unwrap()),
        Some(darendeli(25.0, 2.0, 14e3)),
        Some(darendeli(60.0, 1.0, 18e3)),
        Some(darendeli(40.0, 1.0, 28e3)),
    ];
    let chain = [51.1, 52.5, 53.5, 54.5, 56.0];
    for (name, start) in [
        (
            "x2000_ledsgard_eql_5_speeds_previous_speed",
            IterationStart::PreviousSpeed,
        ),
        (
            "x2000_ledsgard_eql_5_speeds_small_strain",
            IterationStart::SmallStrain,
        ),
    ] {
        let options = DafEquivalentLinear {
            settings: EquivalentLinearSettings::new(0.05, 8, 0.2).unwrap(),
            curves: curves.clone(),
            depths_per_layer: DafEquivalentLinear::DEFAULT_DEPTHS_PER_LAYER,
            start,
        };
        group.bench_function(name, |b| {
            b.iter(|| {
                black_box(
                    equivalent_linear_curve(
                        &track,
                        &train,
                        &ledsgard_profile(),
                        1.65,
                        8.0,
                        &options,
                        &chain,
                        grid,
                        &Unwatched,
                    )
                    .unwrap(),
                )
            })
        });
    }
    group.finish();
}

criterion_group!(semi, benches);
criterion_main!(semi);
