//! The embedded sleeper that pitches and bends (`sleeper_beam`, docs/fem.md "The sleepers'
//! bending and pitch") against closed forms and a solution computed another way: its free
//! vibration against the free-free Euler-Bernoulli beam's frequency, and the sleeper on a thin
//! elastic bed (a Winkler foundation) under its rail-seat load against a fine cubic beam
//! element model of the same beam on the same springs.

use critvel_core::methods::fem::grid::{Axis, Grid};
use critvel_core::methods::fem::sleeper_beam::{body_shape, symmetric_roots, SleeperBeam};
use critvel_core::methods::fem::statics::solve_static;
use critvel_core::methods::fem::{Explicit, Face, Faces, FemMaterial, Model};
use critvel_core::physics::soil::Material;

/// The sleeper (0.3 m x 2.5 m x 0.2 m, the half model's half: y in [0, 1.25]) on 0.05 m
/// elements along its length, optionally on a bed of `bed` (thickness m, Young's modulus Pa,
/// nu = 0) over a base that holds it vertically only.
const WIDTH: f64 = 0.3;
const HALF_LENGTH: f64 = 1.25;
const HEIGHT: f64 = 0.2;
const RAIL_Y: f64 = 0.75;
const CONCRETE: f64 = 30e9;
/// 294 kg in the box (Table 5.1's 490 kg/m over 0.6 m).
const DENSITY: f64 = 294.0 / (WIDTH * 2.0 * HALF_LENGTH * HEIGHT);

fn sleeper_model(bed: Option<(f64, f64)>) -> Model {
    let y: Vec<f64> = (0..=25).map(|j| j as f64 * 0.05).collect();
    let mut z = vec![0.0, HEIGHT];
    if let Some((t, _)) = bed {
        z.push(HEIGHT + t);
    }
    let grid = Grid {
        x: Axis::new(vec![0.0, WIDTH]).unwrap(),
        y: Axis::new(y).unwrap(),
        z: Axis::new(z).unwrap(),
    };
    let [_, ey, ez] = grid.shape();
    let mut element_material = vec![0u16; grid.element_count()];
    for k in 1..ez {
        for j in 0..ey {
            element_material[grid.element(0, j, k)] = 1;
        }
    }
    // The sleeper's elements carry its mass and (as in the track model) a negligible
    // stiffness: its bending is the body's own.
    let sleeper = Material::new(1.0, 0.2, DENSITY, 0.0).unwrap();
    let mut materials = vec![FemMaterial::undamped(sleeper)];
    if let Some((_, e)) = bed {
        materials.push(FemMaterial::undamped(
            Material::new(e, 0.0, 1000.0, 0.0).unwrap(),
        ));
    }
    Model {
        grid,
        materials,
        element_material,
        faces: Faces {
            x_min: Face::Free,
            x_max: Face::Free,
            y_min: Face::Roller,
            y_max: Face::Free,
            z_min: Face::Free,
            z_max: if bed.is_some() {
                Face::Roller
            } else {
                Face::Free
            },
        },
    }
}

/// The solver with the sleeper's nodes one body of `modes` bending modes; its index.
fn with_sleeper(model: &Model, modes: usize) -> (Explicit, usize) {
    let grid = model.grid.clone();
    let mut fe = Explicit::new(model, 0.9).unwrap();
    let (nx, ny) = (grid.x.nodes().len(), grid.y.nodes().len());
    let nodes: Vec<usize> = (0..2 * nx * ny).collect();
    let at = |n: usize| {
        let (i, j, k) = (n % nx, (n / nx) % ny, n / (nx * ny));
        [grid.x.nodes()[i], grid.y.nodes()[j], grid.z.nodes()[k]]
    };
    let beam = SleeperBeam {
        youngs_modulus: CONCRETE,
        modes,
    };
    let shape = body_shape(
        &beam,
        nodes,
        at,
        0.5 * WIDTH,
        HALF_LENGTH,
        WIDTH,
        HEIGHT,
        RAIL_Y,
    );
    let body = fe.add_body(shape).unwrap();
    (fe, body)
}

