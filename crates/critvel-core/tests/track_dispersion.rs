//! Closed-form track dispersion (roots in x = k1^4 of eq. 4.1 / 4.2) against a direct
//! evaluation of the dynamic-stiffness determinant: the determinant vanishes at the closed-form
//! root, changes sign across it, and a brute-force scan in k1 finds no other real root.

mod common;

use common::*;
use critvel_core::physics::track::Track;
use std::f64::consts::PI;

fn check_track(track: &Track, freqs: &[f64]) {
    for &f in freqs {
        let omega = 2.0 * PI * f;
        let roots = track.phase_velocities(f);
        let expected: Vec<f64> = roots.iter().flatten().map(|c| omega / c).collect();
        // Brute-force scan of the determinant on a fine log grid of k1.
        let mut found = Vec::new();
        let (mut k0, mut d0) = (1e-4, track.dynamic_stiffness_determinant(1e-4, omega));
        while k0 < 50.0 {
            let k1 = k0 * 1.0005;
            let d1 = track.dynamic_stiffness_determinant(k1, omega);
            if (d0 > 0.0) != (d1 > 0.0) {
                found.push(0.5 * (k0 + k1));
            }
            k0 = k1;
            d0 = d1;
        }
        assert_eq!(
            found.len(),
            expected.len(),
            "{f} Hz: scan {found:?} vs closed form {expected:?}"
        );
        for k in &expected {
            assert!(
                found.iter().any(|s| (s / k - 1.0).abs() < 5e-4),
                "{f} Hz: {k} not in {found:?}"
            );
            // The determinant is ~0 at the root relative to its size nearby.
            let d = track.dynamic_stiffness_determinant(*k, omega);
            let scale = track.dynamic_stiffness_determinant(k * 1.01, omega).abs();
            assert!(d.abs() < 1e-6 * scale, "{f} Hz: det {d} vs {scale}");
        }
    }
}

#[test]
fn ballasted_closed_form_matches_determinant() {
    check_track(
        &table41_ballasted(),
        &[1.0, 5.0, 10.0, 20.0, 40.0, 60.0, 100.0],
    );
}

#[test]
fn slab_closed_form_matches_determinant() {
    check_track(&table41_slab(0.35), &[1.0, 5.0, 10.0, 20.0, 60.0, 400.0]);
}

#[test]
fn slab_has_a_second_branch_above_the_railpad_cut_off() {
    // Rail and slab as two masses on the pad: cut-off at omega^2 = k_p (m_r + m_s) / (m_r m_s).
    let t = table41_slab(0.35);
    let ms: f64 = 2500.0 * 2.5 * 0.35;
    let fc = (500e6 * (120.0 + ms) / (120.0 * ms)).sqrt() / (2.0 * PI);
    assert!(t.phase_velocities(fc * 0.99)[1].is_none());
    assert!(t.phase_velocities(fc * 1.01)[1].is_some());
}

#[test]
fn ballasted_low_frequency_limit_is_a_free_beam_with_the_total_mass() {
    // Uncoupled track: omega -> 0 gives EI k1^4 = omega^2 (m_r + m_s + m_ballast).
    let t = table41_ballasted();
    let f = 0.05;
    let omega = 2.0 * PI * f;
    let m = 120.0 + 490.0 + 1700.0 * 0.35 * 2.5 * 0.5;
    let c_beam = omega / (omega * omega * m / 12.9e6).powf(0.25);
    let c = t.phase_velocities(f)[0].unwrap();
    assert!((c / c_beam - 1.0).abs() < 1e-4, "{c} vs {c_beam}");
}
