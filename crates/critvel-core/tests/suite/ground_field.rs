//! The ground field of the semi-analytical method (`methods::semi_analytical::ground`) against
//! Boussinesq's closed form: a load P spread uniformly across a strip |y| < b at x = 0, moving
//! at 1 mm/s (quasi-static) on an undamped homogeneous half-space, through a bare beam of
//! negligible bending stiffness (so that the whole load reaches the strip). Boussinesq's point
//! load (P on a half-space of shear modulus G, Poisson's ratio nu; R the distance, r its
//! horizontal part, z the depth):
//!
//! u_z = P [2 (1 - nu) + z^2 / R^2] / (4 pi G R),
//! u_r = P [r z / R^2 - (1 - 2 nu) r / (R + z)] / (4 pi G R)
//!
//! (Timoshenko & Goodier, Theory of Elasticity, §138), integrated over the strip by Simpson's
//! rule on 4000 intervals.

use critvel_core::methods::moving_load::WavenumberGrid;
use critvel_core::methods::semi_analytical::ground::ground_response;
use critvel_core::physics::foundation::SoilFoundation;
use critvel_core::physics::soil::strip_field::FieldPoint;
use critvel_core::physics::soil::thin_layer::ThinLayerSoil;
use critvel_core::physics::soil::{Material, Profile};
use critvel_core::physics::track::{BeamTrack, Track};
use critvel_core::physics::train::{Axle, Train};
use std::f64::consts::PI;

const P: f64 = 100e3;
const B: f64 = 1.0;

fn material() -> Material {
    Material::new(60e6, 0.3, 1900.0, 0.0).unwrap()
}

/// Boussinesq's (u_x, u_y, u_z) at (x, y, z) under the strip load.
fn boussinesq(x: f64, y: f64, z: f64) -> [f64; 3] {
    let m = material();
    let (g, nu) = (m.shear_modulus(), m.poisson_ratio);
    let n = 4000;
    let h = 2.0 * B / n as f64;
    let mut u = [0.0; 3];
    for i in 0..=n {
        let yp = -B + i as f64 * h;
        let w = if i == 0 || i == n {
            1.0
        } else if i % 2 == 1 {
            4.0
        } else {
            2.0
        } * h
            / 3.0;
        let (dx, dy) = (x, y - yp);
        let r = (dx * dx + dy * dy).sqrt();
        let big_r = (r * r + z * z).sqrt();
        let q = P / (2.0 * B) * w / (4.0 * PI * g * big_r);
        u[2] += q * (2.0 * (1.0 - nu) + z * z / (big_r * big_r));
        let ur = q * (r * z / (big_r * big_r) - (1.0 - 2.0 * nu) * r / (big_r + z));
        if r > 0.0 {
            u[0] += ur * dx / r;
            u[1] += ur * dy / r;
        }
    }
    u
}

