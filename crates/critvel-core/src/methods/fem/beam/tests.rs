use super::*;
use crate::analytical::{winkler_critical_speed, winkler_undamped_daf};

const EI: f64 = 12.9e6;
const MASS: f64 = 610.0;
const K: f64 = 40e6;

/// Peak deflection under a load P moving at `speed` over a 200 m beam on a Winkler bed
/// (2 % of the critical damping 2 sqrt(k m)), the load ramped in smoothly over 0.5 s from
/// x = 40 m; the peak is read between x = 110 and 150 m, where the response is steady (free
/// waves of the bed decay in 1 / (0.02 sqrt(k / m)) = 0.2 s).
fn moving_peak(speed: f64) -> f64 {
    let c = 0.02 * 2.0 * (K * MASS).sqrt();
    let mut beam = RailBeam::new(1000, 0.2, EI, MASS, K, c, 0.9).unwrap();
    let p = 100e3;
    let mut peak: f64 = 0.0;
    loop {
        let t = beam.time();
        let x = 40.0 + speed * t;
        if x > 150.0 {
            break;
        }
        let r = (t / 0.5).min(1.0);
        beam.step(&[(x, p * r * r * (3.0 - 2.0 * r))]);
        if x > 110.0 {
            let i = (x / 0.2).round() as usize;
            let window = &beam.deflections()[i - 10..i + 10];
            peak = window.iter().fold(peak, |a, &b| a.max(b));
        }
    }
    peak
}

#[test]
fn moving_load_on_a_winkler_beam_matches_the_closed_forms() {
    // Static: P / (8 EI beta^3), beta = (k / 4 EI)^(1/4); undamped DAF 1 / sqrt(1 - a^2)
    // (2 % damping changes it by well under 1 % below a = 0.6).
    let beta = (K / (4.0 * EI)).powf(0.25);
    let exact = 100e3 / (8.0 * EI * beta.powi(3));
    let c_cr = winkler_critical_speed(K, EI, MASS);
    let slow = moving_peak(40.0);
    let daf_slow = winkler_undamped_daf(40.0 / c_cr);
    eprintln!("40 m/s: {slow:.5e} vs {:.5e}", exact * daf_slow);
    assert!(
        (slow / (exact * daf_slow) - 1.0).abs() < 0.005,
        "{slow} vs {}",
        exact * daf_slow
    );
    let fast = moving_peak(0.5 * c_cr);
    let expected = exact * winkler_undamped_daf(0.5);
    eprintln!("0.5 c_cr: {fast:.5e} vs {expected:.5e}");
    assert!((fast / expected - 1.0).abs() < 0.01, "{fast} vs {expected}");
}

/// The lumped mass of each DOF (w, theta per node; kg, kg m2) and the stiffness of the
/// whole `beam` (the bed at every node, free ends; N/m, N, N m), 2 (n + 1) square,
/// row-major, assembled here independently of `max_eigenvalue`.
fn assembled(beam: &RailBeam) -> (Vec<f64>, Vec<f64>) {
    let n = beam.w.len();
    let dofs = 2 * n;
    let (mw, mt) = beam.nodal_mass();
    let share = |i: usize| if i == 0 || i == n - 1 { 0.5 } else { 1.0 };
    let mass: Vec<f64> = (0..dofs)
        .map(|d| share(d / 2) * if d % 2 == 0 { mw } else { mt })
        .collect();
    let mut k = vec![0.0; dofs * dofs];
    let ke = beam.element_stiffness();
    for e in 0..n - 1 {
        for r in 0..4 {
            for c in 0..4 {
                k[(2 * e + r) * dofs + 2 * e + c] += ke[r][c];
            }
        }
    }
    for i in 0..n {
        k[2 * i * dofs + 2 * i] += share(i) * beam.k_node;
    }
    (mass, k)
}

/// The largest eigenvalue of M^-1 K of the whole `beam` (rad2/s2), from the assembled
/// matrices by Jacobi on the dense M^-1/2 K M^-1/2 (exact to about 1e-12, not below).
fn assembled_max_eigenvalue(beam: &RailBeam) -> f64 {
    let (mass, k) = assembled(beam);
    largest_generalized_eigenvalue_bound(&k, &mass)
}

/// The largest ||u||_M (u = (w, theta), the lumped mass norm) over `steps` free steps of
/// `beam` at step `dt` from a rough initial deflection (every mode excited, at rest), over
/// the initial one. Below the limit it is at most 1 / sqrt(1 - dt^2 omega_max^2 / 4): each
/// mode of a central-difference run started at rest is a cos((n + 1/2) theta) /
/// cos(theta / 2) with cos theta = 1 - dt^2 omega^2 / 2, and cos^2(theta / 2) = 1 - dt^2
/// omega^2 / 4 is smallest for the highest mode. NaN or infinity counts as growth.
fn free_growth(beam: &RailBeam, dt: f64, steps: usize) -> f64 {
    let mut b = beam.clone();
    b.dt = dt;
    for (i, w) in b.w.iter_mut().enumerate() {
        *w = 1e-3 * (((i * 7919) % 11) as f64 - 5.0);
    }
    let (mass, _) = assembled(beam);
    let norm = |b: &RailBeam| {
        let s: f64 = (0..b.w.len())
            .map(|i| mass[2 * i] * b.w[i].powi(2) + mass[2 * i + 1] * b.th[i].powi(2))
            .sum();
        if s.is_finite() {
            s.sqrt()
        } else {
            f64::INFINITY
        }
    };
    let u0 = norm(&b);
    let mut largest: f64 = 0.0;
    for _ in 0..steps {
        b.step(&[]);
        largest = largest.max(norm(&b));
    }
    largest / u0
}

