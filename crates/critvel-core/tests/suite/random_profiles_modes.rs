//! Mode search against brute force on random layered profiles: the followed curves and the
//! default scans must equal scans with a 0.002 % step (150 times finer than the default) at
//! every point. Half the profiles have stiffness increasing with depth (the thesis' §4.4
//! assumption), half random order (buried soft layers, channel waves, osculating modes).
//! The quick version runs in CI; `cargo test --release -- --ignored` runs the full check
//! (240 profiles x 200 frequencies, as recorded in docs/dispersion.md).

use crate::common;

use common::*;
use critvel_core::physics::soil::dispersion::{FastDelta, ModeSearch};
use critvel_core::physics::soil::Profile;

/// A small deterministic generator (64-bit LCG, Knuth's MMIX constants).
struct Lcg(u64);

impl Lcg {
    fn uniform(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
    fn normal(&mut self) -> f64 {
        let (a, b) = (self.uniform().max(1e-300), self.uniform());
        (-2.0 * a.ln()).sqrt() * (2.0 * std::f64::consts::PI * b).cos()
    }
}

/// 1-7 layers over a half-space, at most 20 m deep, E ~ N(65, 16.25) MPa (>= 15 MPa),
/// rho ~ N(2000, 200) kg/m3 (within 2.5 sd), nu ~ U(0.3, 0.4).
fn random_profile(r: &mut Lcg, sorted: bool) -> Profile {
    let n = 1 + (r.uniform() * 7.0) as usize;
    let mut e: Vec<f64> = (0..=n)
        .map(|_| (65e6 + 16.25e6 * r.normal()).max(15e6))
        .collect();
    if sorted {
        e.sort_by(f64::total_cmp);
    }
    let depth = n as f64 * 0.5 + r.uniform() * (20.0 - n as f64 * 0.5);
    let w: Vec<f64> = (0..n).map(|_| r.uniform()).collect();
    let total: f64 = w.iter().sum();
    let layers: Vec<(f64, f64, f64, f64)> = (0..n)
        .map(|i| {
            let rho = 2000.0 + 200.0 * r.normal().clamp(-2.5, 2.5);
            (
                (w[i] / total * depth).max(0.3),
                e[i],
                0.3 + 0.1 * r.uniform(),
                rho,
            )
        })
        .collect();
    layered(&layers, (e[n], 0.3 + 0.1 * r.uniform(), 2000.0))
}

fn check(profiles: usize, frequencies: usize) {
    let mut r = Lcg(987);
    let grid: Vec<f64> = (0..frequencies)
        .map(|i| 0.5 + 59.5 * i as f64 / (frequencies - 1) as f64)
        .collect();
    let fine = ModeSearch {
        modes: 3,
        scan_step: 2e-5,
        ..Default::default()
    };
    let search = ModeSearch::default();
    for p in 0..profiles {
        let profile = random_profile(&mut r, p % 2 == 0);
        let f = FastDelta::new(&profile);
        let curves = search.curves(&f, &grid).unwrap();
        for (i, &fr) in grid.iter().enumerate() {
            let reference = fine.modes_at(&f, fr).unwrap();
            let scanned = search.modes_at(&f, fr).unwrap();
            assert_eq!(
                scanned.len(),
                reference.len(),
                "profile {p}, {fr} Hz: {scanned:?} vs {reference:?}"
            );
            for (m, c) in reference.iter().enumerate() {
                let followed = curves[m][i].unwrap_or(f64::NAN);
                assert!(
                    (followed / c - 1.0).abs() < 1e-8,
                    "profile {p}, {fr} Hz, mode {m}: followed {followed} vs {c}"
                );
                assert!(
                    (scanned[m] / c - 1.0).abs() < 1e-8,
                    "profile {p}, {fr} Hz, mode {m}: scanned {} vs {c}",
                    scanned[m]
                );
            }
        }
    }
}

#[test]
fn quick_random_profiles_match_brute_force() {
    check(24, 40);
}

#[test]
#[ignore = "a few minutes: cargo test --release -- --ignored"]
fn all_random_profiles_match_brute_force() {
    check(240, 200);
}
