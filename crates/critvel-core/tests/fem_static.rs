//! Static surface settlement of a layered block under a patch load: the finite-element model
//! (matrix-free stiffness, conjugate gradients) against an independent solution of the same
//! problem from the thin-layer method of the semi-analytical model.
//!
//! The block is a quarter model, 0 <= x <= L, 0 <= y <= L, two layers on a rigid bonded base,
//! rollers on the four sides (each a symmetry plane), a uniform pressure q on the corner patch
//! [0, a] x [0, a] (a 2a x 2a patch of the full, periodic problem). With rollers on the sides
//! the exact solution is a double cosine series: the load
//! p(x, y) = sum_mn P_mn cos(k_m x) cos(k_n y), k_m = m pi / L, gives the surface settlement
//! u(x, y) = sum_mn U(k_mn) P_mn cos(k_m x) cos(k_n y), with U(k) the static surface compliance
//! of the layered stratum on a rigid base at k = sqrt(k_m^2 + k_n^2) (thin-layer model, checked
//! against the oedometer and the 1D rod in its own tests; U(0) = sum h / M).

use critvel_core::methods::fem::explicit::{Explicit, Face, Faces, FemMaterial, Model};
use critvel_core::methods::fem::grid::{Axis, Grid};
use critvel_core::methods::fem::statics::solve_static;
use critvel_core::physics::soil::thin_layer::{Base, ThinLayerSoil};
use critvel_core::physics::soil::{Layer, Material, Profile};

const L: f64 = 10.0;
const A: f64 = 1.0;
const Q: f64 = 100e3;

#[test]
fn layered_block_under_a_patch_matches_the_thin_layer_series() {
    let top = Material::new(20e6, 0.3, 1900.0, 0.0).unwrap();
    let bottom = Material::new(60e6, 0.35, 2000.0, 0.0).unwrap();
    let (h1, h2) = (2.0, 3.0);

    // Finite elements: 0.125 m under and around the patch, graded by 1.2 beyond.
    let h = 0.125;
    let plan = Axis::graded(0.0, 2.0, h, L, 1.2, f64::INFINITY).unwrap();
    let mut z_nodes: Vec<f64> = Axis::graded(0.0, 1.0, h, h1, 1.2, f64::INFINITY)
        .unwrap()
        .nodes()
        .to_vec();
    let deep = Axis::graded(h1, 0.0, 0.2, h2, 1.2, f64::INFINITY).unwrap();
    z_nodes.extend(&deep.nodes()[1..]);
    let grid = Grid {
        x: plan.clone(),
        y: plan.clone(),
        z: Axis::new(z_nodes).unwrap(),
    };
    let [ex, ey, ez] = grid.shape();
    let mut element_material = vec![0u16; grid.element_count()];
    for k in 0..ez {
        let mid = 0.5 * (grid.z.nodes()[k] + grid.z.nodes()[k + 1]);
        if mid > h1 {
            for j in 0..ey {
                for i in 0..ex {
                    element_material[grid.element(i, j, k)] = 1;
                }
            }
        }
    }
    let model = Model {
        grid: grid.clone(),
        materials: vec![FemMaterial::undamped(top), FemMaterial::undamped(bottom)],
        element_material,
        faces: Faces {
            x_min: Face::Roller,
            x_max: Face::Roller,
            y_min: Face::Roller,
            y_max: Face::Roller,
            z_min: Face::Free,
            z_max: Face::Fixed,
        },
    };
    let solver = Explicit::new(&model, 1.0).unwrap();
    // Consistent nodal forces of the pressure: a quarter of q x area per face node.
    let mut load = vec![0.0; 3 * grid.node_count()];
    for j in 0..ey {
        for i in 0..ex {
            let (x1, y1) = (grid.x.nodes()[i + 1], grid.y.nodes()[j + 1]);
            if x1 > A + 1e-9 || y1 > A + 1e-9 {
                continue;
            }
            let area = grid.x.size(i) * grid.y.size(j);
            for (di, dj) in [(0, 0), (1, 0), (0, 1), (1, 1)] {
                load[3 * grid.node(i + di, j + dj, 0) + 2] += 0.25 * Q * area;
            }
        }
    }
    let sol = solve_static(&solver, &load, 1e-9, 20_000).unwrap();
    let fe = |x: f64| {
        let i = grid
            .x
            .nodes()
            .iter()
            .position(|&v| (v - x).abs() < 1e-9)
            .unwrap();
        sol.displacement[3 * grid.node(i, 0, 0) + 2]
    };

    // The series with the thin-layer stratum on a rigid base.
    let profile = Profile::new(
        vec![
            Layer::new(h1, top).unwrap(),
            Layer::new(h2, bottom).unwrap(),
        ],
        bottom,
    );
    let stratum = ThinLayerSoil::with_base(&profile, Base::Rigid, 16.0).unwrap();
    let terms = 160;
    let k = |m: usize| m as f64 * std::f64::consts::PI / L;
    // Load coefficients per axis: c_0 = a / L, c_m = 2 sin(k_m a) / (k_m L).
    let c = |m: usize| {
        if m == 0 {
            A / L
        } else {
            2.0 * (k(m) * A).sin() / (k(m) * L)
        }
    };
    let series = |x: f64| {
        let mut sum = 0.0;
        for m in 0..terms {
            for n in 0..terms {
                let kk = (k(m).powi(2) + k(n).powi(2)).sqrt();
                let u = stratum.surface_displacement(kk, 0.0).re;
                sum += Q * c(m) * c(n) * u * (k(m) * x).cos();
            }
        }
        sum
    };
    for x in [0.0, 0.5, 1.5, 2.0] {
        let (a, b) = (fe(x), series(x));
        eprintln!(
            "x = {x} m: FE {a:.5e} m, thin-layer series {b:.5e} m ({:+.2} %)",
            100.0 * (a / b - 1.0)
        );
        assert!((a / b - 1.0).abs() < 0.02, "x = {x}: {a} vs {b}");
    }
    eprintln!(
        "CG iterations {}, residual {:.1e}",
        sol.iterations, sol.residual
    );
}

