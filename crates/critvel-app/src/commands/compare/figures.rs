//! The figure of `critvel compare`, `comparison.png/svg`: the runs overlaid in the style of
//! the daf and fem figures, one colour per run (thesis fig. 7.12-7.14, 7.20 style).

use std::path::Path;

use anyhow::Result;

use super::{Compared, Data, Peak};
use crate::output::plot::{Curve, LineChart, COLORS};

/// The colour and dash of run `i`: the fem figures' colours in order, dashed once they repeat.
fn style(i: usize) -> (plotters::style::RGBColor, bool) {
    (COLORS[i % COLORS.len()], i >= COLORS.len())
}

/// Single-speed fem runs: the receiver's displacement (mm, downward +) against time.
pub(super) fn histories(runs: &[Compared], receiver: &str, out: &Path) -> Result<()> {
    let mut curves = Vec::new();
    let (mut lo, mut hi, mut end) = (0.0_f64, 0.0_f64, 0.0_f64);
    for (i, run) in runs.iter().enumerate() {
        let Data::History(h) = &run.data else {
            continue;
        };
        for &(t, u) in h {
            (lo, hi, end) = (lo.min(u * 1e3), hi.max(u * 1e3), end.max(t));
        }
        let (color, dashed) = style(i);
        curves.push(Curve {
            label: run.label.clone(),
            points: h.iter().map(|&(t, u)| (t, Some(u * 1e3))).collect(),
            color,
            dashed,
            width: 2,
        });
    }
    let pad = 0.08 * (hi - lo).max(1e-6);
    LineChart {
        title: format!("receiver {receiver}: displacement against time"),
        x_label: "time (s)".into(),
        y_label: "displacement (mm, down +)".into(),
        x_range: (0.0, end.max(1e-6)),
        y_range: (lo - pad, hi + pad),
        curves,
        levels: vec![],
        markers: vec![],
        legend_upper: true,
    }
    .write(&out.join("comparison.png"), &out.join("comparison.svg"))
}

/// daf and fem speeds runs: the largest settlement (solid) and uplift (dashed, thinner) against
/// speed (mm), one colour per run.
pub(super) fn peaks(runs: &[Compared], out: &Path) -> Result<()> {
    let mut curves = Vec::new();
    let (mut lo, mut hi, mut top) = (f64::INFINITY, f64::NEG_INFINITY, 0.0_f64);
    for (i, run) in runs.iter().enumerate() {
        let Data::Peaks(p) = &run.data else {
            continue;
        };
        let mut p: Vec<_> = p.iter().collect();
        p.sort_by(|a, b| a.speed.total_cmp(&b.speed));
        for r in &p {
            lo = lo.min(r.speed);
            hi = hi.max(r.speed);
            top = top.max(r.max_downward.max(r.max_upward) * 1e3);
        }
        let (color, _) = style(i);
        let line = |what: &str, dashed: bool, width: u32, value: fn(&Peak) -> f64| Curve {
            label: format!("{}: {what}", run.label),
            points: p.iter().map(|r| (r.speed, Some(value(r) * 1e3))).collect(),
            color,
            dashed,
            width,
        };
        curves.push(line("settlement", false, 3, |r| r.max_downward));
        curves.push(line("uplift", true, 2, |r| r.max_upward));
    }
    let span = (hi - lo).max(1.0);
    let top = top.max(1e-6);
    LineChart {
        title: "peak rail displacement against speed".into(),
        x_label: "train speed (m/s)".into(),
        y_label: "peak rail displacement (mm)".into(),
        x_range: (lo - 0.05 * span, hi + 0.05 * span),
        // Room above the curves for the legend, two entries per run.
        y_range: (-0.05 * top, 1.35 * top),
        curves,
        levels: vec![],
        markers: vec![],
        legend_upper: true,
    }
    .write(&out.join("comparison.png"), &out.join("comparison.svg"))
}
