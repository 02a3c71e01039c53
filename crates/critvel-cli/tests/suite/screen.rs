//! `critvel screen`: the shipped example gives the counts stated in its header; bad sites are
//! reported in their rows, malformed sites files stop the run with the line number; one site
//! equals `critvel speed`; the results do not depend on the thread count.

use crate::common;

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use common::*;
use serde_json::Value;

const CONTRACT: &str = "site_id,critical_speed,critical_frequency,permissible_speed,pass";
const HEADER: &str = "site_id,layer,thickness,youngs_modulus,poisson_ratio,density\n";
/// Thesis Profile 3 as rows of site `id`.
fn profile3_rows(id: &str) -> String {
    format!("{id},1,2.0,30e6,0.35,2000\n{id},2,4.0,40e6,0.35,2000\n{id},3,,75e6,0.40,2000\n")
}

/// The `[track]` table of the Profile 3 example (Table 4.1 ballasted track).
fn profile3_track() -> String {
    let p3 = profile3_case();
    p3[p3.find("[track]").unwrap()..p3.find("[train]").unwrap()].to_string()
}

/// Runs `critvel screen` on `case` (written to `dir/case.toml`) with `threads` rayon threads.
fn screen_at(dir: &Path, case: &str, threads: &str) -> Output {
    let path = dir.join("case.toml");
    std::fs::write(&path, case).unwrap();
    Command::new(env!("CARGO_BIN_EXE_critvel"))
        .args([
            "screen",
            path.to_str().unwrap(),
            "--out",
            dir.join("out").to_str().unwrap(),
            "--json",
        ])
        .env("RAYON_NUM_THREADS", threads)
        .output()
        .expect("the critvel binary runs")
}

/// A scratch folder with `sites.csv` and a case screening it under the Profile 3 track at
/// 200 km/h; returns the folder and the output.
fn screen_sites(name: &str, sites: &str) -> (PathBuf, Output) {
    let dir = scratch(name);
    std::fs::write(dir.join("sites.csv"), sites).unwrap();
    let case = format!(
        "[screen]\nsites = \"sites.csv\"\nline_speed_kmh = 200.0\n\n{}",
        profile3_track()
    );
    let o = screen_at(&dir, &case, "2");
    (dir, o)
}

fn json(o: &Output) -> Value {
    let text = stdout(o);
    serde_json::from_str(&text).unwrap_or_else(|e| panic!("stdout is not only JSON ({e}): {text}"))
}

/// The rows of `out/screening.csv` as maps column -> cell.
fn rows(out: &Path) -> Vec<std::collections::HashMap<String, String>> {
    let mut r = csv::Reader::from_path(out.join("screening.csv")).unwrap();
    let header = r.headers().unwrap().clone();
    r.records()
        .map(|rec| {
            let rec = rec.unwrap();
            header
                .iter()
                .zip(rec.iter())
                .map(|(h, c)| (h.to_string(), c.to_string()))
                .collect()
        })
        .collect()
}

