//! `critvel daf` with `[daf.field]`: the ground's displacement on a plane (thesis fig. 4.8-4.9)
//! written as field.csv, field.vtr and field.png; the plane's points are the ground histories
//! of the same points (`[[daf.receivers]]` at the section's depths give the same numbers); bad
//! input.

use crate::common;

use common::*;

/// examples/ledsgard-field-section.toml with `count` points in depth and receivers at two of
/// the section's depths.
fn section_case(count: usize) -> String {
    let text =
        std::fs::read_to_string(repo_root().join("examples/ledsgard-field-section.toml")).unwrap();
    text.replace("count = 31", &format!("count = {count}"))
}

#[test]
fn the_section_is_written_and_matches_the_receivers_there() {
    // 6 points over 15 m: depths 0, 3, 6, 9, 12, 15 m.
    let case = format!(
        "{}\n[[daf.receivers]]\nname = \"d3\"\ny = 0.0\nz = 3.0\n\n[[daf.receivers]]\nname = \"d9\"\ny = 0.0\nz = 9.0\n",
        section_case(6)
    );
    let (out, o) = run_case("daf", &scratch("daf-field-section"), &case, false);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    for file in ["field.csv", "field.vtr", "field.png", "field.svg"] {
        assert!(out.join(file).is_file(), "{file}");
    }
    let csv = std::fs::read_to_string(out.join("field.csv")).unwrap();
    let mut lines = csv.lines();
    assert_eq!(lines.next(), Some("x_m,y_m,depth_m,u_x_m,u_y_m,u_z_m"));
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|c| c.parse().unwrap()).collect())
        .collect();
    let depths: std::collections::BTreeSet<i64> = rows
        .iter()
        .map(|r| (r[2] * 1000.0).round() as i64)
        .collect();
    assert_eq!(depths.len(), 6, "{depths:?}");
    assert!(rows
        .iter()
        .all(|r| r[1] == 0.0 && (-60.0..=20.0).contains(&r[0])));
    // The largest settlement on the section at 3 m and 9 m against the receivers' histories
    // (computed to the histories' accuracy, the field to 1 %): within 2 %.
    let hist = std::fs::read_to_string(out.join("ground_histories.csv")).unwrap();
    let header: Vec<&str> = hist.lines().next().unwrap().split(',').collect();
    for (name, depth) in [("d3", 3.0), ("d9", 9.0)] {
        let col = header
            .iter()
            .position(|h| *h == format!("{name}_z"))
            .unwrap_or_else(|| panic!("{header:?}"));
        let receiver = hist
            .lines()
            .skip(1)
            .map(|l| l.split(',').nth(col).unwrap().parse::<f64>().unwrap())
            .fold(0.0, f64::max);
        let plane = rows
            .iter()
            .filter(|r| (r[2] - depth).abs() < 1e-6)
            .map(|r| r[5])
            .fold(0.0, f64::max);
        assert!(
            (plane / receiver - 1.0).abs() < 0.02,
            "{name}: {plane} vs {receiver}"
        );
    }
}

#[test]
fn bad_field_input_names_the_key() {
    let check = |case: String, needles: &[&str]| {
        let dir = scratch(&format!("daf-field-bad-{:x}", fxhash(&case)));
        let (out, o) = run_case("daf", &dir, &case, false);
        assert_input_error(&o, needles);
        assert!(!out.join("summary.json").exists());
    };
    let case = section_case(6);
    check(
        case.replace("speed = 56.0\nplane", "speed = 50.0\nplane"),
        &["daf.field.speed = 50", "one of daf.speeds"],
    );
    check(
        case.replace("plane = \"section\"", "plane = \"plan\""),
        &["daf.field.plane = \"plan\"", "\"surface\" or \"section\""],
    );
    check(
        case.replace("count = 6", "count = 1"),
        &["daf.field.count = 1"],
    );
    check(
        case.replace("extent = 15.0", "extent = -1.0"),
        &["daf.field.extent = -1"],
    );
    check(
        case.replace("x_range = [-60.0, 20.0]", "x_range = [20.0, -60.0]"),
        &["daf.field.x_range"],
    );
}
