//! Filled contour (heat-map) plots of a scalar field on a rectilinear grid, as PNG and SVG: e.g.
//! the ground surface vertical displacement around a moving train (the "Mach cone" view).
//!
//! Every grid cell is drawn as real rectangles in data coordinates (so graded grids come out
//! right), split into bilinear subcells where a cell is large on screen. The colour map is
//! diverging and symmetric about zero: blue for negative values, white at zero, red for positive.

use std::path::Path;

use anyhow::{anyhow, bail, Result};
use plotters::coord::ranged1d::{DefaultFormatting, KeyPointHint};
use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::plot::{register_font, FONT};

/// Image size (px), PNG and SVG.
const SIZE: (u32, u32) = (1600, 700);
/// Largest side (px) of a bilinear subcell on screen; larger cells are split.
const SUBCELL_PX: f64 = 5.0;
/// Most subcells per cell and axis.
const MAX_SUB: usize = 64;
/// Colour bar: gap to the plot, bar width, tick length (px).
const BAR_GAP: u32 = 28;
const BAR_WIDTH: u32 = 38;
const BAR_TICK: i32 = 8;
const TITLE_FONT: u32 = 28;
const DESC_FONT: u32 = 24;
const TICK_FONT: u32 = 22;
const MARKER_FONT: u32 = 18;

/// A filled contour of `values` (node values, x fastest: values[i + nx_nodes * j]) on the
/// rectilinear grid x (nodes), y (nodes).
pub struct Contour<'a> {
    pub title: String,
    /// e.g. "distance along the track (m)"
    pub x_label: String,
    /// e.g. "distance from the track centre (m)"
    pub y_label: String,
    /// e.g. "vertical displacement, downward (mm)"
    pub colorbar_label: String,
    pub x: &'a [f64],
    pub y: &'a [f64],
    pub values: &'a [f64],
    /// Mirror the field about y = 0 (the model is a half model with a symmetry plane at y = 0):
    /// draw y in [-ymax, ymax].
    pub mirror: bool,
    /// Optional markers (x, y, label), e.g. the axle positions at that time, drawn as small
    /// black triangles (labels above them; an empty label draws none).
    pub markers: Vec<(f64, f64, String)>,
}

/// One filled rectangle in data coordinates: x from `x0` to `x1`, y from `y0` to `y1`.
struct Patch {
    x0: f64,
    x1: f64,
    y0: f64,
    y1: f64,
    color: RGBColor,
}

