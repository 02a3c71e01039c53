use super::*;

fn ledsgard_like() -> MeshSpec {
    MeshSpec {
        length: 12.0,
        x_element: 0.2,
        width: 20.0,
        fine_width: 2.5,
        y_element_max: f64::INFINITY,
        y_element: 0.2,
        y_breaks: vec![0.75],
        z_breaks: Vec::new(),
        stretch: 1.2,
        layers: vec![
            LayerMesh {
                thickness: 0.4,
                element_size: 0.2,
                material: 0,
            },
            LayerMesh {
                thickness: 0.5,
                element_size: 0.2,
                material: 1,
            },
            LayerMesh {
                thickness: 1.0,
                element_size: 0.6,
                material: 2,
            },
            LayerMesh {
                thickness: 3.0,
                element_size: 0.6,
                material: 3,
            },
            LayerMesh {
                thickness: 10.1,
                element_size: 0.6,
                material: 4,
            },
        ],
        regions: vec![Region {
            name: "sleeper".into(),
            min: [5.8, 0.0, 0.0],
            max: [6.0, 1.25, 0.2],
            material: 5,
        }],
    }
}

#[test]
fn layers_are_on_nodes_sizes_graded_and_materials_assigned() {
    let spec = ledsgard_like();
    let (g, m) = build(&spec).unwrap();
    let z = g.z.nodes();
    for depth in [0.0, 0.4, 0.9, 1.9, 4.9, 15.0] {
        assert!(
            z.iter().any(|&v| (v - depth).abs() < 1e-9),
            "node at {depth} m"
        );
    }
    for k in 0..g.z.elements() {
        let zc = 0.5 * (z[k] + z[k + 1]);
        let cap = if zc < 0.9 { 0.2 } else { 0.6 };
        assert!(g.z.size(k) <= cap * 1.0001, "size {} at {zc}", g.z.size(k));
        if k > 0 {
            assert!(
                g.z.size(k) <= g.z.size(k - 1) * 1.2 * 1.05,
                "grading at {zc}"
            );
        }
    }
    assert!(
        g.y.nodes().iter().any(|&v| (v - 0.75).abs() < 1e-9),
        "rail node"
    );
    assert!((g.y.nodes()[g.y.elements()] - 20.0).abs() < 1e-9);
    // The sleeper box and a soil element.
    let sleeper = g.element(29, 0, 0);
    assert_eq!(m[sleeper], 5);
    assert_eq!(m[g.element(10, 0, 0)], 0);
    let kz = z.iter().position(|&v| v > 3.0).unwrap();
    assert_eq!(m[g.element(0, 0, kz)], 3, "organic clay at 3 m");
}

#[test]
fn overlapping_or_outside_regions_are_errors() {
    let mut spec = ledsgard_like();
    spec.regions.push(Region {
        name: "column".into(),
        min: [5.9, 1.0, 0.1],
        max: [7.0, 2.0, 5.0],
        material: 6,
    });
    let Err(e) = build(&spec) else {
        panic!("overlapping regions must be an error")
    };
    assert!(e.requirement.contains("overlaps region \"sleeper\""), "{e}");
    let mut spec = ledsgard_like();
    spec.regions[0].max[2] = 40.0;
    let Err(e) = build(&spec) else {
        panic!("a region outside the mesh must be an error")
    };
    assert!(e.requirement.contains("inside the mesh"), "{e}");
}

/// Element sizes that would exhaust the memory or a width below the element are refused
/// before any axis is built (found by fuzzing: 1e-300 m elements along the track asked
/// for 3e301 nodes; a 12 micrometre width made the fine part's clamp panic).
#[test]
fn absurd_sizes_are_refused_before_allocating() {
    let name_of = |s: MeshSpec| build(&s).unwrap_err().name;
    let mut s = ledsgard_like();
    s.x_element = 1e-300;
    assert_eq!(name_of(s), "x_element");
    let mut s = ledsgard_like();
    s.width = 1.2e-5;
    assert_eq!(name_of(s), "y_element");
    let mut s = ledsgard_like();
    s.layers[0].element_size = 1e-9;
    assert_eq!(name_of(s), "layers[1].element_size");
    // 60 000 x 100 x ~40 elements: each axis within bounds, the product not.
    let mut s = ledsgard_like();
    s.length = 12_000.0;
    s.width = 20.0;
    s.y_element = 0.2;
    s.fine_width = 20.0;
    let e = build(&s).unwrap_err();
    assert!(e.requirement.contains("elements"), "{e}");
    assert!(
        e.to_string().starts_with("x_element = 0.2: "),
        "short numbers in the message: {e}"
    );
}
