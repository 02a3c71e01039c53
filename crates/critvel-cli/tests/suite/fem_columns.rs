//! `[[fem.columns]]` in `critvel fem` (ground-improvement columns, thesis §7.3.2): a ladder
//! layout under the small case runs and stiffens the ground, and bad layouts get a clear error
//! naming the key, exit code 1 and no summary.

use crate::common;

use std::path::{Path, PathBuf};
use std::process::Output;

use common::*;
use serde_json::Value;

/// The small 3D case of tests/suite/fem.rs (12 m of track, sleepers 1.25 m long and 0.3 m high,
/// fine_width 2 m, 0.3 m elements along the track).
const SMALL: &str = include_str!("../common/fem_small.toml");

/// A ladder under the small case: 0.6 m square columns (D = 0.677 m) with their heads under
/// the ballast (0.6 m), a longitudinal wall from y = 1.25 m to 1.85 m of 25 columns 0.45 m
/// apart (x 0 to 11.4 m), 2 m deep with every second column 3 m, transverse walls 1.5 m deep
/// every 2.7 m.
const LADDER: &str = "[[fem.columns]]
name = \"lime-cement columns\"
pattern = \"ladder\"
diameter = 0.677
top = 0.6
wall_y = 1.55
from = 0.3
count = 25
column_spacing = 0.45
wall_depth = 2.0
deep_depth = 3.0
transverse_spacing = 2.7
transverse_depth = 1.5
youngs_modulus = 500e6
poisson_ratio = 0.49
density = 1900.0

[fem.rail]";

fn fem_run(dir: &Path, case: &str, json: bool) -> (PathBuf, Output) {
    run_case("fem", dir, case, json)
}

/// The small case with `columns` (ending in `[fem.rail]`) before its rail table.
fn with_columns(columns: &str) -> String {
    edit(SMALL, "[fem.rail]", columns)
}

/// The largest downward rail displacement (m) of a run's summary.
fn rail_peak(case: &str, name: &str) -> f64 {
    let (_, o) = fem_run(&scratch(name), case, true);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let summary: Value = serde_json::from_str(&stdout(&o)).unwrap();
    let rail = summary["receivers"]
        .as_array()
        .unwrap()
        .iter()
        .find(|r| r["name"] == "rail")
        .unwrap_or_else(|| panic!("no rail receiver in {summary}"));
    number(rail, "max_downward")
}

#[test]
fn a_ladder_of_columns_runs_and_stiffens_the_ground() {
    let without = rail_peak(SMALL, "fem-columns-without");
    let with = rail_peak(&with_columns(LADDER), "fem-columns-ladder");
    // Columns 25 times stiffer than the soft clay under the track's edges and across it:
    // the rail goes down less, and not by nothing.
    assert!(
        with > 0.0 && with < 0.95 * without,
        "{with} m with, {without} m without"
    );
}

/// `case_text` fails with exit code 1, every needle in the message, and no summary.
fn expect_error(case_text: &str, needles: &[&str]) {
    let dir = scratch(&format!("fem-columns-bad-{:x}", fxhash(case_text)));
    let (out, o) = fem_run(&dir, case_text, false);
    assert_input_error(&o, needles);
    assert!(!out.join("summary.json").exists());
}

#[test]
fn zero_or_negative_diameter_spacing_or_depth() {
    for (from, to, needle) in [
        (
            "diameter = 0.677",
            "diameter = 0.0",
            "fem.columns[1].diameter = 0",
        ),
        (
            "column_spacing = 0.45",
            "column_spacing = 0.0",
            "fem.columns[1].column_spacing = 0",
        ),
        (
            "transverse_spacing = 2.7",
            "transverse_spacing = -2.7",
            "fem.columns[1].transverse_spacing = -2.7",
        ),
        (
            "wall_depth = 2.0",
            "wall_depth = -2.0",
            "fem.columns[1].wall_depth = -2",
        ),
        (
            "transverse_depth = 1.5",
            "transverse_depth = 0.0",
            "fem.columns[1].transverse_depth = 0",
        ),
        ("count = 25", "count = 0", "fem.columns[1].count = 0"),
    ] {
        expect_error(&with_columns(&edit(LADDER, from, to)), &[needle]);
    }
}

