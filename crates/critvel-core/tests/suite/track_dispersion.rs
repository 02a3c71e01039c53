//! Closed-form track dispersion (roots in x = k1^4 of eq. 4.1 / 4.2 and of the bare beam)
//! against a direct evaluation of the dynamic-stiffness determinant: the determinant vanishes
//! at the closed-form root, changes sign across it, and a brute-force scan in k1 finds no other
//! real root. And the rail receptance H(k1, omega; k_eq) against an independent complex solve
//! of the directly assembled damped matrices, its Hermitian symmetry, its static limit, its
//! blow-up at the undamped dispersion roots, and its passivity.

use crate::common;

use common::*;
use critvel_core::physics::track::{BallastedTrack, BeamTrack, SlabTrack, Track};
use num_complex::Complex64 as C64;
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

/// A bare rail beam on a spring: cut-off sqrt(k_f / m) / (2 pi) = 29.06 Hz.
fn beam() -> BeamTrack {
    BeamTrack {
        rail_bending_stiffness: 12.9e6,
        rail_mass: 120.0,
        foundation_stiffness: 4e6,
    }
}

fn ballasted_of(t: Track) -> BallastedTrack {
    match t {
        Track::Ballasted(b) => b,
        _ => unreachable!(),
    }
}

fn slab_of(t: Track) -> SlabTrack {
    match t {
        Track::Slab(s) => s,
        _ => unreachable!(),
    }
}

/// Table 4.1 ballasted track with the Ledsgård ballast damping (Table 5.3, 0.061), a railpad
/// damper and a foundation spring.
fn damped_ballasted() -> BallastedTrack {
    BallastedTrack {
        ballast_damping: 0.061,
        foundation_stiffness: 3e7,
        ..ballasted_of(table41_ballasted())
    }
}

/// (k1 rad/m, omega rad/s, k_eq N/m per m): both signs of omega, below and above the first
/// ballast column resonance (kappa h_b = pi near 395 Hz), up to z = kappa h_b = 5.
fn points() -> Vec<(f64, f64, C64)> {
    vec![
        (0.3, 2.0 * PI * 10.0, C64::new(0.0, 0.0)),
        (1.2, -2.0 * PI * 25.0, C64::new(4e7, -1.5e7)),
        (0.05, 2.0 * PI * 3.0, C64::new(2e7, 5e6)),
        (2.5, 2.0 * PI * 80.0, C64::new(1e8, 3e7)),
        (0.8, -2.0 * PI * 150.0, C64::new(6e7, -2e7)),
        (4.0, 2.0 * PI * 400.0, C64::new(3e7, 1e7)),
        (6.0, -2.0 * PI * 630.0, C64::new(5e7, -1e7)),
    ]
}

/// u[0] of D u = (1, 0, ..., 0) by Gaussian elimination with partial pivoting: a solver that
/// shares nothing with the crate's condensed formulas.
/// The displacements under a unit load on the first row (the rail), by Gaussian elimination
/// with partial pivoting.
fn solve<const N: usize>(mut d: [[C64; N]; N]) -> [C64; N] {
    let mut rhs = [C64::new(0.0, 0.0); N];
    rhs[0] = C64::new(1.0, 0.0);
    for col in 0..N {
        let p = (col..N)
            .max_by(|&a, &b| d[a][col].norm().total_cmp(&d[b][col].norm()))
            .unwrap();
        d.swap(col, p);
        rhs.swap(col, p);
        let (top, below) = d.split_at_mut(col + 1);
        let pivot = &top[col];
        let r = rhs[col];
        for (row, rest) in below.iter_mut().enumerate() {
            let f = rest[col] / pivot[col];
            for (x, p) in rest.iter_mut().zip(pivot).skip(col) {
                *x -= f * p;
            }
            rhs[col + 1 + row] -= f * r;
        }
    }
    let mut u = [C64::new(0.0, 0.0); N];
    for row in (0..N).rev() {
        let mut acc = rhs[row];
        for j in row + 1..N {
            acc -= d[row][j] * u[j];
        }
        u[row] = acc / d[row][row];
    }
    u
}

