//! Multi-rate stepping of the rail on railpads on a hexahedral soil block: subcycling the rail
//! (m rail steps per soil step) gives the rail deflection of the single-rate scheme (m = 1,
//! everything at the rail's step) within 1 % (docs/fem.md, "Measured"), and stays bounded
//! without any damping (the energy of the undamped system does not drift).

use critvel_core::methods::fem::beam::RailBeam;
use critvel_core::methods::fem::coupled::{CoupledTrack, PadSupport, Railpad};
use critvel_core::methods::fem::grid::{Axis, Grid};
use critvel_core::methods::fem::{Explicit, Face, Faces, FemMaterial, Model};
use critvel_core::physics::soil::Material;
use rayon::prelude::*;

const H: f64 = 0.3;

/// What the pads rest on in `build`.
#[derive(Clone, Copy)]
enum Support {
    /// A rigid body of the ballast-top node under the rail.
    Node,
    /// The same node as a footprint of weight 1.
    NodeFootprint,
    /// A footprint of the node and its neighbour across the track, weights 0.7 / 0.3.
    TwoNodes,
}

/// The rail on railpads on a soil block. `damped`: 2 % Rayleigh damping, absorbing sides and
/// damped pads; otherwise no damping anywhere and fixed sides. `substeps` None: the largest
/// number the soil's step allows.
fn build(damped: bool, substeps: Option<usize>) -> CoupledTrack {
    build_on(damped, substeps, Support::Node)
}

fn build_on(damped: bool, substeps: Option<usize>, support: Support) -> CoupledTrack {
    build_with(damped, substeps, support, (300e6 * 0.6, 0.0))
}

/// `build_on` with railpads of (stiffness N/m, damping ratio on the ballast-top node).
fn build_with(
    damped: bool,
    substeps: Option<usize>,
    support: Support,
    pads: (f64, f64),
) -> CoupledTrack {
    let (explicit, rail, pads) = parts(damped, support, pads);
    let m = substeps.unwrap_or_else(|| CoupledTrack::max_substeps(&explicit, &rail, &pads));
    CoupledTrack::new(explicit, rail, pads, m).unwrap()
}

/// The soil block, the rail with its step fitted to its railpads on their supports
/// (`CoupledTrack::fit_rail_step`, as a run does), and the railpads: stiffness (N/m) and, where
/// `damped` is false, damping as a ratio of critical on a ballast-top node, 2 zeta sqrt(k m).
fn parts(
    damped: bool,
    support: Support,
    (pad_stiffness, pad_zeta): (f64, f64),
) -> (Explicit, RailBeam, Vec<Railpad>) {
    let soil = Material::new(80e6, 0.3, 1900.0, 0.0).unwrap();
    let grid = Grid {
        x: Axis::uniform(0.0, 8.4, 28).unwrap(),
        y: Axis::uniform(0.0, 2.4, 8).unwrap(),
        z: Axis::uniform(0.0, 3.0, 10).unwrap(),
    };
    let n = grid.element_count();
    let (material, side) = if damped {
        (
            FemMaterial::with_damping_ratio(soil, 0.02, 5.0, 20.0),
            Face::Absorbing,
        )
    } else {
        (FemMaterial::undamped(soil), Face::Fixed)
    };
    let model = Model {
        grid: grid.clone(),
        materials: vec![material],
        element_material: vec![0; n],
        faces: Faces {
            x_min: side,
            x_max: side,
            y_min: Face::Roller,
            y_max: side,
            z_min: Face::Free,
            z_max: Face::Fixed,
        },
    };
    let mut explicit = Explicit::new(&model, 0.9).unwrap();
    // One rail (the half model): EI 6.45 MN m2, 60 kg/m, elements of the soil's 0.3 m, at
    // y = 0.6 m; railpads every 0.6 m (half of 600 MN/m2 and 22.5 kN s/m2 over 0.6 m).
    let mut rail = RailBeam::new(28, H, 6.45e6, 60.0, 0.0, 0.0, 0.9).unwrap();
    let node_mass = explicit.masses()[grid.node(2, 2, 0)];
    let pads: Vec<Railpad> = (1..14)
        .map(|p| Railpad {
            rail_node: 2 * p,
            support: match support {
                Support::Node => PadSupport::Body(
                    explicit
                        .add_rigid_body(vec![grid.node(2 * p, 2, 0)])
                        .unwrap(),
                ),
                Support::NodeFootprint => {
                    PadSupport::Footprint(vec![(grid.node(2 * p, 2, 0), 1.0)])
                }
                Support::TwoNodes => PadSupport::Footprint(vec![
                    (grid.node(2 * p, 2, 0), 0.7),
                    (grid.node(2 * p, 3, 0), 0.3),
                ]),
            },
            stiffness: pad_stiffness,
            damping: if damped {
                11.25e3 * 0.6
            } else {
                2.0 * pad_zeta * (pad_stiffness * node_mass).sqrt()
            },
        })
        .collect();
    CoupledTrack::fit_rail_step(&mut rail, &explicit, &pads, 0.0, 0.9);
    (explicit, rail, pads)
}

