//! The semi-analytical method (thesis ch. 5) against closed forms and its own convergence.

use crate::common;

use common::{ledsgard_profile, ledsgard_soil_foundation as soil, ledsgard_track};

use critvel_core::analytical::{winkler_critical_speed, winkler_undamped_daf};
use critvel_core::methods::moving_load::WavenumberGrid;
use critvel_core::methods::semi_analytical::grid::{automatic_grid, GridOverrides};
use critvel_core::methods::semi_analytical::{daf_curve, respond, SpeedCase, QUASI_STATIC_SPEED};
use critvel_core::physics::foundation::{Foundation, WinklerFoundation};
use critvel_core::physics::soil::{Layer, Material, Profile};
use critvel_core::physics::track::{BeamTrack, Track};
use critvel_core::physics::train::{Axle, Train};
use critvel_core::progress::Unwatched;

fn beam_on_winkler(damping: f64) -> (Track, Foundation) {
    (
        Track::Beam(BeamTrack {
            rail_bending_stiffness: EI,
            rail_mass: MASS,
            foundation_stiffness: 0.0,
        }),
        Foundation::Winkler(WinklerFoundation::new(KW, damping).unwrap()),
    )
}

const EI: f64 = 12.9e6;
const MASS: f64 = 610.0;
const KW: f64 = 40e6;

fn single_load() -> Train {
    Train::new(vec![Axle {
        position: 0.0,
        load: 100e3,
    }])
    .unwrap()
}

fn cases(speeds: &[f64], f: &Foundation) -> Vec<SpeedCase> {
    speeds
        .iter()
        .map(|&speed| SpeedCase {
            speed,
            foundation: f.clone(),
        })
        .collect()
}

#[test]
fn winkler_beam_daf_and_critical_speed_match_the_closed_forms() {
    let (track, bed) = beam_on_winkler(0.0);
    let train = single_load();
    let grid = automatic_grid(&train, &track, &bed, GridOverrides::default()).unwrap();
    let c_cr = winkler_critical_speed(KW, EI, MASS);
    let curve = daf_curve(
        &track,
        &train,
        &bed,
        &cases(&[0.5 * c_cr, 0.9 * c_cr], &bed),
        grid,
        &Unwatched,
    )
    .unwrap();
    // Static deflection P / (8 EI beta^3), beta = (k / 4 EI)^(1/4).
    let beta = (KW / (4.0 * EI)).powf(0.25);
    let exact = 100e3 / (8.0 * EI * beta.powi(3));
    let stat = curve.reference.max_downward;
    assert!((stat / exact - 1.0).abs() < 1e-3, "{stat} vs {exact}");
    for (daf, a) in curve.daf().iter().zip([0.5, 0.9]) {
        let closed = winkler_undamped_daf(a);
        assert!(
            (daf / closed - 1.0).abs() < 0.01,
            "a = {a}: {daf} vs {closed}"
        );
    }
    // Lightly damped (5 % of the critical damping 2 sqrt(k m)): the DAF peaks at c_cr.
    let (track, bed) = beam_on_winkler(0.05 * 2.0 * (KW * MASS).sqrt());
    let ratios = [0.90, 0.94, 0.97, 1.0, 1.03, 1.06, 1.10];
    let speeds: Vec<f64> = ratios.iter().map(|r| r * c_cr).collect();
    let curve = daf_curve(
        &track,
        &train,
        &bed,
        &cases(&speeds, &bed),
        grid,
        &Unwatched,
    )
    .unwrap();
    let daf = curve.daf();
    let best = (0..daf.len())
        .max_by(|&i, &j| daf[i].total_cmp(&daf[j]))
        .unwrap();
    assert_eq!(ratios[best], 1.0, "DAF {daf:?}");
    // With damping the largest deflection lags behind the load (xi < 0): pins the direction
    // of motion and the sign of omega = k1 c (the flipped sign would put it ahead).
    for r in &curve.speeds {
        let i = (0..r.xi.len())
            .max_by(|&a, &b| r.displacement[a].total_cmp(&r.displacement[b]))
            .unwrap();
        assert!(r.xi[i] < 0.0, "{} m/s: peak at xi = {} m", r.speed, r.xi[i]);
    }
}

