//! Ground-improvement columns (thesis §7.3.2, the ladder layout of fig. 7.10): the layout
//! generator against a hand-drawn case, element by element; every column face a node of the
//! Ledsgård mesh; bad layouts refused naming their key; and the share of a static load that a
//! stiff column carries against the
//! parallel-spring composite, F_c / F = E_c A_c / (E_c A_c + E_s A_s) (equal strain; exact for
//! nu = 0 under a rigid plate with rollers on the sides).

use critvel_core::methods::fem::columns::{square_side, ColumnLayout, ColumnPattern};
use critvel_core::methods::fem::grid::Grid;
use critvel_core::methods::fem::spec::{
    Damping, FemColumns, FemLayer, FemSpec, MaterialSpec, MeshKeys, RailKeys, RailpadKeys,
    SleeperKeys,
};
use critvel_core::methods::fem::statics::solve_static;
use critvel_core::methods::fem::stress::{centre_strain, hooke};
use critvel_core::methods::fem::track_model::element_layout;
use critvel_core::methods::fem::{sleepers::SleeperKind, FemError};
use critvel_core::methods::fem::{Explicit, Face, Faces, Model};
use critvel_core::physics::train::{Axle, Train};

fn material(e: f64, nu: f64, rho: f64) -> MaterialSpec {
    MaterialSpec {
        youngs_modulus: e,
        poisson_ratio: nu,
        density: rho,
        damping: Damping::default(),
    }
}

/// The diameter whose square of equal area is `a` (m) wide.
fn diameter_of_side(a: f64) -> f64 {
    2.0 * a / std::f64::consts::PI.sqrt()
}

fn one_axle() -> Train {
    Train::new(vec![Axle {
        position: 0.0,
        load: 100e3,
    }])
    .unwrap()
}

/// A 3.6 m x 3.0 m x 3.6 m half model of 0.3 m cubes: 0.6 m of track over 3 m of soil, the
/// rail at y = 0.6 m (a node of the 0.3 m grid), no sleepers.
fn small_spec() -> FemSpec {
    let mut spec = FemSpec::new(
        20.0,
        MeshKeys::new(3.6, 3.0, 0.3, 0.3),
        vec![
            FemLayer::new(0.6, 0.3, material(150e6, 0.3, 1800.0)),
            FemLayer::new(3.0, 0.3, material(50e6, 0.3, 1800.0)),
        ],
        RailKeys::new(6.4e6, 60.0),
        RailpadKeys::new(200e6),
    );
    spec.mesh.fine_width = Some(3.0);
    spec.rail.y = Some(0.6);
    spec.railpads.first = Some(0.3);
    spec.duration = Some(0.01);
    spec.lead_in = Some(0.5);
    spec.max_frequency = Some(5.0);
    spec
}

/// A ladder of 0.6 m square columns (D = 0.677 m): a longitudinal wall of five columns 0.45 m
/// apart centred on y = 1.5 m from x = 0.9 m (x 0.6 to 3.0 m), heads 0.6 m down, 1.2 m deep,
/// the first, third and fifth 2.4 m deep; transverse walls 0.6 m deep every 1.8 m (x = 0.9
/// and 2.7 m).
fn ladder() -> ColumnLayout {
    ColumnLayout {
        pattern: ColumnPattern::Ladder {
            wall_y: 1.5,
            from: 0.9,
            count: 5,
            column_spacing: 0.45,
            wall_depth: 1.2,
            deep_depth: Some(2.4),
            transverse_spacing: 1.8,
            transverse_depth: 0.6,
        },
        diameter: diameter_of_side(0.6),
        top: 0.6,
    }
}

