//! The three methods through the library's public API alone, as a user of `critvel-core`
//! without the command line would call them: the dispersion method's critical speed of thesis
//! Profile 3 (Table 4.2 and the open peer: 78.22 m/s), a DAF curve of the semi-analytical
//! method on a Winkler beam (closed form 1 / sqrt(1 - a^2)) and a short 3D passage built from
//! a `FemSpec` (the same rules the `critvel fem` command applies).

use crate::common;

use critvel_core::analytical::{winkler_critical_speed, winkler_undamped_daf};
use critvel_core::methods::dispersion::{critical_speed, linear_grid, DispersionOptions};
use critvel_core::methods::fem::receivers::Receiver;
use critvel_core::methods::fem::sleepers::SleeperKind;
use critvel_core::methods::fem::spec::{
    Damping, FemLayer, FemSpec, MaterialSpec, MeshKeys, RailKeys, RailpadKeys, SleeperKeys,
};
use critvel_core::methods::fem::FemError;
use critvel_core::methods::semi_analytical::grid::{automatic_grid, GridOverrides};
use critvel_core::methods::semi_analytical::{daf_curve, SpeedCase};
use critvel_core::physics::foundation::{Foundation, WinklerFoundation};
use critvel_core::physics::track::{BeamTrack, Track};
use critvel_core::physics::train::{Axle, Train};
use critvel_core::progress::Unwatched;

fn one_axle(load: f64) -> Train {
    Train::new(vec![Axle {
        position: 0.0,
        load,
    }])
    .unwrap()
}

#[test]
fn critical_speed_of_profile_3() {
    let profile = common::profile3();
    let track = common::table41_ballasted();
    let r = critical_speed(
        &profile,
        &track,
        &linear_grid(0.5, 60.0, 200),
        &DispersionOptions::default(),
    )
    .unwrap();
    let c = r.critical().expect("a crossing");
    // 0.2 %: the grid-independent root against the published 78.22 m/s (four digits).
    assert!((c.speed / 78.22 - 1.0).abs() < 2e-3, "{c:?}");
}

#[test]
fn daf_curve_of_a_winkler_beam() {
    let (ei, mass, k) = (12.9e6, 610.0, 40e6);
    let track = Track::Beam(BeamTrack {
        rail_bending_stiffness: ei,
        rail_mass: mass,
        foundation_stiffness: 0.0,
    });
    let bed = Foundation::Winkler(WinklerFoundation::new(k, 0.0).unwrap());
    let train = one_axle(100e3);
    let grid = automatic_grid(&train, &track, &bed, GridOverrides::default()).unwrap();
    let c_cr = winkler_critical_speed(k, ei, mass);
    let cases: Vec<SpeedCase> = [0.3, 0.7]
        .iter()
        .map(|a| SpeedCase {
            speed: a * c_cr,
            foundation: bed.clone(),
        })
        .collect();
    let curve = daf_curve(&track, &train, &bed, &cases, grid, &Unwatched).unwrap();
    for (daf, a) in curve.daf().iter().zip([0.3, 0.7]) {
        // 1 %: the window and wavenumber grid's truncation (tests/suite/semi_analytical.rs).
        let exact = winkler_undamped_daf(a);
        assert!(
            (daf / exact - 1.0).abs() < 0.01,
            "a = {a}: {daf} vs {exact}"
        );
    }
}

/// A 6 m x 3 m half model: 0.6 m of ballast over 1.8 m of soil, embedded sleepers, one
/// 180 kN axle at 30 m/s.
fn small_fem() -> FemSpec {
    let material = |e: f64, nu: f64, rho: f64| MaterialSpec {
        youngs_modulus: e,
        poisson_ratio: nu,
        density: rho,
        damping: Damping::Ratio(0.02),
    };
    let mut spec = FemSpec::new(
        30.0,
        MeshKeys::new(6.0, 3.0, 0.3, 0.25),
        vec![
            FemLayer::new(0.6, 0.3, material(150e6, 0.3, 1700.0)),
            FemLayer::new(1.8, 0.6, material(60e6, 0.35, 1900.0)),
        ],
        RailKeys::new(6.4e6, 60.0),
        RailpadKeys::new(200e6),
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
    spec.max_frequency = Some(5.0);
    spec.duration = Some(0.12);
    spec.lead_in = Some(1.0);
    spec.receivers = Some(vec![
        ("rail".into(), Receiver::Rail { x: 3.0 }),
        ("sleeper".into(), Receiver::Sleeper { x: 3.0 }),
    ]);
    spec
}

#[test]
fn a_small_fem_passage() {
    let run = small_fem().validate(&one_axle(180e3)).unwrap();
    // The defaults the spec filled in: the first pad on an element centre under sleepers,
    // the rail element half the mesh's (0.3 m misses the pad at 0.45 m).
    assert!((run.spec.pads.first - 0.45).abs() < 1e-12);
    assert_eq!(run.spec.rail.element_length, 0.15);
    let (model, result) = run.run(|_, _| {}).unwrap();
    let dt = model.track.soil().time_step();
    assert_eq!(result.steps, (0.12 / dt).ceil() as u64);
    let [rail, sleeper] = [&result.histories[0], &result.histories[1]].map(|h| {
        assert!(h.iter().all(|v| v.is_finite()));
        h.iter().copied().fold(f64::MIN, f64::max)
    });
    // The wheel passes x = 3 m at 0.1 s: the rail goes down, and further than the sleeper
    // under it by the pad's compression.
    assert!(
        rail > 0.0 && sleeper > 0.0 && rail > sleeper,
        "{rail} {sleeper}"
    );
}

#[test]
fn the_fem_spec_holds_the_rules() {
    // An element along the track that does not divide the model's length.
    let mut spec = small_fem();
    spec.mesh.x_element = 0.35;
    let e = spec.validate(&one_axle(180e3)).unwrap_err();
    assert!(
        matches!(&e, FemError::Parameter(p) if p.name == "fem.mesh.x_element"),
        "{e}"
    );
    // A soil too soft for its elements at the highest frequency.
    let mut spec = small_fem();
    spec.max_frequency = Some(50.0);
    let e = spec.validate(&one_axle(180e3)).unwrap_err();
    assert!(matches!(&e, FemError::Unresolved { .. }), "{e}");
    // Embedded sleepers need a height.
    let mut spec = small_fem();
    spec.sleepers.as_mut().unwrap().height = None;
    let e = spec.validate(&one_axle(180e3)).unwrap_err();
    assert!(
        matches!(&e, FemError::Input { key, .. } if key == "fem.sleepers.height"),
        "{e}"
    );
}
