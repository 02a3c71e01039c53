use super::*;

fn darendeli(pi: f64, ocr: f64, stress: f64) -> ModulusCurve {
    ModulusCurve::darendeli(DarendeliInputs {
        plasticity_index: pi,
        ocr,
        mean_effective_stress: stress,
        frequency: DarendeliInputs::DEFAULT_FREQUENCY,
        cycles: DarendeliInputs::DEFAULT_CYCLES,
    })
    .unwrap()
}

#[test]
fn hyperbolic_is_one_half_at_the_reference_strain() {
    let c = ModulusCurve::hyperbolic(3e-4, None).unwrap();
    assert_eq!(c.g_ratio(3e-4), 0.5);
    assert_eq!(c.g_ratio(0.0), 1.0);
    assert!((c.g_ratio(9e-4) - 0.25).abs() < 1e-15);
    // xi = xi_min + (0.25 - xi_min)(1 - 0.5) with xi_min = 0.03: 0.14.
    assert!((c.damping(3e-4, 0.03) - 0.14).abs() < 1e-15);
    assert_eq!(c.damping(0.0, 0.03), 0.03);
    // A layer damping above xi_max stays constant instead of decreasing.
    let low = ModulusCurve::hyperbolic(3e-4, Some(0.02)).unwrap();
    assert_eq!(low.damping(1e-2, 0.03), 0.03);
    assert_eq!(
        ModulusCurve::hyperbolic(0.0, None).unwrap_err().name,
        "reference_strain"
    );
    assert_eq!(
        ModulusCurve::hyperbolic(3e-4, Some(5.0)).unwrap_err().name,
        "max_damping"
    );
}

#[test]
fn darendeli_sand_at_one_atmosphere_has_gamma_r_0_0352_percent() {
    // PI = 0, OCR = 1, sigma'_0 = 1 atm: gamma_r = phi_1 = 0.0352 % = 3.52e-4, where
    // G/G_max = 1 / (1 + 1^a) = 0.5 whatever a.
    let c = darendeli(0.0, 1.0, ATMOSPHERIC_PRESSURE);
    assert!((c.g_ratio(3.52e-4) - 0.5).abs() < 1e-12);
    // Ten times the strain: 1 / (1 + 10^0.919).
    assert!((c.g_ratio(3.52e-3) - 1.0 / (1.0 + 10f64.powf(0.919))).abs() < 1e-12);
    // Small strain: D -> D_min = phi_6 = 0.8005 % (f = 1 Hz: ln f = 0).
    assert!((c.damping(1e-9, 0.0) - 0.008005).abs() < 1e-6);
    assert!((c.damping(0.0, 0.07) - 0.008005).abs() < 1e-15);
    // At gamma_r, by hand: D_Masing,a=1 = (100/pi)(8 (1 - ln 2) - 2) = 14.4775 %;
    // a = 0.919: c1 = 1.02220, c2 = -0.0067618, c3 = 6.15195e-5;
    // D_Masing = 14.7989 - 1.41727 + 0.186674 = 13.5683 %; b = 0.6329 - 0.0057 ln 10;
    // D = 0.8005 + b 0.5^0.1 D_Masing.
    let d1 = 100.0 / std::f64::consts::PI * (8.0 * (1.0 - 2f64.ln()) - 2.0);
    assert!((d1 - 14.4775).abs() < 1e-4);
    let a = 0.919;
    let (c1, c2, c3) = (
        -1.1143 * a * a + 1.8618 * a + 0.2523,
        0.0805 * a * a - 0.0710 * a - 0.0095,
        -0.0005 * a * a + 0.0002 * a + 0.0003,
    );
    let d_masing = c1 * d1 + c2 * d1 * d1 + c3 * d1.powi(3);
    assert!((d_masing - 13.5683).abs() < 1e-3);
    let b = 0.6329 - 0.0057 * 10f64.ln();
    let expected = (0.8005 + b * 0.5f64.powf(0.1) * d_masing) / 100.0;
    assert!((c.damping(3.52e-4, 0.0) - expected).abs() < 1e-12);
    assert!((expected - 0.08646).abs() < 1e-4);
}

