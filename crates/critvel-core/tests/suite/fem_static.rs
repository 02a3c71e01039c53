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

/// A quarter block L x L of `layers` on a rigid bonded base with rollers on its four sides;
/// plan elements `h` (m) over `fine` (m), graded by 1.2 beyond (at most 2 m).
fn block(layers: &[BlockLayer], l: f64, h: f64, fine: f64) -> Model {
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
    Model {
        grid,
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
    }
}

/// The thin-layer model of `layers` on a rigid base: its static surface compliance U(k)
/// (checked against the oedometer and the 1D rod in its own tests; U(0) = sum h / M).
fn stratum(layers: &[BlockLayer]) -> ThinLayerSoil {
    let profile = Profile::new(
        layers
            .iter()
            .map(|&(t, m, _)| Layer::new(t, m).unwrap())
            .collect(),
        layers.last().unwrap().1,
    );
    ThinLayerSoil::with_base(&profile, Base::Rigid, 16.0).unwrap()
}

/// The coefficient of cos(k_m x), k_m = m pi / L, in the cosine series of the indicator of
/// [x0, x1] on [0, L]: (x1 - x0) / L for m = 0, 2 (sin k_m x1 - sin k_m x0) / (k_m L) else.
fn cosine_coefficient(m: usize, x0: f64, x1: f64, l: f64) -> f64 {
    if m == 0 {
        (x1 - x0) / l
    } else {
        let k = m as f64 * std::f64::consts::PI / l;
        2.0 * ((k * x1).sin() - (k * x0).sin()) / (k * l)
    }
}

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
    let model = block(layers, l, h, fine);
    let grid = model.grid.clone();
    let [ex, ey, _] = grid.shape();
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
    // of the layered stratum on a rigid base at k = sqrt(k_m^2 + k_n^2).
    let stratum = stratum(layers);
    let k = |m: usize| m as f64 * std::f64::consts::PI / l;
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
                    series += q
                        * cosine_coefficient(m, 0.0, a, l)
                        * cosine_coefficient(n, 0.0, b, l)
                        * u
                        * (k(m) * x).cos();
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