#[test]
fn stable_step_is_the_element_bound_below_the_beams_own_limit() {
    let h = 0.1;
    let beam = RailBeam::new(10, h, EI, MASS, K, 0.0, 1.0).unwrap();
    let (stable, dt) = beam.time_steps();
    assert_eq!(stable, dt);
    // The element bound in closed form: the element's highest mode is antisymmetric
    // (w1 = -w2, theta1 = theta2); with e = EI / (m h^4) and the bed's k / m on the
    // deflections, M^-1 K there is [[48 e + k/m, 24 e h], [936 e / h, 468 e]] (lumped
    // m h / 2, m h^3 / 78), whose larger eigenvalue is omega_e^2 (516 e without the bed).
    let e = EI / (MASS * h.powi(4));
    let (trace, det) = (516.0 * e + K / MASS, 468.0 * e * K / MASS);
    let omega_e = (0.5 * trace + (0.25 * trace * trace - det).sqrt()).sqrt();
    let bound = 2.0 / omega_e;
    // Jacobi is exact to rounding, and the safe margin (1e-12 of ||A||_F <= sqrt 2 omega_e^2
    // here, two eigenvalues being zero) puts the step at most 1e-12 below, never above.
    eprintln!("element step {stable:.15e} s, closed form {bound:.15e} s");
    assert!(
        stable <= bound && stable >= bound * (1.0 - 2e-12),
        "{stable} vs the element bound {bound}"
    );
    // Below the assembled beam's own limit 2 / omega_max (Irons: an element's largest
    // eigenfrequency bounds the mesh's), and not far below it: measured 0.96 here. The
    // floor 1/sqrt(2) holds for any beam of equal elements: the element's top mode put on
    // one element of the beam (zero elsewhere) has at least the element's strain energy
    // and at most twice its lumped mass (shared nodes), so its Rayleigh quotient gives
    // omega_max^2 >= omega_e^2 / 2. A bound with the wrong masses or stiffness fails one
    // side (the old test's rough 312 EI / (m h^4) reads 1.34 here).
    let limit = 2.0 / assembled_max_eigenvalue(&beam).sqrt();
    eprintln!(
        "stable step {stable:.5e} s, beam's limit {limit:.5e} s: {:.4}",
        stable / limit
    );
    assert!(stable <= limit, "{stable} above the beam's limit {limit}");
    assert!(
        stable >= 0.7 * limit,
        "{stable} far below the limit {limit}"
    );
    // And the limit is the scheme's (no element bound is exact for an assembled beam, so
    // this is checked at the beam's exact limit): 1 % below it free vibration stays within
    // 1 / sqrt(1 - 0.99^2) = 7.09 of its start (`free_growth`), at the stable step within
    // 1 / sqrt(1 - (stable / limit)^2); 1 % above it the highest mode grows by
    // |z| = (b + sqrt(b^2 - 4)) / 2 = 1.327 a step (b = 4 x 1.01^2 - 2), 1e36 in 300.
    let ceiling = |s: f64| 1.0 / (1.0 - s * s).sqrt();
    let bounded = free_growth(&beam, 0.99 * limit, 20_000);
    let at_stable = free_growth(&beam, stable, 20_000);
    let grows = free_growth(&beam, 1.01 * limit, 300);
    eprintln!(
            "growth of ||u||_M: {bounded:.4} at 0.99 (ceiling {:.4}), {at_stable:.4} at the stable step (ceiling {:.4}), {grows:.3e} at 1.01",
            ceiling(0.99),
            ceiling(stable / limit)
        );
    assert!(
        bounded <= ceiling(0.99),
        "unstable below the limit: {bounded}"
    );
    assert!(at_stable <= ceiling(stable / limit), "{at_stable}");
    assert!(grows > 1e6, "stable above the limit: {grows}");
    assert!(RailBeam::new(10, 0.1, EI, MASS, K, 0.0, 1.5).is_err());
}

#[test]
fn damping_and_springs_at_the_nodes_shorten_the_step_as_eq_6_5_says() {
    // W = omega_e^2 + 2 k_s / (m h) + k_s / M, R = (c h + 2 c_s) / (m h) + c_s / M (rad/s):
    // dt = 2 / sqrt W (sqrt(1 + xi^2) - xi), xi = R / (2 sqrt W).
    let (h, c, ks, cs) = (0.15, 2.0e5, 1.2e8, 5.0e4);
    let plain = RailBeam::new(20, h, EI, MASS, 0.0, 0.0, 1.0).unwrap();
    let mut beam = RailBeam::new(20, h, EI, MASS, 0.0, c, 1.0).unwrap();
    let w2 = 4.0 / plain.time_steps().0.powi(2);
    let support = 300.0;
    let expect = |k: f64, damping: f64| {
        let w = (w2 + 2.0 * k / (MASS * h) + k / support).sqrt();
        let xi = ((c * h + 2.0 * damping) / (MASS * h) + damping / support) / (2.0 * w);
        2.0 / w * ((1.0 + xi * xi).sqrt() - xi)
    };
    let close = |a: f64, b: f64| (a / b - 1.0).abs() < 1e-12;
    assert!(close(beam.time_steps().0, expect(0.0, 0.0)));
    beam.support_nodes(ks, cs, (ks / support, cs / support), 0.9);
    let (stable, dt) = beam.time_steps();
    assert!(
        close(stable, expect(ks, cs)),
        "{stable} vs {}",
        expect(ks, cs)
    );
    assert!(close(dt, 0.9 * stable));
    assert!(stable < plain.time_steps().0);
}
