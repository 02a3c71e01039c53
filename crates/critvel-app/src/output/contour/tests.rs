use super::*;

/// A unique path in the temp directory.
fn temp(name: &str) -> std::path::PathBuf {
    std::env::temp_dir().join(format!("critvel-contour-{}-{name}", std::process::id()))
}

/// A graded grid (fine near x = 0 and y = 0) and a field like the ground response to a
/// moving load: a Gaussian bump under the load with a trailing, decaying wave in a cone.
fn field() -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let mut x: Vec<f64> = (0..=125)
        .map(|k| {
            let s = k as f64 / 125.0;
            120.0 * s.powf(1.3)
        })
        .collect();
    let neg: Vec<f64> = x[1..].iter().map(|v| -v).rev().collect();
    x.splice(0..0, neg);
    let y: Vec<f64> = (0..=60)
        .map(|k| 40.0 * (k as f64 / 60.0).powf(1.4))
        .collect();
    let mut v = Vec::with_capacity(x.len() * y.len());
    for &yj in &y {
        for &xi in &x {
            let bump = 2.5 * (-(xi * xi + yj * yj) / 60.0).exp();
            // A cone trailing the load (x < 0): waves along x + 1.6 |y|.
            let s = -xi - 1.6 * yj;
            let wave = if s > 0.0 {
                -1.4 * (s / 6.0).sin() * (-s / 60.0).exp() * (-yj / 40.0).exp()
            } else {
                0.0
            };
            v.push(bump + wave);
        }
    }
    (x, y, v)
}

fn plot<'a>(x: &'a [f64], y: &'a [f64], v: &'a [f64]) -> Contour<'a> {
    Contour {
        title: "Ground surface displacement, train at 0.9 of the critical speed".into(),
        x_label: "distance along the track (m)".into(),
        y_label: "distance from the track centre (m)".into(),
        colorbar_label: "vertical displacement, downward (mm)".into(),
        x,
        y,
        values: v,
        mirror: true,
        markers: [-20.0, -17.5, -2.5, 0.0, 2.5, 5.0, 22.5, 25.0]
            .iter()
            .enumerate()
            .map(|(k, &p)| (p, 0.0, format!("{}", k + 1)))
            .collect(),
    }
}

#[test]
fn writes_png_and_svg_of_a_graded_field() {
    let (x, y, v) = field();
    let (png, svg) = (temp("bump.png"), temp("bump.svg"));
    let t = std::time::Instant::now();
    plot(&x, &y, &v).write(&png, &svg).unwrap();
    eprintln!(
        "contour: {} x {} cells in {:?}",
        x.len() - 1,
        y.len() - 1,
        t.elapsed()
    );
    let png_len = std::fs::metadata(&png).unwrap().len();
    let svg_text = std::fs::read_to_string(&svg).unwrap();
    assert!(png_len > 20_000, "PNG is only {png_len} bytes");
    assert!(
        svg_text.len() > 100_000,
        "SVG is only {} bytes",
        svg_text.len()
    );
    assert!(svg_text.contains("<rect"));
    assert!(svg_text.contains("vertical displacement, downward (mm)"));
    if std::env::var_os("CRITVEL_KEEP_PLOTS").is_none() {
        let _ = std::fs::remove_file(&png);
        let _ = std::fs::remove_file(&svg);
    }
}

#[test]
fn all_zero_field_and_unmirrored_grid_draw() {
    let x = [0.0, 1.0, 3.0];
    let y = [-2.0, 0.0, 0.5];
    let v = [0.0; 9];
    let c = Contour {
        title: "zero".into(),
        x_label: "x".into(),
        y_label: "y".into(),
        colorbar_label: "v".into(),
        x: &x,
        y: &y,
        values: &v,
        mirror: false,
        markers: vec![(10.0, 0.0, "outside".into())],
    };
    assert_eq!(c.limit(), 1.0);
    let (png, svg) = (temp("zero.png"), temp("zero.svg"));
    c.write(&png, &svg).unwrap();
    let _ = std::fs::remove_file(&png);
    let _ = std::fs::remove_file(&svg);
}

