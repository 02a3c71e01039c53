//! `critvel study`: reproducible random-profile studies and the direction of the thesis' §4.4
//! findings on the same profiles (slab faster than ballasted; critical speed falls as Poisson's
//! ratio rises; falls with ballast height; rises with slab height).

use crate::common;

use std::process::Command;

use common::*;
use serde_json::Value;

fn small_case(count: usize, seed: u64) -> String {
    let text = std::fs::read_to_string(repo_root().join("examples/study-thesis.toml")).unwrap();
    text.replace("count = 1000", &format!("count = {count}"))
        .replace("seed = 42", &format!("seed = {seed}"))
}

fn run_study(name: &str, case: &str, threads: &str) -> (std::path::PathBuf, Value) {
    let dir = scratch(name);
    let path = dir.join("case.toml");
    std::fs::write(&path, case).unwrap();
    let out = dir.join("out");
    let o = Command::new(env!("CARGO_BIN_EXE_critvel"))
        .args([
            "study",
            path.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
            "--json",
        ])
        .env("RAYON_NUM_THREADS", threads)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    (out, serde_json::from_str(&stdout(&o)).unwrap())
}

fn mean(v: &Value, track: &str, parameter: &str, value: Option<f64>) -> f64 {
    v["variants"]
        .as_array()
        .unwrap()
        .iter()
        .find(|x| {
            x["track"] == track && x["parameter"] == parameter && x["value"].as_f64() == value
        })
        .unwrap_or_else(|| panic!("no variant {track} {parameter} {value:?}"))["critical_speed"]
        ["mean"]
        .as_f64()
        .unwrap()
}

#[test]
fn same_seed_is_byte_identical_on_one_or_two_threads_and_a_new_seed_changes_it() {
    let (a, _) = run_study("study-seed-1t", &small_case(60, 42), "1");
    let (b, _) = run_study("study-seed-2t", &small_case(60, 42), "2");
    let (c, _) = run_study("study-seed-43", &small_case(60, 43), "2");
    let read = |d: &std::path::Path, f: &str| std::fs::read(d.join(f)).unwrap();
    assert_eq!(read(&a, "results.csv"), read(&b, "results.csv"));
    assert_eq!(read(&a, "profiles.csv"), read(&b, "profiles.csv"));
    assert_ne!(read(&a, "results.csv"), read(&c, "results.csv"));
    for f in [
        "summary.json",
        "results.csv",
        "profiles.csv",
        "histogram.png",
        "histogram.svg",
        "sweep-ballast_height.png",
        "sweep-soil-poisson_ratio.svg",
    ] {
        assert!(a.join(f).is_file(), "{f} missing");
    }
    let header = String::from_utf8(read(&a, "results.csv")).unwrap();
    assert!(header
        .starts_with("profile,track,parameter,value,critical_speed,critical_frequency,reason\n"));
}

#[test]
fn thesis_directions_hold_on_the_same_profiles() {
    let (_, v) = run_study("study-directions", &small_case(150, 7), "2");
    assert_eq!(v["count"], 150);
    let (ballasted, slab) = (
        mean(&v, "ballasted", "baseline", None),
        mean(&v, "slab", "baseline", None),
    );
    assert!(
        slab > ballasted * 1.03,
        "slab {slab} vs ballasted {ballasted} (thesis: +11 %)"
    );
    for track in ["ballasted", "slab"] {
        let dry = mean(&v, track, "soil.poisson_ratio", Some(0.2));
        let wet = mean(&v, track, "soil.poisson_ratio", Some(0.49));
        assert!(
            wet < dry,
            "{track}: saturation lowers the critical speed ({dry} -> {wet})"
        );
    }
    assert!(
        mean(&v, "ballasted", "ballast_height", Some(0.9))
            < mean(&v, "ballasted", "ballast_height", Some(0.1))
    );
    assert!(
        mean(&v, "slab", "slab_height", Some(0.5)) > mean(&v, "slab", "slab_height", Some(0.15))
    );
}

