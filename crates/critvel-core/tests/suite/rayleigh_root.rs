//! Exact Rayleigh-wave speed of a homogeneous half-space (the root of the Rayleigh equation,
//! e.g. Achenbach 1973 §5.11, tabulated in docs/validation.md), and Viktorov's approximation
//! (thesis eq. 2.3) within its stated 0.5 %.

use critvel_core::physics::soil::rayleigh::{rayleigh_speed_ratio, rayleigh_speed_ratio_viktorov};

const TABLE: [(f64, f64); 5] = [
    (0.00, 0.87403),
    (0.25, 0.91940),
    (0.35, 0.93501),
    (0.40, 0.94220),
    (0.498, 0.95507),
];

#[test]
fn exact_root_matches_the_table_to_1e_5() {
    for (nu, expected) in TABLE {
        let r = rayleigh_speed_ratio(nu);
        assert!((r - expected).abs() < 1e-5, "nu = {nu}: {r} vs {expected}");
    }
}

#[test]
fn nu_quarter_has_the_closed_form_root() {
    // nu = 1/4: xi = 2 - 2/sqrt(3) (Rayleigh 1885), c_R/c_s = 0.919402...
    let exact = (2.0 - 2.0 / 3f64.sqrt()).sqrt();
    assert!((rayleigh_speed_ratio(0.25) - exact).abs() < 1e-12);
}

#[test]
fn viktorov_is_within_half_a_percent() {
    for (nu, expected) in TABLE {
        let v = rayleigh_speed_ratio_viktorov(nu);
        assert!((v / expected - 1.0).abs() < 5e-3, "nu = {nu}: {v}");
    }
}
