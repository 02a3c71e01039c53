//! A train passage over the coupled 3D model: quarter-car vehicles (eq. 6.17-6.18) at a low
//! speed on a smooth rail load the track like their static wheel loads (the suspension is
//! hardly excited), and the passage's checks (a train longer than the model without a
//! lead-in, a receiver outside the mesh) are errors.

use critvel_core::methods::fem::mesh::{LayerMesh, MeshSpec};
use critvel_core::methods::fem::passage::{self, Passage};
use critvel_core::methods::fem::receivers::Receiver;
use critvel_core::methods::fem::sleeper_beam::SleeperBeam;
use critvel_core::methods::fem::sleepers::{SleeperKind, SleeperSides, SleeperSpec};
use critvel_core::methods::fem::track_model::{self, PadSpec, RailSpec, TrackModelSpec};
use critvel_core::methods::fem::vehicle::{QuarterCar, GRAVITY};
use critvel_core::methods::fem::{Face, FemMaterial, Precision, VOID};
use critvel_core::physics::soil::Material;

const LENGTH: f64 = 12.0;

fn spec() -> TrackModelSpec {
    let ballast = Material::new(130e6, 0.3, 1800.0, 0.0).unwrap();
    let soil = Material::new(40e6, 0.4, 1800.0, 0.0).unwrap();
    TrackModelSpec {
        mesh: MeshSpec {
            length: LENGTH,
            x_element: 0.3,
            width: 5.0,
            fine_width: 2.0,
            y_element: 0.25,
            y_element_max: 1.0,
            y_breaks: Vec::new(),
            z_breaks: Vec::new(),
            stretch: 1.2,
            layers: vec![
                LayerMesh {
                    thickness: 0.4,
                    element_size: 0.2,
                    material: 0,
                },
                LayerMesh {
                    thickness: 3.0,
                    element_size: 0.6,
                    material: 1,
                },
            ],
            regions: Vec::new(),
        },
        materials: vec![
            FemMaterial::with_damping_ratio(ballast, 0.03, 5.0, 20.0),
            FemMaterial::with_damping_ratio(soil, 0.03, 5.0, 20.0),
        ],
        base: Face::Fixed,
        sides: Face::Absorbing,
        rail: RailSpec {
            bending_stiffness: 6.45e6,
            mass: 60.0,
            element_length: 0.15,
            y: 0.75,
        },
        pads: PadSpec {
            stiffness: 150e6,
            damping: 20e3,
            spacing: 0.6,
            first: 0.45,
        },
        sleepers: Some(SleeperSpec {
            kind: SleeperKind::Embedded,
            sides: SleeperSides::Free,
            width: 0.3,
            half_length: 1.25,
            height: 0.2,
            mass: 250.0,
            beam: None,
        }),
        safety: 0.9,
        substeps: None,
        time_step: None,
        wheel_stiffness: 0.0,
        overrides: Default::default(),
        precision: Precision::Double,
    }
}

/// A quarter car of a passenger coach carrying `load` (N) on its wheel.
fn car(load: f64) -> QuarterCar {
    let (bogie, wheel) = (1200.0, 850.0);
    QuarterCar {
        body_mass: load / GRAVITY - bogie - wheel,
        bogie_mass: bogie,
        wheel_mass: wheel,
        secondary_stiffness: 2e5,
        secondary_damping: 2e4,
        primary_stiffness: 1e6,
        primary_damping: 1e4,
        hertz: 1e9,
    }
}

/// Two wheels 2.5 m apart, 80 kN each, at 10 m/s, entering over a 3 m lead-in; the rail's
/// peak deflection and its smallest contact force.
fn passage(vehicles: bool) -> (f64, Option<(f64, f64)>) {
    let (peak, contact, _) = passage_in(vehicles, Precision::Double, SleeperKind::Embedded);
    (peak, contact)
}