#[test]
fn columns_outside_the_model() {
    // 29 columns end at x = 13.2 m, beyond the 12 m model (an odd count puts the wall's end on an
    // element edge); 4 m deep ones below its 4.6 m base.
    expect_error(
        &with_columns(&edit(LADDER, "count = 25", "count = 29")),
        &["fem.columns[1].count = 29", "outside the model's length"],
    );
    expect_error(
        &with_columns(&edit(LADDER, "count = 25", "count = 24")),
        &["fem.columns[1].count = 24", "off the 0.3 m element edges"],
    );
    expect_error(
        &with_columns(&edit(LADDER, "deep_depth = 3.0", "deep_depth = 4.5")),
        &["fem.columns[1].top", "below the model's base"],
    );
    // Beyond the finely meshed width (2 m), where faces across are not nodes.
    expect_error(
        &with_columns(&edit(LADDER, "wall_y = 1.55", "wall_y = 1.9")),
        &["fem.columns[1].wall_y = 1.9", "fine_width"],
    );
}

#[test]
fn columns_overlapping_each_other_or_the_sleepers() {
    // A single column on the first transverse wall (x 0 to 0.6 m, y 0 to 1.25 m, 0.6 to 2.1 m
    // deep).
    let single = "[[fem.columns]]
pattern = \"single\"
diameter = 0.677
top = 0.6
x = 0.3
y = 0.6
depth = 1.0
youngs_modulus = 500e6
poisson_ratio = 0.49
density = 1900.0

[fem.rail]";
    let both = edit(LADDER, "[fem.rail]", single);
    expect_error(
        &with_columns(&both),
        &[
            "fem.columns[2].x = 0.3",
            "transverse wall 1 of lime-cement columns",
            "must not overlap",
        ],
    );
    // Heads among the sleepers (0.3 m deep, 1.25 m long): the transverse walls reach them.
    expect_error(
        &with_columns(&edit(LADDER, "top = 0.6", "top = 0.1")),
        &["fem.columns[1].top = 0.1", "among the sleepers"],
    );
    // Deep columns that would overlap below the wall, transverse walls closer than their
    // width, and a wall with gaps between its columns.
    expect_error(
        &with_columns(&edit(
            LADDER,
            "column_spacing = 0.45",
            "column_spacing = 0.15",
        )),
        &["fem.columns[1].column_spacing = 0.15", "overlap"],
    );
    expect_error(
        &with_columns(&edit(
            LADDER,
            "transverse_spacing = 2.7",
            "transverse_spacing = 0.3",
        )),
        &["fem.columns[1].transverse_spacing = 0.3", "overlap"],
    );
    expect_error(
        &with_columns(&edit(
            LADDER,
            "column_spacing = 0.45",
            "column_spacing = 0.9",
        )),
        &["fem.columns[1].column_spacing = 0.9", "overlap or touch"],
    );
}

#[test]
fn a_ladder_whose_wall_crosses_the_track() {
    // The longitudinal wall's inner face at y = 0.7 m, under the sleepers (1.25 m) and the
    // rail (0.75 m).
    expect_error(
        &with_columns(&edit(LADDER, "wall_y = 1.55", "wall_y = 1.0")),
        &["fem.columns[1].wall_y = 1", "under the track"],
    );
}

#[test]
fn faces_off_the_elements_and_wrong_keys() {
    // A 0.6 m round column is a 0.532 m square: not whole 0.3 m elements.
    expect_error(
        &with_columns(&edit(LADDER, "diameter = 0.677", "diameter = 0.6")),
        &["fem.columns[1].diameter = 0.6", "x_element", "0.6770 m"],
    );
    expect_error(
        &with_columns(&edit(LADDER, "from = 0.3", "from = 0.4")),
        &["fem.columns[1].from = 0.4", "off the 0.3 m element edges"],
    );
    expect_error(
        &with_columns(&edit(LADDER, "pattern = \"ladder\"", "pattern = \"wall\"")),
        &[
            "fem.columns[1].pattern = \"wall\"",
            "\"ladder\", \"grid\" or \"single\"",
        ],
    );
    expect_error(
        &with_columns(&edit(LADDER, "from = 0.3", "from = 0.3\ny_spacing = 1.0")),
        &["fem.columns[1].y_spacing is not a key of pattern = \"ladder\""],
    );
    expect_error(
        &with_columns(&edit(LADDER, "wall_y = 1.55\n", "")),
        &["fem.columns[1].wall_y is missing"],
    );
    expect_error(
        &with_columns(&edit(LADDER, "youngs_modulus = 500e6\n", "")),
        &["fem.columns[1].youngs_modulus is missing"],
    );
}