#[test]
fn static_strip_load_on_a_half_space_settles_as_boussinesq() {
    // A point load spread over the 2b-wide strip, displacement averaged over the strip, on a
    // homogeneous half-space (thin layers of its own material over it): at distance x the
    // Boussinesq settlement P (1 - nu) / (2 pi G r) averaged over both strips,
    // u(x) = P (1 - nu) / (2 pi G) (1 / 4b^2) int_{-2b}^{2b} (2b - |s|) / sqrt(x^2 + s^2) ds.
    // The rail is a negligible beam (EI = 1 N m2): the rail displacement is the strip's.
    let m = Material::new(60e6, 0.3, 1900.0, 0.0).unwrap();
    let profile = Profile::new(vec![Layer::new(4.0, m).unwrap()], m);
    let b = 0.5;
    let ground = soil(&profile, b, 8.0);
    let track = Track::Beam(BeamTrack {
        rail_bending_stiffness: 1.0,
        rail_mass: 1.0,
        foundation_stiffness: 0.0,
    });
    let train = single_load();
    let overrides = GridOverrides {
        window_length: Some(4000.0),
        max_wavenumber: Some(40.0),
    };
    let grid = automatic_grid(&train, &track, &ground, overrides).unwrap();
    let r = respond(&track, &train, &ground, 0.0, grid);
    let c = 100e3 * (1.0 - m.poisson_ratio) / (2.0 * std::f64::consts::PI * m.shear_modulus());
    let strip = |x: f64| {
        let w = 2.0 * b;
        2.0 * (w * (w / x).asinh() - ((x * x + w * w).sqrt() - x)) / (w * w)
    };
    for x in [3.0, 6.0, 12.0, 24.0] {
        let i =
            r.xi.iter()
                .position(|&v| (v + x).abs() < 0.5 * grid.spacing())
                .unwrap();
        let exact = c * strip(r.xi[i].abs());
        let u = r.displacement[i];
        eprintln!("Boussinesq strip x = {x} m: {u:.6e} vs {exact:.6e} m");
        assert!((u / exact - 1.0).abs() < 5e-3, "x {x}: {u} vs {exact}");
    }
}

#[test]
fn quasi_static_limit_is_the_static_solution_and_ledsgard_converges() {
    let track = ledsgard_track();
    let train = Train::x2000();
    let profile = ledsgard_profile();
    let f = soil(&profile, 1.65, 8.0);
    let grid = automatic_grid(&train, &track, &f, GridOverrides::default()).unwrap();
    let stat = respond(&track, &train, &f, QUASI_STATIC_SPEED, grid);
    let slow = respond(&track, &train, &f, 0.5, grid);
    assert!(
        (slow.max_downward / stat.max_downward - 1.0).abs() < 5e-3,
        "{} vs {}",
        slow.max_downward,
        stat.max_downward
    );
    // Near the site's critical speed (the hardest case): halving the wavenumber step, doubling
    // the largest wavenumber or halving the thin layers changes the peaks by < 1 %.
    let speed = 56.0;
    let base = respond(&track, &train, &f, speed, grid);
    let finer_k = WavenumberGrid {
        n: 2 * grid.n,
        dk: 0.5 * grid.dk,
    };
    let wider_k = WavenumberGrid {
        n: 2 * grid.n,
        dk: grid.dk,
    };
    let thinner = soil(&profile, 1.65, 16.0);
    for (what, r) in [
        ("dk / 2", respond(&track, &train, &f, speed, finer_k)),
        ("2 k_max", respond(&track, &train, &f, speed, wider_k)),
        ("layers / 2", respond(&track, &train, &thinner, speed, grid)),
    ] {
        for (a, b, name) in [
            (r.max_downward, base.max_downward, "down"),
            (r.max_upward, base.max_upward, "up"),
        ] {
            // The uplift is relative to the downward peak (it is a few mm of a 13 mm swing).
            let change = (a - b).abs() / base.max_downward;
            eprintln!(
                "{what}, {name}: {a:.6e} vs {b:.6e} m ({:.3} %)",
                100.0 * change
            );
            assert!(change < 0.01, "{what}, {name}: {a} vs {b}");
        }
    }
    assert!(
        base.max_downward > 1.5 * stat.max_downward,
        "amplified at 56 m/s"
    );
}

