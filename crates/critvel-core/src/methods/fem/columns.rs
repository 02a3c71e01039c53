//! Ground-improvement columns (thesis §7.3.1-7.3.2): the lime-cement columns of Ledsgård in
//! their ladder layout (fig. 7.10: two longitudinal walls of overlapping columns beside the
//! track, transverse walls between them), a grid of separate columns, or a single column,
//! turned into the box regions of the mesh ([`super::mesh::Region`]).
//!
//! A round column of diameter D becomes the square of equal area, side a = D sqrt(pi) / 2, on
//! the structured mesh. The half model holds one longitudinal wall (the other is its mirror
//! image in the symmetry plane y = 0) and the half of each transverse wall from y = 0 to the
//! longitudinal wall's inner face.
//!
//! The overlap a layout intends, and the only one allowed: the columns of one longitudinal
//! wall, `column_spacing` apart with `column_spacing` <= a, overlap (or touch) and form one
//! strip a wide; the transverse walls end on the longitudinal wall's inner face. Every other
//! pair of boxes (two deep columns, two transverse walls, two columns of a grid, two layouts,
//! a layout and a `[[fem.regions]]` box or the sleepers) must not overlap.
//!
//! Every face of a column is a node of the mesh (docs/fem.md, "Ground-improvement columns"):
//! along the track the faces must fall on the uniform element edges (multiples of
//! `x_element`, within [`SNAP`], onto which they are put), across they must lie within
//! `fine_width` (where every region face is a node), and in depth the mesh puts a node at
//! every column's top and bottom.
//!
//! The boxes of each pattern and the checks of the keys that place them are in `boxes`;
//! here, the layouts and their placing on the mesh.

use crate::error::{positive, ParameterError, Short};
use boxes::{count, finite, symmetry_plane, Sides, Wall};

mod boxes;

pub use boxes::{ColumnBox, MAX_BOXES};

/// The side (m) of the square of the same area as a round column of diameter `d` (m):
/// pi d^2 / 4 = a^2.
pub fn square_side(d: f64) -> f64 {
    0.5 * d * std::f64::consts::PI.sqrt()
}

/// Where the columns of a layout stand (all lengths in m; x along the track from the model's
/// start, y across from the track centre, depths below the columns' heads).
#[derive(Debug, Clone, PartialEq)]
pub enum ColumnPattern {
    /// Fig. 7.10: a longitudinal wall of `count` overlapping columns whose centres are
    /// `column_spacing` apart from x = `from`, its centre line at y = `wall_y`, `wall_depth`
    /// deep, the first and every second column after it `deep_depth` deep; transverse walls
    /// `transverse_depth` deep centred at x = `from` + n `transverse_spacing` (n = 0, 1, ...
    /// up to the wall's last column), from the symmetry plane to the longitudinal wall.
    Ladder {
        wall_y: f64,
        from: f64,
        count: usize,
        column_spacing: f64,
        wall_depth: f64,
        /// None: every column `wall_depth` deep.
        deep_depth: Option<f64>,
        transverse_spacing: f64,
        transverse_depth: f64,
    },
    /// `count` x `y_count` separate columns `depth` deep, centres at x = `from` + i `spacing`
    /// and y = `y_from` + j `y_spacing`.
    Grid {
        from: f64,
        count: usize,
        spacing: f64,
        y_from: f64,
        y_count: usize,
        y_spacing: f64,
        depth: f64,
    },
    /// One column centred at (x, y), `depth` deep.
    Single { x: f64, y: f64, depth: f64 },
}

/// A layout of round columns of one diameter (m) with their heads at depth `top` (m below the
/// top of the model).
#[derive(Debug, Clone, PartialEq)]
pub struct ColumnLayout {
    pub pattern: ColumnPattern,
    pub diameter: f64,
    pub top: f64,
}

/// How far (m) a column's square side, and then each face along the track, may lie from a
/// whole number of elements and be put on it: 1 mm, so that a diameter written to three
/// decimals (0.677 m for a 0.6 m square) places its columns, the area changing by at most
/// 2 mm / a (0.3 % for a 0.6 m square).
pub const SNAP: f64 = 1e-3;

/// What a layout must fit: the model and the track on it (m).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ColumnBounds {
    /// The model's length and depth.
    pub length: f64,
    pub depth: f64,
    /// The uniform element along the track and the finely meshed width across.
    pub x_element: f64,
    pub fine_width: f64,
    /// The track in plan (y from the centre): the sleepers' half length, or the rail's y
    /// where there are no sleepers.
    pub track_half_width: f64,
    /// The depth of the sleepers' bottom (0 without embedded sleepers).
    pub sleeper_height: f64,
}

