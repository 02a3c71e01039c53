//! Static checks of the finite-element model (matrix-free stiffness, conjugate gradients):
//! the surface settlement of layered blocks under a patch load against an independent
//! solution of the same problem from the thin-layer method of the semi-analytical model (also
//! at Ledsgård's nu = 0.498: no volumetric locking), a cantilever in bending against
//! Timoshenko (no shear locking), and self-weight against the oedometer.
//!
//! The blocks are quarter models, 0 <= x, y <= L, layers on a rigid bonded base, rollers on
//! the four sides (each a symmetry plane), a uniform pressure on the corner patch (a quarter
//! of a patch of the full, periodic problem); `periodic_block` gives the series.

use critvel_core::methods::fem::grid::{Axis, Grid};
use critvel_core::methods::fem::statics::solve_static;
use critvel_core::methods::fem::{Explicit, Face, Faces, FemMaterial, Model};
use critvel_core::physics::soil::thin_layer::{Base, ThinLayerSoil};
use critvel_core::physics::soil::{Layer, Material, Profile};

/// A layer of the block: thickness (m), material, element size in depth (m).
type BlockLayer = (f64, Material, f64);

/// The static surface settlement (m) along y = 0 at the `x` given, finite elements and the
/// thin-layer series, of a quarter block L x L on a rigid base with rollers on its sides
/// under the pressure `q` (Pa) on the patch [0, a] x [0, b]; plan elements `h` (m) over
/// `fine` (m), graded by 1.2 beyond (at most 2 m).
#[allow(clippy::too_many_arguments)]
fn periodic_block(
    layers: &[BlockLayer],
    l: f64,
    (a, b): (f64, f64),
    q: f64,
    h: f64,
    fine: f64,
    x: &[f64],
    terms: usize,
) -> Vec<(f64, f64)> {
    let plan = Axis::graded(0.0, fine, h, l, 1.2, 2.0).unwrap();
    let mut z_nodes = vec![0.0];
    for &(t, _, size) in layers {
        let top = *z_nodes.last().unwrap();
        let n = (t / size - 1e-9).ceil() as usize;
        z_nodes.extend((1..=n).map(|i| top + t * i as f64 / n as f64));
    }
    let grid = Grid {
        x: plan.clone(),
        y: plan,
        z: Axis::new(z_nodes).unwrap(),
    };
    let [ex, ey, ez] = grid.shape();
    let mut element_material = vec![0u16; grid.element_count()];
    for k in 0..ez {
        let mid = 0.5 * (grid.z.nodes()[k] + grid.z.nodes()[k + 1]);
        let mut top = 0.0;
        let layer = layers
            .iter()
            .position(|&(t, _, _)| {
                top += t;
                mid < top
            })
            .unwrap();
        for j in 0..ey {
            for i in 0..ex {
                element_material[grid.element(i, j, k)] = layer as u16;
            }
        }
    }
    let model = Model {
        grid: grid.clone(),
        materials: layers
            .iter()
            .map(|&(_, m, _)| FemMaterial::undamped(m))
            .collect(),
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
            if x1 > a + 1e-9 || y1 > b + 1e-9 {
                continue;
            }
            let area = grid.x.size(i) * grid.y.size(j);
            for (di, dj) in [(0, 0), (1, 0), (0, 1), (1, 1)] {
                load[3 * grid.node(i + di, j + dj, 0) + 2] += 0.25 * q * area;
            }
        }
    }
    let sol = solve_static(&solver, &load, 1e-9, 50_000).unwrap();
    eprintln!(
        "{} elements, CG iterations {}, residual {:.1e}",
        grid.element_count(),
        sol.iterations,
        sol.residual
    );

    // The exact solution with rollers on the sides is a double cosine series: the load
    // p(x, y) = sum_mn P_mn cos(k_m x) cos(k_n y), k_m = m pi / L, gives the settlement
    // u = sum_mn U(k_mn) P_mn cos(k_m x) cos(k_n y), with U(k) the static surface compliance
    // of the layered stratum on a rigid base at k = sqrt(k_m^2 + k_n^2) (thin-layer model,
    // checked against the oedometer and the 1D rod in its own tests; U(0) = sum h / M).
    let profile = Profile::new(
        layers
            .iter()
            .map(|&(t, m, _)| Layer::new(t, m).unwrap())
            .collect(),
        layers.last().unwrap().1,
    );
    let stratum = ThinLayerSoil::with_base(&profile, Base::Rigid, 16.0).unwrap();
    let k = |m: usize| m as f64 * std::f64::consts::PI / l;
    // Load coefficients per axis: c_0 = a / L, c_m = 2 sin(k_m a) / (k_m L).
    let c = |m: usize, a: f64| {
        if m == 0 {
            a / l
        } else {
            2.0 * (k(m) * a).sin() / (k(m) * l)
        }
    };
    let compliance: Vec<Vec<f64>> = (0..terms)
        .map(|m| {
            (0..terms)
                .map(|n| {
                    let kk = (k(m).powi(2) + k(n).powi(2)).sqrt();
                    stratum.surface_displacement(kk, 0.0).re
                })
                .collect()
        })
        .collect();
    x.iter()
        .map(|&x| {
            let i = grid
                .x
                .nodes()
                .iter()
                .position(|&v| (v - x).abs() < 1e-9)
                .unwrap();
            let fe = sol.displacement[3 * grid.node(i, 0, 0) + 2];
            let mut series = 0.0;
            for (m, row) in compliance.iter().enumerate() {
                for (n, u) in row.iter().enumerate() {
                    series += q * c(m, a) * c(n, b) * u * (k(m) * x).cos();
                }
            }
            eprintln!(
                "x = {x} m: FE {fe:.5e} m, thin-layer series {series:.5e} m ({:+.2} %)",
                100.0 * (fe / series - 1.0)
            );
            (fe, series)
        })
        .collect()
}