#[test]
fn the_ladder_of_a_hand_drawn_case_is_placed_element_by_element() {
    let mut spec = small_spec();
    spec.columns = vec![FemColumns {
        name: Some("ladder".into()),
        layout: ladder(),
        material: material(500e6, 0.3, 1900.0),
    }];
    let run = spec.validate(&one_axle()).unwrap();
    let (grid, element_material) = element_layout(&run.spec).unwrap();
    assert_eq!(grid.shape(), [12, 10, 12], "0.3 m cubes throughout");
    // The plan of each 0.3 m element (x across the page, 12 cells; y down the page, rows
    // j = 0..9 from the symmetry plane) in four depth bands: '#' the columns' material.
    let bands: [(std::ops::Range<usize>, [&str; 10]); 4] = [
        // z 0.6-1.2 m: both transverse walls (y 0-1.2 m) and the longitudinal wall (y 1.2-1.8 m).
        (
            2..4,
            [
                "..##....##..",
                "..##....##..",
                "..##....##..",
                "..##....##..",
                "..########..",
                "..########..",
                "............",
                "............",
                "............",
                "............",
            ],
        ),
        // z 1.2-1.8 m: the longitudinal wall alone.
        (
            4..6,
            [
                "............",
                "............",
                "............",
                "............",
                "..########..",
                "..########..",
                "............",
                "............",
                "............",
                "............",
            ],
        ),
        // z 1.8-3.0 m: the deep columns 1, 3 and 5 (x 0.6-1.2, 1.5-2.1, 2.4-3.0 m).
        (
            6..10,
            [
                "............",
                "............",
                "............",
                "............",
                "..##.##.##..",
                "..##.##.##..",
                "............",
                "............",
                "............",
                "............",
            ],
        ),
        // z 0-0.6 m (the track) and 3.0-3.6 m: no column.
        (
            10..12,
            [
                "............",
                "............",
                "............",
                "............",
                "............",
                "............",
                "............",
                "............",
                "............",
                "............",
            ],
        ),
    ];
    let columns = 2; // materials: the two layers, then the columns'
    let mut checked = 0;
    for (planes, plan) in bands.iter().chain(std::iter::once(&(0..2, bands[3].1))) {
        for k in planes.clone() {
            for (j, row) in plan.iter().enumerate() {
                for (i, cell) in row.chars().enumerate() {
                    let m = element_material[grid.element(i, j, k)];
                    let layer = if k < 2 { 0 } else { 1 };
                    let expected = if cell == '#' { columns } else { layer };
                    assert_eq!(m, expected, "element ({i}, {j}, {k})");
                    checked += 1;
                }
            }
        }
    }
    assert_eq!(checked, grid.element_count());
}

/// Whether `v` is a node of `axis` (within 1e-9 m).
fn is_node(nodes: &[f64], v: f64) -> bool {
    nodes.iter().any(|&n| (n - v).abs() < 1e-9)
}

