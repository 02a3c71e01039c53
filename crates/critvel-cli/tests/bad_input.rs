//! Bad input gets a clear error naming the key and the value, exit code 1, and no panic.

mod common;

use common::*;

fn expect_error(case_text: &str, needles: &[&str]) {
    let dir = scratch(&format!("bad-{:x}", fxhash(case_text)));
    let path = dir.join("case.toml");
    std::fs::write(&path, case_text).unwrap();
    let o = critvel(&[
        "speed",
        path.to_str().unwrap(),
        "--out",
        dir.join("out").to_str().unwrap(),
    ]);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(1), "exit code for {needles:?}: {err}");
    assert!(!err.contains("panicked"), "{err}");
    assert!(err.starts_with("error:"), "{err}");
    for n in needles {
        assert!(err.contains(n), "missing {n:?} in: {err}");
    }
    assert!(stdout(&o).is_empty());
}

fn fxhash(s: &str) -> u64 {
    s.bytes().fold(0xcbf29ce484222325, |h, b| {
        (h ^ b as u64).wrapping_mul(0x100000001b3)
    })
}

#[test]
fn poisson_ratio_of_one_half_or_more() {
    let c = profile3_case().replace("poisson_ratio = 0.40", "poisson_ratio = 0.5");
    expect_error(&c, &["soil.layers[3]", "poisson_ratio = 0.5", "< 0.5"]);
    let c = profile3_case().replacen("poisson_ratio = 0.35", "poisson_ratio = 0.7", 1);
    expect_error(&c, &["soil.layers[1]", "poisson_ratio = 0.7"]);
}

#[test]
fn negative_or_zero_modulus_thickness_density() {
    expect_error(
        &profile3_case().replace("youngs_modulus = 40e6", "youngs_modulus = -40e6"),
        &["soil.layers[2]", "youngs_modulus = -40000000"],
    );
    expect_error(
        &profile3_case().replace("youngs_modulus = 40e6", "youngs_modulus = 0.0"),
        &["youngs_modulus = 0", "> 0"],
    );
    expect_error(
        &profile3_case().replace("thickness = 4.0", "thickness = 0.0"),
        &["soil.layers[2]", "thickness = 0"],
    );
    expect_error(
        &profile3_case().replace("thickness = 2.0 ", "thickness = -2.0 "),
        &["soil.layers[1]", "thickness = -2"],
    );
    expect_error(
        &profile3_case().replacen("density = 2000.0", "density = 0.0", 1),
        &["soil.layers[1]", "density = 0"],
    );
    expect_error(
        &profile3_case().replace("rail_mass = 120.0", "rail_mass = -1.0"),
        &["track", "rail_mass = -1"],
    );
    expect_error(
        &profile3_case().replace("ballast_height = 0.35", "ballast_height = 0.0"),
        &["track", "ballast_height = 0"],
    );
}

#[test]
fn nan_values() {
    expect_error(
        &profile3_case().replace("youngs_modulus = 75e6", "youngs_modulus = nan"),
        &["soil.layers[3]", "youngs_modulus = NaN"],
    );
    expect_error(
        &profile3_case().replace("railpad_stiffness = 500e6", "railpad_stiffness = nan"),
        &["railpad_stiffness = NaN"],
    );
    expect_error(
        &profile3_case().replace("line_speed_kmh = 200.0", "line_speed_kmh = nan"),
        &["line_speed_kmh = NaN"],
    );
}

#[test]
fn missing_half_space_or_thickness() {
    let c = profile3_case().replace(
        "[[soil.layers]]            # the half-space (no thickness)\nname = \"half-space\"\n",
        "[[soil.layers]]\nname = \"half-space\"\nthickness = 8.0\n",
    );
    expect_error(&c, &["soil.layers[3]", "thickness = 8", "half-space"]);
    let c = profile3_case().replace("thickness = 4.0", "");
    expect_error(&c, &["soil.layers[2] has no thickness"]);
    let case = profile3_case();
    let track = &case[case.find("[track]").unwrap()..case.find("[train]").unwrap()];
    let c = format!("[soil]\nlayers = []\n{track}");
    expect_error(
        &c,
        &["critvel speed needs a soil profile", "[[soil.layers]]"],
    );
}