#[test]
fn quasi_static_field_is_boussinesq_under_and_beside_the_strip() {
    let soil = ThinLayerSoil::new(&Profile::half_space(material()), 8.0).unwrap();
    let foundation = SoilFoundation::new(soil, B).unwrap();
    let track = Track::Beam(BeamTrack {
        rail_bending_stiffness: 1.0, // N m2: negligible against k_eq
        rail_mass: 0.0,
        foundation_stiffness: 0.0,
    });
    let train = Train::new(vec![Axle {
        position: 0.0,
        load: P,
    }])
    .unwrap();
    let grid = WavenumberGrid {
        n: 1 << 17,
        dk: 2.0 * PI / 4096.0, // spacing 4096 / 2^17 = 1/32 m
    };
    let points = [
        FieldPoint { y: 0.0, depth: 1.0 },
        FieldPoint { y: 0.0, depth: 3.0 },
        FieldPoint { y: 0.5, depth: 2.0 },
        FieldPoint { y: 4.0, depth: 0.0 },
        FieldPoint { y: 2.5, depth: 1.5 },
    ];
    let r = ground_response(&track, &train, &foundation, 1e-3, grid, &points, false).unwrap();
    for h in &r.points {
        for xi in [0.0, -2.0] {
            let m =
                r.xi.iter()
                    .position(|&x| (x - xi).abs() < 1e-9)
                    .unwrap_or_else(|| panic!("xi {xi} on the grid"));
            let exact = boussinesq(xi, h.point.y, h.point.depth);
            let got = [0, 1, 2].map(|c| h.displacement[c][m]);
            // The 1 %; measured at most 0.1 % (the surface point beside the strip).
            let scale = exact[2].abs();
            for c in 0..3 {
                assert!(
                    (got[c] - exact[c]).abs() < 0.01 * scale,
                    "{:?} xi {xi} component {c}: {} vs {}",
                    h.point,
                    got[c],
                    exact[c]
                );
            }
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Issue 29: a soil that is only a half-space, and points that must not change each other.

use crate::common;

use critvel_core::methods::semi_analytical::grid::{automatic_grid, GridOverrides};
use critvel_core::methods::semi_analytical::ground::GroundResponse;
use critvel_core::physics::foundation::Foundation;
use critvel_core::physics::soil::Layer;

/// A damped soil material (thesis Profile 3's half-space, 5 % damping).
fn damped() -> Material {
    Material::new(75e6, 0.40, 2000.0, 0.05).unwrap()
}

/// The ground histories of one axle of 100 kN at `speed` on the thesis' Table 4.1 ballasted
/// track over `profile`, at `points`, on the automatic grid.
fn ballasted_on(profile: &Profile, speed: f64, points: &[FieldPoint]) -> GroundResponse {
    let soil = ThinLayerSoil::new(profile, 8.0).unwrap();
    let foundation = SoilFoundation::new(soil, 1.25).unwrap();
    let track = common::table41_ballasted();
    let train = Train::new(vec![Axle {
        position: 0.0,
        load: P,
    }])
    .unwrap();
    let grid = automatic_grid(
        &train,
        &track,
        &Foundation::Soil(foundation.clone()),
        GridOverrides::default(),
    )
    .unwrap();
    ground_response(&track, &train, &foundation, speed, grid, points, false).unwrap()
}

/// The largest |u_z| of a history.
fn peak(h: &[f64]) -> f64 {
    h.iter().fold(0.0_f64, |a, v| a.max(v.abs()))
}

#[test]
fn surface_receivers_on_a_half_space_alone_follow_boussinesq_at_10_m() {
    // Only surface points on a soil that is only a half-space (no layer): before issue 29 the
    // thin-layer stack under them was empty and every history was exactly zero. At 10 m from
    // the track a slow axle load acts as Boussinesq's point load P (1 - nu) / (2 pi G r) on
    // the surface (and P [2 (1 - nu) + z^2 / R^2] / (4 pi G R) at depth); the rail spreads the
    // load along the track over a few metres, which lowers the peak by about 2 %.
    let m = damped();
    let points = [
        FieldPoint {
            y: 10.0,
            depth: 0.0,
        },
        FieldPoint {
            y: -10.0,
            depth: 0.0,
        },
    ];
    let r = ballasted_on(&Profile::half_space(m), 1.0, &points);
    let g = m.shear_modulus();
    let exact = P * (1.0 - m.poisson_ratio) / (2.0 * PI * g * 10.0);
    for h in &r.points {
        let got = peak(&h.displacement[2]);
        let error = got / exact - 1.0;
        eprintln!("Boussinesq at {:?}: {error:+.4}", h.point);
        assert!(
            error.abs() < 0.03,
            "{:?}: {got} vs {exact} ({error:+.4})",
            h.point
        );
    }
    // The point 5 m deep under the same surface point.
    let deep = ballasted_on(
        &Profile::half_space(m),
        1.0,
        &[FieldPoint {
            y: 10.0,
            depth: 5.0,
        }],
    );
    let big_r = (100.0_f64 + 25.0).sqrt();
    let exact =
        P / (4.0 * PI * g * big_r) * (2.0 * (1.0 - m.poisson_ratio) + 25.0 / (big_r * big_r));
    let got = peak(&deep.points[0].displacement[2]);
    eprintln!("Boussinesq at (10, 5): {:+.4}", got / exact - 1.0);
    assert!(
        (got / exact - 1.0).abs() < 0.03,
        "depth 5 m: {got} vs {exact}"
    );
}

#[test]
fn a_point_reads_the_same_alone_and_beside_other_points() {
    // The same physical point must give the same history whatever other points are asked:
    // before issue 29 the half-space under the layers was meshed down to the deepest point,
    // and on a half-space alone the surface point at (0, 0) read 0 alone, 12 % less beside a
    // point 1 cm deep than beside one 2 m deep. Now the stack under the points is fixed by the
    // soil and (k, omega) alone; what other points still change is the k1 table's refinement
    // and the k2 panels (both to their tolerances, 1e-3 of the point's peak).
    for profile in [Profile::half_space(damped()), common::profile3()] {
        for target in [
            FieldPoint { y: 0.0, depth: 0.0 },
            FieldPoint { y: 3.0, depth: 0.0 },
            FieldPoint { y: 0.0, depth: 7.0 },
        ] {
            let alone = ballasted_on(&profile, 40.0, &[target]);
            for others in [
                vec![FieldPoint {
                    y: 0.0,
                    depth: 0.01,
                }],
                vec![FieldPoint { y: 0.0, depth: 2.0 }],
                vec![
                    FieldPoint {
                        y: 20.0,
                        depth: 0.0,
                    },
                    FieldPoint { y: 1.0, depth: 9.0 },
                ],
            ] {
                let mut points = others.clone();
                points.insert(1.min(points.len()), target);
                let beside = ballasted_on(&profile, 40.0, &points);
                let h = beside.points.iter().find(|h| h.point == target).unwrap();
                // u_z, and u_x on the centre line (u_y vanishes there by symmetry).
                let scale = peak(&alone.points[0].displacement[2]);
                for c in [0, 2] {
                    let diff = alone.points[0].displacement[c]
                        .iter()
                        .zip(&h.displacement[c])
                        .fold(0.0_f64, |m, (x, y)| m.max((x - y).abs()))
                        / scale;
                    eprintln!("{target:?} beside {others:?}, component {c}: {diff:.2e}");
                    assert!(
                        scale > 0.0 && diff < 1e-3,
                        "{target:?} beside {others:?}, component {c}: {diff:.2e} of the peak {scale:.3e}"
                    );
                }
            }
        }
    }
}

#[test]
fn a_half_space_alone_equals_itself_split_into_layers() {
    // The same half-space written as layers of its own material over itself: the rail and
    // every point within 0.5 % of the peak (the thin layers' discretisation error, about 1e-3
    // at 16 sublayers per wavelength).
    let m = damped();
    let split = Profile::new(
        vec![Layer::new(2.0, m).unwrap(), Layer::new(3.0, m).unwrap()],
        m,
    );
    let deep = [
        FieldPoint { y: 0.0, depth: 0.0 },
        FieldPoint { y: 4.0, depth: 0.0 },
        FieldPoint { y: 0.0, depth: 1.0 },
        FieldPoint { y: 2.0, depth: 3.5 },
        FieldPoint { y: 0.0, depth: 8.0 },
    ];
    // Surface points alone (the half-space alone read zero there before issue 29).
    let surface = [
        FieldPoint { y: 0.0, depth: 0.0 },
        FieldPoint { y: 4.0, depth: 0.0 },
    ];
    let mut worst = 0.0_f64;
    for (speed, points) in [
        (1.0, &deep[..]),
        (40.0, &deep[..]),
        (90.0, &deep[..]),
        (40.0, &surface[..]),
    ] {
        let a = ballasted_on(&Profile::half_space(m), speed, points);
        let b = ballasted_on(&split, speed, points);
        for (ha, hb) in a.points.iter().zip(&b.points) {
            let scale = peak(&ha.displacement[2]);
            assert!(scale > 0.0, "{:?} at {speed} m/s is zero", ha.point);
            for c in 0..3 {
                let diff = ha.displacement[c]
                    .iter()
                    .zip(&hb.displacement[c])
                    .fold(0.0_f64, |m, (x, y)| m.max((x - y).abs()))
                    / scale;
                assert!(
                    diff < 5e-3,
                    "{:?} at {speed} m/s, component {c}: {diff:.2e}",
                    ha.point
                );
                worst = worst.max(diff);
            }
        }
    }
    eprintln!("half-space alone vs split: largest difference {worst:.2e} of the peak");
}