#[test]
fn self_weight_of_a_confined_column_with_a_rigid_plate_matches_the_oedometer() {
    // A 1 m x 1 m column, 6 m deep, rollers on the four sides (laterally confined), fixed
    // base, the top nodes one rigid plate carrying 10 kN more: the settlement of the top is
    // rho g H^2 / (2 M) + q H / M with M = lambda + 2 mu the constrained modulus.
    use critvel_core::methods::fem::vehicle::GRAVITY;
    let soil = Material::new(30e6, 0.45, 1800.0, 0.0).unwrap();
    let (h, width) = (6.0, 1.0);
    let grid = Grid {
        x: Axis::uniform(0.0, width, 2).unwrap(),
        y: Axis::uniform(0.0, width, 2).unwrap(),
        z: Axis::uniform(0.0, h, 12).unwrap(),
    };
    let n = grid.element_count();
    let model = Model {
        grid: grid.clone(),
        materials: vec![FemMaterial::undamped(soil)],
        element_material: vec![0; n],
        faces: Faces {
            x_min: Face::Roller,
            x_max: Face::Roller,
            y_min: Face::Roller,
            y_max: Face::Roller,
            z_min: Face::Free,
            z_max: Face::Fixed,
        },
    };
    let mut explicit = Explicit::new(&model, 0.9).unwrap();
    let top: Vec<usize> = (0..3)
        .flat_map(|j| (0..3).map(move |i| (i, j)))
        .map(|(i, j)| grid.node(i, j, 0))
        .collect();
    let plate = explicit.add_rigid_body(top.clone()).unwrap();
    let extra = 10e3;
    let mut load: Vec<f64> = explicit
        .masses()
        .iter()
        .flat_map(|&m| [0.0, 0.0, m * GRAVITY])
        .collect();
    load[3 * explicit.body_nodes(plate)[0] + 2] += extra;
    let s = solve_static(&explicit, &load, 1e-10, 10_000).unwrap();
    let m = soil.lame_lambda() + 2.0 * soil.shear_modulus();
    let exact = soil.density * GRAVITY * h * h / (2.0 * m) + extra / (width * width) * h / m;
    let corners: Vec<f64> = top.iter().map(|&n| s.displacement[3 * n + 2]).collect();
    eprintln!(
        "top settlement {:.6e} m (all plate nodes equal: {}), oedometer {exact:.6e} m, {} iterations",
        corners[0],
        corners.iter().all(|&u| u == corners[0]),
        s.iterations
    );
    assert!(
        corners.iter().all(|&u| u == corners[0]),
        "the plate is rigid"
    );
    // Linear elements are exact for the linear part; the quadratic self-weight part is
    // nodally exact in 1D too.
    assert!(
        (corners[0] / exact - 1.0).abs() < 1e-6,
        "{} vs {exact}",
        corners[0]
    );
}
