//! The cross-check of the two moving-train methods on one track model (docs/validation.md,
//! "Cross-check with the semi-analytical method"): examples/ledsgard-crosscheck.toml run by
//! `critvel daf` (wavenumber-frequency solution, thin layers) and by `critvel fem` (explicit
//! 3D finite elements), the rail's largest downward deflection and the ground under the track
//! compared; with the equivalent-linear soil, the iterated moduli.
//!
//! The full case (48 m x 16 m half model, the power car's four axles, 2.3 s) runs in CI: its
//! fem run takes about 35 s on two cores. The equivalent-linear case and the one-track-model
//! DAF curve over six speeds take 8-20 minutes each and run with
//! `cargo test -p critvel-cli --test suite crosscheck:: -- --ignored`; CI runs that curve on a
//! reduced model of the same ground and track (below).

use crate::common;

use std::time::Instant;

use common::*;
use serde_json::Value;

/// The example as shipped.
fn example() -> String {
    std::fs::read_to_string(repo_root().join("examples/ledsgard-crosscheck.toml")).unwrap()
}

/// What both methods gave on one case.
struct Peaks {
    /// The rail's largest downward deflection by `critvel daf` and by `critvel fem` (m).
    daf: f64,
    fem: f64,
    /// Per point of [`GROUND`], top down: (name, the largest downward displacement by daf
    /// (its ground_histories.csv), by fem (its receiver), m).
    ground: Vec<(&'static str, f64, f64)>,
}

/// The columns `names` (found by the header) of every row of the CSV file at `path`, as text.
fn columns(path: &std::path::Path, names: &[&str]) -> Vec<Vec<String>> {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let at: Vec<usize> = names
        .iter()
        .map(|n| {
            header
                .iter()
                .position(|h| h == n)
                .unwrap_or_else(|| panic!("{}: no column {n}", path.display()))
        })
        .collect();
    lines
        .map(|l| {
            let f: Vec<&str> = l.split(',').collect();
            at.iter().map(|&c| f[c].to_string()).collect()
        })
        .collect()
}

/// Runs `case` by both methods into scratch folders named after `name`.
fn peaks(case: &str, name: &str) -> Peaks {
    let (daf_out, o) = run_case("daf", &scratch(&format!("{name}-daf")), case, true);
    assert_eq!(o.status.code(), Some(0), "daf: {}", stderr(&o));
    let daf: Value = serde_json::from_str(&stdout(&o)).unwrap();
    let start = Instant::now();
    let (_, o) = run_case("fem", &scratch(&format!("{name}-fem")), case, true);
    let wall = start.elapsed().as_secs_f64();
    assert_eq!(o.status.code(), Some(0), "fem: {}", stderr(&o));
    let fem: Value = serde_json::from_str(&stdout(&o)).unwrap();
    let receiver = |name: &str| {
        fem["receivers"]
            .as_array()
            .unwrap()
            .iter()
            .find(|r| r["name"] == name)
            .map(|r| number(r, "max_downward"))
            .unwrap_or_else(|| panic!("the fem receiver {name}"))
    };
    let rail = receiver("rail_24m");
    let d = number(&daf, "max_downward");
    eprintln!(
        "{name}: daf {:.4} mm, fem {:.4} mm ({:+.2} %), fem {wall:.0} s",
        d * 1e3,
        rail * 1e3,
        100.0 * (rail / d - 1.0)
    );
    let header = ["speed".to_string(), "time".to_string()]
        .into_iter()
        .chain(
            GROUND
                .iter()
                .flat_map(|p| ["x", "y", "z"].map(|c| format!("{p}_{c}"))),
        )
        .collect::<Vec<_>>()
        .join(",");
    let histories = csv_rows(&daf_out.join("ground_histories.csv"), &header);
    let ground = GROUND
        .iter()
        .enumerate()
        .map(|(i, &point)| {
            // speed, time, then x, y, z per point: z of point i is column 4 + 3 i.
            let down = histories
                .iter()
                .map(|row| row[4 + 3 * i])
                .fold(f64::NEG_INFINITY, f64::max);
            (point, down, receiver(point))
        })
        .collect();
    Peaks {
        daf: d,
        fem: rail,
        ground,
    }
}

/// The full example: docs/validation.md states 3.875 mm (daf) and 3.769 mm (fem), -2.7 %,
/// "with one track model the two methods agree within 3 %". 3 % is what remains of the two
/// models' differences that cannot be removed from this case: the 3D mesh (halving every
/// element softened an earlier version of it by 3 %), the model's finite width (the Lysmer
/// sides carry no static load: a free side 16 m out softens a static strip by 1.2 %) and the
/// sleepers' discreteness (0.3 m footprints every 0.6 m against a continuous mass).
#[test]
fn full_crosscheck_agrees_within_three_per_cent() {
    let Peaks {
        daf, fem, ground, ..
    } = peaks(&example(), "crosscheck-full");
    assert!(
        close(daf, 3.875e-3, 1e-3),
        "daf {daf} m, documented 3.875 mm"
    );
    assert!((fem / daf - 1.0).abs() < 0.03, "fem {fem} m vs daf {daf} m");
    // The ground under the track, documented -1.1 %, +0.8 %, +2.1 % (top down).
    for (name, d, f) in ground {
        let diff = f / d - 1.0;
        eprintln!("{name}: daf {d} m, fem {f} m ({:+.2} %)", 100.0 * diff);
        assert!(diff.abs() < 0.03, "{name}: fem {f} m vs daf {d} m");
    }
}

/// The equivalent-linear soil in both methods on the full case
/// (examples/ledsgard-crosscheck-eql.toml, 19 and 51 m/s, 51 m/s from 19 m/s's moduli):
/// docs/validation.md states the converged G/G_max of the embankment, crust, organic and marine
/// clay within 2.5 % at 19 m/s and 4.2 % at 51 m/s, the rail within 0.7 %. Bounds: 5 % on the
/// factors (the iteration's own tolerance, with which each method stops short of its fixed
/// point) and 3 % on the rail (the linear cross-check's bound).
#[test]
#[ignore = "the 3D iteration takes 8-15 minutes: cargo test --test suite crosscheck:: -- --ignored"]
fn equivalent_linear_soil_agrees_between_the_methods() {
    let case =
        std::fs::read_to_string(repo_root().join("examples/ledsgard-crosscheck-eql.toml")).unwrap();
    let (_, o) = run_case("daf", &scratch("crosscheck-eql-daf"), &case, true);
    assert_eq!(o.status.code(), Some(0), "daf: {}", stderr(&o));
    let daf: Value = serde_json::from_str(&stdout(&o)).unwrap();
    let (fem_out, o) = run_case("fem", &scratch("crosscheck-eql-fem"), &case, true);
    assert_eq!(o.status.code(), Some(0), "fem: {}", stderr(&o));
    let fem: Value = serde_json::from_str(&stdout(&o)).unwrap();
    let layers = ["embankment", "crust", "organic clay", "marine clay"];
    for (i, speed) in [19.0, 51.0].into_iter().enumerate() {
        let row = &daf["daf"][i];
        assert_eq!(number(row, "speed"), speed);
        // daf's factors per soil layer, top first: ballast, the four layers, the stiff base.
        let g = &row["equivalent_linear"]["g_ratio"];
        // fem's: the states of its last run, per layer.
        let rows = columns(
            &fem_out.join(format!("speed-{speed}/equivalent_linear.csv")),
            &["iteration", "layer", "g_ratio"],
        );
        let last = rows
            .iter()
            .map(|r| r[0].parse::<usize>().unwrap())
            .max()
            .unwrap()
            .to_string();
        for (j, layer) in layers.iter().enumerate() {
            let d = g[j + 1].as_f64().unwrap();
            let f: f64 = rows
                .iter()
                .find(|r| r[0] == last && r[1] == *layer)
                .map(|r| r[2].parse().unwrap())
                .unwrap_or_else(|| panic!("{layer} at {speed} m/s"));
            eprintln!("{speed} m/s, {layer}: G/G_max daf {d:.3}, fem {f:.3}");
            assert!(
                (f / d - 1.0).abs() < 0.05,
                "{speed} m/s, {layer}: fem {f} vs daf {d}"
            );
        }
        let (d, f) = (
            number(row, "max_downward"),
            number(&fem["speeds"][i], "max_downward"),
        );
        eprintln!("{speed} m/s: rail daf {d:.4e} m, fem {f:.4e} m");
        assert!(
            (f / d - 1.0).abs() < 0.03,
            "{speed} m/s: fem {f} vs daf {d}"
        );
    }
}

/// The same ground, track, speed and methods on a model small enough for CI: one axle (the
/// power car's first, 188.5 kN) instead of four, 24 m instead of 48 m long, 8 m instead of
/// 16 m wide, 0.6 m elements along the track instead of 0.3 m, 0.8 s (the axle passes the
/// receiver at mid-length at 0.63 s); `critvel daf` gets the same single axle.
fn reduced_linear() -> String {
    let case = example();
    let start = case.find("axles = [").unwrap();
    let end = start + case[start..].find("}]\n").unwrap() + 3;
    let case = format!(
        "{}axles = [{{ position = 0.0, load = 188.5e3 }}]\n{}",
        &case[..start],
        &case[end..]
    );
    let case = edit(&case, "length = 48.0", "length = 24.0");
    let case = edit(&case, "width = 16.0", "width = 8.0");
    let case = edit(&case, "x_element = 0.3", "x_element = 0.6");
    let case = edit(&case, "duration = 2.3 ", "duration = 0.8 ");
    assert_eq!(
        case.matches("x = 24.0").count(),
        5,
        "the five fem receivers"
    );
    case.replace("x = 24.0", "x = 12.0")
}

/// The example's ground receivers under the track's centre in both methods, top down: the
/// crust's top (0.9 m below the ballast's top), the organic clay (3.4 m), the marine clay (6 m).
const GROUND: [&str; 3] = ["crust_top", "organic_clay", "marine_clay"];

/// The speeds of the one-track-model curves compared below.
const CURVE_SPEEDS: &str = "[19.0, 40.0, 50.0, 56.0, 62.0, 70.0]";

/// The rail's largest downward deflection (m) per speed of a `peaks.csv` (either method's).
fn curve(path: &std::path::Path) -> Vec<(f64, f64)> {
    columns(path, &["speed", "max_downward"])
        .into_iter()
        .map(|r| (r[0].parse().unwrap(), r[1].parse().unwrap()))
        .collect()
}

/// `case` with both methods run at [`CURVE_SPEEDS`] (fem's passages as long as the train
/// takes to leave), and each method's DAF curve: (speed, daf, fem) per speed (m).
fn curves(case: &str, name: &str) -> Vec<(f64, f64, f64)> {
    let case = edit(case, "speeds = [19.0]", &format!("speeds = {CURVE_SPEEDS}"));
    let fem_speed = case.find("\n[fem]\nspeed = 19.0\n").expect("[fem] speed") + 7;
    let case = format!(
        "{}speeds = {CURVE_SPEEDS}\n{}",
        &case[..fem_speed],
        &case[fem_speed + "speed = 19.0\n".len()..]
    );
    let start = case.find("duration = ").unwrap();
    let end = start + case[start..].find('\n').unwrap() + 1;
    let case = format!("{}{}", &case[..start], &case[end..]);
    let (daf_out, o) = run_case("daf", &scratch(&format!("{name}-daf")), &case, true);
    assert_eq!(o.status.code(), Some(0), "daf: {}", stderr(&o));
    let (fem_out, o) = run_case("fem", &scratch(&format!("{name}-fem")), &case, true);
    assert_eq!(o.status.code(), Some(0), "fem: {}", stderr(&o));
    let (d, f) = (
        curve(&daf_out.join("peaks.csv")),
        curve(&fem_out.join("peaks.csv")),
    );
    assert_eq!(d.len(), f.len());
    d.iter()
        .zip(&f)
        .map(|(&(v, d), &(w, f))| {
            assert_eq!(v, w);
            eprintln!(
                "{name} {v} m/s: daf {:.4} mm, fem {:.4} mm ({:+.1} %)",
                d * 1e3,
                f * 1e3,
                100.0 * (f / d - 1.0)
            );
            (v, d, f)
        })
        .collect()
}

/// Both methods within 20 % at every speed of a curve, and their peaks at most `steps` speeds
/// of the grid apart (issue 28's measure of the one-track-model agreement: 0, the same speed).
fn assert_curves_agree(c: &[(f64, f64, f64)], steps: usize) {
    for &(v, d, f) in c {
        assert!((f / d - 1.0).abs() < 0.2, "{v} m/s: fem {f} vs daf {d}");
    }
    let at = |k: usize| {
        c.iter()
            .enumerate()
            .max_by(|a, b| [a.1 .1, a.1 .2][k].total_cmp(&[b.1 .1, b.1 .2][k]))
            .unwrap()
            .0
    };
    assert!(at(0).abs_diff(at(1)) <= steps, "peaks: {c:?}");
}

/// The one-track-model agreement over a DAF curve on the reduced model of CI. Measured
/// (2026-12-25): fem against daf +11.8, +18.6, +7.3, -15.4, -12.9, -4.6 % at 19, 40, 50, 56,
/// 62 and 70 m/s, daf peaking at 56 m/s, fem at 50 m/s: on 24 m of model the load runs 12 m
/// before the receiver, too little for the response near the critical speed to build up, so
/// the peaks may lie one speed of the grid apart here. On the full model (24 m of run-up)
/// issue 28 measured both curves peaking at 62 m/s over eight speeds: the --ignored test
/// below asks for the same peak speed.
#[test]
fn reduced_one_track_curve_agrees_and_peaks_within_one_speed() {
    assert_curves_agree(&curves(&reduced_linear(), "crosscheck-curve-reduced"), 1);
}

/// The same on the full example (48 m x 16 m, the power car): the same peak speed.
#[test]
#[ignore = "six 3D passages take 10-20 minutes: cargo test --test suite crosscheck:: -- --ignored"]
fn full_one_track_curve_agrees_and_peaks_at_the_same_speed() {
    assert_curves_agree(&curves(&example(), "crosscheck-curve-full"), 0);
}