#[test]
fn bad_study_input_is_an_error() {
    let dir = scratch("study-bad");
    for (text, needle) in [
        (small_case(0, 1), "study.count = 0"),
        (
            small_case(10, 1).replace("parameter = \"ballast_height\"", "parameter = \"colour\""),
            "study.sweep[1].parameter = \"colour\"",
        ),
        (
            small_case(10, 1).replace("values = [0.2, 0.3, 0.4, 0.45, 0.49]", "values = []"),
            "study.sweep[3].values is empty",
        ),
        (
            small_case(10, 1).replace(
                "values = [0.2, 0.3, 0.4, 0.45, 0.49]",
                "values = [0.3, 0.2]",
            ),
            "study.sweep[3].values must be strictly increasing: 0.3 is followed by 0.2",
        ),
        (
            small_case(10, 1).replace(
                "values = [0.2, 0.3, 0.4, 0.45, 0.49]",
                "values = [0.2, 0.5]",
            ),
            "study.sweep[3].values[2] = 0.5: outside the range critvel accepts, 0 to 0.499",
        ),
    ] {
        let path = dir.join("case.toml");
        std::fs::write(&path, text).unwrap();
        let o = critvel(&[
            "study",
            path.to_str().unwrap(),
            "--out",
            dir.join("out").to_str().unwrap(),
        ]);
        assert_eq!(o.status.code(), Some(1), "{needle}: {}", stderr(&o));
        assert!(
            stderr(&o).contains(needle),
            "missing {needle:?} in {}",
            stderr(&o)
        );
        assert!(!stderr(&o).contains("panicked"));
    }
}

#[test]
fn stochastic_site_gives_the_probability_of_a_too_low_critical_speed() {
    let text = std::fs::read_to_string(repo_root().join("examples/study-site.toml")).unwrap();
    let (_, v) = run_study(
        "study-site",
        &text.replace("count = 1000", "count = 300"),
        "2",
    );
    let var = &v["variants"][0];
    assert_eq!(v["profiles"], "stochastic site");
    assert!((v["required_critical_speed"].as_f64().unwrap() - 200.0 / 3.6 / 0.7).abs() < 1e-9);
    // The mean site is Profile 3 (78.22 m/s); lognormal scatter keeps the mean close and the
    // required 79.4 m/s near the median, so roughly half the realisations fall below it.
    let mean = var["critical_speed"]["mean"].as_f64().unwrap();
    assert!((mean - 78.2).abs() < 2.0, "{mean}");
    let p = var["probability_below_required"].as_f64().unwrap();
    assert!((0.4..0.75).contains(&p), "{p}");
    // No correlation -> less scatter of the site's critical speed than full correlation.
    let sd = |c: &str| {
        let (_, v) = run_study(
            &format!("study-site-{c}"),
            &text
                .replace("count = 1000", "count = 300")
                .replace("correlation = 0.5", &format!("correlation = {c}")),
            "2",
        );
        v["variants"][0]["critical_speed"]["sd"].as_f64().unwrap()
    };
    assert!(sd("0.0") < sd("1.0"));
}

#[test]
fn a_written_profiles_file_reruns_to_the_same_results() {
    let (first, _) = run_study("study-rerun-a", &small_case(40, 5), "2");
    let profiles = first.join("profiles.csv");
    let case = small_case(40, 5).replace(
        "seed = 5",
        &format!("seed = 5\nprofiles = \"{}\"", profiles.display()),
    );
    let (second, v) = run_study("study-rerun-b", &case, "2");
    assert_eq!(v["count"], 40);
    let read = |d: &std::path::Path| std::fs::read_to_string(d.join("results.csv")).unwrap();
    // The CSV holds the shortest round-trip representation of every number: identical results.
    assert_eq!(read(&first), read(&second));
}

#[test]
fn full_examples_give_their_headline_numbers() {
    let text = std::fs::read_to_string(repo_root().join("examples/study-thesis.toml")).unwrap();
    let (_, v) = run_study("study-thesis-full", &text, "2");
    assert!((mean(&v, "ballasted", "baseline", None) - 92.51).abs() < 0.006);
    assert!((mean(&v, "slab", "baseline", None) - 101.56).abs() < 0.006);
    let text = std::fs::read_to_string(repo_root().join("examples/study-site.toml")).unwrap();
    let (_, v) = run_study("study-site-full", &text, "2");
    assert!((mean(&v, "ballasted", "baseline", None) - 78.12).abs() < 0.006);
    let p = v["variants"][0]["probability_below_required"]
        .as_f64()
        .unwrap();
    assert!((p - 0.587).abs() < 1e-9, "{p}");
}