#[test]
fn darendeli_reference_strain_grows_with_plasticity_and_stress() {
    // PI = 50, OCR = 1, sigma' = 20 kPa: gamma_r = (0.0352 + 0.0010 * 50) (20e3/101325)^0.3483 %.
    let c = darendeli(50.0, 1.0, 20e3);
    let gamma_r = (0.0352 + 0.0010 * 50.0) * (20e3 / ATMOSPHERIC_PRESSURE).powf(0.3483) / 100.0;
    assert!((c.g_ratio(gamma_r) - 0.5).abs() < 1e-12);
    assert!(gamma_r > 3.52e-4);
    let e = ModulusCurve::darendeli(DarendeliInputs {
        plasticity_index: -1.0,
        ocr: 1.0,
        mean_effective_stress: 20e3,
        frequency: 1.0,
        cycles: 10.0,
    })
    .unwrap_err();
    assert_eq!(e.name, "plasticity_index");
    assert_eq!(
        e.to_string(),
        "plasticity_index = -1: must be a finite number >= 0"
    );
    let bad = |ocr: f64, stress: f64, f: f64, n: f64| {
        ModulusCurve::darendeli(DarendeliInputs {
            plasticity_index: 10.0,
            ocr,
            mean_effective_stress: stress,
            frequency: f,
            cycles: n,
        })
        .unwrap_err()
        .name
    };
    assert_eq!(bad(0.5, 1e5, 1.0, 10.0), "ocr");
    assert_eq!(bad(1.0, 0.0, 1.0, 10.0), "mean_effective_stress");
    assert_eq!(bad(1.0, 1e5, f64::NAN, 10.0), "frequency");
    assert_eq!(bad(1.0, 1e5, 0.01, 10.0), "frequency");
    assert_eq!(bad(1.0, 1e5, 1.0, 0.0), "cycles");
}

#[test]
fn masing_damping_of_the_hyperbola_matches_the_integrated_loop() {
    // Independent check: the Masing loop of tau = x / (1 + x) (G = gamma_r = 1) has
    // D = (1 / (4 pi)) (8 int_0^x tau - 4 tau x) / (tau x / 2), integrated by Simpson's rule.
    for x in [1e-3, 0.009_999, 0.010_001, 0.3, 1.0, 7.0, 100.0] {
        let n = 20_000;
        let h = x / f64::from(n);
        let tau = |g: f64| g / (1.0 + g);
        let area = (0..=n)
            .map(|i| {
                let w = if i == 0 || i == n {
                    1.0
                } else if i % 2 == 1 {
                    4.0
                } else {
                    2.0
                };
                w * tau(f64::from(i) * h)
            })
            .sum::<f64>()
            * h
            / 3.0;
        let t = tau(x);
        let loop_d = (8.0 * area - 4.0 * t * x) / (4.0 * std::f64::consts::PI * t * x / 2.0);
        let d = masing_damping_hyperbola(x);
        assert!((d - loop_d).abs() < 1e-9, "x = {x}: {d} vs {loop_d}");
    }
    // The series and the closed form agree at the switch.
    let closed =
        |x: f64| (4.0 * (1.0 + x) * (x - x.ln_1p()) / (x * x) - 2.0) / std::f64::consts::PI;
    assert!((masing_damping_hyperbola(0.009_999_9) - closed(0.009_999_9)).abs() < 1e-12);
}

#[test]
fn ishibashi_zhang_follows_its_closed_form() {
    // PI = 0, sigma'_m = 100 kPa, gamma = 1e-4, by hand:
    // K = 0.5 (1 + tanh(0.492 ln 1.02)), m - m0 = 0.272 (1 - tanh(0.4 ln 5.56)).
    let c = ModulusCurve::ishibashi_zhang(0.0, 100e3).unwrap();
    let k = 0.5 * (1.0 + (0.492 * 1.02f64.ln()).tanh());
    let m = 0.272 * (1.0 - (0.4 * 5.56f64.ln()).tanh());
    let g = k * 100f64.powf(m);
    assert!((c.g_ratio(1e-4) - g).abs() < 1e-12);
    let xi = 0.333 * (0.586 * g * g - 1.547 * g + 1.0);
    assert!((c.damping(1e-4, 0.5) - xi).abs() < 1e-12);
    // Plastic soil (n(PI) of the 15 < PI <= 70 branch) is less nonlinear than sand.
    let clay = ModulusCurve::ishibashi_zhang(50.0, 100e3).unwrap();
    assert!(clay.g_ratio(1e-4) > c.g_ratio(1e-4));
    // Small strain: capped at 1; large strain: decreasing towards 0.
    assert_eq!(c.g_ratio(1e-9), 1.0);
    assert_eq!(c.g_ratio(0.0), 1.0);
    assert!(c.g_ratio(1e-1) < 0.05);
    assert_eq!(
        ModulusCurve::ishibashi_zhang(f64::NAN, 1e5)
            .unwrap_err()
            .name,
        "plasticity_index"
    );
}

