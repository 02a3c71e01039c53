//! The sites file: soil profiles in CSV, the sites of `critvel screen` (`screen.sites`) and the
//! profiles `critvel study` reads (`study.profiles`, e.g. an earlier study's `profiles.csv`). A
//! header row and one row per soil layer,
//! `site_id,layer,thickness,youngs_modulus,poisson_ratio,density` (m, Pa, -, kg/m3), or
//! `shear_wave_speed` (m/s) instead of `youngs_modulus`, and optionally `chainage` (m, one value
//! per site) and `damping` (-). The layers of a site are consecutive rows numbered 1, 2, ...
//! from the top; the last one, with an empty `thickness`, is the half-space. Lines starting
//! with `#` are comments.
//!
//! A malformed file (unknown or missing column, a non-number where a number is required, a
//! site split in two blocks, bad layer numbering) is an error naming the line and column. Layer
//! values that are numbers but not physical (nu = 0.5, a missing half-space, ...) only make
//! their site invalid: [`Site::soil`] holds the reason and the run goes on.

use std::collections::HashMap;
use std::path::Path;

use anyhow::{anyhow, bail, Context, Result};
use critvel_core::physics::soil::Profile;
use grouping::Grouping;

/// One site of the sites file.
#[derive(Debug, Clone)]
pub struct Site {
    /// The `site_id`.
    pub id: String,
    /// Chainage (m), when the file has a `chainage` column.
    pub chainage: Option<f64>,
    /// The site's soil, or why it is invalid (a sentence naming the layer, key and value).
    pub soil: Result<Profile, String>,
}

impl Site {
    /// The site's soil, or why it is invalid, as the core's screening takes it.
    pub fn soil(&self) -> Result<&Profile, &str> {
        self.soil.as_ref().map_err(String::as_str)
    }
}

/// Which column gives the layer stiffness.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Stiffness {
    /// `youngs_modulus`, Pa.
    YoungsModulus,
    /// `shear_wave_speed`, m/s.
    ShearWaveSpeed,
}

/// Positions of the columns in a row.
struct Columns {
    site_id: usize,
    layer: usize,
    thickness: usize,
    stiffness: (Stiffness, usize),
    poisson_ratio: usize,
    density: usize,
    chainage: Option<usize>,
    damping: Option<usize>,
}

const KNOWN: [&str; 9] = [
    "site_id",
    "layer",
    "thickness",
    "youngs_modulus",
    "shear_wave_speed",
    "poisson_ratio",
    "density",
    "chainage",
    "damping",
];

impl Columns {
    fn from_header(header: &csv::StringRecord) -> Result<Self> {
        let mut at = HashMap::new();
        for (i, name) in header.iter().enumerate() {
            if !KNOWN.contains(&name) {
                bail!(
                    "line 1, column \"{name}\": unknown column; the columns are site_id, layer, \
                     thickness, youngs_modulus or shear_wave_speed, poisson_ratio, density, and \
                     optionally chainage and damping"
                );
            }
            if at.insert(name, i).is_some() {
                bail!("line 1, column \"{name}\": the column is given twice");
            }
        }
        let required = |name: &str| {
            at.get(name)
                .copied()
                .ok_or_else(|| anyhow!("line 1: missing column \"{name}\""))
        };
        let stiffness = match (at.get("youngs_modulus"), at.get("shear_wave_speed")) {
            (Some(&i), None) => (Stiffness::YoungsModulus, i),
            (None, Some(&i)) => (Stiffness::ShearWaveSpeed, i),
            (Some(_), Some(_)) => bail!(
                "line 1: give either the column \"youngs_modulus\" or \"shear_wave_speed\", not both"
            ),
            (None, None) => bail!(
                "line 1: missing column \"youngs_modulus\" (Pa) or \"shear_wave_speed\" (m/s)"
            ),
        };
        Ok(Self {
            site_id: required("site_id")?,
            layer: required("layer")?,
            thickness: required("thickness")?,
            stiffness,
            poisson_ratio: required("poisson_ratio")?,
            density: required("density")?,
            chainage: at.get("chainage").copied(),
            damping: at.get("damping").copied(),
        })
    }
}

/// Where a layer row came from, for messages: a line of a sites file or a row of a table
/// (counted from 0, as `DataFrame.iloc` does).
#[derive(Debug, Clone, Copy)]
enum Place {
    Line(u64),
    Row(usize),
}

