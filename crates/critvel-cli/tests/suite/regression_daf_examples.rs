//! Regression, not validation: every shipped `critvel daf` example runs through the binary and
//! gives the numbers its header and docs/validation.md state, which are the program's own
//! output (the speed grid's peak, the settlements), pinned so that an unintended change shows.
//! Where the thesis gives a number (ch. 5, Table 4.2) the test says how far this model is
//! from it; the validations against closed forms and the 3D method are tests/suite/daf.rs and
//! tests/suite/crosscheck.rs. A deliberate change of the model updates the pins here, with the
//! reason in the commit.
//!
//! Tolerances: a peak speed is a point of the example's speed grid and must be that point
//! exactly; displacements within 2 % (far above platform noise, well below any change of the
//! model); a difference of two settlements within 2 % of their sum (2 % on each); dispersion
//! speeds within 0.01 m/s (the printed precision).

use crate::common;

use std::path::Path;
use std::sync::OnceLock;

use common::*;
use serde_json::Value;

/// One speed of peaks.csv: speed (m/s), largest settlement and largest rise (m), DAF.
#[derive(Clone, Copy, Debug)]
struct Peak {
    speed: f64,
    max_downward: f64,
    max_upward: f64,
    daf: f64,
}

/// One run of an example: summary.json and peaks.csv.
struct Daf {
    name: String,
    summary: Value,
    peaks: Vec<Peak>,
}

impl Daf {
    fn num(&self, key: &str) -> f64 {
        self.summary[key]
            .as_f64()
            .unwrap_or_else(|| panic!("{}: summary.json has no number {key}", self.name))
    }

    /// The row of peaks.csv at `speed` (on the example's grid).
    fn at(&self, speed: f64) -> Peak {
        *self
            .peaks
            .iter()
            .find(|p| (p.speed - speed).abs() < 1e-9)
            .unwrap_or_else(|| panic!("{}: no speed {speed} in peaks.csv", self.name))
    }
}

fn read_peaks(path: &Path) -> Vec<Peak> {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    assert_eq!(
        lines.next().unwrap(),
        "speed,max_downward,max_upward,daf",
        "{}",
        path.display()
    );
    lines
        .map(|line| {
            let f: Vec<f64> = line
                .split(',')
                .map(|x| x.parse().unwrap_or_else(|e| panic!("{line}: {e}")))
                .collect();
            assert_eq!(f.len(), 4, "{line}");
            Peak {
                speed: f[0],
                max_downward: f[1],
                max_upward: f[2],
                daf: f[3],
            }
        })
        .collect()
}

/// Runs `critvel daf examples/NAME.toml --json --out <scratch>`: exit 0, stdout only the
/// summary, summary.json and peaks.csv written and consistent with it.
fn run(name: &str) -> Daf {
    let out = scratch(&format!("daf-example-{name}"));
    let case = format!("examples/{name}.toml");
    let o = critvel(&["daf", &case, "--json", "--out", out.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(0), "{name}: {}", stderr(&o));
    let text = stdout(&o);
    let printed: Value = serde_json::from_str(&text)
        .unwrap_or_else(|e| panic!("{name}: stdout is not only JSON ({e}): {text}"));
    let summary: Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    for key in [
        "speed_of_max_downward",
        "max_downward",
        "speed_of_max_upward",
        "max_upward",
        "quasi_static_max_downward",
        "dispersion_critical_speed",
    ] {
        assert_eq!(printed[key], summary[key], "{name}: {key}");
    }
    let peaks = read_peaks(&out.join("peaks.csv"));
    let daf = Daf {
        name: name.to_string(),
        summary,
        peaks,
    };
    let n = daf.summary["daf"].as_array().unwrap().len();
    assert_eq!(daf.peaks.len(), n, "{name}: one row per speed");
    // The CSV rows (7 significant digits) agree with the summary's extremes.
    let top = daf.at(daf.num("speed_of_max_downward"));
    near(top.max_downward, daf.num("max_downward"), 1e-5, name);
    assert!(
        daf.peaks.iter().all(|p| p.max_downward <= top.max_downward),
        "{name}: the peak speed is the largest row"
    );
    daf
}

/// examples/ledsgard.toml, run once for all the tests that compare with it.
fn ledsgard() -> &'static Daf {
    static RUN: OnceLock<Daf> = OnceLock::new();
    RUN.get_or_init(|| run("ledsgard"))
}

