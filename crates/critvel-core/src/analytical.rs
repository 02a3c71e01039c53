//! Closed-form solutions used as independent references by the tests and by
//! `docs/validation.md`: the homogeneous half-space's surface Green's function and
//! its static limit, Boussinesq's point-load settlement, the uniform disk, and the beam on a
//! Winkler foundation under a moving load. Units SI; a downward load and displacement are
//! positive.

use num_complex::Complex64 as C64;

use crate::numerics::principal_decaying;
use crate::physics::soil::Material;

/// Vertical surface displacement of a homogeneous (damped) half-space under a unit vertical
/// surface point load, in the wavenumber-frequency domain (m / N x m^2), for the radial
/// wavenumber `k` (rad/m) and angular frequency `omega` (rad/s) (Lamb's problem):
///
/// u_zz = -k_s^2 nu_p / (G [(2 k^2 - k_s^2)^2 - 4 k^2 nu_p nu_s]),
/// nu_p = sqrt(k^2 - k_p^2), nu_s = sqrt(k^2 - k_s^2), k_s = omega / c_s, k_p = omega / c_p,
///
/// with the complex moduli of [`Material::damped_lame`] and the branches Re nu >= 0 (decaying with
/// depth). Singular at the Rayleigh pole k = omega / c_R when undamped; for omega -> 0 it tends
/// to [`half_space_static_green`].
pub fn half_space_surface_green(material: &Material, k: f64, omega: f64) -> C64 {
    if omega == 0.0 {
        return C64::new(half_space_static_green(material, k), 0.0);
    }
    let (lambda, mu) = material.damped_lame(omega);
    let rho = material.density;
    let ks2 = rho * omega * omega / mu;
    let kp2 = rho * omega * omega / (lambda + 2.0 * mu);
    let k2 = C64::new(k * k, 0.0);
    let nu_p = principal_decaying(k2 - kp2);
    let nu_s = principal_decaying(k2 - ks2);
    // The Rayleigh function R = (2k^2 - k_s^2)^2 - 4 k^2 nu_p nu_s. At low frequency its O(k^4)
    // terms cancel (R is O(omega^2)); there it is rationalised so that they cancel exactly:
    // R = [(2x - s)^4 - 16 x^2 (x - p)(x - s)] / [(2x - s)^2 + 4 x nu_p nu_s], x = k^2,
    // s = k_s^2, p = k_p^2 (the denominator has no zero for s << x).
    let (x, s, p) = (k2, ks2, kp2);
    let rayleigh = if s.norm() < 0.01 * k * k {
        let numerator = 16.0 * x.powi(3) * (p - s) + 8.0 * x * x * s * (3.0 * s - 2.0 * p)
            - 8.0 * x * s.powi(3)
            + s.powi(4);
        numerator / ((2.0 * x - s).powi(2) + 4.0 * x * nu_p * nu_s)
    } else {
        (2.0 * x - s).powi(2) - 4.0 * x * nu_p * nu_s
    };
    -ks2 * nu_p / (mu * rayleigh)
}

/// Static limit of [`half_space_surface_green`]: (1 - nu) / (G k) (m / N x m^2).
pub fn half_space_static_green(material: &Material, k: f64) -> f64 {
    (1.0 - material.poisson_ratio) / (material.shear_modulus() * k)
}

