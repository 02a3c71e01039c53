//! The axes of a contour plot: round ticks with their labels.

use plotters::coord::ranged1d::{DefaultFormatting, KeyPointHint};
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;

/// A linear f64 axis with the given ticks (plotters' own `WithKeyPoints` has no label
/// formatter).
pub(super) struct TickAxis {
    range: RangedCoordf64,
    ticks: Vec<f64>,
}

impl TickAxis {
    pub(super) fn new(lo: f64, hi: f64, ticks: Vec<f64>) -> Self {
        TickAxis {
            range: (lo..hi).into(),
            ticks,
        }
    }
}

impl Ranged for TickAxis {
    type FormatOption = DefaultFormatting;
    type ValueType = f64;

    fn map(&self, value: &f64, limit: (i32, i32)) -> i32 {
        self.range.map(value, limit)
    }

    fn key_points<Hint: KeyPointHint>(&self, hint: Hint) -> Vec<f64> {
        if hint.weight().allow_light_points() {
            Vec::new()
        } else {
            self.ticks.clone()
        }
    }

    fn range(&self) -> std::ops::Range<f64> {
        self.range.range()
    }
}

/// Ticks at a round step (1, 2 or 5 times a power of ten) within [lo, hi], at most `max_n` of
/// them (at least 2 where the range allows), and the decimals that step needs.
pub(super) fn nice_ticks(lo: f64, hi: f64, max_n: usize) -> (Vec<f64>, usize) {
    let span = hi - lo;
    if !span.is_finite() || span <= 0.0 {
        return (vec![lo], 0);
    }
    let mut exp = (span / max_n.max(2) as f64).log10().floor() as i32 - 1;
    loop {
        for m in [1.0, 2.0, 5.0] {
            let step = m * 10f64.powi(exp);
            let first = (lo / step - 1e-9).ceil() as i64;
            let last = (hi / step + 1e-9).floor() as i64;
            if last - first < max_n as i64 {
                let ticks = (first..=last).map(|k| k as f64 * step).collect();
                return (ticks, (-exp).max(0) as usize);
            }
        }
        exp += 1;
    }
}

/// `v` with `decimals` decimals, never "-0".
pub(super) fn fmt_tick(v: f64, decimals: usize) -> String {
    let s = format!("{v:.decimals$}");
    if s.trim_start_matches('-')
        .chars()
        .all(|c| c == '0' || c == '.')
    {
        s.trim_start_matches('-').to_string()
    } else {
        s
    }
}
