//! What a dispersion result says beyond its crossings: why it has no critical speed
//! ([`NoCrossing`]) and what may make it incomplete ([`DispersionWarning`]). Every front end
//! reports the same sentences (their `Display`).

use std::fmt;

use super::{DispersionResult, Unlocated};
use crate::numerics::span;

/// Why a result has no critical speed: the track curve and the fundamental soil mode do not
/// cross on the grid.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NoCrossing {
    /// The grid's first and last frequency (Hz).
    pub frequency_range: (f64, f64),
    /// The range (m/s) of the track's bending branch on the grid; `None` where it has none.
    pub track_speeds: Option<(f64, f64)>,
    /// The range (m/s) of the fundamental soil mode on the grid; `None` where it has none.
    pub soil_speeds: Option<(f64, f64)>,
}

impl fmt::Display for NoCrossing {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let speeds =
            |v: Option<(f64, f64)>| v.map_or("none".into(), |(a, b)| format!("{a:.1}-{b:.1} m/s"));
        write!(
            f,
            "no crossing of the track curve with the fundamental soil mode between {} and {} Hz: \
             track phase velocity {}, soil fundamental mode {}; widen [frequencies]",
            self.frequency_range.0,
            self.frequency_range.1,
            speeds(self.track_speeds),
            speeds(self.soil_speeds),
        )
    }
}

/// Something that may make a result incomplete.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum DispersionWarning {
    /// The fundamental soil mode is not trapped (it is faster than the half-space shear wave)
    /// at `count` of the grid's `of` frequencies, between `range.0` and `range.1` Hz: there is
    /// no soil curve and no crossing there.
    Untrapped {
        /// Grid frequencies without a trapped fundamental mode.
        count: usize,
        /// Grid frequencies in all.
        of: usize,
        /// The first and last of them (Hz).
        range: (f64, f64),
    },
    /// A crossing bracketed by the grid that the root search could not locate.
    Unlocated(Unlocated),
}

impl fmt::Display for DispersionWarning {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Untrapped { count, of, range } => write!(
                f,
                "the fundamental soil mode is not trapped (faster than the half-space shear wave, it leaks) at {count} of {of} \
                 grid frequencies, between {} and {} Hz: no soil curve and no crossing there",
                range.0, range.1
            ),
            Self::Unlocated(u) => write!(
                f,
                "a crossing of track branch {} with soil mode {} lies between {} and {} Hz but could not be \
                 located (a curve ends inside the interval): refine [frequencies]",
                u.track_branch, u.soil_mode, u.frequency_range.0, u.frequency_range.1
            ),
        }
    }
}

impl DispersionResult {
    /// Why there is no critical speed; `None` when there is one ([`DispersionResult::critical`]).
    pub fn no_crossing(&self) -> Option<NoCrossing> {
        self.critical().is_none().then(|| self.curve_ranges())
    }

    /// The grid's and both curves' ranges, as [`NoCrossing`] reports them.
    pub(crate) fn curve_ranges(&self) -> NoCrossing {
        let end = |f: Option<&f64>| f.copied().unwrap_or(f64::NAN);
        NoCrossing {
            frequency_range: (end(self.frequencies.first()), end(self.frequencies.last())),
            track_speeds: span(self.track.iter().filter_map(|t| t[0])),
            soil_speeds: self
                .soil
                .first()
                .and_then(|fundamental| span(fundamental.iter().flatten().copied())),
        }
    }

    /// The warnings of the result: an untrapped fundamental mode, then every crossing that
    /// could not be located.
    pub fn warnings(&self) -> Vec<DispersionWarning> {
        let untrapped = self.untrapped_frequencies();
        let mut w = Vec::new();
        if let (Some(a), Some(b)) = (untrapped.first(), untrapped.last()) {
            w.push(DispersionWarning::Untrapped {
                count: untrapped.len(),
                of: self.frequencies.len(),
                range: (*a, *b),
            });
        }
        w.extend(
            self.unlocated
                .iter()
                .copied()
                .map(DispersionWarning::Unlocated),
        );
        w
    }
}
