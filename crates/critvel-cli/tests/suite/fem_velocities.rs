//! `critvel fem` with `[fem.output] velocities` and `spectra` (thesis §6.7.1, fig. 6.14-6.16) on
//! the small case of tests/suite/fem.rs (common/fem_small.toml): the velocity columns of
//! receivers.csv are the time derivative of the displacement columns, spectra.csv is the
//! amplitude spectrum of both (docs/fem.md, "Spectra"), a run stopped and resumed writes them
//! byte for byte as an uninterrupted one, and bad values of the new keys are refused naming
//! the key.

use crate::common;

use std::path::Path;
use std::process::Command;

use common::*;
use serde_json::Value;

const SMALL: &str = include_str!("../common/fem_small.toml");

/// The small case sampled at every soil step until the bogie has left the model (0.45 s: it
/// leaves at 0.37 s), with velocities and spectra to 200 Hz.
fn case() -> String {
    let case = edit(SMALL, "record_every = 4", "record_every = 1");
    let case = edit(&case, "duration = 0.15", "duration = 0.45");
    edit(
        &case,
        "[fem.output]\n",
        "[fem.output]\nvelocities = true\nspectra = true\nspectra_max_frequency = 200.0\n",
    )
}

#[test]
fn velocity_columns_are_the_time_derivative_of_the_displacement_columns() {
    let (out, o) = run_case("fem", &scratch("fem-velocities"), &case(), true);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let v: Value = serde_json::from_str(&stdout(&o)).unwrap();
    let dt = number(&v, "time_step");
    let rows = csv_rows(
        &out.join("receivers.csv"),
        "time_s,rail_m,sleeper_m,ground_5m_m,rail_m_s,sleeper_m_s,ground_5m_m_s",
    );
    assert_eq!(rows.len() as u64, number(&v, "steps") as u64 + 1);
    assert_eq!(rows[0], vec![0.0; 7], "the model starts at rest");
    // The velocity of a sample is the rate of the receiver's displacement over the soil step
    // before it (docs/fem.md, "Velocities"): sampled at every step, the backward difference
    // of the displacement column. Exact, but for the CSV's 7 significant digits (a value x is
    // known to 5e-7 |x|); a velocity a step early or late, of another receiver, or scaled,
    // misses by the change of the velocity over a step (1e-3 to 1e-1 of the peak here).
    let rounding = |x: f64| 5e-7 * x.abs();
    for (receiver, name) in ["rail", "sleeper", "ground_5m"].iter().enumerate() {
        let (u, w) = (receiver + 1, receiver + 4);
        let peak = rows.iter().map(|r| r[w].abs()).fold(0.0, f64::max);
        assert!(peak > 0.0, "{name}: no velocity");
        for i in 1..rows.len() {
            let (now, before) = (&rows[i], &rows[i - 1]);
            let difference = (now[u] - before[u]) / dt;
            let allowed =
                1.01 * ((rounding(now[u]) + rounding(before[u])) / dt + rounding(now[w])) + 1e-15;
            assert!(
                (difference - now[w]).abs() <= allowed,
                "{name} at row {i} (t = {}): difference {difference:e} against the velocity {:e}, allowed {allowed:e}",
                now[0],
                now[w]
            );
        }
    }
    // The summary's velocity peaks are those of the columns.
    let receivers = v["receivers"].as_array().unwrap();
    for (i, r) in receivers.iter().enumerate() {
        let column = rows.iter().map(|row| row[i + 4]);
        let down = column.clone().fold(0.0, f64::max);
        let up = column.map(|x| -x).fold(0.0, f64::max);
        assert!(close(number(r, "max_downward_velocity"), down, 1e-5), "{r}");
        assert!(close(number(r, "max_upward_velocity"), up, 1e-5), "{r}");
    }

    // spectra.csv: 0 Hz to 200 Hz in steps of 1 / (N dt), the amplitudes of both kinds.
    let s = &v["spectra"];
    let samples = rows.len() as f64;
    assert_eq!(number(s, "samples"), samples);
    let df = number(s, "frequency_step");
    assert!(close(df, 1.0 / (samples * dt), 1e-12), "{s}");
    let spectra = csv_rows(
        &out.join("spectra.csv"),
        "frequency_hz,rail_m,sleeper_m,ground_5m_m,rail_m_s,sleeper_m_s,ground_5m_m_s",
    );
    assert_eq!(spectra.len(), (200.0 / df).floor() as usize + 1);
    for (k, row) in spectra.iter().enumerate() {
        assert!((row[0] - k as f64 * df).abs() < 1e-6, "row {k}: {}", row[0]);
    }
    // The mean bin is the mean of the history (A_0 = |mean|): the rail's.
    let mean = rows.iter().map(|r| r[1]).sum::<f64>() / samples;
    assert!(
        close(spectra[0][1], mean.abs(), 1e-5),
        "{} against {mean}",
        spectra[0][1]
    );
    // The velocity's spectrum is the difference operator's: for v_n = (u_n - u_{n-1}) / dt
    // (u_{-1} = u_0 = 0) the transform is V_k = (X_k (1 - exp(-i 2 pi k / N)) + u_{N-1}) / dt,
    // so |A_v - 2 sin(pi f dt) / dt A_u| <= 2 |u_{N-1}| / (N dt) for 0 < f < the Nyquist
    // frequency: the end of the record is the only difference, besides rounding. The bogie
    // has left, and the bound is 1.2 % (rail) to 4 % (ground) of the largest velocity
    // amplitude: a velocity scaled by 5 % or a frequency axis off by a bin fails it.
    for receiver in 0..3 {
        let end = rows.last().unwrap()[receiver + 1].abs();
        for row in &spectra[1..] {
            let (f, a_u, a_v) = (row[0], row[receiver + 1], row[receiver + 4]);
            let gain = 2.0 * (std::f64::consts::PI * f * dt).sin() / dt;
            let allowed = 2.0 * end / (samples * dt) * 1.001 + 1e-6 * (a_v + gain * a_u);
            assert!(
                (a_v - gain * a_u).abs() <= allowed,
                "receiver {receiver} at {f} Hz: {a_v:e} against {:e}, allowed {allowed:e}",
                gain * a_u
            );
        }
    }
    // The summary's peaks are the largest rows above 0 Hz.
    for (i, r) in s["receivers"].as_array().unwrap().iter().enumerate() {
        for (column, key) in [(i + 1, "displacement_peak"), (i + 4, "velocity_peak")] {
            let top = spectra[1..]
                .iter()
                .max_by(|a, b| a[column].total_cmp(&b[column]))
                .unwrap();
            assert!(close(number(r, key), top[column], 1e-5), "{r}");
            let f = number(r, &format!("{key}_frequency"));
            assert!((f - top[0]).abs() < 1e-6, "{r}");
        }
    }
    for file in ["spectra.png", "spectra.svg"] {
        assert!(
            std::fs::metadata(out.join(file)).unwrap().len() > 0,
            "{file}"
        );
    }
}

