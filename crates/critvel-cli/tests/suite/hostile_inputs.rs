//! The hostile-user findings (mutated case files that panicked, exhausted memory, wrote NaN
//! or ran for years), each as a named test: every one now ends in a clear refusal that names
//! the key, the value and the range or the estimate, with exit code 1 and nothing written.

use crate::common;

use common::{assert_input_error, critvel, repo_root, scratch};

/// Runs `command` on `example` with `from` replaced by `to` (first occurrence), extra
/// arguments after the case file.
fn mutated(
    command: &str,
    example: &str,
    from: &str,
    to: &str,
    extra: &[&str],
) -> std::process::Output {
    let text = std::fs::read_to_string(repo_root().join("examples").join(example)).unwrap();
    let dir = scratch(&format!(
        "hostile-{}",
        common::fxhash(&format!("{example}{to}"))
    ));
    let case = dir.join("case.toml");
    std::fs::write(&case, common::edit(&text, from, to)).unwrap();
    let out = dir.join("out");
    let mut args = vec![
        command,
        case.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ];
    args.extend_from_slice(extra);
    let o = critvel(&args);
    assert!(!out.exists(), "{to}: an output folder was written");
    o
}

/// Each finding that used to panic, exhaust memory, write NaN or run without end: outside its
/// key's range now.
#[test]
fn values_that_panicked_or_exhausted_memory_are_outside_their_ranges() {
    let cases: &[(&str, &str, &str, &str, &str)] = &[
        // Panics: capacity overflow, f64::clamp with min > max.
        (
            "study",
            "study-thesis.toml",
            "count = 1000",
            "count = 9223372036854775807",
            "study.count = 9.223372036854776e18",
        ),
        (
            "fem",
            "fem-quick.toml",
            "width = 12.0",
            "width = 1.2e-5",
            "fem.mesh.width = 1.2e-5",
        ),
        (
            "fem",
            "fem-quick.toml",
            "x_element = 0.3",
            "x_element = 1e-300",
            "fem.mesh.x_element = 1e-300",
        ),
        // Allocations of 8 GiB and more.
        (
            "daf",
            "ledsgard.toml",
            "half_width = 1.25",
            "half_width = 1e12",
            "track.half_width = 1000000000000",
        ),
        (
            "daf",
            "ledsgard.toml",
            "ballast_alpha = ",
            "ballast_alpha = 1e300 #",
            "track.ballast_alpha = 1e300",
        ),
        (
            "daf",
            "ledsgard.toml",
            "speeds = [",
            "speeds = [1e300, ",
            "daf.speeds[1] = 1e300",
        ),
        (
            "daf",
            "ledsgard.toml",
            "density = ",
            "density = 1e300 #",
            "soil.layers[1].density = 1e300",
        ),
        (
            "daf",
            "ledsgard.toml",
            "youngs_modulus = ",
            "youngs_modulus = 5e-324 #",
            "soil.layers[1].youngs_modulus = 5e-324",
        ),
        (
            "study",
            "study-thesis.toml",
            "count = 1000",
            "count = 1000000000",
            "study.count = 1000000000",
        ),
        // NaN in the outputs.
        (
            "daf",
            "ledsgard.toml",
            "rail_bending_stiffness = ",
            "rail_bending_stiffness = 1e300 #",
            "track.rail_bending_stiffness = 1e300",
        ),
        (
            "daf",
            "winkler-beam.toml",
            "viscous_damping = ",
            "viscous_damping = 1e300 #",
            "foundation.viscous_damping = 1e300",
        ),
        // 3D runs whose own estimate said weeks or years.
        (
            "fem",
            "fem-quick.toml",
            "youngs_modulus = 130e6",
            "youngs_modulus = 1e15",
            "fem.layers[1].youngs_modulus = 1e15",
        ),
        (
            "fem",
            "fem-quick.toml",
            "poisson_ratio = 0.3",
            "poisson_ratio = 0.49999999999",
            "fem.layers[1].poisson_ratio = 0.49999999999",
        ),
        (
            "fem",
            "fem-quick.toml",
            "density = 1800.0",
            "density = 1e-9",
            "fem.layers[1].density = 1e-9",
        ),
        (
            "fem",
            "fem-quick.toml",
            "speed = 40.0",
            "speed = 40.0\nduration = 1e6",
            "fem.duration = 1000000",
        ),
        // Runs that did not end in 30 s.
        (
            "speed",
            "profile3-ballasted.toml",
            "thickness = 2.0",
            "thickness = 1e300",
            "soil.layers[1].thickness = 1e300",
        ),
        (
            "speed",
            "profile3-ballasted.toml",
            "youngs_modulus = 40e6",
            "youngs_modulus = 1e-300",
            "soil.layers[2].youngs_modulus = 1e-300",
        ),
    ];
    for (command, example, from, to, key) in cases {
        let o = mutated(command, example, from, to, &[]);
        assert_input_error(&o, &[key, "outside the range critvel accepts"]);
    }
}

