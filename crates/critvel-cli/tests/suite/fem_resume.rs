//! `critvel fem` interrupted and resumed on examples/fem-quick.toml: a run stopped after a
//! step (the testing aid `CRITVEL_STOP_AFTER_STEP`, and a real SIGINT) writes its outputs so far
//! marked partial with exit code 130, and `--resume` continues it to the outputs of an
//! uninterrupted run, byte for byte; a resume with another case or a broken checkpoint is
//! refused.

use crate::common;

use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::sync::OnceLock;
use std::time::{Duration, Instant};

use common::*;
use serde_json::Value;

/// The summary's fields that measure the machine (and the date), not the run.
const TIMING: [&str; 5] = [
    "provenance",
    "setup_time",
    "stepping_time",
    "element_updates_per_second",
    "peak_memory_bytes",
];

/// The case file shared by every run here (the summary names it).
fn case_file() -> &'static Path {
    static CASE: OnceLock<PathBuf> = OnceLock::new();
    CASE.get_or_init(|| {
        let dir = scratch("fem_resume_case");
        let path = dir.join("fem-quick.toml");
        std::fs::copy(repo_root().join("examples/fem-quick.toml"), &path).unwrap();
        path
    })
}

fn fem(case: &Path, out: &Path, extra: &[&str], stop_after: Option<u64>) -> Output {
    let mut c = Command::new(env!("CARGO_BIN_EXE_critvel"));
    c.args([
        "fem",
        case.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ])
    .args(extra)
    .current_dir(repo_root())
    .env_remove("CRITVEL_STOP_AFTER_STEP");
    if let Some(k) = stop_after {
        c.env("CRITVEL_STOP_AFTER_STEP", k.to_string());
    }
    c.output().expect("the critvel binary runs")
}

/// The uninterrupted run, once for all tests.
fn whole() -> &'static Path {
    static WHOLE: OnceLock<PathBuf> = OnceLock::new();
    WHOLE.get_or_init(|| {
        let out = scratch("fem_resume_whole").join("out");
        let o = fem(case_file(), &out, &[], None);
        assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
        assert!(!out.join("checkpoint.bin").exists());
        out
    })
}

/// Every file under `dir`, relative to it, sorted.
fn files(dir: &Path) -> Vec<PathBuf> {
    fn walk(root: &Path, dir: &Path, out: &mut Vec<PathBuf>) {
        for e in std::fs::read_dir(dir).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                walk(root, &p, out);
            } else {
                out.push(p.strip_prefix(root).unwrap().to_path_buf());
            }
        }
    }
    let mut out = Vec::new();
    walk(dir, dir, &mut out);
    out.sort();
    out
}

fn summary(dir: &Path) -> Value {
    serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap()
}

/// Asserts that `resumed` holds the files of the uninterrupted run, each byte for byte, and
/// the same summary but for its timing fields.
fn assert_same_as_whole(resumed: &Path) {
    let whole = whole();
    assert_eq!(files(resumed), files(whole));
    for f in files(whole) {
        if f != Path::new("summary.json") {
            let (a, b) = (
                std::fs::read(whole.join(&f)).unwrap(),
                std::fs::read(resumed.join(&f)).unwrap(),
            );
            assert!(a == b, "{} differs", f.display());
        }
    }
    let strip = |mut v: Value| {
        for k in TIMING {
            assert!(v.get(k).is_some(), "{k}");
            v[k] = Value::Null;
        }
        v
    };
    let (a, b) = (strip(summary(whole)), strip(summary(resumed)));
    assert_eq!(a, b);
    assert_eq!(a["complete"], Value::Bool(true));
    assert_eq!(a["partial"], Value::Null);
}

/// Asserts that `o` is a stopped run whose `out` is marked partial with a checkpoint.
fn assert_partial(o: &Output, out: &Path, needle: &str) -> Value {
    assert_eq!(o.status.code(), Some(130), "{}", stderr(o));
    let s = summary(out);
    assert_eq!(s["complete"], Value::Bool(false));
    let why = s["partial"].as_str().expect("a partial reason");
    assert!(why.contains(needle), "{why}");
    assert!(out.join("checkpoint.bin").is_file());
    let report = stdout(o);
    assert!(
        report.contains("PARTIAL") && report.contains("--resume"),
        "{report}"
    );
    s
}