/// The static field at depth `z` (m) of a homogeneous half-space under a unit vertical
/// surface point load, in the radial-wavenumber domain (the Hankel transforms of Boussinesq's
/// displacements): (v_r, u_z, dv_r/dz, du_z/dz) with u_r = i v_r for a wave e^{-i k r} (see
/// [`crate::physics::soil::thin_layer::DepthResponse`]),
///
/// u_z = [2 (1 - nu) + k z] e^{-kz} / (2 G k),   v_r = -[(1 - 2 nu) - k z] e^{-kz} / (2 G k),
///
/// which satisfy Navier's equations, a traction-free surface in shear and sigma_zz = -1 at
/// z = 0 (substitute: the x and z equations reduce to mu - (lambda + mu)(1 - 2 nu) = 0).
pub fn half_space_static_green_at_depth(
    material: &Material,
    k: f64,
    z: f64,
) -> (f64, f64, f64, f64) {
    let nu = material.poisson_ratio;
    let g2 = 2.0 * material.shear_modulus();
    let e = (-k * z).exp();
    let vertical = (2.0 * (1.0 - nu) + k * z) * e / (g2 * k);
    let radial = -((1.0 - 2.0 * nu) - k * z) * e / (g2 * k);
    let vertical_slope = -((1.0 - 2.0 * nu) + k * z) * e / g2;
    let radial_slope = (2.0 * (1.0 - nu) - k * z) * e / g2;
    (radial, vertical, radial_slope, vertical_slope)
}

/// Boussinesq: static surface settlement at distance `r` (m) from a vertical point load `p`
/// (N) on a homogeneous half-space, P (1 - nu) / (2 pi G r) (m). It is the inverse Hankel
/// transform (1 / 2 pi) int_0^inf u(k) J0(k r) k dk of [`half_space_static_green`].
pub fn boussinesq_settlement(material: &Material, p: f64, r: f64) -> f64 {
    p * (1.0 - material.poisson_ratio) / (2.0 * std::f64::consts::PI * material.shear_modulus() * r)
}

/// Static settlement of the centre of a uniform pressure `q` (Pa) on a disk of radius `a` (m):
/// 2 q a (1 - nu^2) / E (m).
pub fn uniform_disk_centre_settlement(material: &Material, q: f64, a: f64) -> f64 {
    2.0 * q * a * (1.0 - material.poisson_ratio.powi(2)) / material.youngs_modulus
}

/// Vertical stress (Pa, compression positive) at depth `z` (m, > 0) under the corner of a
/// uniform pressure `q` (Pa) on an `a` x `b` rectangle (m) at the surface of a homogeneous
/// half-space: Boussinesq's point-load stress 3 P z^3 / (2 pi R^5) integrated over the
/// rectangle (Holl 1940, as tabulated by Poulos & Davis 1974), independent of the elastic
/// constants,
///
/// q / (2 pi) [atan(a b / (z R3)) + a b z / R3 (1 / R1^2 + 1 / R2^2)],
///
/// R1^2 = a^2 + z^2, R2^2 = b^2 + z^2, R3^2 = a^2 + b^2 + z^2. Under any point of the
/// rectangle the stress is the sum over the four rectangles it divides it into.
pub fn rectangle_corner_vertical_stress(q: f64, a: f64, b: f64, z: f64) -> f64 {
    let (r1, r2) = (a * a + z * z, b * b + z * z);
    let r3 = (a * a + b * b + z * z).sqrt();
    q / (2.0 * std::f64::consts::PI)
        * ((a * b / (z * r3)).atan() + a * b * z / r3 * (1.0 / r1 + 1.0 / r2))
}

/// Critical speed of an Euler beam (bending stiffness `ei`, N m2; mass `m`, kg/m) on a Winkler
/// foundation of stiffness `k` (N/m per m): sqrt(2 sqrt(k EI) / m) (m/s), the minimum phase
/// velocity of its free waves.
pub fn winkler_critical_speed(k: f64, ei: f64, m: f64) -> f64 {
    (2.0 * (k * ei).sqrt() / m).sqrt()
}

