//! Bad input gets a clear error naming the key and the value, exit code 1, and no panic.

use crate::common;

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
    assert_input_error(&o, needles);
}

#[test]
fn poisson_ratio_of_one_half_or_more() {
    let c = profile3_case().replace("poisson_ratio = 0.40", "poisson_ratio = 0.5");
    expect_error(&c, &["soil.layers[3]", "poisson_ratio = 0.5", "0 to 0.499"]);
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
        &["youngs_modulus = 0", "1000 to 1e12 Pa"],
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

#[test]
fn a_value_of_the_wrong_type_names_its_key() {
    expect_error(
        "[[soil.layers]]\nthickness = 2.0\nyoungs_modulus = 30e6\npoisson_ratio = 0.35\n\
         density = 2000.0\n[[soil.layers]]\nthickness = \"deep\"\n",
        &[
            "soil.layers[2].thickness",
            "line 7",
            "invalid type: string \"deep\"",
        ],
    );
    expect_error(
        "[frequencies]\nmin = 0.5\nmax = [60.0]\ncount = 10\n",
        &["frequencies.max", "invalid type"],
    );
}

#[cfg(unix)]
#[test]
fn an_endless_input_file_is_refused_at_its_size_limit() {
    let o = critvel(&["speed", "/dev/zero"]);
    assert_input_error(
        &o,
        &["cannot read case file /dev/zero", "larger than 16 MiB"],
    );
    let case = std::fs::read_to_string(repo_root().join("examples/screen-line.toml"))
        .unwrap()
        .replace("sites = \"line-sites.csv\"", "sites = \"/dev/zero\"");
    assert!(case.contains("/dev/zero"));
    let dir = scratch("bad-endless-sites");
    let path = dir.join("case.toml");
    std::fs::write(&path, case).unwrap();
    let out = dir.join("out");
    let o = critvel(&[
        "screen",
        path.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_input_error(&o, &["in sites file /dev/zero", "larger than 256 MiB"]);
}

/// Profile 3 with its `[track]` table replaced by `table` (which starts with `[track]`).
fn with_track(table: &str) -> String {
    let case = profile3_case();
    let old = &case[case.find("[track]").unwrap()..case.find("[train]").unwrap()];
    case.replace(old, &format!("{table}\n"))
}

const BEAM: &str = "[track]\nkind = \"beam\"\nrail_bending_stiffness = 12.9e6\nrail_mass = 120.0\n";

const LAYERED_SLAB: &str = "[track]\nkind = \"slab\"\nrail_bending_stiffness = 12.9e6\n\
    rail_mass = 120.0\nrailpad_stiffness = 500e6\nhalf_width = 1.25\n\
    slab_layers = [{ height = 0.54, youngs_modulus = 34e9, density = 2400.0 }, \
    { height = 0.33, youngs_modulus = 5e9, density = 2400.0 }]\n";

#[test]
fn beam_track_keys() {
    expect_error(
        &with_track(&format!("{BEAM}ballast_height = 0.35\n")),
        &["track.ballast_height is not a key of a beam track"],
    );
    expect_error(
        &with_track(&format!("{BEAM}railpad_stiffness = 500e6\n")),
        &["track.railpad_stiffness is not a key of a beam track"],
    );
    expect_error(
        &with_track(&BEAM.replace("rail_mass = 120.0\n", "")),
        &["track.rail_mass is missing", "kind = \"beam\""],
    );
    expect_error(
        &with_track(&format!("{BEAM}foundation_stiffness = -1.0\n")),
        &["track.foundation_stiffness = -1", "0 to 1e12 N/m per m"],
    );
    expect_error(
        &profile3_case().replace("kind = \"ballasted\"", "kind = \"floating\""),
        &["\"ballasted\", \"slab\" or \"beam\""],
    );
}

#[test]
fn ballast_damping_range_and_kind() {
    expect_error(
        &profile3_case().replace(
            "ballast_alpha = 0.5",
            "ballast_alpha = 0.5\nballast_damping = 0.7",
        ),
        &["track.ballast_damping = 0.7", "0 to 0.49"],
    );
    expect_error(
        &profile3_case().replace(
            "ballast_alpha = 0.5",
            "ballast_alpha = 0.5\nballast_damping = -0.1",
        ),
        &["track.ballast_damping = -0.1", "0 to 0.49"],
    );
    expect_error(
        &with_track(&format!("{LAYERED_SLAB}ballast_damping = 0.05\n")),
        &["track.ballast_damping is not a key of a slab track"],
    );
}

#[test]
fn slab_layers_entries_and_exclusions() {
    expect_error(
        &with_track(&LAYERED_SLAB.replace("height = 0.33", "height = -0.33")),
        &["track.slab_layers[2].height = -0.33", "0.01 to 10 m"],
    );
    expect_error(
        &with_track(&LAYERED_SLAB.replace("youngs_modulus = 34e9", "youngs_modulus = nan")),
        &["track.slab_layers[1].youngs_modulus = NaN"],
    );
    expect_error(
        &with_track(&LAYERED_SLAB.replace(", density = 2400.0 }]", " }]")),
        &["missing field `density`"],
    );
    expect_error(
        &with_track(&format!("{LAYERED_SLAB}slab_height = 0.3\n")),
        &["slab_layers or slab_height, not both"],
    );
    expect_error(
        &with_track(&format!("{LAYERED_SLAB}slab_mass = 5000.0\n")),
        &["slab_layers or slab_mass, not both"],
    );
    expect_error(
        &with_track(&LAYERED_SLAB.replace("half_width = 1.25\n", "")),
        &["track.half_width is missing"],
    );
    let empty = LAYERED_SLAB[..LAYERED_SLAB.find("slab_layers").unwrap()].to_string();
    expect_error(
        &with_track(&format!("{empty}slab_layers = []\n")),
        &["track.slab_layers is empty"],
    );
    expect_error(
        &with_track(&format!("{BEAM}slab_layers = []\n")),
        &["track.slab_layers is not a key of a beam track"],
    );
}
