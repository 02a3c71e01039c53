//! Stresses and strains recovered in the hexahedra (`methods::fem::stress`) against
//! independent values: the forces the element's own stiffness produces under a uniform strain,
//! the laterally confined column under a top pressure (sigma_zz = pressure, sigma_xx = K0
//! sigma_zz with K0 = nu / (1 - nu)), and the stress under a loaded patch against Boussinesq's
//! integral (Holl's corner formula) at two depths; p, q and the octahedral strain of a tensor
//! computed by hand.

use critvel_core::analytical::rectangle_corner_vertical_stress;
use critvel_core::methods::fem::grid::{Axis, Grid};
use critvel_core::methods::fem::statics::solve_static;
use critvel_core::methods::fem::stress::{centre_strain, hooke};
use critvel_core::methods::fem::{Explicit, Face, Faces, FemMaterial, Model};
use critvel_core::physics::soil::strain::{deviator_q, mean_stress_p, octahedral_shear_strain};
use critvel_core::physics::soil::Material;

fn model(grid: Grid, material: Material, faces: Faces) -> Model {
    let count = grid.element_count();
    Model {
        grid,
        materials: vec![FemMaterial::undamped(material)],
        element_material: vec![0; count],
        faces,
    }
}

/// The nodal load (N, 3 per node) of a uniform pressure `q` (Pa, downward: +z) on the top
/// face over [0, a] x [0, b]: a quarter of each loaded face element's force to its nodes.
fn top_pressure(grid: &Grid, q: f64, a: f64, b: f64) -> Vec<f64> {
    let mut f = vec![0.0; 3 * grid.node_count()];
    let (x, y) = (grid.x.nodes(), grid.y.nodes());
    for j in 0..grid.y.elements() {
        for i in 0..grid.x.elements() {
            let centre = (0.5 * (x[i] + x[i + 1]), 0.5 * (y[j] + y[j + 1]));
            if centre.0 < a && centre.1 < b {
                let force = q * grid.x.size(i) * grid.y.size(j) / 4.0;
                for (di, dj) in [(0, 0), (1, 0), (0, 1), (1, 1)] {
                    f[3 * grid.node(i + di, j + dj, 0) + 2] += force;
                }
            }
        }
    }
    f
}

#[test]
fn a_uniformly_strained_block_carries_hookes_stress_on_its_faces() {
    // u = E x: the recovered stress is Hooke's law (to rounding), and the forces K u that the
    // element matrices (incompatible modes and projected volumetric term included) put on the
    // nodes of the face x = L sum to sigma_xj times its area: the stress the element's energy
    // holds, not only the formula applied to the strain.
    let grid = Grid {
        x: Axis::new(vec![0.0, 0.4, 0.9, 1.2]).unwrap(),
        y: Axis::new(vec![0.0, 0.3, 0.8]).unwrap(),
        z: Axis::new(vec![0.0, 0.25, 0.6, 1.0]).unwrap(),
    };
    let soil = Material::new(40e6, 0.45, 1800.0, 0.0).unwrap();
    let solver = Explicit::new(&model(grid.clone(), soil, Faces::all(Face::Free)), 0.9).unwrap();
    let e = [
        [1e-3, 2e-4, -3e-4],
        [4e-4, -5e-4, 1e-4],
        [-1e-4, 3e-4, 8e-4],
    ];
    let mut u = vec![0.0; 3 * grid.node_count()];
    for (k, &z) in grid.z.nodes().iter().enumerate() {
        for (j, &y) in grid.y.nodes().iter().enumerate() {
            for (i, &x) in grid.x.nodes().iter().enumerate() {
                let n = grid.node(i, j, k);
                for c in 0..3 {
                    u[3 * n + c] = e[c][0] * x + e[c][1] * y + e[c][2] * z;
                }
            }
        }
    }
    let (lambda, mu) = solver.element_moduli(grid.element(1, 1, 2)).unwrap();
    assert!((mu / soil.shear_modulus() - 1.0).abs() < 1e-12);
    assert!((lambda / soil.lame_lambda() - 1.0).abs() < 1e-12);
    let eps = [
        e[0][0],
        e[1][1],
        e[2][2],
        e[0][1] + e[1][0],
        e[1][2] + e[2][1],
        e[2][0] + e[0][2],
    ];
    let tr = eps[0] + eps[1] + eps[2];
    let expected = [
        lambda * tr + 2.0 * mu * eps[0],
        lambda * tr + 2.0 * mu * eps[1],
        lambda * tr + 2.0 * mu * eps[2],
        mu * eps[3],
        mu * eps[4],
        mu * eps[5],
    ];
    let scale = expected.iter().map(|s| s.abs()).fold(0.0, f64::max);
    for (i, j, k) in [(0, 0, 0), (2, 1, 2), (1, 0, 1)] {
        let s = hooke(centre_strain(&grid, &u, i, j, k), lambda, mu);
        for c in 0..6 {
            assert!((s[c] - expected[c]).abs() < 1e-10 * scale, "{c}: {s:?}");
        }
    }
    let f = solver.stiffness_times(&u);
    let ix = grid.x.elements();
    let mut face = [0.0; 3];
    for k in 0..grid.z.nodes().len() {
        for j in 0..grid.y.nodes().len() {
            let n = grid.node(ix, j, k);
            for c in 0..3 {
                face[c] += f[3 * n + c];
            }
        }
    }
    let area = 0.8 * 1.0;
    // sigma_xx, sigma_yx, sigma_zx on the face of normal x.
    let traction = [expected[0], expected[3], expected[5]];
    for c in 0..3 {
        assert!(
            (face[c] - traction[c] * area).abs() < 1e-9 * scale * area,
            "{c}: {} vs {}",
            face[c],
            traction[c] * area
        );
    }
}