/// Eq. 4.1 assembled as printed in the crate docs (with the (3,3) sign fixed), damped, with
/// complex trigonometry straight from the column's dynamic stiffness (omega != 0).
fn ballasted_matrix(t: &BallastedTrack, k1: f64, omega: f64, g: C64) -> [[C64; 3]; 3] {
    let kp = C64::new(t.railpad_stiffness, omega * t.railpad_damping);
    let e = t.ballast_youngs_modulus * C64::new(1.0, 2.0 * t.ballast_damping * omega.signum());
    let area = 2.0 * t.half_width * t.ballast_alpha;
    let kappa = omega / (e / t.ballast_density).sqrt();
    let kh = kappa * t.ballast_height;
    let kt = e * area * kappa * kh.cos() / kh.sin();
    let kc = e * area * kappa / kh.sin();
    let z = C64::new(0.0, 0.0);
    let w2 = omega * omega;
    [
        [
            t.rail_bending_stiffness * k1.powi(4) + kp - w2 * t.rail_mass,
            -kp,
            z,
        ],
        [-kp, kp + kt - w2 * t.sleeper_mass, -kc],
        [z, -kc, kt + t.foundation_stiffness + g],
    ]
}

fn slab_matrix(t: &SlabTrack, k1: f64, omega: f64, g: C64) -> [[C64; 2]; 2] {
    let kp = C64::new(t.railpad_stiffness, omega * t.railpad_damping);
    let w2 = omega * omega;
    let x = k1.powi(4);
    [
        [t.rail_bending_stiffness * x + kp - w2 * t.rail_mass, -kp],
        [
            -kp,
            t.slab_bending_stiffness * x + kp - w2 * t.slab_mass + t.foundation_stiffness + g,
        ],
    ]
}

fn rel_c(a: C64, b: C64) -> f64 {
    (a - b).norm() / b.norm()
}

#[test]
fn receptances_are_the_solution_of_the_assembled_matrix() {
    // Well-conditioned points (damped, off the dispersion roots): both solutions are within a
    // few hundred roundings of each other; 1e-10 leaves room for the conditioning. The rail
    // receptance is the rail's row of the solution under a unit rail load, the ground
    // receptance the ballast bottom's (3 x 3) or the slab's (2 x 2); a bare beam is its own
    // ground.
    let ballasted = [ballasted_of(table41_ballasted()), damped_ballasted()];
    let slab = SlabTrack {
        foundation_stiffness: 2e7,
        ..slab_of(table41_slab(0.35))
    };
    for (k1, omega, g) in points() {
        for b in &ballasted {
            let t = Track::Ballasted(b.clone());
            let u = solve(ballasted_matrix(b, k1, omega, g));
            for (h, h0) in [
                (t.rail_receptance(k1, omega, g), u[0]),
                (t.ground_receptance(k1, omega, g), u[2]),
            ] {
                assert!(
                    rel_c(h, h0) < 1e-10,
                    "ballasted ({k1}, {omega}, {g}): {h} vs {h0}"
                );
            }
        }
        let t = Track::Slab(slab.clone());
        let u = solve(slab_matrix(&slab, k1, omega, g));
        for (h, h0) in [
            (t.rail_receptance(k1, omega, g), u[0]),
            (t.ground_receptance(k1, omega, g), u[1]),
        ] {
            assert!(
                rel_c(h, h0) < 1e-10,
                "slab ({k1}, {omega}, {g}): {h} vs {h0}"
            );
        }
        let t = Track::Beam(beam());
        assert_eq!(
            t.ground_receptance(k1, omega, g),
            t.rail_receptance(k1, omega, g)
        );
    }
}

