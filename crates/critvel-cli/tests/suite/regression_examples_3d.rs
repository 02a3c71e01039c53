//! Regression pins, not validations: every number README.md states for a shipped 3D example,
//! from a run of that example, to the digits README.md gives it (half a unit of its last digit).
//! The validations of the 3D model against closed forms, the thesis and the semi-analytical
//! method are their own tests (docs/validation.md names them); these only guard that the
//! README still tells what the examples give.
//!
//! `fem-quick` runs in seconds and in CI; the thesis-sized ones take 1-30 minutes each and are
//! ignored: `cargo test -p critvel-cli --test suite regression_examples_3d:: -- --ignored`
//! (about 3 hours on 2 cores; one of them by its name, e.g. `...::ledsgard_3d_51ms --
//! --ignored`).

use std::path::PathBuf;

use serde_json::Value;

use crate::common::*;

/// Runs `critvel fem examples/<name>.toml --json`: its summary.
fn run(name: &str) -> Value {
    run_into(name).0
}

/// [`run`], with the output folder.
fn run_into(name: &str) -> (Value, PathBuf) {
    let out = scratch(name);
    let case = repo_root().join(format!("examples/{name}.toml"));
    let o = critvel(&[
        "fem",
        case.to_str().unwrap(),
        "--json",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(0), "{name}: {}", stderr(&o));
    (serde_json::from_str(&stdout(&o)).unwrap(), out)
}

/// `got` (m) is `want_mm` as written with `digits` decimals.
fn stated(got: f64, want_mm: f64, digits: i32, what: &str) {
    let half = 0.5 * 10f64.powi(-digits);
    assert!(
        (got * 1e3 - want_mm).abs() <= half * (1.0 + 1e-9),
        "{what}: {:.5} mm, README.md states {want_mm} mm",
        got * 1e3
    );
}

/// The receiver `name` of a single-speed summary: its (largest deflection, largest rise), m.
fn receiver(summary: &Value, name: &str) -> (f64, f64) {
    let r = summary["receivers"]
        .as_array()
        .unwrap()
        .iter()
        .find(|r| r["name"] == name)
        .unwrap_or_else(|| panic!("no receiver {name}"));
    (
        r["max_downward"].as_f64().unwrap(),
        r["max_upward"].as_f64().unwrap(),
    )
}

/// The rail receiver's deflection (and rise, where README.md states one) of `name`.
fn rail(name: &str, receiver_name: &str, down_mm: f64, up_mm: Option<f64>, digits: i32) {
    let s = run(name);
    let (down, up) = receiver(&s, receiver_name);
    stated(down, down_mm, digits, name);
    if let Some(up_mm) = up_mm {
        stated(up, up_mm, digits, &format!("{name} uplift"));
    }
}

/// The speed `v` (m/s) of a curve's summary.
fn at(summary: &Value, v: f64) -> &Value {
    summary["speeds"]
        .as_array()
        .unwrap()
        .iter()
        .find(|s| s["speed"].as_f64() == Some(v))
        .unwrap_or_else(|| panic!("no speed {v}"))
}

#[test]
fn fem_quick() {
    // README "critvel fem": the rail's largest deflection 1.665 mm at x = 8.5 m, its rise
    // 0.057 mm at 11.7 m, the rail receiver 1.619 / 0.034 mm.
    let s = run("fem-quick");
    stated(s["max_downward"].as_f64().unwrap(), 1.665, 3, "rail");
    stated(s["max_upward"].as_f64().unwrap(), 0.057, 3, "rail rise");
    assert!((s["max_downward_x"].as_f64().unwrap() - 8.5).abs() <= 0.05);
    let (down, up) = receiver(&s, "rail");
    stated(down, 1.619, 3, "receiver rail");
    stated(up, 0.034, 3, "receiver rail rise");
}

#[test]
#[ignore = "3 minutes: cargo test -p critvel-cli --test suite regression_examples_3d:: -- --ignored"]
fn ledsgard_3d_19ms() {
    rail("ledsgard-3d-19ms", "rail_25m", 4.61, None, 2);
}

#[test]
#[ignore = "4 minutes: cargo test -p critvel-cli --test suite regression_examples_3d:: -- --ignored"]
fn ledsgard_3d_51ms() {
    rail("ledsgard-3d-51ms", "rail_25m", 7.26, Some(1.79), 2);
}

#[test]
#[ignore = "3 minutes: cargo test -p critvel-cli --test suite regression_examples_3d:: -- --ignored"]
fn ledsgard_3d_51ms_thesis() {
    rail("ledsgard-3d-51ms-thesis", "rail_25m", 3.76, None, 2);
}

#[test]
#[ignore = "10-15 minutes: cargo test -p critvel-cli --test suite regression_examples_3d:: -- --ignored"]
fn ledsgard_3d_51ms_columns() {
    rail("ledsgard-3d-51ms-columns", "rail_25m", 1.89, None, 2);
}

#[test]
#[ignore = "10-15 minutes: cargo test -p critvel-cli --test suite regression_examples_3d:: -- --ignored"]
fn ledsgard_3d_51ms_columns_7m() {
    rail("ledsgard-3d-51ms-columns-7m", "rail_25m", 2.16, None, 2);
}

#[test]
#[ignore = "about an hour: cargo test -p critvel-cli --test suite regression_examples_3d:: -- --ignored"]
fn ledsgard_3d_51ms_columns_7m_stiff() {
    rail(
        "ledsgard-3d-51ms-columns-7m-stiff",
        "rail_25m",
        1.57,
        None,
        2,
    );
}

#[test]
#[ignore = "10 minutes: cargo test -p critvel-cli --test suite regression_examples_3d:: -- --ignored"]
fn ledsgard_3d_51ms_slab() {
    rail("ledsgard-3d-51ms-slab", "rail_25m", 3.99, None, 2);
}

#[test]
#[ignore = "1 minute: cargo test -p critvel-cli --test suite regression_examples_3d:: -- --ignored"]
fn ledsgard_slab_crosscheck() {
    rail("ledsgard-slab-crosscheck", "rail_24m", 2.775, None, 3);
}

#[test]
#[ignore = "2 minutes: cargo test -p critvel-cli --test suite regression_examples_3d:: -- --ignored"]
fn carregado_alfa_pendular_3d() {
    rail(
        "carregado-alfa-pendular-3d",
        "rail_25m",
        0.66,
        Some(0.02),
        2,
    );
}

#[test]
#[ignore = "1 minute: cargo test -p critvel-cli --test suite regression_examples_3d:: -- --ignored"]
fn ledsgard_crosscheck_embedded() {
    rail("ledsgard-crosscheck-embedded", "rail_24m", 3.105, None, 3);
}

#[test]
#[ignore = "5 minutes: cargo test -p critvel-cli --test suite regression_examples_3d:: -- --ignored"]
fn asphalt_layers() {
    for (name, mm) in [
        ("asphalt-none", 2.420),
        ("asphalt-0.10m", 2.319),
        ("asphalt-0.15m", 2.271),
        ("asphalt-0.20m", 2.188),
    ] {
        rail(name, "rail_15m", mm, None, 3);
    }
}

#[test]
#[ignore = "2 minutes: cargo test -p critvel-cli --test suite regression_examples_3d:: -- --ignored"]
fn asphalt_transition() {
    let s = run("asphalt-transition");
    for (i, mm) in [2.303, 2.313, 2.324, 2.322, 2.301].into_iter().enumerate() {
        let name = format!("p{}_rail", i + 1);
        stated(receiver(&s, &name).0, mm, 3, &name);
    }
}

#[test]
#[ignore = "5 minutes each: cargo test -p critvel-cli --test suite regression_examples_3d:: -- --ignored"]
fn ledsgard_3d_asphalt() {
    rail("ledsgard-3d-15ms-asphalt", "rail_25m", 3.39, None, 2);
    rail("ledsgard-3d-51ms-asphalt", "rail_25m", 5.49, None, 2);
}

#[test]
#[ignore = "11 minutes: cargo test -p critvel-cli --test suite regression_examples_3d:: -- --ignored"]
fn ledsgard_3d_daf() {
    // README: the 3D curve peaks at 60 m/s (8.6 mm), critvel daf's at 55 m/s (12.5 mm); the
    // rail's largest deflection over the model (docs/validation.md: 8.64 and 12.52 mm).
    let s = run("ledsgard-3d-daf");
    let peak = |list: &Value| {
        list.as_array()
            .unwrap()
            .iter()
            .map(|p| {
                (
                    p["speed"].as_f64().unwrap(),
                    p["max_downward"].as_f64().unwrap(),
                )
            })
            .fold((0.0, 0.0), |a, b| if b.1 > a.1 { b } else { a })
    };
    let (v, down) = peak(&s["speeds"]);
    assert_eq!(v, 60.0);
    stated(down, 8.64, 2, "3D peak");
    let (v, down) = peak(&s["semi_analytical"]);
    assert_eq!(v, 55.0);
    stated(down, 12.52, 2, "daf peak");
}

#[test]
#[ignore = "10 minutes: cargo test -p critvel-cli --test suite regression_examples_3d:: -- --ignored"]
fn ledsgard_3d_daf_eql() {
    // README: 4.9 mm at 19 m/s rising to 8.3 mm at 70 m/s; docs/validation.md: 4.95, 6.88
    // and 8.30 mm at 19, 56 and 70 m/s.
    let s = run("ledsgard-3d-daf-eql");
    for (v, mm) in [(19.0, 4.95), (56.0, 6.88), (70.0, 8.30)] {
        stated(
            at(&s, v)["max_downward"].as_f64().unwrap(),
            mm,
            2,
            &format!("{v} m/s"),
        );
    }
}

#[test]
#[ignore = "about 30 minutes: cargo test -p critvel-cli --test suite regression_examples_3d:: -- --ignored"]
fn ledsgard_3d_eql() {
    // README and docs/validation.md: the rail at 25 m 5.07 mm at 19 m/s and 6.85 mm at 56 m/s
    // (each speed's own summary, speed-<v>/summary.json).
    let (s, out) = run_into("ledsgard-3d-eql");
    assert!(s["complete"].as_bool().unwrap());
    for (v, mm) in [(19.0, 5.07), (56.0, 6.85)] {
        let folder = at(&s, v)["folder"].as_str().unwrap();
        let path = out.join(folder).join("summary.json");
        let one: Value = serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
        stated(receiver(&one, "rail_25m").0, mm, 2, &format!("{v} m/s"));
    }
}