#[test]
fn a_stopped_run_resumed_equals_an_uninterrupted_one_byte_for_byte() {
    let dir = scratch("fem_resume_stopped");
    let stopped = dir.join("stopped");
    // Not a multiple of the surface snapshots' 100 steps nor of the progress bar's 16.
    let o = fem(case_file(), &stopped, &[], Some(777));
    let s = assert_partial(&o, &stopped, "CRITVEL_STOP_AFTER_STEP at soil step 777 of");
    assert_eq!(s["steps"], 777);
    let rows = std::fs::read_to_string(stopped.join("receivers.csv"))
        .unwrap()
        .lines()
        .count();
    assert_eq!(rows, 1 + 778, "header, t = 0 and each step");
    let resumed = dir.join("resumed");
    let o = fem(
        case_file(),
        &resumed,
        &["--resume", stopped.to_str().unwrap()],
        None,
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert_same_as_whole(&resumed);
}

#[test]
fn ctrl_c_writes_a_partial_folder_that_resumes_in_place() {
    let dir = scratch("fem_resume_sigint");
    let out = dir.join("out");
    let mut child = Command::new(env!("CARGO_BIN_EXE_critvel"))
        .args(["fem", case_file().to_str().unwrap(), "--out"])
        .arg(&out)
        .current_dir(repo_root())
        .env_remove("CRITVEL_STOP_AFTER_STEP")
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // Once the time loop has passed step 200 (its third surface snapshot is on disk).
    let third = dir
        .join(format!("out.partial-{}", child.id()))
        .join("surface/surface_000002.vtr");
    let start = Instant::now();
    while !third.is_file() {
        assert!(start.elapsed() < Duration::from_secs(120), "no snapshot");
        assert!(
            child.try_wait().unwrap().is_none(),
            "ended before the signal"
        );
        std::thread::sleep(Duration::from_millis(5));
    }
    let kill = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(kill.success());
    let o = child.wait_with_output().unwrap();
    assert!(stderr(&o).contains("interrupted"), "{}", stderr(&o));
    assert_partial(&o, &out, "interrupted by Ctrl-C or SIGTERM at soil step");
    // --resume from --out itself, which the resumed run replaces.
    let o = fem(
        case_file(),
        &out,
        &["--resume", out.to_str().unwrap()],
        None,
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert_same_as_whole(&out);
}

#[test]
fn resume_refuses_another_case_a_broken_checkpoint_and_several_speeds() {
    let dir = scratch("fem_resume_refused");
    let stopped = dir.join("stopped");
    let o = fem(case_file(), &stopped, &[], Some(3));
    assert_partial(&o, &stopped, "step 3 of");
    let text = std::fs::read_to_string(case_file()).unwrap();
    let resume = |case: &str, from: &Path| {
        let path = dir.join("case.toml");
        std::fs::write(&path, case).unwrap();
        fem(
            &path,
            &dir.join("out"),
            &["--resume", from.to_str().unwrap()],
            None,
        )
    };
    let faster = edit(&text, "speed = 40.0", "speed = 41.0");
    assert_input_error(&resume(&faster, &stopped), &["checkpoint", "another case"]);
    // The run-control key is not part of the case's fingerprint: this one resumes.
    let checkpointed = edit(
        &text,
        "speed = 40.0",
        "checkpoint_minutes = 30\nspeed = 40.0",
    );
    let other = edit(&text, "speed = 40.0", "speeds = [40.0, 50.0]");
    assert_input_error(
        &resume(&other, &stopped),
        &["--resume", "single-speed", "[fem] speeds"],
    );
    // Issue 29: --out inside the folder resumed from (in place is allowed: above).
    let o = fem(
        case_file(),
        &stopped.join("sub"),
        &["--resume", stopped.to_str().unwrap()],
        None,
    );
    assert_input_error(&o, &["lies inside the folder resumed from (--resume)"]);
    let broken = dir.join("broken");
    std::fs::create_dir_all(&broken).unwrap();
    assert_input_error(
        &resume(&text, &broken),
        &["cannot read its checkpoint", "checkpoint.bin"],
    );
    let bytes = std::fs::read(stopped.join("checkpoint.bin")).unwrap();
    std::fs::write(broken.join("checkpoint.bin"), &bytes[..bytes.len() / 2]).unwrap();
    assert_input_error(&resume(&text, &broken), &["checkpoint", "corrupt"]);
    // Issue 29: a checkpoint of the right length with altered bytes resumed with exit 0 and
    // "complete": true (and other outputs); its state's checksum now refuses it, wherever the
    // bytes changed (a light and a heavy corruption, in the state and at its end).
    for (at, count) in [
        (bytes.len() / 2, 1),
        (bytes.len() / 3, 4096),
        (bytes.len() - 1, 1),
    ] {
        let mut altered = bytes.clone();
        for b in &mut altered[at..(at + count).min(bytes.len())] {
            *b ^= 0x5a;
        }
        std::fs::write(broken.join("checkpoint.bin"), &altered).unwrap();
        assert_input_error(
            &resume(&text, &broken),
            &["checkpoint", "corrupt", "do not match the checksum"],
        );
    }
    std::fs::write(broken.join("checkpoint.bin"), b"not a checkpoint").unwrap();
    assert_input_error(&resume(&text, &broken), &["not a critvel fem checkpoint"]);
    let o = resume(&checkpointed, &stopped);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let bad = edit(
        &text,
        "speed = 40.0",
        "checkpoint_minutes = 0\nspeed = 40.0",
    );
    let (_, o) = run_case("fem", &dir, &bad, false);
    assert_input_error(&o, &["fem.checkpoint_minutes = 0", "0.001 to 1e5 min"]);
}

/// The 64-bit FNV-1a hash of `bytes` (the checkpoint's checksum, docs/fem.md).
fn fnv1a(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325, |h, &b| {
        (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3)
    })
}

#[test]
fn a_soil_that_swings_while_the_rail_stays_bounded_is_not_reported_complete() {
    // Issue 29: the divergence check watched only the rail, so a run whose soil blew up under
    // bounded rail deflections ended "complete": true. A checkpoint with one soil displacement
    // (an unconstrained node in the middle of the list) set to 5 m and its
    // checksum made to match, as a run that had blown up there would leave it: the resumed run
    // now stops as unstable, naming the soil, instead of completing.
    let dir = scratch("fem_resume_soil_swing");
    let stopped = dir.join("stopped");
    let o = fem(case_file(), &stopped, &[], Some(3));
    assert_partial(&o, &stopped, "step 3 of");
    let mut bytes = std::fs::read(stopped.join("checkpoint.bin")).unwrap();
    let magic = b"critvel fem checkpoint\n".len();
    // The state after the header (version, fingerprint, checksum), the soil's displacements
    // first, after their count.
    let state = magic + 24;
    let count = u64::from_le_bytes(bytes[state..state + 8].try_into().unwrap()) as usize;
    // A vertical displacement of a node in the middle of the list (not a constrained one, which
    // the solver keeps at zero).
    let dof = 3 * (count / 6) + 2;
    let at = state + 8 + 8 * dof;
    bytes[at..at + 8].copy_from_slice(&5.0_f64.to_le_bytes());
    let sum = fnv1a(&bytes[state..]);
    bytes[magic + 16..magic + 24].copy_from_slice(&sum.to_le_bytes());
    std::fs::write(stopped.join("checkpoint.bin"), &bytes).unwrap();
    let o = fem(
        case_file(),
        &dir.join("out"),
        &["--resume", stopped.to_str().unwrap()],
        None,
    );
    let err = stderr(&o);
    assert_ne!(o.status.code(), Some(0), "{err}");
    assert!(!err.contains("panicked"), "{err}");
    assert!(
        err.contains("became unstable") && err.contains("a soil displacement reached"),
        "{err}"
    );
}