#[test]
fn every_column_face_is_a_node_of_the_ledsgard_mesh() {
    // The mesh of examples/ledsgard-3d-51ms.toml (0.3 m along, 0.25 m across over 3 m, the
    // layers graded to 0.6 m) and a ladder whose feet (8 m, 14 m, 7 m) fall inside the graded
    // marine clay, not on a layer interface.
    let m = |e: f64, nu: f64, rho: f64| MaterialSpec {
        damping: Damping::Ratio(0.04),
        ..material(e, nu, rho)
    };
    let mut spec = FemSpec::new(
        51.0,
        MeshKeys::new(12.0, 20.0, 0.3, 0.25),
        vec![
            FemLayer::new(0.5, 0.2, m(124e6, 0.4, 1800.0)),
            FemLayer::new(0.5, 0.2, m(430e6, 0.3, 1900.0)),
            FemLayer::new(1.0, 0.6, m(20e6, 0.491, 1500.0)),
            FemLayer::new(3.0, 0.6, m(6e6, 0.498, 1250.0)),
            FemLayer::new(10.0, 0.6, m(24.5e6, 0.498, 1470.0)),
        ],
        RailKeys::new(6.45e6, 60.0),
        RailpadKeys::new(180e6),
    );
    spec.mesh.fine_width = Some(3.0);
    spec.mesh.y_element_max = Some(0.6);
    spec.railpads.first = Some(0.45);
    spec.sleepers = Some(SleeperKeys {
        kind: SleeperKind::Embedded,
        width: 0.3,
        half_length: 1.25,
        height: Some(0.2),
        mass: Some(294.0),
        sides: None,
        bending: None,
        youngs_modulus: None,
        modes: None,
    });
    spec.duration = Some(0.01);
    spec.lead_in = Some(1.0);
    let layout = ColumnLayout {
        pattern: ColumnPattern::Ladder {
            wall_y: 1.75,
            from: 0.9,
            count: 21,
            column_spacing: 0.45,
            wall_depth: 7.0,
            deep_depth: Some(13.0),
            transverse_spacing: 2.7,
            transverse_depth: 6.0,
        },
        diameter: diameter_of_side(0.6),
        top: 1.0,
    };
    spec.columns = vec![FemColumns {
        name: None,
        layout: layout.clone(),
        material: m(500e6, 0.49, 1900.0),
    }];
    let run = spec.validate(&one_axle()).unwrap();
    let (grid, element_material) = element_layout(&run.spec).unwrap();
    let column_material = (run.spec.materials.len() - 1) as u16;
    let boxes = layout.boxes("fem.columns[1]").unwrap();
    assert_eq!(
        boxes.len(),
        1 + 11 + 4,
        "a wall, 11 deep columns, 4 transverse walls"
    );
    let axes = [grid.x.nodes(), grid.y.nodes(), grid.z.nodes()];
    for b in &boxes {
        for (a, nodes) in axes.iter().enumerate() {
            for v in [b.min[a], b.max[a]] {
                assert!(is_node(nodes, v), "{}: face at {v} m on axis {a}", b.part);
            }
        }
    }
    // With the faces on nodes, the columns' elements fill their boxes exactly: the volume of
    // the column material is the boxes' volume.
    let volume = |g: &Grid| {
        let [ex, ey, ez] = g.shape();
        let mut v = 0.0;
        for k in 0..ez {
            for j in 0..ey {
                for i in 0..ex {
                    if element_material[g.element(i, j, k)] == column_material {
                        v += g.x.size(i) * g.y.size(j) * g.z.size(k);
                    }
                }
            }
        }
        v
    };
    let boxes_volume: f64 = boxes
        .iter()
        .map(|b| (0..3).map(|a| b.max[a] - b.min[a]).product::<f64>())
        .sum();
    assert!(
        (volume(&grid) - boxes_volume).abs() < 1e-9 * boxes_volume,
        "{} vs {boxes_volume} m3",
        volume(&grid)
    );
}