#[test]
fn receptance_is_hermitian() {
    // H(-k1, -omega, conj k_eq) = conj H(k1, omega, k_eq): every operation mirrors exactly, so
    // the two agree to the last bit; 1e-12 is the brief's bound.
    let tracks = [
        Track::Ballasted(damped_ballasted()),
        table41_ballasted(),
        table41_slab(0.3),
        Track::Beam(beam()),
    ];
    for t in &tracks {
        for (k1, omega, g) in points() {
            let h = t.rail_receptance(k1, omega, g);
            let hm = t.rail_receptance(-k1, -omega, g.conj());
            assert!(
                rel_c(hm, h.conj()) < 1e-12,
                "{t:?} ({k1}, {omega}): {hm} vs {h}"
            );
        }
        let h = t.rail_receptance(0.4, 0.0, C64::new(1e7, 0.0));
        let hm = t.rail_receptance(-0.4, -0.0, C64::new(1e7, 0.0));
        assert!(rel_c(hm, h.conj()) < 1e-12 && h.im == 0.0, "{h} {hm}");
    }
}

#[test]
fn ballasted_static_receptance_is_the_rail_on_series_springs() {
    // omega = 0: the rail on k_p, E_b A / h_b and k_f + k_eq in series, A = 2 b alpha; the
    // ballast damping does not act (sgn 0 = 0). The same value by other arithmetic: a few
    // roundings, 1e-14.
    let t = damped_ballasted();
    let ea = t.ballast_youngs_modulus * 2.0 * t.half_width * t.ballast_alpha;
    for g in [C64::new(0.0, 0.0), C64::new(2e7, 5e6), C64::new(5e8, -1e8)] {
        for k1 in [0.0_f64, 0.1, 0.7, 2.0] {
            let series = 1.0
                / (1.0 / t.railpad_stiffness
                    + t.ballast_height / ea
                    + 1.0 / (t.foundation_stiffness + g));
            let expected = 1.0 / (t.rail_bending_stiffness * k1.powi(4) + series);
            let track = Track::Ballasted(t.clone());
            let h = track.rail_receptance(k1, 0.0, g);
            assert!(
                rel_c(h, expected) < 1e-14,
                "k1 {k1}, {g}: {h} vs {expected}"
            );
            // omega -> 0+ (kappa h_b ~ 1e-6, the series branch): the same springs with the
            // hysteretic E_b (1 + 2 i xi_b) (discontinuous at omega = 0 by definition) and the
            // railpad k_p + i omega c_p; the inertia terms are O(omega^2 m / k) ~ 1e-10 of H.
            let omega = 1e-3;
            let ea_damped = ea * C64::new(1.0, 2.0 * t.ballast_damping);
            let kp = C64::new(t.railpad_stiffness, omega * t.railpad_damping);
            let series = 1.0
                / (1.0 / kp + t.ballast_height / ea_damped + 1.0 / (t.foundation_stiffness + g));
            let expected = 1.0 / (t.rail_bending_stiffness * k1.powi(4) + series);
            let h = track.rail_receptance(k1, omega, g);
            assert!(rel_c(h, expected) < 1e-8, "k1 {k1}, {g}: {h} vs {expected}");
        }
    }
    // No support at all: the free rail, 1 / (EI k1^4), no 0/0.
    let free = Track::Ballasted(ballasted_of(table41_ballasted()));
    let h = free.rail_receptance(0.5, 0.0, C64::new(0.0, 0.0));
    let expected = 1.0 / (12.9e6 * 0.5f64.powi(4));
    assert!((h.re / expected - 1.0).abs() < 1e-14 && h.im == 0.0, "{h}");
}