#[test]
fn a_confined_column_under_a_top_pressure_gives_the_pressure_and_k0() {
    // Rollers on the four sides, a fixed base, a uniform pressure on the top: sigma_zz = -q
    // (tension positive) and sigma_xx = sigma_yy = K0 sigma_zz with K0 = nu / (1 - nu), at
    // every depth.
    let nu = 0.35;
    let q = 50e3;
    let grid = Grid {
        x: Axis::uniform(0.0, 1.0, 2).unwrap(),
        y: Axis::uniform(0.0, 1.0, 2).unwrap(),
        z: Axis::graded(0.0, 1.0, 0.25, 4.0, 1.2, 1.0).unwrap(),
    };
    let faces = Faces {
        x_min: Face::Roller,
        x_max: Face::Roller,
        y_min: Face::Roller,
        y_max: Face::Roller,
        z_min: Face::Free,
        z_max: Face::Fixed,
    };
    let soil = Material::new(30e6, nu, 1900.0, 0.0).unwrap();
    let solver = Explicit::new(&model(grid.clone(), soil, faces), 0.9).unwrap();
    let load = top_pressure(&grid, q, 1.0, 1.0);
    let s = solve_static(&solver, &load, 1e-12, 10_000).unwrap();
    let k0 = nu / (1.0 - nu);
    for k in 0..grid.z.elements() {
        let e = grid.element(1, 0, k);
        let (lambda, mu) = solver.element_moduli(e).unwrap();
        let sigma = hooke(centre_strain(&grid, &s.displacement, 1, 0, k), lambda, mu);
        // 1 %: the bound; the confined column is uniform, so the elements are exact
        // and the solver's residual 1e-12 is all that separates them.
        assert!((-sigma[2] / q - 1.0).abs() < 1e-2, "k {k}: {sigma:?}");
        assert!(
            (sigma[0] / sigma[2] - k0).abs() < 1e-2 * k0,
            "k {k}: {sigma:?}"
        );
        assert!(
            (sigma[1] / sigma[2] - k0).abs() < 1e-2 * k0,
            "k {k}: {sigma:?}"
        );
        let p = mean_stress_p(sigma);
        assert!((p / (q * (1.0 + 2.0 * k0) / 3.0) - 1.0).abs() < 1e-2, "{p}");
    }
}