#[test]
fn a_free_beam_sleeper_rings_at_the_free_free_beams_first_frequency() {
    // omega_1 = k_1^2 sqrt(EI / rho A), k_1 a = 2.365 (2 k a = 4.730, Blevins table 8-1).
    let model = sleeper_model(None);
    let (mut fe, body) = with_sleeper(&model, 2);
    let ei = CONCRETE * WIDTH * HEIGHT.powi(3) / 12.0;
    let rho_a = DENSITY * WIDTH * HEIGHT;
    let k1 = symmetric_roots(1)[0] / HALF_LENGTH;
    let omega = k1 * k1 * (ei / rho_a).sqrt();
    // Start bent in the first mode (the body's fit of its own shape is exact), at rest.
    let grid = model.grid.clone();
    let (nx, ny) = (grid.x.nodes().len(), grid.y.nodes().len());
    let mode =
        critvel_core::methods::fem::sleeper_beam::Mode::new(symmetric_roots(1)[0], HALF_LENGTH);
    let mut u = vec![0.0; 3 * grid.node_count()];
    for n in 0..2 * nx * ny {
        let (j, k) = ((n / nx) % ny, n / (nx * ny));
        let [phi, slope, _] = mode.at(grid.y.nodes()[j]);
        let r_z = grid.z.nodes()[k] - 0.5 * HEIGHT;
        u[3 * n + 1] = -r_z * slope * 1e-3;
        u[3 * n + 2] = phi * 1e-3;
    }
    fe.set_displacements(&u);
    assert!((fe.constraints().body_coordinates(body)[4] - 1e-3).abs() < 1e-15);
    let period = 2.0 * std::f64::consts::PI / omega;
    let dt = period / 400.0;
    fe.set_time_step(dt).unwrap();
    // Upward zero crossings of the mode's coordinate, interpolated, over ten periods.
    let mut crossings = Vec::new();
    let mut last = fe.constraints().body_coordinates(body)[4];
    while crossings.len() < 11 {
        fe.step(|_, _| {});
        let q = fe.constraints().body_coordinates(body)[4];
        if last < 0.0 && q >= 0.0 {
            let (t, _) = fe.time();
            crossings.push(t - dt * q / (q - last));
        }
        last = q;
        assert!(fe.time().0 < 20.0 * period, "no oscillation");
    }
    let measured = (crossings[10] - crossings[0]) / 10.0;
    // Plane sections turn with the slope, so the nodes at the top and bottom faces (r_z =
    // +-h/2) carry a rotary inertia rho A (h/2)^2 phi'^2: a Rayleigh beam whose lumped section
    // has three times the rotary inertia of the solid one (h^2 / 12). Its Rayleigh quotient on
    // the mode, omega^2 = EI int phi''^2 / (rho A int (phi^2 + (h/2)^2 phi'^2)), lengthens the
    // Euler-Bernoulli period by about 4 %: immaterial for a sleeper whose bending follows the
    // 5-20 Hz of a passage quasi-statically, 120 Hz below its first mode.
    let integral = |f: &dyn Fn(f64) -> f64| {
        let n = 2000;
        let h = HALF_LENGTH / n as f64;
        (0..n)
            .map(|i| {
                let y = (i as f64 + 0.5) * h;
                f(y) * h
            })
            .sum::<f64>()
    };
    let bending = integral(&|y| mode.at(y)[2].powi(2));
    let translation = integral(&|y| mode.at(y)[0].powi(2));
    let rotation = integral(&|y| (0.5 * HEIGHT * mode.at(y)[1]).powi(2));
    let rayleigh =
        2.0 * std::f64::consts::PI / (ei * bending / (rho_a * (translation + rotation))).sqrt();
    let (error, beam_error) = (measured / rayleigh - 1.0, measured / period - 1.0);
    eprintln!(
        "free sleeper: period {measured:.6e} s against {rayleigh:.6e} s with the lumped rotary inertia ({:+.3} %), {period:.6e} s Euler-Bernoulli ({:+.2} %)",
        100.0 * error,
        100.0 * beam_error
    );
    // The lumped masses integrate the mode's mass by the trapezoidal rule on 0.05 m (about
    // (k h)^2 / 12 = 8e-4 of it); the leapfrog shortens the period by (omega dt)^2 / 24 = 1e-5.
    assert!(error.abs() < 2e-3, "{error}");
    assert!(beam_error > 0.0 && beam_error < 0.05, "{beam_error}");
}

