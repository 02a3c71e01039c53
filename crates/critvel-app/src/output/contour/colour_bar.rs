//! The colour bar beside a contour plot and its diverging colour map.

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::axis::{fmt_tick, nice_ticks};
use super::{BAR_GAP, BAR_TICK, BAR_WIDTH, DESC_FONT, FONT, TICK_FONT};

/// The colour bar right of the plot: its ticks from -vmax to +vmax, their labels and the widest
/// label's width (px).
pub(super) struct ColourBar {
    vmax: f64,
    ticks: Vec<f64>,
    labels: Vec<String>,
    label_width: u32,
}

impl ColourBar {
    pub(super) fn new<DB: DrawingBackend>(root: &DrawingArea<DB, Shift>, vmax: f64) -> Self {
        let (ticks, decimals) = nice_ticks(-vmax, vmax, 11);
        let labels: Vec<String> = ticks.iter().map(|&t| fmt_tick(t, decimals)).collect();
        let tick_font: TextStyle = (FONT, TICK_FONT).into();
        let label_width = labels
            .iter()
            .map(|t| root.estimate_text_size(t, &tick_font).map_or(0, |(w, _)| w))
            .max()
            .unwrap_or(0);
        ColourBar {
            vmax,
            ticks,
            labels,
            label_width,
        }
    }

    /// The room (px) the bar, its ticks, labels and description take right of the plot.
    pub(super) fn room(&self) -> u32 {
        BAR_GAP + BAR_WIDTH + BAR_TICK as u32 + 6 + self.label_width + 16 + DESC_FONT + 6 + 16
    }

    /// Draws the bar beside the plot (its right edge at `plot_right`, its pixel rows `rows`),
    /// aligned with it: value +vmax at the top; `description` rotated right of the labels.
    pub(super) fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        plot_right: i32,
        rows: std::ops::Range<i32>,
        description: &str,
    ) -> Result<(), String>
    where
        DB::ErrorType: 'static,
    {
        let err = crate::output::plot::drawing_error::<DB::ErrorType>;
        let vmax = self.vmax;
        let (top, bottom) = (rows.start, rows.end);
        let left = plot_right + BAR_GAP as i32;
        let right = left + BAR_WIDTH as i32;
        let h = f64::from((bottom - top).max(1));
        for r in top..bottom {
            let t = 1.0 - 2.0 * (f64::from(r - top) + 0.5) / h;
            root.draw(&Rectangle::new(
                [(left, r), (right, r + 1)],
                diverging(t).filled(),
            ))
            .map_err(err)?;
        }
        root.draw(&Rectangle::new(
            [(left, top), (right, bottom)],
            BLACK.stroke_width(1),
        ))
        .map_err(err)?;
        let tick_font: TextStyle = (FONT, TICK_FONT).into();
        let tick_style = tick_font
            .color(&BLACK)
            .pos(Pos::new(HPos::Left, VPos::Center));
        for (t, label) in self.ticks.iter().zip(&self.labels) {
            let r = top + ((vmax - t) / (2.0 * vmax) * h).round() as i32;
            root.draw(&PathElement::new(
                vec![(right, r), (right + BAR_TICK, r)],
                BLACK.stroke_width(1),
            ))
            .map_err(err)?;
            root.draw_text(label, &tick_style, (right + BAR_TICK + 6, r))
                .map_err(err)?;
        }
        let desc_font: TextStyle = (FONT, DESC_FONT).into();
        let desc_style = desc_font
            .color(&BLACK)
            .transform(FontTransform::Rotate270)
            .pos(Pos::new(HPos::Center, VPos::Top));
        let desc_x = right + BAR_TICK + 6 + self.label_width as i32 + 16;
        root.draw_text(description, &desc_style, (desc_x, (top + bottom) / 2))
            .map_err(err)?;
        Ok(())
    }
}

/// The diverging colour map for `t` in [-1, 1] (clamped): dark blue at -1, white at 0, dark red
/// at +1, through lighter tints in between.
pub(crate) fn diverging(t: f64) -> RGBColor {
    // Stops at |t| = 0, 0.25, 0.5, 0.75, 1.
    const RED: [[f64; 3]; 5] = [
        [255.0, 255.0, 255.0],
        [252.0, 208.0, 184.0],
        [240.0, 134.0, 102.0],
        [208.0, 50.0, 44.0],
        [165.0, 0.0, 20.0],
    ];
    const BLUE: [[f64; 3]; 5] = [
        [255.0, 255.0, 255.0],
        [196.0, 220.0, 240.0],
        [112.0, 168.0, 220.0],
        [40.0, 100.0, 184.0],
        [12.0, 42.0, 132.0],
    ];
    let t = if t.is_nan() { 0.0 } else { t.clamp(-1.0, 1.0) };
    let stops = if t < 0.0 { &BLUE } else { &RED };
    let s = t.abs() * 4.0;
    let k = (s.floor() as usize).min(3);
    let f = s - k as f64;
    let c = |m: usize| (stops[k][m] + (stops[k + 1][m] - stops[k][m]) * f).round() as u8;
    RGBColor(c(0), c(1), c(2))
}