/// [`passage`] with the kernel's `precision` and sleepers of `kind`; also the rail's
/// history at 6 m.
fn passage_in(
    vehicles: bool,
    precision: Precision,
    kind: SleeperKind,
) -> (f64, Option<(f64, f64)>, Vec<f64>) {
    let load = 80e3;
    let mut s = spec();
    s.precision = precision;
    s.sleepers.as_mut().unwrap().kind = kind;
    if vehicles {
        s.wheel_stiffness = car(load).contact_stiffness();
    }
    let mut model = track_model::build(&s).unwrap();
    let wheels = vec![(0.0, load), (2.5, load)];
    let p = Passage {
        speed: 10.0,
        vehicles: if vehicles {
            wheels.iter().map(|w| car(w.1)).collect()
        } else {
            Vec::new()
        },
        wheels,
        start: 0.0,
        ramp: 3.0,
        duration: 0.9,
    };
    p.validate(LENGTH).unwrap();
    p.check_step(model.track.rail().time_steps().1).unwrap();
    let probe = Receiver::Rail { x: 6.0 }.locate(&model, "rail").unwrap();
    let r = passage::run(&mut model, &p, &[probe], 1, |_, _| {}).unwrap();
    let peak = r.histories[0].iter().copied().fold(0.0, f64::max);
    (peak, r.contact, r.histories[0].clone())
}

#[test]
fn single_precision_gives_the_double_precision_passage() {
    // The kernel in f32 (`Precision::Single`), u, v and their update in f64: each step's
    // internal forces differ by about 1e-7 of the element forces, so the rail's history
    // (embedded rigid and flexible sleepers, constant loads and quarter cars) must stay
    // within 1e-6 of its peak of the double-precision run: measured 6e-8 to 8e-8 (the
    // f64 state keeps the roundings from accumulating), where a 0.5 % difference of the
    // peak is what a user may accept. An error in the f32 copies of any node (a body's,
    // a nudged footprint's) is of the size of the deflection or grows without bound.
    for (vehicles, kind) in [
        (false, SleeperKind::Embedded),
        (true, SleeperKind::Embedded),
        (false, SleeperKind::Flexible),
    ] {
        let (peak, _, double) = passage_in(vehicles, Precision::Double, kind);
        let (peak32, _, single) = passage_in(vehicles, Precision::Single, kind);
        let worst = double
            .iter()
            .zip(&single)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        eprintln!(
            "{kind:?}, vehicles {vehicles}: peak {peak:.6e} m double, {peak32:.6e} m single; largest difference {:.2e} of the peak",
            worst / peak
        );
        assert!(peak > 1e-4, "the rail deflects: {peak}");
        assert!(worst <= 1e-6 * peak, "{kind:?}: {worst:e} of {peak:e}");
    }
}

#[test]
fn slow_quarter_cars_load_the_track_like_their_static_wheel_loads() {
    let (constant, none) = passage(false);
    let (cars, contact) = passage(true);
    assert!(none.is_none());
    let (lo, hi) = contact.expect("the wheels reach the model");
    eprintln!(
        "rail peak: constant loads {:.4} mm, quarter cars {:.4} mm; contact force {:.1}-{:.1} kN",
        constant * 1e3,
        cars * 1e3,
        lo / 1e3,
        hi / 1e3
    );
    assert!(constant > 1e-4, "the rail deflects: {constant}");
    // The smooth hand-over and a smooth rail leave the suspension nearly at rest: the
    // contact force stays within 5 % of the 80 kN wheel load, the rail within 2 %.
    assert!(lo > 0.95 * 80e3 && hi < 1.05 * 80e3, "{lo} {hi}");
    assert!((cars / constant - 1.0).abs() < 0.02, "{cars} vs {constant}");
}

#[test]
fn a_long_train_needs_a_lead_in_and_receivers_must_lie_in_the_mesh() {
    let p = Passage {
        speed: 10.0,
        wheels: vec![(0.0, 80e3), (30.0, 80e3)],
        start: 0.0,
        ramp: 0.0,
        duration: 1.0,
        vehicles: Vec::new(),
    };
    let Err(e) = p.validate(LENGTH) else {
        panic!("a 30 m train on a 12 m model without a lead-in must be refused")
    };
    assert!(e.name.contains("lead_in"), "{e}");
    let model = track_model::build(&spec()).unwrap();
    for (r, key) in [
        (Receiver::Rail { x: 20.0 }, "x"),
        (
            Receiver::Ground {
                x: 6.0,
                y: 9.0,
                z: 0.0,
            },
            "y",
        ),
        (
            Receiver::Ground {
                x: 6.0,
                y: 0.0,
                z: 5.0,
            },
            "z",
        ),
    ] {
        let Err(e) = r.locate(&model, "probe") else {
            panic!("{r:?} lies outside the mesh")
        };
        assert!(e.name.ends_with(&format!("probe.{key}")), "{e}");
    }
}