/// A watch that counts the units reported and asks for a stop once `stop_after` are done.
struct Counting {
    done: std::sync::atomic::AtomicU64,
    stop_after: u64,
}

impl critvel_core::progress::Watch for Counting {
    fn advance(&self, units: u64) {
        self.done
            .fetch_add(units, std::sync::atomic::Ordering::SeqCst);
    }
    fn stop_requested(&self) -> bool {
        self.done.load(std::sync::atomic::Ordering::SeqCst) >= self.stop_after
    }
}

/// The curve reports one unit per speed to its watch, and a watch that asks for a stop gets
/// [`SemiAnalyticalError::Stopped`], not a curve.
#[test]
fn the_curve_reports_each_speed_and_stops_when_asked() {
    use critvel_core::methods::semi_analytical::SemiAnalyticalError;
    let (track, bed) = beam_on_winkler(0.05 * 2.0 * (KW * MASS).sqrt());
    let train = single_load();
    let grid = automatic_grid(&train, &track, &bed, GridOverrides::default()).unwrap();
    let speeds = cases(&[20.0, 40.0, 60.0], &bed);
    let all = Counting {
        done: 0.into(),
        stop_after: u64::MAX,
    };
    let curve = daf_curve(&track, &train, &bed, &speeds, grid, &all).unwrap();
    assert_eq!(curve.speeds.len(), 3);
    assert_eq!(all.done.into_inner(), 3);
    let asked = Counting {
        done: 0.into(),
        stop_after: 0,
    };
    let e = daf_curve(&track, &train, &bed, &speeds, grid, &asked).unwrap_err();
    assert!(matches!(e, SemiAnalyticalError::Stopped(_)), "{e}");
    assert_eq!(
        asked.done.into_inner(),
        0,
        "no speed is computed once a stop is asked"
    );
}

/// A library caller's spec is held to the trusted domain as a case file is (docs/input-ranges.md):
/// a half-space at nu = 0.4995, which `Material::new` takes (< 0.5), and a speed of 2 km/s.
#[test]
fn a_spec_outside_the_trusted_domain_is_refused_with_the_case_files_message() {
    use critvel_core::methods::semi_analytical::spec::{DafSpec, Ground};
    let spec = |half_space: Material, speed: f64| DafSpec {
        track: common::table41_ballasted(),
        train: single_load(),
        ground: Ground::Soil(Profile::half_space(half_space)),
        speeds: vec![speed],
        layers_per_wavelength: None,
        contact_half_width: None,
        window_length: None,
        max_wavenumber: None,
        modulus_factors: Vec::new(),
        equivalent_linear: None,
        receivers: Vec::new(),
        field: None,
    };
    let near_incompressible = Material::new(75e6, 0.4995, 2000.0, 0.05).unwrap();
    let e = spec(near_incompressible, 40.0)
        .validate()
        .unwrap_err()
        .to_string();
    assert_eq!(
        e,
        "soil: half-space: poisson_ratio = 0.4995: outside the range critvel accepts, 0 to 0.499 (docs/input-ranges.md)"
    );
    let soil = Material::new(75e6, 0.35, 2000.0, 0.05).unwrap();
    let e = spec(soil, 2000.0).validate().unwrap_err().to_string();
    assert!(
        e.starts_with("daf.speeds[1] = 2000: outside the range"),
        "{e}"
    );
    assert!(spec(soil, 40.0).validate().is_ok());
}
