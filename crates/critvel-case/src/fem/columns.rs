//! `[[fem.columns]]`: a ground-improvement column layout by its pattern, each pattern with
//! its own keys, and the columns' material.

use anyhow::{anyhow, bail, Result};
use critvel_core::methods::fem::columns::{ColumnLayout, ColumnPattern};
use critvel_core::methods::fem::spec::FemColumns;
use serde::{Deserialize, Serialize};

use super::materials::{material, MaterialKeys};

/// One `[[fem.columns]]` entry: a [`ColumnLayout`] by its `pattern` ("ladder", "grid" or
/// "single"), each pattern with its own keys (the fields of [`ColumnPattern`]), and the
/// columns' material.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct ColumnsEntry {
    pub name: Option<String>,
    pub pattern: String,
    /// m, of the round columns (square columns of their area on the mesh).
    pub diameter: f64,
    /// m below the top of the model: the columns' heads.
    pub top: f64,
    pub wall_y: Option<f64>,
    pub from: Option<f64>,
    pub count: Option<usize>,
    pub column_spacing: Option<f64>,
    pub wall_depth: Option<f64>,
    pub deep_depth: Option<f64>,
    pub transverse_spacing: Option<f64>,
    pub transverse_depth: Option<f64>,
    pub spacing: Option<f64>,
    pub y_from: Option<f64>,
    pub y_count: Option<usize>,
    pub y_spacing: Option<f64>,
    pub depth: Option<f64>,
    pub x: Option<f64>,
    pub y: Option<f64>,
    #[serde(flatten)]
    pub material: MaterialKeys,
}

/// The keys of each column pattern (besides name, pattern, diameter, top and the material).
const PATTERN_KEYS: [(&str, &[&str]); 3] = [
    (
        "ladder",
        &[
            "wall_y",
            "from",
            "count",
            "column_spacing",
            "wall_depth",
            "deep_depth",
            "transverse_spacing",
            "transverse_depth",
        ],
    ),
    (
        "grid",
        &[
            "from",
            "count",
            "spacing",
            "y_from",
            "y_count",
            "y_spacing",
            "depth",
        ],
    ),
    ("single", &["x", "y", "depth"]),
];

/// The `[[fem.columns]]` entry at `loc` as [`FemColumns`]: its pattern's keys required
/// (`deep_depth` optional), the other patterns' keys refused.
pub(super) fn columns(loc: &str, c: &ColumnsEntry) -> Result<FemColumns> {
    let given: [(&str, Option<f64>); 15] = [
        ("wall_y", c.wall_y),
        ("from", c.from),
        ("count", c.count.map(|n| n as f64)),
        ("column_spacing", c.column_spacing),
        ("wall_depth", c.wall_depth),
        ("deep_depth", c.deep_depth),
        ("transverse_spacing", c.transverse_spacing),
        ("transverse_depth", c.transverse_depth),
        ("spacing", c.spacing),
        ("y_from", c.y_from),
        ("y_count", c.y_count.map(|n| n as f64)),
        ("y_spacing", c.y_spacing),
        ("depth", c.depth),
        ("x", c.x),
        ("y", c.y),
    ];
    let Some((pattern, keys)) = PATTERN_KEYS.iter().find(|(p, _)| *p == c.pattern) else {
        bail!(
            "{loc}.pattern = \"{}\": must be \"ladder\", \"grid\" or \"single\"",
            c.pattern
        );
    };
    if let Some((key, _)) = given.iter().find(|(k, v)| v.is_some() && !keys.contains(k)) {
        bail!(
            "{loc}.{key} is not a key of pattern = \"{pattern}\" (its keys: {})",
            keys.join(", ")
        );
    }
    let req = |key: &str| {
        given
            .iter()
            .find(|(k, _)| *k == key)
            .and_then(|(_, v)| *v)
            .ok_or_else(|| anyhow!("{loc}.{key} is missing (a key of pattern = \"{pattern}\")"))
    };
    let whole = |v: f64| v as usize;
    let layout = match *pattern {
        "ladder" => ColumnPattern::Ladder {
            wall_y: req("wall_y")?,
            from: req("from")?,
            count: whole(req("count")?),
            column_spacing: req("column_spacing")?,
            wall_depth: req("wall_depth")?,
            deep_depth: c.deep_depth,
            transverse_spacing: req("transverse_spacing")?,
            transverse_depth: req("transverse_depth")?,
        },
        "grid" => ColumnPattern::Grid {
            from: req("from")?,
            count: whole(req("count")?),
            spacing: req("spacing")?,
            y_from: req("y_from")?,
            y_count: whole(req("y_count")?),
            y_spacing: req("y_spacing")?,
            depth: req("depth")?,
        },
        _ => ColumnPattern::Single {
            x: req("x")?,
            y: req("y")?,
            depth: req("depth")?,
        },
    };
    Ok(FemColumns {
        name: c.name.clone(),
        layout: ColumnLayout {
            pattern: layout,
            diameter: c.diameter,
            top: c.top,
        },
        material: material(loc, &c.material)?,
    })
}