/// The half beam [0, a] (slope 0 at the symmetry plane y = 0, free end) of bending stiffness
/// `ei` on a Winkler bed of `k` (N/m2) under a point load `p` at `y_load`: the deflection at
/// `at`, from `n` cubic Hermite elements (consistent foundation matrix), solved densely.
fn winkler_beam(ei: f64, k: f64, p: f64, y_load: f64, at: &[f64], n: usize) -> Vec<f64> {
    let h = HALF_LENGTH / n as f64;
    let dofs = 2 * (n + 1);
    let mut a = vec![vec![0.0; dofs + 1]; dofs];
    let bend = [
        [12.0, 6.0 * h, -12.0, 6.0 * h],
        [6.0 * h, 4.0 * h * h, -6.0 * h, 2.0 * h * h],
        [-12.0, -6.0 * h, 12.0, -6.0 * h],
        [6.0 * h, 2.0 * h * h, -6.0 * h, 4.0 * h * h],
    ];
    let bed = [
        [156.0, 22.0 * h, 54.0, -13.0 * h],
        [22.0 * h, 4.0 * h * h, 13.0 * h, -3.0 * h * h],
        [54.0, 13.0 * h, 156.0, -22.0 * h],
        [-13.0 * h, -3.0 * h * h, -22.0 * h, 4.0 * h * h],
    ];
    for e in 0..n {
        for r in 0..4 {
            for c in 0..4 {
                a[2 * e + r][2 * e + c] += ei / h.powi(3) * bend[r][c] + k * h / 420.0 * bed[r][c];
            }
        }
    }
    let node = (y_load / h).round() as usize;
    assert!(
        (node as f64 * h - y_load).abs() < 1e-12,
        "the load on a node"
    );
    a[2 * node][dofs] = p;
    // Slope 0 at y = 0.
    a[1].fill(0.0);
    for row in a.iter_mut() {
        row[1] = 0.0;
    }
    a[1][1] = 1.0;
    // Gaussian elimination (the matrix is positive definite: no pivoting).
    for col in 0..dofs {
        let (done, rest) = a.split_at_mut(col + 1);
        let pivot = &done[col];
        for row in rest.iter_mut() {
            let f = row[col] / pivot[col];
            if f != 0.0 {
                for (x, p) in row[col..].iter_mut().zip(&pivot[col..]) {
                    *x -= f * p;
                }
            }
        }
    }
    let mut x = vec![0.0; dofs];
    for row in (0..dofs).rev() {
        let rest: f64 = (row + 1..dofs).map(|c| a[row][c] * x[c]).sum();
        x[row] = (a[row][dofs] - rest) / a[row][row];
    }
    at.iter()
        .map(|&y| x[2 * (y / h).round() as usize])
        .collect()
}

#[test]
fn a_beam_sleeper_on_a_winkler_bed_bends_as_the_beam_on_elastic_foundation() {
    // A 25 mm bed of nu = 0 under the sleeper (k = E b / t per metre), on a base that holds it
    // vertically only: a Winkler foundation, up to the bed's own shear between neighbouring
    // columns (G t b against k L^2: 0.1 %) and the base nodes' membrane stretch (below 1e-4).
    // EI = 6 MN m2 and k = 100 MN/m2 give a characteristic length (4 EI / k)^(1/4) = 0.70 m,
    // the sleeper on ballast's: neither rigid nor long.
    let (t, k) = (0.025, 100e6);
    let e_bed = k * t / WIDTH;
    let model = sleeper_model(Some((t, e_bed)));
    let ei = CONCRETE * WIDTH * HEIGHT.powi(3) / 12.0;
    let force = 50e3;
    let points = [0.0, RAIL_Y, HALF_LENGTH];
    let reference = winkler_beam(ei, k, force, RAIL_Y, &points, 500);
    let grid = model.grid.clone();
    let nx = grid.x.nodes().len();
    let j = |y: f64| (y / 0.05).round() as usize;
    let mut errors = Vec::new();
    for modes in [2, 3, 4] {
        let (fe, _) = with_sleeper(&model, modes);
        // The rail seat's load on the sleeper's top at y = 0.75, half on each edge node.
        let mut load = vec![0.0; 3 * grid.node_count()];
        for i in 0..nx {
            load[3 * grid.node(i, j(RAIL_Y), 0) + 2] = 0.5 * force;
        }
        let s = solve_static(&fe, &load, 1e-12, 10_000).unwrap();
        let at = |y: f64| s.displacement[3 * grid.node(0, j(y), 0) + 2];
        let deflections: Vec<f64> = points.iter().map(|&y| at(y)).collect();
        let error: Vec<f64> = deflections
            .iter()
            .zip(&reference)
            .map(|(d, r)| d / r - 1.0)
            .collect();
        eprintln!(
            "{modes} modes: centre / seat / end {:.4e} / {:.4e} / {:.4e} m against {:.4e} / {:.4e} / {:.4e} ({:+.2} / {:+.2} / {:+.2} %)",
            deflections[0], deflections[1], deflections[2], reference[0], reference[1], reference[2],
            100.0 * error[0], 100.0 * error[1], 100.0 * error[2]
        );
        errors.push(error);
    }
    // The seat's deflection from the modes: the Ritz solution on the symmetric free-free modes
    // converges from below, each mode n adding a share that falls as 1 / (k_n a)^4.
    let seat: Vec<f64> = errors.iter().map(|e| e[1]).collect();
    assert!(seat[0] < 0.0 && seat[0] > -0.02, "2 modes: {seat:?}");
    assert!(seat[2].abs() < 0.003, "4 modes: {seat:?}");
    assert!(seat[2].abs() <= seat[0].abs(), "{seat:?}");
    for e in &errors[2] {
        assert!(
            e.abs() < 0.01,
            "4 modes, every point within 1 %: {:?}",
            errors[2]
        );
    }
}