#[test]
fn example_gives_the_counts_in_its_header() {
    let out = scratch("screen-example");
    let o = critvel(&[
        "screen",
        "examples/screen-line.toml",
        "--out",
        out.to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let v = json(&o);
    // (track, passed, failed, errors), as stated in examples/screen-line.toml.
    let expected = [("ballasted", 19, 9, 1), ("slab", 27, 1, 1)];
    for (t, (name, passed, failed, errors)) in expected.iter().enumerate() {
        let track = &v["tracks"][t];
        assert_eq!(track["name"], *name);
        assert_eq!(track["passed"], *passed, "{name}");
        assert_eq!(track["failed"], *failed, "{name}");
        assert_eq!(track["errors"], *errors, "{name}");
    }
    let counts = &v["counts"];
    assert_eq!(counts["sites"], 29);
    assert_eq!(counts["invalid_sites"], 1);
    assert_eq!(counts["rows"], 58);
    assert_eq!(counts["passed"], 46);
    assert!((v["line_speed"].as_f64().unwrap() - 200.0 / 3.6).abs() < 1e-12);
    assert_eq!(v["provenance"]["command"], "screen");
    // The broken site S15 is among the failing rows, with its reason.
    let failing = v["failing"].as_array().unwrap();
    assert_eq!(failing.len(), 12);
    let s15 = failing.iter().find(|f| f["site_id"] == "S15").unwrap();
    assert_eq!(s15["status"], "error");
    assert!(s15["critical_speed"].is_null());
    assert!(s15["reason"]
        .as_str()
        .unwrap()
        .contains("poisson_ratio = 0.5"));
    // summary.json on disk equals the --json output (but for the provenance: wall time, date).
    let mut disk: Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let mut printed = v.clone();
    disk["provenance"] = Value::Null;
    printed["provenance"] = Value::Null;
    assert_eq!(disk, printed);
    let csv = std::fs::read_to_string(out.join("screening.csv")).unwrap();
    assert!(csv.starts_with(&format!("{CONTRACT},track,chainage_m,margin_m_s,reason\n")));
    assert_eq!(csv.lines().count(), 59);
    // S08 is thesis Profile 3: the numbers of examples/profile3-{ballasted,slab}.toml.
    let s08: Vec<f64> = rows(&out)
        .iter()
        .filter(|r| r["site_id"] == "S08")
        .map(|r| r["critical_speed"].parse().unwrap())
        .collect();
    assert!(
        (s08[0] - 78.22).abs() < 0.006 && (s08[1] - 96.80).abs() < 0.006,
        "{s08:?}"
    );
    for file in ["screening.png", "screening.svg"] {
        assert!(out.join(file).is_file(), "{file} missing");
    }
}

#[test]
fn broken_sites_are_reported_in_their_rows_and_the_others_computed() {
    let sites = format!(
        "{HEADER}{}B,1,2.0,30e6,0.5,2000\nB,2,,75e6,0.40,2000\nC,1,2.0,30e6,0.35,2000\n\
         C,2,4.0,40e6,0.35,2000\n{}",
        profile3_rows("A"),
        profile3_rows("D")
    );
    let (dir, o) = screen_sites("screen-broken", &sites);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let v = json(&o);
    assert_eq!(v["counts"]["sites"], 4);
    assert_eq!(v["counts"]["invalid_sites"], 2);
    assert_eq!(v["counts"]["errors"], 2);
    let rows = rows(&dir.join("out"));
    let ids: Vec<&str> = rows.iter().map(|r| r["site_id"].as_str()).collect();
    assert_eq!(ids, ["A", "B", "C", "D"]);
    for r in [&rows[0], &rows[3]] {
        let c: f64 = r["critical_speed"].parse().unwrap();
        assert!((c - 78.22).abs() < 0.006, "{c}");
        // Profile 3 at 200 km/h: 71 % of the critical speed, above the permissible 70 %.
        assert_eq!(r["pass"], "false");
        assert!(r["margin_m_s"].parse::<f64>().unwrap() < 0.0);
        assert!(r["reason"].contains("> permissible"), "{}", r["reason"]);
    }
    for (r, needle) in [
        (&rows[1], "layer 1 (line 5): poisson_ratio = 0.5"),
        (&rows[2], "no half-space"),
    ] {
        assert_eq!(r["pass"], "false");
        assert_eq!(r["critical_speed"], "");
        assert_eq!(r["margin_m_s"], "");
        assert!(r["reason"].contains(needle), "{}", r["reason"]);
    }
}

#[test]
fn malformed_sites_files_stop_the_run_with_the_line_and_column() {
    let p3 = profile3_rows("A");
    let cases = [
        (
            "non-number",
            format!("{HEADER}{p3}B,1,,75e6,0.4O,2000\n"),
            vec!["line 5, column poisson_ratio", "\"0.4O\" is not a number"],
        ),
        (
            "missing-column",
            "site_id,layer,thickness,youngs_modulus,density\nA,1,,75e6,2000\n".to_string(),
            vec!["line 1", "missing column \"poisson_ratio\""],
        ),
        (
            "unknown-column",
            "site_id,layer,thickness,youngs_modulus,poisson_ratio,density,depth\n".to_string(),
            vec!["line 1, column \"depth\": unknown column"],
        ),
        (
            "split-site",
            format!("{HEADER}{p3}{}{p3}", profile3_rows("B")),
            vec![
                "line 8, column site_id",
                "site \"A\" continues here",
                "line 2",
            ],
        ),
        (
            "layer-numbering",
            format!("{HEADER}A,1,2.0,30e6,0.35,2000\nA,1,,75e6,0.40,2000\n"),
            vec!["line 3, column layer", "layer 1 follows layer 1"],
        ),
    ];
    for (name, sites, needles) in cases {
        let (dir, o) = screen_sites(&format!("screen-malformed-{name}"), &sites);
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(1), "{name}: {err}");
        assert!(err.starts_with("error:"), "{name}: {err}");
        assert!(!err.contains("panicked"), "{name}: {err}");
        let file = dir.join("sites.csv");
        assert!(err.contains(file.to_str().unwrap()), "{name}: {err}");
        for n in needles {
            assert!(err.contains(n), "{name}: missing {n:?} in {err}");
        }
        assert!(stdout(&o).is_empty(), "{name}");
    }
}

#[test]
fn one_site_equals_critvel_speed() {
    let (dir, o) = screen_sites(
        "screen-one-site",
        &format!("{HEADER}{}", profile3_rows("P3")),
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let rows = rows(&dir.join("out"));
    assert_eq!(rows.len(), 1);
    let out = dir.join("speed");
    let s = critvel(&[
        "speed",
        "examples/profile3-ballasted.toml",
        "--out",
        out.to_str().unwrap(),
        "--json",
    ]);
    let v: Value = serde_json::from_str(&stdout(&s)).unwrap();
    for (column, key) in [
        ("critical_speed", "critical_speed"),
        ("critical_frequency", "critical_frequency"),
        ("permissible_speed", "permissible_speed"),
    ] {
        let screen: f64 = rows[0][column].parse().unwrap();
        let speed = v[key].as_f64().unwrap();
        assert!(
            (screen - speed).abs() < 1e-9,
            "{column}: {screen} vs {speed}"
        );
    }
}

#[test]
fn results_do_not_depend_on_the_thread_count() {
    let case = std::fs::read_to_string(repo_root().join("examples/screen-line.toml")).unwrap();
    let sites = std::fs::read_to_string(repo_root().join("examples/line-sites.csv")).unwrap();
    let csv: Vec<String> = ["1", "2"]
        .iter()
        .map(|threads| {
            let dir = scratch(&format!("screen-threads-{threads}"));
            std::fs::write(dir.join("line-sites.csv"), &sites).unwrap();
            let o = screen_at(&dir, &case, threads);
            assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
            std::fs::read_to_string(dir.join("out/screening.csv")).unwrap()
        })
        .collect();
    assert_eq!(csv[0], csv[1]);
}

#[test]
fn case_errors_name_the_key() {
    let dir = scratch("screen-case-errors");
    std::fs::write(
        dir.join("sites.csv"),
        format!("{HEADER}{}", profile3_rows("A")),
    )
    .unwrap();
    let track = profile3_track();
    let screen = "[screen]\nsites = \"sites.csv\"\n";
    let cases = [
        (
            format!("line_speed = 50.0\n{track}"),
            "needs a [screen] table",
        ),
        (format!("{screen}{track}"), "needs the line speed"),
        (
            format!("line_speed = 50.0\n{screen}line_speed_kmh = 200.0\n{track}"),
            "given twice (line_speed and screen.line_speed_kmh)",
        ),
        (
            format!("{screen}line_speed = -5.0\n{track}"),
            "screen.line_speed = -5",
        ),
        (format!("{screen}line_speed = 50.0\n"), "needs a track"),
        (
            format!("{screen}line_speed = 50.0\n[soil]\nmodes = 3\n{track}"),
            "soil.modes = 3",
        ),
        (
            format!(
                "{screen}line_speed = 50.0\n[[soil.layers]]\nyoungs_modulus = 75e6\n\
                 poisson_ratio = 0.4\ndensity = 2000.0\n{track}"
            ),
            "remove [[soil.layers]]",
        ),
        (
            format!("[screen]\nsites = \"nowhere.csv\"\nline_speed = 50.0\n{track}"),
            "cannot read sites file",
        ),
        (
            format!("{screen}line_speed = 50.0\nspeed = 3\n{track}"),
            "unknown field `speed`",
        ),
    ];
    for (case, needle) in cases {
        let o = screen_at(&dir, &case, "2");
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(1), "{needle}: {err}");
        assert!(err.contains(needle), "missing {needle:?} in {err}");
    }
}