/// `got` within the relative tolerance `rel` of `want`.
fn near(got: f64, want: f64, rel: f64, what: &str) {
    assert!(
        (got - want).abs() <= rel * want.abs(),
        "{what}: {got} is not within {} % of {want}",
        rel * 100.0
    );
}

/// A peak speed on the speed grid: exactly `want`.
fn on_grid(got: f64, want: f64, what: &str) {
    assert!((got - want).abs() < 1e-9, "{what}: {got} m/s, not {want}");
}

const MM: f64 = 1e-3;
/// Displacements: 2 %.
const DISP: f64 = 0.02;
/// Dispersion-method speeds: 0.01 m/s.
const DISPERSION: f64 = 0.01;

fn dispersion(d: &Daf, want: f64) {
    let got = d.num("dispersion_critical_speed");
    assert!(
        (got - want).abs() <= DISPERSION,
        "{}: dispersion critical speed {got}, not {want}",
        d.name
    );
}

/// `a - b` (settlements, m) within 2 % of `a + b` of `want` (mm).
fn difference(a: f64, b: f64, want_mm: f64, what: &str) {
    let d = a - b;
    assert!(
        (d - want_mm * MM).abs() <= DISP * (a + b),
        "{what}: {} mm less, not {want_mm} mm",
        d / MM
    );
}

#[test]
fn ledsgard_peaks_at_56_9_m_s() {
    let d = ledsgard();
    assert_eq!(d.summary["train"]["axles"], 20);
    on_grid(
        d.num("speed_of_max_downward"),
        56.9,
        "speed of max downward",
    );
    near(d.num("max_downward"), 13.80 * MM, DISP, "max downward");
    on_grid(d.num("speed_of_max_upward"), 56.0, "speed of max upward");
    near(d.num("max_upward"), 4.04 * MM, DISP, "max upward");
    near(
        d.num("quasi_static_max_downward"),
        5.43 * MM,
        DISP,
        "quasi-static",
    );
    dispersion(d, 62.88);
    // Thesis: quasi-static up to about 44 m/s (DAF 1.24 at 44.4 m/s, 1.29 at 46 m/s).
    for p in d.peaks.iter().filter(|p| p.speed <= 44.4) {
        assert!(p.daf < 1.25, "DAF {} at {} m/s", p.daf, p.speed);
    }
    assert!(d.at(46.0).daf > 1.25, "DAF {} at 46 m/s", d.at(46.0).daf);
    // Thesis: the settlement decreases again by 70 m/s (observed 0.63 of the peak).
    let ratio = d.at(70.0).max_downward / d.num("max_downward");
    assert!(ratio < 0.7, "settlement at 70 m/s is {ratio} of the peak");
}

#[test]
fn ledsgard_slab_settles_less_without_uplift() {
    let slab = run("ledsgard-slab");
    let ballasted = ledsgard();
    // Thesis fig. 5.7: 2.6 mm less at 51.4 m/s, 5.2 mm less at 56.9 m/s; ours 3.8 and 8.3 mm.
    for (speed, want) in [(51.4, 3.76), (56.9, 8.29)] {
        let (a, b) = (ballasted.at(speed), slab.at(speed));
        difference(
            a.max_downward,
            b.max_downward,
            want,
            &format!("slab at {speed} m/s"),
        );
    }
    near(
        slab.at(56.9).max_downward,
        5.51 * MM,
        DISP,
        "slab at 56.9 m/s",
    );
    // Uplift nearly removed (observed: still below rest, -0.02 mm).
    let up = slab.at(56.9).max_upward;
    assert!(up < 0.1 * MM, "slab uplift {up} m at 56.9 m/s");
    // The peak moves up the speed grid.
    on_grid(slab.num("speed_of_max_downward"), 70.0, "slab peak speed");
    near(
        slab.num("max_downward"),
        6.67 * MM,
        DISP,
        "slab max downward",
    );
    dispersion(&slab, 70.76);
}