/// Peak deflection of the undamped beam on a Winkler foundation under a constant moving load,
/// relative to the static peak: 1 / sqrt(1 - a^2) for a = speed / critical speed < 1.
pub fn winkler_undamped_daf(speed_ratio: f64) -> f64 {
    1.0 / (1.0 - speed_ratio * speed_ratio).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn soil(damping: f64) -> Material {
        Material::new(75e6, 0.40, 2000.0, damping).unwrap()
    }

    #[test]
    fn static_limit_and_rayleigh_pole() {
        let m = soil(0.0);
        for k in [0.05, 0.5, 3.0] {
            let low = half_space_surface_green(&m, k, 1e-4 * k * m.shear_wave_speed());
            let st = half_space_static_green(&m, k);
            assert!(
                (low.re / st - 1.0).abs() < 1e-6 && low.im.abs() < 1e-9 * st,
                "{k}: {low} vs {st}"
            );
        }
        // The denominator vanishes at k = omega / c_R: |u| grows without bound.
        let omega = 2.0 * std::f64::consts::PI * 10.0;
        let kr = omega / m.rayleigh_wave_speed();
        let near = half_space_surface_green(&m, kr * (1.0 + 1e-7), omega).norm();
        let away = half_space_surface_green(&m, kr * 1.2, omega).norm();
        assert!(near > 1e4 * away, "{near} vs {away}");
    }

    #[test]
    fn hermitian_symmetry_with_hysteretic_damping() {
        // u(-k, -omega) = conj u(k, omega): the function depends on k^2, and the damping sign
        // follows sgn omega.
        let m = soil(0.05);
        for (k, w) in [(0.3, 20.0), (1.0, 60.0), (2.0, 5.0)] {
            let u = half_space_surface_green(&m, k, w);
            let v = half_space_surface_green(&m, -k, -w);
            assert!((u.conj() - v).norm() < 1e-12 * u.norm(), "{u} vs {v}");
            assert!(u.im.abs() > 0.0, "damping makes the response complex");
        }
    }

    #[test]
    fn the_rectangle_stress_is_the_integral_of_boussinesq_point_loads() {
        // Midpoint rule on a 400 x 400 grid of point loads 3 P z^3 / (2 pi R^5); the corner
        // formula's limits: q / 4 under the corner of a very large rectangle.
        let (q, a, b, z) = (1e5, 0.8, 1.3, 0.6);
        let n = 400;
        let (da, db) = (a / n as f64, b / n as f64);
        let mut sum = 0.0;
        for i in 0..n {
            for j in 0..n {
                let (x, y) = ((i as f64 + 0.5) * da, (j as f64 + 0.5) * db);
                let r2 = x * x + y * y + z * z;
                sum += 3.0 * q * da * db * z.powi(3) / (2.0 * std::f64::consts::PI * r2.powf(2.5));
            }
        }
        let exact = rectangle_corner_vertical_stress(q, a, b, z);
        // The midpoint rule errs by O(h^2 / z^2) = 1e-5 here.
        assert!((sum / exact - 1.0).abs() < 1e-4, "{sum} vs {exact}");
        let far = rectangle_corner_vertical_stress(q, 1e6, 1e6, 1.0);
        assert!((far / (0.25 * q) - 1.0).abs() < 1e-9, "{far}");
    }

    #[test]
    fn winkler_and_static_formulas() {
        // k = 40 MN/m2, EI = 12.9 MN m2, m = 610 kg/m: c_cr = sqrt(2 sqrt(k EI) / m).
        let c = winkler_critical_speed(40e6, 12.9e6, 610.0);
        assert!((c - (2.0 * (40e6_f64 * 12.9e6).sqrt() / 610.0).sqrt()).abs() < 1e-12);
        assert!((winkler_undamped_daf(0.5) - 1.1547005383792517).abs() < 1e-12);
        // Boussinesq and the disk scale as 1/r and a.
        let m = soil(0.0);
        assert!(
            (boussinesq_settlement(&m, 1e5, 2.0) * 2.0 - boussinesq_settlement(&m, 1e5, 1.0)).abs()
                < 1e-18
        );
        let g = m.shear_modulus();
        assert!(
            (uniform_disk_centre_settlement(&m, 1e5, 1.0) - 1e5 * (1.0 - 0.4) / g).abs() < 1e-15
        );
    }
}