impl Contour<'_> {
    /// Writes the plot as PNG (1600x700 px) and SVG (same size) to the two paths.
    pub fn write(&self, png: &Path, svg: &Path) -> Result<()> {
        self.validate()?;
        register_font();
        self.draw(BitMapBackend::new(png, SIZE).into_drawing_area())
            .map_err(|e| anyhow!("cannot draw {}: {e}", png.display()))?;
        self.draw(SVGBackend::new(svg, SIZE).into_drawing_area())
            .map_err(|e| anyhow!("cannot draw {}: {e}", svg.display()))?;
        Ok(())
    }

    fn validate(&self) -> Result<()> {
        let (nx, ny) = (self.x.len(), self.y.len());
        let name = &self.title;
        if nx < 2 || ny < 2 {
            bail!("contour plot '{name}': need at least 2 grid nodes per axis, got {nx} x {ny}");
        }
        check_axis(name, "x", self.x)?;
        check_axis(name, "y", self.y)?;
        if self.values.len() != nx * ny {
            bail!(
                "contour plot '{name}': {} values for a grid of {nx} x {ny} nodes (expected {})",
                self.values.len(),
                nx * ny
            );
        }
        if let Some(k) = self.values.iter().position(|v| !v.is_finite()) {
            bail!(
                "contour plot '{name}': value at node (i = {}, j = {}) is not finite ({})",
                k % nx,
                k / nx,
                self.values[k]
            );
        }
        if self.mirror && self.y[0] < 0.0 {
            bail!(
                "contour plot '{name}': mirroring about y = 0 needs y >= 0 (a half model), but y \
                 starts at {}",
                self.y[0]
            );
        }
        if let Some((x, y, label)) = self
            .markers
            .iter()
            .find(|(x, y, _)| !x.is_finite() || !y.is_finite())
        {
            bail!("contour plot '{name}': marker '{label}' is not at a finite point ({x}, {y})");
        }
        Ok(())
    }

    /// The colour limit: max |value|, or 1 for an all-zero field.
    fn limit(&self) -> f64 {
        let m = self.values.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        if m > 0.0 {
            m
        } else {
            1.0
        }
    }

    /// The drawn data range ((x0, x1), (y0, y1)).
    fn range(&self) -> ((f64, f64), (f64, f64)) {
        let x = (self.x[0], self.x[self.x.len() - 1]);
        let ymax = self.y[self.y.len() - 1];
        let y = if self.mirror {
            (-ymax, ymax)
        } else {
            (self.y[0], ymax)
        };
        (x, y)
    }

    /// The field as rectangles (upper half only when mirrored), with `sx`, `sy` the pixels per
    /// data unit. Each cell gets bilinear subcells no larger than about `SUBCELL_PX` on screen;
    /// runs of equal colour along x are merged. Each rectangle reaches one pixel further in +x
    /// and +y (within the plot) so that neighbours overlap and no seams show.
    fn patches(&self, sx: f64, sy: f64, vmax: f64) -> Vec<Patch> {
        let (nx, ny) = (self.x.len(), self.y.len());
        let ((_, xe), (_, ye)) = self.range();
        let (ex, ey) = (1.0 / sx.max(1e-300), 1.0 / sy.max(1e-300));
        let subs = |d: f64, s: f64| ((d * s / SUBCELL_PX).ceil() as usize).clamp(1, MAX_SUB);
        let nsx: Vec<usize> = self.x.windows(2).map(|w| subs(w[1] - w[0], sx)).collect();
        let v = |i: usize, j: usize| self.values[i + nx * j];
        let mut out = Vec::new();
        for j in 0..ny - 1 {
            let (ya, yb) = (self.y[j], self.y[j + 1]);
            let nsy = subs(yb - ya, sy);
            for q in 0..nsy {
                let y0 = ya + (yb - ya) * q as f64 / nsy as f64;
                let y1 = (ya + (yb - ya) * (q + 1) as f64 / nsy as f64 + ey).min(ye);
                let eta = (q as f64 + 0.5) / nsy as f64;
                let mut run: Option<Patch> = None;
                for (i, (&n, w)) in nsx.iter().zip(self.x.windows(2)).enumerate() {
                    let (xa, xb) = (w[0], w[1]);
                    // Bilinear along y at this subrow, on the two cell edges.
                    let left = v(i, j) * (1.0 - eta) + v(i, j + 1) * eta;
                    let right = v(i + 1, j) * (1.0 - eta) + v(i + 1, j + 1) * eta;
                    for p in 0..n {
                        let xi = (p as f64 + 0.5) / n as f64;
                        let color = diverging((left * (1.0 - xi) + right * xi) / vmax);
                        let x0 = xa + (xb - xa) * p as f64 / n as f64;
                        let x1 = xa + (xb - xa) * (p + 1) as f64 / n as f64;
                        match &mut run {
                            Some(r) if r.color == color => r.x1 = x1,
                            _ => {
                                if let Some(r) = run.take() {
                                    out.push(r);
                                }
                                run = Some(Patch {
                                    x0,
                                    x1,
                                    y0,
                                    y1,
                                    color,
                                });
                            }
                        }
                    }
                }
                out.extend(run);
            }
        }
        for r in &mut out {
            r.x1 = (r.x1 + ex).min(xe);
        }
        out
    }

    fn draw<DB: DrawingBackend>(&self, root: DrawingArea<DB, Shift>) -> Result<(), String>
    where
        DB::ErrorType: 'static,
    {
        let err = super::plot::drawing_error::<DB::ErrorType>;
        root.fill(&WHITE).map_err(err)?;
        let vmax = self.limit();
        // Colour bar ticks first: their width sets the room the bar needs on the right.
        let bar = ColourBar::new(&root, vmax);
        let area = root
            .margin(12, 0, 0, 0)
            .titled(&self.title, (FONT, TITLE_FONT))
            .map_err(err)?;
        let (w, _) = area.dim_in_pixel();
        let (main, _) = area.split_horizontally(w.saturating_sub(bar.room()));
        let mut chart = self.axes(&main)?;
        self.draw_field(&mut chart, vmax)?;
        self.draw_markers(&root, &chart)?;
        let (px, py) = chart.plotting_area().get_pixel_range();
        bar.draw(&root, px.end, py, &self.colorbar_label)?;
        root.present().map_err(err)?;
        Ok(())
    }

    /// The chart on `area` with its axes, ticks and labels (no mesh lines).
    fn axes<'a, DB: DrawingBackend>(
        &self,
        area: &'a DrawingArea<DB, Shift>,
    ) -> Result<Chart<'a, DB>, String>
    where
        DB::ErrorType: 'static,
    {
        let err = super::plot::drawing_error::<DB::ErrorType>;
        let ((x0, x1), (y0, y1)) = self.range();
        let (x_ticks, x_dec) = nice_ticks(x0, x1, 13);
        let (y_ticks, y_dec) = nice_ticks(y0, y1, 9);
        let mut chart = ChartBuilder::on(area)
            .margin_top(12)
            .margin_left(15)
            .margin_right(5)
            .margin_bottom(10)
            .x_label_area_size(70)
            .y_label_area_size(95)
            .build_cartesian_2d(
                TickAxis::new(x0, x1, x_ticks),
                TickAxis::new(y0, y1, y_ticks),
            )
            .map_err(err)?;
        let fx = |v: &f64| fmt_tick(*v, x_dec);
        let fy = |v: &f64| fmt_tick(*v, y_dec);
        let tick_font: TextStyle = (FONT, TICK_FONT).into();
        let desc_font: TextStyle = (FONT, DESC_FONT).into();
        chart
            .configure_mesh()
            .disable_mesh()
            .x_desc(&self.x_label)
            .y_desc(&self.y_label)
            .x_label_formatter(&fx)
            .y_label_formatter(&fy)
            .label_style(tick_font)
            .axis_desc_style(desc_font)
            .set_all_tick_mark_size(BAR_TICK)
            .draw()
            .map_err(err)?;
        Ok(chart)
    }

    /// The field's patches (mirrored below y = 0 for a half model) and the frame around it.
    fn draw_field<DB: DrawingBackend>(
        &self,
        chart: &mut Chart<'_, DB>,
        vmax: f64,
    ) -> Result<(), String>
    where
        DB::ErrorType: 'static,
    {
        let err = super::plot::drawing_error::<DB::ErrorType>;
        let ((x0, x1), (y0, y1)) = self.range();
        let (px, py) = chart.plotting_area().get_pixel_range();
        let sx = f64::from(px.end - px.start) / (x1 - x0);
        let sy = f64::from(py.end - py.start) / (y1 - y0);
        let patches = self.patches(sx, sy, vmax);
        let rect = |x0: f64, x1: f64, y0: f64, y1: f64, c: RGBColor| {
            Rectangle::new([(x0, y0), (x1, y1)], c.filled())
        };
        chart
            .draw_series(
                patches
                    .iter()
                    .map(|p| rect(p.x0, p.x1, p.y0, p.y1, p.color)),
            )
            .map_err(err)?;
        if self.mirror {
            let ey = 1.0 / sy.max(1e-300);
            chart
                .draw_series(patches.iter().map(|p| {
                    let top = (-p.y0 + ey).min(y1);
                    rect(p.x0, p.x1, -p.y1 + ey, top, p.color)
                }))
                .map_err(err)?;
        }
        chart
            .draw_series(std::iter::once(Rectangle::new(
                [(x0, y0), (x1, y1)],
                BLACK.stroke_width(1),
            )))
            .map_err(err)?;
        Ok(())
    }

    /// The markers within the plot: downward triangles (loads) with labels above, skipping a
    /// label that would overlap the previous one.
    fn draw_markers<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        chart: &Chart<'_, DB>,
    ) -> Result<(), String>
    where
        DB::ErrorType: 'static,
    {
        let err = super::plot::drawing_error::<DB::ErrorType>;
        let ((x0, x1), (y0, y1)) = self.range();
        let mut last_right = i32::MIN;
        let label_font: TextStyle = (FONT, MARKER_FONT).into();
        let mut markers: Vec<_> = self
            .markers
            .iter()
            .filter(|(x, y, _)| (x0..=x1).contains(x) && (y0..=y1).contains(y))
            .collect();
        markers.sort_by(|a, b| a.0.total_cmp(&b.0));
        for (x, y, label) in markers {
            let (cx, cy) = chart.backend_coord(&(*x, *y));
            let tri = |s: i32| vec![(cx - s, cy - s), (cx + s, cy - s), (cx, cy + s)];
            root.draw(&Polygon::new(tri(8), WHITE.filled()))
                .map_err(err)?;
            root.draw(&Polygon::new(tri(6), BLACK.filled()))
                .map_err(err)?;
            if label.is_empty() {
                continue;
            }
            let (tw, th) = root.estimate_text_size(label, &label_font).map_err(err)?;
            let (tw, th) = (tw as i32, th as i32);
            let left = cx - tw / 2 - 3;
            if left <= last_right + 4 {
                continue;
            }
            last_right = cx + tw / 2 + 3;
            let bottom = cy - 11;
            root.draw(&Rectangle::new(
                [(left, bottom - th - 4), (last_right, bottom)],
                WHITE.mix(0.8).filled(),
            ))
            .map_err(err)?;
            let style = label_font
                .color(&BLACK)
                .pos(Pos::new(HPos::Center, VPos::Bottom));
            root.draw_text(label, &style, (cx, bottom - 2))
                .map_err(err)?;
        }
        Ok(())
    }
}

