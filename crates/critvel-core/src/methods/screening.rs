//! Screening of many sites along a line by the dispersion method (thesis §4.5): the critical
//! speed (m/s) of every site under every track, and the line speed against the permissible
//! 70 % of it. A site without a critical speed is a row with its [`ScreenFailure`], never an
//! error of the whole screening. The sites are computed in parallel, each on one thread, and
//! the rows come in input order, so the result does not depend on the thread count.

use std::fmt;

use rayon::prelude::*;

use super::dispersion::{
    Crossing, DispersionError, DispersionOptions, DispersionWarning, NoCrossing, SoilDispersion,
    PERMISSIBLE_FRACTION,
};
use crate::physics::soil::dispersion::{Formulation, ModeSearch};
use crate::physics::soil::Profile;
use crate::physics::track::Track;
use crate::progress::{Stopped, Watch};

/// How a row came out.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Status {
    /// A critical speed was found and the line speed is at most 70 % of it.
    Passed,
    /// A critical speed was found, but the line speed is above 70 % of it.
    Failed,
    /// No critical speed: invalid site data, no crossing in the frequency range, or a failure
    /// of the method.
    Error,
}

/// Why a row does not pass.
#[derive(Debug, Clone, PartialEq)]
pub enum ScreenFailure {
    /// The line speed is above the permissible speed (both m/s).
    TooFast {
        /// The line speed (m/s).
        line_speed: f64,
        /// 70 % of the critical speed (m/s).
        permissible: f64,
    },
    /// The site's data is invalid: the reader's sentence, naming the layer, key and value.
    InvalidSite(String),
    /// The dispersion method failed on the site's soil or under the track.
    Method(DispersionError),
    /// The curves do not cross in the frequency range, with the result's warnings.
    NoCrossing(NoCrossing, Vec<DispersionWarning>),
}

impl ScreenFailure {
    /// The row's status for this failure.
    pub fn status(&self) -> Status {
        match self {
            Self::TooFast { .. } => Status::Failed,
            _ => Status::Error,
        }
    }
}

impl fmt::Display for ScreenFailure {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::TooFast {
                line_speed,
                permissible,
            } => write!(
                f,
                "line speed {line_speed:.2} m/s > permissible {permissible:.2} m/s (70 % of critical)"
            ),
            Self::InvalidSite(e) => write!(f, "invalid site: {e}"),
            Self::Method(e) => write!(f, "dispersion method failed: {e}"),
            Self::NoCrossing(why, warnings) => {
                write!(f, "{why}")?;
                warnings.iter().try_for_each(|w| write!(f, "; {w}"))
            }
        }
    }
}

/// One site under one track.
#[derive(Debug, Clone, PartialEq)]
pub struct Row {
    /// Index of the site, in input order.
    pub site: usize,
    /// Index of the track.
    pub track: usize,
    /// The critical crossing: speed (m/s) and frequency (Hz) on the fundamental mode.
    pub critical: Option<Crossing>,
    /// 70 % of the critical speed (m/s).
    pub permissible_speed: Option<f64>,
    /// Permissible speed minus line speed (m/s); negative when the site fails.
    pub margin: Option<f64>,
    /// Why the row does not pass; `None` when it passes.
    pub failure: Option<ScreenFailure>,
}

impl Row {
    fn new(
        site: usize,
        track: usize,
        critical: Result<Crossing, ScreenFailure>,
        line_speed: f64,
    ) -> Self {
        let (critical, failure) = match critical {
            Ok(c) => {
                let permissible = PERMISSIBLE_FRACTION * c.speed;
                let too_fast = (line_speed > permissible).then_some(ScreenFailure::TooFast {
                    line_speed,
                    permissible,
                });
                (Some(c), too_fast)
            }
            Err(e) => (None, Some(e)),
        };
        let permissible_speed = critical.map(|c| PERMISSIBLE_FRACTION * c.speed);
        Self {
            site,
            track,
            critical,
            permissible_speed,
            margin: permissible_speed.map(|p| p - line_speed),
            failure,
        }
    }

