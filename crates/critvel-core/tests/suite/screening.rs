//! Screening of sites (`methods::screening`, thesis §4.5) on thesis Profile 3 under the Table
//! 4.1 ballasted track (78.2 m/s, as the dispersion method's docs; thesis Table 4.2: 78.3 m/s):
//! rows in input order, pass or fail against 70 % of the critical speed, the reason of a row
//! without one, and a stop asked for.

use crate::common;

use critvel_core::methods::dispersion::linear_grid;
use critvel_core::methods::screening::{screen, ScreenFailure, Status};
use critvel_core::physics::soil::dispersion::Formulation;
use critvel_core::progress::{Stopped, Unwatched, Watch};

#[test]
fn rows_pass_fail_or_say_why_in_input_order() {
    let (profile, track) = (common::profile3(), common::table41_ballasted());
    let soils = [
        Ok(&profile),
        Err("layer 2: density = -1: must be > 0"),
        Ok(&profile),
    ];
    let grid = linear_grid(0.5, 60.0, 200);
    let line_speed = 50.0;
    let rows = screen(
        &soils,
        &[&track],
        &grid,
        Formulation::default(),
        line_speed,
        &Unwatched,
    )
    .unwrap();
    assert_eq!(rows.iter().map(|r| r.site).collect::<Vec<_>>(), [0, 1, 2]);
    let c = rows[0].critical.unwrap().speed;
    assert!((c - 78.2).abs() < 0.2, "{c}");
    assert_eq!(rows[0].status(), Status::Passed);
    assert_eq!(rows[1].status(), Status::Error);
    assert_eq!(
        rows[1].failure.as_ref().unwrap().to_string(),
        "invalid site: layer 2: density = -1: must be > 0"
    );
    assert_eq!(rows[2].critical, rows[0].critical);
    // 60 m/s is above 70 % of 78.2 m/s.
    let fast = screen(
        &soils[..1],
        &[&track],
        &grid,
        Formulation::default(),
        60.0,
        &Unwatched,
    )
    .unwrap();
    assert_eq!(fast[0].status(), Status::Failed);
    let reason = fast[0].failure.as_ref().unwrap().to_string();
    assert!(
        reason.starts_with("line speed 60.00 m/s > permissible 54."),
        "{reason}"
    );
}

#[test]
fn a_grid_that_misses_the_crossing_says_so() {
    let (profile, track) = (common::profile3(), common::table41_ballasted());
    // Below 1 Hz the track's bending wave is far faster than the soil's Rayleigh wave.
    let grid = linear_grid(0.2, 1.0, 10);
    let rows = screen(
        &[Ok(&profile)],
        &[&track],
        &grid,
        Formulation::default(),
        50.0,
        &Unwatched,
    )
    .unwrap();
    let failure = rows[0].failure.as_ref().unwrap();
    assert!(
        matches!(failure, ScreenFailure::NoCrossing(..)),
        "{failure:?}"
    );
    assert!(
        failure.to_string().contains("between 0.2 and 1 Hz"),
        "{failure}"
    );
}

struct Stop;
impl Watch for Stop {
    fn stop_requested(&self) -> bool {
        true
    }
}

#[test]
fn a_stop_asked_for_ends_the_screening_without_rows() {
    let (profile, track) = (common::profile3(), common::table41_ballasted());
    let grid = linear_grid(0.5, 60.0, 20);
    let r = screen(
        &[Ok(&profile)],
        &[&track],
        &grid,
        Formulation::default(),
        50.0,
        &Stop,
    );
    assert_eq!(r, Err(Stopped));
}