impl std::fmt::Display for Place {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::Line(n) => write!(f, "line {n}"),
            Self::Row(n) => write!(f, "row {n}"),
        }
    }
}

/// One layer row, parsed but not yet checked physically.
struct Row {
    /// Where it is.
    place: Place,
    layer: u32,
    /// m; `None` for the half-space.
    thickness: Option<f64>,
    /// Pa or m/s, by [`Columns::stiffness`].
    stiffness: f64,
    poisson_ratio: f64,
    /// kg/m3.
    density: f64,
    /// -; 0 when empty.
    damping: f64,
    /// m.
    chainage: Option<f64>,
}

/// The cells of one record, with its line for errors.
struct Cells<'a> {
    record: &'a csv::StringRecord,
    header: &'a csv::StringRecord,
    line: u64,
}

impl Cells<'_> {
    fn text(&self, i: usize) -> &str {
        self.record.get(i).unwrap_or("")
    }

    fn error(&self, i: usize, what: &str) -> anyhow::Error {
        anyhow!(
            "line {}, column {}: {what}",
            self.line,
            self.header.get(i).unwrap_or("?")
        )
    }

    /// A finite number, or `None` for an empty cell (`nan` and `inf` parse as numbers but are
    /// no value a site can have: malformed like any other text).
    fn optional(&self, i: usize) -> Result<Option<f64>> {
        let t = self.text(i);
        if t.is_empty() {
            return Ok(None);
        }
        match t.parse::<f64>() {
            Ok(v) if v.is_finite() => Ok(Some(v)),
            _ => Err(self.error(i, &format!("\"{t}\" is not a number"))),
        }
    }

    /// A number that must be given.
    fn number(&self, i: usize) -> Result<f64> {
        self.optional(i)?
            .ok_or_else(|| self.error(i, "empty: a number is required"))
    }
}

/// Reads the sites file at `path`; errors name the file.
pub fn read(path: &Path) -> Result<Vec<Site>> {
    let file = super::limited::open(path, super::limited::TABLE_FILE)
        .with_context(|| format!("cannot read sites file {}", path.display()))?;
    parse(file).with_context(|| format!("in sites file {}", path.display()))
}

/// Parses a sites file from `input`.
fn parse(input: impl std::io::Read) -> Result<Vec<Site>> {
    let mut reader = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .comment(Some(b'#'))
        .from_reader(input);
    let header = reader.headers().map_err(csv_error)?.clone();
    let columns = Columns::from_header(&header)?;
    let mut sites = Grouping::new(columns.stiffness.0);
    for record in reader.records() {
        let record = record.map_err(csv_error)?;
        let cells = Cells {
            record: &record,
            header: &header,
            line: record.position().map_or(0, csv::Position::line),
        };
        let id = cells.text(columns.site_id);
        if id.is_empty() {
            return Err(cells.error(columns.site_id, "empty: every row needs its site_id"));
        }
        let row = parse_row(&cells, &columns)?;
        let column = |name: &str| match name {
            "layer" => columns.layer,
            "chainage" => columns.chainage.expect("chainage is a column"),
            _ => columns.site_id,
        };
        sites.push(id, row, columns.chainage.is_some(), &|name, what| {
            cells.error(column(name), what)
        })?;
    }
    sites.finish("the file has a header but no rows")
}

/// A sites table held in memory (the columns of a data frame): one entry per layer row, in the
/// order and with the meaning of the sites file's columns; NaN where the file would have an
/// empty cell.
#[derive(Debug, Clone, Copy)]
pub struct SiteColumns<'a> {
    pub site_id: &'a [String],
    /// Layer numbers, 1, 2, ... from the top of each site (whole numbers).
    pub layer: &'a [f64],
    /// m; NaN for the half-space.
    pub thickness: &'a [f64],
    /// What `stiffness_values` are: Young's moduli (Pa) or shear-wave speeds (m/s).
    pub stiffness: Stiffness,
    pub stiffness_values: &'a [f64],
    pub poisson_ratio: &'a [f64],
    /// kg/m3.
    pub density: &'a [f64],
    /// m, on the first row of each site (NaN or the same value on its other rows).
    pub chainage: Option<&'a [f64]>,
    /// Hysteretic damping ratio (-), NaN for 0.
    pub damping: Option<&'a [f64]>,
}

