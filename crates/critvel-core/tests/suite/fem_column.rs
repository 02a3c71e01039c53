//! The explicit finite-element solver on one-dimensional columns and a small block, against
//! closed forms (docs/validation.md, "3D finite elements"): P- and S-wave arrival times,
//! reflection-free absorption by the Lysmer dashpots, and energy conservation without damping.

use critvel_core::methods::fem::grid::{Axis, Grid};
use critvel_core::methods::fem::{Explicit, Face, Faces, FemMaterial, Model, Precision};
use critvel_core::physics::soil::Material;

const DEPTH: f64 = 20.0;
const H: f64 = 0.1;

fn column(base: Face) -> (Explicit, Material) {
    let m = Material::new(50e6, 0.3, 2000.0, 0.0).unwrap();
    let grid = Grid {
        x: Axis::uniform(0.0, H, 1).unwrap(),
        y: Axis::uniform(0.0, H, 1).unwrap(),
        z: Axis::uniform(0.0, DEPTH, (DEPTH / H) as usize).unwrap(),
    };
    let n = grid.element_count();
    let model = Model {
        grid,
        materials: vec![FemMaterial::undamped(m)],
        element_material: vec![0; n],
        faces: Faces {
            x_min: Face::Free,
            x_max: Face::Free,
            y_min: Face::Free,
            y_max: Face::Free,
            z_min: Face::Free,
            z_max: base,
        },
    };
    (Explicit::new(&model, 0.9).unwrap(), m)
}

/// Ricker wavelet of peak frequency f0 (Hz) centred at t0 (s).
fn ricker(t: f64, f0: f64, t0: f64) -> f64 {
    let a = (std::f64::consts::PI * f0 * (t - t0)).powi(2);
    (1.0 - 2.0 * a) * (-a).exp()
}

/// Velocity histories of component `c` at the nodes at depths `at` (m) under a Ricker force on
/// the four top nodes in direction `c`, for `duration` s.
fn run(solver: &mut Explicit, c: usize, at: &[f64], duration: f64) -> (Vec<f64>, Vec<Vec<f64>>) {
    let g = solver.grid().clone();
    let top: Vec<usize> = (0..2)
        .flat_map(|j| (0..2).map(move |i| (i, j)))
        .map(|(i, j)| g.node(i, j, 0))
        .collect();
    let probes: Vec<usize> = at
        .iter()
        .map(|&d| g.node(0, 0, (d / H).round() as usize))
        .collect();
    let (f0, t0) = (20.0, 0.06);
    let mut times = Vec::new();
    let mut traces = vec![Vec::new(); at.len()];
    while solver.time().0 < duration {
        solver.step(|t, f| {
            for &n in &top {
                f[3 * n + c] = 1e3 * ricker(t, f0, t0);
            }
        });
        times.push(solver.time().0);
        for (trace, &n) in traces.iter_mut().zip(&probes) {
            trace.push(solver.velocities()[3 * n + c]);
        }
    }
    (times, traces)
}

/// Time of the largest |value| within [from, to] (s), refined by a parabola through the
/// neighbouring samples.
fn peak_time(times: &[f64], trace: &[f64], from: f64, to: f64) -> (f64, f64) {
    let idx: Vec<usize> = (1..times.len() - 1)
        .filter(|&i| times[i] >= from && times[i] <= to)
        .collect();
    let i = *idx
        .iter()
        .max_by(|&&a, &&b| trace[a].abs().total_cmp(&trace[b].abs()))
        .unwrap();
    let (y0, y1, y2) = (trace[i - 1].abs(), trace[i].abs(), trace[i + 1].abs());
    let dt = times[i + 1] - times[i];
    let shift = 0.5 * (y0 - y2) / (y0 - 2.0 * y1 + y2);
    (times[i] + shift * dt, y1)
}

#[test]
fn p_and_s_waves_arrive_at_their_speeds() {
    // Between receivers 5 m and 15 m deep the pulse peak travels 10 m in 10 / c (within 1 %).
    for (c, name) in [(2, "P"), (0, "S")] {
        let (mut solver, m) = column(Face::Absorbing);
        // Constrain the other two components: a 1D constrained (P) or pure-shear (S) column.
        for other in (0..3).filter(|&o| o != c) {
            solver.fix_component(other);
        }
        let speed = if c == 2 {
            m.p_wave_speed()
        } else {
            m.shear_wave_speed()
        };
        let travel = 10.0 / speed;
        let duration = 0.06 + 15.0 / speed + 0.1;
        let (t, traces) = run(&mut solver, c, &[5.0, 15.0], duration);
        let (t1, _) = peak_time(&t, &traces[0], 0.0, 0.06 + 5.0 / speed + 0.03);
        let (t2, _) = peak_time(&t, &traces[1], t1 + 0.5 * travel, t1 + 1.5 * travel);
        let measured = 10.0 / (t2 - t1);
        eprintln!("{name} wave: {measured:.3} m/s vs {speed:.3} m/s");
        assert!(
            (measured / speed - 1.0).abs() < 0.01,
            "{name}: {measured} m/s vs {speed} m/s"
        );
    }
}

