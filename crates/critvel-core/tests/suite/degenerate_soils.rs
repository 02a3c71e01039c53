//! The property suite of the degenerate soils (issue 29), seeded: random half-spaces under the
//! thesis' Table 4.1 ballasted track through `DafSpec` (`critvel daf`'s core), each case
//! checking
//!
//! - the half-space alone against the same half-space split into 1-3 layers of its own
//!   material (random thicknesses): the rail, every receiver and the surface field within
//!   0.5 % of their peaks (the thin layers' discretisation, 3e-4 measured);
//! - one of the receivers asked alone against the same point beside the others: within 1e-3
//!   of its peak (the k1 table's and the k2 panels' tolerances);
//! - the receivers and the speeds given in reverse order: the same numbers in reverse order;
//! - every third case, the equivalent-linear soil with Darendeli's curve on the half-space and
//!   two different values of its `damping` (which the curve replaces): the same result.
//!
//! CI runs `degenerate_soils_hold_their_properties` (a fixed seed, at most 6 cases or 120 s);
//! `degenerate_soils_hold_for_an_hour` (`--ignored`) draws fresh cases for
//! `CRITVEL_PROPERTY_MINUTES` (default 60) from `CRITVEL_PROPERTY_SEED` (docs/validation.md).

use crate::common;

use std::time::{Duration, Instant};

use critvel_core::methods::equivalent_linear::{EquivalentLinearSettings, IterationStart};
use critvel_core::methods::semi_analytical::equivalent_linear::DafEquivalentLinear;
use critvel_core::methods::semi_analytical::field::{FieldPlane, Plane};
use critvel_core::methods::semi_analytical::spec::{DafSpec, Ground};
use critvel_core::methods::semi_analytical::DafCurve;
use critvel_core::physics::soil::modulus_reduction::{DarendeliInputs, ModulusCurve};
use critvel_core::physics::soil::strip_field::FieldPoint;
use critvel_core::physics::soil::{Layer, Material, Profile};
use critvel_core::physics::train::{Axle, Train};
use critvel_core::progress::Unwatched;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// One drawn case.
#[derive(Debug, Clone)]
struct Case {
    material: Material,
    /// Thicknesses (m) of the layers the half-space is split into.
    split: Vec<f64>,
    speeds: Vec<f64>,
    points: Vec<FieldPoint>,
    eql: bool,
}

fn draw(seed: u64) -> Case {
    let mut r = ChaCha8Rng::seed_from_u64(seed);
    let e = 10f64.powf(r.gen_range(7.3..8.3)); // 20-200 MPa
    let material = Material::new(
        e,
        r.gen_range(0.25..0.45),
        r.gen_range(1600.0..2100.0),
        r.gen_range(0.02..0.06),
    )
    .unwrap();
    let split = (0..r.gen_range(1..=3))
        .map(|_| r.gen_range(0.5..4.0))
        .collect();
    // Below the soil's shear wave speed (the track's critical speed lies near it).
    let cs = material.shear_wave_speed();
    let speeds = vec![r.gen_range(2.0..0.4 * cs), r.gen_range(0.4 * cs..0.8 * cs)];
    let points = (0..r.gen_range(2..=4))
        .map(|_| FieldPoint {
            y: r.gen_range(-15.0..15.0),
            depth: if r.gen_bool(0.4) {
                0.0
            } else {
                r.gen_range(0.0..10.0)
            },
        })
        .collect();
    Case {
        material,
        split,
        speeds,
        points,
        eql: seed.is_multiple_of(3),
    }
}

fn spec(profile: Profile, speeds: Vec<f64>, points: Vec<FieldPoint>) -> DafSpec {
    DafSpec {
        track: common::table41_ballasted(),
        train: Train::new(vec![
            Axle {
                position: 0.0,
                load: 100e3,
            },
            Axle {
                position: 2.7,
                load: 100e3,
            },
        ])
        .unwrap(),
        ground: Ground::Soil(profile),
        speeds,
        layers_per_wavelength: None,
        contact_half_width: None,
        window_length: None,
        max_wavenumber: None,
        modulus_factors: Vec::new(),
        equivalent_linear: None,
        receivers: points,
        field: None,
    }
}

fn run(spec: &DafSpec) -> DafCurve {
    spec.validate().unwrap().run(&Unwatched).unwrap()
}

fn peak(v: &[f64]) -> f64 {
    v.iter().fold(0.0_f64, |a, x| a.max(x.abs()))
}

/// The largest difference of `a` and `b` over `scale`.
fn difference(a: &[f64], b: &[f64], scale: f64) -> f64 {
    assert_eq!(a.len(), b.len());
    a.iter()
        .zip(b)
        .fold(0.0_f64, |m, (x, y)| m.max((x - y).abs()))
        / scale
}

