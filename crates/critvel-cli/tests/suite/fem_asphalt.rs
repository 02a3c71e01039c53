//! Asphalt sub-ballast layers and a soft transition in the 3D model (thesis §7.3.4, Table 7.1,
//! fig. 7.16-7.17, Table 7.2), on a small version of `examples/asphalt-none.toml` (15 m of
//! track, 5 m of half width, 4.65 m deep, one 180 kN axle at 30 m/s; seconds per run):
//!
//! - an asphalt layer (5000 MPa) in the bottom of the ballast lowers the rail's largest
//!   deflection against the same track without it, and a thicker layer lowers it more
//!   (fig. 7.16: 0.1, 0.15 and 0.2 m);
//! - a soft zone (10 MPa in the top 0.9 m of the subgrade, 0.9 m long: three elements, the
//!   thesis' 1 m on this mesh's 0.3 m elements) adds more deflection to the rail and the top
//!   of the soil at its centre than at the points before and after it (fig. 7.17, Table 7.2:
//!   the rail 1.97 mm at the centre against 1.78 and 1.80 mm).

use crate::common;

use common::*;
use serde_json::Value;

/// Table 7.1's track on a small model: ballast 0.55 m, sub-ballast 0.1 m, subgrade 4 m on a
/// fixed base. The asphalt cases replace the bottom of the ballast; the receivers are the
/// five points of the transition (the centre at 7.35 m), each on the rail and on the top of
/// the soil under it.
const TRACK: &str = r#"title = "small asphalt track"

[train]
axles = [{ position = 0.0, load = 180e3 }]

[fem]
speed = 30.0
duration = 0.31
lead_in = 2.0
stiffness_damping = "shear"

[fem.mesh]
length = 15.0
width = 5.0
x_element = 0.3
y_element = 0.25
fine_width = 2.0
y_element_max = 1.0
stretch = 1.3

[[fem.layers]]
name = "ballast, around the sleepers"
thickness = 0.2
element_size = 0.1
youngs_modulus = 150e6
poisson_ratio = 0.25
density = 1800.0

[[fem.layers]]
name = "ballast"
thickness = 0.35
element_size = 0.15
youngs_modulus = 150e6
poisson_ratio = 0.25
density = 1800.0

[[fem.layers]]
name = "sub-ballast"
thickness = 0.1
element_size = 0.1
youngs_modulus = 100e6
poisson_ratio = 0.3
density = 2200.0

[[fem.layers]]
name = "subgrade, top"
thickness = 0.9
element_size = 0.3
youngs_modulus = 20.8e6
poisson_ratio = 0.35
density = 2000.0
damping = 0.05

[[fem.layers]]
name = "subgrade"
thickness = 3.1
element_size = 1.0
youngs_modulus = 20.8e6
poisson_ratio = 0.35
density = 2000.0
damping = 0.05

[fem.rail]
bending_stiffness = 6.42e6
mass = 60.0
element_length = 0.15
y = 0.75

[fem.railpads]
stiffness = 180e6
damping = 6.75e3
spacing = 0.6
first = 0.45

[fem.sleepers]
width = 0.3
half_length = 1.25
height = 0.2
mass = 288.0
"#;

/// The five points of fig. 7.17 along the track: before, entry edge, centre, exit edge, after
/// (the zone from 6.9 m to 7.8 m, element edges; the outer points 0.75 m beyond them, all
/// five placed alike about the sleepers 0.6 m apart).
const POINTS: [f64; 5] = [6.15, 6.9, 7.35, 7.8, 8.55];

fn receivers() -> String {
    let mut text = String::new();
    for (n, x) in POINTS.iter().enumerate() {
        text.push_str(&format!(
            "\n[[fem.receivers]]\nname = \"p{p}_rail\"\nkind = \"rail\"\nx = {x}\n\n\
             [[fem.receivers]]\nname = \"p{p}_soil\"\nkind = \"ground\"\nx = {x}\ny = 0.75\n\
             z = 0.65\n",
            p = n + 1
        ));
    }
    text
}

