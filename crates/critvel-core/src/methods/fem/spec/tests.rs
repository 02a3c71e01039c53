use super::*;
use crate::methods::fem::columns::ColumnPattern;
use crate::physics::train::Axle;

/// A small model: 6 m x 3 m, two layers, the rail on pads without sleepers, 30 m/s (the
/// module's example; the passage's tests run it too).
pub(crate) fn small() -> FemSpec {
    let soil = |e: f64| MaterialSpec {
        youngs_modulus: e,
        poisson_ratio: 0.3,
        density: 1800.0,
        damping: Damping::default(),
    };
    let mut spec = FemSpec::new(
        30.0,
        MeshKeys::new(6.0, 3.0, 0.3, 0.25),
        vec![
            FemLayer::new(0.6, 0.3, soil(150e6)),
            FemLayer::new(1.5, 0.5, soil(60e6)),
        ],
        RailKeys::new(6.4e6, 60.0),
        RailpadKeys::new(200e6),
    );
    // A bare rail: its pads on single nodes need damping (docs/fem.md "The rail's
    // substeps").
    spec.railpads.damping = Some(20e3);
    spec.max_frequency = Some(5.0);
    spec
}

/// One axle of 180 kN.
pub(crate) fn one_axle() -> Train {
    Train::new(vec![Axle {
        position: 0.0,
        load: 180e3,
    }])
    .unwrap()
}

/// [`small`] over 0.02 s.
fn short() -> FemSpec {
    let mut spec = small();
    spec.duration = Some(0.02);
    spec
}

fn refusal(spec: &FemSpec) -> String {
    spec.validate(&one_axle()).unwrap_err().to_string()
}

/// A library caller's number outside its range gets the message a case file's gets: the key
/// as the case file writes it, the value and the range of `domain::FEM`.
#[test]
fn a_spec_out_of_range_is_refused_as_the_case_file_is() {
    assert!(short().validate(&one_axle()).is_ok());
    let mut spec = short();
    spec.layers[1].material.density = 0.5;
    assert_eq!(
        refusal(&spec),
        "fem.layers[2].density = 0.5: outside the range critvel accepts, 1 to 30000 kg/m3 \
         (docs/input-ranges.md)"
    );
    let mut spec = short();
    spec.mesh.stretch = Some(4.0);
    assert_eq!(
        refusal(&spec),
        "fem.mesh.stretch = 4: outside the range critvel accepts, 1 to 3 (docs/input-ranges.md)"
    );
    let mut spec = short();
    spec.speed = 1e300;
    assert!(refusal(&spec).starts_with("fem.speed = 1e300: outside the range"));
    let mut spec = short();
    spec.substeps = Some(0);
    assert!(refusal(&spec).starts_with("fem.substeps = 0: outside the range"));
    let mut spec = short();
    spec.receivers = Some(vec![(
        "deep".into(),
        Receiver::Ground {
            x: 3.0,
            y: -1.0,
            z: 0.0,
        },
    )]);
    assert!(refusal(&spec).starts_with("fem.receivers[1].y = -1: outside the range"));
    let mut spec = short();
    spec.columns = vec![FemColumns {
        name: None,
        layout: ColumnLayout {
            pattern: ColumnPattern::Single {
                x: 3.0,
                y: 0.0,
                depth: 2e3,
            },
            diameter: 0.6,
            top: 0.6,
        },
        material: spec.layers[0].material,
    }];
    assert!(refusal(&spec).starts_with("fem.columns[1].depth = 2000: outside the range"));
}

/// Every key the spec's check walks has a range (it panics on one without): a spec with
/// every number given passes, and the patterns read entries as `[]`.
#[test]
fn every_key_checked_has_a_range() {
    assert_eq!(
        ranges::pattern("layers[2].position[1]"),
        "layers[].position[]"
    );
    let mut spec = short();
    give_run_keys(&mut spec);
    give_track_keys(&mut spec);
    give_record_keys(&mut spec);
    ranges::check(&spec).unwrap();
}

/// The run's own keys, the mesh's, a region and two column layouts.
fn give_run_keys(spec: &mut FemSpec) {
    spec.start = Some(-1.0);
    spec.lead_in = Some(1.0);
    spec.safety = Some(0.8);
    spec.substeps = Some(2);
    spec.time_step = Some(1e-4);
    spec.damping_frequencies = Some([4.0, 30.0]);
    spec.elements_per_wavelength = Some(6.0);
    spec.record_every = Some(2);
    spec.mesh.fine_width = Some(2.0);
    spec.mesh.y_element_max = Some(0.5);
    spec.mesh.stretch = Some(1.2);
    spec.layers[0].material.damping = Damping::Ratio(0.02);
    spec.regions = vec![FemRegion {
        name: None,
        min: [0.0, 0.0, 0.0],
        max: [1.0, 1.0, 1.0],
        material: Some(spec.layers[1].material),
    }];
    let ladder = ColumnPattern::Ladder {
        wall_y: 2.0,
        from: 1.0,
        count: 3,
        column_spacing: 0.5,
        wall_depth: 1.0,
        deep_depth: Some(1.5),
        transverse_spacing: 1.0,
        transverse_depth: 1.0,
    };
    let grid = ColumnPattern::Grid {
        from: 1.0,
        count: 2,
        spacing: 1.0,
        y_from: 0.0,
        y_count: 2,
        y_spacing: 1.0,
        depth: 1.0,
    };
    spec.columns = [ladder, grid]
        .into_iter()
        .map(|pattern| FemColumns {
            name: None,
            layout: ColumnLayout {
                pattern,
                diameter: 0.6,
                top: 0.6,
            },
            material: spec.layers[1].material,
        })
        .collect();
}

/// The rail's, the pads', the sleepers' and the vehicles' keys.
fn give_track_keys(spec: &mut FemSpec) {
    spec.rail.element_length = Some(0.3);
    spec.rail.y = Some(0.75);
    spec.railpads.spacing = Some(0.6);
    spec.railpads.first = Some(0.3);
    spec.sleepers = Some(SleeperKeys {
        kind: Default::default(),
        width: 0.3,
        half_length: 1.3,
        height: Some(0.2),
        mass: Some(300.0),
        sides: None,
        bending: Some(SleeperBending::Beam),
        youngs_modulus: Some(30e9),
        modes: Some(2),
    });
    spec.vehicles = Some(VehicleKeys {
        preset: None,
        bogie_mass: Some(1000.0),
        wheel_mass: Some(800.0),
        primary_stiffness: Some(1e6),
        primary_damping: Some(1e4),
        secondary_stiffness: Some(2e5),
        secondary_damping: Some(2e4),
        hertz: Some(1e9),
    });
}

/// A ground receiver, the outputs, the soil's records and the iteration.
fn give_record_keys(spec: &mut FemSpec) {
    spec.receivers = Some(vec![(
        "ground".into(),
        Receiver::Ground {
            x: 3.0,
            y: 1.0,
            z: 0.5,
        },
    )]);
    spec.output = OutputKeys {
        surface_every: Some(10),
        volume_times: vec![0.01],
        contour_time: Some(0.01),
        velocities: true,
        spectra: true,
        spectra_max_frequency: Some(50.0),
    };
    spec.soil = SoilOutputKeys {
        stress_points: vec![("p".into(), [3.0, 0.0, 1.0])],
        strains: Some(StrainKeys {
            depths: vec![1.0],
            y: Some(0.0),
            time: Some(0.01),
            every: Some(5),
        }),
    };
    spec.equivalent_linear = Some(FemEquivalentLinear {
        settings: Default::default(),
        mode: Default::default(),
        start: Default::default(),
    });
}
