//! An embedded sleeper that pitches and bends (docs/fem.md "The sleepers' bending and
//! pitch"): its nodes follow a rigid body's translation, its pitch about its long axis, and
//! the symmetric bending modes of a free-free Euler-Bernoulli beam along its length, a
//! Rayleigh-Ritz body of the hexahedral model ([`super::constraints::BodyShape`]).
//!
//! With the sleeper along y, centred on the track's centre (the half model's symmetry plane
//! y = 0), its centre line at x_c along the track and mid-height z_c, and r = (x - x_c,
//! z - z_c) a node's offset in the section, the coordinates q = (u_x, u_y, u_z, theta, q_1 ..
//! q_m) move a node at (x, y, z) by
//!
//! ```text
//! u_x = u_x + r_z theta
//! u_y = u_y - r_z sum q_n phi_n'(y)          (plane sections stay normal to the centre line)
//! u_z = u_z - r_x theta + sum q_n phi_n(y)
//! ```
//!
//! theta the infinitesimal rotation about y (a rigid section turning in the x-z plane). The
//! mode shapes of a free-free beam of length 2a that are symmetric about its centre are
//! phi_n(y) = [cos(k y) / cos(k a) + cosh(k y) / cosh(k a)] / 2, with k a a root of
//! tan(k a) + tanh(k a) = 0 (free ends: phi'' = phi''' = 0 at y = a): 2 k a = 4.730, 10.996,
//! 17.279 (Blevins 1979, *Formulas for natural frequency and mode shape*, table 8-1,
//! free-free beam). The beam's bending energy over the half model's half, K_mn =
//! EI int_0^a phi_m'' phi_n'' dy, is the body's own stiffness; its mass is the nodes' lumped
//! masses projected on the coordinates (`constraints`). The rail seat moves by
//! u_z + sum q_n phi_n(y_rail).
//!
//! A concrete sleeper 0.2 m deep has EI of about 6 MN m2 and on ballast a characteristic
//! length (4 EI / k)^(1/4) of about 0.7 m, shorter than its half length: it is not rigid
//! along its length (docs/validation.md, "What stiffens the thesis' 3D Ledsgård track"). A
//! point load's share in mode n falls as 1 / (k_n a)^4: the third symmetric mode carries
//! (4.73 / 17.28)^4 = 0.6 % of the first's.

use super::constraints::BodyShape;
use crate::error::{positive, ParameterError};

/// An embedded sleeper's bending (`[fem.sleepers] bending = "beam"`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SleeperBeam {
    /// Young's modulus of the sleeper's concrete (Pa); the section is the sleeper's box,
    /// EI = E w h^3 / 12.
    pub youngs_modulus: f64,
    /// Number of the free-free beam's symmetric bending modes (1 to 4).
    pub modes: usize,
}

impl SleeperBeam {
    /// Checks the keys.
    pub fn check(&self) -> Result<(), ParameterError> {
        positive("sleepers.youngs_modulus", self.youngs_modulus)?;
        if !(1..=4).contains(&self.modes) {
            return Err(ParameterError::new(
                "sleepers.modes",
                self.modes as f64,
                "must be 1 to 4 symmetric bending modes of the sleeper (the third carries 0.6 % of the first's share of a point load)",
            ));
        }
        Ok(())
    }
}