impl ColumnLayout {
    /// The boxes of the layout, each key checked (`loc` is the layout's key prefix, e.g.
    /// `fem.columns[1]`): positive diameter, depths and spacings, whole counts, no overlap
    /// beyond the one intended inside a longitudinal wall (module docs).
    pub fn boxes(&self, loc: &str) -> Result<Vec<ColumnBox>, ParameterError> {
        let d = positive(&format!("{loc}.diameter"), self.diameter)?;
        self.boxes_of_side(loc, square_side(d))
    }

    /// [`Self::boxes`] with square columns of side `a` (m).
    fn boxes_of_side(&self, loc: &str, a: f64) -> Result<Vec<ColumnBox>, ParameterError> {
        let top = finite(&format!("{loc}.top"), self.top)?;
        if top < 0.0 {
            return Err(ParameterError::new(
                &format!("{loc}.top"),
                top,
                "must be >= 0 (m below the top of the model)",
            ));
        }
        let sides = Sides {
            loc,
            a,
            d: self.diameter,
            top,
        };
        match self.pattern {
            ColumnPattern::Ladder {
                wall_y,
                from,
                count: n,
                column_spacing,
                wall_depth,
                deep_depth,
                transverse_spacing,
                transverse_depth,
            } => {
                let key = |k: &str| sides.key(k);
                let wall = Wall {
                    y: finite(&key("wall_y"), wall_y)?,
                    from: finite(&key("from"), from)?,
                    count: count(&key("count"), n)?,
                    spacing: positive(&key("column_spacing"), column_spacing)?,
                    depth: positive(&key("wall_depth"), wall_depth)?,
                };
                let st = positive(&key("transverse_spacing"), transverse_spacing)?;
                let transverse_depth = positive(&key("transverse_depth"), transverse_depth)?;
                sides.ladder(&wall, deep_depth, (st, transverse_depth))
            }
            ColumnPattern::Grid {
                from,
                count: nx,
                spacing,
                y_from,
                y_count,
                y_spacing,
                depth,
            } => {
                let key = |k: &str| sides.key(k);
                let x = (
                    finite(&key("from"), from)?,
                    count(&key("count"), nx)?,
                    positive(&key("spacing"), spacing)?,
                );
                let y = (
                    finite(&key("y_from"), y_from)?,
                    count(&key("y_count"), y_count)?,
                    positive(&key("y_spacing"), y_spacing)?,
                );
                let depth = positive(&key("depth"), depth)?;
                sides.grid(x, y, depth)
            }
            ColumnPattern::Single { x, y, depth } => {
                let x = finite(&sides.key("x"), x)?;
                let y = finite(&sides.key("y"), y)?;
                let depth = positive(&sides.key("depth"), depth)?;
                symmetry_plane(&sides.key("y"), y, 0.5 * a)?;
                Ok(vec![sides.column(
                    "column".to_string(),
                    (x, y),
                    depth,
                    [("x", x); 2],
                )])
            }
        }
    }

    /// The boxes of the layout (as [`Self::boxes`]) checked against the model and its track
    /// (`bounds`): inside the model, every face a node (faces along the track within [`SNAP`]
    /// of a multiple of the uniform `x_element`, and put on it; faces across within
    /// `fine_width`), clear of the sleepers, and
    /// a ladder's longitudinal wall beside the track (not under the sleepers or the rail).
    pub fn placed(
        &self,
        loc: &str,
        bounds: &ColumnBounds,
    ) -> Result<Vec<ColumnBox>, ParameterError> {
        let key = |k: &str| format!("{loc}.{k}");
        let d = positive(&key("diameter"), self.diameter)?;
        let h = bounds.x_element;
        let a = square_side(d);
        let Some(side) = edge(a, h).filter(|&e| e > 0.0) else {
            let n = (a / h).round().max(1.0);
            return Err(ParameterError::new(
                &key("diameter"),
                self.diameter,
                format!(
                    "gives square columns {a:.4} m wide (the area of the round ones), not a whole number of the {} m elements along the track (fem.mesh.x_element): every column face must be a node; diameter {:.4} m gives {n} elements",
                    Short(h),
                    2.0 * n * h / std::f64::consts::PI.sqrt()
                ),
            ));
        };
        // The side put on the whole elements, so that the faces across fall on the other
        // regions' faces and breaks they meet (no sliver elements).
        let mut boxes = self.boxes_of_side(loc, side)?;
        if let ColumnPattern::Ladder { wall_y, .. } = self.pattern {
            let inner = wall_y - 0.5 * side;
            if inner < bounds.track_half_width - 1e-9 {
                return Err(ParameterError::new(
                    &key("wall_y"),
                    wall_y,
                    format!(
                        "puts the longitudinal wall's inner face at y = {inner:.3} m, under the track (which reaches y = {} m: the sleepers' half length, or the rail): the longitudinal walls stand beside the track",
                        Short(bounds.track_half_width)
                    ),
                ));
            }
        }
        for b in &mut boxes {
            self.fit(loc, bounds, b)?;
        }
        Ok(boxes)
    }

