//! The boxes of a column layout's patterns ([`super::ColumnPattern`]): a ladder's longitudinal
//! wall, its deep columns and its transverse walls, a grid's columns, and the checks of the
//! keys that place them (counts, spacings against the square side, the symmetry plane).

use crate::error::{positive, ParameterError, Short};

/// One box of a layout: its corners (m) and the keys whose values placed its faces along
/// the track (for messages).
#[derive(Debug, Clone, PartialEq)]
pub struct ColumnBox {
    /// What the box is ("longitudinal wall", "deep column 3", ...).
    pub part: String,
    pub min: [f64; 3],
    pub max: [f64; 3],
    /// The key (without the layout's prefix) and its value that set the box's lower and its
    /// upper face along the track.
    pub along: [(&'static str, f64); 2],
}

/// A count of columns: at least 1.
pub(super) fn count(key: &str, n: usize) -> Result<usize, ParameterError> {
    if n == 0 {
        Err(ParameterError::new(key, 0.0, "must be at least 1"))
    } else {
        Ok(n)
    }
}

/// The most boxes a layout may make: the overlap checks compare every pair, and a count of
/// 2^63 columns would not fit in memory (the Ledsgård ladder of the examples makes 76).
pub const MAX_BOXES: f64 = 1e4;

/// Refuses the `count` (key, value) of a layout that would make `boxes` boxes, more than
/// [`MAX_BOXES`].
fn at_most(key: &str, count: usize, boxes: f64) -> Result<(), ParameterError> {
    if boxes > MAX_BOXES {
        return Err(ParameterError::new(
            key,
            count as f64,
            format!("makes {boxes:.3e} column boxes, more than {MAX_BOXES:.0}: fewer, wider-spaced columns"),
        ));
    }
    Ok(())
}

/// A value that must be a finite number (a position, which may be 0).
pub(super) fn finite(key: &str, v: f64) -> Result<f64, ParameterError> {
    if v.is_finite() {
        Ok(v)
    } else {
        Err(ParameterError::new(key, v, "must be a finite number"))
    }
}

/// What the boxes of a layout share: the keys' prefix (`fem.columns[1]`), the columns'
/// square side `a` and diameter `d` (m), and the depth of their heads (m).
pub(super) struct Sides<'a> {
    pub(super) loc: &'a str,
    pub(super) a: f64,
    pub(super) d: f64,
    pub(super) top: f64,
}

/// A ladder's longitudinal wall, its keys checked: the y of its centre line, the x of its
/// first column, the number of columns, their spacing and the wall's depth (m).
pub(super) struct Wall {
    pub(super) y: f64,
    pub(super) from: f64,
    pub(super) count: usize,
    pub(super) spacing: f64,
    pub(super) depth: f64,
}

impl Sides<'_> {
    /// The full key of `k` in the layout.
    pub(super) fn key(&self, k: &str) -> String {
        format!("{}.{k}", self.loc)
    }