#[test]
fn table_interpolates_in_log_strain() {
    let c = ModulusCurve::table(
        &[(1e-6, 1.0), (1e-4, 0.8), (1e-2, 0.2)],
        Some(&[(1e-6, 0.02), (1e-2, 0.2)]),
    )
    .unwrap();
    // 1e-5 is half-way between 1e-6 and 1e-4 in log10: (1.0 + 0.8) / 2.
    assert!((c.g_ratio(1e-5) - 0.9).abs() < 1e-12);
    assert!((c.g_ratio(1e-3) - 0.5).abs() < 1e-12);
    // 1e-4 is half-way in log10 between the damping points 1e-6 and 1e-2.
    assert!((c.damping(1e-4, 0.5) - 0.11).abs() < 1e-12);
    // Constant outside the table.
    assert_eq!(c.g_ratio(1e-8), 1.0);
    assert_eq!(c.g_ratio(0.0), 1.0);
    assert_eq!(c.g_ratio(1.0), 0.2);
    assert_eq!(c.damping(1.0, 0.0), 0.2);
    assert_eq!(c.damping(1e-9, 0.0), 0.02);
    // Without damping points, the layer keeps its own damping.
    let plain = ModulusCurve::table(&[(1e-4, 0.9)], None).unwrap();
    assert_eq!(plain.damping(1e-3, 0.07), 0.07);
    assert_eq!(plain.g_ratio(1e-2), 0.9);
}

#[test]
fn bad_tables_are_rejected_naming_the_point() {
    let g = |points: &[(f64, f64)]| ModulusCurve::table(points, None).unwrap_err();
    let e = g(&[(1e-6, 1.0), (1e-4, 0.7), (1e-3, 0.8)]);
    assert_eq!(e.name, "g_ratio[3]");
    assert!(e.requirement.contains("must not increase"), "{e}");
    assert_eq!(g(&[(1e-6, 1.0), (1e-6, 0.9)]).name, "g_ratio[2]");
    assert_eq!(g(&[(1e-4, 1.0), (1e-5, 0.9)]).name, "g_ratio[2]");
    let e = g(&[(0.0, 1.0)]);
    assert_eq!((e.name.as_str(), e.value), ("g_ratio[1]", 0.0));
    assert_eq!(g(&[(-1e-4, 1.0)]).name, "g_ratio[1]");
    assert_eq!(g(&[(1e-6, 1.0), (1e-4, 0.0)]).name, "g_ratio[2]");
    assert_eq!(g(&[(1e-6, 1.5)]).name, "g_ratio[1]");
    assert_eq!(g(&[(1e-6, 1.0), (1e-4, f64::NAN)]).name, "g_ratio[2]");
    assert_eq!(g(&[(f64::NAN, 1.0)]).name, "g_ratio[1]");
    assert_eq!(g(&[]).name, "g_ratio");
    let d = |points: &[(f64, f64)]| ModulusCurve::table(&[(1e-6, 1.0)], Some(points)).unwrap_err();
    assert_eq!(d(&[(1e-6, 0.05), (1e-4, 0.03)]).name, "damping_ratio[2]");
    let e = d(&[(1e-6, 5.0)]);
    assert_eq!(e.name, "damping_ratio[1]");
    assert!(e.requirement.contains("not percent"), "{e}");
    assert_eq!(d(&[(1e-6, -0.01)]).name, "damping_ratio[1]");
    assert_eq!(d(&[(1e-6, 0.01), (1e-7, 0.02)]).name, "damping_ratio[2]");
}
