use super::*;

/// Every example's numeric keys have a range, and every example lies inside its ranges.
#[test]
fn every_numeric_key_of_the_examples_has_a_range() {
    let folder = concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples");
    let mut checked = 0;
    for file in std::fs::read_dir(folder).unwrap() {
        let path = file.unwrap().path();
        if path.extension().is_some_and(|e| e == "toml") {
            let text = std::fs::read_to_string(&path).unwrap();
            for (key, known) in numeric_keys(&text) {
                assert!(known, "{}: {key} has no range", path.display());
                checked += 1;
            }
            check(&text).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        }
    }
    assert!(checked > 500, "only {checked} numbers checked");
}

#[test]
fn a_value_outside_its_range_names_the_key_the_value_and_the_range() {
    let text = "[[soil.layers]]\nthickness = 2.0\nyoungs_modulus = 1e7\npoisson_ratio = 0.3\n\
                    density = 1800.0\n[[soil.layers]]\nyoungs_modulus = 1e-300\n\
                    poisson_ratio = 0.3\ndensity = 1800.0\n";
    let message = check(text).unwrap_err().to_string();
    assert_eq!(
        message,
        "soil.layers[2].youngs_modulus = 1e-300: outside the range critvel accepts, \
             1000 to 1e12 Pa (docs/input-ranges.md)"
    );
    let tracks = "[[tracks]]\nkind = \"slab\"\nslab_layers = [{ height = 0.3, \
                      youngs_modulus = 3e10, density = 1e300 }]\n";
    let message = check(tracks).unwrap_err().to_string();
    assert!(
        message.starts_with("tracks[1].slab_layers[1].density = 1e300: outside"),
        "{message}"
    );
    let curve = "[[modulus_curves]]\nname = \"c\"\nmodel = \"table\"\n\
                     g_ratio = [[1e-6, 1.0], [1e-3, 1.5]]\n";
    let message = check(curve).unwrap_err().to_string();
    assert!(
        message.starts_with(
            "modulus_curves[1].g_ratio[2][2] = 1.5: outside the range critvel accepts, 0 to 1"
        ),
        "{message}"
    );
    let count = "[study]\ncount = 9223372036854775807\n";
    assert!(check(count)
        .unwrap_err()
        .to_string()
        .contains("study.count"));
    assert!(check("[fem]\nspeed = nan\n").is_err());
}

#[test]
fn the_bounds_themselves_are_accepted() {
    let core = TRACK.iter().chain(FEM).map(|(_, r)| Values::All(*r));
    for values in core.chain(KEYS.iter().map(|(_, v)| *v)) {
        let ranges: Vec<Range> = match values {
            Values::All(range) => vec![range],
            Values::Columns(columns) => columns.to_vec(),
            Values::Swept => Vec::new(),
        };
        for range in ranges {
            assert!(range.min <= range.max);
            range.check("key", range.min).unwrap();
            range.check("key", range.max).unwrap();
            assert!(range.check("key", range.max * 1.001 + 1e-300).is_err());
        }
    }
}

#[test]
fn docs_input_ranges_md_is_the_table() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../docs/input-ranges.md");
    if std::env::var_os("CRITVEL_WRITE_DOCS").is_some() {
        std::fs::write(path, markdown()).unwrap();
    }
    let written = std::fs::read_to_string(path).unwrap_or_default();
    assert!(
            written == markdown(),
            "docs/input-ranges.md differs from the tables of crates/critvel-case/src/ranges.rs: regenerate it with \
             CRITVEL_WRITE_DOCS=1 cargo test -p critvel-case docs_input_ranges"
        );
}
