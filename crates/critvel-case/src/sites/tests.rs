use super::*;

const HEADER: &str = "site_id,layer,thickness,youngs_modulus,poisson_ratio,density\n";

fn parse_str(text: &str) -> Result<Vec<Site>> {
    parse(text.as_bytes())
}

fn error(text: &str) -> String {
    format!("{:#}", parse_str(text).unwrap_err())
}

fn table<'a>(
    ids: &'a [String],
    layer: &'a [f64],
    thickness: &'a [f64],
    e: &'a [f64],
    nu: &'a [f64],
    rho: &'a [f64],
) -> SiteColumns<'a> {
    SiteColumns {
        site_id: ids,
        layer,
        thickness,
        stiffness: Stiffness::YoungsModulus,
        stiffness_values: e,
        poisson_ratio: nu,
        density: rho,
        chainage: None,
        damping: None,
    }
}

#[test]
fn a_table_follows_the_rules_of_the_file_and_names_rows() {
    let ids: Vec<String> = ["A", "A", "B"].map(String::from).to_vec();
    let nan = f64::NAN;
    let (e, rho) = ([30e6, 75e6, 75e6], [2000.0; 3]);
    let sites = from_columns(&table(
        &ids,
        &[1.0, 2.0, 1.0],
        &[2.0, nan, nan],
        &e,
        &[0.35, 0.4, 0.5],
        &rho,
    ))
    .unwrap();
    assert_eq!(sites.len(), 2);
    assert_eq!(sites[0].soil.as_ref().unwrap().layers().len(), 1);
    let b = sites[1].soil.as_ref().unwrap_err();
    assert!(b.contains("layer 1 (row 2): poisson_ratio = 0.5"), "{b}");
    let e3 = |layer: &[f64], nu: &[f64]| {
        format!(
            "{:#}",
            from_columns(&table(&ids, layer, &[2.0, nan, nan], &e, nu, &rho)).unwrap_err()
        )
    };
    let nu = [0.35, 0.4, 0.4];
    assert!(e3(&[1.0, 3.0, 1.0], &nu).contains("row 1, column layer: layer 3 follows layer 1"));
    assert!(e3(&[1.0, 1.5, 1.0], &nu).contains("row 1, column layer: 1.5 is not a layer number"));
    assert!(e3(&[1.0, 2.0, 1.0], &[0.35, nan, 0.4]).contains("row 1, column poisson_ratio: empty"));
    let short = format!(
        "{:#}",
        from_columns(&table(&ids, &[1.0], &[2.0, nan, nan], &e, &nu, &rho)).unwrap_err()
    );
    assert!(
        short.contains("column layer has 1 rows, column site_id 3"),
        "{short}"
    );
}

/// Found by fuzzing: `nan` parsed as a number and reached screening.csv as a chainage.
#[test]
fn a_chainage_that_is_not_finite_is_an_error() {
    let text = "site_id,chainage,layer,thickness,shear_wave_speed,poisson_ratio,density\n\
            a,nan,1,2.0,100.0,0.3,1800.0\n\
            a,,2,,200.0,0.3,1900.0\n";
    let e = parse(text.as_bytes()).unwrap_err().to_string();
    assert!(
        e.contains("line 2, column chainage: \"nan\" is not a number"),
        "{e}"
    );
}

#[test]
fn reads_sites_with_comments_and_chainage() {
    let text = "# two sites\nsite_id,chainage,layer,thickness,shear_wave_speed,poisson_ratio,density,damping\n\
                    A,100,1,2.0,80,0.35,2000,0.02\nA,,2,,150,0.4,2000,\n# next\nB,250,1,,200,0.3,1900,\n";
    let sites = parse_str(text).unwrap();
    assert_eq!(sites.len(), 2);
    assert_eq!(sites[0].chainage, Some(100.0));
    let p = sites[0].soil.as_ref().unwrap();
    assert_eq!(p.layers().len(), 1);
    assert!((p.layers()[0].material.shear_wave_speed() - 80.0).abs() < 1e-9);
    assert_eq!(p.layers()[0].material.damping, 0.02);
    assert_eq!(sites[1].soil.as_ref().unwrap().layers().len(), 0);
}

#[test]
fn bad_values_make_only_their_site_invalid() {
    let text = format!(
            "{HEADER}A,1,2,30e6,0.5,2000\nA,2,,75e6,0.4,2000\nB,1,2,30e6,0.35,2000\nB,2,4,40e6,0.35,2000\n\
             C,1,,75e6,0.4,2000\n"
        );
    let sites = parse_str(&text).unwrap();
    let a = sites[0].soil.as_ref().unwrap_err();
    assert!(a.contains("layer 1 (line 2): poisson_ratio = 0.5"), "{a}");
    let b = sites[1].soil.as_ref().unwrap_err();
    assert!(
        b.contains("no half-space") && b.contains("layer 2 (line 5)"),
        "{b}"
    );
    assert!(sites[2].soil.is_ok());
}

#[test]
fn malformed_files_name_line_and_column() {
    let e = error(&format!(
        "{HEADER}A,1,2,30e6,0.35,2000\nA,2,,75e6,0.4,2ooo\n"
    ));
    assert!(
        e.contains("line 3, column density: \"2ooo\" is not a number"),
        "{e}"
    );
    let e = error("site_id,layer,thickness,youngs_modulus,poisson_ratio\n");
    assert!(e.contains("line 1: missing column \"density\""), "{e}");
    let e = error("site_id,layer,thickness,youngs_modulus,poisson_ratio,density,colour\n");
    assert!(
        e.contains("line 1, column \"colour\": unknown column"),
        "{e}"
    );
    let e = error(&format!(
        "{HEADER}A,1,,75e6,0.4,2000\nB,1,,75e6,0.4,2000\nA,1,,75e6,0.4,2000\n"
    ));
    assert!(
        e.contains("line 4, column site_id") && e.contains("line 2"),
        "{e}"
    );
    let e = error(&format!(
        "{HEADER}A,1,2,30e6,0.35,2000\nA,3,,75e6,0.4,2000\n"
    ));
    assert!(
        e.contains("line 3, column layer: layer 3 follows layer 1"),
        "{e}"
    );
    let e = error(&format!("{HEADER}A,2,,75e6,0.4,2000\n"));
    assert!(e.contains("line 2, column layer"), "{e}");
    let e = error(&format!("{HEADER}A,1,,75e6,0.4\n"));
    assert!(e.contains("line 2: 5 fields, but the header has 6"), "{e}");
    let e = error(HEADER);
    assert!(e.contains("no sites"), "{e}");
}