#[test]
fn layered_block_under_a_patch_matches_the_thin_layer_series() {
    // Two layers, 2 m and 3 m, a 2 m x 2 m patch (a quarter of it on the model), 0.125 m
    // elements under and around it.
    let top = Material::new(20e6, 0.3, 1900.0, 0.0).unwrap();
    let bottom = Material::new(60e6, 0.35, 2000.0, 0.0).unwrap();
    let layers = [(2.0, top, 0.125), (3.0, bottom, 0.2)];
    let points = periodic_block(
        &layers,
        10.0,
        (1.0, 1.0),
        100e3,
        0.125,
        2.0,
        &[0.0, 0.5, 1.5, 2.0],
        160,
    );
    for (x, (fe, series)) in [0.0, 0.5, 1.5, 2.0].iter().zip(points) {
        assert!(
            (fe / series - 1.0).abs() < 0.02,
            "x = {x}: {fe} vs {series}"
        );
    }
}

#[test]
fn nearly_incompressible_ledsgard_ground_under_a_sleeper_patch_does_not_lock() {
    // The Ledsgård ground of the cross-check (docs/validation.md): 0.4 m ballast, the 430 MPa
    // embankment over the crust, organic and marine clays (nu 0.491-0.498, lambda / mu up to
    // 250), a rigid base 15 m down, the track's element sizes (0.25 m in plan, 0.2-0.6 m in
    // depth), and 185 kN (an axle) on a 1 m x 2.5 m patch. An element that locked would be
    // several times too stiff; the thesis' 0.6 m soil elements stay within 1 % here.
    let m = |e: f64, nu: f64, rho: f64| Material::new(e, nu, rho, 0.0).unwrap();
    let layers = [
        (0.4, m(124e6, 0.3, 1800.0), 0.2),
        (0.5, m(430e6, 0.3, 1900.0), 0.25),
        (1.0, m(20e6, 0.491, 1500.0), 0.5),
        (3.0, m(6e6, 0.498, 1250.0), 0.6),
        (10.1, m(24.5e6, 0.498, 1470.0), 0.6),
    ];
    let (a, b) = (0.5, 1.25);
    let points = periodic_block(
        &layers,
        30.0,
        (a, b),
        185e3 / (4.0 * a * b),
        0.25,
        2.0,
        &[0.0, 1.0],
        180,
    );
    for (x, (fe, series)) in [0.0, 1.0].iter().zip(points) {
        assert!(
            (fe / series - 1.0).abs() < 0.015,
            "x = {x}: {fe} vs {series}"
        );
    }
}

