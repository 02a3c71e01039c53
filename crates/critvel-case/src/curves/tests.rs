use super::*;

#[derive(Deserialize)]
struct File {
    modulus_curves: Vec<ModulusCurveEntry>,
}

fn parse(text: &str) -> Result<Vec<(String, ModulusCurve)>> {
    let file: File = toml::from_str(text).map_err(|e| anyhow!("{e}"))?;
    modulus_curves(&file.modulus_curves)
}

fn error(text: &str) -> String {
    parse(text).unwrap_err().to_string()
}

const CURVES: &str = r#"
        [[modulus_curves]]
        name = "organic clay"
        model = "darendeli"
        plasticity_index = 50.0
        ocr = 1.0
        mean_effective_stress = 20e3

        [[modulus_curves]]
        name = "crust"
        model = "table"
        g_ratio = [[1e-6, 1.0], [1e-4, 0.75], [1e-3, 0.3]]
        damping_ratio = [[1e-6, 0.02], [1e-3, 0.15]]

        [[modulus_curves]]
        name = "marine clay"
        model = "hyperbolic"
        reference_strain = 3e-4

        [[modulus_curves]]
        name = "sand"
        model = "ishibashi-zhang"
        plasticity_index = 0
        mean_effective_stress = 50e3
    "#;

#[test]
fn every_model_parses_and_is_found_by_name() {
    let curves = parse(CURVES).unwrap();
    let names: Vec<&str> = curves.iter().map(|(n, _)| n.as_str()).collect();
    assert_eq!(names, ["organic clay", "crust", "marine clay", "sand"]);
    let crust = curve(&curves, "crust", "soil.layers[1].modulus_curve").unwrap();
    assert!((crust.g_ratio(1e-4) - 0.75).abs() < 1e-12);
    assert!((crust.damping(1e-3, 0.0) - 0.15).abs() < 1e-12);
    let hyperbolic = curve(&curves, "marine clay", "k").unwrap();
    assert_eq!(hyperbolic.g_ratio(3e-4), 0.5);
    let e = curve(&curves, "peat", "soil.layers[3].modulus_curve")
        .unwrap_err()
        .to_string();
    assert_eq!(
            e,
            "soil.layers[3].modulus_curve = \"peat\": no [[modulus_curves]] entry has this name (known: \"organic clay\", \"crust\", \"marine clay\", \"sand\")"
        );
    let e = curve(&[], "peat", "k").unwrap_err().to_string();
    assert!(e.contains("no [[modulus_curves]] are given"), "{e}");
}

#[test]
fn values_out_of_range_name_the_entry_and_key() {
    let e = error(
        r#"
            [[modulus_curves]]
            name = "a"
            model = "hyperbolic"
            reference_strain = 3e-4
            [[modulus_curves]]
            name = "b"
            model = "darendeli"
            plasticity_index = -1
            mean_effective_stress = 20e3
            "#,
    );
    assert_eq!(
        e,
        "modulus_curves[2].plasticity_index = -1: must be a finite number >= 0"
    );
    let e = error(
        r#"
            [[modulus_curves]]
            name = "a"
            model = "table"
            g_ratio = [[1e-6, 1.0], [1e-4, 1.2]]
            "#,
    );
    assert!(e.starts_with("modulus_curves[1].g_ratio[2] = 1.2: "), "{e}");
    // Issue 29: a point of three numbers was accepted, its third ignored; an empty list
    // was printed as the number 0.
    let e = error(
        r#"
            [[modulus_curves]]
            name = "a"
            model = "table"
            g_ratio = [[1e-6, 1.0], [1e-4, 0.75, 3.0]]
            "#,
    );
    assert_eq!(
            e,
            "modulus_curves[1].g_ratio[2] = [0.0001, 0.75, 3]: a point is two numbers, [strain, G/G_max]"
        );
    let e = error(
        r#"
            [[modulus_curves]]
            name = "a"
            model = "table"
            g_ratio = [[1e-6, 1.0]]
            damping_ratio = [[1e-6]]
            "#,
    );
    assert!(
        e.starts_with("modulus_curves[1].damping_ratio[1] = [1e-6]: a point is two numbers"),
        "{e}"
    );
    let e = error(
        r#"
            [[modulus_curves]]
            name = "a"
            model = "table"
            g_ratio = []
            "#,
    );
    assert!(e.starts_with("modulus_curves[1].g_ratio = []: "), "{e}");
    let e = error(
        r#"
            [[modulus_curves]]
            name = "a"
            model = "table"
            g_ratio = [[1e-6, 1.0]]
            damping_ratio = [[1e-6, 5.0]]
            "#,
    );
    assert!(
        e.starts_with("modulus_curves[1].damping_ratio[1] = 5: "),
        "{e}"
    );
    assert!(e.contains("not percent"), "{e}");
    let e = error(
        r#"
            [[modulus_curves]]
            name = "a"
            model = "hyperbolic"
            reference_strain = 0
            "#,
    );
    assert!(
        e.starts_with("modulus_curves[1].reference_strain = 0: "),
        "{e}"
    );
}

