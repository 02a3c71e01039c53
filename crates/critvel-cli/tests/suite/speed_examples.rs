//! Every shipped example runs and gives the headline number stated in its header and in
//! README.md; the outputs follow the output contract of `critvel speed` (docs/validation.md,
//! "Input and output").

use crate::common;

use common::*;
use serde_json::Value;

fn run_json(case: &str, out: &std::path::Path) -> (i32, Value) {
    let o = critvel(&["speed", case, "--out", out.to_str().unwrap(), "--json"]);
    let text = stdout(&o);
    let v: Value = serde_json::from_str(&text)
        .unwrap_or_else(|e| panic!("stdout is not only JSON ({e}): {text}"));
    (o.status.code().unwrap(), v)
}

#[test]
fn examples_give_their_headline_numbers() {
    // (example, critical speed m/s, critical frequency Hz)
    let expected = [
        ("profile3-ballasted", 78.22, 10.03),
        ("profile3-slab", 96.80, 4.27),
        ("four-layer-ballasted", 73.15, 8.76),
        ("ledsgard-ballasted", 51.87, 4.64),
    ];
    for (name, speed, freq) in expected {
        let out = scratch(&format!("example-{name}"));
        let (code, v) = run_json(&format!("examples/{name}.toml"), &out);
        assert_eq!(code, 0, "{name}");
        let c = v["critical_speed"].as_f64().unwrap();
        let f = v["critical_frequency"].as_f64().unwrap();
        assert!((c - speed).abs() < 0.006, "{name}: {c}");
        assert!((f - freq).abs() < 0.006, "{name}: {f}");
        let crossings = v["intersections"].as_array().unwrap();
        assert!(crossings
            .iter()
            .any(|x| x["soil_mode"] == 0 && x["speed"].as_f64() == Some(c)));
        for file in [
            "summary.json",
            "dispersion.csv",
            "dispersion.png",
            "dispersion.svg",
        ] {
            assert!(out.join(file).is_file(), "{name}: {file} missing");
        }
    }
}

#[test]
fn outputs_follow_the_contract() {
    let out = scratch("contract");
    let (code, v) = run_json("examples/profile3-ballasted.toml", &out);
    assert_eq!(code, 0);
    // summary.json on disk equals the --json output.
    let disk: Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(disk["critical_speed"], v["critical_speed"]);
    let p = &v["provenance"];
    assert_eq!(p["tool"], "critvel");
    assert_eq!(p["command"], "speed");
    assert_eq!(p["version"], env!("CARGO_PKG_VERSION"));
    assert!(p["threads"].as_u64().unwrap() >= 1);
    assert!(p["wall_time_s"].is_f64());
    assert!(p["precision"].is_null() && p["kernel"].is_null());
    let date = p["finished_utc"].as_str().unwrap();
    assert!(
        date.len() == 20 && date.starts_with("20") && date.ends_with('Z'),
        "{date}"
    );
    // Line speed indicators (200 km/h on Profile 3).
    let ls = &v["line_speed"];
    assert!((ls["speed"].as_f64().unwrap() - 200.0 / 3.6).abs() < 1e-9);
    assert_eq!(ls["track_condition"], "sub-critical");
    assert_eq!(ls["within_permissible_speed"], false);
    // Per-layer speeds: layer 1 of Profile 3, E 30 MPa, nu 0.35, rho 2000: V_s = 74.54 m/s.
    let l1 = &v["layers"][0];
    assert!((l1["shear_wave_speed"].as_f64().unwrap() - 74.536).abs() < 1e-2);
    assert!(
        (l1["rayleigh_wave_speed"].as_f64().unwrap() / l1["shear_wave_speed"].as_f64().unwrap()
            - 0.93501)
            .abs()
            < 1e-5
    );
    // CSV: header and one row per grid frequency, empty cells for absent modes.
    let csv = std::fs::read_to_string(out.join("dispersion.csv")).unwrap();
    let mut lines = csv.lines();
    assert_eq!(
        lines.next().unwrap(),
        "frequency_hz,track_phase_velocity,soil_mode_0,soil_mode_1,soil_mode_2"
    );
    let rows: Vec<&str> = lines.collect();
    assert_eq!(rows.len(), 200);
    assert!(
        rows[0].ends_with(",,"),
        "higher modes are below cut-off at 0.5 Hz: {}",
        rows[0]
    );
    assert!(!csv.contains("NaN"));
    // Pictures: real PNG and SVG.
    let png = std::fs::read(out.join("dispersion.png")).unwrap();
    assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n");
    assert!(png.len() > 20_000);
    let svg = std::fs::read_to_string(out.join("dispersion.svg")).unwrap();
    assert!(
        svg.contains("<svg")
            && svg.contains("Phase velocity (m/s)")
            && svg.contains("Frequency (Hz)")
    );
}

#[test]
fn text_report_names_the_numbers() {
    let out = scratch("report");
    let o = critvel(&[
        "speed",
        "examples/profile3-ballasted.toml",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success());
    let s = stdout(&o);
    for needle in [
        "critical speed",
        "78.22 m/s",
        "281.6 km/h",
        "10.03 Hz",
        "permissible (70 %)",
        "54.76 m/s",
        "ground Mach ratio",
        "sub-critical",
    ] {
        assert!(s.contains(needle), "missing {needle:?} in\n{s}");
    }
}

#[test]
fn no_crossing_writes_curves_and_exits_non_zero() {
    // Between 25 and 40 Hz the Profile 3 track curve runs above the fundamental soil mode (the
    // higher modes cross it there, so only the fundamental is computed).
    let dir = scratch("no-crossing");
    let case = profile3_case()
        .replace("min = 0.5", "min = 25.0")
        .replace("max = 60.0", "max = 40.0")
        .replace(
            "[[soil.layers]]\nname = \"layer 1\"",
            "[soil]\nmodes = 1\n\n[[soil.layers]]\nname = \"layer 1\"",
        );
    let path = dir.join("case.toml");
    std::fs::write(&path, case).unwrap();
    let out = dir.join("out");
    let o = critvel(&[
        "speed",
        path.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(o.status.code(), Some(3), "{}", stderr(&o));
    let v: Value = serde_json::from_str(&stdout(&o)).unwrap();
    assert!(v["critical_speed"].is_null());
    assert!(v["permissible_speed"].is_null());
    let msg = v["message"].as_str().unwrap();
    assert!(
        msg.contains("no crossing") && msg.contains("track phase velocity") && msg.contains("m/s"),
        "{msg}"
    );
    for file in [
        "summary.json",
        "dispersion.csv",
        "dispersion.png",
        "dispersion.svg",
    ] {
        assert!(out.join(file).is_file(), "{file} missing");
    }
    assert!(stderr(&o).contains("no critical speed"));
}