#[test]
fn unknown_keys_are_errors() {
    expect_error(
        &profile3_case().replace("density = 2000.0           # kg/m3", "densty = 2000.0"),
        &["unknown field `densty`"],
    );
    expect_error(
        &profile3_case().replace("[train]", "[train]\nspeed = 3.0"),
        &["unknown field `speed`"],
    );
    expect_error(
        &format!("colour = \"red\"\n{}", profile3_case()),
        &["unknown field `colour`"],
    );
    expect_error(
        &profile3_case().replace(
            "ballast_alpha = 0.5",
            "ballast_alpha = 0.5\nslab_height = 0.3",
        ),
        &["track.slab_height is not a key of a ballasted track"],
    );
    expect_error(
        &profile3_case().replace("kind = \"ballasted\"", "kind = \"floating\""),
        &["track.kind = \"floating\""],
    );
}

#[test]
fn speed_takes_exactly_one_track() {
    let track = profile3_case();
    let table = &track[track.find("[track]").unwrap()..track.find("[train]").unwrap()];
    let two = format!(
        "{}\n{}",
        table.replace("[track]", "[[tracks]]\nname = \"a\""),
        table.replace("[track]", "[[tracks]]\nname = \"b\"")
    );
    let c = profile3_case().replace(table, &two);
    expect_error(&c, &["critvel speed takes one track", "2"]);
    let c = profile3_case().replace(
        table,
        &format!(
            "{}\n{}",
            table.replace("[track]", "[[tracks]]"),
            table.replace("[track]", "[[tracks]]")
        ),
    );
    expect_error(&c, &["tracks[2]", "used twice"]);
    let c = profile3_case().replace(table, "");
    expect_error(&c, &["critvel speed needs a track"]);
}

#[test]
fn empty_or_inverted_frequency_range() {
    expect_error(
        &profile3_case().replace("max = 60.0", "max = 0.2"),
        &["frequencies.max = 0.2", "frequencies.min = 0.5"],
    );
    expect_error(
        &profile3_case().replace("max = 60.0", "max = 0.5"),
        &["frequencies.max = 0.5"],
    );
    expect_error(
        &profile3_case().replace("count = 200", "count = 1"),
        &["frequencies.count = 1"],
    );
    let c = profile3_case().replace("min = 0.5\nmax = 60.0\ncount = 200", "values = []");
    expect_error(&c, &["frequencies.values is empty"]);
    let c = profile3_case().replace("min = 0.5\nmax = 60.0\ncount = 200", "values = [5.0, 3.0]");
    expect_error(&c, &["strictly increasing", "5 Hz"]);
    let c = profile3_case().replace("min = 0.5\nmax = 60.0\ncount = 200", "values = [5.0, -3.0]");
    expect_error(&c, &["frequencies.values[2] = -3"]);
    expect_error(
        &profile3_case().replace("min = 0.5", "min = -1.0"),
        &["frequencies.min = -1"],
    );
}

#[test]
fn missing_required_key() {
    expect_error(
        &profile3_case().replace("sleeper_mass = 490.0             # kg/m\n", ""),
        &["track.sleeper_mass is missing"],
    );
    expect_error(
        &profile3_case().replacen("poisson_ratio = 0.35\n", "", 1),
        &["missing field `poisson_ratio`"],
    );
}

#[test]
fn unreadable_or_malformed_file() {
    let o = critvel(&["speed", "examples/does-not-exist.toml"]);
    assert_eq!(o.status.code(), Some(1));
    let err = stderr(&o);
    assert!(
        err.contains("cannot read case file") && err.contains("does-not-exist.toml"),
        "{err}"
    );
    expect_error(
        "[[soil.layers]\nthickness = 2",
        &["TOML parse error", "line 1"],
    );
}