/// The chart of a contour plot: its two tick axes.
type Chart<'a, DB> = ChartContext<'a, DB, Cartesian2d<TickAxis, TickAxis>>;

/// The colour bar right of the plot: its ticks from -vmax to +vmax, their labels and the widest
/// label's width (px).
struct ColourBar {
    vmax: f64,
    ticks: Vec<f64>,
    labels: Vec<String>,
    label_width: u32,
}

impl ColourBar {
    fn new<DB: DrawingBackend>(root: &DrawingArea<DB, Shift>, vmax: f64) -> Self {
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
    fn room(&self) -> u32 {
        BAR_GAP + BAR_WIDTH + BAR_TICK as u32 + 6 + self.label_width + 16 + DESC_FONT + 6 + 16
    }

    /// Draws the bar beside the plot (its right edge at `plot_right`, its pixel rows `rows`),
    /// aligned with it: value +vmax at the top; `description` rotated right of the labels.
    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        plot_right: i32,
        rows: std::ops::Range<i32>,
        description: &str,
    ) -> Result<(), String>
    where
        DB::ErrorType: 'static,
    {
        let err = super::plot::drawing_error::<DB::ErrorType>;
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

/// A linear f64 axis with the given ticks (plotters' own `WithKeyPoints` has no label
/// formatter).
struct TickAxis {
    range: RangedCoordf64,
    ticks: Vec<f64>,
}

impl TickAxis {
    fn new(lo: f64, hi: f64, ticks: Vec<f64>) -> Self {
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

/// Checks that an axis has finite, strictly increasing nodes.
fn check_axis(name: &str, axis: &str, nodes: &[f64]) -> Result<()> {
    if let Some(k) = nodes.iter().position(|v| !v.is_finite()) {
        bail!(
            "contour plot '{name}': {axis} node {k} is not finite ({})",
            nodes[k]
        );
    }
    if let Some(k) = nodes.windows(2).position(|w| w[1] <= w[0]) {
        bail!(
            "contour plot '{name}': {axis} nodes must increase strictly, but node {} ({}) follows \
             node {k} ({})",
            k + 1,
            nodes[k + 1],
            nodes[k]
        );
    }
    Ok(())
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

/// Ticks at a round step (1, 2 or 5 times a power of ten) within [lo, hi], at most `max_n` of
/// them (at least 2 where the range allows), and the decimals that step needs.
fn nice_ticks(lo: f64, hi: f64, max_n: usize) -> (Vec<f64>, usize) {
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
fn fmt_tick(v: f64, decimals: usize) -> String {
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

#[cfg(test)]
mod tests;