#[test]
fn without_the_keys_no_velocity_column_and_no_spectra() {
    let (out, o) = run_case("fem", &scratch("fem-no-velocities"), SMALL, true);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let header = std::fs::read_to_string(out.join("receivers.csv")).unwrap();
    assert!(header.starts_with("time_s,rail_m,sleeper_m,ground_5m_m\n"));
    for file in ["spectra.csv", "spectra.png", "spectra.svg"] {
        assert!(!out.join(file).exists(), "{file} written unasked");
    }
    let v: Value = serde_json::from_str(&stdout(&o)).unwrap();
    assert!(v.get("spectra").is_none(), "{v}");
    assert!(v["receivers"][0].get("max_downward_velocity").is_none());
}

fn fem(case: &Path, out: &Path, extra: &[&str], stop_after: Option<u64>) -> std::process::Output {
    let mut c = Command::new(env!("CARGO_BIN_EXE_critvel"));
    c.args([
        "fem",
        case.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    c.args(extra);
    if let Some(step) = stop_after {
        c.env("CRITVEL_STOP_AFTER_STEP", step.to_string());
    }
    c.output().unwrap()
}

#[test]
fn a_resumed_run_writes_the_velocities_and_spectra_of_an_uninterrupted_one() {
    let dir = scratch("fem-velocities-resume");
    let path = dir.join("case.toml");
    std::fs::write(&path, case()).unwrap();
    let (whole, part) = (dir.join("whole"), dir.join("part"));
    let o = fem(&path, &whole, &[], None);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    // Stopped at a step that is no multiple of the surface sampling (50).
    let o = fem(&path, &part, &[], Some(333));
    assert_eq!(o.status.code(), Some(130), "{}", stderr(&o));
    let o = fem(&path, &part, &["--resume", part.to_str().unwrap()], None);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    for file in ["receivers.csv", "spectra.csv", "spectra.svg"] {
        let read = |d: &Path| std::fs::read(d.join(file)).unwrap();
        assert!(read(&whole) == read(&part), "{file} differs after --resume");
    }
}

#[test]
fn bad_values_of_the_new_keys_name_the_key() {
    let bad = |from: &str, to: &str, needles: &[&str]| {
        let case = edit(SMALL, from, to);
        let dir = scratch(&format!("fem-velocities-bad-{:x}", fxhash(&case)));
        let (out, o) = run_case("fem", &dir, &case, false);
        assert_input_error(&o, needles);
        assert!(!out.join("summary.json").exists());
    };
    let output = "[fem.output]\n";
    bad(
        output,
        "[fem.output]\nspectra = true\nspectra_max_frequency = 0.0\n",
        &["fem.output.spectra_max_frequency = 0", "outside the range"],
    );
    bad(
        output,
        "[fem.output]\nspectra = true\nspectra_max_frequency = nan\n",
        &["fem.output.spectra_max_frequency = NaN"],
    );
    bad(
        output,
        "[fem.output]\nspectra_max_frequency = 20.0\n",
        &[
            "fem.output.spectra_max_frequency = 20",
            "fem.output.spectra is not true",
        ],
    );
    bad(output, "[fem.output]\nvelocities = 1\n", &["velocities"]);
    bad(output, "[fem.output]\nspectra = \"yes\"\n", &["spectra"]);
    bad(output, "[fem.output]\nspectrum = true\n", &["spectrum"]);
}