#[test]
fn a_stiff_column_carries_the_share_of_the_composite() {
    // A 4.2 m x 4.2 m x 3.6 m block of soil (E 10 MPa) with one lime-cement column (E 500 MPa,
    // §7.3.2) through its whole depth at its centre (D = 0.677 m: a 0.6 m square), nu = 0 in
    // both, rollers on the four sides, a fixed base and a rigid plate on top (all top nodes one
    // body) carrying 100 kN. Equal strain gives the column E_c A_c / (E_c A_c + E_s A_s) = 0.51
    // of the load: exact for nu = 0, so the 5 % tolerance only allows for the solver's
    // residual, and a column of the wrong area fails it (a square of side D instead of the
    // equal-area one carries 0.57).
    let (e_soil, e_column) = (10e6, 500e6);
    let mut spec = small_spec();
    spec.mesh = MeshKeys::new(4.2, 4.2, 0.3, 0.3);
    spec.mesh.fine_width = Some(4.2);
    spec.layers = vec![
        FemLayer::new(0.6, 0.3, material(e_soil, 0.0, 1800.0)),
        FemLayer::new(3.0, 0.3, material(e_soil, 0.0, 1800.0)),
    ];
    let d = diameter_of_side(0.6);
    spec.columns = vec![FemColumns {
        name: None,
        layout: ColumnLayout {
            pattern: ColumnPattern::Single {
                x: 2.1,
                y: 2.1,
                depth: 3.6,
            },
            diameter: d,
            top: 0.0,
        },
        material: material(e_column, 0.0, 1900.0),
    }];
    let run = spec.validate(&one_axle()).unwrap();
    let (grid, element_material) = element_layout(&run.spec).unwrap();
    let model = Model {
        grid: grid.clone(),
        materials: run.spec.materials.clone(),
        element_material: element_material.clone(),
        faces: Faces {
            x_min: Face::Roller,
            x_max: Face::Roller,
            y_min: Face::Roller,
            y_max: Face::Roller,
            z_min: Face::Free,
            z_max: Face::Fixed,
        },
    };
    let mut solver = Explicit::new(&model, 1.0).unwrap();
    let [ex, ey, ez] = grid.shape();
    let top: Vec<usize> = (0..=ey)
        .flat_map(|j| (0..=ex).map(move |i| (i, j)))
        .map(|(i, j)| grid.node(i, j, 0))
        .collect();
    solver.add_rigid_body(top.clone()).unwrap();
    let force = 100e3;
    let mut load = vec![0.0; 3 * grid.node_count()];
    load[3 * top[0] + 2] = force;
    let sol = solve_static(&solver, &load, 1e-10, 20_000).unwrap();
    // The vertical force through each element plane, column and all.
    let column_material = 2;
    for k in [2, ez / 2, ez - 1] {
        let (mut column, mut total) = (0.0, 0.0);
        for j in 0..ey {
            for i in 0..ex {
                let e = grid.element(i, j, k);
                let (lambda, mu) = solver.element_moduli(e).unwrap();
                let s = hooke(centre_strain(&grid, &sol.displacement, i, j, k), lambda, mu);
                let f = s[2] * grid.x.size(i) * grid.y.size(j);
                total += f;
                if element_material[e] == column_material {
                    column += f;
                }
            }
        }
        let a_c = square_side(d).powi(2);
        let a_s = 4.2 * 4.2 - a_c;
        let hand = e_column * a_c / (e_column * a_c + e_soil * a_s);
        let share = column / total;
        eprintln!("plane {k}: the column carries {share:.4} of the load, hand {hand:.4}");
        assert!((total / force + 1.0).abs() < 1e-3, "equilibrium: {total} N");
        assert!(
            (share / hand - 1.0).abs() < 0.05,
            "plane {k}: {share} vs {hand}"
        );
    }
}

/// The key of a spec's error.
fn key_of(e: FemError) -> String {
    match e {
        FemError::Parameter(p) => p.name,
        other => panic!("not a parameter error: {other}"),
    }
}

