//! Rayleigh modes of layered half-spaces.
//! - A homogeneous half-space has a flat curve at its exact c_R (any frequency).
//! - Two independent secular functions (scaled fast delta matrix, Buchen & Ben-Hador 1996; and
//!   compound-matrix propagation of the Aki & Richards first-order system) give the same modes
//!   to 1e-6 on a normally dispersive (Profile 3), an inversely dispersive (Ledsgård soil) and a
//!   deep 7-layer profile, up to frequencies where k * depth is far beyond the overflow limit of
//!   unscaled recursions (~700).
//! - Limits: low frequency -> c_R of the half-space; high frequency -> c_R of the top layer.

use crate::common;

use common::*;
use critvel_core::physics::soil::dispersion::{Compound, FastDelta, ModeSearch, SecularFunction};
use critvel_core::physics::soil::Profile;

fn modes(func: &dyn SecularFunction, f: f64, n: usize) -> Vec<f64> {
    ModeSearch {
        modes: n,
        ..Default::default()
    }
    .modes_at(func, f)
    .unwrap()
}

#[test]
fn homogeneous_half_space_is_flat_at_c_r() {
    let m = mat(75e6, 0.40, 2000.0);
    let p = Profile::half_space(m);
    let cr = m.rayleigh_wave_speed();
    for f in [0.5, 5.0, 50.0, 500.0] {
        let c = modes(&FastDelta::new(&p), f, 3);
        assert_eq!(c.len(), 1, "a half-space has one mode");
        assert!((c[0] / cr - 1.0).abs() < 1e-10, "{f} Hz: {} vs {cr}", c[0]);
        let c2 = modes(&Compound::new(&p), f, 1);
        assert!((c2[0] / cr - 1.0).abs() < 1e-10);
    }
    // A "layered" profile of identical layers is still a half-space.
    let same = layered(
        &[(2.0, 75e6, 0.40, 2000.0), (3.0, 75e6, 0.40, 2000.0)],
        (75e6, 0.40, 2000.0),
    );
    for f in [1.0, 20.0, 200.0] {
        let c = modes(&FastDelta::new(&same), f, 1);
        assert!((c[0] / cr - 1.0).abs() < 1e-9, "{f} Hz: {}", c[0]);
    }
}

fn assert_formulations_agree(p: &Profile, freqs: &[f64], n: usize) {
    let (a, b) = (FastDelta::new(p), Compound::new(p));
    for &f in freqs {
        let ca = modes(&a, f, n);
        let cb = modes(&b, f, n);
        assert_eq!(ca.len(), cb.len(), "{f} Hz: mode count {ca:?} vs {cb:?}");
        for (x, y) in ca.iter().zip(&cb) {
            assert!((x / y - 1.0).abs() < 1e-6, "{f} Hz: {ca:?} vs {cb:?}");
        }
    }
}

#[test]
fn formulations_agree_on_normally_dispersive_profile3() {
    assert_formulations_agree(&profile3(), &[0.5, 2.0, 5.0, 10.0, 20.0, 40.0, 80.0], 4);
}

#[test]
fn formulations_agree_on_inversely_dispersive_ledsgard() {
    assert_formulations_agree(&ledsgard_soil(), &[0.5, 2.0, 4.0, 8.0, 15.0, 30.0, 60.0], 4);
}

#[test]
fn formulations_agree_on_a_deep_profile_at_high_frequency() {
    // 7 layers, 20 m: at 400 Hz k * depth ~ 20 * 2 pi 400 / 100 ~ 500; at 2000 Hz ~ 2500.
    assert_formulations_agree(&seven_layers(), &[1.0, 10.0, 50.0, 400.0, 2000.0], 3);
}

#[test]
fn limits_are_the_half_space_and_top_layer_rayleigh_speeds() {
    let p = profile3();
    let f = FastDelta::new(&p);
    let top = p.layers()[0].material.rayleigh_wave_speed();
    let hs = p.half_space_material().rayleigh_wave_speed();
    let high = modes(&f, 2000.0, 1)[0];
    assert!((high / top - 1.0).abs() < 1e-6, "{high} vs {top}");
    let low = modes(&f, 0.01, 1)[0];
    assert!((low / hs - 1.0).abs() < 2e-3, "{low} vs {hs}");
}

