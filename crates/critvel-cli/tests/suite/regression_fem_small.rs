//! Regression, not validation: the small `critvel fem` case of tests/suite/fem.rs
//! (common/fem_small.toml) gives the peaks it gave when this file was written (December 2026,
//! commit after e712f66; to 7 digits on 2026-12-25, the bodies' code). These numbers are the program's own output, pinned to catch an
//! unintended change; the physics checks of the same case are in tests/suite/fem.rs (bounds
//! against the rail on rigid ground, the energy balance of the closed variant). A deliberate
//! change of the model updates them here, with the reason in the commit.

use crate::common;

use common::*;
use serde_json::Value;

/// Relative tolerance: the run is deterministic up to the AVX2 / portable element kernels and
/// the summation order; in single precision (the default) the kernels' f32 forces move a peak
/// by about 1e-7 of itself (tests/suite/fem_passage.rs), and the pins have 7 digits (rounding up to
/// 3e-7): 1e-6 lets only that through.
const TOL: f64 = 1e-6;

#[test]
fn small_fem_case_peaks_are_unchanged() {
    let case = include_str!("../common/fem_small.toml");
    let (_, o) = run_case("fem", &scratch("fem-regression-small"), case, true);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let v: Value = serde_json::from_str(&stdout(&o)).unwrap();
    let receiver = |name: &str, key: &str| {
        v["receivers"]
            .as_array()
            .unwrap()
            .iter()
            .find(|r| r["name"] == name)
            .map(|r| number(r, key))
            .unwrap()
    };
    for (what, got, pinned) in [
        ("max_downward", number(&v, "max_downward"), 1.564658e-3),
        ("rail", receiver("rail", "max_downward"), 1.361114e-3),
        ("sleeper", receiver("sleeper", "max_downward"), 1.116499e-3),
        (
            "ground_5m down",
            receiver("ground_5m", "max_downward"),
            7.092281e-5,
        ),
        (
            "ground_5m up",
            receiver("ground_5m", "max_upward"),
            1.823369e-4,
        ),
    ] {
        assert!(
            (got / pinned - 1.0).abs() < TOL,
            "{what}: {got:.6e} m, pinned {pinned:.6e} m"
        );
    }
}
