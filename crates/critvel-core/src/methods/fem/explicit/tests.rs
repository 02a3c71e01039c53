use super::*;
use crate::methods::fem::grid::Axis;
use crate::methods::fem::model::{Face, Faces, FemMaterial, VOID};
use crate::physics::soil::Material;

/// The solver of one free undamped box element dx x dy x dz (m) of Young's modulus 50 MPa,
/// Poisson's ratio `nu` and density 1900 kg/m3: the mesh's largest eigenvalue is the
/// element's, so its stable step is exact.
fn single_element(size: [f64; 3], nu: f64) -> Explicit {
    let m = Material::new(50e6, nu, 1900.0, 0.0).unwrap();
    let grid = Grid {
        x: Axis::uniform(0.0, size[0], 1).unwrap(),
        y: Axis::uniform(0.0, size[1], 1).unwrap(),
        z: Axis::uniform(0.0, size[2], 1).unwrap(),
    };
    let model = Model {
        grid,
        materials: vec![FemMaterial::undamped(m)],
        element_material: vec![0],
        faces: Faces::all(Face::Free),
    };
    Explicit::new(&model, 1.0).unwrap()
}

/// The largest ||u||_M over `steps` free steps at `ratio` times the stable step (set past
/// `set_time_step`'s check), from a rough displacement at rest (every mode excited), over
/// the initial one; NaN or infinity counts as growth.
fn free_growth(size: [f64; 3], nu: f64, ratio: f64, steps: usize) -> f64 {
    let mut s = single_element(size, nu);
    s.dt = ratio * s.stable;
    s.refresh_update();
    let u: Vec<f64> = (0..24)
        .map(|i| 1e-4 * (((i * 7919) % 13) as f64 - 6.0))
        .collect();
    s.set_displacements(&u);
    let norm = |s: &Explicit| {
        let e: f64 = (0..24).map(|d| s.mass[d / 3] * s.u[d] * s.u[d]).sum();
        if e.is_finite() {
            e.sqrt()
        } else {
            f64::INFINITY
        }
    };
    let start = norm(&s);
    let mut largest: f64 = 0.0;
    for _ in 0..steps {
        s.step(|_, _| {});
        largest = largest.max(norm(&s));
    }
    largest / start
}

/// A 12 x 4 x 5 block with void in its top two element planes (z from the surface down)
/// for x < 0.9 m, Rayleigh damped, absorbing sides and base, from a rough displacement
/// of its free DOFs.
fn block_with_void(precision: Precision) -> Explicit {
    let m = Material::new(60e6, 0.45, 1800.0, 0.0).unwrap();
    let grid = Grid {
        x: Axis::uniform(0.0, 3.6, 12).unwrap(),
        y: Axis::uniform(0.0, 1.2, 4).unwrap(),
        z: Axis::uniform(0.0, 1.5, 5).unwrap(),
    };
    let [ex, ey, ez] = grid.shape();
    let mut element_material = vec![0; ex * ey * ez];
    for k in 0..2 {
        for j in 0..ey {
            for i in 0..3 {
                element_material[grid.element(i, j, k)] = VOID;
            }
        }
    }
    let mut faces = Faces::all(Face::Absorbing);
    faces.z_min = Face::Free;
    let model = Model {
        grid,
        materials: vec![FemMaterial::with_damping_ratio(m, 0.05, 5.0, 20.0)],
        element_material,
        faces,
    };
    let mut s = Explicit::new(&model, 0.9).unwrap();
    s.set_precision(precision);
    let u: Vec<f64> = (0..s.u.len())
        .map(|d| {
            if s.fixed[d] {
                0.0
            } else {
                1e-4 * (((d * 7919) % 13) as f64 - 6.0)
            }
        })
        .collect();
    s.set_displacements(&u);
    s
}

#[test]
fn steps_without_loads_leave_the_void_alone_and_equal_those_with_a_zero_load() {
    for precision in [Precision::Double, Precision::Single] {
        let (mut loaded, mut unloaded) = (block_with_void(precision), block_with_void(precision));
        let moving: usize = unloaded.moving.iter().flatten().map(|r| r.len()).sum();
        let void_only = unloaded.mass.len() - moving;
        // The nodes of the void's 3 x 4 x 2 elements that touch no solid one: 3 x 5 x 2.
        assert_eq!(void_only, 3 * 5 * 2, "{precision:?}");
        for _ in 0..200 {
            loaded.step(|_, _| {});
            unloaded.step_holding(None, &[]);
        }
        // Bit for bit: the update of a void node changes nothing.
        assert!(
            loaded.u == unloaded.u && loaded.v == unloaded.v,
            "{precision:?}"
        );
        assert!(unloaded.u.iter().any(|&u| u != 0.0));
    }
}

#[test]
fn one_element_is_stable_1_percent_below_its_step_and_not_1_percent_above() {
    // Central differences started at rest: each mode is a cos((n + 1/2) theta) /
    // cos(theta / 2) with cos theta = 1 - dt^2 omega^2 / 2, so 1 % below the exact limit
    // 2 / omega_max ||u||_M stays within 1 / sqrt(1 - 0.99^2) = 7.09 of its start; 1 %
    // above it the top mode grows by |z| = (b + sqrt(b^2 - 4)) / 2 = 1.327 a step
    // (b = 4 x 1.01^2 - 2), 2e24 in 200 steps. A box, a nearly incompressible one
    // (lambda / mu = 249, its top mode the stiff mean dilatation) and a cube.
    let ceiling = 1.0 / (1.0 - 0.99_f64.powi(2)).sqrt();
    for (size, nu) in [
        ([0.6, 0.4, 0.25], 0.3),
        ([0.3, 0.25, 0.2], 0.498),
        ([0.5, 0.5, 0.5], 0.2),
    ] {
        let bounded = free_growth(size, nu, 0.99, 20_000);
        let grows = free_growth(size, nu, 1.01, 200);
        eprintln!(
                "{size:?}, nu = {nu}: step {:.5e} s, growth of ||u||_M {bounded:.5} at 0.99 (ceiling {ceiling:.5}), {grows:.3e} at 1.01",
                single_element(size, nu).stable_step()
            );
        assert!(bounded <= ceiling, "{size:?}: unstable below: {bounded}");
        assert!(grows > 1e6, "{size:?}: stable above the step: {grows}");
    }
}
