//! The line figures of `critvel fem`: the receivers' vertical displacement against time
//! (thesis fig. 6.17-6.18 style), track receivers in one panel and ground receivers in a
//! second, as PNG and SVG.

use std::path::Path;

use anyhow::Result;
use critvel_core::methods::fem::passage::PassageResult;
use critvel_core::methods::fem::receivers::Receiver;

use crate::case::fem::FemCase;
use crate::output::plot::{Curve, LineChart, COLORS};

/// `rail_history.png/svg`: the rail and sleeper receivers (mm, downward +) against time, and
/// the ground receivers in a second panel when there are any.
pub(super) fn rail_history(fem: &FemCase, result: &PassageResult, out: &Path) -> Result<()> {
    let is_track = |r: &Receiver| matches!(r, Receiver::Rail { .. } | Receiver::Sleeper { .. });
    let mut charts = Vec::new();
    for (track, what) in [(true, "track"), (false, "ground")] {
        let chosen: Vec<usize> = (0..fem.run.receivers.len())
            .filter(|&i| is_track(&fem.run.receivers[i].1) == track)
            .collect();
        if chosen.is_empty() {
            continue;
        }
        let values = chosen.iter().flat_map(|&i| result.histories[i].iter());
        let (lo, hi) = values.fold((0.0_f64, 0.0_f64), |(a, b), &v| (a.min(v), b.max(v)));
        let pad = 0.08 * ((hi - lo) * 1e3).max(1e-6);
        charts.push(LineChart {
            title: format!(
                "{what} receivers, {:.1} m/s ({:.0} km/h)",
                fem.run.passage.speed,
                3.6 * fem.run.passage.speed
            ),
            x_label: "time (s)".into(),
            y_label: "displacement (mm, down +)".into(),
            x_range: (0.0, result.times.last().copied().unwrap_or(1.0).max(1e-6)),
            y_range: (lo * 1e3 - pad, hi * 1e3 + pad),
            curves: chosen
                .iter()
                .enumerate()
                .map(|(c, &i)| Curve {
                    label: fem.run.receivers[i].0.clone(),
                    points: result
                        .times
                        .iter()
                        .zip(&result.histories[i])
                        .map(|(&t, &u)| (t, Some(u * 1e3)))
                        .collect(),
                    color: COLORS[c % COLORS.len()],
                    dashed: c >= COLORS.len(),
                    width: 2,
                })
                .collect(),
            levels: vec![],
            markers: vec![],
            legend_upper: true,
        });
    }
    if charts.is_empty() {
        return Ok(());
    }
    let (png, svg) = (out.join("rail_history.png"), out.join("rail_history.svg"));
    match charts.as_slice() {
        [one] => one.write(&png, &svg),
        _ => LineChart::write_grid(&charts, 1, &png, &svg),
    }
}