/// k a of the first `count` symmetric modes of a free-free beam of half length a: the roots
/// of tan x + tanh x = 0 on ((n - 1/2) pi, n pi), by bisection (the function rises there).
pub fn symmetric_roots(count: usize) -> Vec<f64> {
    use std::f64::consts::PI;
    (1..=count)
        .map(|n| {
            let f = |x: f64| x.tan() + x.tanh();
            let (mut lo, mut hi) = ((n as f64 - 0.5) * PI + 1e-9, n as f64 * PI);
            for _ in 0..100 {
                let mid = 0.5 * (lo + hi);
                if f(mid) < 0.0 {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            0.5 * (lo + hi)
        })
        .collect()
}

/// A symmetric free-free mode of a beam of half length a (m): phi(y) with phi(a) = 1, and its
/// first and second derivatives (1/m, 1/m2).
#[derive(Debug, Clone, Copy)]
pub struct Mode {
    /// k (1/m).
    pub k: f64,
    half_length: f64,
}

impl Mode {
    /// Mode `root` (k a, [`symmetric_roots`]) of a beam of half length `a`.
    pub fn new(root: f64, a: f64) -> Self {
        Self {
            k: root / a,
            half_length: a,
        }
    }

    /// (phi, phi', phi'') at y (m from the centre).
    pub fn at(&self, y: f64) -> [f64; 3] {
        let (k, a) = (self.k, self.half_length);
        let (c, ch) = ((k * a).cos(), (k * a).cosh());
        let (ky, cy, chy) = (k * y, (k * y).cos(), (k * y).cosh());
        [
            0.5 * (cy / c + chy / ch),
            0.5 * k * (-ky.sin() / c + ky.sinh() / ch),
            0.5 * k * k * (-cy / c + chy / ch),
        ]
    }
}

/// int_0^a f(y) dy by Simpson's rule on 2000 intervals (the modes are smooth: the error is
/// below 1e-12 of the integral for k a < 15).
fn integral(a: f64, f: impl Fn(f64) -> f64) -> f64 {
    let n = 2000;
    let h = a / n as f64;
    let inner: f64 = (1..n)
        .map(|i| f(i as f64 * h) * if i % 2 == 1 { 4.0 } else { 2.0 })
        .sum();
    (f(0.0) + inner + f(a)) * h / 3.0
}

/// The body of an embedded sleeper that pitches and bends: the nodes `nodes` at positions
/// `at(node) = (x, y, z)` (m; y from the track centre, z down from the ballast top), the
/// sleeper centred on x_c = `centre_x` with half length `half_length`, `width` along the track
/// and `height` (m), the rail seat at y = `rail_y`.
#[allow(clippy::too_many_arguments)]
pub fn body_shape(
    beam: &SleeperBeam,
    nodes: Vec<usize>,
    at: impl Fn(usize) -> [f64; 3],
    centre_x: f64,
    half_length: f64,
    width: f64,
    height: f64,
    rail_y: f64,
) -> BodyShape {
    let modes: Vec<Mode> = symmetric_roots(beam.modes)
        .into_iter()
        .map(|r| Mode::new(r, half_length))
        .collect();
    let n = 4 + modes.len();
    let z_c = 0.5 * height;
    let mut shape = Vec::with_capacity(3 * nodes.len() * n);
    for &node in &nodes {
        let [x, y, z] = at(node);
        let (r_x, r_z) = (x - centre_x, z - z_c);
        let values: Vec<[f64; 3]> = modes.iter().map(|m| m.at(y)).collect();
        shape.extend([1.0, 0.0, 0.0, r_z]);
        shape.extend(values.iter().map(|_| 0.0));
        shape.extend([0.0, 1.0, 0.0, 0.0]);
        shape.extend(values.iter().map(|v| -r_z * v[1]));
        shape.extend([0.0, 0.0, 1.0, -r_x]);
        shape.extend(values.iter().map(|v| v[0]));
    }
    let bending_stiffness = beam.youngs_modulus * width * height.powi(3) / 12.0;
    let mut stiffness = vec![0.0; n * n];
    for (i, mi) in modes.iter().enumerate() {
        for (j, mj) in modes.iter().enumerate() {
            stiffness[(4 + i) * n + 4 + j] =
                bending_stiffness * integral(half_length, |y| mi.at(y)[2] * mj.at(y)[2]);
        }
    }
    let mut seat = vec![0.0, 0.0, 1.0, 0.0];
    seat.extend(modes.iter().map(|m| m.at(rail_y)[0]));
    BodyShape {
        nodes,
        coordinates: n,
        shape,
        stiffness,
        seat,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_roots_are_the_free_free_beams_symmetric_modes() {
        // Blevins (1979) table 8-1, free-free beam: lambda_i = 4.73004074, 10.99560784,
        // 17.27875966, 23.56194490 (lambda = 2 k a); the symmetric ones are i = 1, 3, 5, 7.
        let expected = [4.730_040_74, 10.995_607_84, 17.278_759_66, 23.561_944_90];
        for (root, lambda) in symmetric_roots(4).iter().zip(expected) {
            assert!((2.0 * root - lambda).abs() < 1e-7, "{root} {lambda}");
        }
    }

    #[test]
    fn the_modes_have_free_ends_and_satisfy_the_beam_equation() {
        let a = 1.3;
        for root in symmetric_roots(4) {
            let m = Mode::new(root, a);
            let [phi, slope, curvature] = m.at(a);
            assert!((phi - 1.0).abs() < 1e-12);
            assert!(curvature.abs() < 1e-9 * m.k * m.k, "phi''(a) = {curvature}");
            assert!(m.at(0.0)[1].abs() < 1e-15, "phi'(0)");
            // phi''' (a) = 0 by finite differences of phi''.
            let h = 1e-5;
            let third = (m.at(a + h)[2] - m.at(a - h)[2]) / (2.0 * h);
            assert!(third.abs() < 1e-6 * m.k.powi(3), "phi'''(a) = {third}");
            let _ = slope;
            // phi'''' = k^4 phi and free ends: int phi''^2 = k^4 int phi^2.
            let energy = integral(a, |y| m.at(y)[2].powi(2));
            let mass = integral(a, |y| m.at(y)[0].powi(2));
            let ratio = energy / (m.k.powi(4) * mass);
            assert!((ratio - 1.0).abs() < 1e-9, "k a {root}: {ratio}");
        }
    }

    #[test]
    fn the_modes_are_orthogonal_in_bending() {
        let a = 1.25;
        let modes: Vec<Mode> = symmetric_roots(4)
            .into_iter()
            .map(|r| Mode::new(r, a))
            .collect();
        for (i, mi) in modes.iter().enumerate() {
            for mj in &modes[i + 1..] {
                let cross = integral(a, |y| mi.at(y)[2] * mj.at(y)[2]);
                let scale = (integral(a, |y| mi.at(y)[2].powi(2))
                    * integral(a, |y| mj.at(y)[2].powi(2)))
                .sqrt();
                assert!(cross.abs() < 1e-9 * scale, "{cross} against {scale}");
            }
        }
    }

    #[test]
    fn a_pitch_and_a_bend_move_the_nodes_as_the_kinematics_say() {
        let beam = SleeperBeam {
            youngs_modulus: 30e9,
            modes: 2,
        };
        let positions = [[0.3, 0.0, 0.0], [0.6, 1.0, 0.2]];
        let s = body_shape(
            &beam,
            vec![0, 1],
            |n| positions[n],
            0.45,
            1.25,
            0.3,
            0.2,
            0.75,
        );
        assert_eq!(s.coordinates, 6);
        let row = |node: usize, c: usize| &s.shape[(3 * node + c) * 6..(3 * node + c + 1) * 6];
        // Node 1 at r = (0.15, 0.1): pitch moves x by r_z and z by -r_x.
        assert_eq!(row(1, 0)[3], 0.1);
        assert!((row(1, 2)[3] + 0.15).abs() < 1e-15);
        let m = Mode::new(symmetric_roots(1)[0], 1.25);
        assert!((row(1, 2)[4] - m.at(1.0)[0]).abs() < 1e-15);
        assert!((row(1, 1)[4] + 0.1 * m.at(1.0)[1]).abs() < 1e-15);
        // On the symmetry plane a bend moves nothing across.
        assert_eq!(row(0, 1)[4], 0.0);
        // EI = 30 GPa x 0.3 x 0.2^3 / 12 = 6 MN m2 on the first mode's curvature.
        let k11 = s.stiffness[4 * 6 + 4];
        let expected = 6.0e6 * integral(1.25, |y| m.at(y)[2].powi(2));
        assert!((k11 - expected).abs() < 1e-9 * expected);
        assert!((s.seat[4] - m.at(0.75)[0]).abs() < 1e-15);
    }
}
