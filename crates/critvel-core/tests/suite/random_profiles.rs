//! The random-profile generator of thesis §4.4: distributions within sampling error, the
//! constraints always hold, and the profiles depend on the seed only (not on the thread count).

use critvel_core::methods::study::random_profiles::{ProfileDistribution, Rejection};
use critvel_core::methods::study::statistics::summarize;

#[test]
fn constraints_always_hold() {
    let d = ProfileDistribution::default();
    let samples = d.generate(2000, 42).unwrap();
    for s in &samples {
        let p = &s.profile;
        assert!((1..=7).contains(&p.layers().len()));
        assert!(p.depth() <= 20.0 + 1e-9, "depth {}", p.depth());
        assert!(p.layers().iter().all(|l| l.thickness >= 0.5 - 1e-12));
        let mats: Vec<_> = p.materials().collect();
        for w in mats.windows(2) {
            assert!(
                w[1].youngs_modulus >= w[0].youngs_modulus,
                "stiffness increases with depth"
            );
            assert!(w[1].shear_wave_speed() >= w[0].shear_wave_speed());
        }
        assert!(mats
            .iter()
            .all(|m| (0.30..=0.40).contains(&m.poisson_ratio)));
        assert!(mats
            .iter()
            .all(|m| m.youngs_modulus >= 10e6 && (1400.0..=2600.0).contains(&m.density)));
    }
    // Layer counts uniform in 1..=7 before rejection: every count occurs.
    for n in 1..=7 {
        assert!(
            samples.iter().any(|s| s.profile.layers().len() == n),
            "{n} layers never drawn"
        );
    }
}

#[test]
fn distributions_match_the_thesis_within_sampling_error() {
    let samples = ProfileDistribution::default().generate(3000, 7).unwrap();
    let e: Vec<f64> = samples
        .iter()
        .flat_map(|s| {
            s.profile
                .materials()
                .map(|m| m.youngs_modulus)
                .collect::<Vec<_>>()
        })
        .collect();
    let rho: Vec<f64> = samples
        .iter()
        .flat_map(|s| s.profile.materials().map(|m| m.density).collect::<Vec<_>>())
        .collect();
    let nu: Vec<f64> = samples
        .iter()
        .flat_map(|s| {
            s.profile
                .materials()
                .map(|m| m.poisson_ratio)
                .collect::<Vec<_>>()
        })
        .collect();
    let (se, sr, sn) = (
        summarize(&e).unwrap(),
        summarize(&rho).unwrap(),
        summarize(&nu).unwrap(),
    );
    // Rejecting profiles whose V_s falls with depth favours lighter upper layers and a wider
    // spread of moduli; the shifts stay within a few per cent of the thesis' parameters.
    assert!((se.mean / 65e6 - 1.0).abs() < 0.03, "E mean {}", se.mean);
    assert!((se.sd / 16.25e6 - 1.0).abs() < 0.15, "E sd {}", se.sd);
    assert!(
        (sr.mean / 2000.0 - 1.0).abs() < 0.02,
        "rho mean {}",
        sr.mean
    );
    assert!((sr.sd / 200.0 - 1.0).abs() < 0.15, "rho sd {}", sr.sd);
    // nu uniform on [0.30, 0.40]: mean 0.35, sd 0.1 / sqrt(12) = 0.02887; n ~ 15 000.
    assert!(
        (sn.mean - 0.35).abs() < 4.0 * 0.02887 / (nu.len() as f64).sqrt(),
        "nu mean {}",
        sn.mean
    );
    assert!((sn.sd / 0.02887 - 1.0).abs() < 0.03, "nu sd {}", sn.sd);
    let rejected: usize = samples.iter().map(|s| s.rejected.len()).sum();
    assert!(
        rejected > 0
            && samples
                .iter()
                .flat_map(|s| &s.rejected)
                .any(|r| *r == Rejection::ShearSpeedFalls)
    );
}

#[test]
fn same_seed_same_profiles_on_any_thread_count_and_a_new_seed_changes_them() {
    let d = ProfileDistribution::default();
    let one = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap()
        .install(|| d.generate(300, 42).unwrap());
    let two = rayon::ThreadPoolBuilder::new()
        .num_threads(2)
        .build()
        .unwrap()
        .install(|| d.generate(300, 42).unwrap());
    assert_eq!(one, two);
    assert_eq!(one, d.generate(300, 42).unwrap());
    assert_ne!(one, d.generate(300, 43).unwrap());
}