#[test]
fn keys_of_other_models_and_missing_keys_are_refused() {
    let e = error(
        r#"
            [[modulus_curves]]
            name = "a"
            model = "hyperbolic"
            reference_strain = 3e-4
            ocr = 2.0
            "#,
    );
    assert_eq!(
            e,
            "modulus_curves[1].ocr is not a key of model = \"hyperbolic\" (its keys: reference_strain, max_damping)"
        );
    let e = error(
        r#"
            [[modulus_curves]]
            name = "a"
            model = "darendeli"
            plasticity_index = 20
            "#,
    );
    assert_eq!(
        e,
        "modulus_curves[1].mean_effective_stress is missing (required for model = \"darendeli\")"
    );
    let e = error(
        r#"
            [[modulus_curves]]
            name = "a"
            model = "table"
            "#,
    );
    assert!(e.starts_with("modulus_curves[1].g_ratio is missing"), "{e}");
    let e = error(
        r#"
            [[modulus_curves]]
            name = "a"
            model = "table"
            g_ratio = [[1e-6, 1.0]]
            fudge = 1
            "#,
    );
    assert!(e.contains("unknown field `fudge`"), "{e}");
}

#[test]
fn a_case_file_with_a_bad_curve_does_not_load() {
    let e = super::super::Case::parse("[[modulus_curves]]\nname = \"a\"\nmodel = \"table\"\n")
        .err()
        .unwrap()
        .to_string();
    assert!(e.starts_with("modulus_curves[1].g_ratio is missing"), "{e}");
    let e = super::super::Case::parse(
        "[[modulus_curves]]\nname = \"a\"\nmodel = \"darendeli\"\nplasticity_index = \"high\"\n",
    )
    .err()
    .unwrap()
    .to_string();
    assert!(e.starts_with("modulus_curves[1].plasticity_index: "), "{e}");
    assert!(super::super::Case::parse(CURVES).is_ok());
}

#[test]
fn models_and_names_are_checked() {
    let e = error(
        r#"
            [[modulus_curves]]
            name = "a"
            model = "seed-idriss"
            "#,
    );
    assert_eq!(
            e,
            "modulus_curves[1].model = \"seed-idriss\": must be one of \"table\", \"hyperbolic\", \"darendeli\", \"ishibashi-zhang\""
        );
    let e = error(
        r#"
            [[modulus_curves]]
            name = "a"
            model = "vucetic-dobry"
            plasticity_index = 30
            "#,
    );
    assert!(e.contains("not built in"), "{e}");
    let e = error(
        r#"
            [[modulus_curves]]
            name = "clay"
            model = "hyperbolic"
            reference_strain = 3e-4
            [[modulus_curves]]
            name = "clay"
            model = "hyperbolic"
            reference_strain = 5e-4
            "#,
    );
    assert_eq!(
            e,
            "modulus_curves[2].name = \"clay\": the name is already used by modulus_curves[1]; give each curve its own name"
        );
    let e = error(
        r#"
            [[modulus_curves]]
            name = " "
            model = "hyperbolic"
            reference_strain = 3e-4
            "#,
    );
    assert!(e.starts_with("modulus_curves[1].name is empty"), "{e}");
}