#[test]
fn ledsgard_improved_clay_cuts_the_settlement() {
    let clay = run("ledsgard-improved-clay");
    let ballasted = ledsgard();
    // Thesis figs. 5.9-5.10: about 9 mm less at 56.7 m/s, uplift almost removed.
    let (a, b) = (ballasted.at(56.7), clay.at(56.7));
    difference(
        a.max_downward,
        b.max_downward,
        8.54,
        "improved clay at 56.7 m/s",
    );
    near(b.max_downward, 5.22 * MM, DISP, "improved clay at 56.7 m/s");
    assert!(b.max_upward < 0.1 * MM, "uplift {} m", b.max_upward);
    on_grid(
        clay.num("speed_of_max_downward"),
        70.0,
        "improved clay peak speed",
    );
    near(
        clay.num("max_downward"),
        7.69 * MM,
        DISP,
        "improved clay max downward",
    );
    dispersion(&clay, 74.13);
}

#[test]
fn ledsgard_long_carriages_keep_the_critical_speed() {
    let long = run("ledsgard-long-carriages");
    let ballasted = ledsgard();
    // Thesis figs. 5.12-5.13: the critical speed unchanged at 56 m/s.
    let (s, s0) = (
        long.num("speed_of_max_downward"),
        ballasted.num("speed_of_max_downward"),
    );
    assert!(
        (s - s0).abs() <= 1.0,
        "long carriages {s} m/s, X2000 {s0} m/s"
    );
    on_grid(s, 56.9, "long carriages peak speed");
    near(
        long.num("max_downward"),
        13.81 * MM,
        DISP,
        "long carriages max downward",
    );
    assert_eq!(long.summary["train"]["axles"], 20);
}

#[test]
fn ledsgard_reversed_peaks_at_56_m_s() {
    let d = run("ledsgard-reversed");
    assert_eq!(d.summary["train"]["axles"], 20);
    // The thesis (figs. 5.14-5.15) finds the largest settlement at 51 m/s; this model at
    // 56 m/s, a known difference (docs/validation.md). Pinned so that a change shows.
    on_grid(d.num("speed_of_max_downward"), 56.0, "reversed peak speed");
    near(
        d.num("max_downward"),
        11.35 * MM,
        DISP,
        "reversed max downward",
    );
}

#[test]
fn ledsgard_eql_peaks_where_the_readme_says() {
    // README.md: 20.5 mm at 36 m/s, a second peak of 17.3 mm at 54.5 m/s (generic Darendeli
    // curves, R = 0.2; docs/validation.md says why these curves are too nonlinear for the site:
    // the thesis and the field peak at about 56 m/s). Pinned so that a change shows.
    let d = run("ledsgard-eql");
    on_grid(d.num("speed_of_max_downward"), 36.0, "eql peak speed");
    near(d.num("max_downward"), 20.5 * MM, DISP, "eql max downward");
    let second = d
        .peaks
        .iter()
        .filter(|p| p.speed > 45.0)
        .fold(d.at(46.0), |a, &b| {
            if b.max_downward > a.max_downward {
                b
            } else {
                a
            }
        });
    on_grid(second.speed, 54.5, "eql second peak speed");
    near(second.max_downward, 17.3 * MM, DISP, "eql second peak");
}