/// The static stiffness (N/m of the quarter) of a rigid plate [0, a] x [0, b] bonded to the
/// surface of the periodic quarter block of `layers`, by the subregion (flexibility) method
/// on the thin-layer series: the plate cut into `na` x `nb` cells, the mean settlement of cell
/// i under a unit pressure on cell j summed from the double cosine series (`terms` per axis,
/// U(k) interpolated in log k from a table), and the cell pressures that give every cell the
/// same settlement. Independent of the finite elements (no mesh, no rigid body). Also the
/// stiffness of the same force spread uniformly (a flexible plate), by its mean settlement.
fn rigid_plate_series(
    layers: &[BlockLayer],
    l: f64,
    (a, b): (f64, f64),
    (na, nb): (usize, usize),
    terms: usize,
) -> (f64, f64) {
    let stratum = stratum(layers);
    let pi = std::f64::consts::PI;
    // U(k) on a log grid from k_1 to beyond k_max sqrt 2, interpolated linearly in log k.
    let (k_lo, k_hi) = (pi / l, 1.5 * terms as f64 * pi / l);
    let table_n = 4000;
    let table: Vec<f64> = (0..=table_n)
        .map(|i| {
            let k = k_lo * (k_hi / k_lo).powf(i as f64 / table_n as f64);
            stratum.surface_displacement(k, 0.0).re
        })
        .collect();
    let compliance = |k: f64| -> f64 {
        if k == 0.0 {
            return stratum.surface_displacement(0.0, 0.0).re;
        }
        let t = (k / k_lo).ln() / (k_hi / k_lo).ln() * table_n as f64;
        let i = (t.floor() as usize).min(table_n - 1);
        let f = t - i as f64;
        table[i] * (1.0 - f) + table[i + 1] * f
    };
    let u: Vec<Vec<f64>> = (0..terms)
        .map(|m| {
            (0..terms)
                .map(|n| compliance(pi / l * ((m * m + n * n) as f64).sqrt()))
                .collect()
        })
        .collect();
    // Per axis and cell: the cosine coefficients of the cell's indicator, and the mean of
    // cos(k_m x) over the cell (c_m L / (2 width), or 1 for m = 0).
    let axis = |len: f64, cells: usize| -> (Vec<Vec<f64>>, Vec<Vec<f64>>) {
        let w = len / cells as f64;
        let coefficient: Vec<Vec<f64>> = (0..cells)
            .map(|c| {
                (0..terms)
                    .map(|m| cosine_coefficient(m, c as f64 * w, (c + 1) as f64 * w, l))
                    .collect()
            })
            .collect();
        let mean = coefficient
            .iter()
            .map(|row| {
                row.iter()
                    .enumerate()
                    .map(|(m, &c)| if m == 0 { 1.0 } else { c * l / (2.0 * w) })
                    .collect()
            })
            .collect();
        (coefficient, mean)
    };
    let (cx, mx) = axis(a, na);
    let (cy, my) = axis(b, nb);
    let cells: Vec<(usize, usize)> = (0..na).flat_map(|i| (0..nb).map(move |j| (i, j))).collect();
    let n = cells.len();
    // F p = 1 (unit settlement): F_rc = sum_m cx_m mx_m sum_n U_mn cy_n my_n, the inner sum
    // once per pair of cells across (iy, jy) and m.
    let inner: Vec<Vec<f64>> = (0..nb * nb)
        .map(|pair| {
            let (iy, jy) = (pair / nb, pair % nb);
            u.iter()
                .map(|row| {
                    row.iter()
                        .enumerate()
                        .map(|(k, &uk)| uk * cy[jy][k] * my[iy][k])
                        .sum()
                })
                .collect()
        })
        .collect();
    let mut f = vec![vec![0.0; n + 1]; n];
    for (r, &(ix, iy)) in cells.iter().enumerate() {
        for (c, &(jx, jy)) in cells.iter().enumerate() {
            let g = &inner[iy * nb + jy];
            f[r][c] = (0..terms).map(|m| cx[jx][m] * mx[ix][m] * g[m]).sum();
        }
        f[r][n] = 1.0;
    }
    // The flexible plate: unit total force uniform over the cells, mean settlement.
    let cell_area = a / na as f64 * b / nb as f64;
    let uniform = 1.0 / (n as f64 * cell_area);
    let flexible_mean: f64 = f
        .iter()
        .map(|row| row[..n].iter().sum::<f64>())
        .sum::<f64>()
        * uniform
        / n as f64;
    // Gaussian elimination with partial pivoting.
    for col in 0..n {
        let pivot = (col..n)
            .max_by(|&p, &q| f[p][col].abs().total_cmp(&f[q][col].abs()))
            .unwrap();
        f.swap(col, pivot);
        let (done, rest) = f.split_at_mut(col + 1);
        let pivot_row = &done[col];
        for row in rest.iter_mut() {
            let factor = row[col] / pivot_row[col];
            for (x, &p) in row[col..].iter_mut().zip(&pivot_row[col..]) {
                *x -= factor * p;
            }
        }
    }
    let mut p = vec![0.0; n];
    for row in (0..n).rev() {
        let rest: f64 = (row + 1..n).map(|k| f[row][k] * p[k]).sum();
        p[row] = (f[row][n] - rest) / f[row][row];
    }
    (p.iter().sum::<f64>() * cell_area, 1.0 / flexible_mean)
}