#[test]
fn lysmer_base_absorbs_a_normally_incident_wave() {
    // A pulse travels down 20 m to the base and back; with the absorbing base the reflection
    // seen 5 m deep carries below 5 % of the incident energy (amplitude ratio squared); with a
    // fixed base it comes back whole (a check that the measurement sees reflections).
    for (c, _name) in [(2, "P"), (0, "S")] {
        let mut ratios = Vec::new();
        for base in [Face::Absorbing, Face::Fixed] {
            let (mut solver, m) = column(base);
            for other in (0..3).filter(|&o| o != c) {
                solver.fix_component(other);
            }
            let speed = if c == 2 {
                m.p_wave_speed()
            } else {
                m.shear_wave_speed()
            };
            let incident_at = 0.06 + 5.0 / speed;
            let reflected_at = 0.06 + 35.0 / speed;
            let (t, traces) = run(&mut solver, c, &[5.0], reflected_at + 0.1);
            let (_, inc) = peak_time(&t, &traces[0], incident_at - 0.04, incident_at + 0.04);
            let (_, refl) = peak_time(&t, &traces[0], reflected_at - 0.04, reflected_at + 0.04);
            ratios.push((refl / inc).powi(2));
            eprintln!(
                "{base:?} base: reflected energy {:.2e}",
                (refl / inc).powi(2)
            );
        }
        assert!(
            ratios[0] < 0.05,
            "absorbing: reflected energy {}",
            ratios[0]
        );
        assert!(ratios[1] > 0.8, "fixed: reflected energy {}", ratios[1]);
    }
}

#[test]
fn undamped_energy_is_conserved() {
    // A block with a fixed base released from a deformed shape: the central-difference energy
    // E = 1/2 v(n-1/2) M v(n+1/2) + 1/2 u(n) K u(n) is constant, with the kernel in double and
    // in single precision (E read in f64 from the f64 state). Double: constant to rounding,
    // measured 2.6e-15 over 10^4 steps, bound 5e-14 (the rounding of 10^4 steps, about 1e-16
    // each, may add up to 1e-14 on another CPU or code path). Single: the f32 forces act like a
    // load of 1e-7 of the element forces, random from step to step, and the state is f64, so
    // the energy wanders but does not drift: measured 2.5e-7, bound 2.5e-6.
    energy_drift_below(Precision::Double, 5e-14);
    energy_drift_below(Precision::Single, 2.5e-6);
}

fn energy_drift_below(precision: Precision, bound: f64) {
    let m = Material::new(30e6, 0.45, 1900.0, 0.0).unwrap();
    let grid = Grid {
        x: Axis::uniform(0.0, 3.0, 6).unwrap(),
        y: Axis::new(vec![0.0, 0.4, 1.0, 1.8]).unwrap(),
        z: Axis::new(vec![0.0, 0.3, 0.7, 1.2, 2.0]).unwrap(),
    };
    let n = grid.element_count();
    let nodes = grid.node_count();
    let model = Model {
        grid,
        materials: vec![FemMaterial::undamped(m)],
        element_material: vec![0; n],
        faces: Faces {
            x_min: Face::Free,
            x_max: Face::Free,
            y_min: Face::Roller,
            y_max: Face::Free,
            z_min: Face::Free,
            z_max: Face::Fixed,
        },
    };
    let mut s = Explicit::new(&model, 0.9).unwrap();
    s.set_precision(precision);
    let u0: Vec<f64> = (0..3 * nodes)
        .map(|d| 1e-3 * ((d * 37 % 101) as f64 / 101.0 - 0.5))
        .collect();
    s.set_displacements(&u0);
    // u(n) and v(n-1/2) before a step; after it, v(n+1/2): pair them with u(n).
    let mut energies = Vec::new();
    for _ in 0..10_000 {
        let v_before = s.velocities().to_vec();
        let u_n = s.displacements().to_vec();
        s.step(|_, _| {});
        let ku = s.stiffness_times(&u_n);
        let strain: f64 = 0.5 * u_n.iter().zip(&ku).map(|(a, b)| a * b).sum::<f64>();
        let kinetic: f64 = 0.5
            * v_before
                .iter()
                .zip(s.velocities())
                .enumerate()
                .map(|(d, (a, b))| s.masses()[d / 3] * a * b)
                .sum::<f64>();
        energies.push(strain + kinetic);
    }
    let moving = s.velocities().iter().fold(0.0_f64, |a, v| a.max(v.abs()));
    assert!(moving > 1e-4, "the block vibrates: {moving} m/s");
    let e0 = energies[0];
    let drift = energies
        .iter()
        .map(|e| (e / e0 - 1.0).abs())
        .fold(0.0, f64::max);
    eprintln!("{precision:?}: energy drift over 10^4 steps: {drift:.2e}");
    assert!(drift < bound, "{precision:?}: energy drift {drift}");
}
