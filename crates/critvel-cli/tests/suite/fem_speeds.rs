//! `critvel fem` with `[fem] speeds`: one subfolder per speed, peaks.csv with the columns of
//! `critvel daf` and the DAF over the quasi-static reference, which a slow passage reproduces
//! at the rail's middle (an explicit dynamic run against a static conjugate-gradient solution);
//! the `critvel daf` curve of the same case beside it; bad input.

use crate::common;

use common::*;
use serde_json::Value;

const SMALL: &str = include_str!("../common/fem_small.toml");

/// The small case at `speeds`, long enough for both axles to pass the middle at 5 m/s.
fn speeds_case(speeds: &str) -> String {
    SMALL
        .replace("speed = 40.0", &format!("speeds = {speeds}"))
        .replace("duration = 0.15", "duration = 1.9")
}

/// The small case's ground and a slab-like track for `critvel daf` (the sleepers as a mass on
/// the ballast), with two speeds.
const DAF_TABLES: &str = r#"
[[soil.layers]]
name = "ballast"
thickness = 0.6
youngs_modulus = 130e6
poisson_ratio = 0.3
density = 1800.0
damping = 0.02

[[soil.layers]]
name = "soft clay"
thickness = 2.0
youngs_modulus = 20e6
poisson_ratio = 0.45
density = 1600.0
damping = 0.04

[[soil.layers]]
name = "stiff clay"
thickness = 2.0
youngs_modulus = 80e6
poisson_ratio = 0.45
density = 1900.0
damping = 0.04

[[soil.layers]]
name = "base"
youngs_modulus = 20e9
poisson_ratio = 0.25
density = 2500.0

[track]
kind = "slab"
rail_bending_stiffness = 12.9e6
rail_mass = 120.0
railpad_stiffness = 500e6
railpad_damping = 33e3
half_width = 1.25
slab_bending_stiffness = 1.0
slab_mass = 417.0

[daf]
speeds = [5.0, 40.0]
contact_half_width = 1.25
"#;

fn json(path: &std::path::Path) -> Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

#[test]
fn a_curve_of_speeds_with_its_quasi_static_reference() {
    let case = format!("{}{DAF_TABLES}", speeds_case("[5.0, 40.0]"));
    let (out, o) = run_case("fem", &scratch("fem-speeds"), &case, false);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    for file in ["peaks.csv", "peaks.png", "peaks.svg", "summary.json"] {
        assert!(out.join(file).is_file(), "{file}");
    }
    for folder in ["speed-5", "speed-40"] {
        for file in ["summary.json", "receivers.csv", "rail_history.png"] {
            assert!(out.join(folder).join(file).is_file(), "{folder}/{file}");
        }
    }
    let top = json(&out.join("summary.json"));
    let reference = top["quasi_static_max_downward"].as_f64().unwrap();
    // The slow passage at the rail's middle (receiver `rail` at 6 m) against the static line:
    // measured +0.4 % at 5 m/s (c_s of the soft clay 65 m/s); 1 % allows the remaining
    // inertia and the receivers' sampling every 4 steps.
    let slow = json(&out.join("speed-5/summary.json"));
    let rail = slow["receivers"]
        .as_array()
        .unwrap()
        .iter()
        .find(|r| r["name"] == "rail")
        .unwrap()["max_downward"]
        .as_f64()
        .unwrap();
    assert!(
        (rail / reference - 1.0).abs() < 0.01,
        "{rail} vs {reference}"
    );
    // peaks.csv: speed, max_downward, max_upward, daf = max_downward / reference.
    let csv = std::fs::read_to_string(out.join("peaks.csv")).unwrap();
    let mut lines = csv.lines();
    assert_eq!(lines.next(), Some("speed,max_downward,max_upward,daf"));
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|c| c.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), 2);
    assert_eq!(rows[0][0], 5.0);
    for r in &rows {
        assert!((r[3] - r[1] / reference).abs() < 1e-4 * r[3], "{r:?}");
    }
    // The faster passage deflects the rail more.
    assert!(rows[1][1] > rows[0][1], "{rows:?}");
    // The semi-analytical curve of the same case.
    let semi = top["semi_analytical"].as_array().unwrap();
    assert_eq!(semi.len(), 2);
    assert!(semi[0]["max_downward"].as_f64().unwrap() > 0.0);
    assert!(top["semi_analytical_error"].is_null());
}

#[test]
fn bad_speed_lists_name_the_key() {
    let check = |case: String, needles: &[&str]| {
        let dir = scratch(&format!("fem-speeds-bad-{:x}", fxhash(&case)));
        let (out, o) = run_case("fem", &dir, &case, false);
        assert_input_error(&o, needles);
        assert!(!out.join("summary.json").exists());
    };
    check(speeds_case("[]"), &["fem.speeds is empty"]);
    check(
        speeds_case("[20.0, 10.0]"),
        &["fem.speeds[2] = 10", "increase"],
    );
    check(
        speeds_case("[20.0, -1.0]"),
        &["fem.speeds[2] = -1", "0.1 to 1000 m/s"],
    );
    check(
        speeds_case("[20.0]").replace("speeds = [20.0]", "speeds = [20.0]\nspeed = 20.0"),
        &["either speed", "or speeds"],
    );
    check(
        SMALL.replace("speed = 40.0\n", ""),
        &["fem.speed is missing"],
    );
}