/// The sites of a table, by the rules of the sites file; errors name the row (from 0) and
/// the column, and a site whose values are not physical is invalid as in a file.
pub fn from_columns(c: &SiteColumns<'_>) -> Result<Vec<Site>> {
    let n = c.site_id.len();
    let stiffness_name = match c.stiffness {
        Stiffness::YoungsModulus => "youngs_modulus",
        Stiffness::ShearWaveSpeed => "shear_wave_speed",
    };
    let columns = [
        ("layer", Some(c.layer)),
        ("thickness", Some(c.thickness)),
        (stiffness_name, Some(c.stiffness_values)),
        ("poisson_ratio", Some(c.poisson_ratio)),
        ("density", Some(c.density)),
        ("chainage", c.chainage),
        ("damping", c.damping),
    ];
    for (name, column) in columns {
        if let Some(values) = column.filter(|v| v.len() != n) {
            bail!(
                "column {name} has {} rows, column site_id {n}: give every column one value per row",
                values.len()
            );
        }
    }
    let mut sites = Grouping::new(c.stiffness);
    for i in 0..n {
        let error = |column: &str, what: &str| anyhow!("row {i}, column {column}: {what}");
        let optional = |column: &str, v: f64| {
            if v.is_nan() {
                Ok(None)
            } else if v.is_finite() {
                Ok(Some(v))
            } else {
                Err(error(column, &format!("{v} is not a finite number")))
            }
        };
        let number = |column: &str, v: f64| {
            optional(column, v)?.ok_or_else(|| error(column, "empty: a number is required"))
        };
        let id = c.site_id[i].as_str();
        if id.is_empty() {
            return Err(error("site_id", "empty: every row needs its site_id"));
        }
        let l = c.layer[i];
        if !(l.fract() == 0.0 && (1.0..=f64::from(u32::MAX)).contains(&l)) {
            return Err(error(
                "layer",
                &format!("{l} is not a layer number (1, 2, ... from the top)"),
            ));
        }
        let row = Row {
            place: Place::Row(i),
            layer: l as u32,
            thickness: optional("thickness", c.thickness[i])?,
            stiffness: number(stiffness_name, c.stiffness_values[i])?,
            poisson_ratio: number("poisson_ratio", c.poisson_ratio[i])?,
            density: number("density", c.density[i])?,
            damping: match c.damping {
                Some(d) => optional("damping", d[i])?.unwrap_or(0.0),
                None => 0.0,
            },
            chainage: match c.chainage {
                Some(ch) => optional("chainage", ch[i])?,
                None => None,
            },
        };
        sites.push(id, row, c.chainage.is_some(), &error)?;
    }
    sites.finish("the table has no rows")
}

fn parse_row(cells: &Cells<'_>, columns: &Columns) -> Result<Row> {
    let layer_text = cells.text(columns.layer);
    let layer = layer_text
        .parse::<u32>()
        .ok()
        .filter(|&l| l >= 1)
        .ok_or_else(|| {
            cells.error(
                columns.layer,
                &format!("\"{layer_text}\" is not a layer number (1, 2, ... from the top)"),
            )
        })?;
    Ok(Row {
        place: Place::Line(cells.line),
        layer,
        thickness: cells.optional(columns.thickness)?,
        stiffness: cells.number(columns.stiffness.1)?,
        poisson_ratio: cells.number(columns.poisson_ratio)?,
        density: cells.number(columns.density)?,
        damping: match columns.damping {
            Some(i) => cells.optional(i)?.unwrap_or(0.0),
            None => 0.0,
        },
        chainage: match columns.chainage {
            Some(i) => cells.optional(i)?,
            None => None,
        },
    })
}

/// A CSV syntax error, with its line.
pub fn csv_error(e: csv::Error) -> anyhow::Error {
    match e.kind() {
        csv::ErrorKind::UnequalLengths {
            pos: Some(pos),
            expected_len,
            len,
        } => anyhow!(
            "line {}: {len} fields, but the header has {expected_len}",
            pos.line()
        ),
        _ => anyhow!("{e}"),
    }
}

mod grouping;
#[cfg(test)]
mod tests;
