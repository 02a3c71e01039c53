//! The cost estimate against the measured run, on the machine that runs the tests
//! (docs/performance.md, "Cost estimates"): the small shipped examples within a factor of 2
//! either way, and no unusual case more than three times its estimate. The estimate is read
//! from the refusal that `--max-minutes` prints, then the run is timed; the cases of a test run
//! one after another, so that they do not share the cores, and the two tests one after the
//! other (a lock), since the test harness runs tests in parallel.

mod common;

use std::sync::Mutex;
use std::time::Instant;

use common::*;

/// Held by each test while it times runs.
static CORES: Mutex<()> = Mutex::new(());

const LEDSGARD: &str = include_str!("../../../examples/ledsgard.toml");
const LEDSGARD_EQL: &str = include_str!("../../../examples/ledsgard-eql.toml");
const SMALL: &str = include_str!("common/fem_small.toml");

/// `case` with its `speeds = [...]` list (over any number of lines) replaced by `speeds`,
/// without `plot_speeds`, receivers or a field.
fn at_speeds(case: &str, speeds: &str) -> String {
    let mut out = String::new();
    let mut in_list = false;
    let mut in_points = false;
    for line in case.lines() {
        if in_list {
            in_list = !line.contains(']');
            continue;
        }
        if line.starts_with('[') {
            in_points = line.starts_with("[[daf.receivers]]") || line.starts_with("[daf.field]");
        }
        if in_points {
            continue;
        }
        if line.starts_with("speeds = [") {
            out.push_str(&format!("speeds = {speeds}\n"));
            in_list = !line.contains(']');
        } else if !line.starts_with("plot_speeds") {
            out.push_str(line);
            out.push('\n');
        }
    }
    out
}

/// The estimate (s) of `command` on `case`, from the refusal of `--max-minutes 1e-6`.
fn estimate(command: &str, dir: &std::path::Path, case: &str) -> f64 {
    let path = dir.join("case.toml");
    std::fs::write(&path, case).unwrap();
    let out = dir.join("estimate");
    let o = critvel(&[
        command,
        path.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--max-minutes",
        "1e-6",
    ]);
    let err = stderr(&o);
    let rest = err
        .split("estimated at about ")
        .nth(1)
        .unwrap_or_else(|| panic!("no estimate in: {err}"));
    let mut words = rest.split_whitespace();
    let value: f64 = words.next().unwrap().parse().unwrap();
    let unit = words.next().unwrap().trim_end_matches(',');
    value
        * match unit {
            "s" => 1.0,
            "minutes" => 60.0,
            "hours" => 3600.0,
            "days" => 86400.0,
            u => panic!("unit {u} in: {err}"),
        }
}

/// Runs `case` by `command` in `dir` after reading its estimate: (estimate, measured), s.
fn estimated_and_measured(command: &str, dir: &std::path::Path, case: &str) -> (f64, f64) {
    let estimated = estimate(command, dir, case);
    let start = Instant::now();
    let (_, o) = run_case(command, dir, case, false);
    let took = start.elapsed().as_secs_f64();
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    (estimated, took)
}

/// The shipped examples small enough for CI, each estimate within a factor of 2 of its run
/// (measured 2026-12-25, AMD EPYC VM, two cores: `fem-quick.toml` 3.2 s against 3.4 s,
/// in double precision 3.2 s against 3.5 s; the small test case 0.3 s against 0.3 s;
/// `ledsgard.toml` 4.4 s against 4.6 s; `study-thesis.toml` 1.8 s against 2.0 s).
#[test]
fn the_small_examples_run_within_twice_their_estimates() {
    let _cores = CORES.lock().unwrap_or_else(|e| e.into_inner());
    let example =
        |name: &str| std::fs::read_to_string(repo_root().join("examples").join(name)).unwrap();
    let quick = example("fem-quick.toml");
    let cases: Vec<(&str, &str, String)> = vec![
        ("fem", "examples/fem-quick.toml", quick.clone()),
        (
            "fem",
            "examples/fem-quick.toml in double precision",
            quick.replacen("[fem]\n", "[fem]\nprecision = \"double\"\n", 1),
        ),
        (
            "fem",
            "the small test case (set-up and outputs)",
            SMALL.to_string(),
        ),
        ("daf", "examples/ledsgard.toml", LEDSGARD.to_string()),
        (
            "study",
            "examples/study-thesis.toml",
            example("study-thesis.toml"),
        ),
    ];
    for (i, (command, what, case)) in cases.iter().enumerate() {
        let (estimated, took) =
            estimated_and_measured(command, &scratch(&format!("estimates-shipped-{i}")), case);
        eprintln!("{what}: estimated {estimated:.1} s, took {took:.1} s");
        assert!(
            took <= 2.0 * estimated && took >= 0.5 * estimated,
            "{what}: took {took:.2} s against its estimate of {estimated:.2} s: more than a factor 2 off"
        );
    }
}

#[test]
fn no_run_takes_more_than_three_times_its_estimate() {
    let _cores = CORES.lock().unwrap_or_else(|e| e.into_inner());
    let one_speed = at_speeds(LEDSGARD_EQL, "[40.0]");
    let cases: Vec<(&str, &str, String)> = vec![
        // A hyperbolic curve at 1e-8 softens the embankment 1e4-fold after one run; before
        // the iteration stopped at 1 % of strain it was still running after 300 s against
        // 14 s estimated. Measured: 6.7 s.
        (
            "daf",
            "a curve that softens the soil 1e4-fold",
            one_speed.replace("reference_strain = 4e-4", "reference_strain = 1e-8"),
        ),
        // The same speed on the example's curves (3.7 s).
        ("daf", "the Ledsgård curves at 40 m/s", one_speed.clone()),
        // A receiver 1 km from the track (8.8 s, estimated 5.5 minutes).
        (
            "daf",
            "a receiver 1 km from the track",
            at_speeds(LEDSGARD, "[40.0]")
                + "\n[[daf.receivers]]\nname = \"far\"\ny = 1000.0\nz = 0.0\n",
        ),
        // The small 3D case with its soft clay iterated on a soft curve.
        (
            "fem",
            "a 3D run iterated on a soft curve",
            SMALL.replace(
                "name = \"soft clay\"\n",
                "name = \"soft clay\"\nmodulus_curve = \"clay\"\n",
            ) + "\n[fem.equivalent_linear]\nmode = \"layer\"\n\n[[modulus_curves]]\n\
                 name = \"clay\"\nmodel = \"hyperbolic\"\nreference_strain = 1e-6\n",
        ),
    ];
    for (i, (command, what, case)) in cases.iter().enumerate() {
        let (estimated, took) =
            estimated_and_measured(command, &scratch(&format!("estimates-{i}")), case);
        eprintln!("{what}: estimated {estimated:.1} s, took {took:.1} s");
        assert!(
            took <= 3.0 * estimated,
            "{what}: took {took:.1} s, more than 3 x its estimate {estimated:.1} s"
        );
    }
}
