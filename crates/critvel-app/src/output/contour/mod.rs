//! Filled contour (heat-map) plots of a scalar field on a rectilinear grid, as PNG and SVG: e.g.
//! the ground surface vertical displacement around a moving train (the "Mach cone" view).
//!
//! Every grid cell is drawn as real rectangles in data coordinates (so graded grids come out
//! right), split into bilinear subcells where a cell is large on screen. The colour map is
//! diverging and symmetric about zero: blue for negative values, white at zero, red for positive.
//!
//! The axes' round ticks are in `axis`, the colour bar and its colour map in `colour_bar`.

use std::path::Path;

use anyhow::{anyhow, bail, Result};
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

mod axis;
mod colour_bar;

use super::plot::{register_font, FONT};
use axis::{fmt_tick, nice_ticks, TickAxis};
pub(crate) use colour_bar::diverging;
use colour_bar::ColourBar;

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

#[cfg(test)]
mod tests;