    /// The box of a square column centred at (x, y), `depth` deep (its part of the half model
    /// where it stands on the symmetry plane).
    pub(super) fn column(
        &self,
        part: String,
        (x, y): (f64, f64),
        depth: f64,
        along: [(&'static str, f64); 2],
    ) -> ColumnBox {
        let half = 0.5 * self.a;
        ColumnBox {
            part,
            min: [x - half, (y - half).max(0.0), self.top],
            max: [x + half, y + half, self.top + depth],
            along,
        }
    }

    /// The boxes of a ladder (fig. 7.10): the longitudinal `wall`, its deep columns
    /// (`deep_depth`), and the transverse walls at spacing `st` and `transverse_depth` deep.
    pub(super) fn ladder(
        &self,
        wall: &Wall,
        deep_depth: Option<f64>,
        (st, transverse_depth): (f64, f64),
    ) -> Result<Vec<ColumnBox>, ParameterError> {
        let (a, d, top) = (self.a, self.d, self.top);
        let half = 0.5 * a;
        let (wall_y, from, n, s) = (wall.y, wall.from, wall.count, wall.spacing);
        if s > a * (1.0 + 1e-9) {
            return Err(ParameterError::new(
                &self.key("column_spacing"),
                s,
                format!(
                    "must be at most the columns' square side {} m (diameter {} m): the columns of a wall overlap or touch",
                    Short(a),
                    Short(d)
                ),
            ));
        }
        if wall_y - half <= 0.0 {
            return Err(ParameterError::new(
                &self.key("wall_y"),
                wall_y,
                format!(
                    "must exceed half the columns' square side ({} m): the longitudinal wall stands beside the track, clear of the symmetry plane",
                    Short(half)
                ),
            ));
        }
        if st < a * (1.0 - 1e-9) {
            return Err(ParameterError::new(
                &self.key("transverse_spacing"),
                st,
                format!(
                    "must be at least the columns' square side {} m: transverse walls closer would overlap",
                    Short(a)
                ),
            ));
        }
        let last = from + (n - 1) as f64 * s;
        let deep = deep_depth.map_or(0.0, |_| n.div_ceil(2) as f64);
        at_most(
            &self.key("count"),
            n,
            1.0 + deep + ((last - from) / st).floor() + 1.0,
        )?;
        let mut boxes = vec![ColumnBox {
            part: "longitudinal wall".to_string(),
            min: [from - half, wall_y - half, top],
            max: [last + half, wall_y + half, top + wall.depth],
            along: [("from", from), ("count", n as f64)],
        }];
        if let Some(deep) = deep_depth {
            boxes.extend(self.deep_columns(wall, deep)?);
        }
        let walls = ((last - from) / st + 1e-9).floor() as usize + 1;
        for w in 0..walls {
            let x = from + w as f64 * st;
            boxes.push(ColumnBox {
                part: format!("transverse wall {}", w + 1),
                min: [x - half, 0.0, top],
                max: [x + half, wall_y - half, top + transverse_depth],
                along: [("transverse_spacing", st); 2],
            });
        }
        Ok(boxes)
    }

    /// The deep columns of a ladder's `wall`: the first and every second column after it
    /// continued below the wall to `deep_depth` (none where it equals the wall's depth).
    fn deep_columns(&self, wall: &Wall, deep_depth: f64) -> Result<Vec<ColumnBox>, ParameterError> {
        let (a, top) = (self.a, self.top);
        let half = 0.5 * a;
        let (wall_depth, n, s) = (wall.depth, wall.count, wall.spacing);
        let deep = positive(&self.key("deep_depth"), deep_depth)?;
        if deep < wall_depth {
            return Err(ParameterError::new(
                &self.key("deep_depth"),
                deep,
                format!("must be at least wall_depth = {} m", Short(wall_depth)),
            ));
        }
        if deep > wall_depth && n > 1 && 2.0 * s < a * (1.0 - 1e-9) {
            return Err(ParameterError::new(
                &self.key("column_spacing"),
                s,
                format!(
                    "must be at least half the square side ({} m) with deep_depth: every second column goes deeper, and those would overlap below the wall",
                    Short(half)
                ),
            ));
        }
        let mut boxes = Vec::new();
        if deep > wall_depth {
            for i in (0..n).step_by(2) {
                let x = wall.from + i as f64 * s;
                boxes.push(ColumnBox {
                    part: format!("deep column {}", i + 1),
                    min: [x - half, wall.y - half, top + wall_depth],
                    max: [x + half, wall.y + half, top + deep],
                    along: [("column_spacing", s); 2],
                });
            }
        }
        Ok(boxes)
    }

    /// The boxes of a grid of separate columns `depth` deep: along x and y each the first
    /// centre, the count and the spacing.
    pub(super) fn grid(
        &self,
        (from, nx, sx): (f64, usize, f64),
        (y_from, ny, sy): (f64, usize, f64),
        depth: f64,
    ) -> Result<Vec<ColumnBox>, ParameterError> {
        let a = self.a;
        at_most(&self.key("count"), nx, nx as f64 * ny as f64)?;
        for (k, s, n) in [("spacing", sx, nx), ("y_spacing", sy, ny)] {
            if n > 1 && s < a * (1.0 - 1e-9) {
                return Err(ParameterError::new(
                    &self.key(k),
                    s,
                    format!(
                        "must be at least the columns' square side {} m (diameter {} m): the columns of a grid do not overlap (a ladder makes walls of overlapping columns)",
                        Short(a),
                        Short(self.d)
                    ),
                ));
            }
        }
        symmetry_plane(&self.key("y_from"), y_from, 0.5 * a)?;
        let mut boxes = Vec::new();
        for j in 0..ny {
            for i in 0..nx {
                let (x, y) = (from + i as f64 * sx, y_from + j as f64 * sy);
                let lower = if i == 0 {
                    ("from", from)
                } else {
                    ("spacing", sx)
                };
                let upper = if i + 1 == nx && nx > 1 {
                    ("count", nx as f64)
                } else {
                    lower
                };
                boxes.push(self.column(
                    format!("column ({}, {})", i + 1, j + 1),
                    (x, y),
                    depth,
                    [lower, upper],
                ));
            }
        }
        Ok(boxes)
    }
}

/// A column centred at y within `half` of the symmetry plane y = 0 would overlap its mirror
/// image: it must stand on the plane (y = 0, half of it modelled) or clear of it.
pub(super) fn symmetry_plane(key: &str, y: f64, half: f64) -> Result<(), ParameterError> {
    if y < 0.0 || (y > 0.0 && y < half * (1.0 - 1e-9)) {
        return Err(ParameterError::new(
            key,
            y,
            format!(
                "must be 0 (a column on the symmetry plane, half of it in the half model) or at least half the square side, {} m: the column would overlap its mirror image",
                Short(half)
            ),
        ));
    }
    Ok(())
}
