//! The rail's static deflection line on the coupled 3D model (`statics::rail_influence`),
//! the quasi-static reference of the 3D DAF: on a ground far stiffer than the railpads it is the
//! Euler beam on discrete springs, solved here by direct elimination of the assembled beam, and
//! the quasi-static peak of several wheels is the superposition the reciprocity theorem gives.

use critvel_core::methods::fem::sleepers::SleeperKind;
use critvel_core::methods::fem::spec::{
    Damping, FemLayer, FemSpec, MaterialSpec, MeshKeys, RailKeys, RailpadKeys, SleeperKeys,
};
use critvel_core::methods::fem::statics::rail_influence;
use critvel_core::physics::train::{Axle, Train};

const EI: f64 = 6.4e6;
const PAD: f64 = 40e6;

/// The beam of `nodes` nodes, elements `h`, on springs `PAD` at `pads` (node indices) on a rigid
/// base, under a unit load at `node`: the deflections by Gaussian elimination.
fn beam_on_springs(nodes: usize, h: f64, pads: &[usize], node: usize) -> Vec<f64> {
    let n = 2 * nodes;
    let mut a = vec![vec![0.0; n + 1]; n];
    let e = EI / h.powi(3);
    let ke = [
        [12.0 * e, 6.0 * h * e, -12.0 * e, 6.0 * h * e],
        [6.0 * h * e, 4.0 * h * h * e, -6.0 * h * e, 2.0 * h * h * e],
        [-12.0 * e, -6.0 * h * e, 12.0 * e, -6.0 * h * e],
        [6.0 * h * e, 2.0 * h * h * e, -6.0 * h * e, 4.0 * h * h * e],
    ];
    for el in 0..nodes - 1 {
        for r in 0..4 {
            for c in 0..4 {
                a[2 * el + r][2 * el + c] += ke[r][c];
            }
        }
    }
    for &p in pads {
        a[2 * p][2 * p] += PAD;
    }
    a[2 * node][n] = 1.0;
    for col in 0..n {
        let pivot = (col..n)
            .max_by(|&i, &j| a[i][col].abs().total_cmp(&a[j][col].abs()))
            .unwrap();
        a.swap(col, pivot);
        let pivot_row = a[col].clone();
        for row in a.iter_mut().skip(col + 1) {
            let f = row[col] / pivot_row[col];
            for (x, p) in row.iter_mut().zip(&pivot_row).skip(col) {
                *x -= f * p;
            }
        }
    }
    let mut x = vec![0.0; n];
    for row in (0..n).rev() {
        let s: f64 = (row + 1..n).map(|k| a[row][k] * x[k]).sum();
        x[row] = (a[row][n] - s) / a[row][row];
    }
    (0..nodes).map(|i| x[2 * i]).collect()
}

#[test]
fn on_a_stiff_ground_the_rail_is_a_beam_on_discrete_springs() {
    // Ballast and soil 10^4 times stiffer than usual: their compliance under the pads is of
    // order 1e-4 of the pads' (40 MN/m), rigid embedded sleepers under each pad.
    let stiff = |e: f64| MaterialSpec {
        youngs_modulus: e,
        poisson_ratio: 0.3,
        density: 1800.0,
        damping: Damping::Ratio(0.0),
    };
    let mut spec = FemSpec::new(
        30.0,
        MeshKeys::new(12.0, 4.0, 0.3, 0.25),
        vec![
            FemLayer::new(0.6, 0.3, stiff(1.5e12)),
            FemLayer::new(2.4, 0.6, stiff(6e11)),
        ],
        RailKeys::new(EI, 60.0),
        RailpadKeys::new(PAD),
    );
    spec.sleepers = Some(SleeperKeys {
        kind: SleeperKind::Embedded,
        width: 0.3,
        half_length: 1.25,
        height: Some(0.3),
        mass: Some(300.0),
        sides: None,
        bending: None,
        youngs_modulus: None,
        modes: None,
    });
    spec.max_frequency = Some(1.0);
    let train = Train::new(vec![Axle {
        position: 0.0,
        load: 100e3,
    }])
    .unwrap();
    let run = spec.validate(&train).unwrap();
    let (model, _) = run.build().unwrap();
    let rail = model.track.rail();
    let h = rail.element_length();
    let nodes = rail.deflections().len();
    let pads: Vec<usize> = model.track.pads().iter().map(|p| p.rail_node).collect();
    let node = nodes / 2;
    let line = rail_influence(&model, node, 1e-10).unwrap();
    let exact = beam_on_springs(nodes, h, &pads, node);
    let peak = exact[node];
    // 0.1 %: the ground's compliance (about 1e-4 of the pads') and the solver's residual.
    for (i, (w, x)) in line.deflection.iter().zip(&exact).enumerate() {
        assert!((w - x).abs() < 1e-3 * peak, "node {i}: {w} vs {x}");
    }
    // One wheel of load P: P times the loaded node's own deflection; two wheels 0.6 m apart
    // straddling the node (x +- 0.3 m): the sum of the line at both places, at its largest
    // when they straddle the node symmetrically.
    let p = 50e3;
    let one = line.quasi_static_peak(h, &[(0.0, p)]);
    assert!((one / (p * line.deflection[node]) - 1.0).abs() < 1e-12);
    let two = line.quasi_static_peak(h, &[(0.0, p), (0.6, p)]);
    let straddle = p * (line.deflection[node - 2] + line.deflection[node + 2]);
    let on_top = p * (line.deflection[node] + line.deflection[node - 4]);
    assert!(
        two >= straddle.max(on_top) * (1.0 - 1e-12),
        "{two} {straddle} {on_top}"
    );
    assert!(two < 2.0 * one, "{two} {one}");
}