#[test]
fn the_stress_under_a_loaded_patch_follows_boussinesq_at_two_depths() {
    // A quarter model (rollers on the symmetry planes x = 0 and y = 0, fixed far sides and
    // base 10 m away) of a 1 m x 1 m patch under q; 0.1 m elements near the patch, graded by
    // 1.25. The vertical stress at the centres of the elements under the patch's centre, at
    // depths 0.55 m and 1.05 m, against the integral of Boussinesq's point-load stress over
    // the patch (Holl's corner formula summed over the four rectangles the point divides the
    // patch into).
    let q = 100e3;
    let plan = Axis::graded(0.0, 1.5, 0.1, 10.0, 1.25, 2.0).unwrap();
    let grid = Grid {
        x: plan.clone(),
        y: plan,
        z: Axis::graded(0.0, 1.5, 0.1, 10.0, 1.25, 2.0).unwrap(),
    };
    let faces = Faces {
        x_min: Face::Roller,
        x_max: Face::Fixed,
        y_min: Face::Roller,
        y_max: Face::Fixed,
        z_min: Face::Free,
        z_max: Face::Fixed,
    };
    let soil = Material::new(50e6, 0.3, 1900.0, 0.0).unwrap();
    let solver = Explicit::new(&model(grid.clone(), soil, faces), 0.9).unwrap();
    let load = top_pressure(&grid, q, 0.5, 0.5);
    let s = solve_static(&solver, &load, 1e-10, 20_000).unwrap();
    let (lambda, mu) = solver.element_moduli(0).unwrap();
    let z = grid.z.nodes();
    for depth in [0.55, 1.05] {
        let k = (0..grid.z.elements())
            .find(|&k| (0.5 * (z[k] + z[k + 1]) - depth).abs() < 1e-9)
            .unwrap();
        let sigma = hooke(centre_strain(&grid, &s.displacement, 0, 0, k), lambda, mu);
        // The element centre (0.05, 0.05): four corner rectangles of the full patch.
        let (x, y) = (0.05, 0.05);
        let exact: f64 = [
            (0.5 + x, 0.5 + y),
            (0.5 - x, 0.5 + y),
            (0.5 + x, 0.5 - y),
            (0.5 - x, 0.5 - y),
        ]
        .iter()
        .map(|&(a, b)| rectangle_corner_vertical_stress(q, a, b, depth))
        .sum();
        // 3 %: the bound (measured -0.3 % at 0.55 m and -0.9 % at 1.05 m: the far
        // boundaries at 10 m and the mesh stay well below it).
        assert!(
            (-sigma[2] / exact - 1.0).abs() < 0.03,
            "depth {depth}: {} vs {exact}",
            -sigma[2]
        );
    }
}

#[test]
fn p_q_and_the_octahedral_strain_of_a_tensor_by_hand() {
    // sigma (tension positive) = [-100, -40, -60, 10, 0, -20] kPa: p = 200/3 kPa;
    // q^2 = ((60^2 + 20^2 + 40^2) / 2 + 3 (10^2 + 20^2)) kPa^2 = 4300 kPa^2.
    let s = [-100e3, -40e3, -60e3, 10e3, 0.0, -20e3];
    assert!((mean_stress_p(s) - 200e3 / 3.0).abs() < 1e-12 * 1e5);
    assert!((deviator_q(s) - 4300e6_f64.sqrt()).abs() < 1e-12 * 1e5);
    // e = [1, -2, 0.5, 3, -1, 2] x 1e-4: (2/3) sqrt(3^2 + 2.5^2 + 0.5^2 + 1.5 (9 + 1 + 4)) e-4
    // = (2/3) sqrt(36.5) e-4.
    let e = [1e-4, -2e-4, 0.5e-4, 3e-4, -1e-4, 2e-4];
    let exact = 2.0 / 3.0 * 36.5_f64.sqrt() * 1e-4;
    assert!((octahedral_shear_strain(e) - exact).abs() < 1e-12 * exact);
}