#[test]
fn inversely_dispersive_fundamental_stays_the_lowest_root() {
    // Ledsgård: the soft organic clay (V_s ~ 40 m/s) under the crust. At high frequency the
    // fundamental mode is trapped in the soft layer and tends to its shear speed from above,
    // below the crust's Rayleigh speed; it must never be reported above a lower root.
    let p = ledsgard_soil();
    let f = FastDelta::new(&p);
    let vs_clay = p.layers()[1].material.shear_wave_speed();
    for fr in [20.0, 50.0, 100.0, 300.0] {
        let c = modes(&f, fr, 3);
        // Brute force: no sign change below the reported fundamental on a very fine grid.
        let omega = 2.0 * std::f64::consts::PI * fr;
        let (lo, _) = f.search_range();
        let mut c0 = 0.5 * lo;
        let mut v0 = f.value(c0, omega);
        while c0 < c[0] * (1.0 - 1e-9) {
            let c1 = (c0 * 1.0001).min(c[0] * (1.0 - 1e-9));
            let v1 = f.value(c1, omega);
            assert!(
                (v0 > 0.0) == (v1 > 0.0),
                "{fr} Hz: root near {c1} below fundamental {}",
                c[0]
            );
            c0 = c1;
            v0 = v1;
        }
        assert!(
            c[0] > vs_clay * 0.95,
            "{fr} Hz: {} vs clay V_s {vs_clay}",
            c[0]
        );
    }
}

#[test]
fn following_along_frequency_equals_full_scans() {
    for p in [profile3(), ledsgard_soil(), seven_layers()] {
        let f = FastDelta::new(&p);
        let search = ModeSearch::default();
        let grid: Vec<f64> = (0..120).map(|i| 0.5 + 0.5 * i as f64).collect();
        let curves = search.curves(&f, &grid).unwrap();
        for (i, &fr) in grid.iter().enumerate() {
            let scan = search.modes_at(&f, fr).unwrap();
            for (m, c) in scan.iter().enumerate() {
                let followed = curves[m][i].expect("mode found by scan is missing from curves");
                assert!(
                    (followed / c - 1.0).abs() < 1e-9,
                    "{fr} Hz mode {m}: {followed} vs {c}"
                );
            }
            assert!(curves.iter().skip(scan.len()).all(|mode| mode[i].is_none()));
        }
    }
}

#[test]
fn a_stiff_crust_over_a_soft_half_space_leaks_at_high_frequency() {
    // Crust V_s ~ 200 m/s over a half-space V_s ~ 78 m/s: at low frequency the fundamental mode
    // is trapped (c -> c_R of the half-space < V_s of the half-space); at high frequency it
    // tends to the crust's c_R > V_s of the half-space and leaks: no trapped mode, reported as
    // absent rather than as a wrong root.
    let p = layered(&[(2.0, 200e6, 0.3, 1900.0)], (30e6, 0.3, 1900.0));
    let f = FastDelta::new(&p);
    let hs = p.half_space_material();
    let low = modes(&f, 0.05, 3);
    assert_eq!(low.len(), 1);
    assert!(
        (low[0] / hs.rayleigh_wave_speed() - 1.0).abs() < 0.015,
        "{low:?}"
    );
    assert!(modes(&f, 200.0, 3).is_empty());
    let grid: Vec<f64> = (1..100).map(|i| 0.2 * i as f64).collect();
    let curves = ModeSearch::default().curves(&f, &grid).unwrap();
    let last = curves[0].iter().rposition(Option::is_some).unwrap();
    assert!(
        last > 0 && last < grid.len() - 1,
        "the fundamental mode leaks inside the grid"
    );
    assert!(curves[0][..=last].iter().all(Option::is_some));
}