#[test]
fn ledsgard_reduced_moduli_lower_the_peak_speed() {
    let d = run("ledsgard-reduced-moduli");
    let s = d.num("speed_of_max_downward");
    let s0 = ledsgard().num("speed_of_max_downward");
    assert!(s < s0, "reduced moduli {s} m/s, not below {s0} m/s");
    on_grid(s, 50.0, "reduced moduli peak speed");
    near(
        d.num("max_downward"),
        16.99 * MM,
        DISP,
        "reduced moduli max downward",
    );
    // The DAF is relative to the unreduced soil: the same quasi-static settlement.
    near(
        d.num("quasi_static_max_downward"),
        ledsgard().num("quasi_static_max_downward"),
        1e-9,
        "quasi-static",
    );
}

#[test]
fn profile3_slab_daf_peak() {
    let d = run("profile3-daf-slab");
    // Thesis Table 4.2 (slab 0.3 m): 2.5D 85.79 m/s.
    on_grid(
        d.num("speed_of_max_downward"),
        86.0,
        "slab 0.3 m peak speed",
    );
    near(
        d.num("max_downward"),
        1.290 * MM,
        DISP,
        "slab 0.3 m max downward",
    );
    dispersion(&d, 94.75);
}

#[test]
fn profile3_slab_045_daf_peak() {
    let d = run("profile3-daf-slab-045");
    // Thesis Table 4.2 (slab 0.45 m): 2.5D 92.50 m/s. The grid's 92 and 94 m/s are close
    // (1.0295 and 1.0299 mm); far apart compared with platform noise.
    on_grid(
        d.num("speed_of_max_downward"),
        94.0,
        "slab 0.45 m peak speed",
    );
    near(
        d.num("max_downward"),
        1.030 * MM,
        DISP,
        "slab 0.45 m max downward",
    );
    dispersion(&d, 99.56);
}

#[test]
fn profile3_ballasted_daf_peak() {
    // The slow one (about 10-14 s on 2 cores): only the two speeds.
    let d = run("profile3-daf-ballasted");
    // Thesis Table 4.2: 2.5D 74.61 m/s, dispersion 78.31 m/s; ours 78 m/s and 78.22 m/s.
    let s = d.num("speed_of_max_downward");
    assert!((s - 78.0).abs() <= 2.0, "ballasted peak speed {s} m/s");
    near(
        d.num("dispersion_critical_speed"),
        78.22,
        1e-3,
        "ballasted dispersion speed",
    );
}

#[test]
fn winkler_beam_peaks_at_the_closed_form_critical_speed() {
    let d = run("winkler-beam");
    // examples/winkler-beam.toml: EI 12.9e6 N m2, m 610 kg/m, k 40e6 N/m2, P 100 kN.
    let (ei, m, k, p) = (12.9e6_f64, 610.0_f64, 40e6_f64, 100e3_f64);
    let critical = (2.0 * (k * ei).sqrt() / m).sqrt(); // 272.9 m/s
    near(
        d.num("dispersion_critical_speed"),
        critical,
        1e-4,
        "dispersion speed",
    );
    on_grid(d.num("speed_of_max_downward"), 273.0, "Winkler peak speed");
    near(
        d.num("speed_of_max_downward"),
        critical,
        0.005,
        "Winkler peak speed",
    );
    // Static deflection under one load, P beta / (2 k), beta = (k / (4 EI))^(1/4).
    let beta = (k / (4.0 * ei)).powf(0.25);
    near(
        d.num("quasi_static_max_downward"),
        p * beta / (2.0 * k),
        DISP,
        "Winkler static deflection",
    );
    near(
        d.num("max_downward"),
        4.43 * MM,
        DISP,
        "Winkler max downward",
    );
}

#[test]
fn crosscheck_cases_give_the_numbers_docs_validation_compares_with_fem() {
    // docs/validation.md: the X2000 power car at 19 m/s; `critvel fem` on the same files gives
    // 3.769 mm (one track model, -2.7 %) and 3.105 mm (each method's own, -29 %).
    for (name, want) in [
        ("ledsgard-crosscheck", 3.875),
        ("ledsgard-crosscheck-embedded", 4.378),
    ] {
        let d = run(name);
        near(d.at(19.0).max_downward, want * MM, DISP, name);
    }
}