/// The rail deflection at x = 4.2 m while an 80 kN load, ramped in over 0.05 s, moves from
/// 2.2 m to 6.2 m at 20 m/s: (times, deflections).
fn history(track: &mut CoupledTrack) -> (Vec<f64>, Vec<f64>) {
    let (mut t, mut w) = (Vec::new(), Vec::new());
    while track.rail().time() < 0.2 {
        track.step(|t, _, loads| {
            let ramp = (t / 0.05).min(1.0);
            loads.push((2.2 + 20.0 * t, 80e3 * ramp));
        });
        t.push(track.rail().time());
        w.push(track.rail().deflections()[14]);
    }
    (t, w)
}

#[test]
fn subcycled_rail_equals_single_rate() {
    // The soil's step allows about 19 rail steps; the impulse splitting error grows linearly
    // with m (0.1 % at m = 2, 0.4 % at 5, 0.9 % at 10, 2.1 % at 19 on this case), so m = 5.
    let largest = build(true, None).substeps();
    let mut single = build(true, Some(1));
    assert!(
        largest >= 10,
        "the rail needs a much smaller step than the soil: {largest}"
    );
    let mut multi = build(true, Some(5));
    let m = multi.substeps();
    let (tm, wm) = history(&mut multi);
    let (ts, ws) = history(&mut single);
    let peak = ws.iter().fold(0.0_f64, |a, &b| a.max(b.abs()));
    // Compare at the multi-rate times (each is a single-rate time too, to rounding).
    let mut worst: f64 = 0.0;
    for (t, w) in tm.iter().zip(&wm) {
        let i = ts.partition_point(|&x| x < t - 1e-12).min(ts.len() - 1);
        worst = worst.max((w - ws[i]).abs());
    }
    eprintln!(
        "m = {m}: largest difference {:.3} % of the peak {peak:.3e} m",
        100.0 * worst / peak
    );
    assert!(peak > 1e-4, "the rail deflects: {peak}");
    assert!(worst < 0.01 * peak, "{worst} vs peak {peak}");
}