#[test]
fn bad_layouts_are_refused_naming_the_key() {
    let with = |edit: &dyn Fn(&mut ColumnLayout)| {
        let mut layout = ladder();
        edit(&mut layout);
        let mut spec = small_spec();
        spec.columns = vec![FemColumns {
            name: None,
            layout,
            material: material(500e6, 0.3, 1900.0),
        }];
        spec.validate(&one_axle()).map(|_| ()).map_err(key_of)
    };
    let ladder_key =
        |edit: &dyn Fn(&mut ColumnPattern)| with(&|l: &mut ColumnLayout| edit(&mut l.pattern));
    assert_eq!(with(&|_| {}), Ok(()));
    // Zero or negative sizes.
    assert_eq!(
        with(&|l| l.diameter = 0.0),
        Err("fem.columns[1].diameter".into())
    );
    assert_eq!(
        with(&|l| l.diameter = -0.6),
        Err("fem.columns[1].diameter".into())
    );
    let set = |field: &'static str, v: f64| {
        move |p: &mut ColumnPattern| {
            if let ColumnPattern::Ladder {
                wall_y,
                from,
                column_spacing,
                wall_depth,
                deep_depth,
                transverse_spacing,
                transverse_depth,
                ..
            } = p
            {
                match field {
                    "wall_y" => *wall_y = v,
                    "from" => *from = v,
                    "column_spacing" => *column_spacing = v,
                    "wall_depth" => *wall_depth = v,
                    "deep_depth" => *deep_depth = Some(v),
                    "transverse_spacing" => *transverse_spacing = v,
                    "transverse_depth" => *transverse_depth = v,
                    _ => unreachable!(),
                }
            }
        }
    };
    for field in [
        "column_spacing",
        "wall_depth",
        "deep_depth",
        "transverse_spacing",
        "transverse_depth",
    ] {
        for v in [0.0, -1.0] {
            assert_eq!(
                ladder_key(&set(field, v)),
                Err(format!("fem.columns[1].{field}")),
                "{field} = {v}"
            );
        }
    }
    // Outside the model: before its start, beyond its end (the wall's five columns from
    // x = 1.8 m end at 3.9 m: the count is too large there), below its base.
    assert_eq!(
        ladder_key(&set("from", 0.0)),
        Err("fem.columns[1].from".into()),
        "the wall starts at x = -0.3 m"
    );
    assert_eq!(
        ladder_key(&set("from", 1.8)),
        Err("fem.columns[1].count".into()),
        "the wall reaches x = 3.9 m of a 3.6 m model"
    );
    assert_eq!(
        ladder_key(&set("deep_depth", 3.3)),
        Err("fem.columns[1].top".into()),
        "the deep columns' feet at 3.9 m, the base at 3.6 m"
    );
    // A count no memory holds (the boxes are counted before any is made).
    assert_eq!(
        ladder_key(&|p: &mut ColumnPattern| {
            if let ColumnPattern::Ladder { count, .. } = p {
                *count = usize::MAX;
            }
        }),
        Err("fem.columns[1].count".into())
    );
    // A face off the 0.3 m element edges: a 0.6 m round column (0.532 m square).
    assert_eq!(
        with(&|l| l.diameter = 0.6),
        Err("fem.columns[1].diameter".into())
    );
    // A face off the edges along x (`from` 1.0 m); overlap beyond the intended one: deep
    // columns that would overlap (every second column 0.5 m apart at 0.25 m spacing),
    // transverse walls closer than their width, a wall with gaps, a wall crossing the track
    // (its inner face at 0.3 m, under the rail at 0.6 m).
    for (field, v) in [
        ("from", 1.0),
        ("column_spacing", 0.15),
        ("transverse_spacing", 0.3),
        ("column_spacing", 0.9),
        ("wall_y", 0.6),
    ] {
        assert_eq!(
            ladder_key(&set(field, v)),
            Err(format!("fem.columns[1].{field}")),
            "{field} = {v}"
        );
    }
}

#[test]
fn layouts_overlapping_each_other_or_the_sleepers_are_refused() {
    let mut spec = small_spec();
    let single = |x: f64, y: f64, top: f64| ColumnLayout {
        pattern: ColumnPattern::Single { x, y, depth: 1.2 },
        diameter: diameter_of_side(0.6),
        top,
    };
    spec.columns = vec![
        FemColumns {
            name: Some("ladder".into()),
            layout: ladder(),
            material: material(500e6, 0.3, 1900.0),
        },
        FemColumns {
            name: None,
            layout: single(1.5, 1.2, 0.6),
            material: material(500e6, 0.3, 1900.0),
        },
    ];
    let e = spec.validate(&one_axle()).unwrap_err().to_string();
    assert!(
        e.starts_with("fem.columns[2].x = 1.5: puts the column") && e.contains("ladder"),
        "{e}"
    );
    // A column whose head is among embedded sleepers (0.3 m high, 1.25 m long).
    let mut spec = small_spec();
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
    spec.columns = vec![FemColumns {
        name: None,
        layout: single(1.5, 0.9, 0.0),
        material: material(500e6, 0.3, 1900.0),
    }];
    let e = spec.validate(&one_axle()).unwrap_err();
    assert_eq!(key_of(e), "fem.columns[1].top");
    // A column across the symmetry plane (it would overlap its mirror image).
    let mut spec = small_spec();
    spec.columns = vec![FemColumns {
        name: None,
        layout: single(1.5, 0.15, 0.6),
        material: material(500e6, 0.3, 1900.0),
    }];
    assert_eq!(
        key_of(spec.validate(&one_axle()).unwrap_err()),
        "fem.columns[1].y"
    );
}