    /// One box of [`Self::placed`] put on the mesh: its faces along the track on the element
    /// edges, an error if it lies outside the model, beyond the fine width or among the
    /// sleepers.
    fn fit(
        &self,
        loc: &str,
        bounds: &ColumnBounds,
        b: &mut ColumnBox,
    ) -> Result<(), ParameterError> {
        let key = |k: &str| format!("{loc}.{k}");
        let h = bounds.x_element;
        let name = b.part.clone();
        for (face, x) in [&mut b.min[0], &mut b.max[0]].into_iter().enumerate() {
            let (k, v) = b.along[face];
            let Some(e) = edge(*x, h) else {
                return Err(ParameterError::new(
                    &key(k),
                    v,
                    format!(
                        "puts a face of the {name} at x = {x:.4} m, off the {} m element edges along the track (fem.mesh.x_element): every column face must be a node",
                        Short(h)
                    ),
                ));
            };
            *x = e;
        }
        let outside = [b.min[0] < -1e-9, b.max[0] > bounds.length + 1e-9];
        if let Some(face) = outside.iter().position(|&o| o) {
            let (k, v) = b.along[face];
            return Err(ParameterError::new(
                &key(k),
                v,
                format!(
                    "puts the {name} at x = {:.3} to {:.3} m, outside the model's length (0 to {} m)",
                    b.min[0],
                    b.max[0],
                    Short(bounds.length)
                ),
            ));
        }
        if b.max[1] > bounds.fine_width + 1e-9 {
            let (k, v) = match self.pattern {
                ColumnPattern::Ladder { wall_y, .. } => ("wall_y", wall_y),
                ColumnPattern::Grid { y_from, .. } => ("y_from", y_from),
                ColumnPattern::Single { y, .. } => ("y", y),
            };
            return Err(ParameterError::new(
                &key(k),
                v,
                format!(
                    "puts the {name} out to y = {:.3} m, beyond fem.mesh.fine_width = {} m (where the faces across are nodes): widen fine_width or move the columns",
                    b.max[1],
                    Short(bounds.fine_width)
                ),
            ));
        }
        if b.max[2] > bounds.depth + 1e-9 {
            return Err(ParameterError::new(
                &key("top"),
                self.top,
                format!(
                    "with the depths given puts the {name}'s foot at {:.3} m, below the model's base ({} m)",
                    b.max[2],
                    Short(bounds.depth)
                ),
            ));
        }
        if b.min[2] < bounds.sleeper_height - 1e-9 && b.min[1] < bounds.track_half_width {
            return Err(ParameterError::new(
                &key("top"),
                self.top,
                format!(
                    "puts the {name}'s head among the sleepers (they reach {} m deep and y = {} m across): the columns start below them",
                    Short(bounds.sleeper_height),
                    Short(bounds.track_half_width)
                ),
            ));
        }
        Ok(())
    }
}

/// The element edge (a multiple of the element `h`, m) within [`SNAP`] of `v` (m), if any.
fn edge(v: f64, h: f64) -> Option<f64> {
    let e = (v / h).round() * h;
    ((e - v).abs() <= SNAP).then_some(e)
}

/// Whether two boxes share volume (touching faces do not).
pub fn overlap(a: (&[f64; 3], &[f64; 3]), b: (&[f64; 3], &[f64; 3])) -> bool {
    (0..3).all(|i| a.0[i] < b.1[i] - 1e-9 && b.0[i] < a.1[i] - 1e-9)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_square_has_the_area_of_the_round_column() {
        let d = 0.6;
        let a = square_side(d);
        assert!((a * a - std::f64::consts::PI * d * d / 4.0).abs() < 1e-15);
    }
}