#[test]
fn void_beside_the_ballast_stays_at_rest_and_the_track_still_deflects() {
    use critvel_core::methods::fem::mesh::Region;
    let mut s = spec();
    s.mesh.regions.push(Region {
        name: "air".into(),
        min: [0.0, 1.5, 0.0],
        max: [LENGTH, 5.0, 0.4],
        material: VOID,
    });
    let mut model = track_model::build(&s).unwrap();
    let p = Passage {
        speed: 10.0,
        wheels: vec![(0.0, 80e3)],
        start: 3.5,
        ramp: 3.0,
        duration: 0.1,
        vehicles: Vec::new(),
    };
    let probe = Receiver::Rail { x: 4.5 }.locate(&model, "rail").unwrap();
    let r = passage::run(&mut model, &p, &[probe], 1, |_, _| {}).unwrap();
    assert!(r.histories[0].iter().any(|&w| w > 1e-5));
    // Nodes above the ground beside the ballast (y > 1.5 m, z < 0.4 m) touch void only.
    let soil = model.track.soil();
    let g = soil.grid();
    let (nx, y, z) = (g.x.nodes().len(), g.y.nodes(), g.z.nodes());
    let mut checked = 0;
    for (k, &zk) in z.iter().enumerate() {
        for (j, &yj) in y.iter().enumerate() {
            if yj > 1.5 + 1e-9 && zk < 0.4 - 1e-9 {
                for i in 0..nx {
                    let n = g.node(i, j, k);
                    assert!(soil.displacements()[3 * n..3 * n + 3]
                        .iter()
                        .all(|&u| u == 0.0));
                    checked += 1;
                }
            }
        }
    }
    assert!(checked > 100, "{checked}");
}

#[test]
fn free_sided_sleepers_rest_on_the_ballast_and_carry_their_load_through_their_base() {
    // The layout: above the sleepers' base (0.2 m) every element is a sleeper's or void (the
    // crib and the shoulder left out); below it the bonded and the free layouts are the same.
    let bonded = {
        let mut s = spec();
        s.sleepers.as_mut().unwrap().sides = SleeperSides::Bonded;
        s
    };
    let free = spec();
    let (grid, free_layout) = track_model::element_layout(&free).unwrap();
    let (_, bonded_layout) = track_model::element_layout(&bonded).unwrap();
    let sleeper = free.materials.len() as u16;
    let [ex, ey, ez] = grid.shape();
    let (mut sleepers, mut cleared) = (0, 0);
    for k in 0..ez {
        let zc = 0.5 * (grid.z.nodes()[k] + grid.z.nodes()[k + 1]);
        for j in 0..ey {
            for i in 0..ex {
                let e = grid.element(i, j, k);
                let (f, b) = (free_layout[e], bonded_layout[e]);
                if zc < 0.2 {
                    assert!(f == sleeper || f == VOID, "element ({i}, {j}, {k}): {f}");
                    assert_eq!(f == sleeper, b == sleeper);
                    sleepers += usize::from(f == sleeper);
                    cleared += usize::from(f == VOID && b == 0);
                } else {
                    assert_eq!(f, b, "element ({i}, {j}, {k})");
                }
            }
        }
    }
    assert!(sleepers > 0 && cleared > sleepers, "{sleepers} {cleared}");

    // A slow axle: the free-sided track is softer (no crib ties the sleepers together in
    // shear, no shoulder holds their ends), and not by more than the bonded ballast's share.
    let rail = |spec: &TrackModelSpec| {
        let mut model = track_model::build(spec).unwrap();
        let p = Passage {
            speed: 10.0,
            wheels: vec![(0.0, 80e3)],
            start: 3.5,
            ramp: 3.0,
            duration: 0.15,
            vehicles: Vec::new(),
        };
        let probe = Receiver::Rail { x: 4.5 }.locate(&model, "rail").unwrap();
        let r = passage::run(&mut model, &p, &[probe], 1, |_, _| {}).unwrap();
        r.histories[0].iter().copied().fold(0.0, f64::max)
    };
    let (free_peak, bonded_peak) = (rail(&free), rail(&bonded));
    eprintln!("rail: free sides {free_peak:.4e} m, bonded {bonded_peak:.4e} m");
    assert!(
        free_peak > 1.02 * bonded_peak && free_peak < 1.5 * bonded_peak,
        "{free_peak} vs {bonded_peak}"
    );

    // Sleepers that pitch and bend (30 GPa, 0.3 m x 0.2 m: EI 6 MN m2) carry the rail seat's
    // load less evenly than the rigid ones, and more evenly than the flexible footprint with
    // no stiffness at all: the rail deflects between the two.
    let beam = {
        let mut s = spec();
        s.sleepers.as_mut().unwrap().beam = Some(SleeperBeam {
            youngs_modulus: 30e9,
            modes: 2,
        });
        s
    };
    let flexible = {
        let mut s = spec();
        s.sleepers.as_mut().unwrap().kind = SleeperKind::Flexible;
        s
    };
    let (beam_peak, flexible_peak) = (rail(&beam), rail(&flexible));
    eprintln!("rail: beam sleepers {beam_peak:.4e} m, flexible {flexible_peak:.4e} m");
    assert!(
        beam_peak > 1.01 * free_peak && beam_peak < flexible_peak,
        "rigid {free_peak}, beam {beam_peak}, flexible {flexible_peak}"
    );
}

