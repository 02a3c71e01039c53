//! Running the `critvel` binary from tests.
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

pub fn repo_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// A fresh scratch folder for one test: `name` within a folder of the calling test file's
/// own, so that tests of different files, which run at the same time in one binary, never
/// share one.
#[track_caller]
pub fn scratch(name: &str) -> PathBuf {
    let file = Path::new(std::panic::Location::caller().file());
    let stem = file
        .file_stem()
        .map_or("tests".into(), |s| s.to_string_lossy());
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join(&*stem)
        .join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

pub fn critvel(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_critvel"))
        .args(args)
        .current_dir(repo_root())
        .output()
        .expect("the critvel binary runs")
}

pub fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

pub fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

/// The thesis Profile 3 ballasted example, as text.
pub fn profile3_case() -> String {
    std::fs::read_to_string(repo_root().join("examples/profile3-ballasted.toml")).unwrap()
}

/// A short hash of a text, for per-case scratch folder names (FNV-1a).
pub fn fxhash(s: &str) -> u64 {
    s.bytes().fold(0xcbf29ce484222325, |h, b| {
        (h ^ b as u64).wrapping_mul(0x100000001b3)
    })
}

/// Asserts that `o` is a bad-input failure: exit code 1, no panic, an `error:` message on
/// stderr containing every needle, nothing on stdout.
pub fn assert_input_error(o: &Output, needles: &[&str]) {
    let err = stderr(o);
    assert_eq!(o.status.code(), Some(1), "exit code for {needles:?}: {err}");
    assert!(!err.contains("panicked"), "{err}");
    assert!(err.starts_with("error:"), "{err}");
    for n in needles {
        assert!(err.contains(n), "missing {n:?} in: {err}");
    }
    assert!(stdout(o).is_empty(), "{}", stdout(o));
}

/// A number field of a JSON object (panics naming the key otherwise).
pub fn number(v: &serde_json::Value, key: &str) -> f64 {
    v[key]
        .as_f64()
        .unwrap_or_else(|| panic!("{key} is not a number: {}", v[key]))
}

/// The rows of a CSV file as numbers, after checking its header.
pub fn csv_rows(path: &Path, header: &str) -> Vec<Vec<f64>> {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some(header), "{}", path.display());
    lines
        .map(|l| {
            l.split(',')
                .map(|c| {
                    c.parse()
                        .unwrap_or_else(|e| panic!("{}: {c:?} in {l:?}: {e}", path.display()))
                })
                .collect()
        })
        .collect()
}

/// Whether `a` is within `rel` of `b` (relative).
pub fn close(a: f64, b: f64, rel: f64) -> bool {
    (a - b).abs() <= rel * b.abs()
}

/// `text` with `from` replaced by `to`; `from` must occur (a test must not pass on an
/// unchanged case).
pub fn edit(text: &str, from: &str, to: &str) -> String {
    assert!(text.contains(from), "{from:?} is not in the case:\n{text}");
    text.replacen(from, to, 1)
}

/// Writes `case` to `dir/case.toml` and runs `critvel <command>` on it into `dir/out`.
pub fn run_case(command: &str, dir: &Path, case: &str, json: bool) -> (PathBuf, Output) {
    let path = dir.join("case.toml");
    std::fs::write(&path, case).unwrap();
    let out = dir.join("out");
    let mut args = vec![
        command,
        path.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ];
    if json {
        args.push("--json");
    }
    let o = critvel(&args);
    (out, o)
}
