//! Rayleigh waves on a homogeneous half-space.

use crate::numerics::roots::brent;

/// Exact Rayleigh-wave speed ratio c_R / c_s for Poisson's ratio `nu` in [0, 0.5).
///
/// Root xi = (c_R / c_s)^2 in (0, 1) of the Rayleigh equation
/// (2 - xi)^2 = 4 sqrt(1 - xi) sqrt(1 - kappa xi), kappa = c_s^2 / c_p^2 = (1 - 2 nu) / (2 (1 - nu))
/// (e.g. Achenbach, *Wave Propagation in Elastic Solids*, 1973, §5.11). The approximation of
/// thesis eq. 2.3 (Viktorov) is [`rayleigh_speed_ratio_viktorov`].
pub fn rayleigh_speed_ratio(nu: f64) -> f64 {
    let kappa = (1.0 - 2.0 * nu) / (2.0 * (1.0 - nu));
    let f = |xi: f64| (2.0 - xi).powi(2) - 4.0 * ((1.0 - xi) * (1.0 - kappa * xi)).sqrt();
    // f(0.5) < 0 (c_R / c_s > 0.7 for nu >= 0) and f(1) = 1 > 0.
    let (a, b) = (0.5, 1.0);
    brent(f, a, b, f(a), f(b), 1e-15)
        .expect("the Rayleigh function changes sign on (0.5, 1) for 0 <= nu < 0.5")
        .sqrt()
}

/// Viktorov's approximation c_R / c_s = (0.87 + 1.12 nu) / (1 + nu), thesis eq. 2.3.
pub fn rayleigh_speed_ratio_viktorov(nu: f64) -> f64 {
    (0.87 + 1.12 * nu) / (1.0 + nu)
}