#[test]
fn undamped_subcycled_coupling_keeps_its_energy() {
    // No damping anywhere (soil, pads; fixed sides): a 20 kN load held on the rail for 0.05 s
    // and released, then free vibration for 1 s at the largest m the soil's step allows. The
    // impulse multi-rate scheme is symplectic, so the energy of the closed system does not
    // drift (a lagged, non-symplectic coupling diverged to 1e37 within 0.2 s on this case).
    // The energy read at the half-step velocities oscillates by several per cent, so means
    // over 0.1 s are compared: the last 0.1 s against the first 0.1 s after the release,
    // within 1 % (measured +0.24 %: the 0.1 s means still carry some of the oscillation of
    // the few slow modes, hence a 4x margin; a growth of 1e37 in 0.2 s, or any
    // instability, is a factor, not a per cent). The old check, the late deflection below
    // twice the loaded one, could not fail for a bounded run.
    let mut track = build(false, None);
    let m = track.substeps();
    let mut peak: f64 = 0.0;
    let mut late: f64 = 0.0;
    let (mut early_energy, mut late_energy) = ((0.0, 0), (0.0, 0));
    while track.rail().time() < 1.0 {
        track.step(|t, _, loads| {
            if t < 0.05 {
                loads.push((4.2, 20e3));
            }
        });
        let t = track.rail().time();
        let w = track
            .rail()
            .deflections()
            .iter()
            .fold(0.0_f64, |a, &b| a.max(b.abs()));
        if t < 0.2 {
            peak = peak.max(w);
        } else {
            late = late.max(w);
        }
        let (k, s) = track.energy();
        if t > 0.06 && t <= 0.16 {
            early_energy = (early_energy.0 + k + s, early_energy.1 + 1);
        } else if t > 0.9 {
            late_energy = (late_energy.0 + k + s, late_energy.1 + 1);
        }
    }
    let (e0, e1) = (
        early_energy.0 / early_energy.1 as f64,
        late_energy.0 / late_energy.1 as f64,
    );
    eprintln!(
        "m = {m}: largest rail deflection {peak:.3e} m in the first 0.2 s, {late:.3e} m after; \
         mean energy {e0:.5e} J after the release, {e1:.5e} J at the end ({:+.3} %)",
        100.0 * (e1 / e0 - 1.0)
    );
    assert!(m >= 10);
    assert!(late.is_finite() && e0 > 0.0, "{late} {e0}");
    assert!((e1 / e0 - 1.0).abs() < 0.01, "drifts: {e1} vs {e0}");
}

#[test]
fn a_one_node_footprint_moves_as_the_one_node_body() {
    // A flexible sleeper's footprint (force shared by weights, mean displacement read) with a
    // single node of weight 1 is the rigid body of that node: the same rail history to
    // rounding, subcycled (m = 5) and damped.
    let mut body = build_on(true, Some(5), Support::Node);
    let mut footprint = build_on(true, Some(5), Support::NodeFootprint);
    let (_, wb) = history(&mut body);
    let (_, wf) = history(&mut footprint);
    let peak = wb.iter().fold(0.0_f64, |a, &b| a.max(b.abs()));
    let worst = wb
        .iter()
        .zip(&wf)
        .fold(0.0_f64, |a, (x, y)| a.max((x - y).abs()));
    assert!(peak > 1e-4, "the rail deflects: {peak}");
    assert!(worst <= 1e-10 * peak, "{worst} vs peak {peak}");
}

#[test]
fn two_node_footprints_keep_the_energy_through_the_substeps() {
    // Undamped, fixed sides, two-node footprints (weights 0.7 / 0.3) subcycled as much as the
    // soil's step allows (m = 38): a load held and released, then free vibration. The energy
    // of rail, pads and soil read at the half-step velocities oscillates (by 6-9 % here, as
    // much with the one-node bodies), but its mean does not drift: the mean over the last
    // 0.1 s equals the mean over the first 0.1 s after the release within 1 %.
    let mut track = build_on(false, None, Support::TwoNodes);
    let (mut early, mut late) = ((0.0, 0), (0.0, 0));
    while track.rail().time() < 0.6 {
        track.step(|t, _, loads| {
            if t < 0.05 {
                loads.push((4.2, 20e3));
            }
        });
        let t = track.rail().time();
        let (k, s) = track.energy();
        if t > 0.06 && t <= 0.16 {
            early = (early.0 + k + s, early.1 + 1);
        } else if t > 0.5 {
            late = (late.0 + k + s, late.1 + 1);
        }
    }
    let (e0, e1) = (early.0 / early.1 as f64, late.0 / late.1 as f64);
    eprintln!("mean energy {e0:.4e} J after the release, {e1:.4e} J at the end");
    assert!(e0 > 0.0);
    assert!((e1 / e0 - 1.0).abs() < 0.01, "{e1} vs {e0}");
}