/// A 3D mesh inside the ranges but of months of work is refused by its estimate, which names
/// the keys and the way to run it anyway.
#[test]
fn a_3d_run_estimated_at_months_is_refused() {
    let o = mutated(
        "fem",
        "fem-quick.toml",
        "x_element = 0.3",
        "x_element = 0.001",
        &[],
    );
    assert_input_error(
        &o,
        &[
            "estimated at about",
            "days",
            "30000 along",
            "fem.mesh.x_element",
            "--force",
        ],
    );
}

/// The budget is the user's: a run of seconds is refused under a budget of a second, and a
/// budget that is not a positive number of minutes is a usage error.
#[test]
fn max_minutes_sets_the_budget() {
    let o = mutated(
        "fem",
        "fem-quick.toml",
        "speed = 40.0",
        "speed = 40.0",
        &["--max-minutes", "0.001"],
    );
    assert_input_error(
        &o,
        &[
            "estimated at about",
            "more than --max-minutes 0.001",
            "3244 soil steps",
        ],
    );
    let o = mutated(
        "daf",
        "ledsgard.toml",
        "speeds = [",
        "speeds = [",
        &["--max-minutes", "0.001"],
    );
    assert_input_error(&o, &["estimated at about", "30 speeds", "thin sublayers"]);
    let o = mutated(
        "study",
        "study-thesis.toml",
        "count = 1000",
        "count = 1000",
        &["--max-minutes", "0.001"],
    );
    assert_input_error(&o, &["estimated at about", "1000 profiles x 58 variants"]);
    let o = mutated(
        "speed",
        "profile3-ballasted.toml",
        "thickness = 2.0",
        "thickness = 2.0",
        &["--max-minutes=-1"],
    );
    assert_input_error(&o, &["--max-minutes -1"]);
    // --force runs what the budget refuses.
    let dir = scratch("hostile-forced");
    let out = dir.join("out");
    let o = critvel(&[
        "study",
        "examples/study-thesis.toml",
        "--out",
        out.to_str().unwrap(),
        "--max-minutes",
        "0.001",
        "--force",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", common::stderr(&o));
    assert!(out.join("summary.json").exists());
}

/// A soil layer of 1 kPa (inside the range) needs thousands of thin sublayers per solve: the
/// DAF curve's estimate is over an hour and names why.
#[test]
fn a_daf_curve_on_a_very_soft_layer_is_refused_by_its_estimate() {
    let o = mutated(
        "daf",
        "ledsgard.toml",
        "youngs_modulus = ",
        "youngs_modulus = 1e3 #",
        &[],
    );
    assert_input_error(
        &o,
        &[
            "estimated at about",
            "thin sublayers",
            "shear_wave_speed",
            "--force",
        ],
    );
}

/// The long property run's finding: an undamped soil layer above the half-space (Profile 3's
/// top layer at `damping = 0`) ran for hours in the k2 quadrature of eq. 4.3, whose poles then
/// lie on the real axis. It is refused at once, naming the layer; so is a curve whose damping
/// can fall to 0. The undamped half-space stays allowed (its waves radiate).
#[test]
fn an_undamped_soil_layer_in_a_daf_curve_is_refused() {
    let o = mutated(
        "daf",
        "profile3-daf-ballasted.toml",
        "damping = 0.03 ",
        "damping = 0.0 ",
        &[],
    );
    assert_input_error(
        &o,
        &[
            "soil.layers[1].damping = 0",
            "at least 0.001",
            "above the half-space",
        ],
    );
    let o = mutated(
        "daf",
        "ledsgard-eql.toml",
        "model = \"hyperbolic\"\nreference_strain = 4e-4\nmax_damping = 0.2",
        "model = \"table\"\ng_ratio = [[1e-6, 1.0], [1e-3, 0.5]]\ndamping_ratio = [[1e-6, 0.0], [1e-3, 0.1]]",
        &[],
    );
    assert_input_error(
        &o,
        &[
            "soil.layers[1].modulus_curve = \"embankment gravel\"",
            "its lowest damping ratio 0 is below the minimum",
        ],
    );
}

/// The same Profile 3 curve with its half-space undamped runs, in about the time of the damped
/// one: the half-space's waves radiate through the base of the thin-layer model.
#[test]
fn an_undamped_half_space_under_damped_layers_runs() {
    let text = std::fs::read_to_string(repo_root().join("examples/profile3-daf-ballasted.toml"))
        .unwrap()
        .replace("speeds = [40.0, 42.0,", "speeds = [80.0] # ");
    let half_space = text.rfind("damping = 0.03").unwrap();
    let text = format!(
        "{}damping = 0.0{}",
        &text[..half_space],
        &text[half_space + "damping = 0.03".len()..]
    );
    let dir = scratch("hostile-undamped-half-space");
    let case = dir.join("case.toml");
    std::fs::write(&case, text).unwrap();
    let out = dir.join("out");
    let o = critvel(&[
        "daf",
        case.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--max-minutes",
        "1",
    ]);
    assert!(o.status.success(), "{}", common::stderr(&o));
    assert!(out.join("peaks.csv").exists());
}

/// The hour-long property run's finding: the ground field of `[daf.field]` was not in the
/// estimate, and Profile 3's surface plane under a 0.05 m track half-width (a strip of
/// 0.225 m) ran for minutes against an estimate of a second. The plane's work is estimated now.
#[test]
fn a_daf_ground_field_is_in_the_estimate() {
    let o = mutated(
        "daf",
        "profile3-field.toml",
        "half_width = 1.25",
        "half_width = 0.05",
        &["--max-minutes", "1"],
    );
    assert_input_error(
        &o,
        &[
            "estimated at about",
            "the ground's points",
            "daf.field.extent",
        ],
    );
}

/// The hour-long property run's finding (seed 70858): `study-site.toml` with a layer's
/// lognormal modulus of mean 1 kPa and its sd of 10 MPa drew moduli down to 1e-7 Pa (half the
/// draws below 0.1 Pa), layers whose mode search scanned for days. Each draw now lies in the
/// input ranges of a soil layer; the rest are rejected, counted and warned about.
#[test]
fn a_stochastic_site_draws_only_inside_the_input_ranges() {
    let text = std::fs::read_to_string(repo_root().join("examples/study-site.toml")).unwrap();
    let case = common::edit(
        &text,
        "youngs_modulus = { mean = 40e6, sd = 10e6",
        "youngs_modulus = { mean = 1e3, sd = 10e6",
    );
    let dir = scratch("hostile-stochastic-site-limits");
    std::fs::write(dir.join("case.toml"), case).unwrap();
    let out = dir.join("out");
    let o = critvel(&[
        "study",
        dir.join("case.toml").to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--max-minutes",
        "1",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", common::stderr(&o));
    let report = common::stdout(&o);
    assert!(
        report.contains("fell outside the input ranges of a soil layer"),
        "{report}"
    );
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    // P(E >= 1 kPa) = 1.6 % per draw (stochastic_site.rs' unit test): about 62 rejected per
    // kept profile, 1000 profiles.
    let rejected = summary["rejected_draws"]["outside the input ranges of a soil layer"]
        .as_f64()
        .unwrap();
    assert!((40e3..90e3).contains(&rejected), "{rejected}");
    let profiles = std::fs::read_to_string(out.join("profiles.csv")).unwrap();
    assert!(!profiles.contains("NaN") && !profiles.contains("inf"));
}