#[test]
fn without_damping_or_absorbing_faces_the_work_of_the_loads_is_stored() {
    // Undamped materials and pads, fixed ends, far side and base: a closed system, so the
    // work of the moving loads (sum of P v dt over the rail substeps) must equal the kinetic
    // and strain energy at the end; with embedded (rigid) and with flexible sleepers.
    // With sleepers that pitch and bend the bodies' own bending energy is stored too.
    let beam = Some(SleeperBeam {
        youngs_modulus: 30e9,
        modes: 2,
    });
    for (kind, sides, beam) in [
        (SleeperKind::Embedded, SleeperSides::Free, None),
        (SleeperKind::Embedded, SleeperSides::Bonded, None),
        (SleeperKind::Embedded, SleeperSides::Free, beam),
        (SleeperKind::Flexible, SleeperSides::Free, None),
    ] {
        closed_passage_stores_the_work(kind, sides, beam);
    }
}

fn closed_passage_stores_the_work(
    kind: SleeperKind,
    sides: SleeperSides,
    beam: Option<SleeperBeam>,
) {
    let mut s = spec();
    let sleepers = s.sleepers.as_mut().unwrap();
    sleepers.kind = kind;
    sleepers.sides = sides;
    sleepers.beam = beam;
    for m in &mut s.materials {
        m.alpha = 0.0;
        m.beta = 0.0;
    }
    s.pads.damping = 0.0;
    s.sides = Face::Fixed;
    let mut model = track_model::build(&s).unwrap();
    let p = Passage {
        speed: 10.0,
        wheels: vec![(0.0, 80e3), (2.5, 80e3)],
        start: 0.0,
        ramp: 3.0,
        duration: 0.6,
        vehicles: Vec::new(),
    };
    let r = passage::run(&mut model, &p, &[], 10, |_, _| {}).unwrap();
    let e = r.energy;
    let stored = e.kinetic + e.strain;
    eprintln!(
        "{kind:?} {sides:?} beam {}: work {:.6e} J, stored {stored:.6e} J (kinetic {:.3e}, strain {:.3e}): {:.3e}",
        beam.is_some(),
        e.work,
        e.kinetic,
        e.strain,
        e.dissipated() / e.work
    );
    assert!(e.work > 1.0, "the loads do work: {}", e.work);
    assert!(
        (e.dissipated() / e.work).abs() < 0.01,
        "{} vs {stored}",
        e.work
    );
}

/// The cost estimate made before the model is built has the built model's soil step, its
/// element count and its rail substeps (the rail's bound without the far side of the pads,
/// so at most the built model's).
#[test]
fn the_cost_estimate_has_the_built_models_step_and_size() {
    use critvel_core::methods::fem::cost;
    for kind in [SleeperKind::Embedded, SleeperKind::Flexible] {
        let mut s = spec();
        if let Some(sleepers) = &mut s.sleepers {
            sleepers.kind = kind;
        }
        let estimate = cost::estimate(&s, 0.5).unwrap();
        let model = track_model::build(&s).unwrap();
        let dt = model.track.soil().time_step();
        // The same bound from the same elements: equal but for the order of the pairs'
        // floating-point minimum (1e-12 relative seen).
        assert!(
            (estimate.time_step / dt - 1.0).abs() < 1e-9,
            "{kind:?}: {} vs {dt}",
            estimate.time_step
        );
        assert_eq!(estimate.elements, model.elements);
        assert!((estimate.steps - (0.5 / dt).ceil()).abs() <= 1.0);
        let substeps = model.track.substeps() as f64;
        assert!(
            estimate.substeps <= substeps && estimate.substeps >= 0.5 * substeps,
            "{kind:?}: {} estimated, {substeps} built",
            estimate.substeps
        );
    }
}
