use super::*;
use crate::physics::soil::Material;
use crate::physics::track::BeamTrack;

fn soil() -> Profile {
    Profile::half_space(Material::new(75e6, 0.40, 2000.0, 0.0).unwrap())
}

fn beam() -> Track {
    Track::Beam(BeamTrack {
        rail_bending_stiffness: 12.9e6,
        rail_mass: 120.0,
        foundation_stiffness: 0.0,
    })
}

fn error(frequencies: &[f64], options: &DispersionOptions) -> DispersionError {
    critical_speed(&soil(), &beam(), frequencies, options).unwrap_err()
}

#[test]
fn grid_errors_are_typed_and_keep_their_messages() {
    let o = DispersionOptions::default();
    assert_eq!(error(&[], &o), DispersionError::Grid(GridError::Empty));
    let e = error(&[1.0, -2.0], &o);
    assert_eq!(
        e,
        DispersionError::Grid(GridError::NotPositive {
            index: 1,
            frequency: -2.0
        })
    );
    assert_eq!(
        e.to_string(),
        "frequency grid: frequency -2 Hz is not a finite number > 0"
    );
    let e = error(&[1.0, 5.0, 5.0], &o);
    assert_eq!(
        e,
        DispersionError::Grid(GridError::NotIncreasing {
            index: 2,
            previous: 5.0,
            next: 5.0
        })
    );
    assert_eq!(
        e.to_string(),
        "frequency grid: frequencies must be strictly increasing (5 Hz then 5 Hz)"
    );
}

#[test]
fn mode_search_options_are_checked() {
    let with = |search: ModeSearch| DispersionOptions {
        search,
        ..Default::default()
    };
    let d = ModeSearch::default();
    let key = |search: ModeSearch| match error(&[1.0, 2.0], &with(search)) {
        DispersionError::Parameter(p) => p.name,
        e => panic!("not a parameter error: {e}"),
    };
    assert_eq!(key(ModeSearch { modes: 0, ..d }), "modes");
    assert_eq!(
        key(ModeSearch {
            scan_step: 0.0,
            ..d
        }),
        "scan_step"
    );
    assert_eq!(
        key(ModeSearch {
            scan_step: f64::NAN,
            ..d
        }),
        "scan_step"
    );
    assert_eq!(
        key(ModeSearch {
            tolerance: -1.0,
            ..d
        }),
        "tolerance"
    );
}
