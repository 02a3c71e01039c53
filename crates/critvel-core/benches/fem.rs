//! Timing of the explicit finite-element kernel (docs/performance.md): one central-difference
//! step of a 60 x 20 x 25 element block (30 000 hexahedra, Rayleigh damping, absorbing sides),
//! reported as element updates per second, in double and in single precision
//! (`explicit_step_30k_hex_single`), and one sample of every element's octahedral strain
//! (the soil recorder's maxima, `soil_strain_sample_30k_hex`) on the same block; run with
//! RAYON_NUM_THREADS=1 for one core.
//!
//! Run with `cargo bench -p critvel-core --bench fem`.

use std::hint::black_box;

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use critvel_core::methods::fem::grid::{Axis, Grid};
use critvel_core::methods::fem::soil_record::{SoilRecordSpec, SoilRecorder};
use critvel_core::methods::fem::{Explicit, Face, Faces, FemMaterial, Model, Precision};
use critvel_core::physics::soil::Material;

fn benches(c: &mut Criterion) {
    let soil = Material::new(20e6, 0.49, 1500.0, 0.0).unwrap();
    let grid = Grid {
        x: Axis::uniform(0.0, 36.0, 60).unwrap(),
        y: Axis::uniform(0.0, 12.0, 20).unwrap(),
        z: Axis::uniform(0.0, 15.0, 25).unwrap(),
    };
    let n = grid.element_count();
    let model = Model {
        grid,
        materials: vec![FemMaterial::with_damping_ratio(soil, 0.05, 5.0, 20.0)],
        element_material: vec![0; n],
        faces: Faces {
            x_min: Face::Absorbing,
            x_max: Face::Absorbing,
            y_min: Face::Roller,
            y_max: Face::Absorbing,
            z_min: Face::Free,
            z_max: Face::Fixed,
        },
    };
    let mut solver = Explicit::new(&model, 0.9).unwrap();
    let load_node = solver.grid().node(30, 0, 0);
    let mut group = c.benchmark_group("fem");
    group.throughput(Throughput::Elements(n as u64));
    group.bench_function("explicit_step_30k_hex", |b| {
        b.iter(|| {
            solver.step(|t, f| f[3 * load_node + 2] = 1e4 * (t * 50.0).sin());
            black_box(solver.displacements()[3 * load_node + 2])
        })
    });
    let mut single = Explicit::new(&model, 0.9).unwrap();
    single.set_precision(Precision::Single);
    group.bench_function("explicit_step_30k_hex_single", |b| {
        b.iter(|| {
            single.step(|t, f| f[3 * load_node + 2] = 1e4 * (t * 50.0).sin());
            black_box(single.displacements()[3 * load_node + 2])
        })
    });
    let spec = SoilRecordSpec {
        element_maxima: true,
        every: 1,
        record_every: 1,
        ..SoilRecordSpec::default()
    };
    let mut recorder = SoilRecorder::new(spec, &solver).unwrap();
    group.bench_function("soil_strain_sample_30k_hex", |b| {
        b.iter(|| {
            recorder.sample_maxima(&solver);
            black_box(&recorder);
        })
    });
    group.finish();
}

criterion_group!(fem, benches);
criterion_main!(fem);