#[test]
fn coarse_cells_are_split_into_bilinear_subcells() {
    let x = [-10.0, -2.0, 0.0, 5.0, 20.0];
    let y = [0.0, 1.0, 4.0, 10.0];
    let v: Vec<f64> = y
        .iter()
        .flat_map(|&yj| x.iter().map(move |&xi: &f64| (xi / 10.0) - yj / 20.0))
        .collect();
    let c = Contour {
        title: "coarse".into(),
        x_label: "x (m)".into(),
        y_label: "y (m)".into(),
        colorbar_label: "value (-)".into(),
        x: &x,
        y: &y,
        values: &v,
        mirror: false,
        markers: vec![(0.0, 0.0, "load".into())],
    };
    // 100 px per m along x, 50 along y: a 15 m cell splits into MAX_SUB subcells.
    let patches = c.patches(100.0, 50.0, c.limit());
    assert!(patches.len() > 4 * 3 * 4, "{} patches", patches.len());
    let (png, svg) = (temp("coarse.png"), temp("coarse.svg"));
    c.write(&png, &svg).unwrap();
    if std::env::var_os("CRITVEL_KEEP_PLOTS").is_none() {
        let _ = std::fs::remove_file(&png);
        let _ = std::fs::remove_file(&svg);
    }
}

#[test]
fn colour_map_is_white_at_zero_red_above_blue_below() {
    assert_eq!(diverging(0.0), RGBColor(255, 255, 255));
    let RGBColor(r, g, b) = diverging(1.0);
    assert!(r >= 150 && g <= 30 && b <= 40, "+max: {r} {g} {b}");
    let RGBColor(r, g, b) = diverging(-1.0);
    assert!(b >= 120 && r <= 30 && g <= 60, "-max: {r} {g} {b}");
    // Clamped beyond the limits; lighter towards zero on both sides.
    assert_eq!(diverging(3.0), diverging(1.0));
    assert_eq!(diverging(-3.0), diverging(-1.0));
    let RGBColor(_, g_half, _) = diverging(0.5);
    let RGBColor(r_half, _, _) = diverging(-0.5);
    assert!(g_half > 100 && r_half > 100);
}

#[test]
fn bad_input_is_an_error_naming_the_problem() {
    let (x, y, v) = field();
    let mut c = plot(&x, &y, &v[1..]);
    let (png, svg) = (temp("bad.png"), temp("bad.svg"));
    let e = c.write(&png, &svg).unwrap_err().to_string();
    assert!(e.contains("values for a grid of"), "{e}");
    assert!(!png.exists() && !svg.exists());

    let mut nan = v.clone();
    nan[x.len() + 3] = f64::NAN;
    c.values = &nan;
    let e = c.write(&png, &svg).unwrap_err().to_string();
    assert!(
        e.contains("i = 3, j = 1") && e.contains("not finite"),
        "{e}"
    );

    let one = [0.0];
    c.values = &v;
    c.y = &one;
    let e = c.write(&png, &svg).unwrap_err().to_string();
    assert!(e.contains("at least 2 grid nodes"), "{e}");

    let back = [0.0, 2.0, 1.0];
    c.y = &back;
    let e = c.write(&png, &svg).unwrap_err().to_string();
    assert!(e.contains("increase strictly"), "{e}");
}

#[test]
fn ticks_are_round() {
    let (t, d) = nice_ticks(-40.0, 40.0, 9);
    assert_eq!(
        t,
        vec![-40.0, -30.0, -20.0, -10.0, 0.0, 10.0, 20.0, 30.0, 40.0]
    );
    assert_eq!(d, 0);
    let (t, d) = nice_ticks(-0.0123, 0.0123, 9);
    assert_eq!(d, 3);
    assert_eq!(t.len(), 5);
    assert_eq!(fmt_tick(t[0], d), "-0.010");
    assert_eq!(fmt_tick(-1e-12, 2), "0.00");
}
