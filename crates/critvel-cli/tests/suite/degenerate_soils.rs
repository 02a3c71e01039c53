//! Degenerate soils through `critvel daf` (issue 29): a soil that is only a half-space, the
//! same half-space written as layers of its own material, and points that must not change each
//! other. The core's own checks (Boussinesq at 10 m, a point alone against beside others) are
//! in crates/critvel-core/tests/suite/ground_field.rs; these run the whole command, receivers and
//! field included.

use crate::common;

use common::*;

const MATERIAL: &str =
    "youngs_modulus = 75e6\npoisson_ratio = 0.40\ndensity = 2000.0\ndamping = 0.05\n";

/// A case on `soil` (the `[[soil.layers]]` text) with one 100 kN axle on the thesis' Table 4.1
/// ballasted track at `speeds`, and `extra` appended (receivers, a field).
fn case(soil: &str, speeds: &str, extra: &str) -> String {
    format!(
        "title = \"degenerate soil\"\n{soil}\n[track]\nkind = \"ballasted\"\nrail_bending_stiffness = 12.9e6\nrail_mass = 120.0\nrailpad_stiffness = 500e6\nrailpad_damping = 0.25e6\nsleeper_mass = 490.0\nballast_height = 0.35\nballast_youngs_modulus = 130e6\nballast_density = 1700.0\nhalf_width = 1.25\nballast_alpha = 0.5\n\n[train]\naxles = [{{ position = 0.0, load = 100e3 }}]\n\n[daf]\nspeeds = {speeds}\n{extra}"
    )
}

/// The half-space alone.
fn half_space() -> String {
    format!("[[soil.layers]]\nname = \"half-space\"\n{MATERIAL}")
}

/// The same half-space under a 2 m and a 3 m layer of its own material.
fn split() -> String {
    format!(
        "[[soil.layers]]\nthickness = 2.0\n{MATERIAL}\n[[soil.layers]]\nthickness = 3.0\n{MATERIAL}\n[[soil.layers]]\nname = \"half-space\"\n{MATERIAL}"
    )
}

fn receivers(points: &[(&str, f64, f64)]) -> String {
    points
        .iter()
        .map(|(n, y, z)| format!("\n[[daf.receivers]]\nname = \"{n}\"\ny = {y:?}\nz = {z:?}\n"))
        .collect()
}

/// Runs `critvel daf` on `text` in a scratch folder named after it; the output folder.
fn run(text: &str) -> std::path::PathBuf {
    let (out, o) = run_case(
        "daf",
        &scratch(&format!("degenerate-{:x}", fxhash(text))),
        text,
        false,
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    out
}

/// The columns of a CSV file by name.
fn columns(path: &std::path::Path) -> std::collections::BTreeMap<String, Vec<f64>> {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let header: Vec<String> = lines.next().unwrap().split(',').map(String::from).collect();
    let mut cols: Vec<Vec<f64>> = vec![Vec::new(); header.len()];
    for l in lines {
        for (c, v) in cols.iter_mut().zip(l.split(',')) {
            c.push(v.parse().unwrap_or(f64::NAN));
        }
    }
    header.into_iter().zip(cols).collect()
}

fn peak(v: &[f64]) -> f64 {
    v.iter().fold(0.0_f64, |a, x| a.max(x.abs()))
}

/// The largest difference of two columns relative to `scale`.
fn difference(a: &[f64], b: &[f64], scale: f64) -> f64 {
    assert_eq!(a.len(), b.len());
    a.iter()
        .zip(b)
        .fold(0.0_f64, |m, (x, y)| m.max((x - y).abs()))
        / scale
}

#[test]
fn a_half_space_alone_gives_surface_receivers_and_fields_equal_to_its_split_self() {
    // Before issue 29 the receivers at z = 0 and the surface field were exactly zero on a soil
    // that is only a half-space. Alone against split into layers of its own material: the
    // rail, every receiver and the surface field within 0.5 % of their peaks.
    let extra = format!(
        "{}\n[daf.field]\nspeed = 40.0\nplane = \"surface\"\nextent = 10.0\ncount = 3\n",
        receivers(&[("c", 0.0, 0.0), ("s3", 3.0, 0.0), ("far", 12.0, 0.0)])
    );
    let alone = run(&case(&half_space(), "[20.0, 40.0]", &extra));
    let layered = run(&case(&split(), "[20.0, 40.0]", &extra));
    let (ga, gb) = (
        columns(&alone.join("ground_histories.csv")),
        columns(&layered.join("ground_histories.csv")),
    );
    for name in ["c", "s3", "far"] {
        let key = format!("{name}_z");
        let scale = peak(&ga[&key]);
        assert!(scale > 1e-7, "{key} is {scale} m on the half-space alone");
        for c in ["x", "y", "z"] {
            let key = format!("{name}_{c}");
            let d = difference(&ga[&key], &gb[&key], scale);
            assert!(d < 5e-3, "{key}: {d:.2e}");
        }
    }
    let (fa, fb) = (
        columns(&alone.join("field.csv")),
        columns(&layered.join("field.csv")),
    );
    let scale = peak(&fa["u_z_m"]);
    assert!(scale > 1e-7, "the surface field is {scale} m");
    for c in ["u_x_m", "u_y_m", "u_z_m"] {
        let d = difference(&fa[c], &fb[c], scale);
        assert!(d < 5e-3, "field {c}: {d:.2e}");
    }
    let (ha, hb) = (
        columns(&alone.join("histories.csv")),
        columns(&layered.join("histories.csv")),
    );
    for (key, a) in &ha {
        if key.contains("displacement") || key.contains("_m") {
            let d = difference(a, &hb[key], peak(a).max(1e-12));
            assert!(d < 5e-3, "histories.csv {key}: {d:.2e}");
        }
    }
}

#[test]
fn a_surface_receiver_reads_the_same_beside_a_shallow_or_a_deep_one() {
    // The numbers: on the half-space alone the receiver at (0, 0) read 0 alone, 0.875
    // mm beside a receiver 1 cm deep and 0.993 mm beside one 2 m deep. Now one number to the
    // histories' tolerance (1e-3 of the peak).
    let soil = half_space();
    let alone = columns(
        &run(&case(&soil, "[40.0]", &receivers(&[("c", 0.0, 0.0)]))).join("ground_histories.csv"),
    );
    for other in [0.01, 2.0] {
        let beside = columns(
            &run(&case(
                &soil,
                "[40.0]",
                &receivers(&[("c", 0.0, 0.0), ("d", 0.0, other)]),
            ))
            .join("ground_histories.csv"),
        );
        let scale = peak(&alone["c_z"]);
        assert!(scale > 1e-7, "alone: {scale} m");
        let d = difference(&alone["c_z"], &beside["c_z"], scale);
        assert!(d < 1e-3, "beside {other} m deep: {d:.2e}");
    }
}
