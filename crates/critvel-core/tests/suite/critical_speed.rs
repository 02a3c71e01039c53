//! Critical speed by the dispersion method on thesis Profile 3 with the Table 4.1 tracks.
//! Reference: thesis Table 4.2 (analytical 78.31 m/s) and the grid-based open peer (78.22 m/s)
//! for the ballasted track; about 95 m/s for the 0.3 m slab with the rectangular-slab EI and
//! mass (thesis Table 4.2 prints 90.39 m/s with inputs it does not fully state; see
//! docs/dispersion.md).

use crate::common;

use common::*;
use critvel_core::methods::dispersion::{critical_speed, linear_grid, DispersionOptions};
use critvel_core::physics::soil::dispersion::Formulation;

#[test]
fn profile3_ballasted_is_78_22_m_s() {
    let grid = linear_grid(0.5, 60.0, 200);
    let r = critical_speed(
        &profile3(),
        &table41_ballasted(),
        &grid,
        &DispersionOptions::default(),
    )
    .unwrap();
    let c = r.critical().unwrap();
    assert!((c.speed / 78.22 - 1.0).abs() < 2e-3, "{c:?}");
    assert!((c.frequency - 10.0).abs() < 0.5, "{c:?}");
    // The crossing is a root of the continuous curves: independent of the grid.
    let r2 = critical_speed(
        &profile3(),
        &table41_ballasted(),
        &linear_grid(1.0, 40.0, 37),
        &DispersionOptions::default(),
    )
    .unwrap();
    assert!((r2.critical().unwrap().speed - c.speed).abs() < 1e-8 * c.speed);
    // And of the soil formulation.
    let opts = DispersionOptions {
        formulation: Formulation::Compound,
        ..Default::default()
    };
    let r3 = critical_speed(
        &profile3(),
        &table41_ballasted(),
        &linear_grid(1.0, 40.0, 37),
        &opts,
    )
    .unwrap();
    assert!((r3.critical().unwrap().speed / c.speed - 1.0).abs() < 1e-7);
}

#[test]
fn profile3_slab_is_faster_than_ballasted() {
    let grid = linear_grid(0.5, 60.0, 200);
    let opts = DispersionOptions::default();
    let slab03 = critical_speed(&profile3(), &table41_slab(0.30), &grid, &opts)
        .unwrap()
        .critical()
        .unwrap();
    let slab045 = critical_speed(&profile3(), &table41_slab(0.45), &grid, &opts)
        .unwrap()
        .critical()
        .unwrap();
    assert!((slab03.speed - 95.0).abs() < 2.0, "{slab03:?}");
    assert!(slab045.speed > slab03.speed, "{slab045:?} vs {slab03:?}");
    assert!(
        slab03.frequency < 10.0,
        "slab crossings are at low frequency: {slab03:?}"
    );
}

#[test]
fn empty_or_bad_grid_is_an_error() {
    let opts = DispersionOptions::default();
    for grid in [
        vec![],
        vec![1.0, 1.0],
        vec![2.0, 1.0],
        vec![f64::NAN],
        vec![-1.0, 2.0],
    ] {
        assert!(
            critical_speed(&profile3(), &table41_ballasted(), &grid, &opts).is_err(),
            "{grid:?}"
        );
    }
}