#[test]
fn beam_receptance_and_dispersion() {
    let b = beam();
    let t = Track::Beam(b.clone());
    for (k1, omega, g) in points() {
        let h = t.rail_receptance(k1, omega, g);
        let expected = 1.0
            / (b.rail_bending_stiffness * k1.powi(4) + b.foundation_stiffness
                - b.rail_mass * omega * omega
                + g);
        assert!(
            rel_c(h, expected) < 1e-14,
            "({k1}, {omega}): {h} vs {expected}"
        );
    }
    // Stop band below the cut-off, one branch above it.
    let fc = (b.foundation_stiffness / b.rail_mass).sqrt() / (2.0 * PI);
    assert_eq!(t.phase_velocities(0.99 * fc), [None, None]);
    assert_eq!(t.branch_count(), 1);
    for f in [1.01 * fc, 40.0, 100.0, 300.0] {
        let omega = 2.0 * PI * f;
        let c = t.phase_velocities(f)[0].unwrap();
        let k1 = omega / c;
        // The determinant EI k1^4 - m omega^2 + k_f vanishes to the rounding of its terms.
        let det = t.dynamic_stiffness_determinant(k1, omega);
        assert!(
            det.abs() < 1e-12 * b.rail_mass * omega * omega,
            "{f} Hz: {det}"
        );
    }
    check_track(&t, &[10.0, 1.01 * fc, 40.0, 100.0, 300.0]);
    assert!(b.validate().is_ok());
    let bad = BeamTrack {
        rail_mass: 0.0,
        ..beam()
    };
    assert_eq!(bad.validate().unwrap_err().name, "rail_mass");
}

#[test]
fn undamped_receptance_blows_up_at_the_dispersion_roots() {
    // No damping, no ground: at a real root of the undamped dispersion relation the rail
    // receptance is singular. The closed-form root is exact to a few roundings in k1^4, so H
    // there is many orders above H 1 % off the root; 1e6 is a wide margin.
    let ballasted = Track::Ballasted(BallastedTrack {
        railpad_damping: 0.0,
        ..ballasted_of(table41_ballasted())
    });
    let slab = Track::Slab(SlabTrack {
        railpad_damping: 0.0,
        ..slab_of(table41_slab(0.35))
    });
    let zero = C64::new(0.0, 0.0);
    for (t, freqs) in [
        (ballasted, vec![2.0, 10.0, 20.0, 60.0, 200.0]),
        (slab, vec![5.0, 20.0, 60.0, 400.0]),
        (Track::Beam(beam()), vec![40.0, 100.0]),
    ] {
        for f in freqs {
            let omega = 2.0 * PI * f;
            for c in t.phase_velocities(f).into_iter().flatten() {
                let k = omega / c;
                let h = t.rail_receptance(k, omega, zero).norm();
                let near = t
                    .rail_receptance(0.99 * k, omega, zero)
                    .norm()
                    .max(t.rail_receptance(1.01 * k, omega, zero).norm());
                assert!(h > 1e6 * near, "{t:?} {f} Hz: |H| {h} vs {near}");
                let det = t.dynamic_stiffness_determinant(k, omega);
                let scale = t.dynamic_stiffness_determinant(1.01 * k, omega).abs();
                assert!(det.abs() < 1e-6 * scale, "{f} Hz: det {det} vs {scale}");
            }
        }
    }
}

#[test]
fn damped_receptance_is_passive_and_finite() {
    // e^{i omega t}: a passive driving-point receptance has Im H <= 0 for omega > 0 (the load
    // does non-negative work). Damped tracks on a dissipative ground (Im k_eq >= 0).
    let tracks = [
        Track::Ballasted(damped_ballasted()),
        table41_slab(0.3),
        Track::Beam(beam()),
    ];
    for t in &tracks {
        for k1 in [0.01, 0.2, 0.9, 3.0, 20.0] {
            for f in [0.5, 5.0, 30.0, 120.0, 500.0, 2000.0] {
                let h = t.rail_receptance(k1, 2.0 * PI * f, C64::new(3e7, 1e6 * f));
                assert!(h.is_finite(), "{t:?} ({k1}, {f} Hz): {h}");
                assert!(h.im <= 1e-14 * h.norm(), "{t:?} ({k1}, {f} Hz): {h}");
            }
        }
    }
    // A heavily damped ballast at an absurd frequency (|Im kappa h_b| ~ 400): still finite.
    let t = Track::Ballasted(BallastedTrack {
        ballast_damping: 0.45,
        ..damped_ballasted()
    });
    let h = t.rail_receptance(1.0, 1e6, C64::new(0.0, 0.0));
    assert!(h.is_finite() && h.norm() > 0.0, "{h}");
}