#[test]
fn cantilever_two_elements_thick_bends_as_timoshenko_predicts() {
    // A stiff layer in bending (ballast, embankment, slab) is one to four elements thick: a
    // cantilever 3 m long, 0.4 m deep, in plane strain (rollers on both y faces), clamped at
    // x = 0, a shear load P at the free end. Timoshenko: P L^3 / (3 E' I) + P L / (k G A),
    // E' = E / (1 - nu^2), k = 5/6. The B-bar brick is 12-50 % too stiff at length /
    // thickness 1.5-3 (parasitic shear) and 33 % too soft as one long thin element (20 x 1);
    // with the incompatible modes 0.3-2 % (the clamped root also restrains the Poisson
    // contraction, which Timoshenko's formula ignores). Nearly incompressible (nu 0.4999) two
    // elements thick it stays 7.7 % stiff (2.5 % with 16 through the thickness): the limit
    // there is 10 %.
    let (l, d, p) = (3.0, 0.4, 1e3);
    for (nu, nx, nz, limit) in [
        (0.3, 10, 2, 0.03),
        (0.3, 10, 4, 0.03),
        (0.3, 5, 1, 0.03),
        (0.3, 20, 1, 0.03),
        (0.2, 15, 2, 0.03),
        (0.4999, 10, 2, 0.10),
    ] {
        let material = Material::new(30e9, nu, 2400.0, 0.0).unwrap();
        let grid = Grid {
            x: Axis::uniform(0.0, l, nx).unwrap(),
            y: Axis::uniform(0.0, 1.0, 1).unwrap(),
            z: Axis::uniform(0.0, d, nz).unwrap(),
        };
        let model = Model {
            grid: grid.clone(),
            materials: vec![FemMaterial::undamped(material)],
            element_material: vec![0; grid.element_count()],
            faces: Faces {
                x_min: Face::Fixed,
                x_max: Face::Free,
                y_min: Face::Roller,
                y_max: Face::Roller,
                z_min: Face::Free,
                z_max: Face::Free,
            },
        };
        let solver = Explicit::new(&model, 1.0).unwrap();
        let mut load = vec![0.0; 3 * grid.node_count()];
        let mut tip = Vec::new();
        for k in 0..=nz {
            for j in 0..2 {
                let n = grid.node(nx, j, k);
                let weight = if k == 0 || k == nz { 0.5 } else { 1.0 } / nz as f64;
                load[3 * n + 2] += 0.5 * p * weight;
                tip.push(n);
            }
        }
        let sol = solve_static(&solver, &load, 1e-12, 50_000).unwrap();
        let fe = tip
            .iter()
            .map(|&n| sol.displacement[3 * n + 2])
            .sum::<f64>()
            / tip.len() as f64;
        let (e, g) = (material.youngs_modulus, material.shear_modulus());
        let inertia = d.powi(3) / 12.0;
        let exact =
            p * l.powi(3) / (3.0 * e / (1.0 - nu * nu) * inertia) + p * l / (5.0 / 6.0 * g * d);
        eprintln!(
            "nu {nu}, {nx} x {nz} elements (length / thickness {:.2}): tip {fe:.5e} m, Timoshenko {exact:.5e} m ({:+.2} %)",
            (l / nx as f64) / (d / nz as f64),
            100.0 * (fe / exact - 1.0)
        );
        assert!(
            (fe / exact - 1.0).abs() < limit,
            "{nu} {nx} {nz}: {fe} vs {exact}"
        );
    }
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