    /// Passed, failed or error.
    pub fn status(&self) -> Status {
        self.failure
            .as_ref()
            .map_or(Status::Passed, ScreenFailure::status)
    }
}

/// Screens the sites' soils (`soils`: each site's profile, or why its data is invalid) under
/// `tracks` on the frequency grid (Hz) against `line_speed` (m/s): one row per site and track,
/// site by site in input order, tracks in the given order. `watch` gets a stage "screening
/// sites" of one unit per site and is asked before each site whether to stop.
pub fn screen(
    soils: &[Result<&Profile, &str>],
    tracks: &[&Track],
    frequencies: &[f64],
    formulation: Formulation,
    line_speed: f64,
    watch: &dyn Watch,
) -> Result<Vec<Row>, Stopped> {
    let options = DispersionOptions {
        search: ModeSearch {
            modes: 1,
            ..Default::default()
        },
        formulation,
    };
    watch.start("screening sites", soils.len() as u64);
    let rows: Result<Vec<Vec<Row>>, Stopped> = soils
        .par_iter()
        .enumerate()
        .map(|(i, soil)| {
            Stopped::check(watch)?;
            // The site's soil curves, computed once for all tracks.
            let soil = soil
                .map_err(|e| ScreenFailure::InvalidSite(e.to_string()))
                .and_then(|p| {
                    SoilDispersion::new(p, frequencies, &options).map_err(ScreenFailure::Method)
                });
            let rows = tracks
                .iter()
                .enumerate()
                .map(|(t, track)| Row::new(i, t, critical(&soil, track), line_speed))
                .collect();
            watch.advance(1);
            Ok(rows)
        })
        .collect();
    watch.finish();
    Ok(rows?.into_iter().flatten().collect())
}

/// The critical crossing of `track` on the site's soil, or why there is none.
fn critical(
    soil: &Result<SoilDispersion, ScreenFailure>,
    track: &Track,
) -> Result<Crossing, ScreenFailure> {
    let soil = soil.as_ref().map_err(Clone::clone)?;
    let result = soil.with_track(track).map_err(ScreenFailure::Method)?;
    result
        .critical()
        .ok_or_else(|| ScreenFailure::NoCrossing(result.curve_ranges(), result.warnings()))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::methods::dispersion::linear_grid;
    use crate::physics::soil::{Layer, Material};
    use crate::physics::track::BallastedTrack;
    use crate::progress::Unwatched;

    /// Thesis Profile 3 under the Table 4.1 ballasted track: 78.2 m/s (Table 4.2: 78.3 m/s,
    /// as in the module docs of [`crate::methods::dispersion`]).
    fn profile3() -> (Profile, Track) {
        let soil = |e: f64, nu: f64| Material::new(e, nu, 2000.0, 0.0).unwrap();
        let profile = Profile::new(
            vec![
                Layer::new(2.0, soil(30e6, 0.35)).unwrap(),
                Layer::new(4.0, soil(40e6, 0.35)).unwrap(),
            ],
            soil(75e6, 0.40),
        );
        let track = Track::Ballasted(BallastedTrack {
            rail_bending_stiffness: 12.9e6,
            rail_mass: 120.0,
            railpad_stiffness: 5e8,
            railpad_damping: 2.5e5,
            sleeper_mass: 490.0,
            ballast_height: 0.35,
            ballast_youngs_modulus: 130e6,
            ballast_density: 1700.0,
            half_width: 1.25,
            ballast_alpha: 0.5,
            foundation_stiffness: 0.0,
            ballast_damping: 0.0,
        });
        (profile, track)
    }

    #[test]
    fn rows_pass_fail_or_say_why_in_input_order() {
        let (profile, track) = profile3();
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
        let (profile, track) = profile3();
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
        let (profile, track) = profile3();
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
}
