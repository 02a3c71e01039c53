//! Outputs that never mislead and never destroy: a closed or full stdout, an output folder
//! holding an input, a failed run beside a previous one, two runs into one folder, NaN.

use crate::common;

use std::path::Path;
use std::process::{Command, Stdio};

use common::*;

const PROFILE3: &str = "examples/profile3-ballasted.toml";

/// The Winkler-beam example with `from` replaced by `to`.
fn winkler(from: &str, to: &str) -> String {
    let text = std::fs::read_to_string(repo_root().join("examples/winkler-beam.toml")).unwrap();
    edit(&text, from, to)
}

/// The names in `dir`, sorted.
fn names(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

fn read(path: &Path) -> Vec<u8> {
    std::fs::read(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

#[test]
fn a_closed_stdout_ends_quietly_with_the_outputs_written() {
    let dir = scratch("safety-broken-pipe");
    let out = dir.join("out");
    for json in [false, true] {
        let mut args = vec!["speed", PROFILE3, "--out", out.to_str().unwrap()];
        if json {
            args.push("--json");
        }
        let mut child = Command::new(env!("CARGO_BIN_EXE_critvel"))
            .args(&args)
            .current_dir(repo_root())
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        // The reader goes before the report is printed: writing it is a broken pipe.
        drop(child.stdout.take());
        let o = child.wait_with_output().unwrap();
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(0), "json {json}: {err}");
        assert!(err.is_empty(), "json {json}: {err}");
        assert!(out.join("summary.json").is_file());
    }
}

#[test]
fn a_full_stdout_is_an_error_not_a_panic() {
    let Ok(full) = std::fs::OpenOptions::new().write(true).open("/dev/full") else {
        eprintln!("no /dev/full here: skipped");
        return;
    };
    let dir = scratch("safety-dev-full");
    let o = Command::new(env!("CARGO_BIN_EXE_critvel"))
        .args(["speed", PROFILE3, "--json", "--out"])
        .arg(dir.join("out"))
        .current_dir(repo_root())
        .stdout(full)
        .output()
        .unwrap();
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(!err.contains("panicked"), "{err}");
    assert!(
        err.starts_with("error: cannot write to standard output: "),
        "{err}"
    );
}

#[test]
fn an_output_folder_holding_an_input_is_refused_before_anything_is_written() {
    let dir = scratch("safety-inputs");
    // `critvel speed d/summary.json --out d` would replace the case file.
    let case = dir.join("summary.json");
    std::fs::write(&case, profile3_case()).unwrap();
    let o = critvel(&[
        "speed",
        case.to_str().unwrap(),
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert_input_error(
        &o,
        &[
            "case file",
            case.to_str().unwrap(),
            "inside the output folder",
        ],
    );
    assert_eq!(names(&dir), ["summary.json"]);
    assert_eq!(read(&case), profile3_case().as_bytes());

    // A sites file inside --out (the case file elsewhere).
    let screen = std::fs::read_to_string(repo_root().join("examples/screen-line.toml")).unwrap();
    let screen = edit(
        &screen,
        "sites = \"line-sites.csv\"",
        "sites = \"data/screening.csv\"",
    );
    let data = dir.join("data");
    std::fs::create_dir_all(&data).unwrap();
    let sites = read(&repo_root().join("examples/line-sites.csv"));
    std::fs::write(data.join("screening.csv"), &sites).unwrap();
    let case = dir.join("screen.toml");
    std::fs::write(&case, &screen).unwrap();
    let o = critvel(&[
        "screen",
        case.to_str().unwrap(),
        "--out",
        data.to_str().unwrap(),
    ]);
    assert_input_error(
        &o,
        &["screen.sites", "screening.csv", "inside the output folder"],
    );
    assert_eq!(names(&data), ["screening.csv"]);
    assert_eq!(read(&data.join("screening.csv")), sites);

    // A profiles file inside --out.
    let study = std::fs::read_to_string(repo_root().join("examples/study-thesis.toml")).unwrap();
    let study = edit(
        &study,
        "seed = 42",
        "seed = 42\nprofiles = \"data/profiles.csv\"",
    );
    std::fs::write(data.join("profiles.csv"), "site_id,layer\n").unwrap();
    std::fs::write(&case, &study).unwrap();
    let o = critvel(&[
        "study",
        case.to_str().unwrap(),
        "--out",
        data.to_str().unwrap(),
    ]);
    assert_input_error(
        &o,
        &["study.profiles", "profiles.csv", "inside the output folder"],
    );
    assert_eq!(read(&data.join("profiles.csv")), b"site_id,layer\n");
}

#[test]
fn a_folder_that_does_not_hold_critvel_outputs_is_not_replaced() {
    let dir = scratch("safety-foreign-folder");
    std::fs::write(dir.join("notes.txt"), "mine").unwrap();
    let o = critvel(&["speed", PROFILE3, "--out", dir.to_str().unwrap()]);
    assert_input_error(&o, &[dir.to_str().unwrap(), "no summary.json"]);
    assert_eq!(names(&dir), ["notes.txt"]);
}

#[test]
fn a_second_run_replaces_the_folder_whole() {
    let dir = scratch("safety-replace");
    let out = dir.join("out");
    let o = critvel(&[
        "daf",
        "examples/winkler-beam.toml",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(out.join("peaks.csv").is_file());
    let o = critvel(&["speed", PROFILE3, "--out", out.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert_eq!(
        names(&out),
        [
            "dispersion.csv",
            "dispersion.png",
            "dispersion.svg",
            "summary.json"
        ]
    );
    // Nothing is left beside it: no partial or old folder.
    assert_eq!(names(&dir), ["out"]);
}

#[test]
fn inputs_that_made_a_nan_are_refused_by_their_range_and_leave_the_previous_outputs() {
    let dir = scratch("safety-non-finite");
    let out = dir.join("out");
    let o = critvel(&["speed", PROFILE3, "--out", out.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let before: Vec<(String, Vec<u8>)> = names(&out)
        .into_iter()
        .map(|n| (n.clone(), read(&out.join(n))))
        .collect();
    // Inputs that made the DAF NaN (written as NaN in peaks.csv with exit 0, before the
    // output layer refused non-finite numbers with exit 4): now outside their keys' ranges.
    for (from, to, key) in [
        (
            "rail_mass = 610.0 ",
            "rail_mass = 1e300 ",
            "track.rail_mass = 1e300",
        ),
        (
            "load = 100e3",
            "load = 5e-324",
            "train.axles[1].load = 5e-324",
        ),
    ] {
        let case = dir.join("nan.toml");
        std::fs::write(&case, winkler(from, to)).unwrap();
        let o = critvel(&[
            "daf",
            case.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ]);
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(1), "{to}: {err}");
        assert!(!err.contains("panicked"), "{err}");
        assert!(err.contains(&format!("{key}: outside the range")), "{err}");
        assert!(stdout(&o).is_empty());
        let after: Vec<(String, Vec<u8>)> = names(&out)
            .into_iter()
            .map(|n| (n.clone(), read(&out.join(n))))
            .collect();
        assert!(after == before, "{to}: the previous outputs changed");
        assert_eq!(names(&dir), ["nan.toml", "out"]);
    }
}