/// A buried layer slower than the one above it (from a random-profile study): near 41 Hz its
/// channel wave and the next mode osculate, two roots 0.003 % apart, below the surface mode.
/// A sign-change scan with 0.1 % steps steps over the pair; the pair detection must not.
fn osculating_profile() -> Profile {
    layered(
        &[
            (
                5.982447273732798,
                57755839.790809065,
                0.31080861741891863,
                1615.252611510705,
            ),
            (
                5.568990921213702,
                60598534.79839494,
                0.36222557329439947,
                1631.7031504275656,
            ),
            (
                6.263816768759923,
                70564082.4493118,
                0.344345626752966,
                2283.6707203562396,
            ),
        ],
        (77984369.2088318, 0.3803973045342842, 2000.0),
    )
}

#[test]
fn close_root_pairs_are_not_stepped_over() {
    let p = osculating_profile();
    let (fd, cm) = (FastDelta::new(&p), Compound::new(&p));
    let fine = ModeSearch {
        modes: 3,
        scan_step: 2e-6,
        ..Default::default()
    };
    for fr in [41.16, 42.0, 43.5] {
        let reference = fine.modes_at(&cm, fr).unwrap();
        assert!(
            reference[1] / reference[0] - 1.0 < 1e-3,
            "{fr} Hz: a close pair {reference:?}"
        );
        let found = modes(&fd, fr, 3);
        assert_eq!(found.len(), 3, "{fr} Hz: {found:?} vs {reference:?}");
        for (x, y) in found.iter().zip(&reference) {
            assert!(
                (x / y - 1.0).abs() < 1e-8,
                "{fr} Hz: {found:?} vs {reference:?}"
            );
        }
    }
    // Following along a 0.3 Hz grid keeps the labels through the osculation.
    let grid: Vec<f64> = (0..40).map(|i| 35.0 + 0.3 * i as f64).collect();
    let curves = ModeSearch::default().curves(&fd, &grid).unwrap();
    for (i, &fr) in grid.iter().enumerate() {
        let reference = fine.modes_at(&fd, fr).unwrap();
        for (m, c) in reference.iter().enumerate() {
            let followed = curves[m][i].unwrap();
            assert!(
                (followed / c - 1.0).abs() < 1e-8,
                "{fr} Hz mode {m}: {followed} vs {c}"
            );
        }
    }
}

/// Profile 3's compound-matrix function, except that it is not a number within 1e-6 of
/// `root` (m/s): a secular function that breaks down beside a root, as an overflow would.
struct BrokenNear {
    inner: Compound,
    root: f64,
}

impl SecularFunction for BrokenNear {
    fn value(&self, c: f64, omega: f64) -> f64 {
        if (c / self.root - 1.0).abs() < 1e-6 {
            f64::NAN
        } else {
            self.inner.value(c, omega)
        }
    }

    fn profile(&self) -> &Profile {
        self.inner.profile()
    }
}

#[test]
fn a_root_that_cannot_be_refined_fails_the_search_as_a_numerical_failure() {
    use critvel_core::failure::{classify, Failure};
    use critvel_core::methods::dispersion::DispersionError;
    use critvel_core::physics::soil::dispersion::ModeError;

    let inner = Compound::new(&profile3());
    let root = modes(&inner, 10.0, 1)[0];
    let broken = BrokenNear { inner, root };
    let search = ModeSearch {
        modes: 1,
        ..Default::default()
    };
    // The scan brackets the root between two finite values; Brent's method then meets the
    // band where the function is not a number.
    let error = search.modes_at(&broken, 10.0).unwrap_err();
    assert!(
        matches!(error, ModeError::Refinement { frequency, .. } if frequency == 10.0),
        "{error:?}"
    );
    assert!(error.to_string().contains("10.0000 Hz"), "{error}");
    // Every front end reads it as a numerical failure (exit code 4, NumericalError), not as
    // bad input, also inside the method's error.
    assert_eq!(classify(&error), Some(Failure::Numerical));
    let method = DispersionError::Mode(error);
    assert_eq!(classify(&method), Some(Failure::Numerical));
}
