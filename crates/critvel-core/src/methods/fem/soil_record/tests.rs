use super::*;
use crate::methods::fem::grid::{Axis, Grid};
use crate::methods::fem::model::{Face, Faces, FemMaterial, Model, VOID};
use crate::physics::soil::Material;

#[test]
fn the_row_sweep_equals_the_element_strains_and_skips_void() {
    let grid = Grid {
        x: Axis::new(vec![0.0, 0.3, 0.5, 1.1, 1.4]).unwrap(),
        y: Axis::new(vec![0.0, 0.25, 0.7, 1.0]).unwrap(),
        z: Axis::new(vec![0.0, 0.2, 0.6]).unwrap(),
    };
    let n = grid.element_count();
    let mut element_material = vec![0; n];
    element_material[grid.element(2, 1, 0)] = VOID;
    let model = Model {
        grid: grid.clone(),
        materials: vec![FemMaterial::undamped(
            Material::new(30e6, 0.3, 1800.0, 0.0).unwrap(),
        )],
        element_material,
        faces: Faces::all(Face::Free),
    };
    let mut soil = Explicit::new(&model, 0.9).unwrap();
    // A field that is not linear (every element a different strain).
    let u: Vec<f64> = (0..3 * grid.node_count())
        .map(|d| 1e-4 * ((d as f64 * 0.37).sin() + 0.3 * (d as f64 * 1.3).cos()))
        .collect();
    soil.set_displacements(&u);
    let spec = SoilRecordSpec {
        element_maxima: true,
        every: 1,
        record_every: 1,
        ..SoilRecordSpec::default()
    };
    let mut recorder = SoilRecorder::new(spec, &soil).unwrap();
    recorder.sample_maxima(&soil);
    let record = recorder.finish();
    let u = soil.displacements();
    let [ex, ey, ez] = grid.shape();
    for k in 0..ez {
        for j in 0..ey {
            for i in 0..ex {
                let e = grid.element(i, j, k);
                let expected = if (i, j, k) == (2, 1, 0) {
                    0.0
                } else {
                    octahedral_shear_strain(centre_strain(&grid, u, i, j, k))
                };
                let got = record.element_max[e];
                assert!(
                    (got - expected).abs() <= 1e-12 * expected.max(1e-9),
                    "{i} {j} {k}: {got} vs {expected}"
                );
            }
        }
    }
}
