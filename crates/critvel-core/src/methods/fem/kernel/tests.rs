use super::*;
use crate::methods::fem::grid::Axis;
use crate::methods::fem::model::{Face, Faces, FemMaterial};
use crate::physics::soil::Material;

/// A block of 3 x 4 rows along the axis `x`, two materials with full and shear-only
/// stiffness damping, and a void element.
fn model(x: Axis) -> Model {
    let grid = Grid {
        x,
        y: Axis::uniform(0.0, 0.9, 3).unwrap(),
        z: Axis::uniform(0.0, 1.0, 4).unwrap(),
    };
    let soft = Material::new(20e6, 0.498, 1500.0, 0.0).unwrap();
    let stiff = Material::new(400e6, 0.3, 1900.0, 0.0).unwrap();
    let mut shear = FemMaterial::with_damping_ratio(soft, 0.04, 5.0, 20.0);
    shear.stiffness_damping = StiffnessDamping::Shear;
    let materials = vec![
        shear,
        FemMaterial::with_damping_ratio(stiff, 0.02, 5.0, 20.0),
    ];
    let n = grid.element_count();
    let mut element_material: Vec<u16> = (0..n).map(|e| ((e / 5) % 2) as u16).collect();
    element_material[7] = VOID;
    Model {
        grid,
        materials,
        element_material,
        faces: Faces::all(Face::Free),
    }
}

/// K (u + beta v) - lambda_beta_off V b (b . v) element by element with the dense matrix.
fn dense_forces(kernel: &ElementKernel, u: &[f64], v: &[f64]) -> Vec<f64> {
    let g = &kernel.grid;
    let [ex, ey, ez] = g.shape();
    let mut out = vec![0.0; u.len()];
    for k in 0..ez {
        for j in 0..ey {
            for i in 0..ex {
                let e = g.element(i, j, k);
                let shape = &kernel.shapes[kernel.element_shape[e] as usize];
                let c = kernel.constants[kernel.element_material[e] as usize];
                let nodes = g.element_nodes(i, j, k);
                let mut w = [0.0; 24];
                let mut bv = 0.0;
                for (a, n) in nodes.iter().enumerate() {
                    for d in 0..3 {
                        w[3 * a + d] = u[3 * n + d] + c.beta * v[3 * n + d];
                        bv += shape.b[3 * a + d] * v[3 * n + d];
                    }
                }
                let mut f = [0.0; 24];
                shape.force(c.mu, &w, &mut f);
                for (a, n) in nodes.iter().enumerate() {
                    for d in 0..3 {
                        out[3 * n + d] += f[3 * a + d]
                            - c.lambda_beta_off * shape.volume * bv * shape.b[3 * a + d];
                    }
                }
            }
        }
    }
    out
}

#[test]
fn both_row_kernels_apply_the_dense_element_matrices() {
    // 13 elements along x, graded from the tenth (shapes that change within a row, a
    // last element alone), and 14 equal ones (the last two in a four-element block).
    let graded: Vec<f64> = (0..14)
        .map(|i| 0.3 * i as f64 + if i > 9 { 0.05 * (i - 9) as f64 } else { 0.0 })
        .collect();
    // Also 27 equal ones (three eight-element blocks and three left) and 5 (fewer than
    // eight: the single kernel's portable path for a whole row).
    for x in [
        Axis::new(graded).unwrap(),
        Axis::uniform(0.0, 4.2, 14).unwrap(),
        Axis::uniform(0.0, 8.1, 27).unwrap(),
        Axis::uniform(0.0, 1.5, 5).unwrap(),
    ] {
        check_row_kernels(&model(x));
    }
}

fn check_row_kernels(model: &Model) {
    let mut kernel = ElementKernel::new(model);
    let dofs = 3 * model.grid.node_count();
    let u: Vec<f64> = (0..dofs)
        .map(|i| 1e-3 * ((i * 7919) % 101) as f64 / 101.0 - 4e-4)
        .collect();
    let v: Vec<f64> = (0..dofs)
        .map(|i| 1e-2 * ((i * 104729) % 97) as f64 / 97.0 - 5e-3)
        .collect();
    let reference = dense_forces(&kernel, &u, &v);
    let scale = reference.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
    let detected = kernel.avx2;
    for avx2 in [detected, false] {
        kernel.avx2 = avx2;
        let mut out = vec![0.0; dofs];
        kernel.add_forces(&u, Some(&v), &mut out);
        for (d, (a, b)) in out.iter().zip(&reference).enumerate() {
            assert!(
                (a - b).abs() <= 1e-12 * scale,
                "avx2 {avx2}, dof {d}: {a} vs {b}"
            );
        }
    }
    // Single precision: the dense forces of the inputs rounded to f32, against the
    // single sweep's (f32 arithmetic with AVX2, f64 on the f32 values in the portable
    // path), both paths. The forces are summed in f32 (8 elements a node, each two
    // 8-point transforms and a 3 x 3 block): measured 8e-8 to 1e-7 of the largest force
    // on these rough fields, so 1e-6 of it is the bound; an indexing error is of the
    // size of a force.
    let rounded = |x: &[f64]| x.iter().map(|&x| f64::from(x as f32)).collect::<Vec<_>>();
    let (u32s, v32s) = (rounded(&u), rounded(&v));
    let reference = dense_forces(&kernel, &u32s, &v32s);
    let plane = model.grid.x.nodes().len() * model.grid.y.nodes().len();
    let layout = |x: &[f64]| {
        let mut out = vec![0.0_f32; x.len()];
        for (d, &x) in x.iter().enumerate() {
            out[single_index(plane, d)] = x as f32;
        }
        out
    };
    let (us, vs) = (layout(&u32s), layout(&v32s));
    for avx2 in [detected, false] {
        kernel.avx2 = avx2;
        let mut out = vec![0.0_f32; dofs];
        let fields = Fields::new(us.as_ptr(), vs.as_ptr(), out.as_mut_ptr());
        // SAFETY: the three vectors hold 3 numbers per node and outlive the call.
        unsafe { kernel.sweep_single(fields, 1.0, |_| {}) };
        let worst = reference.iter().enumerate().fold(0.0_f64, |m, (d, b)| {
            m.max((f64::from(out[single_index(plane, d)]) - b).abs() / scale)
        });
        eprintln!("single, avx2 {avx2}: largest error {worst:.2e} of the largest force");
        for (d, b) in reference.iter().enumerate() {
            let a = f64::from(out[single_index(plane, d)]);
            assert!(
                (a - b).abs() <= 1e-6 * scale,
                "single, avx2 {avx2}, dof {d}: {a} vs {b}"
            );
        }
    }
}

#[test]
fn the_single_layout_is_a_permutation_within_each_node_plane() {
    let plane = 6;
    let mut seen = vec![false; 3 * plane * 4];
    for d in 0..seen.len() {
        let i = single_index(plane, d);
        assert_eq!(i / (3 * plane), d / (3 * plane), "DOF {d} left its plane");
        assert!(!seen[i], "two DOFs at {i}");
        seen[i] = true;
    }
}