#[test]
fn rigid_sleeper_on_the_ledsgard_ground_matches_the_rigid_plate_series() {
    // A free-sided embedded sleeper (docs/fem.md "The sleepers' sides") rests on the ballast
    // as a rigid plate bonded to it: here a quarter of a 0.3 m x 2.5 m sleeper (the symmetry
    // planes under its centre) on the 0.3 m of ballast below a sleeper, the embankment and
    // the clays of Ledsgård down to a rigid base 15 m below the ballast's top. The finite
    // elements' plate is a rigid body of the surface nodes ([`Explicit::add_rigid_body`],
    // as a sleeper's), against the subregion solution on the thin-layer series; and the
    // plate against the same load spread uniformly (the flexible sleeper), whose mean
    // settlement it must undercut by the rigid footing's few to 20 per cent.
    let m = |e: f64, nu: f64, rho: f64| Material::new(e, nu, rho, 0.0).unwrap();
    let layers = [
        (0.3, m(124e6, 0.4, 1800.0), 0.05),
        (0.5, m(430e6, 0.3, 1900.0), 0.1),
        (1.0, m(20e6, 0.491, 1500.0), 0.25),
        (3.0, m(6e6, 0.498, 1250.0), 0.5),
        (10.0, m(24.5e6, 0.498, 1470.0), 1.0),
    ];
    let (l, a, b) = (8.0, 0.15, 1.25);
    let force = 20e3; // N on the quarter plate
                      // The finite elements and the series at two cell sizes are independent: side by side.
    let finite_elements = || {
        let model = block(&layers, l, 0.05, 1.6);
        let grid = model.grid.clone();
        let mut fe = Explicit::new(&model, 1.0).unwrap();
        let on_plate = |v: f64, len: f64| v <= len + 1e-9;
        let plate: Vec<usize> = (0..grid.y.nodes().len())
            .flat_map(|j| (0..grid.x.nodes().len()).map(move |i| (i, j)))
            .filter(|&(i, j)| on_plate(grid.x.nodes()[i], a) && on_plate(grid.y.nodes()[j], b))
            .map(|(i, j)| grid.node(i, j, 0))
            .collect();
        let body = fe.add_rigid_body(plate).unwrap();
        let mut load = vec![0.0; 3 * grid.node_count()];
        let seat = 3 * fe.constraints().body_nodes(body)[0] + 2;
        load[seat] = force;
        // The plate's settlement to 1e-5 or better: a relative residual of 1e-7.
        let s = solve_static(&fe, &load, 1e-7, 50_000).unwrap();
        (force / s.displacement[seat], s.iterations)
    };
    let series = |cells: (usize, usize)| rigid_plate_series(&layers, l, (a, b), cells, 420);
    let ((fe_stiffness, iterations), ((coarse, _), (fine, flexible))) =
        rayon::join(finite_elements, || {
            rayon::join(|| series((3, 13)), || series((6, 25)))
        });
    eprintln!(
        "rigid plate: FE {fe_stiffness:.5e} N/m ({} CG iterations), series {coarse:.5e} (3 x 13 cells) / {fine:.5e} (6 x 25): FE {:+.2} %; flexible load {flexible:.5e} N/m (rigid / flexible {:.3})",
        iterations,
        100.0 * (fe_stiffness / fine - 1.0),
        fine / flexible
    );
    // The subregion solution converges as the cells refine (its piecewise-constant
    // pressures approach the edge singularity): two cell sizes bound its error.
    let spread = (fine / coarse - 1.0).abs();
    assert!(spread < 0.01, "series not converged: {coarse} vs {fine}");
    // The finite elements' plate is a little stiffer: the shape functions of the elements
    // beside it carry its edge displacement half an element further (h / 2a = 1/6 wider
    // across, 1/50 along), a bias of order h that vanishes with the mesh (measured +3.6 % at
    // h = 0.05 m).
    let bias = fe_stiffness / fine - 1.0;
    assert!(
        bias > 0.0 && bias < 0.06 + spread,
        "FE {fe_stiffness} vs series {fine}"
    );
    assert!(
        fine / flexible > 1.02 && fine / flexible < 1.25,
        "rigid {fine} vs flexible {flexible}"
    );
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
    load[3 * explicit.constraints().body_nodes(plate)[0] + 2] += extra;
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