/// The failures of one case (empty: every property holds).
fn check(seed: u64) -> Vec<String> {
    let c = draw(seed);
    let mut failures = Vec::new();
    let mut fail = |what: String| failures.push(format!("seed {seed} ({c:?}): {what}"));
    let alone = Profile::half_space(c.material);
    let split = Profile::new(
        c.split
            .iter()
            .map(|&h| Layer::new(h, c.material).unwrap())
            .collect(),
        c.material,
    );
    let with_field = |profile: Profile| {
        let mut s = spec(profile, c.speeds.clone(), c.points.clone());
        s.field = Some(FieldPlane {
            speed: c.speeds[0],
            plane: Plane::Surface { y_max: 10.0 },
            count: 3,
            x_range: None,
        });
        s
    };
    let a = run(&with_field(alone.clone()));
    let b = run(&with_field(split));
    // Alone against split.
    for (ra, rb) in a.speeds.iter().zip(&b.speeds) {
        let d = difference(&ra.displacement, &rb.displacement, peak(&ra.displacement));
        if d >= 5e-3 {
            fail(format!("rail at {} m/s, split: {d:.2e}", ra.speed));
        }
    }
    for (ga, gb) in a.ground.iter().zip(&b.ground) {
        for (pa, pb) in ga.points.iter().zip(&gb.points) {
            let scale = peak(&pa.displacement[2]);
            if scale <= 0.0 {
                fail(format!("{:?} at {} m/s is zero", pa.point, ga.speed));
                continue;
            }
            for k in 0..3 {
                let d = difference(&pa.displacement[k], &pb.displacement[k], scale);
                if d >= 5e-3 {
                    fail(format!(
                        "{:?} at {} m/s, u[{k}], split: {d:.2e}",
                        pa.point, ga.speed
                    ));
                }
            }
        }
    }
    let (fa, fb) = (a.field.as_ref().unwrap(), b.field.as_ref().unwrap());
    let scale = peak(&fa.displacement[2]);
    for k in 0..3 {
        let d = difference(&fa.displacement[k], &fb.displacement[k], scale);
        if !(scale > 0.0 && d < 5e-3) {
            fail(format!(
                "surface field u[{k}], split: {d:.2e} of {scale:.3e}"
            ));
        }
    }
    // A point alone against beside the others.
    let target = c.points[0];
    let single = run(&spec(alone.clone(), c.speeds[..1].to_vec(), vec![target]));
    let (h1, h2) = (&single.ground[0].points[0], &a.ground[0].points[0]);
    let scale = peak(&h1.displacement[2]);
    for k in 0..3 {
        let d = difference(&h1.displacement[k], &h2.displacement[k], scale);
        if d >= 1e-3 {
            fail(format!(
                "{target:?} alone against beside the others, u[{k}]: {d:.2e}"
            ));
        }
    }
    // The receivers and the speeds in reverse order.
    let mut points = c.points.clone();
    points.reverse();
    let mut speeds = c.speeds.clone();
    speeds.reverse();
    let reversed = run(&spec(alone.clone(), speeds, points));
    for (i, g) in a.ground.iter().enumerate() {
        let gr = &reversed.ground[a.ground.len() - 1 - i];
        for (j, p) in g.points.iter().enumerate() {
            let pr = &gr.points[g.points.len() - 1 - j];
            let scale = peak(&p.displacement[2]);
            for k in 0..3 {
                let d = difference(&p.displacement[k], &pr.displacement[k], scale);
                if d > 1e-12 {
                    fail(format!("{:?} reordered, u[{k}]: {d:.2e}", p.point));
                }
            }
        }
    }
    // A damping the curve replaces changes nothing.
    if c.eql {
        let darendeli = ModulusCurve::darendeli(DarendeliInputs {
            plasticity_index: 20.0,
            ocr: 1.0,
            mean_effective_stress: 60e3,
            frequency: DarendeliInputs::DEFAULT_FREQUENCY,
            cycles: DarendeliInputs::DEFAULT_CYCLES,
        })
        .unwrap();
        let iterated = |xi: f64| {
            let m = Material::new(
                c.material.youngs_modulus,
                c.material.poisson_ratio,
                c.material.density,
                xi,
            )
            .unwrap();
            let mut s = spec(Profile::half_space(m), c.speeds[..1].to_vec(), Vec::new());
            s.equivalent_linear = Some(DafEquivalentLinear {
                settings: EquivalentLinearSettings::new(0.05, 3, 0.65).unwrap(),
                curves: vec![Some(darendeli.clone())],
                depths_per_layer: 1,
                start: IterationStart::SmallStrain,
            });
            run(&s)
        };
        let (x, y) = (iterated(0.01), iterated(0.3));
        if x.equivalent_linear != y.equivalent_linear || x.speeds != y.speeds {
            fail("a damping its curve replaces changed the equivalent-linear result".into());
        }
    }
    failures
}

fn suite(cases: u64, time: Duration) -> u64 {
    let base: u64 = std::env::var("CRITVEL_PROPERTY_SEED")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(20261225);
    let start = Instant::now();
    let mut failures = Vec::new();
    let mut done = 0;
    while done < cases && start.elapsed() < time {
        failures.extend(check(base.wrapping_add(done)));
        done += 1;
    }
    assert!(
        failures.is_empty(),
        "{} failures in {done} cases:\n{}",
        failures.len(),
        failures.join("\n")
    );
    done
}

#[test]
fn degenerate_soils_hold_their_properties() {
    let done = suite(6, Duration::from_secs(120));
    assert!(done >= 2, "only {done} cases in two minutes");
}

#[test]
#[ignore = "an hour of fresh cases: cargo test --test suite degenerate_soils:: -- --ignored"]
fn degenerate_soils_hold_for_an_hour() {
    let minutes: f64 = std::env::var("CRITVEL_PROPERTY_MINUTES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(60.0);
    let done = suite(u64::MAX, Duration::from_secs_f64(60.0 * minutes));
    eprintln!("{done} degenerate-soil cases, none failed");
}