/// The track with `asphalt` metres of asphalt in the bottom of the ballast (none for 0).
fn with_asphalt(asphalt: f64) -> String {
    let mut case = TRACK.to_string();
    if asphalt > 0.0 {
        case = edit(
            &case,
            "thickness = 0.35\nelement_size = 0.15\nyoungs_modulus = 150e6\n\
             poisson_ratio = 0.25\ndensity = 1800.0\n",
            &format!(
                "thickness = {ballast}\nelement_size = 0.15\nyoungs_modulus = 150e6\n\
                 poisson_ratio = 0.25\ndensity = 1800.0\n\n[[fem.layers]]\nname = \"asphalt\"\n\
                 thickness = {asphalt}\nelement_size = {asphalt}\nyoungs_modulus = 5000e6\n\
                 poisson_ratio = 0.35\ndensity = 2400.0\n",
                ballast = 0.35 - asphalt
            ),
        );
    }
    case + &receivers()
}

/// Runs `case` and gives each receiver's largest downward displacement (m), by name.
fn peaks(name: &str, case: &str) -> Vec<(String, f64)> {
    let (_, o) = run_case("fem", &scratch(name), case, true);
    assert_eq!(o.status.code(), Some(0), "{name}: {}", stderr(&o));
    let v: Value = serde_json::from_str(&stdout(&o)).unwrap();
    v["receivers"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| {
            (
                r["name"].as_str().unwrap().to_string(),
                number(r, "max_downward"),
            )
        })
        .collect()
}

fn peak(peaks: &[(String, f64)], name: &str) -> f64 {
    peaks.iter().find(|(n, _)| n == name).unwrap().1
}

/// The rail's largest deflection at the middle point on 0, 0.1, 0.15 and 0.2 m of asphalt
/// falls at each step, by at least 1 % (measured: 5.4 %, 1.8 %, 2.9 %). The sleepers' bottom
/// is a layer interface, so every case embeds them alike; without it the elements' sizes
/// in the ballast change with the asphalt's thickness and the sleepers' depth with them (one
/// or two elements), which moved the peaks by more than the asphalt's 0.05 m steps. A layer
/// that did nothing (read and dropped, or its modulus lost) fails.
#[test]
fn asphalt_lowers_the_rail_deflection_and_more_as_it_thickens() {
    let rail: Vec<f64> = [0.0, 0.1, 0.15, 0.2]
        .iter()
        .map(|&t| {
            let p = peaks(&format!("fem-asphalt-{t}"), &with_asphalt(t));
            peak(&p, "p3_rail")
        })
        .collect();
    eprintln!("rail peaks on 0, 0.1, 0.15, 0.2 m of asphalt: {rail:?}");
    assert!(rail[0] > 0.0, "{rail:?}");
    for pair in rail.windows(2) {
        assert!(
            pair[1] < 0.99 * pair[0],
            "more asphalt must lower the rail's peak: {rail:?}"
        );
    }
}

/// The soft zone adds the most deflection at its centre. On a model this short the peaks
/// still grow along the track (the uniform track's rail: 1.29 mm at the first point, 1.38 mm
/// at the last), so the points are not compared with each other but with themselves on the
/// same track without the zone: the same mesh and the same steps (the soft material does not
/// set the step), so the difference is the zone's alone, free of the growth and of where a
/// point lies against the sleepers. The centre's increase must exceed 1 % of its peak and
/// 1.25 times the increase at the points before and after, each 1.2 m away (measured: the
/// rail +2.6 %, 1.7 times; the soil's top +4.0 %, 2.1 times). A zone that is not built, or
/// that lies elsewhere along the track, fails.
#[test]
fn a_soft_transition_adds_most_deflection_at_its_centre() {
    let track = with_asphalt(0.15);
    let uniform = peaks("fem-transition-uniform", &track);
    let soft = peaks(
        "fem-transition-soft",
        &(track
            + "\n[[fem.regions]]\nname = \"soft transition\"\nmin = [6.9, 0.0, 0.65]\n\
               max = [7.8, 2.0, 1.55]\nyoungs_modulus = 10e6\npoisson_ratio = 0.35\n\
               density = 2000.0\ndamping = 0.05\n"),
    );
    for layer in ["rail", "soil"] {
        let name = |n: usize| format!("p{n}_{layer}");
        let added = |n: usize| peak(&soft, &name(n)) - peak(&uniform, &name(n));
        let (before, centre, after) = (added(1), added(3), added(5));
        let base = peak(&uniform, &name(3));
        eprintln!(
            "{layer}: the zone adds {before:e} m before, {centre:e} m at the centre \
             (of {base:e} m), {after:e} m after"
        );
        assert!(
            centre > 0.01 * base && centre > 1.25 * before.max(after),
            "{layer}: the soft zone adds {centre} m at its centre (of {base} m), {before} m \
             before and {after} m after it"
        );
    }
}