/// The mean energy of the system over the first 0.1 s after a 20 kN load held on the rail
/// for 0.05 s is released, and over the last 0.1 s before `end` (s); None when it blew up.
fn energy_after_release(track: &mut CoupledTrack, end: f64) -> Option<(f64, f64)> {
    let (mut early, mut late) = ((0.0, 0), (0.0, 0));
    while track.rail().time() < end {
        track.step(|t, _, loads| {
            if t < 0.05 {
                loads.push((4.2, 20e3));
            }
        });
        let t = track.rail().time();
        let (k, s) = track.energy();
        if !(k + s).is_finite() || k + s > 1e3 {
            return None;
        }
        if t > 0.06 && t <= 0.16 {
            early = (early.0 + k + s, early.1 + 1);
        } else if t > end - 0.1 {
            late = (late.0 + k + s, late.1 + 1);
        }
    }
    Some((early.0 / early.1 as f64, late.0 / late.1 as f64))
}

#[test]
fn railpads_on_single_nodes_are_stable_for_every_pad_stiffness() {
    // Pads on single ballast-top nodes (25.6 kg) are fast oscillators. At the longest soil
    // step the coupling allows (`CoupledTrack::max_substeps`: within the railpads' resonance
    // step), for pad stiffnesses from 10 MN/m to 100 GN/m (16 values), each pad damped at 5 %
    // of critical on its node (the least a run accepts there, `least_pad_damping`) and
    // nothing else damped: after a load's release the mean energy over the last 0.1 s of
    // 1.2 s is at most 1 % above the first 0.1 s (the pads only take energy out). Measured
    // before the fix, at the soil's own step: 0.4 GN/m grew 1.57x. Undamped, the
    // rail's modes that move the node keep narrow bands below the bound (63 MN/m: 2.3x in
    // 1.6 s, overflow by 3.2 s), which 0.4 % of critical already closes (docs/fem.md).
    // The 16 stiffnesses are independent runs: in parallel, checked in order.
    let runs: Vec<_> = (0..16)
        .into_par_iter()
        .map(|i| {
            let k = 1e7 * 10f64.powf(i as f64 / 3.75);
            let mut track = build_with(false, None, Support::Node, (k, 0.05));
            let free = parts(false, Support::Node, (k, 0.05)).0.time_step();
            let h = track.soil().time_step();
            let (m, rail) = (track.substeps(), track.rail().time_steps().1);
            let bound = (m + 1) as f64 * rail < free;
            let energy = energy_after_release(&mut track, 1.2);
            eprintln!(
                "pads {k:.3e} N/m: soil step {h:.3e} s (m = {m}), mean energies {energy:?} J"
            );
            (k, bound, energy)
        })
        .collect();
    let mut bound = 0;
    for (k, binds, energy) in runs {
        bound += usize::from(binds);
        let (e0, e1) = energy.unwrap_or_else(|| panic!("pads of {k:.3e} N/m: blew up"));
        assert!(e1 < 1.01 * e0, "pads of {k:.3e} N/m: {e1} vs {e0}");
    }
    assert!(
        bound >= 5,
        "the resonance step binds on the stiff pads: {bound}"
    );
}

#[test]
fn a_soil_step_above_the_railpads_resonance_is_refused() {
    // 1 GN/m pads on single nodes: their resonance step is below the soil's, and the
    // coupling refuses a soil step above it, naming the resonance.
    let (explicit, rail, pads) = parts(false, Support::Node, (1e9, 0.0));
    let resonance = CoupledTrack::resonance_step(&explicit, &rail, &pads);
    assert!(resonance < explicit.time_step(), "{resonance}");
    let m = (explicit.time_step() / rail.time_steps().1) as usize;
    assert!(m as f64 * rail.time_steps().1 > resonance);
    let err = CoupledTrack::new(explicit, rail, pads, m)
        .err()
        .expect("refused");
    assert!(err.to_string().contains("resonate"), "{err}");
}
