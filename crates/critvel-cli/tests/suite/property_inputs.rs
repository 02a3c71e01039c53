//! Property tests on hostile input: shipped examples with one numeric key mutated (deleted,
//! retyped, set to 0, -1, 1e-300, 5e-324, 1e300, NaN, infinity, 2^63-1, the bounds of its
//! range, or a log-uniform value inside it), each run by the binary under a cost budget. For
//! every case: no panic and no signal, an exit code of the documented set, a bounded wall
//! time, no non-finite number in any output, and a refusal that names a key.
//!
//! The cases are drawn from a seeded generator (splitmix64), so a failure names its seed and
//! case and reruns exactly. CI runs a bounded sample of the cheap examples; the `--ignored`
//! test runs every example until its time is up (`CRITVEL_PROPERTY_MINUTES`, default 60).

use crate::common;

use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use common::{repo_root, scratch};

/// The exit codes of docs/case-files.md.
const EXIT_CODES: [i32; 4] = [0, 1, 3, 4];

/// splitmix64: a small, well-mixed generator with a reproducible stream.
struct Random(u64);

impl Random {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }

    fn below(&mut self, n: usize) -> usize {
        (self.next() % n as u64) as usize
    }

    fn unit(&mut self) -> f64 {
        (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// A step of the path to a value.
#[derive(Debug, Clone)]
enum Step {
    Key(String),
    Index(usize),
}

/// Every numeric leaf of `value`, by its path.
fn numeric_leaves(value: &toml::Value, path: &mut Vec<Step>, out: &mut Vec<Vec<Step>>) {
    match value {
        toml::Value::Table(t) => {
            for (k, v) in t {
                path.push(Step::Key(k.clone()));
                numeric_leaves(v, path, out);
                path.pop();
            }
        }
        toml::Value::Array(a) => {
            for (i, v) in a.iter().enumerate() {
                path.push(Step::Index(i));
                numeric_leaves(v, path, out);
                path.pop();
            }
        }
        toml::Value::Integer(_) | toml::Value::Float(_) => out.push(path.clone()),
        _ => {}
    }
}

/// The key as docs/input-ranges.md writes it (`soil.layers[].density`).
fn pattern(path: &[Step]) -> String {
    let mut s = String::new();
    for step in path {
        match step {
            Step::Key(k) => {
                if !s.is_empty() {
                    s.push('.');
                }
                s.push_str(k);
            }
            Step::Index(_) => s.push_str("[]"),
        }
    }
    match s.strip_prefix("tracks[]") {
        Some(rest) => format!("track{rest}"),
        None => s,
    }
}

/// The (min, max) of each key of docs/input-ranges.md.
fn ranges() -> Vec<(String, f64, f64)> {
    let text = std::fs::read_to_string(repo_root().join("docs/input-ranges.md")).unwrap();
    text.lines()
        .filter_map(|line| {
            let cells: Vec<&str> = line.split('|').map(str::trim).collect();
            let key = cells.get(1)?.strip_prefix('`')?.strip_suffix('`')?;
            let min = cells.get(3)?.parse().ok()?;
            let max = cells.get(4)?.parse().ok()?;
            Some((key.to_string(), min, max))
        })
        .collect()
}

/// What a mutation does to a numeric value.
#[derive(Debug, Clone)]
enum Mutation {
    Delete,
    Text,
    Set(toml::Value),
}

/// A mutation of the value at a path whose range is `range`.
fn mutation(random: &mut Random, range: Option<(f64, f64)>, integer: bool) -> Mutation {
    let extremes = [0.0, -1.0, 1e-300, 5e-324, 1e300, f64::NAN, f64::INFINITY];
    let number = |v: f64| {
        if integer && v.is_finite() && v.abs() < 9e18 && v == v.trunc() {
            toml::Value::Integer(v as i64)
        } else {
            toml::Value::Float(v)
        }
    };
    match random.below(12) {
        0 => Mutation::Delete,
        1 => Mutation::Text,
        2 => Mutation::Set(toml::Value::Integer(i64::MAX)),
        3..=5 => Mutation::Set(number(extremes[random.below(extremes.len())])),
        _ => match range {
            Some((min, max)) => {
                let v = match random.below(3) {
                    0 => min,
                    1 => max,
                    _ if min > 0.0 => (min.ln() + random.unit() * (max / min).ln()).exp(),
                    _ => min + random.unit() * (max - min),
                };
                Mutation::Set(number(if integer { v.round() } else { v }))
            }
            None => Mutation::Set(number(extremes[random.below(extremes.len())])),
        },
    }
}

/// Applies `mutation` at `path` in `root`.
fn apply(root: &mut toml::Value, path: &[Step], mutation: &Mutation) {
    let (last, parents) = path.split_last().expect("a leaf has a path");
    let mut node = root;
    for step in parents {
        node = match step {
            Step::Key(k) => node.get_mut(k.as_str()).unwrap(),
            Step::Index(i) => node.get_mut(*i).unwrap(),
        };
    }
    let value = match mutation {
        Mutation::Delete => None,
        Mutation::Text => Some(toml::Value::String("x".into())),
        Mutation::Set(v) => Some(v.clone()),
    };
    match (last, value) {
        (Step::Key(k), None) => {
            node.as_table_mut().unwrap().remove(k.as_str());
        }
        (Step::Key(k), Some(v)) => {
            node.as_table_mut().unwrap().insert(k.clone(), v);
        }
        (Step::Index(i), None) => {
            node.as_array_mut().unwrap().remove(*i);
        }
        (Step::Index(i), Some(v)) => node.as_array_mut().unwrap()[*i] = v,
    }
}

/// The subcommand an example is run with.
fn command_of(case: &toml::Value) -> &'static str {
    ["fem", "daf", "study", "screen"]
        .into_iter()
        .find(|k| case.get(k).is_some())
        .unwrap_or("speed")
}

/// One mutated case, run and checked; the failure message, if any.
fn check_case(
    example: &str,
    seed: u64,
    dir: &Path,
    budget_minutes: f64,
    ranges: &[(String, f64, f64)],
) -> Option<String> {
    let mut random = Random(seed);
    let text = std::fs::read_to_string(repo_root().join("examples").join(example)).unwrap();
    let mut case: toml::Value = toml::from_str(&text).unwrap();
    let mut leaves = Vec::new();
    numeric_leaves(&case, &mut Vec::new(), &mut leaves);
    let path = &leaves[random.below(leaves.len())];
    let key = pattern(path);
    let range = ranges
        .iter()
        .find(|(k, _, _)| *k == key)
        .map(|&(_, a, b)| (a, b));
    // An integer leaf (a count, a seed) takes integers inside its range.
    let mut node = &case;
    for step in path {
        node = match step {
            Step::Key(k) => &node[k.as_str()],
            Step::Index(i) => &node[*i],
        };
    }
    let integer = node.is_integer();
    let m = mutation(&mut random, range, integer);
    apply(&mut case, path, &m);
    let command = command_of(&case);
    let what = format!("{example}: {key} -> {m:?} (seed {seed})");
    let case_path = dir.join("case.toml");
    std::fs::write(&case_path, toml::to_string(&case).unwrap()).unwrap();
    let out = dir.join("out");
    let _ = std::fs::remove_dir_all(&out);
    let start = Instant::now();
    let bound = Duration::from_secs_f64(60.0 + 5.0 * 60.0 * budget_minutes);
    let mut child = Command::new(env!("CARGO_BIN_EXE_critvel"))
        .args([
            command,
            case_path.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ])
        .args(["--max-minutes", &budget_minutes.to_string()])
        .current_dir(dir)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // Read stderr while the run goes on: a run that writes more than the pipe holds would
    // otherwise wait on the pipe for ever.
    let mut pipe = child.stderr.take().unwrap();
    let reader = std::thread::spawn(move || {
        let mut text = String::new();
        let _ = std::io::Read::read_to_string(&mut pipe, &mut text);
        text
    });
    let status = loop {
        if let Some(status) = child.try_wait().unwrap() {
            break status;
        }
        if start.elapsed() > bound {
            let _ = child.kill();
            let _ = child.wait();
            let err = reader.join().unwrap_or_default();
            return Some(format!(
                "{what}: still running after {bound:?}; stderr: {err}"
            ));
        }
        std::thread::sleep(Duration::from_millis(20));
    };
    let err = reader.join().unwrap();
    let Some(code) = status.code() else {
        return Some(format!("{what}: killed by a signal: {err}"));
    };
    if err.contains("panicked") || !EXIT_CODES.contains(&code) {
        return Some(format!("{what}: exit code {code}: {err}"));
    }
    if code == 1 {
        // A key path (`soil.layers[2]`, `fem.mesh.width`), a `key = value`, or the budget.
        let tables = [
            "soil",
            "track",
            "tracks",
            "frequencies",
            "train",
            "study",
            "screen",
            "daf",
            "foundation",
            "fem",
            "modulus_curves",
        ];
        let names_a_key = err.contains(" = ")
            || err.contains("--max-minutes")
            || err.contains("missing field")
            || tables
                .iter()
                .any(|t| err.contains(&format!("{t}.")) || err.contains(&format!("{t}[")));
        if !names_a_key {
            return Some(format!("{what}: a refusal that names no key: {err}"));
        }
    }
    if code == 0 || code == 3 {
        for file in std::fs::read_dir(&out).into_iter().flatten().flatten() {
            let path = file.path();
            if path.extension().is_some_and(|e| e == "csv" || e == "json") {
                let body = std::fs::read_to_string(&path).unwrap();
                let bad = body
                    .split([',', '\n', ':', '[', ']'])
                    .map(str::trim)
                    // (A JSON null is an absent optional value: summary.json's NaN would be
                    // a null too, but the output layer refuses it before serde sees it.)
                    .any(|cell| ["NaN", "nan", "inf", "-inf", "Infinity"].contains(&cell));
                if bad {
                    return Some(format!("{what}: a non-finite number in {}", path.display()));
                }
            }
        }
    }
    None
}

/// Runs cases drawn from `examples` until `cases` are done or `time` is up; returns the count.
fn run_property_suite(examples: &[&str], cases: usize, time: Duration, budget: f64) -> usize {
    let dir = scratch("property-inputs");
    std::fs::copy(
        repo_root().join("examples/line-sites.csv"),
        dir.join("line-sites.csv"),
    )
    .unwrap();
    let ranges = ranges();
    let start = Instant::now();
    let mut failures = Vec::new();
    let mut done = 0;
    let base: u64 = std::env::var("CRITVEL_PROPERTY_SEED")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(20261217);
    while done < cases && start.elapsed() < time {
        let seed = base.wrapping_add(done as u64);
        let example = examples[Random(seed ^ 0xabcdef).below(examples.len())];
        if let Some(failure) = check_case(example, seed, &dir, budget, &ranges) {
            failures.push(failure);
        }
        done += 1;
    }
    assert!(
        failures.is_empty(),
        "{} of {done} cases failed:\n{}",
        failures.len(),
        failures.join("\n")
    );
    done
}

/// The cheap examples, a bounded sample, each run under a budget of 6 s of estimated work.
#[test]
fn mutated_cheap_examples_fail_cleanly() {
    let examples = [
        "profile3-ballasted.toml",
        "profile3-slab.toml",
        "four-layer-ballasted.toml",
        "ledsgard-ballasted.toml",
        "winkler-beam.toml",
        "screen-line.toml",
        "study-site.toml",
    ];
    let done = run_property_suite(&examples, 150, Duration::from_secs(60), 0.1);
    assert!(done >= 40, "only {done} cases in a minute");
}

/// Every example, until `CRITVEL_PROPERTY_MINUTES` (default 60) are up.
#[test]
#[ignore = "an hour of mutated runs: cargo test --test suite property_inputs:: -- --ignored"]
fn mutated_examples_fail_cleanly_for_an_hour() {
    let minutes: f64 = std::env::var("CRITVEL_PROPERTY_MINUTES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(60.0);
    let examples: Vec<String> = std::fs::read_dir(repo_root().join("examples"))
        .unwrap()
        .flatten()
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".toml"))
        .collect();
    let examples: Vec<&str> = examples.iter().map(String::as_str).collect();
    let done = run_property_suite(
        &examples,
        usize::MAX,
        Duration::from_secs_f64(60.0 * minutes),
        0.5,
    );
    eprintln!("{done} mutated cases, none failed");
}
